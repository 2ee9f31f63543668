// The inkctl command line: CLI11 with inkctl's error shape, exit codes and global options.
#include "app/inkctl/cli.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>

#include <unistd.h>

#include "app/inkctl/commands.h"
#include "core/scene/scene_io.h"
#include "core/util/log.h"
#include "core/util/version.h"

namespace inkctl {

namespace {

Verbosity g_verbosity = Verbosity::Normal;

std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : sep) + i;
  return s;
}

/// `msg` split at the first `marker`: {before, after}, or {msg, ""} without it.
std::pair<std::string, std::string> split_at(const std::string& msg, const std::string& marker) {
  const std::size_t p = msg.find(marker);
  if (p == std::string::npos) return {msg, ""};
  return {msg.substr(0, p), msg.substr(p + marker.size())};
}

/// CLI11's message of `e` as "OPTION: REASON". `command`: whether a sub-command was given.
std::string describe(const CLI::ParseError& e, bool command) {
  const std::string msg = e.what();
  if (dynamic_cast<const CLI::RequiredError*>(&e)) {  // "X is required"
    auto [what, rest] = split_at(msg, " is required");
    return what + ": required" + rest;
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {  // "The following argument(s) ...: a b"
    std::string first = split_at(msg, ": ").second;
    first = first.substr(0, first.find(' '));
    if (!first.empty() && first[0] == '-') return first + ": unknown option";
    return first + (command ? ": unexpected argument" : ": unknown command (see inkctl --help)");
  }
  if (dynamic_cast<const CLI::RequiresError*>(&e)) {  // "A requires B"
    auto [a, b] = split_at(msg, " requires ");
    return a + ": needs " + b;
  }
  if (dynamic_cast<const CLI::ExcludesError*>(&e)) {  // "A excludes B"
    auto [a, b] = split_at(msg, " excludes ");
    return a + ": cannot be combined with " + b;
  }
  if (dynamic_cast<const CLI::ConversionError*>(&e)) {  // "Could not convert: N = V"
    auto [name, value] = split_at(split_at(msg, "Could not convert: ").second, " = ");
    if (!value.empty()) return name + ": not a valid value: " + value;
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {  // "N: 1 required TYPE missing"
    auto [name, rest] = split_at(msg, ": ");
    if (rest.find(" required ") != std::string::npos && rest.size() >= 8 &&
        rest.compare(rest.size() - 8, 8, " missing") == 0)
      return name + ": needs a value";
  }
  return msg;  // ValidationError and the rest: already "OPTION: REASON"
}

void print_usage_error(const CLI::App* command, const CLI::ParseError& e) {
  const std::string what = describe(e, command != nullptr);
  if (command)
    std::fprintf(stderr, "inkctl %s: %s\n", command->get_name().c_str(), what.c_str());
  else
    std::fprintf(stderr, "inkctl: %s\n", what.c_str());
}

void print_usage(CLI::App& app, std::FILE* out) {
  std::fprintf(out,
               "usage: inkctl [-q | -v] <command> [options]   (inkctl <command> --help for "
               "details)\n"
               "       inkctl --version\n\n"
               "commands:\n");
  for (const CLI::App* c : app.get_subcommands([](CLI::App*) { return true; }))
    std::fprintf(out, "  %-10s %s\n", c->get_name().c_str(), c->get_description().c_str());
  std::fprintf(out,
               "\noptions (before or after the command):\n"
               "  -q, --quiet    only errors: no progress lines, warnings or notes on stderr\n"
               "  -v, --verbose  debug log lines on stderr\n"
               "Every option takes its value as --opt value or --opt=value.\n"
               "\nexit codes: 0 ok, 1 negative result (invalid, infeasible), 2 usage error,\n"
               "            3 input file error, 4 device error\n");
}

void install_log_sink() {
  const ink::LogLevel lowest = g_verbosity == Verbosity::Quiet     ? ink::LogLevel::Error
                               : g_verbosity == Verbosity::Verbose ? ink::LogLevel::Debug
                                                                   : ink::LogLevel::Warning;
  ink::set_log_sink([lowest](ink::LogLevel level, const std::string& msg) {
    if (level >= lowest) std::cerr << ink::to_string(level) << ": " << msg << "\n";
  });
}

/// CLI11's help with the option descriptions wrapped to 100 columns.
class Formatter : public CLI::Formatter {
 public:
  std::string make_option_desc(const CLI::Option* opt) const override {
    const std::size_t width = 100 - get_column_width();
    std::string out, line;
    std::istringstream words(CLI::Formatter::make_option_desc(opt));
    for (std::string w; words >> w;) {
      if (!line.empty() && line.size() + 1 + w.size() > width) {
        out += line + "\n";
        line.clear();
      }
      line += (line.empty() ? "" : " ") + w;
    }
    return out + line;
  }
};

bool parse_whole(const std::string& s, std::uint64_t* out) {
  if (s.empty() || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
  if (errno) return false;
  *out = v;
  return true;
}

}  // namespace

CLI::App* add_command(CLI::App& app, const std::string& name, const std::string& summary,
                      const std::string& details) {
  static const auto formatter = std::make_shared<Formatter>();
  CLI::App* c = app.add_subcommand(name, summary);
  c->formatter(formatter);
  c->footer(details);
  c->fallthrough();  // -q / -v after the command go to inkctl itself
  // As before CLI11: an option given twice takes its last value.
  c->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  return c;
}

int run_cli(CLI::App& app, const std::vector<Command>& commands, int argc, char** argv) {
  bool quiet = false, verbose = false, version = false;
  CLI::Option* q = app.add_flag("-q,--quiet", quiet, "only errors");
  app.add_flag("-v,--verbose", verbose, "debug log lines")->excludes(q);
  app.add_flag("--version", version, "print the version and exit");
  app.require_subcommand(0, 1);
  auto command = [&]() -> CLI::App* {
    const auto parsed = app.get_subcommands();
    return parsed.empty() ? nullptr : parsed.front();
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    if (CLI::App* c = command())
      std::cout << c->help("inkctl");
    else
      print_usage(app, stdout);
    return kOk;
  } catch (const CLI::ParseError& e) {
    print_usage_error(command(), e);
    return kUsage;
  }
  g_verbosity = quiet ? Verbosity::Quiet : verbose ? Verbosity::Verbose : Verbosity::Normal;
  install_log_sink();
  if (version) {
    std::printf("inkctl %s\n", ink::version_string().c_str());
    return kOk;
  }
  CLI::App* chosen = command();
  if (!chosen) {
    if (argc < 2) {
      print_usage(app, stderr);
    } else {
      std::fprintf(stderr, "inkctl: <command>: required (see inkctl --help)\n");
    }
    return kUsage;
  }
  for (const Command& c : commands)
    if (c.app == chosen) {
      try {
        return c.run();
      } catch (const CLI::ParseError& e) {  // usage_error() after parsing
        print_usage_error(chosen, e);
        return kUsage;
      } catch (const std::exception& e) {  // a bug or an unexpected condition: say it, exit 1
        std::fprintf(stderr, "inkctl %s: %s\n", chosen->get_name().c_str(), e.what());
        return kFailed;
      }
    }
  std::fprintf(stderr, "inkctl %s: not wired to a command\n", chosen->get_name().c_str());
  return kFailed;
}

void usage_error(const std::string& option, const std::string& reason) {
  throw CLI::ValidationError(option, reason);
}

CLI::Validator one_of(const std::vector<std::string>& names) {
  const std::string list = join(names, ", ");
  return CLI::Validator(
      [names, list](std::string& s) {
        return std::find(names.begin(), names.end(), s) != names.end()
                   ? std::string()
                   : "expected one of " + list + ": " + s;
      },
      "{" + join(names, ",") + "}");
}

CLI::Validator whole(std::uint64_t lo, std::uint64_t hi) {
  const std::string what =
      lo == 0 && hi == std::numeric_limits<std::uint64_t>::max() ? "a whole number"
      : hi == std::numeric_limits<std::uint64_t>::max()
          ? "a whole number >= " + std::to_string(lo)
          : "a whole number in " + std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, what](std::string& s) {
        std::uint64_t v = 0;
        if (!parse_whole(s, &v) || v < lo || v > hi) return "expected " + what + ": " + s;
        s = std::to_string(v);  // CLI11 reads "010" as octal: give it the decimal digits
        return std::string();
      },
      "");
}

