// Paths through gaps that only points off the pixel centres pass (docs/planning.md, "Gaps
// narrower than the pixel lattice"). The cost map's vertices are pixel centres: a gap a little
// wider than twice the clearance, slanted to the pixel rows, has no row of free centres through
// it although the ink's centreline fits. Here the free centres keep their grid steps and the
// corners of the geometry beside the gap get points at the clearance round them, joined by
// straight segments tested exactly (segment_free() between points): find_path_through_gaps()
// when the pixel searches find no path, shortcut_through_gaps() when the any-angle path goes
// round such a gap.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/planning/path_search.h"
#include "core/planning/surface_path.h"
#include "core/scene/geometry2d.h"

namespace ink {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kCornerPoints = 32;  ///< vertices of the polygon round each corner's circle
constexpr int kLinkRadius = 3;     ///< pixels: corner points join free centres this near
constexpr int kMaxGaps = 8;        ///< gaps tried before the circuit is called infeasible

/// Pixels that may hold a point keeping the clearance: not kDeep (some point of the square may
/// be clearance() from every edge), not blocked unless near() an edge (the raster blocks every
/// pixel beside a wall, although points of its square may keep the clearance; the edges
/// decide there) and some point of the square clearance() inside the table's edge. The pixels
/// a free path passes through are all such pixels, and 4-connected.
std::vector<std::uint8_t> possible_pixels(const CostMap& m) {
  const int cols = m.cols(), rows = m.rows(), n = cols * rows;
  std::vector<std::uint8_t> open(static_cast<std::size_t>(n));
  const std::uint8_t* zn = m.zone_mask().data();
  const std::uint8_t* bl = m.blocked_mask().data();
  std::uint8_t* o = open.data();
  for (int i = 0; i < n; ++i)  // branch-free: vectorized
    o[i] = static_cast<std::uint8_t>(((zn[i] & CostMap::kDeep) == 0) &
                                     ((bl[i] == 0) | ((zn[i] & CostMap::kNear) != 0)));
  // The table's edge: rows and columns whose far side is less than the clearance from it.
  const int edge = static_cast<int>(std::ceil(m.clearance() / m.resolution() - 1 - 1e-9));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      if (std::min(std::min(c, cols - 1 - c), std::min(r, rows - 1 - r)) >= edge) {
        c = std::max(c, cols - edge - 1);  // skip the interior of this row
        continue;
      }
      o[r * cols + c] = 0;
    }
  return open;
}

/// The route from start to goal over `open` pixels (4-connected) with the fewest steps the
/// searches cannot take (onto a pixel that is not free, or one step_clear() refuses; 0-1
/// breadth-first search); the pixels those steps enter, in `gap`. False when `open` does not
/// join the electrodes.
bool gap_route(const CostMap& m, const std::vector<std::uint8_t>& open, std::vector<int>* gap) {
  const int cols = m.cols(), rows = m.rows(), n = cols * rows;
  std::vector<int> dist(n, std::numeric_limits<int>::max()), parent(n, -1);
  std::deque<int> queue{m.start()};
  dist[m.start()] = 0;
  while (!queue.empty()) {
    const int p = queue.front();
    queue.pop_front();
    if (p == m.goal()) break;
    const int c = p % cols, r = p / cols;
    const int next[4] = {c > 0 ? p - 1 : -1, c + 1 < cols ? p + 1 : -1, r > 0 ? p - cols : -1,
                         r + 1 < rows ? p + cols : -1};
    for (int q : next) {
      if (q < 0 || !open[q]) continue;
      // A step the searches take costs nothing; one onto a pixel that is not free, or between
      // free centres that comes closer than the clearance to an edge, crosses the gap.
      const int w = m.free(q) && m.free(p) && step_clear(m, p, q) ? 0 : 1;
      if (dist[p] + w >= dist[q]) continue;
      dist[q] = dist[p] + w;
      parent[q] = p;
      if (w == 0)
        queue.push_front(q);
      else
        queue.push_back(q);
    }
  }
  if (parent[m.goal()] < 0) return false;
  gap->clear();
  for (int p = m.goal(); parent[p] >= 0; p = parent[p])
    if (dist[p] != dist[parent[p]]) gap->push_back(p);
  return true;
}

