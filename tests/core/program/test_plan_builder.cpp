// Plan builder: scene + moves -> DrawingPlan by the paper's episode rule, summary, approval.
#include "core/program/plan_builder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "core/planning/episode.h"
#include "core/program/plan_io.h"
#include "core/program/plan_validation.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

namespace {

ink::Scene load(const char* name) {
  return ink::load_scene(std::string(INK_SOURCE_DIR) + "/scenes/" + name);
}

std::vector<ink::PlanStep::Kind> kinds(const ink::DrawingPlan& p) {
  std::vector<ink::PlanStep::Kind> k;
  for (const auto& s : p.steps) k.push_back(s.kind);
  return k;
}

using K = ink::PlanStep::Kind;

TEST(PlanBuilder, InvertedSceneDrawsCircuitAOneStepBeforeTheLastAction) {
  const ink::Scene scene = load("real-world-all-in-one.json");
  ASSERT_TRUE(scene.electrodes.inverted);
  ASSERT_EQ(scene.task.oracle.size(), 3u);
  const ink::PlanBuildResult r = ink::build_plan(scene, scene.task.oracle);
  ASSERT_EQ(r.status, ink::PlanBuildStatus::Ok) << ink::to_string(r.status);
  ASSERT_TRUE(r.circuits[0].feasible) << r.circuits[0].reason;
  ASSERT_TRUE(r.circuits[1].feasible) << r.circuits[1].reason;
  EXPECT_EQ(kinds(r.plan),
            (std::vector<K>{K::PickPlace, K::PickPlace, K::Stroke, K::PickPlace, K::Stroke}));
  EXPECT_EQ(r.stroke_step[0], 2);
  EXPECT_EQ(r.stroke_step[1], 4);
  EXPECT_EQ(r.plan.steps[2].stroke.circuit, "A");
  EXPECT_EQ(r.plan.steps[4].stroke.circuit, "B");
  // Same circuits as the episode rule itself, stroke points = planned path.
  const ink::EpisodeOutcome ep =
      ink::run_episode(scene, scene.task.oracle, ink::PlannerKind::AnyAngle);
  EXPECT_DOUBLE_EQ(r.total_reward, ep.total_reward);
  ASSERT_EQ(r.plan.steps[2].stroke.points.size(), ep.circuits[0].path.size());
  EXPECT_DOUBLE_EQ(r.plan.steps[4].stroke.points.back().y, ep.circuits[1].path.back().y);
  // Each pick grasps the object where it is before the step; place = the oracle's pose.
  for (int k = 0; k < 3; ++k) {
    const auto& pp = r.plan.steps[k < 2 ? k : 3].pick_place;
    EXPECT_EQ(pp.object, scene.task.oracle[k].object);
    EXPECT_DOUBLE_EQ(pp.place.x, scene.task.oracle[k].place.x);
    const ink::Object& o = scene.objects[scene.find_object(pp.object)];
    EXPECT_DOUBLE_EQ(pp.pick.x, o.pose.x);  // objects are moved once each in this scene
    EXPECT_DOUBLE_EQ(pp.pick.yaw, o.pose.yaw);
  }
  // What is built is a valid plan for the two-port rig.
  EXPECT_EQ(ink::format_issues(ink::validate_plan(r.plan)), "");
  EXPECT_GT(ink::make_program(r.plan).lines.size(), 50u);
}

TEST(PlanBuilder, NormalSceneDrawsBothCircuitsAfterAllActions) {
  const ink::Scene scene = load("remove-obstacle.json");
  ASSERT_FALSE(scene.electrodes.inverted);
  ink::PlanBuilderOptions o;
  o.draw_speed = 0.015;
  o.flow = 0.7;
  const ink::PlanBuildResult r = ink::build_plan(scene, scene.task.oracle, o);
  ASSERT_EQ(r.status, ink::PlanBuildStatus::Ok);
  EXPECT_EQ(kinds(r.plan), (std::vector<K>{K::PickPlace, K::Stroke, K::Stroke}));
  EXPECT_EQ(r.stroke_step[0], 1);
  EXPECT_EQ(r.stroke_step[1], 2);
  EXPECT_DOUBLE_EQ(r.plan.steps[1].stroke.speed, 0.015);
  EXPECT_DOUBLE_EQ(r.plan.steps[2].stroke.flow, 0.7);
  EXPECT_EQ(ink::format_issues(ink::validate_plan(r.plan)), "");
}

TEST(PlanBuilder, WithoutActionsABlockedCircuitIsReportedNotDrawn) {
  // The real-world layout before any rearrangement: the obstacles block a circuit.
  const ink::Scene scene = load("real-world-all-in-one.json");
  const ink::PlanBuildResult r = ink::build_plan(scene, {});
  int strokes = 0;
  for (const auto& s : r.plan.steps) strokes += s.kind == K::Stroke;
  ASSERT_FALSE(r.circuits[0].feasible && r.circuits[1].feasible);
  EXPECT_EQ(strokes, int(r.circuits[0].feasible) + int(r.circuits[1].feasible));
  for (int c = 0; c < 2; ++c) {
    if (r.circuits[c].feasible) continue;
    const std::string want = std::string("circuit ") + (c ? "B" : "A") + ": no path";
    bool found = false;
    for (const auto& m : r.messages) found |= m.rfind(want, 0) == 0;
    EXPECT_TRUE(found) << want;
  }
}

TEST(PlanBuilder, ActionListMovesTheObjectUnderThePickRigidly) {
  const ink::Scene scene = load("remove-obstacle.json");
  const ink::Object& o = scene.objects[0];
  // Pick 1 cm off the object's centre along its local x, turn by 90 degrees.
  const double c = std::cos(o.pose.yaw), s = std::sin(o.pose.yaw);
  ink::Action a;
  a.pick = {o.pose.x + 0.01 * c, o.pose.y + 0.01 * s, o.pose.yaw};
  a.place = {0.20, 0.50, o.pose.yaw + M_PI / 2};
  const auto moves = ink::moves_from_actions(scene, {a});
  ASSERT_EQ(moves.size(), 1u);
  EXPECT_EQ(moves[0].object, o.id);
  // The grasp point keeps its place on the object: the centre is 1 cm behind it along the
  // object's new local x (turned by 90 degrees).
  const double yaw = o.pose.yaw + M_PI / 2;
  EXPECT_NEAR(moves[0].place.x, 0.20 - 0.01 * std::cos(yaw), 1e-9);
  EXPECT_NEAR(moves[0].place.y, 0.50 - 0.01 * std::sin(yaw), 1e-9);
  EXPECT_NEAR(std::remainder(moves[0].place.yaw - (o.pose.yaw + M_PI / 2), 2 * M_PI), 0, 1e-9);
}

TEST(PlanBuilder, PickWhereNothingIsThrowsWithTheField) {
  const ink::Scene scene = load("remove-obstacle.json");
  ink::Action a;
  a.pick = {0.05, 0.05, 0};  // an empty table corner
  a.place = {0.2, 0.5, 0};
  try {
    ink::moves_from_actions(scene, {a, a});
    FAIL() << "no error";
  } catch (const ink::Error& e) {
    EXPECT_EQ(e.field(), "actions[0].pick");
  }
}

TEST(PlanBuilder, ActionsFileFormatAndErrors) {
  const auto v = ink::parse_actions(
      R"({"actions": [{"pick": {"x": 0.1, "y": 0.2, "yaw": 0.3},
                        "place": {"x": 0.4, "y": 0.5, "yaw": 0.6}}]})",
      "a.json");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_DOUBLE_EQ(v[0].pick.yaw, 0.3);
  EXPECT_DOUBLE_EQ(v[0].place.y, 0.5);
  EXPECT_EQ(ink::parse_actions("[]", "a.json").size(), 0u);
  try {
    ink::parse_actions(R"([{"pick": {"x": 0.1, "y": 0.2}, "place": {"x": 0, "y": 0, "yaw": 0}}])",
                       "a.json");
    FAIL() << "no error";
  } catch (const ink::Error& e) {
    EXPECT_STREQ(e.what(), "a.json:actions[0].pick.yaw: missing or not a number");
  }
  EXPECT_THROW(ink::parse_actions("{", "a.json"), ink::Error);
}

