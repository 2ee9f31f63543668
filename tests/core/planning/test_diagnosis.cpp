// Why a circuit is infeasible and what single move fixes it (core/planning/diagnosis.h): on
// every shipped task scene the cut names what the task is about and its suggestion, applied
// and re-planned, fixes it; on generated scenes of every task each suggestion's predicted
// reward is what re-planning the changed scene gives.
#include <gtest/gtest.h>

#include <cmath>

#include "core/planning/diagnosis.h"
#include "core/planning/episode.h"
#include "core/scene/geometry2d.h"
#include "core/scene/scene_io.h"
#include "core/scene/task_generator.h"

namespace ink {
namespace {

Scene shipped(const std::string& name) {
  return load_scene(std::string(INK_SOURCE_DIR) + "/scenes/" + name + ".json");
}

bool names(const CircuitDiagnosis& d, BlockingItem::Kind kind, const std::string& id = "") {
  for (const auto& b : d.blocked_by)
    if (b.kind == kind && (id.empty() || b.id == id)) return true;
  return false;
}

/// The suggestion re-planned: the reward it predicted and the circuit feasible as it said.
void expect_prediction_holds(const Scene& s, const ScenePlan& p, const CircuitDiagnosis& d) {
  for (const Suggestion& sg : d.suggestions) {
    const ScenePlan after = plan_scene(apply_suggestion(s, p, d.circuit, sg), PlannerKind::AnyAngle);
    EXPECT_NEAR(after.total_reward, sg.reward_after, 1e-9) << sg.text();
    EXPECT_EQ(after.circuits[static_cast<int>(d.circuit)].feasible, sg.feasible_after) << sg.text();
    EXPECT_DOUBLE_EQ(sg.reward_before, p.total_reward);
  }
}

struct Shipped {
  ScenePlan plan;
  std::array<CircuitDiagnosis, 2> why;
};

Shipped diagnose(const Scene& s) {
  Shipped r;
  r.plan = plan_scene(s, PlannerKind::AnyAngle);
  r.why = diagnose_scene(s, r.plan, PlannerKind::AnyAngle);
  return r;
}

TEST(Diagnosis, ObstacleOnThePowerElectrodeIsNamedAndRemovingItFixesB) {
  const Scene s = shipped("remove-obstacle");
  const Shipped r = diagnose(s);
  const CircuitDiagnosis& b = r.why[1];
  ASSERT_FALSE(b.feasible);
  ASSERT_EQ(b.blocked_by.size(), 1u);
  EXPECT_EQ(b.blocked_by[0].kind, BlockingItem::Kind::Object);
  EXPECT_EQ(b.blocked_by[0].id, s.task.oracle[0].object);
  ASSERT_TRUE(b.has_cut);
  // The cut is the covered contact: on B's power electrode.
  const Electrode& e = s.electrode(Side::Power, Polarity::Negative);
  EXPECT_LT(std::hypot(b.cut.x - e.center.x, b.cut.y - e.center.y), e.length);
  ASSERT_FALSE(b.suggestions.empty());
  EXPECT_EQ(b.suggestions[0].kind, Suggestion::Kind::RemoveObject);
  EXPECT_TRUE(b.suggestions[0].feasible_after);
  EXPECT_GT(b.suggestions[0].reward_after, 0.95);
  EXPECT_NE(b.suggestions[0].text().find("remove " + s.task.oracle[0].object), std::string::npos);
  expect_prediction_holds(s, r.plan, b);
  EXPECT_TRUE(r.why[0].feasible);
  EXPECT_TRUE(r.why[0].suggestions.empty());  // A runs straight: nothing to gain
}

TEST(Diagnosis, ForbiddenZonesAreTheCutAndARampBridgesThem) {
  const Scene s = shipped("bridge-forbidden-zones");
  const Shipped r = diagnose(s);
  const CircuitDiagnosis& b = r.why[1];
  ASSERT_FALSE(b.feasible);
  EXPECT_TRUE(names(b, BlockingItem::Kind::Zone));
  ASSERT_FALSE(b.suggestions.empty());
  EXPECT_EQ(b.suggestions[0].kind, Suggestion::Kind::RampOverZone);
  EXPECT_TRUE(b.suggestions[0].feasible_after);
  EXPECT_FALSE(b.suggestions[0].object.empty());  // the scene's own ramp
  expect_prediction_holds(s, r.plan, b);
  // A makes a detour round its zone: a ramp across it raises the total.
  ASSERT_FALSE(r.why[0].suggestions.empty());
  EXPECT_GT(r.why[0].suggestions[0].reward_after, r.plan.total_reward + 0.01);
  expect_prediction_holds(s, r.plan, r.why[0]);
}

TEST(Diagnosis, CircuitAsInkCutsBAndARampAcrossItFixesIt) {
  for (const char* name : {"draw-above-circuit", "real-world-all-in-one", "all-in-one"}) {
    const Scene s = shipped(name);
    const Shipped r = diagnose(s);
    const CircuitDiagnosis& b = r.why[1];
    ASSERT_FALSE(b.feasible) << name;
    EXPECT_TRUE(names(b, BlockingItem::Kind::Ink, "A")) << name;
    EXPECT_FALSE(names(b, BlockingItem::Kind::Electrode)) << name;  // fixed parts not listed
    ASSERT_TRUE(b.has_cut);
    // The cut's narrowest place lies on A's ink.
    double near = 1e9;
    const auto& path = r.plan.circuits[0].path;
    for (std::size_t k = 1; k < path.size(); ++k)
      near = std::min(near, distance_to_segment(b.cut, {path[k - 1].x, path[k - 1].y},
                                                {path[k].x, path[k].y}));
    EXPECT_LT(near, 0.012) << name;
    ASSERT_FALSE(b.suggestions.empty()) << name;
    EXPECT_EQ(b.suggestions[0].kind, Suggestion::Kind::RampOverInk) << name;
    EXPECT_TRUE(b.suggestions[0].feasible_after) << name;
    EXPECT_GT(b.suggestions[0].reward_after, 0.95) << name;
    expect_prediction_holds(s, r.plan, b);
  }
}

TEST(Diagnosis, ADetourRoundAZoneGetsTheRampThatRemovesIt) {
  const Scene s = shipped("bridge-forbidden-zone");
  const Shipped r = diagnose(s);
  ASSERT_TRUE(r.why[0].feasible);
  ASSERT_TRUE(r.why[1].feasible);
  const CircuitDiagnosis& a = r.plan.circuits[0].reward < r.plan.circuits[1].reward ? r.why[0] : r.why[1];
  ASSERT_FALSE(a.suggestions.empty());
  EXPECT_EQ(a.suggestions[0].kind, Suggestion::Kind::RampOverZone);
  EXPECT_GT(a.suggestions[0].reward_after, 0.99);  // about 1.00 instead of the detour's 0.93
  EXPECT_TRUE(a.blocked_by.empty());
  expect_prediction_holds(s, r.plan, a);
}

TEST(Diagnosis, GeneratedScenesOfEveryTaskGetSuggestionsThatHold) {
  const EpisodeScorer scorer = [](const Scene& sc, const std::vector<OracleAction>& a) {
    return run_episode(sc, a, PlannerKind::AnyAngle).total_reward;
  };
  for (const std::string& task : paper_task_names()) {
    int infeasible = 0, fixed = 0;
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const Scene s = generate_task(task, seed, scorer).scene;
      const Shipped r = diagnose(s);
      for (const CircuitDiagnosis& d : r.why) {
        if (!d.feasible) {
          ++infeasible;
          EXPECT_FALSE(d.blocked_by.empty()) << task << " seed " << seed;
          EXPECT_TRUE(d.has_cut) << task << " seed " << seed;
          EXPECT_EQ(d.no_single_move, d.suggestions.empty());
          fixed += !d.suggestions.empty() && d.suggestions[0].feasible_after;
        }
        expect_prediction_holds(s, r.plan, d);
      }
    }
    std::printf("%s: %d infeasible circuits, %d fixed by one move\n", task.c_str(), infeasible,
                fixed);
    // Every task's scenes start with at least one circuit cut off or detouring; one move fixes
    // the one-object tasks.
    if (task == "remove-obstacle" || task == "bridge-forbidden-zones" ||
        task == "draw-above-circuit") {
      EXPECT_EQ(fixed, infeasible) << task;
    }
  }
}

}  // namespace
}  // namespace ink
