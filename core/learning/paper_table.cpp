#include "core/learning/paper_table.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/learning/evaluator.h"
#include "core/scene/scene_io.h"
#include "core/util/atomic_file.h"
#include "core/util/csv_file.h"
#include "core/util/error.h"

namespace ink {
namespace {

constexpr char kTableHeader[] =
    "task,row,demos,mean_reward,std_error,episodes,paper,success_rate,gain";
/// table.csv as written before the success rate, gain and no-op row (still read).
constexpr char kOldTableHeader[] = "task,row,demos,mean_reward,std_error,episodes,paper";
const char* const kReferenceRows[] = {"oracle", "noop", "random"};

std::string cell_file(const TableOptions& o, const std::string& task, const std::string& row) {
  return table_cell_file(o.out_dir, task, row);
}

std::vector<std::string> tasks_of(const TableOptions& o) {
  return o.tasks.empty() ? paper_task_names() : o.tasks;
}
std::vector<int> demos_of(const TableOptions& o) {
  return o.demos.empty() ? o.profile.demos : o.demos;
}

bool read_cell(const std::string& file, nlohmann::json* j) {
  if (!std::filesystem::exists(file)) return false;
  try {
    *j = nlohmann::json::parse(read_file(file, 1 << 24));
    return j->contains("mean_reward");
  } catch (const std::exception&) {
    return false;  // damaged cell: recomputed
  }
}

/// A finished cell of `o`'s table: false when there is none (or it is damaged: recomputed);
/// throws when it was made with other settings (another profile, iterations or test episodes),
/// which must never be skipped as done nor shown under this profile's name.
bool read_cell(const std::string& file, const TableOptions& o, nlohmann::json* j) {
  if (!read_cell(file, j)) return false;
  auto clash = [&](const std::string& field, const std::string& have, const std::string& want) {
    throw Error(file, field,
                "made with " + have + ", this table asks for " + want +
                    " (use another --out, or delete the cell to redo it)");
  };
  const std::string profile = j->value("profile", std::string());
  if (!profile.empty() && profile != o.profile.name)
    clash("profile", "the " + profile + " profile", "the " + o.profile.name + " one");
  const int episodes = j->value("episodes", -1);
  if (episodes >= 0 && episodes != o.profile.eval_episodes)
    clash("episodes", std::to_string(episodes) + " test episodes",
          std::to_string(o.profile.eval_episodes));
  const int iterations = j->value("iterations", -1);
  if (iterations >= 0 && iterations != o.profile.iterations)
    clash("iterations", std::to_string(iterations) + " iterations",
          std::to_string(o.profile.iterations));
  return true;
}

}  // namespace

std::string table_profile(const std::string& out_dir) {
  const std::filesystem::path cells = std::filesystem::path(out_dir) / "cells";
  std::error_code ec;
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(cells, ec))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());  // the same answer whatever the directory order
  for (const std::string& f : files) {
    nlohmann::json j;
    if (read_cell(f, &j) && j.value("profile", std::string()) != "") return j["profile"];
  }
  return {};
}

LearningProfile learning_profile(const std::string& name) {
  LearningProfile p;
  p.name = name;
  p.eval_episodes = 100;  // the paper's table caption: 100 tests per cell
  if (name == "quick") {
    p.policy.net = NetSize::Light;
    p.policy.downsample = 2;
    p.policy.crop = 32;  // the same 16 cm as the paper's 64 px at 2.5 mm
    // The paper's 1,000 iterations: at 400 the n = 100 cells are undertrained (all-in-one
    // n100 0.555 at 400, 0.877 at 700, 0.866 at 1,000; docs/learning.md, "The quick
    // profile's iterations").
    p.iterations = 1000;
    p.eval_episodes = 50;
    p.checkpoint_every = 100;
  } else if (name != "paper") {
    throw std::invalid_argument("unknown learning profile " + name + " (paper or quick)");
  }
  return p;
}

bool is_learning_profile(const std::string& name) {
  return name == "paper" || name == "quick";
}

double paper_reward(const std::string& task, int demos) {
  static const std::map<std::string, std::vector<double>> t = {
      {"remove-obstacle", {1.00, 1.00, 1.00}},
      {"remove-obstacles", {0.94, 0.79, 0.97}},
      {"bridge-forbidden-zone", {0.98, 0.98, 0.94}},
      {"bridge-forbidden-zones", {0.86, 0.90, 0.95}},
      {"draw-above-circuit", {0.71, 0.87, 0.92}},
      {"remove-obstacle+bridge-forbidden-zone", {0.74, 0.81, 0.88}},
      {"all-in-one", {0.30, 0.42, 0.77}}};
  const auto it = t.find(task);
  if (it == t.end()) return -1;
  return demos == 1     ? it->second[0]
         : demos == 10  ? it->second[1]
         : demos == 100 ? it->second[2]
                        : -1;
}