/// The vertices of a kCornerPoints-gon circumscribing the clearance circle of each of `ends`
/// (its sides touch the circle, so they keep the clearance from that corner) that keep the
/// clearance from every edge and the table's edge.
std::vector<Vec2> points_round(const CostMap& m, std::vector<Vec2> ends) {
  std::sort(ends.begin(), ends.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  ends.erase(std::unique(ends.begin(), ends.end(),
                         [](Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }),
             ends.end());
  const double c = m.clearance();
  // A polygon's side is rr cos(pi / K) from the corner: 1 um more than the clearance.
  const double rr = (c + 1e-6) / std::cos(kPi / kCornerPoints);
  const double w = m.cols() * m.resolution(), h = m.rows() * m.resolution();
  std::vector<Vec2> out;
  for (Vec2 q : ends)
    for (int k = 0; k < kCornerPoints; ++k) {
      const double a = 2 * kPi * k / kCornerPoints;
      const Vec2 p{q.x + rr * std::cos(a), q.y + rr * std::sin(a)};
      if (p.x >= c && p.y >= c && p.x <= w - c && p.y <= h - c && segment_free(m, p, p))
        out.push_back(p);
    }
  return out;
}

/// Points round the corners beside the gap: every end of an edge within clearance() + 2 pixels
/// of a gap pixel's centre (points_round()).
std::vector<Vec2> corner_points(const CostMap& m, const std::vector<int>& gap) {
  const Terrain& t = m.terrain();
  const double reach = m.clearance() + 2 * m.resolution();
  std::vector<int> tiles;
  for (int p : gap) tiles.push_back(m.tile_of(p));
  std::sort(tiles.begin(), tiles.end());
  tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
  std::vector<Vec2> ends;
  for (int tile : tiles) {
    const auto [e0, e1] = m.tile_edges(tile);
    for (const int* e = e0; e != e1; ++e)
      for (Vec2 q : {m.edges()[*e].a, m.edges()[*e].b})
        for (int p : gap) {
          const Vec2 o = t.center(p % m.cols(), p / m.cols());
          if (std::hypot(o.x - q.x, o.y - q.y) <= reach) {
            ends.push_back(q);
            break;
          }
        }
  }
  return points_round(m, ends);
}

/// The ends of pairs of edges that pass each other closer than the pixel centres open a gap
/// but at least 2 clearance() apart (2c to 2c + a pixel diagonal), where the point midway
/// between them keeps the clearance, lies on a pixel that is not free, and within the ellipse
/// |start - p| + |p - goal| < `bound` (only there can a path through it be shorter than one of
/// length `bound`)).
std::vector<Vec2> narrow_gap_ends(const CostMap& m, double bound) {
  const double c = m.clearance(), lo = 2 * c, hi = 2 * c + std::sqrt(2.0) * m.resolution();
  const Vec3 s3 = m.start_point(), g3 = m.goal_point();
  const Vec2 s{s3.x, s3.y}, g{g3.x, g3.y};
  const std::vector<Segment2>& edges = m.edges();
  auto closest_on = [](Vec2 p, const Segment2& e) {
    const double dx = e.b.x - e.a.x, dy = e.b.y - e.a.y, l2 = dx * dx + dy * dy;
    const double u =
        l2 > 0 ? std::clamp(((p.x - e.a.x) * dx + (p.y - e.a.y) * dy) / l2, 0.0, 1.0) : 0.0;
    return Vec2{e.a.x + u * dx, e.a.y + u * dy};
  };
  std::vector<Vec2> ends;
  std::vector<std::uint64_t> seen;
  const int tiles = ((m.rows() + CostMap::kTile - 1) / CostMap::kTile) *
                    ((m.cols() + CostMap::kTile - 1) / CostMap::kTile);
  for (int t = 0; t < tiles; ++t) {
    const auto [e0, e1] = m.tile_edges(t);
    for (const int* i = e0; i != e1; ++i)
      for (const int* j = i + 1; j != e1; ++j) {
        const Segment2 &a = edges[*i], &b = edges[*j];
        // Pieces of one outline meet at an end; far pairs are apart by their boxes already.
        auto same = [](Vec2 p, Vec2 q) { return p.x == q.x && p.y == q.y; };
        if (same(a.a, b.a) || same(a.a, b.b) || same(a.b, b.a) || same(a.b, b.b)) continue;
        const double gx = std::max({0.0, std::min(a.a.x, a.b.x) - std::max(b.a.x, b.b.x),
                                    std::min(b.a.x, b.b.x) - std::max(a.a.x, a.b.x)});
        const double gy = std::max({0.0, std::min(a.a.y, a.b.y) - std::max(b.a.y, b.b.y),
                                    std::min(b.a.y, b.b.y) - std::max(a.a.y, a.b.y)});
        if (gx * gx + gy * gy > hi * hi) continue;
        const double d = segment_distance(a.a, a.b, b.a, b.b);
        if (d < lo || d > hi) continue;
        // The closest pair of points: an end of one and its closest point on the other.
        Vec2 p = a.a, q = closest_on(a.a, b);
        for (auto [x, e] : {std::pair{a.b, &b}, std::pair{b.a, &a}, std::pair{b.b, &a}}) {
          const Vec2 y = closest_on(x, *e);
          if (std::hypot(x.x - y.x, x.y - y.y) < std::hypot(p.x - q.x, p.y - q.y)) {
            p = x;
            q = y;
          }
        }
        const Vec2 mid{(p.x + q.x) / 2, (p.y + q.y) / 2};
        int col, row;
        if (!m.terrain().to_pixel(mid, &col, &row) || m.free(col, row)) continue;
        if (std::hypot(mid.x - s.x, mid.y - s.y) + std::hypot(mid.x - g.x, mid.y - g.y) >= bound)
          continue;
        const std::uint64_t key = (std::uint64_t(std::min(*i, *j)) << 32) | std::max(*i, *j);
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
        seen.push_back(key);
        if (!segment_free(m, mid, mid)) continue;
        ends.insert(ends.end(), {a.a, a.b, b.a, b.b});
      }
  }
  return ends;
}

/// A* from the start to the goal over the free pixel centres (8 grid steps, diagonals only
/// between free side pixels, as the searches step) and the corner points (joined to each other
/// and to free centres within kLinkRadius pixels by segments that pass segment_free()), with
/// 3D straight costs. The points of the path, start to goal; empty when there is none (or none
/// whose grid route costs less than `bound`).
std::vector<Vec2> search(const CostMap& m, const std::vector<Vec2>& corners,
                         const CancelToken* cancel, std::size_t* expanded, bool* cancelled,
                         double bound = kInf) {
  const Terrain& t = m.terrain();
  const int cols = m.cols(), rows = m.rows(), n = cols * rows;
  const int k = static_cast<int>(corners.size());
  auto point = [&](int v) -> Vec3 {
    if (v < n) return m.point(v);
    const Vec2 p = corners[v - n];
    return {p.x, p.y, t.height_at(p)};
  };
  auto dist = [](Vec3 a, Vec3 b) {
    return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                     (a.z - b.z) * (a.z - b.z));
  };
  auto xy = [&](int v) {
    const Vec3 p = point(v);
    return Vec2{p.x, p.y};
  };
  // Free centres within kLinkRadius of each corner point, and the corner points near each.
  std::unordered_map<int, std::vector<int>> near_corner;
  std::vector<std::vector<int>> near_pixel(k);
  for (int j = 0; j < k; ++j) {
    int c0, r0;
    if (!t.to_pixel(corners[j], &c0, &r0)) continue;
    for (int dr = -kLinkRadius; dr <= kLinkRadius; ++dr)
      for (int dc = -kLinkRadius; dc <= kLinkRadius; ++dc) {
        const int c = c0 + dc, r = r0 + dr;
        if (dc * dc + dr * dr > kLinkRadius * kLinkRadius || !m.free(c, r)) continue;
        near_pixel[j].push_back(r * cols + c);
        near_corner[r * cols + c].push_back(n + j);
      }
  }
  std::vector<double> g(n + k, kInf);
  std::vector<int> parent(n + k, -1);
  std::vector<std::uint8_t> closed(n + k, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const Vec3 goal = point(m.goal());
  g[m.start()] = 0;
  open.push({dist(point(m.start()), goal), m.start()});
  auto relax = [&](int u, int v, double cost) {
    if (g[u] + cost >= g[v]) return;
    g[v] = g[u] + cost;
    parent[v] = u;
    open.push({g[v] + dist(point(v), goal), v});
  };
  // A link to or from a corner point: tested only when it would improve the target.
  auto link = [&](int u, int v) {
    if (closed[v]) return;
    const double d = dist(point(u), point(v));
    if (g[u] + d < g[v] && segment_free(m, xy(u), xy(v))) relax(u, v, d);
  };
  while (!open.empty()) {
    const int u = open.top().second;
    if (open.top().first >= bound) break;  // every path from here is longer than the bound
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (cancel && (++*expanded & 1023) == 0 && cancel->cancelled()) {
      *cancelled = true;
      return {};
    }
    if (u == m.goal()) break;
    if (u < n) {
      const int c = u % cols, r = u / cols;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          if ((dr == 0 && dc == 0) || !m.free(c + dc, r + dr)) continue;
          if (dr != 0 && dc != 0 && !(m.free(c + dc, r) && m.free(c, r + dr))) continue;
          const int v = (r + dr) * cols + c + dc;
          if (!closed[v] && step_clear(m, u, v)) relax(u, v, euclid3(m, u, v));
        }
      const auto it = near_corner.find(u);
      if (it != near_corner.end())
        for (int v : it->second) link(u, v);
    } else {
      for (int j = 0; j < k; ++j)
        if (n + j != u) link(u, n + j);
      for (int v : near_pixel[u - n]) link(u, v);
    }
  }
  if (!closed[m.goal()]) return {};
  std::vector<Vec2> path;
  for (int v = m.goal(); v >= 0; v = parent[v]) path.push_back(xy(v));
  std::reverse(path.begin(), path.end());
  return path;
}