TEST(PlanBuilder, UnknownObjectAndInvalidSceneAreStatuses) {
  ink::Scene scene = load("remove-obstacle.json");
  ink::OracleAction m;
  m.object = "nope";
  EXPECT_EQ(ink::build_plan(scene, {m}).status, ink::PlanBuildStatus::BadAction);
  scene.objects[0].size.x = -1;
  const auto r = ink::build_plan(scene, scene.task.oracle);
  EXPECT_EQ(r.status, ink::PlanBuildStatus::InvalidScene);
  EXPECT_FALSE(r.messages.empty());
  EXPECT_TRUE(r.plan.steps.empty());
}

TEST(PlanBuilder, CancelledBeforePlanning) {
  const ink::Scene scene = load("remove-obstacle.json");
  ink::CancelToken t;
  t.cancel();
  EXPECT_EQ(ink::build_plan(scene, scene.task.oracle, {}, &t).status,
            ink::PlanBuildStatus::Cancelled);
}

TEST(PlanDuration, SegmentsOverTheirSpeedsPlusFixedTimes) {
  ink::MachineProgram p;
  p.lines = {{ink::Device::Arm, "G21 G90", -1},
             {ink::Device::Arm, "G0 X0.000 Y0.000", 0},
             {ink::Device::Arm, "G1 X10.000 F600", 0},
             {ink::Device::Arm, "G0 X110.000", 0},
             {ink::Device::Arm, "M101", 0},
             {ink::Device::Pump, "M3 S500", 0},
             {ink::Device::Arm, "(comment)", 0}};
  ink::DurationModel m;
  m.rapid_speed = 0.1;
  m.gripper_s = 0.5;
  m.pump_switch_s = 0.25;
  // 10 mm at 10 mm/s + 100 mm at 100 mm/s + gripper + pump.
  EXPECT_NEAR(ink::estimate_duration(p, m), 1.0 + 1.0 + 0.5 + 0.25, 1e-9);
}

