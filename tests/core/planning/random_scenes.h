#pragma once
// Seeded random scenes for checking planners against the reference: boxes, prisms, ramps and
// forbidden zones (rectangles and polygons, some bridged by a ramp) anywhere on the default
// table, not the task generators' layouts. Scene k of seed s is always the same scene.
#include <cmath>
#include <cstdint>
#include <string>

#include "core/scene/scene.h"
#include "core/scene/task_generator.h"

namespace ink::testing {

/// Random scene number `index` of the set `seed`. Families (index % 4): flat boxes only (the
/// side-choice cases), boxes and prisms, everything with ramps and zones, and four boxes one of
/// which is 75 x 20 mm at (0.482, 0.350) (the layout of the reported worst case).
inline Scene random_scene(std::uint64_t seed, int index) {
  SeededRng rng(seed * 1000003u + static_cast<std::uint64_t>(index));
  const int family = index % 4;
  Scene s = make_empty_scene(rng.uniform(0, 1) < 0.3);
  s.name = "random-" + std::to_string(seed) + "-" + std::to_string(index);
  const double pi = 3.14159265358979323846;
  // Objects stay clear of the electrode columns (x < 0.1 and x > 0.7 hold the bars).
  auto box = [&](const std::string& id, ObjectKind kind) {
    Object o;
    o.id = id;
    o.kind = kind;
    o.pose = {rng.uniform(0.12, 0.68), rng.uniform(0.05, 0.55), rng.uniform(0, pi)};
    o.size = {rng.uniform(0.01, 0.12), rng.uniform(0.01, 0.08), rng.uniform(0.01, 0.05)};
    return o;
  };
  if (family == 3) {
    Object o = box("reported", ObjectKind::Cuboid);
    o.pose = {0.482, 0.350, rng.uniform(0, pi)};
    o.size = {0.075, 0.020, 0.03};
    s.objects.push_back(o);
    for (int k = 0; k < 3; ++k)
      s.objects.push_back(box("box" + std::to_string(k), ObjectKind::Cuboid));
    return s;
  }
  const int count = 2 + rng.index(7);
  for (int k = 0; k < count; ++k) {
    const ObjectKind kind =
        family == 0 ? ObjectKind::Cuboid
                    : (rng.uniform(0, 1) < 0.5 ? ObjectKind::Prism : ObjectKind::Cuboid);
    s.objects.push_back(box("obj" + std::to_string(k), kind));
  }
  if (family == 2) {
    const int zones = 1 + rng.index(3);
    for (int k = 0; k < zones; ++k) {
      ForbiddenZone z;
      z.id = "zone" + std::to_string(k);
      const Vec2 c{rng.uniform(0.15, 0.65), rng.uniform(0.08, 0.52)};
      if (k % 2) {
        z.shape = ZoneShape::Polygon;
        const int n = 3 + rng.index(5);
        for (int p = 0; p < n; ++p) {
          const double a = 2 * pi * p / n, r = rng.uniform(0.015, 0.05);
          z.points.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
        }
      } else {
        z.center = {c.x, c.y, rng.uniform(0, pi)};
        z.size = {rng.uniform(0.01, 0.06), rng.uniform(0.01, 0.06)};
      }
      s.zones.push_back(z);
      if (rng.uniform(0, 1) < 0.5)  // a ramp across it
        s.objects.push_back(make_ramp("ramp" + std::to_string(k), {c.x, c.y, rng.uniform(0, pi)},
                                      0.06, 0.012, rng.uniform(0.04, 0.08), 0.045));
    }
    if (rng.uniform(0, 1) < 0.5)
      s.objects.push_back(
          make_ramp("ramp", {rng.uniform(0.2, 0.6), rng.uniform(0.1, 0.5), rng.uniform(0, pi)},
                    0.06, 0.012, 0.05, 0.045));
  }
  return s;
}

}  // namespace ink::testing
