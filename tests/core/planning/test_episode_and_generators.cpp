// The paper's episode rule on the spec, and the seven task generators (determinism, counts,
// solvable by their oracle, and needing it).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/planning/episode.h"
#include "core/scene/scene_io.h"
#include "core/scene/task_generator.h"
#include "core/terrain/terrain.h"

namespace ink {
namespace {

constexpr double kPi = 3.14159265358979323846;

EpisodeScorer scorer() {
  return [](const Scene& s, const std::vector<OracleAction>& a) {
    return run_episode(s, a, PlannerKind::AnyAngle).total_reward;
  };
}

TEST(Episode, InvertedElectrodesDrawAOneStepBeforeTheLastAction) {
  Scene s = make_empty_scene(true);
  s.objects = {make_ramp("ramp", {0.60, 0.08, 0}, 0.06, 0.012, 0.05, 0.045)};
  const std::vector<OracleAction> put{{"ramp", {0.40, 0.30, kPi / 2}}};
  const EpisodeOutcome e = run_episode(s, put, PlannerKind::AnyAngle);
  // A was drawn before the ramp arrived: straight on the table, under the deck now.
  ASSERT_TRUE(e.circuits[0].feasible);
  EXPECT_NEAR(e.circuits[0].length, e.circuits[0].mincost, 2e-4);  // 0.5 mm bars: < 0.2 mm more
  ASSERT_TRUE(e.circuits[1].feasible) << e.circuits[1].reason;
  EXPECT_GT(e.total_reward, 0.9);
  EXPECT_EQ(e.final_scene.strokes.size(), 2u);
  EXPECT_DOUBLE_EQ(e.final_scene.objects[0].pose.x, 0.40);
  EXPECT_TRUE(s.strokes.empty());  // the input spec is never edited
  // Without the action B cannot cross A.
  EXPECT_FALSE(run_episode(s, {}, PlannerKind::AnyAngle).circuits[1].feasible);
  // The layouts each circuit was planned on: A's before the ramp arrived, B's after it with
  // A's ink (once, not twice); replanning each circuit on its layout gives its path back.
  EXPECT_DOUBLE_EQ(e.planned_on[0].objects[0].pose.x, 0.60);
  EXPECT_TRUE(e.planned_on[0].strokes.empty());
  EXPECT_DOUBLE_EQ(e.planned_on[1].objects[0].pose.x, 0.40);
  ASSERT_EQ(e.planned_on[1].strokes.size(), 1u);
  EXPECT_EQ(e.planned_on[1].strokes[0].circuit, CircuitId::A);
  for (int k = 0; k < 2; ++k) {
    const Terrain t = build_terrain(e.planned_on[k]);
    const CircuitPlan again =
        plan_circuit(e.planned_on[k], t, static_cast<CircuitId>(k), PlannerKind::AnyAngle);
    EXPECT_NEAR(again.length, e.circuits[k].length, 1e-9) << k;
  }
}

TEST(Episode, CircuitCostMapIsTheMapEachCircuitIsPlannedOn) {
  // B's cost map carries A's planned ink (its pixels blocked or near for B), A's does not;
  // both circuits' paths run on free pixels of their own map.
  const Scene shipped = load_scene(std::string(INK_SOURCE_DIR) + "/scenes/remove-obstacle.json");
  const Scene s = apply_action(shipped, shipped.task.oracle.at(0));  // both circuits feasible
  const ScenePlan plan = plan_scene(s, PlannerKind::AnyAngle);
  ASSERT_TRUE(plan.circuits[0].feasible && plan.circuits[1].feasible);
  const CostMap a = circuit_cost_map(s, plan, CircuitId::A);
  const CostMap b = circuit_cost_map(s, plan, CircuitId::B);
  const Terrain with_a = build_terrain(circuit_scene(s, plan, CircuitId::B));
  int ink = 0, differ = 0;
  for (int i = 0; i < with_a.size(); ++i)
    if (!std::isnan(with_a.ink_z[0][i])) {
      ++ink;
      differ += a.free(i) != b.free(i);
    }
  EXPECT_GT(ink, 50);
  EXPECT_GT(differ, ink / 2);
  const CostMap plain(s, build_terrain(s), CircuitId::A);
  EXPECT_EQ(a.free_mask(), plain.free_mask());
  for (int k = 0; k < 2; ++k) {
    const CostMap& m = k == 0 ? a : b;
    int blocked = 0;
    const auto& path = plan.circuits[k].path;
    for (std::size_t j = 1; j + 1 < path.size(); ++j)
      blocked += !m.free(static_cast<int>(path[j].x / with_a.resolution()),
                         static_cast<int>(path[j].y / with_a.resolution()));
    EXPECT_EQ(blocked, 0) << k;
  }
}

TEST(Episode, PlacedObjectRestsOnWhatIsBelow) {
  Scene s = make_empty_scene(false);
  Object a;
  a.id = "a";
  a.pose = {0.3, 0.1, 0};
  a.size = {0.06, 0.06, 0.03};
  Object b = a;
  b.id = "b";
  b.pose = {0.5, 0.1, 0};
  s.objects = {a, b};
  const Scene out = apply_action(s, {"b", {0.3, 0.1, 0}});
  EXPECT_NEAR(out.objects[1].z, 0.03, 1e-6);
  EXPECT_THROW(apply_action(s, {"zz", {0.3, 0.1, 0}}), std::invalid_argument);
}

/// support_height() as it was first written: the terrain of the rest of the scene over the
/// whole raster, the highest object pixel under the footprint.
double support_by_terrain(const Scene& scene, int idx) {
  Scene rest = scene;
  const Object o = rest.objects[static_cast<std::size_t>(idx)];
  rest.objects.erase(rest.objects.begin() + idx);
  rest.strokes.clear();
  const Terrain t = build_terrain(rest);
  double z = 0;
  for (int r = 0; r < t.rows(); ++r)
    for (int c = 0; c < t.cols(); ++c) {
      const int i = t.index(c, r);
      if (t.object[i] >= 0 && object_height_at(o, t.center(c, r)) >= 0)
        z = std::max(z, double(t.height[i]));
    }
  return z;
}

TEST(Episode, SupportHeightIsWhatTheTerrainOfTheRestShows) {
  // Seeded piles of cuboids, prisms and ramps, some resting on others, over the electrode bars
  // and past the table's edge: the footprint-only search gives exactly the raster's answer.
  std::mt19937_64 rng(77);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  int compared = 0, raised = 0;
  for (int scene = 0; scene < 12; ++scene) {
    Scene s = make_empty_scene(scene % 2 == 1);
    for (int k = 0; k < 25; ++k) {
      Object o;
      o.id = "o" + std::to_string(k);
      const int kind = k % 3;
      o.kind = kind == 0 ? ObjectKind::Cuboid : kind == 1 ? ObjectKind::Prism : ObjectKind::Ramp;
      o.pose = {uni(-0.02, 0.82), uni(-0.02, 0.62), uni(-kPi, kPi)};
      o.size = {uni(0.01, 0.15), uni(0.01, 0.08), uni(0.002, 0.05)};
      if (o.kind == ObjectKind::Ramp) {
        o.deck_length = uni(0.01, 0.06);
        o.slope_length = uni(0.01, 0.05);
        o.size.x = 0;
      }
      o.z = k % 4 == 3 ? uni(0.0, 0.04) : 0.0;
      s.objects.push_back(o);
    }
    for (int idx = 0; idx < static_cast<int>(s.objects.size()); ++idx) {
      const double want = support_by_terrain(s, idx), got = support_height(s, idx);
      EXPECT_EQ(got, want) << "scene " << scene << " object " << idx;
      ++compared;
      raised += want > 0;
    }
  }
  EXPECT_GT(raised, compared / 4);  // the piles do stack
}

struct Expect {
  const char* task;
  int obstacles, ramps, zones;
  bool inverted;
};

const Expect kTasks[] = {{"remove-obstacle", 1, 0, 0, false},
                         {"remove-obstacles", 3, 0, 0, false},
                         {"bridge-forbidden-zone", 0, 1, 1, false},
                         {"bridge-forbidden-zones", 0, 2, 2, false},
                         {"draw-above-circuit", 0, 1, 0, true},
                         {"remove-obstacle+bridge-forbidden-zone", 1, 1, 1, false},
                         {"all-in-one", 2, 1, 1, true}};

TEST(Generators, SameSeedSameSceneOtherSeedOtherScene) {
  for (const auto& t : kTasks) {
    const std::string a = serialize_scene(generate_task(t.task, 7, scorer()).scene);
    const std::string b = serialize_scene(generate_task(t.task, 7, scorer()).scene);
    const std::string c = serialize_scene(generate_task(t.task, 8, scorer()).scene);
    EXPECT_EQ(a, b) << t.task;
    EXPECT_NE(a, c) << t.task;
  }
}

TEST(Generators, CountsSolvabilityAndNeedOverManySeeds) {
  for (const auto& t : kTasks) {
    for (std::uint64_t seed = 1; seed <= 15; ++seed) {
      const GeneratedTask g = generate_task(t.task, seed, scorer());
      const Scene& s = g.scene;
      EXPECT_TRUE(validate_scene(s).empty()) << t.task << " " << seed;
      int obstacles = 0, ramps = 0;
      for (const auto& o : s.objects) (o.kind == ObjectKind::Ramp ? ramps : obstacles)++;
      EXPECT_EQ(obstacles, t.obstacles) << t.task;
      EXPECT_EQ(ramps, t.ramps) << t.task;
      EXPECT_EQ(static_cast<int>(s.zones.size()), t.zones) << t.task;
      EXPECT_EQ(s.electrodes.inverted, t.inverted) << t.task;
      EXPECT_EQ(s.episode_steps(), t.obstacles + t.ramps) << t.task;
      ASSERT_EQ(static_cast<int>(s.task.oracle.size()), s.episode_steps()) << t.task;
      // The arm picks every object the oracle moves and places it straight down: its pose and
      // its place lie within the grasp reach (outside it a tilted gripper jams a fingertip
      // into the table beside a low ramp: draw-above-circuit seed 10 parked its ramp 0.17 m
      // from the base and scored 0.5 in the simulation).
      for (const auto& a : s.task.oracle) {
        const Object& o = s.objects[s.find_object(a.object)];
        EXPECT_TRUE(within_grasp_reach(s.robot, {o.pose.x, o.pose.y}))
            << t.task << " seed " << seed << " " << o.id << " at " << o.pose.x << ", " << o.pose.y;
        EXPECT_TRUE(within_grasp_reach(s.robot, {a.place.x, a.place.y}))
            << t.task << " seed " << seed << " " << o.id << " placed at " << a.place.x << ", "
            << a.place.y;
      }
      // Each pick, in the oracle's order, leaves the open fingers room beside what still
      // stands (all-in-one seeds 5 and 7 put the prism's first pick beside the taller cuboid).
      Scene now = s;
      for (const auto& a : s.task.oracle) {
        const int i = now.find_object(a.object);
        EXPECT_EQ(pick_finger_blocker(now, i, oracle_pick(now.objects[i])), -1)
            << t.task << " seed " << seed << " " << a.object;
        now.objects[i].pose = a.place;
      }
      // Re-score independently of the generator: solvable by the oracle, and needing it.
      const double after = run_episode(s, s.task.oracle, PlannerKind::AnyAngle).total_reward;
      const double before = run_episode(s, {}, PlannerKind::AnyAngle).total_reward;
      EXPECT_GE(after, 0.9) << t.task << " seed " << seed;
      EXPECT_LE(before, after - 0.05) << t.task << " seed " << seed;
      // Obstacles end in the waste zone.
      const Scene done = run_episode(s, s.task.oracle, PlannerKind::AnyAngle).final_scene;
      for (const auto& o : done.objects)
        if (o.kind != ObjectKind::Ramp) {
          EXPECT_GE(o.pose.x, s.waste->min.x);
          EXPECT_LE(o.pose.x, s.waste->max.x);
          EXPECT_GE(o.pose.y, s.waste->min.y);
          EXPECT_LE(o.pose.y, s.waste->max.y);
        }
    }
  }
}

TEST(Generators, OraclePicksLeaveRoomForTheOpenFingers) {
  // A 31 mm box, 50 mm across x: the oracle closes the fingers across x, tips 50 mm either side.
  Scene s = make_empty_scene(false);
  Object box;
  box.id = "box";
  box.kind = ObjectKind::Cuboid;
  box.pose = {0.40, 0.30, 0.0};
  box.size = {0.05, 0.13, 0.031};
  const Pose2 pick = oracle_pick(box);
  EXPECT_DOUBLE_EQ(pick.x, 0.40);
  EXPECT_NEAR(std::cos(pick.yaw), 0.0, 1e-12);
  s.objects = {box};
  EXPECT_EQ(pick_finger_blocker(s, 0, pick), -1);
  // A taller neighbour 22 mm away along x: one fingertip (x = 0.45) lands on it.
  Object other = box;
  other.id = "other";
  other.pose.x = 0.40 + 0.025 + 0.022 + 0.025;
  other.size.z = 0.046;
  s.objects = {box, other};
  EXPECT_EQ(pick_finger_blocker(s, 0, pick), 1);
  // The other's own fingers land on the box, 15 mm lower: its pad still engages.
  EXPECT_EQ(pick_finger_blocker(s, 1, oracle_pick(other)), -1);
  // Lower than the box's top by more than min_engagement + finger_clearance (8 mm): clear.
  s.objects[1].size.z = 0.031 - 0.0085;
  EXPECT_EQ(pick_finger_blocker(s, 0, pick), -1);
  s.objects[1].size.z = 0.031 - 0.0075;
  EXPECT_EQ(pick_finger_blocker(s, 0, pick), 1);
  // Beyond the fingertip (near face at x = 0.451), or beside the box's long side: clear.
  s.objects[1].size.z = 0.046;
  s.objects[1].pose.x = 0.40 + 0.05 + 0.001 + 0.025;
  EXPECT_EQ(pick_finger_blocker(s, 0, pick), -1);
  s.objects[1].pose = {0.40, 0.30 + 0.13 + 0.005, 0.0};
  EXPECT_EQ(pick_finger_blocker(s, 0, pick), -1);
  // The generator orders removals so that such a pair is taken tallest first, or resamples:
  // all-in-one seed 23 had the 31 mm prism 22 mm beside the 46 mm cuboid, picked first.
  const Scene g = generate_task("all-in-one", 23, scorer()).scene;
  Scene now = g;
  for (const auto& a : g.task.oracle) {
    const int i = now.find_object(a.object);
    EXPECT_EQ(pick_finger_blocker(now, i, oracle_pick(now.objects[i])), -1) << a.object;
    now.objects[i].pose = a.place;
  }
}

TEST(Generators, ShippedRealWorldLayoutIsSolvedByItsOracle) {
  const Scene s = load_scene(std::string(INK_SOURCE_DIR) + "/scenes/real-world-all-in-one.json");
  EXPECT_TRUE(s.electrodes.inverted);
  ASSERT_EQ(s.zones.size(), 1u);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].kind, ObjectKind::Prism);
  EXPECT_EQ(s.objects[1].kind, ObjectKind::Cuboid);
  EXPECT_EQ(s.objects[2].kind, ObjectKind::Ramp);
  const double after = run_episode(s, s.task.oracle, PlannerKind::AnyAngle).total_reward;
  const double before = run_episode(s, {}, PlannerKind::AnyAngle).total_reward;
  EXPECT_GE(after, 0.9);
  EXPECT_LE(before, 0.5);
}

TEST(Generators, UnknownTaskAndCancellation) {
  EXPECT_THROW(generate_task("fly", 1, scorer()), std::invalid_argument);
  CancelToken c;
  c.cancel();
  EXPECT_THROW(generate_task("remove-obstacle", 1, scorer(), {}, &c), Error);
  SeededRng r1(5), r2(5);
  for (int i = 0; i < 100; ++i) {
    const double u = r1.uniform(0.2, 0.3);
    EXPECT_EQ(u, r2.uniform(0.2, 0.3));
    EXPECT_GE(u, 0.2);
    EXPECT_LT(u, 0.3);
  }
}

}  // namespace
}  // namespace ink

namespace ink {
namespace {

TEST(Generators, ShippedTaskScenesAreWhatTheGeneratorMakesFromSeed1) {
  for (const auto& t : kTasks) {
    const Scene shipped = load_scene(std::string(INK_SOURCE_DIR) + "/scenes/" + t.task + ".json");
    EXPECT_EQ(serialize_scene(generate_task(t.task, 1, scorer()).scene), serialize_scene(shipped))
        << t.task;
  }
}

}  // namespace
}  // namespace ink
