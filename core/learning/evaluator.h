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
/// Uniformly random pick and place points in the workspace and random yaws (seeded). Most of
/// its picks close on nothing, so it mostly scores what doing nothing scores (the no-op row).
Agent random_agent(std::uint64_t seed);

/// One step of a test episode: what the agent chose and what came of it.
struct EvalStep {
  Action action;               ///< the agent's pick and place poses
  int pick_col = 0, pick_row = 0, place_col = 0, place_row = 0;  ///< observation pixels
  bool has_oracle = false;     ///< the oracle had an action for this step
  Action oracle;               ///< the oracle's action on the same world
  PrimitiveStatus pick = PrimitiveStatus::Ok, place = PrimitiveStatus::Ok;
};

/// One test episode.
struct EpisodeResult {
  std::uint64_t seed = 0;
  double reward = 0;
  int steps = 0;
  int pick_failures = 0, place_failures = 0;  ///< primitives that did not return Ok
  bool success = false;  ///< both circuits drawn (feasible when their turn came)
  double reward_a = 0, reward_b = 0;  ///< per circuit
  std::vector<EvalStep> step_log;
};

/// Evaluation summary.
struct EvalReport {
  std::string task, agent;
  std::vector<EpisodeResult> episodes;
  int skipped_seeds = 0;  ///< test seeds whose scene the generator could not build
  double mean = 0, std_error = 0;
  double success_rate = 0;  ///< fraction of episodes with both circuits drawn
  int pick_failures = 0, place_failures = 0;
  bool cancelled = false;
  nlohmann::json to_json() const;
};

/// Runs `episodes` test episodes of `task` on test seeds test_seed(seed, i) (skipping seeds
/// without a scene). Cancellation keeps the episodes finished so far.
EvalReport evaluate(Environment& env, const std::string& task, int episodes, std::uint64_t seed,
                    const Agent& agent, const std::string& agent_name,
                    const ProgressFn& progress = {}, const CancelToken* cancel = nullptr);

/// Runs `episodes` episodes of one scene (an authored layout such as the paper's real-world
/// one), episode i with seed `seed + i` (camera noise, when the environment has it); `name`
/// labels the report's task.
EvalReport evaluate_scene(Environment& env, const Scene& scene, const std::string& name,
                          int episodes, std::uint64_t seed, const Agent& agent,
                          const std::string& agent_name, const ProgressFn& progress = {},
                          const CancelToken* cancel = nullptr);

/// The no-op reference on the same test seeds: no action at all, the circuits planned and
/// drawn on each initial scene by the paper's rule (run_episode with no actions; agent
/// "noop"). What a learned policy must beat to have learned anything.
EvalReport evaluate_noop(const std::string& task, int episodes, std::uint64_t seed,
                         PlannerKind planner = PlannerKind::AnyAngle,
                         const CancelToken* cancel = nullptr);
/// The no-op episode of one scene (`seed` only labels it).
EpisodeResult noop_episode(const Scene& scene, std::uint64_t seed = 0,
                           PlannerKind planner = PlannerKind::AnyAngle,
                           const CancelToken* cancel = nullptr);

}  // namespace ink