TEST(PlanSummary, StrokeFiguresFromTheInkParameters) {
  const ink::Scene scene = load("remove-obstacle.json");
  const ink::PlanBuildResult r = ink::build_plan(scene, scene.task.oracle);
  const ink::PlanSummary s = ink::summarize_plan(r.plan);
  ASSERT_EQ(s.steps.size(), r.plan.steps.size());
  EXPECT_TRUE(s.problems.empty()) << s.problems.front().field << ": " << s.problems.front().reason;
  EXPECT_EQ(s.hash, ink::plan_hash(r.plan));
  const ink::StepSummary& a = s.steps[1];
  EXPECT_NEAR(a.length, r.circuits[0].length, 1e-6);
  EXPECT_NEAR(a.resistance, scene.ink.sheet_resistance * a.length / scene.ink.width, 1e-9);
  EXPECT_NEAR(a.ink_volume, a.length * scene.ink.width * scene.ink.wet_thickness, 1e-15);
  EXPECT_NEAR(s.ink_length, s.steps[1].length + s.steps[2].length, 1e-12);
  // The drawing alone takes length / speed; the whole program more.
  EXPECT_GT(a.seconds, a.length / r.plan.steps[1].stroke.speed);
  EXPECT_GT(s.seconds, s.steps[0].seconds + s.steps[1].seconds + s.steps[2].seconds - 1e-9);
  int lines = 0;
  for (const auto& st : s.steps) lines += st.line_count;
  EXPECT_LT(lines, static_cast<int>(s.program.lines.size()));  // + preamble and postamble
  EXPECT_EQ(s.program.lines[static_cast<std::size_t>(s.steps[1].first_line)].step, 1);
}

