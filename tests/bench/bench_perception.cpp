// Perception benchmarks: one observation (3 renders + fusion) and fusion alone.
// Run: ./build/tests/bench/bench_perception
#include <benchmark/benchmark.h>

#include "core/perception/heightmap_fusion.h"
#include "core/perception/rasterizer.h"
#include "core/perception/scene_mesh.h"
#include "tests/core/perception/test_scenes.h"

namespace {

void BM_Observation(benchmark::State& state) {
  const auto cams = ink::default_rig_cameras();
  const ink::HeightmapFusion fusion(cams, ink::Workspace{});
  const ink::Scene s = ink::test::mixed_scene(1);
  const ink::Rasterizer rast;
  std::vector<ink::RgbdImage> imgs(cams.size());
  for (auto _ : state) {
    const ink::TriangleMesh mesh = ink::build_scene_mesh(s);
    for (std::size_t i = 0; i < cams.size(); ++i) rast.render(mesh, cams[i], &imgs[i]);
    benchmark::DoNotOptimize(fusion.fuse(imgs));
  }
}
BENCHMARK(BM_Observation)->Unit(benchmark::kMillisecond);

void BM_Render(benchmark::State& state) {
  const auto cams = ink::default_rig_cameras();
  const ink::TriangleMesh mesh = ink::build_scene_mesh(ink::test::mixed_scene(1));
  const ink::Rasterizer rast;
  ink::RgbdImage img;
  for (auto _ : state) rast.render(mesh, cams[0], &img);
}
BENCHMARK(BM_Render)->Unit(benchmark::kMillisecond);

void BM_Fusion(benchmark::State& state) {
  const auto cams = ink::default_rig_cameras();
  const ink::HeightmapFusion fusion(cams, ink::Workspace{});
  const ink::TriangleMesh mesh = ink::build_scene_mesh(ink::test::mixed_scene(1));
  std::vector<ink::RgbdImage> imgs;
  for (const auto& c : cams) imgs.push_back(ink::Rasterizer().render(mesh, c));
  for (auto _ : state) benchmark::DoNotOptimize(fusion.fuse(imgs));
}
BENCHMARK(BM_Fusion)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
