#include "core/terrain/terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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
  measured = false;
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
  return interpolate_pixels(p, res_, cols_, rows_,
                            [this](int c, int r) -> double { return height[index(c, r)]; });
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
  // Forbidden zones, row by row: the even-odd rule of point_in_polygon() from the crossings of
  // the edges that span the row (the same expression, so the same pixels), edges sorted by their
  // lowest y so each row visits only its own: cost edges x rows spanned + pixels inside the box.
  std::vector<int> order;
  std::vector<double> xs;
  for (const auto& z : s.zones) {
    const auto poly = z.polygon();
    const std::size_t m = poly.size();
    if (m < 3) continue;
    PixelBox b = pixel_box(t, poly, 0);
    order.resize(m);
    for (std::size_t i = 0; i < m; ++i) order[i] = static_cast<int>(i);
    auto lo = [&](int i) { return std::min(poly[i].y, poly[i == 0 ? m - 1 : i - 1].y); };
    auto hi = [&](int i) { return std::max(poly[i].y, poly[i == 0 ? m - 1 : i - 1].y); };
    std::sort(order.begin(), order.end(), [&](int p, int q) { return lo(p) < lo(q); });
    std::vector<int> active;
    std::size_t next = 0;
    for (int r = b.r0; r <= b.r1; ++r) {
      const double y = t.center(0, r).y;
      while (next < m && lo(order[next]) <= y) active.push_back(order[next++]);
      xs.clear();
      for (std::size_t k = 0; k < active.size();) {
        const int i = active[k];
        if (hi(i) <= y) {  // spent: below this row for good
          active[k] = active.back();
          active.pop_back();
          continue;
        }
        ++k;
        const Vec2 pa = poly[i], pb = poly[i == 0 ? m - 1 : i - 1];
        if ((pa.y > y) != (pb.y > y))
          xs.push_back((pb.x - pa.x) * (y - pa.y) / (pb.y - pa.y) + pa.x);
      }
      if (xs.empty()) continue;
      std::sort(xs.begin(), xs.end());
      // A centre x is inside when an odd number of crossings lie right of it (x < xk); the
      // count is even, so those are the x with xs[2j] <= x < xs[2j + 1]: runs of pixels, whose
      // ends are estimated and then settled by that comparison.
      const int row = r * t.cols();
      for (std::size_t j = 0; j + 1 < xs.size(); j += 2) {
        const double xa = xs[j], xb = xs[j + 1];
        auto cx = [&](int c) { return t.center(c, r).x; };
        int c0 = std::max(b.c0, static_cast<int>(std::floor(xa / t.resolution() - 0.5)) - 1);
        int c1 = std::min(b.c1, static_cast<int>(std::ceil(xb / t.resolution() - 0.5)) + 1);
        while (c0 <= c1 && !(xa <= cx(c0) && cx(c0) < xb)) {
          if (cx(c0) >= xb)
            c0 = c1 + 1;
          else
            ++c0;
        }
        while (c1 >= c0 && !(xa <= cx(c1) && cx(c1) < xb)) --c1;
        if (c0 > c1) continue;
        std::fill(t.forbidden.begin() + row + c0, t.forbidden.begin() + row + c1 + 1, 1);
        std::fill(t.label.begin() + row + c0, t.label.begin() + row + c1 + 1, Label::Forbidden);
      }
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
  // Objects, row by row over the pixels whose centres lie in the footprint, with the yaw's cosine
  // and sine computed once and each pixel's height as object_height_at() computes it. In one row
  // those pixels are one run (the inside tests are monotone in the column, rounding included):
  // its ends are found from the footprint's two slabs (one pixel wider for rounding) and then
  // tested exactly, and the pixels between need no test.
  const double res_px = t.resolution();
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const Object& o = s.objects[k];
    const auto corners = object_corners(o);
    PixelBox b = pixel_box(t, corners, 0);
    const double cy = std::cos(o.pose.yaw), sy = std::sin(o.pose.yaw);
    const double hl = object_length(o) / 2, hw = o.size.y / 2, hd = o.deck_length / 2;
    const Label lab = o.kind == ObjectKind::Ramp ? Label::Ramp : Label::Obstacle;
    const auto id = static_cast<std::int32_t>(k);
    for (int r = b.r0; r <= b.r1; ++r) {
      const double dy = t.center(0, r).y - o.pose.y;
      auto inside = [&](int c) {
        const double dx = t.center(c, r).x - o.pose.x;
        return !(std::abs(cy * dx + sy * dy) > hl || std::abs(-sy * dx + cy * dy) > hw);
      };
      double x0 = -1e300, x1 = 1e300;
      auto slab = [&](double a, double off, double half) {  // |a dx + off| <= half
        if (std::abs(a) < 1e-12) {
          if (std::abs(off) > half + 1e-9) x1 = -1e300;
          return;
        }
        double l = (-half - off) / a, h = (half - off) / a;
        if (l > h) std::swap(l, h);
        x0 = std::max(x0, l);
        x1 = std::min(x1, h);
      };
      slab(cy, sy * dy, hl);
      slab(-sy, cy * dy, hw);
      if (!(x0 <= x1)) continue;
      int c0 = std::max(b.c0, static_cast<int>(std::floor((o.pose.x + x0) / res_px)) - 1);
      int c1 = std::min(b.c1, static_cast<int>(std::ceil((o.pose.x + x1) / res_px)) + 1);
      while (c0 <= c1 && !inside(c0)) ++c0;
      while (c1 >= c0 && !inside(c1)) --c1;
      if (c0 > c1) continue;
      const int row = r * t.cols();
      float* H = t.height.data() + row;
      Label* L = t.label.data() + row;
      std::int32_t* O = t.object.data() + row;
      auto put = [&](int c, double h) {
        if (h < 0) return;
        const double top = o.z + h;
        if (top < H[c]) return;
        H[c] = static_cast<float>(top);
        L[c] = lab;
        O[c] = id;
      };
      if (o.kind == ObjectKind::Cuboid) {
        const double top = o.z + o.size.z;
        const float topf = static_cast<float>(top);
        for (int c = c0; c <= c1; ++c) {
          const bool up = !(top < H[c]);
          H[c] = up ? topf : H[c];
          L[c] = up ? lab : L[c];
          O[c] = up ? id : O[c];
        }
      } else if (o.kind == ObjectKind::Prism) {
        for (int c = c0; c <= c1; ++c) {
          const double dx = t.center(c, r).x - o.pose.x;
          put(c, o.size.z * (1.0 - std::abs(-sy * dx + cy * dy) / hw));
        }
      } else {
        for (int c = c0; c <= c1; ++c) {
          const double dx = t.center(c, r).x - o.pose.x;
          const double u = std::abs(cy * dx + sy * dy);
          put(c, u <= hd ? o.size.z : o.size.z * (1.0 - (u - hd) / o.slope_length));
        }
      }
    }
  }
  for (const auto& st : s.strokes) paint_ink(t, st);
}

