#pragma once
// Seeded generators for the seven paper tasks. The same (task, seed) gives the same scene.
//
// Object counts (our reading of the paper's Table I, see scenes/README.md):
//   remove-obstacle                        1 obstacle                       normal
//   remove-obstacles                       3 obstacles                      normal
//   bridge-forbidden-zone                  1 ramp, 1 zone                   normal
//   bridge-forbidden-zones                 2 ramps, 2 zones                 normal
//   draw-above-circuit                     1 ramp                           inverted
//   remove-obstacle+bridge-forbidden-zone  1 obstacle, 1 ramp, 1 zone       normal
//   all-in-one                             2 obstacles, 1 ramp, 1 zone      inverted
// Obstacles go to the waste zone (top-left corner). Each generated scene carries its expert
// solution in task.oracle; it is accepted only when that solution reaches a total reward of at
// least `solved` and the untouched scene scores at least `min_gain` less.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/util/progress.h"

namespace ink {

/// Total reward of running `actions` on `scene` by the paper's episode rule (empty = as is).
/// Injected by the caller (core/planning's run_episode), since scene/ cannot depend on planning.
using EpisodeScorer =
    std::function<double(const Scene& scene, const std::vector<OracleAction>& actions)>;

struct GeneratorOptions {
  double solved = 0.9;     ///< the oracle must reach at least this total reward
  double min_gain = 0.05;  ///< the scene before rearrangement must score at least this much less
  int max_attempts = 100;  ///< layouts tried per seed before giving up
};

/// What a generation produced: the scene and the scores that admitted it.
struct GeneratedTask {
  Scene scene;
  double reward_before = 0;
  double reward_after = 0;
  int attempts = 0;
};

/// Generates a scene of `task` (one of paper_task_names()) from `seed`.
/// Throws std::invalid_argument for an unknown task and ink::Error when no layout passed.
GeneratedTask generate_task(const std::string& task, std::uint64_t seed,
                            const EpisodeScorer& scorer, const GeneratorOptions& options = {},
                            const CancelToken* cancel = nullptr);

/// Deterministic 64-bit generator (splitmix64) with portable uniform doubles.
class SeededRng {
 public:
  explicit SeededRng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform integer in [0, n).
  int index(int n);

 private:
  std::uint64_t state_;
};

}  // namespace ink
