#include "core/terrain/terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/scene/geometry2d.h"

namespace ink {

const char* to_string(Label l) {
  switch (l) {
    case Label::Table:
      return "table";
    case Label::Obstacle:
      return "obstacle";
    case Label::Ramp:
      return "ramp";
    case Label::Forbidden:
      return "forbidden";
    case Label::Ink:
      return "ink";
    case Label::Electrode:
      return "electrode";
    case Label::Waste:
      return "waste";
  }
  return "?";
}

Terrain::Terrain(int cols, int rows, double resolution) {
  reset(cols, rows, resolution);
}

void Terrain::reset(int cols, int rows, double resolution) {
  const std::size_t n = static_cast<std::size_t>(cols) * rows;
  height.assign(n, 0.0f);
  label.assign(n, Label::Table);
  forbidden.assign(n, 0);
  electrode.assign(n, -1);
  object.assign(n, -1);
  for (auto& z : ink_z) z.assign(n, std::numeric_limits<float>::quiet_NaN());
  cols_ = cols;
  rows_ = rows;
  res_ = resolution;
}

bool Terrain::to_pixel(Vec2 p, int* col, int* row) const {
  const double c = std::floor(p.x / res_), r = std::floor(p.y / res_);
  if (!(c >= 0 && r >= 0 && c < cols_ && r < rows_)) return false;
  *col = static_cast<int>(c);
  *row = static_cast<int>(r);
  return true;
}

double Terrain::height_at(Vec2 p) const {
  double fx = p.x / res_ - 0.5, fy = p.y / res_ - 0.5;
  fx = std::clamp(fx, 0.0, cols_ - 1.0);
  fy = std::clamp(fy, 0.0, rows_ - 1.0);
  const int c0 = std::min(static_cast<int>(fx), cols_ - 2 < 0 ? 0 : cols_ - 2);
  const int r0 = std::min(static_cast<int>(fy), rows_ - 2 < 0 ? 0 : rows_ - 2);
  const int c1 = std::min(c0 + 1, cols_ - 1), r1 = std::min(r0 + 1, rows_ - 1);
  const double tx = fx - c0, ty = fy - r0;
  const double h00 = height[index(c0, r0)], h10 = height[index(c1, r0)];
  const double h01 = height[index(c0, r1)], h11 = height[index(c1, r1)];
  return (1 - ty) * ((1 - tx) * h00 + tx * h10) + ty * ((1 - tx) * h01 + tx * h11);
}

namespace {

/// Pixel bounds [c0, c1] x [r0, r1] of the pixel centres inside an axis-aligned box.
struct PixelBox {
  int c0, c1, r0, r1;
};

template <class Pts>
PixelBox pixel_box(const Terrain& t, const Pts& pts, double pad) {
  double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
  for (const auto& p : pts) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  const double r = t.resolution();
  PixelBox b{
      static_cast<int>(std::floor((x0 - pad) / r)), static_cast<int>(std::ceil((x1 + pad) / r)),
      static_cast<int>(std::floor((y0 - pad) / r)), static_cast<int>(std::ceil((y1 + pad) / r))};
  b.c0 = std::max(b.c0, 0);
  b.r0 = std::max(b.r0, 0);
  b.c1 = std::min(b.c1, t.cols() - 1);
  b.r1 = std::min(b.r1, t.rows() - 1);
  return b;
}

}  // namespace

Terrain build_terrain(const Scene& s, double resolution) {
  Terrain t;
  build_terrain(s, &t, resolution);
  return t;
}

void build_terrain(const Scene& s, Terrain* out, double resolution) {
  const double res = resolution > 0 ? resolution : s.workspace.resolution;
  const int cols = static_cast<int>(std::lround(s.workspace.size_x / res));
  const int rows = static_cast<int>(std::lround(s.workspace.size_y / res));
  Terrain& t = *out;
  t.reset(cols, rows, res);

  if (s.waste) {
    const auto& w = *s.waste;
    std::vector<Vec2> pts{w.min, w.max};
    PixelBox b = pixel_box(t, pts, 0);
    for (int r = b.r0; r <= b.r1; ++r)
      for (int c = b.c0; c <= b.c1; ++c) {
        Vec2 p = t.center(c, r);
        if (p.x >= w.min.x && p.x <= w.max.x && p.y >= w.min.y && p.y <= w.max.y)
          t.label[t.index(c, r)] = Label::Waste;
      }
  }
  for (const auto& z : s.zones) {
    const auto poly = z.polygon();
    if (poly.size() < 3) continue;
    PixelBox b = pixel_box(t, poly, 0);
    for (int r = b.r0; r <= b.r1; ++r)
      for (int c = b.c0; c <= b.c1; ++c)
        if (point_in_polygon(poly, t.center(c, r))) {
          const int i = t.index(c, r);
          t.forbidden[i] = 1;
          t.label[i] = Label::Forbidden;
        }
  }
  for (std::size_t k = 0; k < s.electrodes.bars.size(); ++k) {
    const Electrode& e = s.electrodes.bars[k];
    const auto corners = electrode_corners(e);
    std::vector<Vec2> poly(corners.begin(), corners.end());
    PixelBox b = pixel_box(t, poly, 0);
    for (int r = b.r0; r <= b.r1; ++r)
      for (int c = b.c0; c <= b.c1; ++c)
        if (point_in_polygon(poly, t.center(c, r))) {
          const int i = t.index(c, r);
          if (e.thickness >= t.height[i]) {
            t.height[i] = static_cast<float>(e.thickness);
            t.label[i] = Label::Electrode;
            t.electrode[i] = static_cast<std::int8_t>(k);
          }
        }
  }
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const Object& o = s.objects[k];
    const auto corners = object_corners(o);
    PixelBox b = pixel_box(t, corners, 0);
    for (int r = b.r0; r <= b.r1; ++r)
      for (int c = b.c0; c <= b.c1; ++c) {
        const double h = object_height_at(o, t.center(c, r));
        if (h < 0) continue;
        const int i = t.index(c, r);
        const double top = o.z + h;
        if (top < t.height[i]) continue;
        t.height[i] = static_cast<float>(top);
        t.label[i] = o.kind == ObjectKind::Ramp ? Label::Ramp : Label::Obstacle;
        t.object[i] = static_cast<std::int32_t>(k);
      }
  }
  for (const auto& st : s.strokes) paint_ink(t, st);
}

