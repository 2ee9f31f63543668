#include "core/scene/geometry2d.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ink {
namespace {
double cross(Vec2 o, Vec2 a, Vec2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}
}  // namespace

bool convex_overlap(const std::array<Vec2, 4>& a, const std::array<Vec2, 4>& b) {
  const std::array<Vec2, 4>* polys[2] = {&a, &b};
  for (const auto* poly : polys) {
    for (int i = 0; i < 4; ++i) {
      Vec2 p = (*poly)[i], q = (*poly)[(i + 1) % 4];
      Vec2 n{-(q.y - p.y), q.x - p.x};
      double amin = std::numeric_limits<double>::max(), amax = -amin, bmin = amin, bmax = -amin;
      for (Vec2 v : a) {
        double d = n.x * v.x + n.y * v.y;
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      for (Vec2 v : b) {
        double d = n.x * v.x + n.y * v.y;
        bmin = std::min(bmin, d);
        bmax = std::max(bmax, d);
      }
      const double eps = 1e-12 * (std::abs(amax) + std::abs(bmax) + 1);
      if (amax <= bmin + eps || bmax <= amin + eps) return false;
    }
  }
  return true;
}

bool segments_intersect(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  double d1 = cross(q0, q1, p0), d2 = cross(q0, q1, p1);
  double d3 = cross(p0, p1, q0), d4 = cross(p0, p1, q1);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on = [](Vec2 a, Vec2 b, Vec2 c) {
    return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
           c.y <= std::max(a.y, b.y);
  };
  return (d1 == 0 && on(q0, q1, p0)) || (d2 == 0 && on(q0, q1, p1)) ||
         (d3 == 0 && on(p0, p1, q0)) || (d4 == 0 && on(p0, p1, q1));
}

bool point_in_polygon(const std::vector<Vec2>& poly, Vec2 p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

double segment_distance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  if (segments_intersect(a0, a1, b0, b1)) return 0;
  return std::min(std::min(distance_to_segment(a0, b0, b1), distance_to_segment(a1, b0, b1)),
                  std::min(distance_to_segment(b0, a0, a1), distance_to_segment(b1, a0, a1)));
}

}  // namespace ink
