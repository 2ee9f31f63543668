#include "core/program/drawing_plan.h"

#include <algorithm>

namespace ink {
namespace {

/// Height of the surface under point p, ignoring object `skip` (table = 0).
double surface_without(const Scene& s, int skip, Vec2 p) {
  double h = 0;
  for (int i = 0; i < static_cast<int>(s.objects.size()); ++i) {
    if (i == skip) continue;
    const double top = object_height_at(s.objects[i], p);
    if (top >= 0) h = std::max(h, s.objects[i].z + top);
  }
  return h;
}

}  // namespace

Scene scene_before_step(const DrawingPlan& plan, std::size_t step) {
  Scene s = plan.scene;
  for (std::size_t i = 0; i < step && i < plan.steps.size(); ++i) {
    const PlanStep& st = plan.steps[i];
    if (st.kind != PlanStep::Kind::PickPlace) continue;
    const int idx = s.find_object(st.pick_place.object);
    if (idx < 0) continue;
    Object& o = s.objects[idx];
    o.pose = st.pick_place.place;
    double base = 0;
    for (const Vec2& c : object_corners(o)) base = std::max(base, surface_without(s, idx, c));
    base = std::max(base, surface_without(s, idx, {o.pose.x, o.pose.y}));
    o.z = base;
  }
  return s;
}

}  // namespace ink