/// String pulling: greedily from each vertex to the last of a run of later ones that free
/// segments reach, then over those vertices from each to the farthest one a free segment
/// reaches.
std::vector<Vec2> pull_taut(const CostMap& m, const std::vector<Vec2>& path) {
  std::vector<Vec2> run{path.front()};
  for (std::size_t i = 0; i + 1 < path.size();) {
    std::size_t j = i + 1;
    while (j + 1 < path.size() && segment_free(m, path[i], path[j + 1])) ++j;
    run.push_back(path[j]);
    i = j;
  }
  std::vector<Vec2> out{run.front()};
  for (std::size_t i = 0; i + 1 < run.size();) {
    std::size_t j = run.size() - 1;
    while (j > i + 1 && !segment_free(m, run[i], run[j])) --j;
    out.push_back(run[j]);
    i = j;
  }
  return out;
}

}  // namespace

PathSearch find_path_through_gaps(const CostMap& m, const CancelToken* cancel) {
  PathSearch r;
  if (!m.exact() || !m.problem().empty()) return r;
  std::vector<std::uint8_t> open = possible_pixels(m);
  // Most circuits without a path are cut by blocked pixels (ink, zones, walls): a flood fill
  // says so before any search.
  if (!four_connected(open.data(), m.cols(), m.rows(), m.start(), m.goal())) return r;
  std::vector<int> gap;
  for (int attempt = 0; attempt < kMaxGaps && gap_route(m, open, &gap); ++attempt) {
    bool cancelled = false;
    const std::vector<Vec2> path =
        search(m, corner_points(m, gap), cancel, &r.expanded, &cancelled);
    if (cancelled) {
      r.status = PathSearch::Status::Cancelled;
      return r;
    }
    if (!path.empty()) {
      r.points = pull_taut(m, path);
      for (std::size_t i = 1; i < r.points.size(); ++i) {
        double len = 0;
        segment_free(m, r.points[i - 1], r.points[i], &len);
        r.cost += len;
      }
      r.status = PathSearch::Status::Found;
      return r;
    }
    // This gap does not let the ink through: close it (the pixels that are not free within two
    // pixels of it) and look for another.
    const int cols = m.cols(), rows = m.rows();
    for (int p : gap)
      for (int dr = -2; dr <= 2; ++dr)
        for (int dc = -2; dc <= 2; ++dc) {
          const int c = p % cols + dc, row = p / cols + dr;
          if (c >= 0 && row >= 0 && c < cols && row < rows && !m.free(c, row))
            open[row * cols + c] = 0;
        }
  }
  return r;
}

