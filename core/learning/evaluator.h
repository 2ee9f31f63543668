#pragma once
// Evaluation of an agent (a trained Policy, the oracle, a random policy) on unseen test
// episodes of a task in the Environment: per step the agent's action is executed by
// pick-and-place, circuits are drawn by the paper's rule, the episode's total reward counts.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/learning/policy.h"
#include "core/sim/environment.h"
#include "core/util/progress.h"

namespace ink {

/// Chooses the next action from the current observation (the environment is there for the
/// oracle only; learned agents must not look at it).
using Agent = std::function<Action(const Observation&, const Environment&)>;

/// The learned policy's action on the fused heightmap.
Agent policy_agent(const Policy& policy);
/// The oracle (Environment::oracle_action; a do-nothing action once it has none).
Agent oracle_agent();
/// Uniformly random pick and place points in the workspace and random yaws (seeded).
Agent random_agent(std::uint64_t seed);

/// One test episode.
struct EpisodeResult {
  std::uint64_t seed = 0;
  double reward = 0;
  int steps = 0;
  int pick_failures = 0, place_failures = 0;  ///< primitives that did not return Ok
};

/// Evaluation summary.
struct EvalReport {
  std::string task, agent;
  std::vector<EpisodeResult> episodes;
  int skipped_seeds = 0;  ///< test seeds whose scene the generator could not build
  double mean = 0, std_error = 0;
  int pick_failures = 0, place_failures = 0;
  bool cancelled = false;
  nlohmann::json to_json() const;
};

/// Runs `episodes` test episodes of `task` on test seeds test_seed(seed, i) (skipping seeds
/// without a scene). Cancellation keeps the episodes finished so far.
EvalReport evaluate(Environment& env, const std::string& task, int episodes, std::uint64_t seed,
                    const Agent& agent, const std::string& agent_name,
                    const ProgressFn& progress = {}, const CancelToken* cancel = nullptr);

}  // namespace ink
