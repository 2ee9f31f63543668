// Any-angle planner on the surface: grid A* over 16 moves (8 neighbours + knight moves, 3D step
// costs, exact 16-move lattice heuristic, 0.1 mm bucket queue) for the route, then the route is
// pulled taut: greedy string pulling over straight free segments, and vertex relaxation (each bend
// moves to the neighbouring pixel that shortens the path, or is dropped, until nothing improves).
// Segment costs are 3D surface lengths, so a straight run over a ramp costs what the ink will
// really cover.
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/planning/grid_queue.h"
#include "core/planning/path_search.h"
#include "core/planning/surface_path.h"

namespace ink {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Surface length of a straight segment, or infinity when it leaves the free pixels.
double seg(const CostMap& m, int a, int b) {
  double len = 0;
  return segment_free(m, a, b, &len) ? len : kInf;
}

/// String pulling over the A* chain (cumulative costs g along it): from each anchor, jump to
/// the farthest chain pixel reachable by a straight free segment no longer than the chain
/// (galloping then bisection, so O(log n) segment tests per anchor).
std::vector<int> string_pull(const CostMap& m, const std::vector<int>& chain,
                             const std::vector<double>& g) {
  const std::size_t n = chain.size();
  std::vector<int> out{chain.front()};
  std::size_t anchor = 0;
  auto ok = [&](std::size_t j) {
    return seg(m, chain[anchor], chain[j]) <= g[j] - g[anchor] + 1e-12;
  };
  while (anchor + 1 < n) {
    std::size_t good = anchor + 1, step = 1;
    std::size_t bad = n;
    while (true) {
      const std::size_t j = std::min(n - 1, good + step);
      if (j == good) break;
      if (ok(j)) {
        good = j;
        step *= 2;
      } else {
        bad = j;
        break;
      }
    }
    while (bad - good > 1 && bad < n) {
      const std::size_t mid = (good + bad) / 2;
      if (ok(mid))
        good = mid;
      else
        bad = mid;
    }
    out.push_back(chain[good]);
    anchor = good;
  }
  return out;
}

/// Moves bends to neighbouring pixels while that shortens the path; drops bends that are not
/// needed. Stops when a full pass improves nothing (or after a bounded number of passes).
void relax(const CostMap& m, std::vector<int>& v) {
  const int cols = m.cols(), rows = m.rows();
  for (int pass = 0; pass < 200; ++pass) {
    bool improved = false;
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      const double cur = seg(m, v[i - 1], v[i]) + seg(m, v[i], v[i + 1]);
      const double skip = seg(m, v[i - 1], v[i + 1]);
      if (skip < kInf && skip <= cur + 1e-12) {
        v.erase(v.begin() + static_cast<long>(i));
        --i;
        improved = true;
        continue;
      }
      const int c = v[i] % cols, r = v[i] / cols;
      double best = cur;
      int best_px = v[i];
      for (int k = 0; k < 8; ++k) {
        const int c2 = c + kNbrDc[k], r2 = r + kNbrDr[k];
        if (c2 < 0 || r2 < 0 || c2 >= cols || r2 >= rows) continue;
        const int q = r2 * cols + c2;
        if (!m.free(q)) continue;
        const double a = seg(m, v[i - 1], q);
        if (a >= best) continue;
        const double len = a + seg(m, q, v[i + 1]);
        if (len < best - 1e-12) {
          best = len;
          best_px = q;
        }
      }
      if (best_px != v[i]) {
        v[i] = best_px;
        improved = true;
      }
    }
    if (!improved) break;
  }
}

/// The 16 moves of the search: 8 neighbours and 8 knight moves, with the cells a straight
/// move passes between its end pixels (checked free: no corner cutting).
struct Move16 {
  int dc, dr;
  double len;     ///< planar length in pixels
  int via[2][2];  ///< intermediate cells (dc, dr); via[1] unused for axial moves
  int nvia;
};

const Move16* moves16() {
  static const std::vector<Move16> m = [] {
    const int list[16][2] = {{1, 0},  {-1, 0},  {0, 1},  {0, -1}, {1, 1},  {1, -1},
                             {-1, 1}, {-1, -1}, {2, 1},  {2, -1}, {-2, 1}, {-2, -1},
                             {1, 2},  {1, -2},  {-1, 2}, {-1, -2}};
    std::vector<Move16> out;
    for (const auto& d : list) {
      Move16 mv{d[0], d[1], std::hypot(d[0], d[1]), {{0, 0}, {0, 0}}, 0};
      const int ac = std::abs(d[0]), ar = std::abs(d[1]);
      if (ac == 1 && ar == 1)
        mv = {d[0], d[1], mv.len, {{d[0], 0}, {0, d[1]}}, 2};
      else if (ac == 2)
        mv = {d[0], d[1], mv.len, {{d[0] / 2, 0}, {d[0] / 2, d[1]}}, 2};
      else if (ar == 2)
        mv = {d[0], d[1], mv.len, {{0, d[1] / 2}, {d[0], d[1] / 2}}, 2};
      out.push_back(mv);
    }
    return out;
  }();
  return m.data();
}

/// Exact length of the shortest path over the 16-move lattice on open flat ground (pixels):
/// admissible and consistent for the 16-move 3D costs.
inline double lattice16(int a, int b, int cols) {
  int dx = std::abs(a % cols - b % cols), dy = std::abs(a / cols - b / cols);
  if (dx < dy) std::swap(dx, dy);
  if (2 * dy <= dx) return dy * 2.23606797749979 + (dx - 2 * dy);
  return (dx - dy) * 2.23606797749979 + (2 * dy - dx) * 1.4142135623730951;
}

