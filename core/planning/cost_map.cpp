#include "core/planning/cost_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/scene/geometry2d.h"

namespace ink {

bool four_connected(const std::uint8_t* open, int cols, int rows, int a, int b) {
  // Scanline flood fill from a; stops once b is reached.
  thread_local std::vector<std::uint8_t> seen;
  seen.assign(static_cast<std::size_t>(cols) * rows, 0);
  thread_local std::vector<int> seeds;
  seeds.assign(1, a);
  while (!seeds.empty()) {
    const int s0 = seeds.back();
    seeds.pop_back();
    if (seen[s0]) continue;
    const int r = s0 / cols, row = r * cols;
    int lo = s0 % cols, hi = lo;
    while (lo > 0 && open[row + lo - 1] && !seen[row + lo - 1]) --lo;
    while (hi + 1 < cols && open[row + hi + 1] && !seen[row + hi + 1]) ++hi;
    for (int c = lo; c <= hi; ++c) seen[row + c] = 1;
    if (b >= row + lo && b <= row + hi) return true;
    for (int r2 : {r - 1, r + 1}) {
      if (r2 < 0 || r2 >= rows) continue;
      const int row2 = r2 * cols;
      for (int c = lo; c <= hi; ++c)
        if (open[row2 + c] && !seen[row2 + c] &&
            (c == lo || !open[row2 + c - 1] || seen[row2 + c - 1]))
          seeds.push_back(row2 + c);
    }
  }
  return false;
}

namespace {

/// Lower envelope of the parabolas (k - q)^2 + f[k] over k (Felzenszwalb and Huttenlocher): per
/// q the smallest value, in O(n). f holds squared distances, infinity where unknown.
void envelope_1d(const double* f, int n, double* out, std::vector<int>& v, std::vector<double>& z) {
  v.resize(n + 1);
  z.resize(n + 2);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    double s = 0;
    while (k >= 0) {
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    std::fill(out, out + n, std::numeric_limits<double>::infinity());
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double d = q - v[j];
    out[q] = d * d + f[v[j]];
  }
}

}  // namespace

void squared_distance_to_blocked(const std::uint8_t* blocked, int cols, int rows,
                                 std::vector<double>* out) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double>& d = *out;
  d.assign(static_cast<std::size_t>(cols) * rows, inf);
  // Columns: distance to the nearest blocked pixel in the same column (two sweeps), squared.
  std::vector<double> up(rows);
  for (int c = 0; c < cols; ++c) {
    double last = -inf;
    for (int r = 0; r < rows; ++r) {
      if (blocked[static_cast<std::size_t>(r) * cols + c]) last = r;
      up[r] = r - last;
    }
    last = inf;
    for (int r = rows - 1; r >= 0; --r) {
      if (blocked[static_cast<std::size_t>(r) * cols + c]) last = r;
      const double e = std::min(up[r], last - r);
      d[static_cast<std::size_t>(r) * cols + c] = std::isfinite(e) ? e * e : inf;
    }
  }
  // Rows: lower envelope over the column distances.
  std::vector<double> row(cols);
  std::vector<int> v;
  std::vector<double> z;
  for (int r = 0; r < rows; ++r) {
    double* dr = d.data() + static_cast<std::size_t>(r) * cols;
    std::copy(dr, dr + cols, row.begin());
    envelope_1d(row.data(), cols, dr, v, z);
  }
}

