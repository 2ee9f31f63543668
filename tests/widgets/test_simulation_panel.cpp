// Simulation tab: the oracle of a shipped scene runs step by step in the Bullet environment on
// the worker thread; each primitive's status is listed and the reward appears at the end.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QFile>
#include <QLabel>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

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
  // The observation is shown whole in its area, at any panel size (it was once clipped).
  for (const QSize size : {QSize(900, 500), QSize(1600, 900)}) {
    panel.resize(size);
    QCoreApplication::processEvents();
    QLabel* image = nullptr;
    for (QLabel* l : panel.findChildren<QLabel*>())
      if (!l->pixmap().isNull()) image = l;
    ASSERT_NE(image, nullptr);
    EXPECT_LE(image->pixmap().width(), image->width());
    EXPECT_LE(image->pixmap().height(), image->height());
    EXPECT_GE(image->pixmap().width(), 320);  // never below one screen pixel per map pixel
  }
}

TEST(SimulationPanel, CircuitADrawnAtResetIsListedBeforeTheFirstStep) {
  // Inverted electrodes and one step: A is ink before the first observation.
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("draw-above-circuit.json")), QString());
  SimulationPanel panel(&doc);
  panel.show();
  panel.resetEpisode();
  ASSERT_TRUE(test::wait_until([&] { return !panel.busy(); }, 120000));
  auto* table = panel.findChild<QTableWidget*>();
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->rowCount(), 1);
  EXPECT_EQ(table->item(0, 1)->text(), "(reset)");
  EXPECT_TRUE(table->item(0, 5)->text().startsWith("A: ")) << table->item(0, 5)->text().toStdString();
  panel.step();
  ASSERT_TRUE(test::wait_until([&] { return !panel.busy(); }, 120000));
  EXPECT_EQ(panel.stepStatus(0), "ok / ok");
  EXPECT_TRUE(table->item(1, 5)->text().startsWith("B: ")) << table->item(1, 5)->text().toStdString();
}

TEST(SimulationPanel, ActionsFromAFileRunInsteadOfTheOracle) {
  SceneDocument doc;
  const ink::Scene s = ink::load_scene(test::scene_file("remove-obstacle.json"));
  doc.reset(s, QString());
  ASSERT_EQ(s.task.oracle.size(), 1u);
  const ink::Object& o = s.objects[s.find_object(s.task.oracle[0].object)];
  // Pick the obstacle where it stands (fingers close across the yaw axis, so the yaw turns by
  // 90 degrees when the object is narrower along its x), place it where the oracle would; written
  // in the `inkctl sim --actions` format.
  const double yaw = ink::object_length(o) < o.size.y ? o.pose.yaw + M_PI / 2 : o.pose.yaw;
  QTemporaryDir dir;
  const QString p = dir.filePath("actions.json");
  QFile f(p);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(
      QString(
          R"({"actions": [{"pick": {"x": %1, "y": %2, "yaw": %3}, "place": {"x": %4, "y": %5, "yaw": %6}}]})")
          .arg(o.pose.x, 0, 'g', 17)
          .arg(o.pose.y, 0, 'g', 17)
          .arg(yaw, 0, 'g', 17)
          .arg(s.task.oracle[0].place.x, 0, 'g', 17)
          .arg(s.task.oracle[0].place.y, 0, 'g', 17)
          .arg(s.task.oracle[0].place.yaw + (yaw - o.pose.yaw), 0, 'g', 17)
          .toUtf8());
  f.close();
  SimulationPanel panel(&doc);
  ASSERT_TRUE(panel.loadActions(p));
  panel.runAll();
  ASSERT_TRUE(test::wait_until([&] { return !panel.busy(); }, 120000));
  EXPECT_EQ(panel.stepsTaken(), 1);
  EXPECT_TRUE(panel.stepStatus(0).startsWith("ok")) << panel.stepStatus(0).toStdString();
  EXPECT_TRUE(panel.done());
}

TEST(SimulationPanel, AnExternalAgentStepsTheEpisodeAndSeesEachObservation) {
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("remove-obstacle.json")), QString());
  SimulationPanel panel(&doc);
  std::vector<int> observed;
  QObject::connect(&panel, &SimulationPanel::observed, [&](const ink::FusedHeightmap& m, int step) {
    EXPECT_EQ(&m, panel.latestObservation().get());
    observed.push_back(step);
  });
  QStringList messages;
  QObject::connect(&panel, &SimulationPanel::message, [&](const QString& m) { messages << m; });
  panel.stepWith({});  // no episode yet: refused, nothing runs
  EXPECT_FALSE(panel.busy());
  ASSERT_EQ(messages.size(), 1);
  EXPECT_TRUE(messages[0].contains("Reset first")) << messages[0].toStdString();
  panel.resetEpisode();
  ASSERT_TRUE(test::wait_until([&] { return !panel.busy(); }, 120000));
  EXPECT_TRUE(panel.episodeRunning());
  ASSERT_NE(panel.latestObservation(), nullptr);
  const auto first = panel.latestObservation();
  // The agent here is the oracle's action, computed outside the panel.
  ink::Environment env;
  env.reset(doc.scene(), 0);
  ink::Action a;
  ASSERT_TRUE(env.oracle_action(&a));
  panel.stepWith(a);
  ASSERT_TRUE(test::wait_until([&] { return !panel.busy(); }, 120000));
  EXPECT_EQ(panel.stepStatus(0), "ok / ok");
  EXPECT_TRUE(panel.done());
  EXPECT_FALSE(panel.episodeRunning());
  EXPECT_EQ(observed, (std::vector<int>{0, 1}));
  EXPECT_NE(panel.latestObservation()->height, first->height);  // the obstacle moved
  panel.stepWith(a);                                            // the episode is done
  EXPECT_FALSE(panel.busy());
  EXPECT_EQ(observed.size(), 2u);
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
