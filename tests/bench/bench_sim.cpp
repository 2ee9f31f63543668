// Simulation benchmarks: wall time of one pick-and-place (pick + place primitives, heightmap
// observations included) and of one environment step of the oracle on a shipped scene.
// Run: ./build/tests/bench/bench_sim
#include <benchmark/benchmark.h>

#include <memory>

#include "core/scene/scene_io.h"
#include "core/sim/environment.h"

namespace {

std::shared_ptr<const ink::RobotModel> jaco() {
  static auto m = std::make_shared<const ink::RobotModel>(
      ink::RobotModel::load(ink::Environment::default_urdf()));
  return m;
}

void BM_PickAndPlace(benchmark::State& state) {
  const ink::Observer obs;
  ink::Scene s = ink::make_empty_scene(false);
  ink::Object o;
  o.id = "block";
  o.size = {0.05, 0.04, 0.04};
  o.pose = {0.30, 0.25, 0.3};
  s.objects.push_back(o);
  long steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ink::SimWorld w(s, jaco());
    ink::ArmController arm(w);
    arm.reset_home();
    ink::PickPlaceRunner pp(w, arm);
    state.ResumeTiming();
    pp.pick(obs.observe(w).heightmap, 0.30, 0.25, 0.3);
    pp.place(obs.observe(w).heightmap, 0.55, 0.40, -0.5);
    steps = arm.steps();
  }
  state.counters["physics_steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_PickAndPlace)->Unit(benchmark::kMillisecond);

void BM_PhysicsStep(benchmark::State& state) {
  const ink::Scene s = ink::load_scene(std::string(INK_SOURCE_DIR) + "/scenes/all-in-one.json");
  ink::SimWorld w(s, jaco());
  for (auto _ : state) w.step();
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

void BM_OracleEpisodeAllInOne(benchmark::State& state) {
  const ink::Scene s = ink::load_scene(std::string(INK_SOURCE_DIR) + "/scenes/all-in-one.json");
  ink::Environment env;
  for (auto _ : state) {
    env.reset(s, 1);
    ink::Action a;
    while (env.oracle_action(&a)) benchmark::DoNotOptimize(env.step(a));
  }
}
BENCHMARK(BM_OracleEpisodeAllInOne)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
