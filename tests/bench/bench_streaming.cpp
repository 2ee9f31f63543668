// Streaming throughput (program lines per second) against the emulator on a real pseudo-terminal:
// character counting vs send-response, on an unpaced pty and with the bytes paced like a
// 115200-baud UART. Motion is instant (time scale 0), so this measures the protocol and the
// serial path, not the machine.
//   build/tests/bench/bench_streaming --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QSerialPort>
#include <cmath>
#include <cstdio>

#include "hw/program_streamer.h"
#include "hw/pty_emulator.h"

namespace {

ink::MachineProgram program(int n) {
  ink::MachineProgram p;
  p.rig = ink::RigProfile::Grbl;
  p.plan_hash = "bench";
  for (int i = 0; i < n; ++i) {
    char b[64];
    std::snprintf(b, sizeof b, "G1 X%.3f Y%.3f F6000", 100 + 50 * std::sin(i * 0.01),
                  100 + 0.01 * i);
    p.lines.push_back({ink::Device::Arm, b, 0});
  }
  return p;
}

void stream(benchmark::State& state, ink::hw::StreamMode mode) {
  const int n = static_cast<int>(state.range(0));
  const ink::MachineProgram prog = program(n);
  ink::hw::EngineOptions eo;
  eo.profile = ink::hw::EmulatorProfile::Grbl;
  eo.time_scale = 0;
  eo.wire_baud = static_cast<double>(state.range(1));  // 0: unpaced pty; 115200: an Uno's UART
  ink::hw::PtyEmulator emu(eo);
  QSerialPort port;
  port.setPortName(QString::fromStdString(emu.slave_path()));
  port.setBaudRate(115200);
  if (!port.open(QIODevice::ReadWrite)) {
    state.SkipWithError("cannot open the pty");
    return;
  }
  ink::hw::StreamerOptions o;
  o.arm.mode = mode;
  ink::hw::ProgramStreamer s(&port, nullptr, o, nullptr);
  std::string err;
  if (!s.connect(&err)) {
    state.SkipWithError(err.c_str());
    return;
  }
  for (auto _ : state) {
    const ink::hw::StreamReport r = s.run(prog, prog.plan_hash);
    if (r.status != ink::hw::StreamStatus::Done) {
      state.SkipWithError(r.message.c_str());
      break;
    }
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["lines/s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * n), benchmark::Counter::kIsRate);
}

void BM_CharacterCounting(benchmark::State& s) {
  stream(s, ink::hw::StreamMode::CharacterCounting);
}
void BM_SendResponse(benchmark::State& s) {
  stream(s, ink::hw::StreamMode::SendResponse);
}
// Args: {lines, baud}.
BENCHMARK(BM_CharacterCounting)
    ->Args({5000, 0})
    ->Args({1000, 115200})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_SendResponse)
    ->Args({5000, 0})
    ->Args({1000, 115200})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);  // QSerialPort's notifiers need one
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
