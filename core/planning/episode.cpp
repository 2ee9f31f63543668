#include "core/planning/episode.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/scene/geometry2d.h"

namespace ink {

namespace {

struct Box {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  template <class Pts>
  explicit Box(const Pts& pts) {
    for (const Vec2& p : pts) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
  }
  bool overlaps(const Box& b, double pad) const {
    return !(b.x0 > x1 + pad || b.x1 < x0 - pad || b.y0 > y1 + pad || b.y1 < y0 - pad);
  }
};

}  // namespace

double support_height(const Scene& s, int idx) {
  // What build_terrain() of the rest of the scene shows under the object's footprint: at each
  // pixel centre the highest object top (stored as float), where it is at least the electrode
  // bar there (bars and ink do not hold objects up). The highest over the footprint is the
  // highest over the nearby objects of each one's highest top on the pixels both cover, so the
  // objects are taken from the highest possible top down and the search stops when none left
  // can beat the height found: the cost follows the footprint and its neighbours, not the
  // raster or the scene.
  const Object& o = s.objects[static_cast<std::size_t>(idx)];
  const double res = s.workspace.resolution;
  const int cols = static_cast<int>(std::lround(s.workspace.size_x / res));
  const int rows = static_cast<int>(std::lround(s.workspace.size_y / res));
  const Box box(object_corners(o));
  std::vector<std::pair<double, const Object*>> near;  // (highest possible top, object)
  for (std::size_t j = 0; j < s.objects.size(); ++j) {
    const Object& n = s.objects[j];
    if (static_cast<int>(j) != idx && box.overlaps(Box(object_corners(n)), res))
      near.push_back({n.z + n.size.z, &n});
  }
  std::sort(near.begin(), near.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  auto bar_at = [&](Vec2 p) {
    float bar = 0;  // the table
    for (const Electrode& e : s.electrodes.bars) {
      const auto c = electrode_corners(e);
      if (float(e.thickness) >= bar && point_in_polygon({c.begin(), c.end()}, p))
        bar = float(e.thickness);
    }
    return bar;
  };
  auto pixels = [&](double lo, double hi, int n) {
    return std::pair<int, int>{std::max(0, static_cast<int>(std::floor(lo / res))),
                               std::min(n - 1, static_cast<int>(std::ceil(hi / res)))};
  };
  double z = 0;
  bool found = false;
  for (const auto& [bound, n] : near) {
    if (found && !(double(float(bound)) > z)) break;  // sorted: no one left can beat z
    const Box nb(object_corners(*n));
    const auto [c0, c1] = pixels(std::max(box.x0, nb.x0), std::min(box.x1, nb.x1), cols);
    const auto [r0, r1] = pixels(std::max(box.y0, nb.y0), std::min(box.y1, nb.y1), rows);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        const Vec2 p{(c + 0.5) * res, (r + 0.5) * res};
        const double h = object_height_at(*n, p);
        if (h < 0 || object_height_at(o, p) < 0) continue;
        const double top = n->z + h;
        if ((found && !(double(float(top)) > z)) || top < bar_at(p)) continue;
        z = double(float(top));
        found = true;
      }
  }
  return z;
}

Scene apply_action(const Scene& scene, const OracleAction& action) {
  const int idx = scene.find_object(action.object);
  if (idx < 0) throw std::invalid_argument("apply_action: no object \"" + action.object + "\"");
  Scene out = scene;
  Object& o = out.objects[static_cast<std::size_t>(idx)];
  o.pose = action.place;
  o.z = 0;
  o.z = support_height(out, idx);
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
        out.planned_on[0] = s;
        out.circuits[0] = plan_circuit(s, t, CircuitId::A, planner, cancel);
        if (out.circuits[0].feasible) s.strokes.push_back(plan_stroke(out.circuits[0], s));
      }
    }
    s = apply_action(s, actions[k]);
  }
  const ScenePlan rest = plan_scene(s, planner, cancel);
  if (!a_planned) out.planned_on[0] = s;
  out.planned_on[1] = circuit_scene(s, rest, CircuitId::B);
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
