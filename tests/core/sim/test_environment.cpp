#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/planning/episode.h"
#include "core/scene/scene_io.h"
#include "core/sim/environment.h"

namespace ink {
namespace {

Scene shipped(const std::string& name) {
  return load_scene(std::string(INK_SOURCE_DIR) + "/scenes/" + name + ".json");
}

/// Runs the scene's oracle; returns the last step's result.
StepResult run_oracle(Environment& env, const Scene& s, std::uint64_t seed,
                      std::vector<StepResult>* all = nullptr) {
  env.reset(s, seed);
  StepResult last;
  Action a;
  while (env.steps_taken() < env.episode_steps() && env.oracle_action(&a)) {
    last = env.step(a);
    if (all) all->push_back(last);
  }
  return last;
}

TEST(Environment, OracleSolvesRemoveObstacleLikeThePlanner) {
  Environment env;
  const Scene s = shipped("remove-obstacle");
  ASSERT_EQ(s.episode_steps(), 1);
  const StepResult r = run_oracle(env, s, 1);
  EXPECT_TRUE(r.done);
  EXPECT_EQ(r.info.pick, PrimitiveStatus::Ok);
  EXPECT_EQ(r.info.place, PrimitiveStatus::Ok);
  const EpisodeOutcome expect = run_episode(s, s.task.oracle, PlannerKind::AnyAngle);
  std::printf("remove-obstacle: sim reward %.4f, spec-only episode %.4f\n", r.reward,
              expect.total_reward);
  EXPECT_GT(r.reward, 0.5);
  EXPECT_NEAR(r.reward, expect.total_reward, 0.05);
  // The obstacle is where the oracle put it, and the input spec is untouched.
  const Scene now = env.scene();
  const OracleAction& oa = s.task.oracle[0];
  const Object& o = now.objects[now.find_object(oa.object)];
  EXPECT_LT(std::hypot(o.pose.x - oa.place.x, o.pose.y - oa.place.y), 0.005);
  EXPECT_EQ(env.initial_scene().objects[0].pose.x, s.objects[0].pose.x);
  // Both circuits became ink.
  int a = 0, b = 0;
  for (const auto& st : now.strokes) (st.circuit == CircuitId::A ? a : b)++;
  EXPECT_GT(a, 0);
  EXPECT_GT(b, 0);
}

/// Fraction of circuit `plan`'s path pixels that are ink-dark in an observation's colormap.
double dark_fraction(const CircuitPlan& plan, const Observation& o) {
  const FusedHeightmap& hm = o.heightmap;
  int dark = 0, n = 0;
  for (const auto& p : plan.path) {
    const int c = static_cast<int>(p.x / hm.resolution), row = static_cast<int>(p.y / hm.resolution);
    if (c < 0 || row < 0 || c >= hm.cols || row >= hm.rows) continue;
    const std::uint8_t* px = &hm.rgb[3 * (static_cast<std::size_t>(row) * hm.cols + c)];
    ++n;
    dark += px[0] < 60 && px[1] < 60 && px[2] < 60;
  }
  return n ? static_cast<double>(dark) / n : 0.0;
}

TEST(Environment, InvertedElectrodesDrawCircuitABeforeTheLastAction) {
  // One-step episode: A is drawn by reset(), so the very first observation (the one the only
  // action is chosen from) shows A's ink.
  Environment env;
  const Scene s = shipped("draw-above-circuit");
  ASSERT_TRUE(s.electrodes.inverted);
  ASSERT_EQ(s.episode_steps(), 1);
  const Observation first = env.reset(s, 2);
  ASSERT_EQ(env.drawn_at_reset().size(), 1u);
  const CircuitPlan a = env.drawn_at_reset()[0];
  EXPECT_EQ(a.circuit, CircuitId::A);
  EXPECT_TRUE(a.feasible);
  EXPECT_GT(dark_fraction(a, first), 0.8);
  Action act;
  ASSERT_TRUE(env.oracle_action(&act));
  const StepResult r = env.step(act);
  ASSERT_TRUE(r.done);
  ASSERT_EQ(r.info.drawn.size(), 1u);  // only B after the action
  EXPECT_EQ(r.info.drawn[0].circuit, CircuitId::B);
  const EpisodeOutcome expect = run_episode(s, s.task.oracle, PlannerKind::AnyAngle);
  std::printf("draw-above-circuit: sim reward %.4f, spec-only episode %.4f\n", r.reward,
              expect.total_reward);
  EXPECT_NEAR(r.reward, expect.total_reward, 0.05);
  EXPECT_GT(dark_fraction(a, r.observation), 0.8);
}

TEST(Environment, InvertedElectrodesShowCircuitAToTheLastActionOfALongerEpisode) {
  // All-in-one (three steps): A is drawn right after the second action, before the
  // observation the third action is chosen from; nothing is drawn at reset.
  Environment env;
  const Scene s = shipped("all-in-one");
  ASSERT_TRUE(s.electrodes.inverted);
  ASSERT_GE(s.episode_steps(), 2);
  std::vector<StepResult> steps;
  const StepResult r = run_oracle(env, s, 2, &steps);
  EXPECT_TRUE(env.drawn_at_reset().empty());
  ASSERT_EQ(static_cast<int>(steps.size()), s.episode_steps());
  const StepResult& before_last = steps[steps.size() - 2];
  ASSERT_EQ(before_last.info.drawn.size(), 1u);
  const CircuitPlan& a = before_last.info.drawn[0];
  EXPECT_EQ(a.circuit, CircuitId::A);
  EXPECT_TRUE(a.feasible);
  EXPECT_FALSE(before_last.done);
  EXPECT_GT(dark_fraction(a, before_last.observation), 0.8);
  for (std::size_t k = 0; k + 2 < steps.size(); ++k) EXPECT_TRUE(steps[k].info.drawn.empty());
  ASSERT_TRUE(r.done);
  ASSERT_EQ(r.info.drawn.size(), 1u);
  EXPECT_EQ(r.info.drawn[0].circuit, CircuitId::B);
  const EpisodeOutcome expect = run_episode(s, s.task.oracle, PlannerKind::AnyAngle);
  EXPECT_NEAR(r.reward, expect.total_reward, 0.05);
}

TEST(Environment, SameSeedSameObservations) {
  EnvironmentOptions o;
  o.depth_noise = {0.0002, 0.0008};
  Environment a(o), b(o);
  const Scene s = shipped("remove-obstacle");
  const Observation oa = a.reset(s, 9), ob = b.reset(s, 9);
  EXPECT_EQ(oa.heightmap.height, ob.heightmap.height);
  EXPECT_EQ(oa.heightmap.rgb, ob.heightmap.rgb);
  Action act;
  ASSERT_TRUE(a.oracle_action(&act));
  const StepResult ra = a.step(act), rb = b.step(act);
  EXPECT_EQ(ra.observation.heightmap.height, rb.observation.heightmap.height);
  EXPECT_EQ(ra.reward, rb.reward);
  Environment c(o);
  const Observation oc = c.reset(s, 10);
  EXPECT_NE(oa.heightmap.height, oc.heightmap.height);
}

TEST(Environment, ShippedRampScenesPickUnderDepthNoise) {
  // With the D415-like noise the noisy maximum read the 12 mm ramp deck 2.7 mm high and the
  // pick closed too high ("nothing grasped" in 17 of 18 runs of the six ramp scenes).
  EnvironmentOptions o;
  o.depth_noise = {0.0002, 0.0008};
  Environment env(o);
  for (const char* name : {"bridge-forbidden-zone", "draw-above-circuit"}) {
    std::vector<StepResult> steps;
    run_oracle(env, shipped(name), 1, &steps);
    for (const auto& st : steps) {
      EXPECT_EQ(st.info.pick, PrimitiveStatus::Ok) << name << " step " << st.info.step;
      EXPECT_EQ(st.info.place, PrimitiveStatus::Ok) << name << " step " << st.info.step;
    }
  }
}

TEST(Environment, FailedPickStillCountsAsAStep) {
  Environment env;
  const Scene s = shipped("remove-obstacle");
  env.reset(s, 3);
  const StepResult r = env.step({{0.05, 0.05, 0}, {0.3, 0.3, 0}});  // empty corner of the table
  EXPECT_EQ(r.info.pick, PrimitiveStatus::NothingGrasped);
  EXPECT_TRUE(r.done);
  EXPECT_THROW(env.step({}), std::logic_error);
}

}  // namespace
}  // namespace ink

