#pragma once
// Plans the two ink circuits of a scene and scores them (paper reward + electrical estimate).
// Circuit A (robot+ to power+) is planned first and becomes ink; then circuit B, which must not
// touch A's ink except from a deck at least planner.insulation_height above it.

#include <string>
#include <vector>

#include "core/planning/path_search.h"
#include "core/scene/scene.h"
#include "core/terrain/terrain.h"

namespace ink {

/// One circuit's plan and what it costs.
struct CircuitPlan {
  CircuitId circuit = CircuitId::A;
  bool feasible = false;
  bool drawn = false;        ///< already ink in the scene (length taken from the strokes)
  std::string reason;        ///< why it is infeasible
  std::vector<Vec3> path;    ///< 3D polyline on the surface, meters
  double length = 0;         ///< planned 3D length ("cost"), meters
  double mincost = 0;        ///< direct electrode-to-electrode 3D length, meters
  double reward = 0;         ///< exp(mu * (mincost - cost) / cost), 0 when infeasible
  double resistance = 0;     ///< ohms: sheet_resistance * length / ink width
  double ink_volume = 0;     ///< cubic meters: length * width * wet thickness
  std::size_t expanded = 0;  ///< search nodes expanded
};

/// Both circuits and the weighted total.
struct ScenePlan {
  PlannerKind planner = PlannerKind::AnyAngle;
  CircuitPlan circuits[2];
  double total_reward = 0;  ///< weight_a * rA + weight_b * rB
};

/// Paper reward of one circuit: exp(mu * (mincost - cost) / cost); 0 when cost <= 0.
double circuit_reward(double mincost, double cost, double mu);

/// Plans one circuit on a terrain of the scene (ink already painted on it counts).
CircuitPlan plan_circuit(const Scene& scene, const Terrain& terrain, CircuitId circuit,
                         PlannerKind planner, const CancelToken* cancel = nullptr);

/// True when the circuit's ink on the terrain joins its two electrode contacts (8-connected
/// ink pixels from within one pixel of one contact to within one pixel of the other).
/// The scene `circuit` is planned on in plan_scene(): `scene` itself for A; for B, `scene` with
/// A's planned ink as one more stroke when `plan` plans A (feasible, not drawn before), so B's
/// cost map keeps its clearance from that ink. Its terrain is build_terrain() of it.
Scene circuit_scene(const Scene& scene, const ScenePlan& plan, CircuitId circuit);
/// The cost map `circuit` of `plan` was planned on: that of circuit_scene() on its terrain
/// (what the Heightmap tab's cost map layers show).
CostMap circuit_cost_map(const Scene& scene, const ScenePlan& plan, CircuitId circuit);

bool circuit_drawn(const Scene& scene, const Terrain& terrain, CircuitId circuit);

/// Plans A, paints it as ink, then plans B. A circuit whose strokes in the scene already join
/// its electrodes is reported as drawn (its length is the strokes' length); one whose strokes
/// do not is planned (its own ink does not hinder it).
ScenePlan plan_scene(const Scene& scene, PlannerKind planner, const CancelToken* cancel = nullptr);
/// The same on a given terrain of the scene: a measured surface (measured_terrain(), e.g. of a
/// camera capture) or build_terrain(scene).
ScenePlan plan_scene(const Scene& scene, const Terrain& terrain, PlannerKind planner,
                     const CancelToken* cancel = nullptr);

/// The ink stroke a feasible plan leaves on the surface.
InkStroke plan_stroke(const CircuitPlan& plan, const Scene& scene);

}  // namespace ink
