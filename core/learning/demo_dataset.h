#pragma once
// Oracle demonstrations: generation with the Environment (reward-filtered), one versioned
// file per episode, validated on load, and the dataset of a task folder.
//
// Episode file DIR/<task>/episode_<seed>.inkdemo (binary, little-endian):
//   8 bytes  magic "INKDEMO\n"
//   u32      format version (kDemoFormatVersion)
//   u32      header length L, then L bytes of JSON: {"format": "inkstudio-demo", "version",
//            "task", "seed", "reward", "threshold", "steps": [{"pick": {x, y, yaw},
//            "place": {...}, "symmetry", "cols", "rows", "resolution"}], ...unknown fields
//            kept}. Version 2: with inverted electrodes the last step's observation shows
//            circuit A's ink, and each step names the rotational symmetry of the object
//            moved; version 1 files (the last step blind to A's ink) are read for viewing
//            but refused for training and reuse.
//   u64      payload length P (zlib), u64 raw length, u32 CRC-32 of the raw bytes, P bytes:
//            per step the colormap (rows x cols x RGB8, row 0 at y = 0), then the heightmap
//            (rows x cols float32 meters).
// Train seeds are even (2 (S + i)), test seeds odd (2 (S + i) + 1): disjoint whatever S.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/sim/environment.h"
#include "core/util/progress.h"

namespace ink {

constexpr int kDemoFormatVersion = 2;

/// Seed of the i-th training (demonstration) episode of base seed `base`.
std::uint64_t train_seed(std::uint64_t base, int i);
/// Seed of the i-th test episode: never a train seed.
std::uint64_t test_seed(std::uint64_t base, int i);

/// One recorded step: the observation the policy would see, and the oracle's action.
struct DemoStep {
  FusedHeightmap observation;  ///< cols, rows, resolution, height, rgb (seen/filled not stored)
  Action action;
  int symmetry = 1;  ///< rotational_symmetry() of the object moved (1 in version-1 files)
};

/// One accepted demonstration episode.
struct DemoEpisode {
  int version = kDemoFormatVersion;  ///< file format version it was read from
  std::string task;
  std::uint64_t seed = 0;
  double reward = 0;     ///< the episode's final total reward
  double threshold = 0;  ///< the reward filter it passed
  std::vector<DemoStep> steps;
  nlohmann::json extra = nlohmann::json::object();  ///< unknown header fields, kept
};

/// File name of an episode ("episode_<seed>.inkdemo").
std::string demo_file_name(std::uint64_t seed);
/// Writes an episode atomically. Throws ink::Error on failure.
void save_demo(const std::string& path, const DemoEpisode& demo);
/// Reads and validates an episode; a truncated, corrupt, foreign or misnamed file throws
/// ink::Error("path", field, reason).
DemoEpisode load_demo(const std::string& path);
/// Throws ink::Error(path, "version", reason) for a file of a format too old to train on or
/// to reuse (version 1: the last step's observation does not show circuit A's ink).
void require_current_demo(const DemoEpisode& demo, const std::string& path);
/// The task folder of `dir`: dir itself when it holds episode files, else its only
/// sub-folder that does (an `inkctl demos --out` folder with one task in it). Throws
/// ink::Error naming the folder when there is none, or several tasks to choose from.
std::string demo_task_dir(const std::string& dir);

/// Settings of a demonstration run.
struct DemoOptions {
  std::string task;
  int episodes = 10;       ///< accepted episodes wanted
  std::uint64_t seed = 0;  ///< base seed (train seeds 2 (seed + i))
  double threshold = 0.9;  ///< keep an episode when its final reward reaches this
  int max_tries = 0;       ///< seeds tried at most (0 = 3 * episodes + 20)
};

/// What a demonstration run did.
struct DemoReport {
  int accepted = 0;  ///< episodes written (or found valid from an earlier run)
  int rejected = 0;  ///< oracle episodes below the threshold
  int no_scene = 0;  ///< seeds for which the task generator found no layout
  int tries = 0;     ///< seeds tried
  std::vector<std::uint64_t> accepted_seeds;
  std::vector<std::pair<std::uint64_t, double>> rejected_seeds;  ///< seed, reward
  bool cancelled = false;
};

/// Runs oracle episodes of options.task into out_dir/<task>/ until `episodes` are accepted.
/// Resumable: valid episode files already there count as accepted, seeds listed as rejected
/// in out_dir/<task>/demos.json are not rerun. Writes demos.json (the report) atomically after
/// every episode.
DemoReport generate_demos(Environment& env, const DemoOptions& options, const std::string& out_dir,
                          const ProgressFn& progress = {}, const CancelToken* cancel = nullptr);

/// Runs the oracle through one episode of `task` from `seed` (no filtering, nothing written).
/// Throws ink::Error when the generator finds no layout for the seed.
DemoEpisode record_oracle_episode(Environment& env, const std::string& task, std::uint64_t seed);

/// The demonstrations of one task folder, in seed order (the order they were accepted).
class DemoDataset {
 public:
  /// Lists and validates every episode file of `task_dir` (throws ink::Error on the first bad
  /// file, naming it). `limit` > 0 keeps only the first `limit` episodes.
  static DemoDataset load(const std::string& task_dir, int limit = 0);
  int size() const { return static_cast<int>(episodes_.size()); }
  const DemoEpisode& episode(int i) const { return episodes_[i]; }
  const std::vector<std::string>& files() const { return files_; }

 private:
  std::vector<DemoEpisode> episodes_;
  std::vector<std::string> files_;
};

/// Mean and standard deviation of colour (c / 255 over R, G, B) and height (meters) over every
/// pixel of every step: how the normalisation constants of learning_image.h were measured.
struct DemoStatistics {
  double color_mean = 0, color_std = 0, height_mean = 0, height_std = 0;
  long long pixels = 0;
};
/// Accumulates the statistics of a dataset into `stats` (call once per task folder).
void accumulate_statistics(const DemoDataset& ds, DemoStatistics* sums);
/// Turns accumulated sums into means and standard deviations.
DemoStatistics finish_statistics(const DemoStatistics& sums);

}  // namespace ink
