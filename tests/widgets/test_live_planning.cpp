// Live planning: dragging an obstacle across circuit A's straight line (synthesized mouse
// events) changes the drawn path and the reward; only the newest request's result is drawn.
#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTest>

#include "tests/widgets/widget_test_util.h"
#include "widgets/live_planner.h"
#include "widgets/scene_editor.h"

namespace ink::widgets {
namespace {

ink::Scene one_box_scene() {
  ink::Scene s = ink::make_empty_scene(false);
  s.name = "live-planning-test";
  ink::Object box;
  box.id = "box1";
  box.pose = {0.40, 0.30, 0};
  box.size = {0.06, 0.12, 0.05};  // clear of both straight lines (y = 0.2, 0.4) at y = 0.3
  s.objects.push_back(box);
  return s;
}

TEST(LivePlanning, DraggingAnObstacleAcrossCircuitAChangesPathAndReward) {
  SceneDocument doc;
  doc.reset(one_box_scene(), QString());
  LivePlanner planner;
  SceneEditor editor(&doc, &planner);
  editor.resize(1000, 760);
  editor.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&editor));
  editor.view()->fitWorkspace();
  planner.setDocument(&doc);
  auto current = [&] {
    return planner.latest().planned && planner.latest().revision == doc.revision();
  };
  ASSERT_TRUE(test::wait_until(current));
  const ink::CircuitPlan a0 = planner.latest().plan.circuits[0];
  ASSERT_TRUE(a0.feasible) << a0.reason;
  const std::vector<ink::Vec3> drawn0 = editor.view()->drawnPath(ink::CircuitId::A);
  ASSERT_GE(drawn0.size(), 2u);
  // A runs straight between robot+ and power+ when nothing is in the way.
  const ink::Vec2 ta = ink::electrode_tip(
      doc.scene().electrode(ink::Side::Robot, ink::Polarity::Positive), doc.scene().workspace);
  const ink::Vec2 tb = ink::electrode_tip(
      doc.scene().electrode(ink::Side::Power, ink::Polarity::Positive), doc.scene().workspace);
  EXPECT_GT(a0.reward, 0.99);
  const double lineY = (ta.y + tb.y) / 2;

  // Drag the box onto A's line with the mouse, re-planning while it moves.
  const int commands = doc.undoStack()->count();
  QWidget* port = editor.view()->viewport();
  const QPoint from = editor.view()->viewportPoint(0.40, 0.30);
  const QPoint to = editor.view()->viewportPoint(0.40, lineY);
  QTest::mousePress(port, Qt::LeftButton, Qt::NoModifier, from);
  for (int k = 1; k <= 20; ++k) {
    test::drag_move(port, from + (to - from) * k / 20);
    QTest::qWait(10);
  }
  QTest::mouseRelease(port, Qt::LeftButton, Qt::NoModifier, to);
  EXPECT_EQ(doc.undoStack()->count(), commands + 1);
  EXPECT_NEAR(doc.scene().objects[0].pose.y, lineY, 0.003);

  ASSERT_TRUE(test::wait_until(current));
  const ink::CircuitPlan a1 = planner.latest().plan.circuits[0];
  ASSERT_TRUE(a1.feasible) << a1.reason;
  EXPECT_GT(a1.length, a0.length + 0.005);  // the detour around the box
  EXPECT_LT(a1.reward, a0.reward - 0.005);
  double off = 0;
  for (const auto& p : a1.path) off = std::max(off, std::abs(p.y - lineY));
  EXPECT_GT(off, 0.06);  // passes beyond the box's half-width
  const std::vector<ink::Vec3> drawn1 = editor.view()->drawnPath(ink::CircuitId::A);
  ASSERT_EQ(drawn1.size(), a1.path.size());
  bool differs = drawn1.size() != drawn0.size();
  for (std::size_t i = 0; !differs && i < drawn1.size(); ++i)
    differs =
        std::abs(drawn1[i].y - drawn0[i].y) > 1e-6 || std::abs(drawn1[i].x - drawn0[i].x) > 1e-6;
  EXPECT_TRUE(differs);
  // The path keeps out of the box's footprint.
  for (const auto& p : a1.path)
    EXPECT_LT(ink::object_height_at(doc.scene().objects[0], {p.x, p.y}), 0);
  EXPECT_TRUE(editor.summary().contains("total reward"));
}

TEST(LivePlanning, OnlyTheNewestRequestIsDelivered) {
  LivePlanner planner;
  QSignalSpy spy(&planner, &LivePlanner::planned);
  ink::Scene s = one_box_scene();
  quint64 last = 0;
  for (int k = 0; k < 6; ++k) {
    s.objects[0].pose.x = 0.2 + 0.05 * k;
    last = planner.request(s, k, ink::PlannerKind::AnyAngle, false);
  }
  ASSERT_TRUE(test::wait_until([&] { return !planner.busy() && spy.count() > 0; }));
  QTest::qWait(50);
  ASSERT_GE(spy.count(), 1);
  EXPECT_LE(spy.count(), 6);
  for (int i = 0; i < spy.count(); ++i) {
    const auto o = spy.at(i).at(0).value<PlanOutcome>();
    EXPECT_EQ(o.request, last);  // stale results are dropped, not drawn
  }
  EXPECT_EQ(planner.latest().request, last);
  EXPECT_EQ(planner.latest().revision, 5u);
  EXPECT_TRUE(planner.latest().planned);
}

TEST(LivePlanning, PlanAfterOracleFollowsThePaperEpisodeRule) {
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("real-world-all-in-one.json")), QString());
  LivePlanner planner;
  planner.setDocument(&doc);
  ASSERT_TRUE(test::wait_until([&] { return planner.latest().planned; }));
  const double before = planner.latest().plan.total_reward;
  planner.setAfterOracle(true);
  ASSERT_TRUE(
      test::wait_until([&] { return planner.latest().planned && planner.latest().afterOracle; }));
  const PlanOutcome o = planner.latest();
  const ink::EpisodeOutcome direct =
      ink::run_episode(doc.scene(), doc.scene().task.oracle, ink::PlannerKind::AnyAngle);
  EXPECT_DOUBLE_EQ(o.plan.total_reward, direct.total_reward);
  EXPECT_GT(o.plan.total_reward, before);
  EXPECT_TRUE(o.plan.circuits[0].feasible && o.plan.circuits[1].feasible);
}

TEST(LivePlanning, ABlockedCircuitSaysWhatCutsItAndWhatFixesIt) {
  SceneDocument doc;
  doc.reset(ink::load_scene(test::scene_file("remove-obstacle.json")), QString());
  LivePlanner planner;
  planner.setDocument(&doc);
  ASSERT_TRUE(test::wait_until([&] { return planner.latest().planned; }));
  const PlanOutcome& o = planner.latest();
  ASSERT_FALSE(o.plan.circuits[1].feasible);
  ASSERT_EQ(o.diagnosis[1].blocked_by.size(), 1u);
  const QString p = plan_problems(o);
  EXPECT_TRUE(p.contains("cut by obstacle1 at (")) << p.toStdString();
  EXPECT_TRUE(p.contains("remove obstacle1 (to the waste zone")) << p.toStdString();
  EXPECT_TRUE(p.contains("would make it feasible (reward 0.50 \u2192 1.00)")) << p.toStdString();
}

}  // namespace
}  // namespace ink::widgets
