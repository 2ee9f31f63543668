// The heaviest plans within the documented limits are handled (parsed, validated, hashed and
// turned into G-code, as `inkctl send --print` does) and finish; the time is reported by
// bench_program, not asserted here.
#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "core/program/gcode_writer.h"
#include "core/program/plan_builder.h"
#include "core/program/plan_io.h"
#include "core/program/scene_replay.h"
#include "core/program/plan_validation.h"
#include "core/terrain/terrain.h"
#include "tests/core/program/worst_plans.h"

namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void handle(const std::string& text) {
  const auto t0 = std::chrono::steady_clock::now();
  const ink::DrawingPlan plan = ink::parse_plan(text, "worst.json");
  const double t_parse = since(t0);
  const auto issues = ink::validate_plan(plan);
  const double t_valid = since(t0);
  EXPECT_LE(issues.size(), ink::kMaxPlanIssues + 1);
  const ink::MachineProgram prog = ink::make_program(plan);
  const double t_prog = since(t0);
  EXPECT_EQ(prog.plan_hash, ink::plan_hash(plan));
  EXPECT_GT(prog.lines.size(), plan.steps.size());
  std::printf(
      "%zu bytes, %zu steps, %zu issues, %zu lines: parse %.2f, validate %.2f, program "
      "%.2f, total %.2f s\n",
      text.size(), plan.steps.size(), issues.size(), prog.lines.size(), t_parse, t_valid - t_parse,
      t_prog - t_valid, since(t0));
}

TEST(PlanLimits, TenThousandMovesOverAThousandObjects) {
  handle(inktest::worst_plan_text(inktest::Worst::Moves));
}

TEST(PlanLimits, AllStrokePointsAndLengthOnTheLargestWorkspaceUnderOverlappingObjects) {
  handle(inktest::worst_plan_text(inktest::Worst::Strokes));
}

void build(inktest::Worst w) {
  // `inkctl program --actions`: the worst plans' moves (10,000 actions, the actions file limit)
  // on their scenes, through moves_from_actions and build_plan (each move rests the object on
  // what lies under it, then the circuits are planned on the final scene).
  const ink::DrawingPlan worst = ink::parse_plan(inktest::worst_plan_text(w), "worst.json");
  std::vector<ink::Action> actions;
  {
    ink::SceneReplay ps(worst.scene);
    for (const ink::PlanStep& st : worst.steps) {
      if (st.kind != ink::PlanStep::Kind::PickPlace) continue;
      const ink::Object& o = ps.scene().objects[ps.find(st.pick_place.object)];
      ink::Action a;
      a.object = st.pick_place.object;
      a.pick = o.pose;
      a.place = st.pick_place.place;
      actions.push_back(a);
      ps.apply(st);
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto moves = ink::moves_from_actions(worst.scene, actions);
  const double t_moves = since(t0);
  const ink::PlanBuildResult r = ink::build_plan(worst.scene, moves, {});
  EXPECT_NE(r.status, ink::PlanBuildStatus::BadAction);
  EXPECT_NE(r.status, ink::PlanBuildStatus::InvalidScene);
  std::printf("%zu actions on %zu objects: moves %.2f s, build_plan %.2f s (status %d)\n",
              actions.size(), worst.scene.objects.size(), t_moves, since(t0) - t_moves,
              static_cast<int>(r.status));
}

TEST(PlanLimits, TenThousandActionsOverAThousandObjectsMakeAPlan) { build(inktest::Worst::Moves); }

TEST(PlanLimits, FiveThousandActionsUnderAThousandOverlappingObjectsMakeAPlan) {
  build(inktest::Worst::Strokes);
}

TEST(PlanLimits, StrokesBeyondTheLengthLimitAreRefused) {
  ink::DrawingPlan p;
  p.scene = ink::make_empty_scene(false);
  ink::PlanStep s;
  s.kind = ink::PlanStep::Kind::Stroke;
  s.stroke.speed = 0.01;
  s.stroke.flow = 0.5;
  s.stroke.points = {{0.1, 0.1, 0}, {0.7, 0.5, 0}};
  for (int i = 0; i < 300; ++i) p.steps.push_back(s);  // 300 x 0.72 m = 216 m
  try {
    ink::parse_plan(ink::serialize_plan(p), "long.json");
    FAIL();
  } catch (const ink::Error& e) {
    EXPECT_NE(std::string(e.what()).find("strokes longer than 200"), std::string::npos) << e.what();
  }
}

// The incremental scene answers what rebuilding the scene and its terrain would.
TEST(SceneReplay, MatchesRebuildingTheSceneAndItsTerrainAfterEveryMove) {
  ink::DrawingPlan plan;
  plan.scene = ink::make_empty_scene(false);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.05, 0.75), uy(0.05, 0.55), ua(0, 6.28);
  for (int i = 0; i < 12; ++i) {
    ink::Object o = i % 3 == 2
                        ? ink::make_ramp("r" + std::to_string(i), {ux(rng), uy(rng), ua(rng)}, 0.06,
                                         0.012, 0.05, 0.045)
                        : ink::Object{};
    if (i % 3 != 2) {
      o.id = "o" + std::to_string(i);
      o.kind = i % 3 == 0 ? ink::ObjectKind::Cuboid : ink::ObjectKind::Prism;
      o.pose = {ux(rng), uy(rng), ua(rng)};
      o.size = {0.05, 0.07, 0.02 + 0.01 * i};
    }
    plan.scene.objects.push_back(o);
  }
  for (int i = 0; i < 30; ++i) {
    ink::PlanStep s;
    s.kind = ink::PlanStep::Kind::PickPlace;
    s.pick_place.object = plan.scene.objects[static_cast<std::size_t>(i * 7 % 12)].id;
    s.pick_place.place = {ux(rng), uy(rng), ua(rng)};
    plan.steps.push_back(s);
  }
  ink::SceneReplay scene(plan.scene);
  for (std::size_t step = 0; step <= plan.steps.size(); ++step) {
    const ink::Scene want = ink::scene_before_step(plan, step);
    const ink::Terrain ter = ink::build_terrain(want);
    for (std::size_t k = 0; k < want.objects.size(); ++k)
      ASSERT_DOUBLE_EQ(scene.scene().objects[k].z, want.objects[k].z) << step << " " << k;
    for (int j = 0; j < 400; ++j) {
      const ink::Vec2 p{0.8 * (j % 20 + 0.37) / 20.0 + 0.001 * (step % 3),
                        0.6 * (j / 20 + 0.61) / 20.0};
      ASSERT_DOUBLE_EQ(scene.terrain_height_at(p), ter.height_at(p)) << step << " " << j;
    }
    if (step < plan.steps.size()) scene.apply(plan.steps[step]);
  }
}

}  // namespace
