#pragma once
// Training of a Policy on demonstrations: batch 1, one random demo step per iteration (a
// seeded splitmix64 stream picks the episode, the step and the augmentation), both modules
// one Adam step each. Checkpoints every `checkpoint_every` iterations and at the end; a
// resumed run reaches the same weights as an uninterrupted one.
//
// Checkpoint file OUT/checkpoint.inkckpt (binary, little-endian):
//   8 bytes  magic "INKCKPT\n", u32 format version (kCheckpointFormatVersion),
//   u32 header length L, L bytes JSON {"format": "inkstudio-checkpoint", "version",
//   "iteration", "iterations", "rng_state", "seed", "augment", "augmentation": {kind, fill,
//   rotation_sigma, shift_sigma, max_shift_px} (no fill: black), "labels" (canonical | raw), "checkpoint_every",
//   "policy": {net, correlation, rotations, crop, downsample, learning_rate, seed, init,
//   logit_scale, attention_frame (absent: false)},
//   "demos": [file names], "profile", "task" (optional)}, u64 length W, W bytes torch archive (weights of the
//   attention, key and query nets, both Adam states).
// Loss log OUT/loss.csv: iteration,attention_loss,transport_loss,seconds (rewritten
// atomically at every checkpoint; a resumed run keeps the rows up to its checkpoint).

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/learning/demo_dataset.h"
#include "core/learning/policy.h"
#include "core/util/progress.h"

namespace ink {

constexpr int kCheckpointFormatVersion = 1;

/// Training settings (all part of the checkpoint).
struct TrainConfig {
  PolicyConfig policy;
  int iterations = 1000;       ///< the paper's 1k
  int checkpoint_every = 100;  ///< 0 = only at the end
  std::uint64_t seed = 0;      ///< sampling + augmentation stream
  Augmentation augmentation;   ///< random rigid transform per sample (kind None: off)
  /// Rotation labels of symmetric objects (DemoStep::symmetry) taken modulo 2 pi / symmetry,
  /// so identical crops never get two bins; false: the oracle's raw bin (the A/B baseline,
  /// checkpoints made before the choice existed).
  bool canonical_bins = true;
  std::string profile = "paper";
  /// Iterations at which a copy of the checkpoint is kept as OUT/snapshot_<it>.inkckpt (to
  /// evaluate the same run at several budgets, e.g. 1000, 2000, 5000).
  std::vector<int> snapshots;
};

/// JSON form of a policy configuration (checkpoints, results), and back (throws ink::Error).
nlohmann::json to_json(const PolicyConfig& c);
PolicyConfig policy_config_from_json(const nlohmann::json& j, const std::string& file);

/// A loaded checkpoint.
struct Checkpoint {
  TrainConfig config;
  int iteration = 0;
  std::uint64_t rng_state = 0;
  std::vector<std::string> demos;  ///< demo file names (no folders), in dataset order
  std::string task;  ///< task of the demonstrations ("" in checkpoints that predate the field)
  std::string weights;             ///< Policy::save_state bytes
  nlohmann::json extra = nlohmann::json::object();  ///< unknown header fields, kept
};

/// The checkpoint file of `path`: path itself, or path/checkpoint.inkckpt when path is a run
/// folder (every loader below accepts either).
std::string checkpoint_path(const std::string& path);
/// Writes / reads a checkpoint file (atomic write; validated read, errors name the file).
void save_checkpoint(const std::string& path, const Checkpoint& c);
Checkpoint load_checkpoint(const std::string& path);
/// Policy of a loaded checkpoint (weights loaded; `file` names it in errors).
Policy make_policy(const Checkpoint& checkpoint, const std::string& file,
                   int threads = default_threads());
/// The checkpoint's header only (config, iteration, demos; `weights` left empty), read
/// without loading the weights: for listing runs. Same validation and errors as
/// load_checkpoint for the header.
Checkpoint load_checkpoint_header(const std::string& path);
/// Policy from a checkpoint file (weights loaded).
Policy load_policy(const std::string& checkpoint_file, int threads = default_threads());

/// One row of the loss log.
struct LossRow {
  int iteration = 0;
  double attention = 0, transport = 0, seconds = 0;
};

/// Reads a loss log (OUT/loss.csv). Throws ink::Error(file, "line N", reason) on a missing
/// or unreadable file, a wrong header, a malformed row or iterations that do not increase.
std::vector<LossRow> read_loss_log(const std::string& file);

/// One finished training iteration, as Trainer::run reports it to its iteration callback.
struct TrainIteration {
  LossRow losses;      ///< iteration, the two losses, training seconds including earlier sessions
  int iterations = 0;  ///< the run's total
  double rate = 0;     ///< iterations per second in this session
  double eta = 0;      ///< seconds left at that rate
};
/// Called on the training thread after every iteration.
using IterationFn = std::function<void(const TrainIteration&)>;

/// A training run found in a folder (find_runs).
struct RunInfo {
  std::string dir;         ///< the run folder
  std::string checkpoint;  ///< dir/checkpoint.inkckpt
  Checkpoint header;       ///< load_checkpoint_header (valid when error is empty)
  bool has_loss = false;   ///< the loss log has the checkpoint's iteration
  LossRow loss;            ///< that row of dir/loss.csv
  std::string error;       ///< the one-line error of an unreadable checkpoint
  std::string loss_error;  ///< the one-line error of an unreadable loss log
};
/// The runs under `dir`: dir itself and its sub-folders down to `depth` levels (an `inkctl
/// table` folder keeps its runs in runs/<task>_n<N>/) that hold a checkpoint, sorted by path.
/// A bad checkpoint or loss log is listed with its error, never thrown. Throws ink::Error
/// when `dir` is not a readable folder.
std::vector<RunInfo> find_runs(const std::string& dir, int depth = 2);

/// Outcome of Trainer::run.
enum class TrainStatus { Finished, Cancelled, Stopped };

/// Trains a policy, with checkpoints and a loss log in `out_dir`.
class Trainer {
 public:
  /// A fresh run on `demos` (non-empty; it must outlive the trainer, which keeps a pointer).
  Trainer(TrainConfig config, const DemoDataset& demos, std::string out_dir);
  /// Continues the run in `out_dir` (out_dir/checkpoint.inkckpt); the dataset must hold the
  /// checkpoint's demo files (ink::Error otherwise).
  static Trainer resume(const DemoDataset& demos, const std::string& out_dir,
                        int threads = default_threads());
  /// True when out_dir holds a checkpoint.
  static bool has_checkpoint(const std::string& out_dir);
  /// The snapshot file of iteration `it` in a run folder.
  static std::string snapshot_file(const std::string& out_dir, int it);
  /// Raises the run's iteration count (a finished or interrupted run continues to `iterations`,
  /// reaching what an uninterrupted run of that many iterations reaches) and adds snapshot
  /// iterations. Throws std::invalid_argument when `iterations` is below the current one.
  void extend(int iterations, const std::vector<int>& snapshots = {});
  /// The checkpoint file of a run folder.
  static std::string checkpoint_file(const std::string& out_dir);

