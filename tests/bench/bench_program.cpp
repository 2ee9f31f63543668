// What `inkctl send --print` does with the heaviest plan files within the documented limits
// (tests/core/program/worst_plans.h): parse, validate against the scene as it is before each
// step, write the G-code and hash it.
//   build/tests/bench/bench_program --benchmark_repetitions=3
//   build/tests/bench/bench_program --write-plans DIR   (writes the two files, for inkctl)
#include <benchmark/benchmark.h>

#include <cstring>

#include "core/program/gcode_writer.h"
#include "core/program/plan_io.h"
#include "core/program/plan_validation.h"
#include "core/util/atomic_file.h"
#include "tests/core/program/worst_plans.h"

namespace {

void send_print(benchmark::State& state, inktest::Worst w) {
  const std::string text = inktest::worst_plan_text(w);
  for (auto _ : state) {
    const ink::DrawingPlan plan = ink::parse_plan(text, "worst.json");
    const auto issues = ink::validate_plan(plan);
    const ink::MachineProgram prog = ink::make_program(plan);
    benchmark::DoNotOptimize(issues.size() + prog.lines.size() + prog.hash().size());
  }
  state.counters["MB"] = static_cast<double>(text.size()) / 1e6;
}

BENCHMARK_CAPTURE(send_print, moves_10000_steps_1000_objects, inktest::Worst::Moves)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(send_print, strokes_200000_points_200m_2.56m_workspace, inktest::Worst::Strokes)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--write-plans") == 0) {
    const std::string dir = argv[2];
    ink::write_file_atomic(dir + "/worst-moves.plan.json",
                           inktest::worst_plan_text(inktest::Worst::Moves));
    ink::write_file_atomic(dir + "/worst-strokes.plan.json",
                           inktest::worst_plan_text(inktest::Worst::Strokes));
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