TEST(PlanSummary, GrblRigRefusesPickPlaceAsAProblem) {
  const ink::Scene scene = load("remove-obstacle.json");
  const ink::PlanBuildResult r = ink::build_plan(scene, scene.task.oracle);
  ink::ProgramOptions po;
  po.rig = ink::RigProfile::Grbl;
  const ink::PlanSummary s = ink::summarize_plan(r.plan, po);
  ASSERT_FALSE(s.problems.empty());
  EXPECT_EQ(s.problems.front().field, "steps[0]");
}

TEST(Approval, ValidUntilThePlanChangesAndSurvivesTheFile) {
  const ink::Scene scene = load("remove-obstacle.json");
  ink::DrawingPlan p = ink::build_plan(scene, scene.task.oracle).plan;
  EXPECT_EQ(ink::approval_state(p), ink::ApprovalState::Unapproved);
  ink::approve_plan(&p, "  Ada  ", "2026-12-16T19:00:00Z");
  EXPECT_EQ(p.approval.by, "Ada");
  EXPECT_EQ(p.approval.at, "2026-12-16T19:00:00Z");
  EXPECT_EQ(p.approval.hash, ink::plan_hash(p));
  EXPECT_EQ(ink::approval_state(p), ink::ApprovalState::Valid);
  const std::string path =
      ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_approved_plan.json";
  ink::save_plan(p, path);
  ink::DrawingPlan q = ink::load_plan(path);
  std::remove(path.c_str());
  EXPECT_EQ(ink::approval_state(q), ink::ApprovalState::Valid);
  EXPECT_EQ(q.approval.by, "Ada");
  q.steps[1].stroke.speed *= 1.01;
  EXPECT_EQ(ink::approval_state(q), ink::ApprovalState::Stale);
  EXPECT_THROW(ink::approve_plan(&q, "   "), ink::Error);
  EXPECT_THROW(ink::approve_plan(&q, "a\nb"), ink::Error);
  ink::approve_plan(&q, "Bob");
  EXPECT_EQ(ink::approval_state(q), ink::ApprovalState::Valid);
  EXPECT_EQ(q.approval.at.size(), 20u);  // YYYY-MM-DDTHH:MM:SSZ
}

}  // namespace

namespace {

TEST(PlanMotion, FollowsTheProgramWithInkAndGripperStates) {
  const ink::Scene scene = load("remove-obstacle.json");
  const ink::PlanBuildResult r = ink::build_plan(scene, scene.task.oracle);
  const ink::MachineProgram prog = ink::make_program(r.plan);
  const auto keys = ink::plan_motion(prog);
  ASSERT_GT(keys.size(), 10u);
  EXPECT_NEAR(keys.back().t, ink::estimate_duration(prog), 1e-9);
  int max_ink[3] = {0, 0, 0};
  bool closed_outside_pick = false, closed_in_pick = false;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const ink::MotionKey& k = keys[i];
    if (i > 0) {
      EXPECT_GE(k.t, keys[i - 1].t);
    }
    if (k.step >= 0) max_ink[k.step] = std::max(max_ink[k.step], k.ink_points);
    if (k.closed) (k.step == 0 ? closed_in_pick : closed_outside_pick) = true;
    if (k.pumping) {
      EXPECT_NE(k.step, 0);
    }
  }
  EXPECT_TRUE(closed_in_pick);
  EXPECT_FALSE(closed_outside_pick);
  EXPECT_EQ(max_ink[0], 0);
  EXPECT_EQ(max_ink[1], int(r.plan.steps[1].stroke.points.size()));
  EXPECT_EQ(max_ink[2], int(r.plan.steps[2].stroke.points.size()));
  // While pumping the tool is on the stroke's points.
  for (const auto& k : keys) {
    if (!k.pumping || k.step != 1 || k.ink_points < 1) continue;
    const ink::Vec3& p = r.plan.steps[1].stroke.points[std::size_t(k.ink_points - 1)];
    EXPECT_NEAR(k.tool.x, p.x, 1e-6);  // G-code keeps 1 um
    EXPECT_NEAR(k.tool.z, p.z, 1e-6);
  }
}

}  // namespace
