#include "core/planning/surface_path.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <utility>

#include "core/scene/geometry2d.h"

namespace ink {

namespace {

/// Supercover walk from pixel (c0, r0) to (c1, r1); visit(c, r) returns false to stop.
template <class F>
bool walk(int c0, int r0, int c1, int r1, F&& visit) {
  const int sc = c1 > c0 ? 1 : -1, sr = r1 > r0 ? 1 : -1;
  const long adc = std::labs(c1 - c0), adr = std::labs(r1 - r0);
  int c = c0, r = r0;
  if (!visit(c, r)) return false;
  long ix = 0, iy = 0;
  while (ix < adc || iy < adr) {
    const long lhs = (1 + 2 * ix) * adr, rhs = (1 + 2 * iy) * adc;
    if (lhs == rhs) {
      if (!visit(c + sc, r) || !visit(c, r + sr)) return false;
      c += sc;
      r += sr;
      ++ix;
      ++iy;
    } else if (lhs < rhs) {
      c += sc;
      ++ix;
    } else {
      r += sr;
      ++iy;
    }
    if (!visit(c, r)) return false;
  }
  return true;
}

/// Supercover walk of the straight segment from (u0, v0) to (u1, v1) in pixel units (pixel
/// (c, r) covers [c, c + 1) x [r, r + 1)): every pixel the segment passes through, both pixels
/// beside a corner it passes within 1e-9 px of; visit(c, r) returns false to stop.
template <class F>
bool walk_real(double u0, double v0, double u1, double v1, F&& visit) {
  int c = static_cast<int>(std::floor(u0)), r = static_cast<int>(std::floor(v0));
  const int c1 = static_cast<int>(std::floor(u1)), r1 = static_cast<int>(std::floor(v1));
  const double du = u1 - u0, dv = v1 - v0, inf = std::numeric_limits<double>::infinity();
  const int sc = du > 0 ? 1 : -1, sr = dv > 0 ? 1 : -1;
  // Parameter of the next column and row boundary, and the step between boundaries.
  double tc = du != 0 ? ((sc > 0 ? c + 1 : c) - u0) / du : inf;
  double tr = dv != 0 ? ((sr > 0 ? r + 1 : r) - v0) / dv : inf;
  const double dtc = du != 0 ? 1 / std::abs(du) : inf, dtr = dv != 0 ? 1 / std::abs(dv) : inf;
  const double tie = 1e-9 * std::max(dtc == inf ? 0.0 : dtc, dtr == inf ? 0.0 : dtr);
  if (!visit(c, r)) return false;
  for (int steps = std::abs(c1 - c) + std::abs(r1 - r); steps > 0 && std::min(tc, tr) <= 1;) {
    if (std::abs(tc - tr) <= tie) {
      if (!visit(c + sc, r) || !visit(c, r + sr)) return false;
      c += sc;
      r += sr;
      tc += dtc;
      tr += dtr;
      steps -= 2;
    } else if (tc < tr) {
      c += sc;
      tc += dtc;
      --steps;
    } else {
      r += sr;
      tr += dtr;
      --steps;
    }
    if (!visit(c, r)) return false;
  }
  return true;
}

/// Surface length along a -> b over bilinear heights, sampled every quarter pixel, but only
/// over the parameter intervals `spans` (elsewhere the surface is flat: 2D length).
double integrate(const Terrain& t, Vec3 a, Vec3 b, std::vector<std::pair<double, double>>& spans) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2d = std::hypot(dx, dy);
  if (len2d <= 0) return std::abs(b.z - a.z);
  std::sort(spans.begin(), spans.end());
  double covered = 0, sum = 0;
  std::size_t k = 0;
  while (k < spans.size()) {
    double t0 = std::max(0.0, spans[k].first), t1 = std::min(1.0, spans[k].second);
    for (++k; k < spans.size() && spans[k].first <= t1; ++k)
      t1 = std::max(t1, std::min(1.0, spans[k].second));
    if (t1 <= t0) continue;
    const double seg = (t1 - t0) * len2d;
    // (1e-9: a whole number of quarter pixels takes that many samples whatever the rounding)
    const int n = std::max(1, static_cast<int>(std::ceil(seg / (t.resolution() * 0.25) - 1e-9)));
    auto z_at = [&](double u) {
      if (u <= 0) return a.z;
      if (u >= 1) return b.z;
      return t.height_at({a.x + u * dx, a.y + u * dy});
    };
    double zprev = z_at(t0);
    for (int s = 1; s <= n; ++s) {
      const double z = z_at(t0 + (t1 - t0) * s / n), ds = seg / n, dz = z - zprev;
      sum += std::sqrt(ds * ds + dz * dz);
      zprev = z;
    }
    covered += seg;
  }
  return sum + (len2d - covered);
}

/// Surface length of the straight segment a -> b whose non-flat pixels on the way are `bumpy`:
/// integrate() over parameter intervals round them (0.75 px either side of the projection of
/// each pixel centre covers the pixel and the bilinear support), the 2D length elsewhere.
double surface_length(const CostMap& m, Vec3 a, Vec3 b, const std::vector<int>& bumpy) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  if (bumpy.empty()) return std::sqrt(l2);
  thread_local std::vector<std::pair<double, double>> spans;
  spans.clear();
  const double half = l2 > 0 ? 0.75 * m.resolution() / std::sqrt(l2) : 1;
  for (int q : bumpy) {
    const Vec2 p = m.terrain().center(q % m.cols(), q / m.cols());
    const double u = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;
    spans.emplace_back(u - half, u + half);
  }
  return integrate(m.terrain(), a, b, spans);
}

}  // namespace