void paint_ink(Terrain& t, const InkStroke& st) {
  if (st.points.size() < 2) return;
  const double hw = st.width / 2;
  auto& zmap = t.ink_z[static_cast<int>(st.circuit)];
  for (std::size_t k = 0; k + 1 < st.points.size(); ++k) {
    const Vec3 a = st.points[k], b = st.points[k + 1];
    if (!std::isfinite(a.x + a.y + a.z + b.x + b.y + b.z)) continue;  // nothing to paint
    std::vector<Vec2> seg{{a.x, a.y}, {b.x, b.y}};
    PixelBox box = pixel_box(t, seg, hw);
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    const double res = t.resolution();
    for (int r = box.r0; r <= box.r1; ++r) {
      // Only the columns where this row can meet the stroke: points within hw of the segment
      // have a segment point at most hw lower or higher, whose x spans [xl, xr].
      int c0 = box.c0, c1 = box.c1;
      const double y = (r + 0.5) * res;
      if (dy != 0) {
        double u0 = (y - hw - a.y) / dy, u1 = (y + hw - a.y) / dy;
        if (u0 > u1) std::swap(u0, u1);
        u0 = std::clamp(u0, 0.0, 1.0);
        u1 = std::clamp(u1, 0.0, 1.0);
        const double xl = std::min(a.x + u0 * dx, a.x + u1 * dx) - hw;
        const double xr = std::max(a.x + u0 * dx, a.x + u1 * dx) + hw;
        c0 = std::max(c0, static_cast<int>(std::floor(xl / res - 0.5)) - 1);
        c1 = std::min(c1, static_cast<int>(std::ceil(xr / res - 0.5)) + 1);
      }
      for (int c = c0; c <= c1; ++c) {
        const Vec2 p = t.center(c, r);
        double u = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;
        u = std::clamp(u, 0.0, 1.0);
        if (std::hypot(p.x - (a.x + u * dx), p.y - (a.y + u * dy)) > hw) continue;
        const int i = t.index(c, r);
        const float z = static_cast<float>(a.z + u * (b.z - a.z));
        if (std::isnan(zmap[i]) || z > zmap[i]) zmap[i] = z;
        if (z >= t.height[i] - 0.003f) t.label[i] = Label::Ink;
      }
    }
  }
}

}  // namespace ink