void keep_clear(const std::uint8_t* bl, int cols, int rows, double need, ClearanceMethod method,
                std::uint8_t* fr) {
  const int n = cols * rows;
  const int R = static_cast<int>(std::ceil(std::sqrt(std::max(need, 0.0))));
  for (int i = 0; i < n; ++i) fr[i] = bl[i] ^ 1;
  // The nearest blocked pixel of any unblocked pixel is a boundary pixel, so stamping a disc
  // around each boundary pixel is exact; it costs the boundary length times the disc's rows.
  // When that exceeds a few passes over the map (a large radius in pixels, long boundaries), the
  // exact squared distance transform does the same in linear time.
  thread_local std::vector<int> boundary;
  boundary.clear();
  for (int r = 0; r < rows; ++r) {
    const std::uint8_t* b = bl + static_cast<std::size_t>(r) * cols;
    const std::uint8_t* bu = r + 1 < rows ? b + cols : b;
    const std::uint8_t* bd = r > 0 ? b - cols : b;
    for (int c = 0; c < cols; ++c) {
      if (c + 8 <= cols && (c & 7) == 0) {  // skip 8 unblocked pixels at a time
        std::uint64_t w;
        std::memcpy(&w, b + c, 8);
        if (w == 0) {
          c += 7;
          continue;
        }
      }
      if (!b[c]) continue;
      // A 4-neighbour test is enough: the blocked pixel nearest to an unblocked one has a
      // 4-neighbour nearer still (one step towards it), which is therefore unblocked.
      if ((c > 0 && !b[c - 1]) || (c + 1 < cols && !b[c + 1]) || !bu[c] || !bd[c])
        boundary.push_back(r * cols + c);
    }
  }
  if (method == ClearanceMethod::Auto)
    method = static_cast<double>(boundary.size()) * (2 * R + 1) <= 4.0 * n
                 ? ClearanceMethod::Discs
                 : ClearanceMethod::DistanceTransform;
  if (method == ClearanceMethod::Discs) {
    std::vector<int> span(2 * R + 1, -1);  // per dr + R: largest dc with dc^2 + dr^2 < need
    for (int dr = -R; dr <= R; ++dr)
      for (int dc = 0; dc <= R; ++dc)
        if (dc * dc + dr * dr < need) span[dr + R] = dc;
    for (int p : boundary) {
      const int c = p % cols, r = p / cols;
      for (int dr = -R; dr <= R; ++dr) {
        const int r2 = r + dr, w = span[dr + R];
        if (w < 0 || r2 < 0 || r2 >= rows) continue;
        const int lo = std::max(0, c - w), hi = std::min(cols - 1, c + w);
        std::fill(fr + static_cast<std::size_t>(r2) * cols + lo,
                  fr + static_cast<std::size_t>(r2) * cols + hi + 1, 0);
      }
    }
  } else {
    thread_local std::vector<double> d2;
    squared_distance_to_blocked(bl, cols, rows, &d2);
    for (int i = 0; i < n; ++i)
      if (d2[i] < need) fr[i] = 0;
  }
}

Vec3 CostMap::point(int i) const {
  const int c = i % cols_, r = i / cols_;
  const Vec2 p = terrain_->center(c, r);
  return {p.x, p.y, terrain_->height[i]};
}