void segment_pixels(const CostMap& m, int a, int b, std::vector<int>* out) {
  const int cols = m.cols();
  walk(a % cols, a / cols, b % cols, b / cols, [&](int c, int r) {
    const int p = r * cols + c;
    if (p != a) out->push_back(p);
    return true;
  });
}

double euclid3(const CostMap& m, int a, int b) {
  const int ca = a % m.cols(), ra = a / m.cols(), cb = b % m.cols(), rb = b / m.cols();
  const double dx = (cb - ca) * m.resolution(), dy = (rb - ra) * m.resolution();
  const double dz = m.height(b) - m.height(a);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

namespace {

/// Squared distance from p to segment a-b.
inline double distance2(Vec2 p, Vec2 a, Vec2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0;
  const double ex = p.x - a.x - t * dx, ey = p.y - a.y - t * dy;
  return ex * ex + ey * ey;
}

/// True when segment a-b keeps more than sqrt(c2) from segment e (they do not cross, and no
/// end of either is that close to the other).
inline bool keeps(Vec2 a, Vec2 b, const Segment2& e, double c2) {
  return distance2(a, e.a, e.b) >= c2 && distance2(b, e.a, e.b) >= c2 &&
         distance2(e.a, a, b) >= c2 && distance2(e.b, a, b) >= c2 &&
         !segments_intersect(a, b, e.a, e.b);
}

/// The exact test of segment_clear(): segment a-b against the edges listed by the tiles of the
/// near() pixels it passes. An edge closer than the clearance to a point of the segment is
/// within band() of the centre of the pixel that point lies in, which is near(), so its tile
/// lists the edge. Tiles are tested as the walk enters them, so a segment that grazes an edge
/// stops there.
class TileTest {
 public:
  TileTest(const CostMap& m, int a, int b)
      : TileTest(m, m.terrain().center(a % m.cols(), a / m.cols()),
                 m.terrain().center(b % m.cols(), b / m.cols())) {}
  TileTest(const CostMap& m, Vec2 a, Vec2 b) : m_(m), pa_(a), pb_(b) {
    const double c = m.clearance() - 1e-9;  // 1 nm: rounding
    c2_ = c * c;
    seen_.clear();
  }
  /// False when the tile of near() pixel p, not tested yet, has an edge the segment comes
  /// within the clearance of.
  bool pass(int p) {
    const int t = m_.tile_of(p);
    // The walk visits tiles in runs, so mostly the last one.
    if (!seen_.empty() &&
        (seen_.back() == t || std::find(seen_.begin(), seen_.end(), t) != seen_.end()))
      return true;
    seen_.push_back(t);
    const std::vector<Segment2>& edges = m_.edges();
    const auto [e0, e1] = m_.tile_edges(t);
    for (const int* e = e0; e != e1; ++e)
      if (!keeps(pa_, pb_, edges[*e], c2_)) return false;
    return true;
  }

 private:
  const CostMap& m_;
  Vec2 pa_, pb_;
  double c2_ = 0;
  static thread_local std::vector<int> seen_;
};
thread_local std::vector<int> TileTest::seen_;

}  // namespace

bool segment_clear(const CostMap& m, int a, int b) {
  const int cols = m.cols();
  TileTest tiles(m, a, b);
  const std::uint8_t* zn = m.zone_mask().data();
  return walk(a % cols, a / cols, b % cols, b / cols, [&](int c, int r) {
    const int p = r * cols + c;
    return !(zn[p] & CostMap::kNear) || tiles.pass(p);
  });
}

bool step_clear(const CostMap& m, int p, int q) {
  return !(m.tight(p) || m.tight(q)) || segment_clear(m, p, q);
}

bool segment_free(const CostMap& m, int a, int b, double* length) {
  const int cols = m.cols();
  const int ca = a % cols, ra = a / cols, cb = b % cols, rb = b / cols;
  // The walk of walk() on pixel indices (both ends are on the map, so every pixel between them
  // is too): the hot loop of the any-angle planner's pulling.
  assert(a >= 0 && b >= 0 && a < cols * m.rows() && b < cols * m.rows());
  const std::uint8_t* fr = m.free_mask().data();
  const std::uint8_t* fl = m.flat_mask().data();
  thread_local std::vector<int> bumpy;  // non-flat pixels on the way
  bumpy.clear();
  const int sc = cb > ca ? 1 : -1, sr = rb > ra ? 1 : -1, srow = sr * cols;
  const long adc = std::labs(cb - ca), adr = std::labs(rb - ra);
  // A pixel on the way is passed when it is free and clear of every edge all over its square;
  // one near() an edge (free or not: the segment may pass its centre's side away from the edge)
  // leaves it to the exact test; any other pixel stops the segment.
  TileTest tiles(m, a, b);
  const std::uint8_t* zn = m.zone_mask().data();
  auto pass = [&](int q) { return (zn[q] & CostMap::kNear) ? tiles.pass(q) : fr[q] != 0; };
  int p = a;
  if (!fr[p]) return false;
  if (!fl[p]) bumpy.push_back(p);
  if ((zn[p] & CostMap::kNear) && !tiles.pass(p)) return false;
  long ix = 0, iy = 0, lhs = adr, rhs = adc;  // lhs = (1 + 2 ix) adr, rhs = (1 + 2 iy) adc
  while (ix < adc || iy < adr) {
    if (lhs == rhs) {
      if (!pass(p + sc) || !pass(p + srow)) return false;
      if (!fl[p + sc]) bumpy.push_back(p + sc);
      if (!fl[p + srow]) bumpy.push_back(p + srow);
      p += sc + srow;
      ++ix;
      ++iy;
      lhs += 2 * adr;
      rhs += 2 * adc;
    } else if (lhs < rhs) {
      p += sc;
      ++ix;
      lhs += 2 * adr;
    } else {
      p += srow;
      ++iy;
      rhs += 2 * adc;
    }
    if (!pass(p)) return false;
    if (!fl[p]) bumpy.push_back(p);
  }
  if (length)  // flat all the way: the exact 2D length from the pixel steps
    *length = bumpy.empty() ? std::hypot((cb - ca) * m.resolution(), (rb - ra) * m.resolution())
                            : surface_length(m, m.point(a), m.point(b), bumpy);
  return true;
}

bool segment_free(const CostMap& m, Vec2 a, Vec2 b, double* length) {
  const int cols = m.cols(), rows = m.rows();
  const double res = m.resolution();
  const std::uint8_t* fr = m.free_mask().data();
  const std::uint8_t* fl = m.flat_mask().data();
  const std::uint8_t* zn = m.zone_mask().data();
  thread_local std::vector<int> bumpy;
  bumpy.clear();
  TileTest tiles(m, a, b);
  // The rule of the pixel-centre version, the first pixel included: an end need not be a free
  // centre, only a point whose pixel passes.
  const bool ok = walk_real(a.x / res, a.y / res, b.x / res, b.y / res, [&](int c, int r) {
    if (c < 0 || r < 0 || c >= cols || r >= rows) return false;
    const int q = r * cols + c;
    if (!((zn[q] & CostMap::kNear) ? tiles.pass(q) : fr[q] != 0)) return false;
    if (!fl[q]) bumpy.push_back(q);
    return true;
  });
  if (!ok || !length) return ok;
  const Terrain& t = m.terrain();
  *length = surface_length(m, {a.x, a.y, t.height_at(a)}, {b.x, b.y, t.height_at(b)}, bumpy);
  return true;
}

double polyline_length(const std::vector<Vec3>& p) {
  double s = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    s += std::sqrt((p[i].x - p[i - 1].x) * (p[i].x - p[i - 1].x) +
                   (p[i].y - p[i - 1].y) * (p[i].y - p[i - 1].y) +
                   (p[i].z - p[i - 1].z) * (p[i].z - p[i - 1].z));
  return s;
}

namespace {

double dist_to_seg3(Vec3 p, Vec3 a, Vec3 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
  const double l2 = dx * dx + dy * dy + dz * dz;
  double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy + (p.z - a.z) * dz) / l2 : 0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  const double ex = a.x + t * dx - p.x, ey = a.y + t * dy - p.y, ez = a.z + t * dz - p.z;
  return std::sqrt(ex * ex + ey * ey + ez * ez);
}

void simplify(const std::vector<Vec3>& in, std::size_t i0, std::size_t i1, double tol,
              std::vector<char>& keep) {
  if (i1 <= i0 + 1) return;
  double best = -1;
  std::size_t bi = i0;
  for (std::size_t k = i0 + 1; k < i1; ++k) {
    const double d = dist_to_seg3(in[k], in[i0], in[i1]);
    if (d > best) {
      best = d;
      bi = k;
    }
  }
  if (best > tol) {
    keep[bi] = 1;
    simplify(in, i0, bi, tol, keep);
    simplify(in, bi, i1, tol, keep);
  }
}

}  // namespace