  /// Runs until config.iterations (or `stop_at` iterations when > 0, leaving a checkpoint
  /// there: Stopped), the token is cancelled (checkpoint written: Cancelled) or done.
  /// `progress` receives the fraction and "iteration i/N: attention a, transport t, x it/s,
  /// ETA s".
  TrainStatus run(const ProgressFn& progress = {}, const CancelToken* cancel = nullptr,
                  int stop_at = 0);
  /// Numbers of every iteration (losses, rate, ETA) for live plots; called by run() on its
  /// thread after each iteration, before `progress`. Empty = none.
  void set_iteration_callback(IterationFn f) { on_iteration_ = std::move(f); }

  int iteration() const { return iteration_; }
  const TrainConfig& config() const { return config_; }
  const Policy& policy() const { return policy_; }
  const std::vector<LossRow>& losses() const { return losses_; }

 private:
  Trainer(TrainConfig config, const DemoDataset& demos, std::string out_dir, Policy policy);
  void write_checkpoint();
  TrainConfig config_;
  const DemoDataset* demos_;
  std::string out_dir_;
  Policy policy_;
  int iteration_ = 0;
  std::uint64_t rng_ = 0;
  std::vector<LossRow> losses_;
  double seconds_before_ = 0;  ///< training time of earlier sessions (resume)
  IterationFn on_iteration_;
};

/// Labels of a demo step in the learning image of `image` (pick and place pixels, bin of
/// place yaw - pick yaw; with `canonical`, the smallest bin equivalent under the moved
/// object's symmetry: bin mod k / gcd(symmetry, k)).
PlaceLabel demo_label(const DemoStep& step, const LearnImage& image, int rotations,
                      bool canonical = true);

}  // namespace ink
