#pragma once
// The one inkctl command line (CLI11), shared by every sub-command: value checks, usage errors
// in one shape ("inkctl <command>: <option>: <reason>", exit 2), the global -q / -v and the
// progress lines.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/planning/path_search.h"

namespace inkctl {

/// A sub-command: its CLI11 app (options bound by its add_ function) and what runs it after a
/// successful parse (returns the exit code).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// Adds sub-command `name` to `app`: `summary` is its line in `inkctl --help`, `details` is
/// printed after its options by `inkctl <name> --help`.
CLI::App* add_command(CLI::App& app, const std::string& name, const std::string& summary,
                      const std::string& details);

/// Parses argv against `app` and its `commands`, runs the chosen one and returns the exit code
/// (commands.h): usage errors print one line and return 2, --help prints to stdout.
int run_cli(CLI::App& app, const std::vector<Command>& commands, int argc, char** argv);

/// Throws the usage error "OPTION: REASON" (run_cli prints it with the command, exit 2).
[[noreturn]] void usage_error(const std::string& option, const std::string& reason);

// Value checks. Each rejects with "expected WHAT: VALUE".

/// One of `names`.
CLI::Validator one_of(const std::vector<std::string>& names);
/// A decimal whole number in lo..hi.
CLI::Validator whole(std::uint64_t lo = 0,
                     std::uint64_t hi = std::numeric_limits<std::uint64_t>::max());
/// A finite number for which `ok` holds; `what` says which (e.g. "a number > 0").
CLI::Validator real(const std::string& what, std::function<bool(double)> ok);
/// A comma-separated list, each item passing `item`.
CLI::Validator list_of(const CLI::Validator& item);

/// Splits "a,b,c" at the commas.
std::vector<std::string> split_list(const std::string& s);

/// Adds option `name` whose value is one of `values`, spelled by ink::to_string (core's names).
template <typename E>
CLI::Option* add_enum(CLI::App* cmd, const std::string& name, E* out, std::vector<E> values,
                      const std::string& help) {
  auto names = std::make_shared<std::vector<std::string>>();
  for (E v : values) names->push_back(to_string(v));
  return cmd
      ->add_option_function<std::string>(
          name,
          [out, values, names](const std::string& s) {
            for (std::size_t i = 0; i < names->size(); ++i)
              if ((*names)[i] == s) *out = values[i];
          },
          help)
      ->check(one_of(*names));
}

// Options several commands share.

/// --planner P: paper, anyangle or reference (core's names).
CLI::Option* add_planner(CLI::App* cmd, ink::PlannerKind* planner);
/// --seed S: a whole number.
CLI::Option* add_seed(CLI::App* cmd, std::uint64_t* seed, const std::string& help);
/// --task T: one of ink::paper_task_names(), or of `extra` (e.g. "all").
CLI::Option* add_task(CLI::App* cmd, std::string* task, const std::string& help,
                      const std::vector<std::string>& extra = {});

/// -q: only errors (no progress, no warnings); -v: debug log lines too.
enum class Verbosity { Quiet, Normal, Verbose };
Verbosity verbosity();
inline bool quiet() {
  return verbosity() == Verbosity::Quiet;
}

/// Progress on stderr (none with -q): on a terminal one line redrawn in place (a bar, the
/// message, the time left by the fraction done); otherwise (a log file) a newline-terminated
/// line at most every 5 s and at the end, so a redirected run stays readable line by line.
void print_progress(double fraction, const std::string& what);
/// Ends the progress line on a terminal (a log already ends each line).
void end_progress();

}  // namespace inkctl
