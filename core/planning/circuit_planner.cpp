#include "core/planning/circuit_planner.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>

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
    p.path = path_polyline(map, r);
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

Scene circuit_scene(const Scene& scene, const ScenePlan& plan, CircuitId circuit) {
  Scene out = scene;
  if (circuit == CircuitId::B && plan.circuits[0].feasible && !plan.circuits[0].drawn)
    out.strokes.push_back(plan_stroke(plan.circuits[0], scene));
  return out;
}

CostMap circuit_cost_map(const Scene& scene, const ScenePlan& plan, CircuitId circuit) {
  const Scene on = circuit_scene(scene, plan, circuit);
  return CostMap(on, build_terrain(on), circuit);
}

bool circuit_drawn(const Scene& scene, const Terrain& t, CircuitId circuit) {
  const CostMap map(scene, t, circuit);
  if (map.start() < 0 || map.goal() < 0) return false;
  const auto& ink = t.ink_z[static_cast<int>(circuit)];
  const int cols = t.cols(), rows = t.rows();
  auto near = [&](int a, int b) {
    return std::abs(a % cols - b % cols) <= 1 && std::abs(a / cols - b / cols) <= 1;
  };
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(t.size()), 0);
  std::vector<int> stack;
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      const int c = map.start() % cols + dc, r = map.start() / cols + dr;
      if (c >= 0 && r >= 0 && c < cols && r < rows && !std::isnan(ink[r * cols + c])) {
        seen[r * cols + c] = 1;
        stack.push_back(r * cols + c);
      }
    }
  while (!stack.empty()) {
    const int s = stack.back();
    stack.pop_back();
    if (near(s, map.goal())) return true;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const int c = s % cols + dc, r = s / cols + dr;
        if (c < 0 || r < 0 || c >= cols || r >= rows) continue;
        const int q = r * cols + c;
        if (!seen[q] && !std::isnan(ink[q])) {
          seen[q] = 1;
          stack.push_back(q);
        }
      }
  }
  return false;
}

namespace {

/// plan_scene() on `terrain`, which it paints A's ink on.
ScenePlan plan_on(const Scene& scene, Terrain& terrain, PlannerKind planner,
                  const CancelToken* cancel) {
  ScenePlan out;
  out.planner = planner;
  Scene with_a;  // B is planned with A's new ink (circuit_scene()): on the terrain and as edges
  const Scene* on = &scene;
  for (CircuitId c : {CircuitId::A, CircuitId::B}) {
    CircuitPlan& p = out.circuits[static_cast<int>(c)];
    double drawn_len = 0;
    for (const auto& st : scene.strokes)
      if (st.circuit == c) drawn_len += polyline_length(st.points);
    if (drawn_len > 0 && circuit_drawn(scene, terrain, c)) {
      p.circuit = c;
      p.drawn = p.feasible = true;
      p.length = drawn_len;
      p.mincost = CostMap(scene, terrain, c).direct_length();
      for (const auto& st : scene.strokes)
        if (st.circuit == c) p.path.insert(p.path.end(), st.points.begin(), st.points.end());
      fill_estimates(p, scene);
      continue;
    }
    p = plan_circuit(*on, terrain, c, planner, cancel);
    if (c == CircuitId::A && p.feasible) {
      with_a = circuit_scene(scene, out, CircuitId::B);
      paint_ink(terrain, with_a.strokes.back());
      on = &with_a;
    }
  }
  out.total_reward = scene.reward.weight_a * out.circuits[0].reward +
                     scene.reward.weight_b * out.circuits[1].reward;
  return out;
}

}  // namespace

ScenePlan plan_scene(const Scene& scene, PlannerKind planner, const CancelToken* cancel) {
  // Kept per thread: a fresh 2 MB terrain per plan would be faulted in page by page each time
  // (see Scratch in anyangle_search.cpp).
  static thread_local Terrain terrain;
  build_terrain(scene, &terrain);
  return plan_on(scene, terrain, planner, cancel);
}

ScenePlan plan_scene(const Scene& scene, const Terrain& terrain, PlannerKind planner,
                     const CancelToken* cancel) {
  Terrain t = terrain;
  return plan_on(scene, t, planner, cancel);
}

}  // namespace ink
