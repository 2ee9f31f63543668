// Planning both circuits of every shipped scene with each planner.
// Counters: total length of the two circuits and its ratio to the reference planner's (the
// dense-lattice A*, within reference_lattice_error() of the optimum), reward.
//   build/tests/bench/bench_planning --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
// large/<kind>: the most expensive scene within the documented limits of each kind
// (tests/core/planning/large_scenes.h) from its file text: parse, validate, terrain and both
// circuits, as `inkctl plan` does.
//   build/tests/bench/bench_planning --benchmark_filter=large --benchmark_repetitions=3
// diagnose/<scene>: why a circuit is infeasible or makes a detour, and the single moves that
// fix it, each checked by re-planning (core/planning/diagnosis.h; target <= 50 ms).
//   build/tests/bench/bench_planning --benchmark_filter=diagnose --benchmark_repetitions=5
// gap/<yaw>-<open|closed>: circuit A's search through a gap 2c + 0.5 mm (open) or 2c - 0.5 mm
// (closed) wide at that yaw (tests/core/planning/gap_scene.h): at yaw 0 a pixel row runs
// through the open gap, at 17 and 45 deg only the gap search's points off the centres pass it.
//   build/tests/bench/bench_planning --benchmark_filter=gap --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>

#include "core/planning/circuit_planner.h"
#include "core/planning/cost_map.h"
#include "core/planning/path_search.h"
#include "core/planning/diagnosis.h"
#include "core/scene/scene_io.h"
#include "tests/core/planning/gap_scene.h"
#include "tests/core/planning/large_scenes.h"

namespace {

double total_length(const ink::ScenePlan& p) {
  return p.circuits[0].length + p.circuits[1].length;
}

void plan(benchmark::State& state, const ink::Scene& scene, ink::PlannerKind kind, double ref_len) {
  ink::ScenePlan p;
  for (auto _ : state) {
    p = ink::plan_scene(scene, kind);
    benchmark::DoNotOptimize(&p);  // (a double through DoNotOptimize is corrupted by GCC 12)
    benchmark::ClobberMemory();
  }
  state.counters["length_mm"] = total_length(p) * 1e3;
  state.counters["ratio_vs_ref"] = ref_len > 0 ? total_length(p) / ref_len : 0;
  state.counters["total_reward"] = p.total_reward;
}

void diagnose(benchmark::State& state, const ink::Scene& scene) {
  const ink::ScenePlan p = ink::plan_scene(scene, ink::PlannerKind::AnyAngle);
  std::size_t suggestions = 0;
  for (auto _ : state) {
    const auto d = ink::diagnose_scene(scene, p, ink::PlannerKind::AnyAngle);
    suggestions = d[0].suggestions.size() + d[1].suggestions.size();
    benchmark::DoNotOptimize(&d);
    benchmark::ClobberMemory();
  }
  state.counters["suggestions"] = static_cast<double>(suggestions);
}

void large(benchmark::State& state, const std::string& text) {
  ink::ScenePlan p;
  for (auto _ : state) {
    const ink::Scene s = ink::parse_scene(text, "large.json");
    p = ink::plan_scene(s, ink::PlannerKind::AnyAngle);
    benchmark::DoNotOptimize(&p);
    benchmark::ClobberMemory();
  }
  state.counters["length_mm"] = total_length(p) * 1e3;
  state.counters["file_MB"] = static_cast<double>(text.size()) / 1e6;
}

void gap(benchmark::State& state, const ink::Scene& scene) {
  const ink::Terrain t = ink::build_terrain(scene);
  const ink::CostMap map(scene, t, ink::CircuitId::A);
  ink::PathSearch r;
  for (auto _ : state) {
    r = ink::find_path(map, ink::PlannerKind::AnyAngle);
    benchmark::DoNotOptimize(&r);
    benchmark::ClobberMemory();
  }
  state.counters["found"] = r.status == ink::PathSearch::Status::Found;
  state.counters["points"] = static_cast<double>(r.points.size());
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::map<std::string, ink::Scene> scenes;
  for (const auto& e : fs::directory_iterator(fs::path(INK_SOURCE_DIR) / "scenes"))
    if (e.path().extension() == ".json")
      scenes[e.path().stem().string()] = ink::load_scene(e.path().string());
  for (const auto& [name, scene] : scenes) {
    // Same circuits as the planners under test: the reference also plans A first.
    const double ref = total_length(ink::plan_scene(scene, ink::PlannerKind::Reference));
    for (ink::PlannerKind k : {ink::PlannerKind::AnyAngle, ink::PlannerKind::Paper}) {
      const ink::Scene* s = &scene;
      benchmark::RegisterBenchmark((std::string(ink::to_string(k)) + "/" + name).c_str(),
                                   [s, k, ref](benchmark::State& st) { plan(st, *s, k, ref); })
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (const auto& [name, scene] : scenes) {
    const ink::Scene* s = &scene;
    benchmark::RegisterBenchmark(("diagnose/" + name).c_str(),
                                 [s](benchmark::State& st) { diagnose(st, *s); })
        ->Unit(benchmark::kMillisecond);
  }
  namespace t = ink::testing;
  for (t::LargeKind k : {t::LargeKind::Objects, t::LargeKind::RectZones, t::LargeKind::PolygonZones,
                         t::LargeKind::Strokes, t::LargeKind::Maze}) {
    const std::string text = ink::serialize_scene(t::large_scene(k));
    benchmark::RegisterBenchmark((std::string("large/") + t::to_string(k)).c_str(),
                                 [text](benchmark::State& st) { large(st, text); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  const ink::Scene empty = ink::make_empty_scene(false);
  const double c = empty.ink.width / 2 + empty.planner.clearance_margin;
  for (int yaw : {0, 17, 45})
    for (bool open : {true, false}) {
      const ink::Scene s = t::gap_scene(2 * c + (open ? 0.0005 : -0.0005), yaw);
      benchmark::RegisterBenchmark(
          ("gap/" + std::to_string(yaw) + (open ? "-open" : "-closed")).c_str(),
          [s](benchmark::State& st) { gap(st, s); })
          ->Unit(benchmark::kMillisecond);
    }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