namespace {

/// A* over `nodes` (node 0 the start, node 1 the goal) joined by every straight segment that
/// passes segment_free(), tested when it would improve its end, with 3D straight costs. The
/// path's points, start to goal; empty when there is none.
std::vector<Vec2> graph_search(const CostMap& m, const std::vector<Vec2>& nodes) {
  const Terrain& t = m.terrain();
  const int n = static_cast<int>(nodes.size());
  std::vector<Vec3> p3(n);
  for (int i = 0; i < n; ++i) p3[i] = {nodes[i].x, nodes[i].y, t.height_at(nodes[i])};
  auto dist = [&](int a, int b) {
    const double dx = p3[a].x - p3[b].x, dy = p3[a].y - p3[b].y, dz = p3[a].z - p3[b].z;
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  };
  std::vector<double> g(n, kInf);
  std::vector<int> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  g[0] = 0;
  open.push({dist(0, 1), 0});
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (u == 1) break;
    for (int v = 1; v < n; ++v) {
      if (closed[v]) continue;
      const double d = g[u] + dist(u, v);
      if (d >= g[v] || !segment_free(m, nodes[u], nodes[v])) continue;
      g[v] = d;
      parent[v] = u;
      open.push({d + dist(v, 1), v});
    }
  }
  if (!closed[1]) return {};
  std::vector<Vec2> path;
  for (int v = 1; v >= 0; v = parent[v]) path.push_back(nodes[v]);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace

PathSearch shortcut_through_gaps(const CostMap& m, PathSearch found) {
  if (!m.exact() || found.status != PathSearch::Status::Found || !found.points.empty() ||
      found.vertices.size() < 3)
    return found;
  const std::vector<Vec2> ends = narrow_gap_ends(m, found.cost);
  if (ends.empty()) return found;
  // A visibility graph: the contacts, the found path's bends and the points round the gaps'
  // corners.
  const Terrain& t = m.terrain();
  auto centre = [&](int i) { return t.center(i % m.cols(), i / m.cols()); };
  std::vector<Vec2> nodes{centre(found.vertices.front()), centre(found.vertices.back())};
  for (std::size_t k = 1; k + 1 < found.vertices.size(); ++k)
    nodes.push_back(centre(found.vertices[k]));
  for (Vec2 p : points_round(m, ends)) nodes.push_back(p);
  const std::vector<Vec2> path = graph_search(m, nodes);
  if (path.empty()) return found;
  const std::vector<Vec2> taut = pull_taut(m, path);
  double cost = 0;
  for (std::size_t i = 1; i < taut.size(); ++i) {
    double len = 0;
    segment_free(m, taut[i - 1], taut[i], &len);
    cost += len;
  }
  if (!(cost < found.cost)) return found;
  found.vertices.clear();
  found.points = taut;
  found.cost = cost;
  return found;
}

}  // namespace ink
