#pragma once
// Why a circuit cannot be drawn (or makes a detour), and what single move would fix it.
//
// blocked_by: the free pixels of a circuit's cost map fall into 4-connected regions; the items
// (objects, forbidden zones, the other circuit's ink or electrodes, the table edge) that shape
// the region of either electrode and reach at least one other region are the cut between them;
// an electrode covered or hemmed in names what covers it. The cut's narrowest place is the
// closest pair of pixels of the two electrodes' regions.
// suggestions: for each such item the one change that could fix it (remove the object to the
// waste zone; a ramp, the scene's own if it has one, across the zone or the ink line at poses
// proposed along the circuit's direct line), each checked by re-planning the whole scene; the
// same for a feasible circuit whose reward is below `detour_below` with the items near its path.

#include <array>
#include <string>
#include <vector>

#include "core/planning/circuit_planner.h"
#include "core/util/progress.h"

namespace ink {

/// Something that separates a circuit's electrodes.
struct BlockingItem {
  enum class Kind { Object, Zone, Ink, Electrode, TableEdge };
  Kind kind = Kind::Object;
  std::string id;  ///< object or zone id; "A" / "B" for that circuit's ink or electrode
  /// "obstacle1", "forbidden zone zone1", "circuit A's ink", "circuit A's electrode",
  /// "the table edge".
  std::string text() const;
};

/// One change to the scene and what it does, checked by re-planning.
struct Suggestion {
  enum class Kind { RemoveObject, RampOverZone, RampOverInk };
  Kind kind = Kind::RemoveObject;
  std::string target;   ///< the item it fixes (object id, zone id, the ink's circuit)
  std::string object;   ///< the object moved: the one removed, or the ramp ("" = a new ramp)
  Pose2 pose;           ///< where the object goes (the waste zone, the ramp's pose)
  bool taken_away = false;  ///< RemoveObject in a scene without a waste zone: off the table
  double reward_before = 0, reward_after = 0;  ///< total reward of the scene
  bool feasible_after = false;                 ///< the diagnosed circuit can be drawn then
  /// "remove obstacle1 (to the waste zone)", "a ramp (ramp1) across circuit A's ink at (312,
  /// 260) mm, 90 deg".
  std::string text() const;
};

/// What is known about one circuit.
struct CircuitDiagnosis {
  CircuitId circuit = CircuitId::A;
  bool feasible = false;
  std::vector<BlockingItem> blocked_by;  ///< infeasible: the cut between its electrodes
  bool has_cut = false;
  Vec2 cut;  ///< infeasible: the cut's narrowest place (or the blocked electrode's contact)
  std::vector<Suggestion> suggestions;  ///< best first (feasible after, then reward)
  bool no_single_move = false;          ///< infeasible and no single move makes it feasible
};

struct DiagnosisOptions {
  double min_gain = 0.01;      ///< a detour suggestion must raise the total reward this much
  double detour_below = 0.99;  ///< feasible circuits below this reward get detour suggestions
  int max_suggestions = 3;
};

/// Diagnoses both circuits of `plan` (plan_scene(scene, planner)). Cancellable (returns what it
/// has); about 10-40 ms on the shipped scenes.
std::array<CircuitDiagnosis, 2> diagnose_scene(const Scene& scene, const ScenePlan& plan,
                                                PlannerKind planner,
                                                const DiagnosisOptions& options = {},
                                                const CancelToken* cancel = nullptr);

/// The scene with a suggestion applied (what diagnose_scene re-planned).
Scene apply_suggestion(const Scene& scene, const ScenePlan& plan, CircuitId circuit,
                       const Suggestion& s);

}  // namespace ink