CLI::Validator real(const std::string& what, std::function<bool(double)> ok) {
  return CLI::Validator(
      [what, ok](std::string& s) {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || !end || *end || !std::isfinite(v) || !ok(v))
          return "expected " + what + ": " + s;
        return std::string();
      },
      "");
}

CLI::Validator list_of(const CLI::Validator& item) {
  return CLI::Validator(
      [item](std::string& s) {
        for (std::string i : split_list(s)) {
          const std::string err = item(i);
          if (!err.empty()) return err;
        }
        return std::string();
      },
      "");
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::size_t p = 0;
  while (p <= s.size()) {
    const std::size_t q = s.find(',', p);
    out.push_back(s.substr(p, q == std::string::npos ? std::string::npos : q - p));
    if (q == std::string::npos) break;
    p = q + 1;
  }
  return out;
}

CLI::Option* add_planner(CLI::App* cmd, ink::PlannerKind* planner) {
  const auto& all = ink::all_planners();
  std::vector<ink::PlannerKind> kinds;
  std::string help;
  for (std::size_t i = 0; i < all.size(); ++i) {
    kinds.push_back(all[i].kind);
    if (i > 0) help += i + 1 == all.size() ? " or " : ", ";
    help += std::string(all[i].name) + (i == 0 ? " (default: " : " (") + all[i].description + ")";
  }
  return add_enum(cmd, "--planner", planner, kinds, help);
}

