// Transporter timings at the paper's size (320 x 240, ResNet43_8s, k = 8, float32) and the
// quick profile's (light nets on 160 x 120, crop 32): attention training step, transport
// training step (FFT and VALID correlation), one full training iteration, pick + place
// inference. Threads: INK_BENCH_THREADS (default 2). Figures: docs/learning.md.
// Each benchmark runs its call once untimed first (oneDNN kernel generation, Adam state,
// first-touch memory), so the figures are a long training run's steady state. The counter
// cpu_s is the process CPU time per call (all threads): on a shared machine it is steadier
// than wall time.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <ctime>

#include "core/learning/policy.h"

namespace {

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Calls f once untimed, then once per benchmark iteration; reports cpu_s.
template <class F>
void timed(benchmark::State& st, F&& f) {
  benchmark::DoNotOptimize(f());
  const double c0 = process_cpu_seconds();
  for (auto _ : st) benchmark::DoNotOptimize(f());
  st.counters["cpu_s"] = benchmark::Counter((process_cpu_seconds() - c0) / st.iterations());
}

int threads() {
  const char* t = std::getenv("INK_BENCH_THREADS");
  return t && *t ? std::max(1, std::atoi(t)) : 2;
}

/// profile 0: paper (ResNet43, 320 x 240, crop 64); 1: quick (light, 160 x 120, crop 32).
ink::PolicyConfig config(int profile, ink::Correlation corr = ink::Correlation::Fft) {
  ink::PolicyConfig c;
  c.net = profile == 0 ? ink::NetSize::ResNet43 : ink::NetSize::Light;
  c.crop = profile == 0 ? 64 : 32;
  c.downsample = profile == 0 ? 1 : 2;
  c.correlation = corr;
  c.threads = threads();
  return c;
}

ink::FusedHeightmap observation() {
  ink::FusedHeightmap m;
  m.cols = 320, m.rows = 240, m.resolution = 0.0025;
  m.height.assign(m.cols * m.rows, 0.f);
  m.rgb.assign(3 * m.cols * m.rows, 128);
  for (int r = 100; r < 130; ++r)
    for (int c = 150; c < 200; ++c) m.height[r * m.cols + c] = 0.03f;
  return m;
}

ink::LearnImage image(int profile) {
  return ink::make_learn_image(observation(), profile == 0 ? 1 : 2);
}

ink::PlaceLabel label(int profile) {
  const int s = profile == 0 ? 1 : 2;
  return {{175 / s, 115 / s}, {60 / s, 200 / s}, 3};
}

void BM_AttentionStep(benchmark::State& st) {
  const int profile = static_cast<int>(st.range(0));
  ink::Policy p(config(profile));
  const ink::LearnImage im = image(profile);
  timed(st, [&] { return p.train_attention(im, label(profile).pick); });
}
void BM_TransportStep(benchmark::State& st) {
  const int profile = static_cast<int>(st.range(0));
  ink::Policy p(config(profile, st.range(1) ? ink::Correlation::Valid : ink::Correlation::Fft));
  const ink::LearnImage im = image(profile);
  timed(st, [&] { return p.train_transport(im, label(profile)); });
}
void BM_TrainingIteration(benchmark::State& st) {
  const int profile = static_cast<int>(st.range(0));
  ink::Policy p(config(profile));
  const ink::LearnImage im = image(profile);
  timed(st, [&] { return p.train_step(im, label(profile)); });
}
void BM_Inference(benchmark::State& st) {
  const int profile = static_cast<int>(st.range(0));
  ink::Policy p(config(profile));
  const ink::FusedHeightmap obs = observation();
  timed(st, [&] { return p.act(obs); });
}
void BM_Correlation(benchmark::State& st) {
  // Correlation alone on paper-size features: 3 channels, 240 x 320 padded by 32, k = 8.
  const int rows = 240, cols = 320, crop = 64;
  std::vector<float> f(3u * (rows + crop) * (cols + crop), 0.5f);
  const auto method = st.range(0) ? ink::Correlation::Valid : ink::Correlation::Fft;
  ink::Policy warm(config(1));  // sets the thread count
  timed(st, [&] {
    return ink::Policy::correlate(f, f, 3, rows, cols, {160, 120}, crop, 8, method);
  });
}

BENCHMARK(BM_AttentionStep)
    ->ArgName("quick")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TransportStep)
    ->ArgNames({"quick", "valid"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TrainingIteration)
    ->ArgName("quick")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Inference)
    ->ArgName("quick")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Correlation)
    ->ArgName("valid")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