/// One grid route: 16-move A* from start to goal over free pixels not in `veto` (may be
/// empty). Returns the pixel chain (empty when none) and its cumulative costs.
struct Route {
  std::vector<int> chain;
  std::vector<double> g;
  bool cancelled = false;
};

Route route16(const CostMap& m, const std::vector<char>& veto, const CancelToken* cancel,
              std::size_t* expanded) {
  Route out;
  const int n = m.cols() * m.rows(), cols = m.cols(), rows = m.rows();
  const int start = m.start(), goal = m.goal();
  const Move16* mv = moves16();
  auto ok = [&](int q) { return m.free(q) && (veto.empty() || !veto[q]); };
  std::vector<double> g(n, kInf);
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  const double px = m.resolution(), px2 = px * px;
  BucketQueue open(lattice16(start, goal, cols) * px, 1e-4);
  g[start] = 0;
  open.push(lattice16(start, goal, cols) * px, start);
  while (!open.empty()) {
    const int s = open.pop();
    if (closed[s]) continue;
    closed[s] = 1;
    ++*expanded;
    if (s == goal) break;
    if (cancel && (*expanded & 1023) == 0 && cancel->cancelled()) {
      out.cancelled = true;
      return out;
    }
    const int sc = s % cols, sr = s / cols;
    const double hs = m.height(s);
    for (int k = 0; k < 16; ++k) {
      const int c = sc + mv[k].dc, r = sr + mv[k].dr;
      if (c < 0 || r < 0 || c >= cols || r >= rows) continue;
      const int q = r * cols + c;
      if (closed[q] || !ok(q)) continue;
      bool through = true;
      for (int v = 0; v < mv[k].nvia && through; ++v)
        through = ok((sr + mv[k].via[v][1]) * cols + sc + mv[k].via[v][0]);
      if (!through) continue;
      const double dz = m.height(q) - hs;
      const double step =
          dz == 0 ? mv[k].len * px : std::sqrt(mv[k].len * mv[k].len * px2 + dz * dz);
      const double cand = g[s] + step;
      if (cand < g[q]) {
        g[q] = cand;
        parent[q] = s;
        open.push(cand + lattice16(q, goal, cols) * px, q);
      }
    }
  }
  if (!closed[goal]) return out;
  for (int v = goal; v != -1; v = parent[v]) out.chain.push_back(v);
  std::reverse(out.chain.begin(), out.chain.end());
  for (int v : out.chain) out.g.push_back(g[v]);
  return out;
}

/// Pulls a route taut and returns its vertices and surface length.
std::vector<int> taut(const CostMap& m, const Route& r, double* length) {
  std::vector<int> v = string_pull(m, r.chain, r.g);
  relax(m, v);
  *length = 0;
  for (std::size_t k = 1; k < v.size(); ++k) *length += seg(m, v[k - 1], v[k]);
  return v;
}

}  // namespace

PathSearch find_path_anyangle(const CostMap& m, const CancelToken* cancel) {
  PathSearch res;
  const Route first = route16(m, {}, cancel, &res.expanded);
  if (first.cancelled) {
    res.status = PathSearch::Status::Cancelled;
    return res;
  }
  if (first.chain.empty()) {
    res.status = PathSearch::Status::NoPath;
    res.reason = std::string("circuit ") + to_string(m.circuit()) +
                 ": no path between the electrodes (walls, forbidden zones or the other "
                 "circuit's ink cut them off)";
    return res;
  }
  res.vertices = taut(m, first, &res.cost);
  // The 16-move lattice overrates some directions by up to 2.7 %, which can pick the wrong
  // side of an obstacle when both sides are close. When the taut path bends, search once more
  // with that path walled off (except near the contacts) and keep the shorter taut result.
  if (res.vertices.size() > 2) {
    const int cols = m.cols();
    std::vector<char> veto(static_cast<std::size_t>(cols) * m.rows(), 0);
    for (std::size_t k = 1; k < res.vertices.size(); ++k) {
      const int a = res.vertices[k - 1], b = res.vertices[k];
      const int ca = a % cols, ra = a / cols, cb = b % cols, rb = b / cols;
      const int steps = std::max(std::abs(cb - ca), std::abs(rb - ra));
      for (int s = 0; s <= steps; ++s) {
        const int c = ca + (cb - ca) * s / std::max(steps, 1),
                  r = ra + (rb - ra) * s / std::max(steps, 1);
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int cc = c + dc, rr = r + dr;
            if (cc >= 0 && rr >= 0 && cc < cols && rr < m.rows()) veto[rr * cols + cc] = 1;
          }
      }
    }
    const int keep = 4;  // pixels around the contacts stay open
    for (int p : {m.start(), m.goal()})
      for (int dr = -keep; dr <= keep; ++dr)
        for (int dc = -keep; dc <= keep; ++dc) {
          const int cc = p % cols + dc, rr = p / cols + dr;
          if (cc >= 0 && rr >= 0 && cc < cols && rr < m.rows()) veto[rr * cols + cc] = 0;
        }
    const Route second = route16(m, veto, cancel, &res.expanded);
    if (second.cancelled) {
      res.status = PathSearch::Status::Cancelled;
      return res;
    }
    if (!second.chain.empty()) {
      double len2 = 0;
      std::vector<int> v2 = taut(m, second, &len2);
      if (len2 < res.cost) {
        res.vertices = std::move(v2);
        res.cost = len2;
      }
    }
  }
  res.status = PathSearch::Status::Found;
  return res;
}

}  // namespace ink
