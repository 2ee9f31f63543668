// The simulation session and the Simulation tab that shows it: the oracle of a shipped scene
// runs step by step in the Bullet environment on the worker thread; each primitive's status is
// listed and the reward appears at the end; an external agent (the Policy tab) steps the same
// episode through the session, and the tab shows those steps too.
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
#include "widgets/scene_document.h"
#include "widgets/simulation_panel.h"
#include "widgets/simulation_session.h"

namespace ink::widgets {
namespace {

TEST(SimulationPanel, OracleRunsStepByStepToTheReward) {
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("remove-obstacle.json")), QString());
  SimulationSession session(&doc);
  SimulationSession& panel = session;  // the session holds the episode
  SimulationPanel view(&session);
  int worlds = 0;
  std::size_t lastObjects = 0;
  QObject::connect(&session, &SimulationSession::worldUpdated,
                   [&](const ink::Scene& w, const ink::StepInfo&) {
                     ++worlds;
                     lastObjects = w.objects.size();
                   });
  view.show();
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
  // The tab shows the session: its row, the reward line.
  auto* table = view.findChild<QTableWidget*>();
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->rowCount(), panel.stepsTaken());
  EXPECT_EQ(table->item(0, 2)->text(), "ok");
  bool rewardShown = false;
  for (QLabel* l : view.findChildren<QLabel*>())
    rewardShown |= l->text().contains("total reward") && l->text().contains("<b>episode done</b>");
  EXPECT_TRUE(rewardShown);
  // The observation is shown whole in its area, at any panel size (it was once clipped).
  for (const QSize size : {QSize(900, 500), QSize(1600, 900)}) {
    view.resize(size);
    QCoreApplication::processEvents();
    QLabel* image = nullptr;
    for (QLabel* l : view.findChildren<QLabel*>())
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
  SimulationSession panel(&doc);
  SimulationPanel view(&panel);
  view.show();
  panel.resetEpisode();
  ASSERT_TRUE(test::wait_until([&] { return !panel.busy(); }, 120000));
  ASSERT_EQ(panel.log().size(), 1u);
  EXPECT_EQ(panel.log()[0].step, -1);
  auto* table = view.findChild<QTableWidget*>();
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
  SimulationSession panel(&doc);
  ASSERT_TRUE(panel.loadActions(p));
  EXPECT_EQ(panel.actionsSource(), "actions.json (1)");
  panel.runAll();
  ASSERT_TRUE(test::wait_until([&] { return !panel.busy(); }, 120000));
  EXPECT_EQ(panel.stepsTaken(), 1);
  EXPECT_TRUE(panel.stepStatus(0).startsWith("ok")) << panel.stepStatus(0).toStdString();
  EXPECT_TRUE(panel.done());
}

TEST(SimulationPanel, AnExternalAgentStepsTheEpisodeAndSeesEachObservation) {
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("remove-obstacle.json")), QString());
  SimulationSession panel(&doc);
  SimulationPanel view(&panel);  // shows the agent's steps as its own
  std::vector<int> observed;
  QObject::connect(&panel, &SimulationSession::observed, [&](const ink::FusedHeightmap& m, int step) {
    EXPECT_EQ(&m, panel.latestObservation().get());
    observed.push_back(step);
  });
  QStringList messages;
  QObject::connect(&panel, &SimulationSession::message, [&](const QString& m) { messages << m; });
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
  auto* table = view.findChild<QTableWidget*>();
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->rowCount(), 1);
  EXPECT_EQ(table->item(0, 2)->text(), "ok");
  EXPECT_NE(panel.latestObservation()->height, first->height);  // the obstacle moved
  panel.stepWith(a);                                            // the episode is done
  EXPECT_FALSE(panel.busy());
  EXPECT_EQ(observed.size(), 2u);
}

TEST(SimulationPanel, BadActionsFileIsReportedAndKeepsTheOracle) {
  SceneDocument doc;
  SimulationSession panel(&doc);
  QTemporaryDir dir;
  const QString p = dir.filePath("bad.json");
  QFile f(p);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write("{\"actions\": [{\"pick\": {\"x\": 0.1, \"y\": \"no\"}, \"place\": {}}]}");
  f.close();
  EXPECT_FALSE(panel.loadActions(p));
  EXPECT_TRUE(panel.statusIsError());
  EXPECT_TRUE(panel.status().contains("bad.json")) << panel.status().toStdString();
  EXPECT_FALSE(panel.loadActions(dir.filePath("missing.json")));
  EXPECT_EQ(panel.actionsSource(), "the scene's oracle");
}

}  // namespace
}  // namespace ink::widgets
