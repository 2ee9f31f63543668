#pragma once
// The paper's episode rule on the scene spec (no physics): pick-and-place actions move objects,
// circuits are drawn after all actions, or, with inverted electrodes, circuit A one step before
// the last action and B after it. Used by the task generators and the oracle; the simulation
// applies the same rule to its own world.

#include <vector>

#include "core/planning/circuit_planner.h"

namespace ink {

/// The height object `idx` of `s` rests at: the highest top of the other objects under its
/// footprint on the terrain raster (pixel centres, as build_terrain() of the rest shows them;
/// electrode bars and ink do not hold it up), 0 on the table. Costs the footprint's pixels
/// times the objects near it, not the whole raster.
double support_height(const Scene& s, int idx);

/// Moves `action.object` to `action.place`, resting on the highest surface under its new
/// footprint (other objects, or the table). Throws std::invalid_argument for an unknown id.
Scene apply_action(const Scene& scene, const OracleAction& action);

/// Result of an episode.
struct EpisodeOutcome {
  CircuitPlan circuits[2];  ///< each circuit as planned when it was drawn
  double total_reward = 0;
  Scene final_scene;  ///< after all actions, with both circuits as ink strokes
  /// The scene each circuit was planned on: A's (before the last action when the electrodes
  /// are inverted, else after all actions) and B's (after all actions, with A's ink). The cost
  /// map of circuit k is CostMap(planned_on[k], build_terrain(planned_on[k]), k).
  Scene planned_on[2];
};

/// Runs `actions` from `scene` by the paper's drawing rule and scores the circuits.
EpisodeOutcome run_episode(const Scene& scene, const std::vector<OracleAction>& actions,
                           PlannerKind planner, const CancelToken* cancel = nullptr);

}  // namespace ink