Terrain measured_terrain(const Scene& scene, const std::vector<float>& heights, int cols, int rows,
                         double resolution) {
  if (cols <= 0 || rows <= 0 || !(resolution > 0) ||
      heights.size() != static_cast<std::size_t>(cols) * rows)
    throw std::invalid_argument("measured_terrain: heights must hold cols x rows values");
  Scene bare = scene;
  bare.objects.clear();
  bare.strokes.clear();  // painted on the measured surface below
  Terrain t = build_terrain(bare);
  t.measured = true;
  for (int r = 0; r < t.rows(); ++r)
    for (int c = 0; c < t.cols(); ++c) {
      const Vec2 p = t.center(c, r);
      const int mc = static_cast<int>(std::floor(p.x / resolution));
      const int mr = static_cast<int>(std::floor(p.y / resolution));
      const float h = mc >= 0 && mr >= 0 && mc < cols && mr < rows
                          ? heights[static_cast<std::size_t>(mr) * cols + mc]
                          : 0.0f;
      t.height[t.index(c, r)] = std::isfinite(h) ? h : 0.0f;
    }
  for (const auto& st : scene.strokes) paint_ink(t, st);
  return t;
}

void paint_ink(Terrain& t, const InkStroke& st) {
  if (st.points.size() < 2) return;
  const double hw = st.width / 2;
  const double hw2_lo = hw * hw * (1 - 1e-9), hw2_hi = hw * hw * (1 + 1e-9);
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
        // hypot() decides only where the squared distance is within rounding of the limit.
        const double ex = p.x - (a.x + u * dx), ey = p.y - (a.y + u * dy), e2 = ex * ex + ey * ey;
        if (e2 > hw2_hi || (e2 >= hw2_lo && std::hypot(ex, ey) > hw)) continue;
        const int i = t.index(c, r);
        const float z = static_cast<float>(a.z + u * (b.z - a.z));
        if (std::isnan(zmap[i]) || z > zmap[i]) zmap[i] = z;
        if (z >= t.height[i] - 0.003f) t.label[i] = Label::Ink;
      }
    }
  }
}

}  // namespace ink
