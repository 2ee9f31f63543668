// inkctl: the headless InkStudio command line. Wiring only; the work is in core/ and hw/.
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>

#include "app/inkctl/commands.h"
#include "core/util/log.h"
#include "core/util/version.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int, char**);
};

// One line per sub-command.
const Command kCommands[] = {
    {"validate", "check scene files, print every error as file:field: reason",
     inkctl::cmd_validate},
    {"generate", "generate seeded scenes of a paper task", inkctl::cmd_generate},
    {"plan", "plan both ink circuits of a scene and score them", inkctl::cmd_plan},
    {"sim", "run pick-and-place actions in simulation, write observations", inkctl::cmd_sim},
    {"program", "make a drawing plan from a scene and its actions", inkctl::cmd_program},
    {"approve", "record the operator's approval in a plan file", inkctl::cmd_approve},
    {"demos", "record reward-filtered oracle demonstrations of a task", inkctl::cmd_demos},
    {"train", "train the Transporter policy on demonstrations", inkctl::cmd_train},
    {"infer", "policy heatmaps (PNG) and action (JSON) for a scene", inkctl::cmd_infer},
    {"eval", "average reward of a policy on unseen test episodes", inkctl::cmd_eval},
    {"table", "the paper's results table: demos, training, evaluation", inkctl::cmd_table},
    {"emulate", "play a GRBL device (arm, pump, grbl) on a pseudo-terminal", inkctl::cmd_emulate},
    {"send", "stream an approved plan to the arm and the pump", inkctl::cmd_send},
    {"export", "an approved plan's program as G-code files for other senders",
     inkctl::cmd_export},
};

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: inkctl <command> [options]   (inkctl <command> --help for details)\n"
               "       inkctl --version\n\n"
               "commands:\n");
  for (const auto& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(out,
               "\nexit codes: 0 ok, 1 negative result (invalid, infeasible), 2 usage error,\n"
               "            3 input file error, 4 device error\n");
}

}  // namespace

int main(int argc, char** argv) {
  ink::set_log_sink([](ink::LogLevel level, const std::string& msg) {
    if (level >= ink::LogLevel::Warning) std::cerr << ink::to_string(level) << ": " << msg << "\n";
  });
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? inkctl::kUsage : inkctl::kOk;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("inkctl %s\n", ink::version_string().c_str());
    return inkctl::kOk;
  }
  for (const auto& c : kCommands)
    if (!std::strcmp(argv[1], c.name)) {
      try {
        return c.run(argc - 1, argv + 1);
      } catch (const std::exception& e) {  // a bug or an unexpected condition: say it, exit 1
        std::fprintf(stderr, "inkctl %s: %s\n", c.name, e.what());
        return inkctl::kFailed;
      }
    }
  std::fprintf(stderr, "inkctl: unknown command \"%s\"\n", argv[1]);
  usage(stderr);
  return inkctl::kUsage;
}
