#include "core/planning/circuit_planner.h"

#include <cmath>

#include "core/planning/cost_map.h"
#include "core/planning/surface_path.h"

namespace ink {

double circuit_reward(double mincost, double cost, double mu) {
  if (!(cost > 0)) return 0;
  return std::min(1.0, std::exp(mu * (mincost - cost) / cost));
}

namespace {
void fill_estimates(CircuitPlan& p, const Scene& s) {
  p.reward = p.feasible ? circuit_reward(p.mincost, p.length, s.reward.mu) : 0;
  p.resistance = p.feasible ? s.ink.sheet_resistance * p.length / s.ink.width : 0;
  p.ink_volume = p.feasible ? p.length * s.ink.width * s.ink.wet_thickness : 0;
}
}  // namespace

CircuitPlan plan_circuit(const Scene& scene, const Terrain& terrain, CircuitId circuit,
                         PlannerKind planner, const CancelToken* cancel) {
  CircuitPlan p;
  p.circuit = circuit;
  const CostMap map(scene, terrain, circuit);
  p.mincost = map.direct_length();
  const PathSearch r = find_path(map, planner, cancel);
  p.expanded = r.expanded;
  if (r.status == PathSearch::Status::Found) {
    p.feasible = true;
    p.path = surface_polyline(map, r.vertices);
    p.length = polyline_length(p.path);
  } else {
    p.reason = r.status == PathSearch::Status::Cancelled ? "cancelled" : r.reason;
  }
  fill_estimates(p, scene);
  return p;
}

InkStroke plan_stroke(const CircuitPlan& plan, const Scene& scene) {
  InkStroke s;
  s.circuit = plan.circuit;
  s.width = scene.ink.width;
  s.points = plan.path;
  return s;
}

ScenePlan plan_scene(const Scene& scene, PlannerKind planner, const CancelToken* cancel) {
  ScenePlan out;
  out.planner = planner;
  Terrain terrain = build_terrain(scene);
  for (CircuitId c : {CircuitId::A, CircuitId::B}) {
    CircuitPlan& p = out.circuits[static_cast<int>(c)];
    double drawn_len = 0;
    bool drawn = false;
    for (const auto& st : scene.strokes)
      if (st.circuit == c) {
        drawn = true;
        drawn_len += polyline_length(st.points);
      }
    if (drawn) {
      p.circuit = c;
      p.drawn = p.feasible = true;
      p.length = drawn_len;
      p.mincost = CostMap(scene, terrain, c).direct_length();
      for (const auto& st : scene.strokes)
        if (st.circuit == c) p.path.insert(p.path.end(), st.points.begin(), st.points.end());
      fill_estimates(p, scene);
      continue;
    }
    p = plan_circuit(scene, terrain, c, planner, cancel);
    if (p.feasible) paint_ink(terrain, plan_stroke(p, scene));
  }
  out.total_reward = scene.reward.weight_a * out.circuits[0].reward +
                     scene.reward.weight_b * out.circuits[1].reward;
  return out;
}

}  // namespace ink