bool run_paper_table(const TableOptions& o, const ProgressFn& progress, const CancelToken* cancel) {
  std::filesystem::create_directories(o.out_dir + "/cells");
  Environment env;
  const auto tasks = tasks_of(o);
  const auto demos = demos_of(o);
  int max_demos = 0;
  for (int n : demos) max_demos = std::max(max_demos, n);
  const int cells = static_cast<int>(tasks.size() * (demos.size() + (o.references ? 3 : 0)));
  int done = 0;
  auto say = [&](const std::string& s) {
    if (progress) progress(static_cast<double>(done) / std::max(cells, 1), s);
  };
  for (const std::string& task : tasks) {
    if (o.references) {
      for (const std::string row : kReferenceRows) {
        const std::string f = cell_file(o, task, row);
        nlohmann::json j;
        if (!read_cell(f, o, &j)) {
          say(task + " " + row + ": evaluating");
          const Agent a = row == "oracle" ? oracle_agent() : random_agent(o.seed);
          const EvalReport r =
              row == "noop"
                  ? evaluate_noop(task, o.profile.eval_episodes, o.seed, PlannerKind::AnyAngle,
                                  cancel)
                  : evaluate(env, task, o.profile.eval_episodes, o.seed, a, row, {}, cancel);
          if (r.cancelled) return false;
          nlohmann::json out = r.to_json();
          out["profile"] = o.profile.name;
          write_file_atomic(f, out.dump(2) + "\n");
        }
        ++done;
      }
    }
    bool have_all = true;
    nlohmann::json tmp;
    for (int n : demos) have_all &= read_cell(cell_file(o, task, "n" + std::to_string(n)), o, &tmp);
    if (have_all) {
      done += static_cast<int>(demos.size());
      continue;
    }
    DemoOptions d;
    d.task = task;
    d.episodes = max_demos;
    d.seed = o.seed;
    say(task + ": demonstrations");
    const DemoReport dr = generate_demos(env, d, o.out_dir + "/demos", {}, cancel);
    if (dr.cancelled) return false;
    for (int n : demos) {
      const std::string row = "n" + std::to_string(n);
      const std::string f = cell_file(o, task, row);
      nlohmann::json j;
      if (read_cell(f, o, &j)) {
        ++done;
        continue;
      }
      const DemoDataset ds = DemoDataset::load(table_demos_dir(o.out_dir, task), n);
      if (ds.size() == 0)
        throw Error(table_demos_dir(o.out_dir, task), "", "no demonstrations accepted");
      const std::string run = table_run_dir(o.out_dir, task, n);
      TrainConfig tc;
      tc.policy = o.profile.policy;
      tc.policy.threads = o.threads;
      tc.policy.seed = o.seed;
      tc.iterations = o.profile.iterations;
      tc.checkpoint_every = o.profile.checkpoint_every;
      tc.seed = o.seed;
      tc.profile = o.profile.name;
      Trainer t =
          Trainer::has_checkpoint(run) ? Trainer::resume(ds, run, o.threads) : Trainer(tc, ds, run);
      if (t.config().profile != tc.profile || t.config().iterations != tc.iterations ||
          t.config().seed != tc.seed)
        throw Error(Trainer::checkpoint_file(run), "profile",
                    "an interrupted run of the " + t.config().profile + " profile (" +
                        std::to_string(t.config().iterations) + " iterations, seed " +
                        std::to_string(t.config().seed) + "), this table asks for " +
                        tc.profile + " (" + std::to_string(tc.iterations) + ", seed " +
                        std::to_string(tc.seed) + "): use another --out");
      const TrainStatus st =
          t.run([&](double, const std::string& s) { say(task + " " + row + ": " + s); }, cancel);
      if (st != TrainStatus::Finished) return false;
      say(task + " " + row + ": evaluating");
      const EvalReport r = evaluate(env, task, o.profile.eval_episodes, o.seed,
                                    policy_agent(t.policy()), row, {}, cancel);
      if (r.cancelled) return false;
      nlohmann::json out = r.to_json();
      out["demos"] = ds.size();
      out["demos_wanted"] = n;
      out["iterations"] = t.iteration();
      out["train_seconds"] = t.losses().empty() ? 0.0 : t.losses().back().seconds;
      out["profile"] = o.profile.name;
      // The training settings the cell was made with (the checkpoint has them too).
      out["policy"] = to_json(t.config().policy);
      out["augmentation"] = to_string(t.config().augmentation.kind);
      out["augmentation_fill"] = to_string(t.config().augmentation.fill);
      out["labels"] = t.config().canonical_bins ? "canonical" : "raw";
      write_file_atomic(f, out.dump(2) + "\n");
      ++done;
    }
  }
  write_paper_table(o);
  return true;
}

namespace {

std::string fixed2(double v) {
  std::ostringstream p;
  p.precision(2);
  p << std::fixed << v;
  return p.str();
}

/// Normalised gain (learned - noop) / (oracle - noop), or a negative-infinity marker when the
/// references are missing or the oracle does not beat the no-op (no room to gain).
double normalised_gain(double learned, const nlohmann::json& oracle, const nlohmann::json& noop) {
  if (!oracle.contains("mean_reward") || !noop.contains("mean_reward")) return std::nan("");
  const double o = oracle["mean_reward"].get<double>(), n = noop["mean_reward"].get<double>();
  return o - n > 0.01 ? (learned - n) / (o - n) : std::nan("");
}

}  // namespace

