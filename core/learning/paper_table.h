#pragma once
// The paper's results table (average total reward per task and number of demonstrations)
// reproduced end to end: demonstrations, training, evaluation, for the `paper` or the
// `quick` profile, with three reference rows per task (oracle, no-op, random policy) and the paper's
// numbers beside. Resumable: every finished cell is a JSON file that is skipped on a rerun,
// an interrupted training resumes from its checkpoint, demo generation from its files.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/learning/table_layout.h"  // where a run keeps what
#include "core/learning/trainer.h"
#include "core/util/progress.h"

namespace ink {

/// Settings of one table profile.
struct LearningProfile {
  std::string name;        ///< "paper" or "quick"
  PolicyConfig policy;     ///< networks
  int iterations = 1000;   ///< training iterations per cell
  int eval_episodes = 50;  ///< test episodes per cell (and per reference row)
  std::vector<int> demos{1, 10, 100};
  int checkpoint_every = 100;
};

/// paper: 320 x 240, ResNet43_8s, k = 8, crop 64, 1,000 iterations, 100 test episodes.
/// quick: see docs/learning.md (light nets on the 2x-downsampled image, the same 1,000
/// iterations, 50 test episodes) so the 21 cells finish in about 2 hours on 2 cores.
LearningProfile learning_profile(const std::string& name);
/// True for "paper" and "quick".
bool is_learning_profile(const std::string& name);

/// The paper's Table numbers for (task, demos), or a negative value if it has none.
double paper_reward(const std::string& task, int demos);

/// Options of a table run.
struct TableOptions {
  LearningProfile profile;
  std::string out_dir;
  std::vector<std::string> tasks;  ///< empty = all seven
  std::vector<int> demos;          ///< empty = the profile's
  std::uint64_t seed = 0;
  int threads = default_threads();
  bool references = true;  ///< oracle, no-op and random rows
};

/// Runs (or resumes) every missing cell, then writes out_dir/table.md and table.csv.
/// Returns false when cancelled (finished cells stay).
bool run_paper_table(const TableOptions& options, const ProgressFn& progress = {},
                     const CancelToken* cancel = nullptr);

/// The profile the finished cells in OUT/cells were made with (their "profile" field, the
/// first cell by name that has one), or "" where there is none: a table folder's profile.
std::string table_profile(const std::string& out_dir);

/// Writes table.md / table.csv from the cell files present (missing cells shown as "-").
void write_paper_table(const TableOptions& options);

/// One row of table.csv: a learned cell (demos >= 1) or a reference row (oracle, noop,
/// random; demos 0).
struct TableRow {
  std::string task, row;  ///< row: "learned", "oracle", "noop" or "random"
  int demos = 0;
  double mean_reward = 0, std_error = 0;
  int episodes = 0;
  double paper = -1;  ///< paper_reward(task, demos), negative where the paper has none
  double success_rate = -1;  ///< both circuits drawn; negative where the cell has none
  /// (learned - noop) / (oracle - noop) of a learned cell; NaN where a reference is missing
  double gain = std::nan("");
};
/// Reads OUT/table.csv as write_paper_table writes it. Throws ink::Error(file, "line N",
/// reason) on a missing file, a wrong header or a malformed row.
std::vector<TableRow> read_paper_table(const std::string& out_dir);

}  // namespace ink