namespace ink {
namespace {

TEST(Environment, EveryShippedTaskSceneMatchesTheSpecEpisode) {
  // The oracle run in physics reaches the reward of the same actions applied to the spec.
  Environment env;
  for (const std::string& name : paper_task_names()) {
    const Scene s = shipped(name);
    std::vector<StepResult> steps;
    const StepResult r = run_oracle(env, s, 4, &steps);
    for (const auto& st : steps) {
      EXPECT_EQ(st.info.pick, PrimitiveStatus::Ok) << name << " step " << st.info.step;
      EXPECT_EQ(st.info.place, PrimitiveStatus::Ok) << name << " step " << st.info.step;
    }
    const EpisodeOutcome expect = run_episode(s, s.task.oracle, PlannerKind::AnyAngle);
    std::printf("%-40s sim reward %.4f, spec-only episode %.4f\n", name.c_str(), r.reward,
                expect.total_reward);
    EXPECT_TRUE(r.done) << name;
    EXPECT_NEAR(r.reward, expect.total_reward, 0.05) << name;
  }
}

}  // namespace
}  // namespace ink

namespace ink {
namespace {

TEST(Environment, ContactGraspEpisodeMovesWhatTheFingersCanHold) {
  // The all-in-one scene with the contact grasp: the oracle's cuboid and 12 mm ramp are held by
  // friction, carried and released where the oracle puts them, and each later pick starts with
  // open fingers; its 98 mm prism, picked across its 55-degree slopes, is not held (the
  // hinged fingertips sweep over the ridge) and stays where it was.
  EnvironmentOptions opt;
  opt.grasp = GraspMode::Contact;
  Environment env(opt);
  const Scene s = shipped("all-in-one");
  std::vector<StepResult> steps;
  run_oracle(env, s, 0, &steps);
  ASSERT_EQ(steps.size(), 3u);
  const Scene now = env.scene();
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const OracleAction& oa = s.task.oracle[k];
    const int i = now.find_object(oa.object);
    const Object& o = now.objects[i];
    SCOPED_TRACE(oa.object);
    if (o.kind == ObjectKind::Prism) {
      EXPECT_EQ(steps[k].info.pick, PrimitiveStatus::NothingGrasped);
      EXPECT_LT(std::hypot(o.pose.x - s.objects[i].pose.x, o.pose.y - s.objects[i].pose.y), 0.002);
      continue;
    }
    EXPECT_EQ(steps[k].info.pick, PrimitiveStatus::Ok);
    EXPECT_EQ(steps[k].info.place, PrimitiveStatus::Ok);
    EXPECT_LT(std::hypot(o.pose.x - oa.place.x, o.pose.y - oa.place.y), 0.005);
    EXPECT_EQ(o.z, 0.0);  // released on the table, not carried home in the fingers
  }
  EXPECT_EQ(env.world().held(), -1);
}

TEST(Environment, ResetFromAGeneratedTask) {
  Environment env;
  const Observation o = env.reset("remove-obstacle", 21);
  EXPECT_EQ(o.heightmap.cols, 320);
  EXPECT_EQ(env.episode_steps(), 1);
  Action a;
  ASSERT_TRUE(env.oracle_action(&a));
  const StepResult r = env.step(a);
  EXPECT_TRUE(r.done);
  EXPECT_EQ(r.info.pick, PrimitiveStatus::Ok);
  EXPECT_EQ(r.info.place, PrimitiveStatus::Ok);
  EXPECT_GT(r.reward, 0.9);  // generated oracles reach at least GeneratorOptions::solved
  EXPECT_THROW(env.reset("no-such-task", 1), std::invalid_argument);
}

}  // namespace
}  // namespace ink

