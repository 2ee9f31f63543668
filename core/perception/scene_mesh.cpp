#include "core/perception/scene_mesh.h"

#include <algorithm>
#include <cmath>

namespace ink {
namespace {

using V3 = Eigen::Vector3f;

/// Convex profile in the (x, z) plane, counter-clockwise seen from -y.
std::vector<Eigen::Vector2d> object_profile(const Object& o, bool* along_x) {
  *along_x = false;
  const double h = o.size.z;
  switch (o.kind) {
    case ObjectKind::Cuboid: {
      const double l = o.size.x / 2;
      return {{-l, 0}, {l, 0}, {l, h}, {-l, h}};
    }
    case ObjectKind::Prism: {
      // Cross-section across the ridge: built in (x, z), extruded along y, then rotated so
      // the ridge runs along local x.
      *along_x = true;
      const double w = o.size.y / 2;
      return {{-w, 0}, {w, 0}, {0, h}};
    }
    case ObjectKind::Ramp: {
      const double l = object_length(o) / 2, d = o.deck_length / 2;
      if (d <= 1e-9) return {{-l, 0}, {l, 0}, {0, h}};
      return {{-l, 0}, {l, 0}, {d, h}, {-d, h}};
    }
  }
  return {};
}

/// Extrusion length along the profile's normal axis.
double extrusion(const Object& o) {
  return o.kind == ObjectKind::Prism ? o.size.x : o.size.y;
}

void add_extruded(TriangleMesh& m, const std::vector<Eigen::Vector2d>& prof, double width,
                  bool rotate, Color c) {
  const float w = static_cast<float>(width / 2);
  auto P = [&](const Eigen::Vector2d& p, float y) {
    V3 v(static_cast<float>(p.x()), y, static_cast<float>(p.y()));
    // Rotation by +90 degrees about z: (x, y) -> (-y, x); the profile's x becomes local y.
    return rotate ? V3(-v.y(), v.x(), v.z()) : v;
  };
  const std::size_t n = prof.size();
  for (std::size_t i = 1; i + 1 < n; ++i) {
    m.add_triangle(P(prof[0], -w), P(prof[i], -w), P(prof[i + 1], -w), c);  // faces -y
    m.add_triangle(P(prof[0], w), P(prof[i + 1], w), P(prof[i], w), c);     // faces +y
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = prof[i];
    const auto& b = prof[(i + 1) % n];
    m.add_quad(P(a, -w), P(a, w), P(b, w), P(b, -w), c);
  }
}

void add_box(TriangleMesh& m, const Eigen::Isometry3d& pose, double sx, double sy, double z0,
             double z1, Color c) {
  TriangleMesh box;
  const double x = sx / 2;
  add_extruded(box, {{-x, z0}, {x, z0}, {x, z1}, {-x, z1}}, sy, false, c);
  m.append(box, pose);
}

Eigen::Isometry3d planar(double x, double y, double yaw, double z = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

double cross2(Vec2 o, Vec2 a, Vec2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/// Ear-clipping triangulation of a simple polygon, drawn flat at height z.
void add_polygon_patch(TriangleMesh& m, std::vector<Vec2> poly, float z, Color c) {
  if (poly.size() < 3) return;
  double area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    area += a.x * b.y - b.x * a.y;
  }
  if (area < 0) std::reverse(poly.begin(), poly.end());
  auto V = [z](Vec2 p) { return V3(static_cast<float>(p.x), static_cast<float>(p.y), z); };
  std::size_t guard = 0;
  while (poly.size() > 3 && guard++ < 10000) {
    bool clipped = false;
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = poly[(i + n - 1) % n], b = poly[i], d = poly[(i + 1) % n];
      if (cross2(a, b, d) <= 1e-15) continue;  // reflex or degenerate
      bool inside = false;
      for (std::size_t k = 0; k < n && !inside; ++k) {
        if (k == i || k == (i + 1) % n || k == (i + n - 1) % n) continue;
        const Vec2 p = poly[k];
        inside = cross2(a, b, p) >= 0 && cross2(b, d, p) >= 0 && cross2(d, a, p) >= 0;
      }
      if (inside) continue;
      m.add_triangle(V(a), V(b), V(d), c);
      poly.erase(poly.begin() + static_cast<long>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // not simple: give up on the rest (validation rejects such zones)
  }
  if (poly.size() == 3) m.add_triangle(V(poly[0]), V(poly[1]), V(poly[2]), c);
}

}  // namespace

std::vector<Eigen::Vector3d> object_hull_points(const Object& o) {
  bool rotate = false;
  const auto prof = object_profile(o, &rotate);
  const double w = extrusion(o) / 2;
  std::vector<Eigen::Vector3d> pts;
  for (double y : {-w, w})
    for (const auto& p : prof) {
      Eigen::Vector3d v(p.x(), y, p.y());
      pts.push_back(rotate ? Eigen::Vector3d(-v.y(), v.x(), v.z()) : v);
    }
  return pts;
}

TriangleMesh build_object_mesh(const Object& o) {
  TriangleMesh m;
  bool rotate = false;
  const auto prof = object_profile(o, &rotate);
  add_extruded(m, prof, extrusion(o), rotate, o.color);
  return m;
}

Eigen::Isometry3d object_pose(const Object& o) {
  return planar(o.pose.x, o.pose.y, o.pose.yaw, o.z);
}

TriangleMesh build_static_mesh(const Scene& s) {
  TriangleMesh m;
  const double sx = s.workspace.size_x + 2 * kTableMargin,
               sy = s.workspace.size_y + 2 * kTableMargin;
  add_box(m, planar(s.workspace.size_x / 2, s.workspace.size_y / 2, 0), sx, sy, -0.03, 0.0,
          kTableColor);
  for (const auto& z : s.zones)
    add_polygon_patch(m, z.polygon(), static_cast<float>(kPatchLift), z.color);
  if (s.waste) {
    const auto& w = *s.waste;
    add_polygon_patch(
        m, {{w.min.x, w.min.y}, {w.max.x, w.min.y}, {w.max.x, w.max.y}, {w.min.x, w.max.y}},
        static_cast<float>(kPatchLift), w.color);
  }
  for (const auto& e : s.electrodes.bars)
    add_box(m, planar(e.center.x, e.center.y, e.yaw), e.length, e.width, 0.0, e.thickness, e.color);
  return m;
}

InkSurface objects_ink_surface(std::vector<Object> objects) {
  return [objects = std::move(objects)](double x, double y, double z_hint) {
    double best = std::nan("");
    for (const Object& o : objects) {
      const double h = object_height_at(o, {x, y});
      if (h < 0) continue;
      const double top = o.z + h;
      if (std::abs(top - z_hint) <= 0.004 && !(top <= best)) best = top;
    }
    return best;
  };
}

TriangleMesh build_stroke_mesh(const InkStroke& st, const InkSurface& surface) {
  TriangleMesh m;
  const double hw = st.width / 2;
  auto V = [](double x, double y, double z) {
    return V3(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  };
  // z of ink at (x, y): on the surface (plus the lift for its slope), else the stroke's z.
  auto ink_z = [&](double x, double y, double z_hint) {
    const double h = surface ? surface(x, y, z_hint) : std::nan("");
    if (std::isnan(h)) return z_hint + kInkLift;
    const double e = 0.0005;
    const double hx0 = surface(x - e, y, z_hint), hx1 = surface(x + e, y, z_hint),
                 hy0 = surface(x, y - e, z_hint), hy1 = surface(x, y + e, z_hint);
    double slope = 0;
    if (!std::isnan(hx0 + hx1 + hy0 + hy1)) slope = std::hypot(hx1 - hx0, hy1 - hy0) / (2 * e);
    return h + kInkLift + slope * kInkSlopeReach;
  };
  for (std::size_t k = 0; k + 1 < st.points.size(); ++k) {
    const Vec3 a = st.points[k], b = st.points[k + 1];
    const double dx = b.x - a.x, dy = b.y - a.y, l = std::hypot(dx, dy);
    if (l < 1e-9) continue;
    // Extend each segment by half a width at both ends so consecutive segments overlap.
    const double ux = dx / l, uy = dy / l, nx = -uy * hw, ny = ux * hw, ex = ux * hw, ey = uy * hw;
    if (!surface) {
      const double za = a.z + kInkLift, zb = b.z + kInkLift;
      m.add_quad(V(a.x - ex - nx, a.y - ey - ny, za), V(b.x + ex - nx, b.y + ey - ny, zb),
                 V(b.x + ex + nx, b.y + ey + ny, zb), V(a.x - ex + nx, a.y - ey + ny, za),
                 kInkColor);
      continue;
    }
    // Draped: pieces of at most kInkDrapeSpacing, every corner on the surface; the first and
    // last pieces extended by half a width like the flat strip.
    const int pieces = std::max(1, static_cast<int>(std::ceil(l / kInkDrapeSpacing)));
    for (int j = 0; j < pieces; ++j) {
      const double s0 = static_cast<double>(j) / pieces, s1 = static_cast<double>(j + 1) / pieces;
      const double x0 = a.x + dx * s0 - (j == 0 ? ex : 0), y0 = a.y + dy * s0 - (j == 0 ? ey : 0);
      const double x1 = a.x + dx * s1 + (j + 1 == pieces ? ex : 0),
                   y1 = a.y + dy * s1 + (j + 1 == pieces ? ey : 0);
      const double z0 = a.z + (b.z - a.z) * s0, z1 = a.z + (b.z - a.z) * s1;
      m.add_quad(V(x0 - nx, y0 - ny, ink_z(x0 - nx, y0 - ny, z0)),
                 V(x1 - nx, y1 - ny, ink_z(x1 - nx, y1 - ny, z1)),
                 V(x1 + nx, y1 + ny, ink_z(x1 + nx, y1 + ny, z1)),
                 V(x0 + nx, y0 + ny, ink_z(x0 + nx, y0 + ny, z0)), kInkColor);
    }
  }
  return m;
}

TriangleMesh build_scene_mesh(const Scene& s) {
  TriangleMesh m = build_static_mesh(s);
  const InkSurface surface = objects_ink_surface(s.objects);
  for (const auto& st : s.strokes) m.append(build_stroke_mesh(st, surface));
  for (const auto& o : s.objects) m.append(build_object_mesh(o), object_pose(o));
  return m;
}

}  // namespace ink