double CostMap::direct_length() const {
  if (start_ < 0 || goal_ < 0) return 0;
  const Vec3 a = start_point(), b = goal_point();
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

CostMap::CostMap(const Scene& scene, const Terrain& t, CircuitId circuit)
    : terrain_(&t),
      circuit_(circuit),
      params_(scene.planner),
      cols_(t.cols()),
      rows_(t.rows()),
      res_(t.resolution()),
      clearance_(scene.ink.width / 2 + scene.planner.clearance_margin) {
  const int n = cols_ * rows_;
  const Polarity own = circuit_polarity(circuit);
  const int other = circuit == CircuitId::A ? 1 : 0;
  const float insul = static_cast<float>(params_.insulation_height);
  const float* H = t.height.data();

  // Per pixel: bit 0 when a neighbour's height differs (not flat), bit 1 when one differs by
  // more than max_slope * distance (a wall edge, which blocks both ends). Each undirected edge
  // (E, N, NE, NW of every pixel) is tested once per row into a buffer, then ORed into both of
  // its ends; written as plain loops over rows so that the compiler vectorizes them.
  const float max_axial = static_cast<float>(params_.max_slope * res_);
  const float max_diag = static_cast<float>(params_.max_slope * res_ * std::sqrt(2.0));
  const int cols = cols_, rows = rows_;  // (locals: byte stores may alias members)
  thread_local std::vector<std::uint8_t> code, edges;
  code.assign(n, 0);
  blocked_.resize(n);
  edges.assign(4 * static_cast<std::size_t>(cols), 0);
  std::uint8_t* e_e = edges.data();
  std::uint8_t* e_n = e_e + cols;
  std::uint8_t* e_ne = e_n + cols;
  std::uint8_t* e_nw = e_ne + cols;
  auto edge = [](float a, float b, float limit) {
    const float dh = std::fabs(a - b);
    return static_cast<std::uint8_t>((dh != 0.0f ? 1 : 0) | (dh > limit ? 2 : 0));
  };
  for (int r = 0; r < rows; ++r) {
    const float* h = H + static_cast<std::ptrdiff_t>(r) * cols;
    std::uint8_t* out = code.data() + static_cast<std::ptrdiff_t>(r) * cols;
    for (int c = 0; c + 1 < cols; ++c) e_e[c] = edge(h[c], h[c + 1], max_axial);
    for (int c = 0; c + 1 < cols; ++c) out[c] |= e_e[c];
    for (int c = 0; c + 1 < cols; ++c) out[c + 1] |= e_e[c];
    if (r + 1 == rows) break;
    const float* up = h + cols;
    std::uint8_t* out_up = out + cols;
    for (int c = 0; c < cols; ++c) e_n[c] = edge(h[c], up[c], max_axial);
    for (int c = 0; c + 1 < cols; ++c) e_ne[c] = edge(h[c], up[c + 1], max_diag);
    for (int c = 1; c < cols; ++c) e_nw[c] = edge(h[c], up[c - 1], max_diag);
    for (int c = 0; c < cols; ++c) out[c] |= e_n[c] | e_ne[c] | e_nw[c];
    for (int c = 0; c < cols; ++c) out_up[c] |= e_n[c];
    for (int c = 0; c + 1 < cols; ++c) out_up[c + 1] |= e_ne[c];
    for (int c = 1; c < cols; ++c) out_up[c - 1] |= e_nw[c];
  }
  // Blocked: a wall edge, the other circuit's electrode, an uncovered zone, or the other
  // circuit's ink less than the insulation height below the surface (NaN, no ink, compares
  // false).
  std::uint8_t foreign[129] = {};  // by electrode index + 1
  for (std::size_t e = 0; e < scene.electrodes.bars.size() && e < 128; ++e)
    foreign[e + 1] = scene.electrodes.bars[e].polarity != own ? 1 : 0;
  const std::int8_t* el = t.electrode.data();
  const std::uint8_t* forb = t.forbidden.data();
  const std::int32_t* obj = t.object.data();
  const float* iz = t.ink_z[other].data();
  const bool measured = t.measured;  // a measured surface covers a zone wherever it is high
  flat_.resize(n);
  std::uint8_t* bl = blocked_.data();
  std::uint8_t* fl = flat_.data();
  const std::uint8_t* cd = code.data();
  for (int i = 0; i < n; ++i) {
    bl[i] = static_cast<std::uint8_t>(cd[i] >> 1);
    fl[i] = static_cast<std::uint8_t>((cd[i] & 1) ^ 1);
  }
  for (int i = 0; i < n; ++i) bl[i] |= static_cast<std::uint8_t>(H[i] - iz[i] < insul);
  for (int i0 = 0; i0 < n; i0 += 8) {  // zones and bars cover few pixels: skip 8 at a time
    const int i1 = std::min(n, i0 + 8);
    if (i1 - i0 == 8) {
      std::uint64_t f, e;
      std::memcpy(&f, forb + i0, 8);
      std::memcpy(&e, el + i0, 8);
      if (f == 0 && e == ~std::uint64_t{0}) continue;  // no zone, no bar (index -1 everywhere)
    }
    for (int i = i0; i < i1; ++i) {
      if (forb[i] && !((obj[i] >= 0 || measured) && H[i] >= insul)) bl[i] = 1;
      if (el[i] >= 0) bl[i] |= foreign[el[i] + 1];
    }
  }
  // Clearance: the exact distance from each centre to the real geometry, within band_ of the
  // edges (each edge visits the rows of its band, and in each row only the columns its band
  // spans); beyond the band every point of a pixel's square is clear.
  const double cl = clearance_;
  near_ = cl + std::sqrt(0.5) * res_;
  // Half a knight's move is sqrt(5) / 2 pixels; 1 um more than the bound, so that rounding
  // never lets a step through that the exact test (to 1 nm) would refuse.
  tight_ = std::sqrt(cl * cl + 1.25 * res_ * res_) + 1e-6;
  band_ = std::max(near_, tight_) * (1 + 1e-9);
  zone_.assign(n, 0);
  const double cl2 = cl * cl, tight2 = tight_ * tight_, near2 = near_ * near_;
  const double deep = cl - std::sqrt(0.5) * res_, deep2 = deep > 0 ? deep * deep : -1;
  const double band = band_;
  // Work of a few passes over the map's pixels (what the raster rule costs): beyond it, scenes
  // of many overlapping items whose outlines cross everywhere get the raster rule.
  const double budget = 16.0 * n + 1e6;
  // A measured surface is not the scene's geometry: its walls are the raster's.
  exact_ = !t.measured && blocking_edges(scene, circuit, res_, budget, &edges_);
  if (exact_) {
    double stamps = 0;
    for (const Segment2& e : edges_) {  // the band's pixels on the map
      const double y0 = std::max(0.0, std::min(e.a.y, e.b.y) - band);
      const double y1 = std::min(rows_ * res_, std::max(e.a.y, e.b.y) + band);
      const double rows_in = std::max(0.0, (y1 - y0) / res_ + 1);
      stamps += std::min(rows_in * (2 * band / res_ + 2) + std::abs(e.b.x - e.a.x) / res_,
                         rows_in * cols_);
    }
    exact_ = stamps <= budget;
  }
  if (!exact_) edges_.clear();
  for (const Segment2& e : edges_) {
    const double y0 = std::min(e.a.y, e.b.y) - band, y1 = std::max(e.a.y, e.b.y) + band;
    const int r0 = std::max(0, static_cast<int>(std::floor(y0 / res_ - 0.5)));
    const int r1 = std::min(rows_ - 1, static_cast<int>(std::ceil(y1 / res_ - 0.5)));
    const double dx = e.b.x - e.a.x, dy = e.b.y - e.a.y, l2 = dx * dx + dy * dy;
    for (int r = r0; r <= r1; ++r) {
      const double y = (r + 0.5) * res_;
      double u0 = 0, u1 = 1;  // the part of the edge within band of this row's line
      if (dy != 0) {
        u0 = (y - band - e.a.y) / dy;
        u1 = (y + band - e.a.y) / dy;
        if (u0 > u1) std::swap(u0, u1);
        u0 = std::clamp(u0, 0.0, 1.0);
        u1 = std::clamp(u1, 0.0, 1.0);
      }
      const double xl = std::min(e.a.x + u0 * dx, e.a.x + u1 * dx) - band;
      const double xr = std::max(e.a.x + u0 * dx, e.a.x + u1 * dx) + band;
      const int c0 = std::max(0, static_cast<int>(std::floor(xl / res_ - 0.5)));
      const int c1 = std::min(cols_ - 1, static_cast<int>(std::ceil(xr / res_ - 0.5)));
      std::uint8_t* z = zone_.data() + static_cast<std::ptrdiff_t>(r) * cols_;
      for (int c = c0; c <= c1; ++c) {  // squared distances: no root in the loop
        const double px = (c + 0.5) * res_ - e.a.x, py = y - e.a.y;
        const double t = l2 > 0 ? std::clamp((px * dx + py * dy) / l2, 0.0, 1.0) : 0.0;
        const double ex = px - t * dx, ey = py - t * dy, v2 = ex * ex + ey * ey;
        z[c] |= static_cast<std::uint8_t>((v2 < cl2 ? kClear : 0) | (v2 < tight2 ? kTight : 0) |
                                          (v2 < near2 ? kNear : 0) | (v2 < deep2 ? kDeep : 0));
      }
    }
  }
  // Edges by tile: each edge in every tile its band's bounding box reaches.
  const int tile_rows = (rows_ + kTile - 1) / kTile;
  tile_cols_ = (cols_ + kTile - 1) / kTile;
  tile_start_.assign(static_cast<std::size_t>(tile_cols_) * tile_rows + 1, 0);
  auto tiles = [&](const Segment2& e, auto&& visit) {
    const double tsz = kTile * res_;
    const int c0 = std::max(0, static_cast<int>(std::floor((std::min(e.a.x, e.b.x) - band) / tsz)));
    const int c1 = std::min(tile_cols_ - 1,
                            static_cast<int>(std::floor((std::max(e.a.x, e.b.x) + band) / tsz)));
    const int r0 = std::max(0, static_cast<int>(std::floor((std::min(e.a.y, e.b.y) - band) / tsz)));
    const int r1 = std::min(tile_rows - 1,
                            static_cast<int>(std::floor((std::max(e.a.y, e.b.y) + band) / tsz)));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) visit(r * tile_cols_ + c);
  };
  for (const Segment2& e : edges_) tiles(e, [&](int t) { ++tile_start_[t + 1]; });
  for (std::size_t t = 1; t < tile_start_.size(); ++t) tile_start_[t] += tile_start_[t - 1];
  tile_edges_.assign(tile_start_.back(), 0);
  {
    std::vector<int> fill(tile_start_.begin(), tile_start_.end() - 1);
    for (std::size_t k = 0; k < edges_.size(); ++k)
      tiles(edges_[k], [&](int t) { tile_edges_[fill[t]++] = static_cast<int>(k); });
  }
  free_.resize(n);
  if (exact_) {
    const std::uint8_t* z = zone_.data();
    for (int i = 0; i < n; ++i) free_[i] = static_cast<std::uint8_t>(!(bl[i] | (z[i] & kClear)));
  } else {
    // The raster rule: centres clearance + half a pixel diagonal from every blocked centre.
    // Every point of a wall's edge lies in a square of four blocked centres, whose nearest point
    // to a centre is a corner, so ink within half a diagonal of a free centre keeps the clearance
    // from walls; from zones, bars and ink the clearance less half a diagonal (their pixels
    // beside them are not blocked).
    const double rad_px = cl / res_ + std::sqrt(0.5);
    keep_clear(bl, cols_, rows_, rad_px * rad_px - 1e-6, ClearanceMethod::Auto, free_.data());
  }
  // The table's edge is a straight line, so a segment between two centres that keep the
  // clearance from it keeps it all along: a pixel is free when its centre is at least the
  // clearance from the edge (rows and columns d < edge_px from the outermost are too close).
  const int edge_px = static_cast<int>(std::ceil(clearance_ / res_ - 0.5 - 1e-9));
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      const int d = std::min(std::min(c, cols_ - 1 - c), std::min(r, rows_ - 1 - r));
      if (d >= edge_px) {
        c = std::max(c, cols_ - edge_px - 1);  // skip the interior of this row
        continue;
      }
      free_[r * cols_ + c] = 0;
    }

  // Contacts: one pixel inside each bar's inner tip.
  auto contact = [&](Side side) {
    const Electrode& e = scene.electrode(side, own);
    const Vec2 tip = electrode_tip(e, scene.workspace);
    const double dx = e.center.x - tip.x, dy = e.center.y - tip.y, l = std::hypot(dx, dy);
    const double back = std::min(res_, e.length / 2);
    Vec2 p{tip.x + dx / l * back, tip.y + dy / l * back};
    int c, r;
    return t.to_pixel(p, &c, &r) ? r * cols_ + c : -1;
  };
  start_ = contact(Side::Robot);
  goal_ = contact(Side::Power);
  const char* name = circuit == CircuitId::A ? "A" : "B";
  if (start_ >= 0 && goal_ >= 0 && free_[start_] && free_[goal_]) {
    // 4-connectivity reaches exactly what the searches reach: they step diagonally (or by a
    // knight move) only when the side pixels are free, so every such step has a 4-connected
    // detour.
    connected_ = four_connected(free_.data(), cols_, rows_, start_, goal_);
  }
  auto covered = [&](int i) { return t.object[i] >= 0 || t.electrode[i] < 0; };
  const std::string c = std::string("circuit ") + name + ": ";
  if (start_ < 0 || goal_ < 0)
    problem_ = c + "electrode tip off the map";
  else if (covered(start_))
    problem_ = c + "robot electrode is covered by an object";
  else if (covered(goal_))
    problem_ = c + "power electrode is covered by an object";
  else if (!free_[start_])
    problem_ = c + "robot electrode is hemmed in (no clearance)";
  else if (!free_[goal_])
    problem_ = c + "power electrode is hemmed in (no clearance)";
}

}  // namespace ink