namespace ink {
namespace {

TEST(Environment, OraclePicksOfFormerlyFailingSeeds) {
  // draw-above-circuit 10 and bridge-forbidden-zones 30 parked their ramp 0.17 m from the
  // robot base, where the gripper reaches the table only tilted: one open fingertip hit the
  // table, the pick failed as a collision and the episode scored 0.5 (one circuit); the
  // generator now parks ramps within the grasp reach. all-in-one 23 and remove-obstacles 125
  // put an obstacle's open fingertips on a taller neighbour: the pick closed above it on
  // nothing (0.48); the generator now orders the removals or resamples such layouts.
  Environment env;
  for (const auto& [task, seed] : {std::pair<const char*, int>{"draw-above-circuit", 10},
                                   {"bridge-forbidden-zones", 30},
                                   {"all-in-one", 23},
                                   {"remove-obstacles", 125}}) {
    env.reset(task, seed);
    StepResult r;
    Action a;
    while (env.steps_taken() < env.episode_steps() && env.oracle_action(&a)) {
      r = env.step(a);
      EXPECT_EQ(r.info.pick, PrimitiveStatus::Ok) << task << " step " << r.info.step;
      EXPECT_EQ(r.info.place, PrimitiveStatus::Ok) << task << " step " << r.info.step;
    }
    EXPECT_TRUE(r.done) << task;
    EXPECT_GE(r.reward, 0.9) << task << " seed " << seed;
  }
}

}  // namespace
}  // namespace ink
