#pragma once
// A gap of a given width across circuit A's line, for the exact-clearance tests and the gap
// search's benchmark (docs/planning.md, "Gaps narrower than the pixel lattice").
#include <cmath>

#include "core/scene/scene.h"
#include "core/scene/task_generator.h"

namespace ink::testing {

/// Circuit A's line blocked by a barrier across the table (two 1 m long boxes at `yaw_deg`,
/// 20 mm deep) with one gap `gap` (m) wide, centred on the row of pixel centres next to circuit
/// A's electrode line, moved `shift` (m) along the barrier.
inline Scene gap_scene(double gap, double yaw_deg, double shift = 0) {
  Scene s = make_empty_scene(false);
  Vec2 tip = electrode_tip(s.electrode(Side::Robot, Polarity::Positive), s.workspace);
  const double res = s.workspace.resolution;
  tip.y = (std::floor(tip.y / res) + 0.5) * res;
  const double yaw = yaw_deg * 3.14159265358979323846 / 180, len = 1.0;
  const Vec2 n{-std::sin(yaw), std::cos(yaw)};  // along the barrier
  for (int side : {-1, 1}) {
    Object o;
    o.id = side < 0 ? "lower" : "upper";
    o.size = {0.02, len, 0.03};
    const double off = side * (gap / 2 + len / 2) + shift;
    o.pose = {0.40 + off * n.x, tip.y + off * n.y, yaw};
    s.objects.push_back(o);
  }
  return s;
}

}  // namespace ink::testing