namespace {

/// The surface polyline through `count` vertices, vertex(k) giving each as a 3D point.
template <class Vertex>
std::vector<Vec3> polyline_through(const CostMap& m, std::size_t count, Vertex&& vertex) {
  std::vector<Vec3> dense;
  if (count == 0) return dense;
  const Terrain& t = m.terrain();
  dense.push_back(vertex(0));
  std::vector<char> corner{1};
  for (std::size_t k = 1; k < count; ++k) {
    const Vec3 a = vertex(k - 1), b = vertex(k);
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int n = std::max(1, static_cast<int>(std::ceil(len / (m.resolution() * 0.5))));
    for (int s = 1; s <= n; ++s) {
      const double u = double(s) / n;
      Vec3 p{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), 0};
      p.z = s == n ? b.z : t.height_at({p.x, p.y});
      dense.push_back(p);
      corner.push_back(s == n ? 1 : 0);
    }
  }
  // Keep path vertices (corners) and what the surface needs beyond them.
  std::vector<char> keep(corner.begin(), corner.end());
  std::size_t prev = 0;
  for (std::size_t k = 1; k < dense.size(); ++k)
    if (corner[k]) {
      simplify(dense, prev, k, 0.0002, keep);
      prev = k;
    }
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < dense.size(); ++k)
    if (keep[k]) out.push_back(dense[k]);
  return out;
}

}  // namespace

std::vector<Vec3> surface_polyline(const CostMap& m, const std::vector<int>& v) {
  return polyline_through(m, v.size(), [&](std::size_t k) { return m.point(v[k]); });
}

std::vector<Vec3> surface_polyline(const CostMap& m, const std::vector<Vec2>& points) {
  const Terrain& t = m.terrain();
  return polyline_through(m, points.size(), [&](std::size_t k) {
    return Vec3{points[k].x, points[k].y, t.height_at(points[k])};
  });
}

}  // namespace ink