CLI::Option* add_seed(CLI::App* cmd, std::uint64_t* seed, const std::string& help) {
  return cmd->add_option("--seed", *seed, help)->type_name("S")->check(whole());
}

CLI::Option* add_task(CLI::App* cmd, std::string* task, const std::string& help,
                      const std::vector<std::string>& extra) {
  std::vector<std::string> names = ink::paper_task_names();
  names.insert(names.end(), extra.begin(), extra.end());
  return cmd->add_option("--task", *task, help)->type_name("T")->check(one_of(names));
}

Verbosity verbosity() {
  return g_verbosity;
}

void print_progress(double fraction, const std::string& what) {
  if (quiet()) return;
  using clock = std::chrono::steady_clock;
  static const bool tty = isatty(fileno(stderr));
  static const clock::time_point start = clock::now();
  static clock::time_point last{};
  const clock::time_point now = clock::now();
  const bool end = fraction >= 1.0;
  if (tty) {
    const int width = 20, filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * width);
    const double secs = std::chrono::duration<double>(now - start).count();
    char eta[32] = "";
    if (fraction > 0.01 && !end)
      std::snprintf(eta, sizeof eta, " ETA %.0f s", secs * (1 - fraction) / fraction);
    std::fprintf(stderr, "\r[%s%s] %3.0f%% %-90.90s%s", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), 100 * fraction, what.c_str(), eta);
  } else {
    if (!end && now - last < std::chrono::seconds(5)) return;
    std::fprintf(stderr, "%3.0f%% %s\n", 100 * fraction, what.c_str());
  }
  last = now;
  std::fflush(stderr);
}

void end_progress() {
  if (!quiet() && isatty(fileno(stderr))) std::fprintf(stderr, "\n");
}

}  // namespace inkctl
