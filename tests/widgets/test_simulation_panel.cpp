// Simulation tab: the oracle of a shipped scene runs step by step in the Bullet environment on
// the worker thread; each primitive's status is listed and the reward appears at the end.
#include <gtest/gtest.h>

#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include "core/scene/scene_io.h"
#include "tests/widgets/widget_test_util.h"
#include "widgets/simulation_panel.h"

namespace ink::widgets {
namespace {

TEST(SimulationPanel, OracleRunsStepByStepToTheReward) {
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("remove-obstacle.json")), QString());
  SimulationPanel panel(&doc);
  int worlds = 0;
  std::size_t lastObjects = 0;
  QObject::connect(&panel, &SimulationPanel::worldUpdated,
                   [&](const ink::Scene& w, const ink::StepInfo&) {
                     ++worlds;
                     lastObjects = w.objects.size();
                   });
  panel.show();
  panel.resetEpisode();
  ASSERT_TRUE(test::wait_until([&] { return !panel.busy(); }, 120000));
  ASSERT_GT(panel.episodeSteps(), 0);
  EXPECT_EQ(panel.stepsTaken(), 0);
  panel.step();
  ASSERT_TRUE(test::wait_until([&] { return !panel.busy(); }, 120000));
  EXPECT_EQ(panel.stepsTaken(), 1);
  EXPECT_EQ(panel.stepStatus(0), "ok / ok");
  EXPECT_EQ(worlds, 2);  // the world after the reset and after the step
  panel.runAll();
  ASSERT_TRUE(test::wait_until([&] { return !panel.busy(); }, 120000));
  EXPECT_TRUE(panel.done());
  EXPECT_EQ(panel.stepsTaken(), panel.episodeSteps());
  EXPECT_GT(panel.reward(), 0.5);
  ASSERT_NE(panel.finalScene(), nullptr);
  EXPECT_EQ(panel.finalScene()->objects.size(), doc.scene().objects.size());
  EXPECT_EQ(lastObjects, doc.scene().objects.size());
}

TEST(SimulationPanel, BadActionsFileIsReportedAndKeepsTheOracle) {
  SceneDocument doc;
  SimulationPanel panel(&doc);
  QTemporaryDir dir;
  const QString p = dir.filePath("bad.json");
  QFile f(p);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write("{\"actions\": [{\"pick\": {\"x\": 0.1, \"y\": \"no\"}, \"place\": {}}]}");
  f.close();
  EXPECT_FALSE(panel.loadActions(p));
  EXPECT_FALSE(panel.loadActions(dir.filePath("missing.json")));
}

}  // namespace
}  // namespace ink::widgets
