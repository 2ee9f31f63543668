#include "core/planning/episode.h"

#include <algorithm>
#include <stdexcept>

namespace ink {

Scene apply_action(const Scene& scene, const OracleAction& action) {
  const int idx = scene.find_object(action.object);
  if (idx < 0) throw std::invalid_argument("apply_action: no object \"" + action.object + "\"");
  Scene out = scene;
  Object& o = out.objects[idx];
  o.pose = action.place;
  o.z = 0;
  Scene rest = out;
  rest.objects.erase(rest.objects.begin() + idx);
  rest.strokes.clear();
  const Terrain t = build_terrain(rest);
  double z = 0;
  for (int r = 0; r < t.rows(); ++r)
    for (int c = 0; c < t.cols(); ++c) {
      const int i = t.index(c, r);
      if (t.object[i] >= 0 && object_height_at(o, t.center(c, r)) >= 0)
        z = std::max(z, double(t.height[i]));
    }
  o.z = z;
  return out;
}

EpisodeOutcome run_episode(const Scene& scene, const std::vector<OracleAction>& actions,
                           PlannerKind planner, const CancelToken* cancel) {
  EpisodeOutcome out;
  Scene s = scene;
  const std::size_t n = actions.size();
  const bool early_a = scene.electrodes.inverted && n >= 1;
  bool a_planned = false;
  for (std::size_t k = 0; k < n; ++k) {
    if (early_a && k + 1 == n) {
      const Terrain t = build_terrain(s);
      if (!circuit_drawn(s, t, CircuitId::A)) {  // (already drawn: plan_scene reports it below)
        a_planned = true;
        out.circuits[0] = plan_circuit(s, t, CircuitId::A, planner, cancel);
        if (out.circuits[0].feasible) s.strokes.push_back(plan_stroke(out.circuits[0], s));
      }
    }
    s = apply_action(s, actions[k]);
  }
  const ScenePlan rest = plan_scene(s, planner, cancel);
  if (!a_planned) {
    out.circuits[0] = rest.circuits[0];
    if (out.circuits[0].feasible && !out.circuits[0].drawn)
      s.strokes.push_back(plan_stroke(out.circuits[0], s));
  }
  out.circuits[1] = rest.circuits[1];
  if (out.circuits[1].feasible && !out.circuits[1].drawn)
    s.strokes.push_back(plan_stroke(out.circuits[1], s));
  out.total_reward =
      s.reward.weight_a * out.circuits[0].reward + s.reward.weight_b * out.circuits[1].reward;
  out.final_scene = std::move(s);
  return out;
}

}  // namespace ink