void write_paper_table(const TableOptions& o) {
  const auto demos = demos_of(o);
  std::ostringstream md, csv;
  md << "| task | row |";
  for (int n : demos) md << " n=" << n << " (paper) |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < demos.size(); ++i) md << "---|";
  md << "\n";
  csv.precision(6);
  csv << kTableHeader << "\n";
  for (const std::string& task : tasks_of(o)) {
    std::map<std::string, nlohmann::json> ref;
    for (const std::string row : kReferenceRows) {
      nlohmann::json j;
      if (read_cell(cell_file(o, task, row), o, &j)) ref[row] = j;
    }
    md << "| " << task << " | learned (" << o.profile.name << ") |";
    for (int n : demos) {
      nlohmann::json j;
      const double paper = paper_reward(task, n);
      const std::string pp = paper >= 0 ? fixed2(paper) : "-";
      if (read_cell(cell_file(o, task, "n" + std::to_string(n)), o, &j)) {
        const double m = j["mean_reward"].get<double>();
        const double sr = j.value("success_rate", std::nan(""));
        const double g = normalised_gain(m, ref["oracle"], ref["noop"]);
        md << " " << fixed2(m) << " +- " << fixed2(j["std_error"].get<double>()) << " (" << pp
           << ")";
        if (std::isfinite(sr)) md << " s " << static_cast<int>(std::lround(100 * sr)) << "%";
        if (std::isfinite(g)) md << " g " << fixed2(g);
        md << " |";
        csv << task << ",learned," << n << "," << m << "," << j["std_error"].get<double>() << ","
            << j["episodes"].get<int>() << "," << paper << ","
            << (std::isfinite(sr) ? std::to_string(sr) : "") << ","
            << (std::isfinite(g) ? std::to_string(g) : "") << "\n";
      } else {
        md << " - (" << pp << ") |";
      }
    }
    md << "\n";
    for (const std::string row : kReferenceRows) {
      if (!ref.count(row)) continue;
      const nlohmann::json& j = ref[row];
      const double sr = j.value("success_rate", std::nan(""));
      std::string cell = fixed2(j["mean_reward"].get<double>()) + " +- " +
                         fixed2(j["std_error"].get<double>());
      if (std::isfinite(sr)) cell += " s " + std::to_string(std::lround(100 * sr)) + "%";
      md << "| " << task << " | " << row << " |";
      for (std::size_t i = 0; i < demos.size(); ++i) md << " " << cell << " |";
      md << "\n";
      csv << task << "," << row << ",," << j["mean_reward"].get<double>() << ","
          << j["std_error"].get<double>() << "," << j["episodes"].get<int>() << ",,"
          << (std::isfinite(sr) ? std::to_string(sr) : "") << ",\n";
    }
  }
  md << "\nEach cell: mean total reward +- standard error over the test episodes (the paper's "
        "number in brackets); s = success rate (both circuits drawn); g = normalised gain "
        "(learned - noop) / (oracle - noop). noop: no action, the circuits drawn on the "
        "initial scene.\n";
  std::filesystem::create_directories(o.out_dir);
  write_file_atomic(o.out_dir + "/table.md", md.str());
  write_file_atomic(o.out_dir + "/table.csv", csv.str());
}

std::vector<TableRow> read_paper_table(const std::string& out_dir) {
  const std::string file = out_dir + "/table.csv";
  std::vector<TableRow> rows;
  // Tables written before the success rate and gain columns are read too.
  const std::string text = std::filesystem::exists(file) ? read_file(file, 1 << 24) : "";
  const bool old = text.rfind(std::string(kOldTableHeader) + "\n", 0) == 0;
  read_csv(file, old ? kOldTableHeader : kTableHeader, [&](const std::vector<std::string>& f,
                                                           const std::string& where) {
    TableRow r;
    r.task = f[0];
    r.row = f[1];
    if (r.row != "learned" && r.row != "oracle" && r.row != "noop" && r.row != "random")
      throw Error(file, where, "row: expected learned, oracle, noop or random: " + r.row);
    if (r.row == "learned") {
      const double d = csv_number(file, where, "demos", f[2]);
      if (!(d >= 1 && d < 1e9) || d != static_cast<int>(d))
        throw Error(file, where, "demos: expected a positive integer: " + f[2]);
      r.demos = static_cast<int>(d);
    }
    r.mean_reward = csv_number(file, where, "mean_reward", f[3]);
    r.std_error = csv_number(file, where, "std_error", f[4]);
    r.episodes = static_cast<int>(csv_number(file, where, "episodes", f[5]));
    r.paper = r.row == "learned" ? paper_reward(r.task, r.demos) : -1;
    if (!old) {
      if (!f[7].empty()) r.success_rate = csv_number(file, where, "success_rate", f[7]);
      if (!f[8].empty()) r.gain = csv_number(file, where, "gain", f[8]);
    }
    rows.push_back(r);
  });
  return rows;
}

}  // namespace ink
