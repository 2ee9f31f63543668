// Reference planner: A* over a dense lattice (every primitive move (dc, dr) with
// max(|dc|, |dr|) <= kRadius), edges valid when the straight segment stays on free pixels,
// costs = 3D surface length. It is slow, and used to check the other planners: in free space
// its paths are at most reference_lattice_error() longer than the continuous optimum.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/planning/grid_queue.h"
#include "core/planning/path_search.h"
#include "core/planning/surface_path.h"

namespace ink {

namespace {

constexpr int kRadius = 8;

struct Move {
  int dc, dr;
  double len;
};

const std::vector<Move>& moves() {
  static const std::vector<Move> m = [] {
    std::vector<Move> out;
    for (int dr = -kRadius; dr <= kRadius; ++dr)
      for (int dc = -kRadius; dc <= kRadius; ++dc)
        if ((dc || dr) && std::gcd(std::abs(dc), std::abs(dr)) == 1)
          out.push_back({dc, dr, std::hypot(dc, dr)});
    return out;
  }();
  return m;
}

}  // namespace

double reference_lattice_error() {
  // Between two angularly adjacent moves u, v every direction is a positive combination
  // a u + b v; the excess (a|u| + b|v|) / |a u + b v| - 1 peaks somewhere in between: sample.
  std::vector<double> ang;
  for (const Move& mv : moves()) ang.push_back(std::atan2(mv.dr, mv.dc));
  std::vector<std::size_t> order(ang.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return ang[a] < ang[b]; });
  double worst = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Move u = moves()[order[k]], v = moves()[order[(k + 1) % order.size()]];
    for (int s = 1; s < 200; ++s) {
      const double a = s / 200.0, b = 1 - a;
      const double x = a * u.dc + b * v.dc, y = a * u.dr + b * v.dr;
      worst = std::max(worst, (a * u.len + b * v.len) / std::hypot(x, y) - 1);
    }
  }
  return worst;
}

PathSearch find_path_reference(const CostMap& m, const CancelToken* cancel) {
  PathSearch res;
  const int n = m.cols() * m.rows(), cols = m.cols(), rows = m.rows();
  const int start = m.start(), goal = m.goal();
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  GridQueue open;
  g[start] = 0;
  open.push(euclid3(m, start, goal), start);
  while (!open.empty()) {
    const int s = open.pop();
    if (closed[s]) continue;
    closed[s] = 1;
    ++res.expanded;
    if (s == goal) break;
    if (cancel && (res.expanded & 255) == 0 && cancel->cancelled()) {
      res.status = PathSearch::Status::Cancelled;
      return res;
    }
    const int sc = s % cols, sr = s / cols;
    for (const Move& mv : moves()) {
      const int c = sc + mv.dc, r = sr + mv.dr;
      if (c < 0 || r < 0 || c >= cols || r >= rows) continue;
      const int q = r * cols + c;
      if (closed[q] || !m.free(q)) continue;
      if (g[s] + euclid3(m, s, q) >= g[q]) continue;
      double len = 0;
      if (!segment_free(m, s, q, &len)) continue;
      if (g[s] + len < g[q]) {
        g[q] = g[s] + len;
        parent[q] = s;
        open.push(g[q] + euclid3(m, q, goal), q);
      }
    }
  }
  if (!closed[goal]) {
    res.status = PathSearch::Status::NoPath;
    res.reason =
        std::string("circuit ") + to_string(m.circuit()) + ": no path between the electrodes";
    return res;
  }
  for (int v = goal; v != -1; v = parent[v]) res.vertices.push_back(v);
  std::reverse(res.vertices.begin(), res.vertices.end());
  res.cost = g[goal];
  res.status = PathSearch::Status::Found;
  return res;
}

}  // namespace ink
