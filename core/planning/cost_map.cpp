#include "core/planning/cost_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ink {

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
  std::vector<std::uint8_t> blocked(n, 0);
  flat_.assign(n, 1);

  // Wall edges: check each undirected 8-neighbour edge once (E, N, NE, NW). Most edges are
  // flat (dh == 0), so that case costs one compare.
  const float max_axial = static_cast<float>(params_.max_slope * res_);
  const float max_diag = static_cast<float>(params_.max_slope * res_ * std::sqrt(2.0));
  const float* H = t.height.data();
  auto edge = [&](int i, int j, float limit) {
    const float dh = std::abs(H[j] - H[i]);
    if (dh == 0.0f) return;
    flat_[i] = flat_[j] = 0;
    if (dh > limit) blocked[i] = blocked[j] = 1;
  };
  for (int r = 0; r < rows_; ++r) {
    const int row = r * cols_;
    const bool up = r + 1 < rows_;
    for (int c = 0; c < cols_; ++c) {
      const int i = row + c;
      if (c + 1 < cols_) edge(i, i + 1, max_axial);
      if (!up) continue;
      edge(i, i + cols_, max_axial);
      if (c + 1 < cols_) edge(i, i + cols_ + 1, max_diag);
      if (c > 0) edge(i, i + cols_ - 1, max_diag);
    }
  }
  for (int i = 0; i < n; ++i) {
    const int e = t.electrode[i];
    if (e >= 0) {
      const Electrode& bar = scene.electrodes.bars[e];
      if (bar.polarity != own) blocked[i] = 1;
    }
    if (t.forbidden[i] && !(t.object[i] >= 0 && t.height[i] >= insul)) blocked[i] = 1;
    const float iz = t.ink_z[other][i];
    if (!std::isnan(iz) && t.height[i] - iz < insul) blocked[i] = 1;
  }
  // Clearance: a pixel is free when no blocked pixel centre (and no point outside the map) lies
  // closer than the clearance radius. The nearest blocked pixel of any unblocked pixel is a
  // boundary pixel, so stamping a disc around each boundary pixel is exact.
  const double rad_px = clearance_ / res_;
  const double need = rad_px * rad_px - 1e-6;
  const int R = static_cast<int>(std::ceil(rad_px));
  std::vector<std::pair<int, int>> disc;  // offsets (dc, dr) with dc^2 + dr^2 < need
  for (int dr = -R; dr <= R; ++dr)
    for (int dc = -R; dc <= R; ++dc)
      if (dc * dc + dr * dr < need) disc.emplace_back(dc, dr);
  free_.assign(n, 1);
  for (int i = 0; i < n; ++i)
    if (blocked[i]) free_[i] = 0;
  auto stamp = [&](int c, int r) {
    for (const auto& [dc, dr] : disc) {
      const int c2 = c + dc, r2 = r + dr;
      if (c2 >= 0 && r2 >= 0 && c2 < cols_ && r2 < rows_) free_[r2 * cols_ + c2] = 0;
    }
  };
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      const int i = r * cols_ + c;
      if (!blocked[i]) continue;
      // A 4-neighbour test is enough: the blocked pixel nearest to an unblocked one has a
      // 4-neighbour nearer still (one step towards it), which is therefore unblocked.
      const bool boundary = (c > 0 && !blocked[i - 1]) || (c + 1 < cols_ && !blocked[i + 1]) ||
                            (r > 0 && !blocked[i - cols_]) ||
                            (r + 1 < rows_ && !blocked[i + cols_]);
      if (boundary) stamp(c, r);
    }
  // The workspace edge: pixels closer than the radius to the outside ring of centres.
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      const int d = std::min(std::min(c + 1, cols_ - c), std::min(r + 1, rows_ - r));
      if (d > R) {
        c = std::max(c, cols_ - R - 2);  // skip the interior of this row
        continue;
      }
      if (double(d) * d < need) free_[r * cols_ + c] = 0;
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
    // Scanline flood fill from the start with 4-connectivity, which reaches exactly what the
    // searches reach: they step diagonally (or by a knight move) only when the side pixels are
    // free, so every such step has a 4-connected detour. Stops once the goal is reached.
    std::vector<std::uint8_t> seen(n, 0);
    std::vector<int> seeds{start_};
    while (!seeds.empty() && !connected_) {
      const int s0 = seeds.back();
      seeds.pop_back();
      if (seen[s0]) continue;
      const int r = s0 / cols_, row = r * cols_;
      int lo = s0 % cols_, hi = lo;
      while (lo > 0 && free_[row + lo - 1] && !seen[row + lo - 1]) --lo;
      while (hi + 1 < cols_ && free_[row + hi + 1] && !seen[row + hi + 1]) ++hi;
      for (int c = lo; c <= hi; ++c) seen[row + c] = 1;
      if (goal_ >= row + lo && goal_ <= row + hi) connected_ = true;
      for (int r2 : {r - 1, r + 1}) {
        if (r2 < 0 || r2 >= rows_) continue;
        const int row2 = r2 * cols_;
        for (int c = lo; c <= hi; ++c)
          if (free_[row2 + c] && !seen[row2 + c] &&
              (c == lo || !free_[row2 + c - 1] || seen[row2 + c - 1]))
            seeds.push_back(row2 + c);
      }
    }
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
