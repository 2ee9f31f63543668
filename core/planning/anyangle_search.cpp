// Any-angle planner on the surface.
//  1. A free straight segment within 0.05 % of the straight 3D distance is the answer.
//  2. Otherwise a grid A* over 16 moves (8 neighbours + knight moves, 3D step costs, 0.1 mm
//     bucket queue) finds the route, guided by a coarse distance field to the goal (GoalField)
//     so that a goal behind a long obstacle does not send it into every pocket in front of it.
//  3. The route is pulled taut: greedy string pulling over straight free segments, vertex
//     relaxation (each bend moves to the neighbouring pixel that shortens the path, or is
//     dropped), and pulling again over the pixels under the result, from both ends.
//  4. The 16-move lattice overrates some directions by up to 2.7 %, which can pick the wrong
//     side of an obstacle: when the path bends, a visibility graph over the convex corners of the
//     blocked pixels (3D segment lengths) settles each side by true length, its path is pulled
//     taut too, and the shorter wins. With more corners than the graph takes, a second search
//     with the first path walled off looks for the other side instead (it finds only routes that
//     do not cross the first path).
// Segment costs are 3D surface lengths, so a straight run over a ramp costs what the ink will
// really cover. Search buffers are kept per thread between calls.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <unordered_map>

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
using SegmentMemo = std::unordered_map<std::uint64_t, double>;

void relax(const CostMap& m, std::vector<int>& v, SegmentMemo& memo) {
  const int cols = m.cols(), rows = m.rows();
  // Passes (and later rounds) re-test the same segments: remember them.
  auto cached = [&](int a, int b) {
    const std::uint64_t key = static_cast<std::uint64_t>(std::min(a, b)) << 32 |
                              static_cast<std::uint32_t>(std::max(a, b));
    auto it = memo.find(key);
    if (it != memo.end()) return it->second;
    const double len = seg(m, a, b);
    memo.emplace(key, len);
    return len;
  };
  for (int pass = 0; pass < 200; ++pass) {
    bool improved = false;
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      const double cur = cached(v[i - 1], v[i]) + cached(v[i], v[i + 1]);
      const double skip = cached(v[i - 1], v[i + 1]);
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
        // The straight 3D distance never exceeds a surface length: most moves lengthen the
        // path, and this rejects them without walking their segments.
        if (euclid3(m, v[i - 1], q) + euclid3(m, q, v[i + 1]) >= best - 1e-12) continue;
        const double a = cached(v[i - 1], q);
        if (a >= best) continue;
        const double len = a + cached(q, v[i + 1]);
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

/// Exact length of the shortest path over the 16-move lattice on open flat ground across
/// dx x dy cells (dx, dy >= 0), in cells: admissible and consistent for the 16-move 3D costs.
inline double lattice16(int dx, int dy) {
  if (dx < dy) std::swap(dx, dy);
  if (2 * dy <= dx) return dy * 2.23606797749979 + (dx - 2 * dy);
  return (dx - dy) * 2.23606797749979 + (2 * dy - dx) * 1.4142135623730951;
}

/// The 16 moves as index offsets on a grid of `stride` columns: the end, the two cells passed
/// between (the start itself for axial moves) and the planar length for cells of `size` m.
struct MoveTable {
  int delta[16], via0[16], via1[16];
  float len[16];
  MoveTable(int stride, double size) {
    const Move16* mv = moves16();
    for (int k = 0; k < 16; ++k) {
      delta[k] = mv[k].dr * stride + mv[k].dc;
      via0[k] = mv[k].nvia ? mv[k].via[0][1] * stride + mv[k].via[0][0] : 0;
      via1[k] = mv[k].nvia ? mv[k].via[1][1] * stride + mv[k].via[1][0] : 0;
      len[k] = static_cast<float>(mv[k].len * size);
    }
  }
};

/// One grid route: 16-move A* from start to goal over free pixels not in `veto` (may be
/// empty). Returns the pixel chain (empty when none) and its cumulative costs.
struct Route {
  std::vector<int> chain;
  std::vector<double> g;
  bool cancelled = false;
};

/// Largest relative excess of the 16-move lattice length over the straight distance, over all
/// directions (the worst lies between moves (1, 0) and (2, 1)); about 2.7 %.
double lattice16_excess() {
  static const double e = [] {
    double worst = 0;
    for (int s = 0; s <= 1000; ++s) {  // directions a (1, 0) + b (2, 1), a + b = 1
      const double b = s / 1000.0, a = 1 - b;
      worst = std::max(worst, (a + b * std::sqrt(5.0)) / std::hypot(a + 2 * b, b) - 1);
    }
    for (int s = 0; s <= 1000; ++s) {  // between (2, 1) and (1, 1)
      const double b = s / 1000.0, a = 1 - b;
      worst = std::max(
          worst, (a * std::sqrt(5.0) + b * std::sqrt(2.0)) / std::hypot(2 * a + b, a + b) - 1);
    }
    return worst;
  }();
  return e;
}

/// The free mask and heights of a CostMap, optionally coarsened by `factor` (a coarse cell is
/// free when all its pixels are free and not vetoed), with a 2-cell border of blocked cells so
/// the 16 moves need no bounds checks.
struct PaddedGrid {
  int cols = 0, rows = 0, stride = 0, factor = 1, fine_cols = 0;
  double res = 0;
  int start = 0, goal = 0;  ///< padded indices
  int fine_start = 0, fine_goal = 0;
  std::vector<std::uint8_t>& ok;  ///< free cells (storage of the caller, reused between calls)
  std::vector<float>& h;          ///< mean height of each free cell
  /// Cells where a move needs the exact clearance test (step_clear() on the fine pixels): a
  /// tight() pixel, or for coarse cells any near() pixel (their moves are longer).
  std::vector<std::uint8_t> check;

  PaddedGrid(const CostMap& m, int f, const std::vector<char>* veto,
             std::vector<std::uint8_t>& ok_store, std::vector<float>& h_store)
      : cols((m.cols() + f - 1) / f),
        rows((m.rows() + f - 1) / f),
        stride((m.cols() + f - 1) / f + 4),
        factor(f),
        fine_cols(m.cols()),
        res(m.resolution() * f),
        fine_start(m.start()),
        fine_goal(m.goal()),
        ok(ok_store),
        h(h_store) {
    ok.assign(static_cast<std::size_t>(stride) * (rows + 4), 0);
    h.assign(ok.size(), 0.0f);
    const std::vector<float>& H = m.terrain().height;
    if (f == 1 && !veto) {  // the common case: a padded copy of the map
      const std::uint8_t* fm = m.free_mask().data();
      for (int r = 0; r < rows; ++r) {
        std::uint8_t* okrow = &ok[pad(0, r)];
        float* hrow = &h[pad(0, r)];
        const std::uint8_t* frow = fm + static_cast<std::ptrdiff_t>(r) * fine_cols;
        const float* Hrow = H.data() + static_cast<std::ptrdiff_t>(r) * fine_cols;
        std::memcpy(okrow, frow, static_cast<std::size_t>(cols));
        const int n = cols;
        for (int c = 0; c < n; ++c) {
          const float z = Hrow[c];  // (loaded unconditionally, so the select vectorizes)
          hrow[c] = frow[c] ? z : 0.0f;
        }
      }
    } else {
      fill_cells(m, veto, H);
    }
    start = pad(fine_start % fine_cols / f, fine_start / fine_cols / f);
    goal = pad(fine_goal % fine_cols / f, fine_goal / fine_cols / f);
    ok[start] = ok[goal] = 1;
    check.assign(ok.size(), 0);
    for (int r = 0; r < m.rows(); ++r)
      for (int c = 0; c < fine_cols; ++c) {
        const int i = r * fine_cols + c;
        if (f == 1 ? m.tight(i) : m.near(i)) check[pad(c / f, r / f)] = 1;
      }
  }
  /// Cells of `factor` x `factor` pixels: free when all are free and not vetoed, at their mean
  /// height.
  void fill_cells(const CostMap& m, const std::vector<char>* veto, const std::vector<float>& H) {
    const int f = factor, fine_rows = m.rows();
    for (int r = 0; r < rows; ++r) {
      std::uint8_t* okrow = &ok[pad(0, r)];
      float* hrow = &h[pad(0, r)];
      for (int c = 0; c < cols; ++c) {
        // A cell past an odd edge (partial) stays blocked; the contacts are opened below.
        bool all = (r + 1) * f <= fine_rows && (c + 1) * f <= fine_cols;
        float sum = 0;
        for (int dr = 0; dr < f && all; ++dr) {
          const int base = (r * f + dr) * fine_cols + c * f;
          for (int dc = 0; dc < f; ++dc) {
            all = all && m.free(base + dc) && (!veto || !(*veto)[base + dc]);
            sum += H[base + dc];
          }
        }
        okrow[c] = all ? 1 : 0;
        hrow[c] = all ? sum / static_cast<float>(f * f) : 0.0f;
      }
    }
  }
  int pad(int c, int r) const { return (r + 2) * stride + c + 2; }
  /// The fine pixel standing for a padded cell (the contacts map to themselves).
  int fine(int p) const {
    if (p == start) return fine_start;
    if (p == goal) return fine_goal;
    return (p / stride - 2) * factor * fine_cols + (p % stride - 2) * factor;
  }
};

/// Buffers of the searches, kept per thread between calls. Planning a scene touches a few MB;
/// freed after every plan, malloc hands those pages back to the kernel and the next plan faults
/// them in again, which cost more than the search itself on the benchmark machine (a VM).
struct Scratch {
  std::vector<std::uint8_t> ok, state, reachable;
  std::vector<float> h, g;
  std::vector<int> parent;
  std::vector<char> veto;
  BucketQueue open;
};
Scratch& scratch() {
  static thread_local Scratch s;
  return s;
}

/// Distances to the goal on a coarse grid, by a 16-move Dijkstra from the goal's cell over cells
/// of kCell x kCell pixels: the first search's heuristic. It knows the way round obstacles, so
/// that search stays in a corridor along the route instead of filling the basin in front of a
/// long obstacle. It is optimistic where it matters: a cell is open when any of its pixels is
/// free, a diagonal may cut a corner and a knight move needs only one of its two side cells, so
/// a gap the fine search can pass is never closed. It can overrate a pixel's distance by up to
/// the coarse lattice's direction error over the fine one, less `slack` (a cell diagonal for
/// the pixel's and the goal's offsets from their cell centres).
class GoalField {
 public:
  static constexpr int kShift = 2, kCell = 1 << kShift;

  explicit GoalField(const CostMap& m) {
    const int fc = m.cols(), fr = m.rows();
    cols_ = (fc + kCell - 1) >> kShift;
    rows_ = (fr + kCell - 1) >> kShift;
    stride_ = cols_ + 4;
    const int n = stride_ * (rows_ + 4);
    std::vector<std::uint8_t> open(n, 0);
    const std::uint8_t* fm = m.free_mask().data();
    for (int r = 0; r < fr; ++r) {
      std::uint8_t* row = &open[((r >> kShift) + 2) * stride_ + 2];
      const std::uint8_t* src = fm + static_cast<std::ptrdiff_t>(r) * fc;
      const int whole = fc >> kShift;
      for (int c = 0; c < whole; ++c)
        row[c] |= src[4 * c] | src[4 * c + 1] | src[4 * c + 2] | src[4 * c + 3];
      for (int c = whole * kCell; c < fc; ++c) row[c >> kShift] |= src[c];
    }
    const double cell = m.resolution() * kCell;
    slack_ = static_cast<float>(cell * std::sqrt(2.0));
    d_.assign(n, std::numeric_limits<float>::infinity());
    const MoveTable mt(stride_, cell);
    const int *delta = mt.delta, *via0 = mt.via0, *via1 = mt.via1;
    const float* len = mt.len;
    std::vector<std::uint8_t> done(n, 0);
    BucketQueue q(0, 1e-4);
    const int g = index(m.goal() % fc, m.goal() / fc);
    d_[g] = 0;
    q.push(0, g);
    while (!q.empty()) {
      const int s = q.pop();
      if (done[s]) continue;
      done[s] = 1;
      for (int k = 0; k < 16; ++k) {
        const int t = s + delta[k];
        if (!open[t] || done[t] || (k >= 8 && !open[s + via0[k]] && !open[s + via1[k]])) continue;
        const float cand = d_[s] + len[k];
        if (cand < d_[t]) {
          d_[t] = cand;
          q.push(cand, t);
        }
      }
    }
  }
  /// Estimated distance (m) from fine pixel (c, r) to the goal; infinite where the goal cannot
  /// be reached.
  float h(int c, int r) const { return std::max(0.0f, d_[index(c, r)] - slack_); }

 private:
  int index(int c, int r) const { return ((r >> kShift) + 2) * stride_ + (c >> kShift) + 2; }
  int cols_ = 0, rows_ = 0, stride_ = 0;
  float slack_ = 0;
  std::vector<float> d_;
};

/// `f_limit`: nodes whose lattice f exceeds it are not queued (the route is not wanted then).
/// `field` (may be null) guides the search; without it the heuristic is the exact 16-move
/// lattice distance on open ground, admissible and consistent, and the route lattice-optimal.
Route route16(const PaddedGrid& pg, const CostMap& m, const GoalField* field, double f_limit,
              const CancelToken* cancel, std::size_t* expanded) {
  Route out;
  const int stride = pg.stride, n = static_cast<int>(pg.ok.size());
  const int start = pg.start, goal = pg.goal;
  const int gc = goal % stride, gr = goal / stride;
  const Move16* mv = moves16();
  const double px = pg.res;
  const MoveTable mt(stride, px);
  const int *delta = mt.delta, *via0 = mt.via0, *via1 = mt.via1;
  const float* len = mt.len;
  float len2[16];
  for (int k = 0; k < 16; ++k) len2[k] = len[k] * len[k];
  auto h16 = [&](int c, int r) {
    const double l = lattice16(c > gc ? c - gc : gc - c, r > gr ? r - gr : gr - r);
    if (!field) return l * px;
    return std::max(l * px,
                    static_cast<double>(field->h((c - 2) * pg.factor, (r - 2) * pg.factor)));
  };
  Scratch& sc0 = scratch();
  std::vector<float>& g = sc0.g;
  std::vector<int>& parent = sc0.parent;
  // Node states. Bit 0: may still be reached (free, not expanded); bit 1: g and parent set.
  // g and parent are only read once set, so they need no clearing between searches.
  enum : std::uint8_t { kBlocked = 0, kFree = 1, kOpen = 3, kClosed = 2 };
  std::vector<std::uint8_t>& state = sc0.state;
  state = pg.ok;
  g.resize(n);
  parent.resize(n);
  const std::uint8_t* ok = pg.ok.data();
  const std::uint8_t* chk = pg.check.data();
  std::uint8_t* st = state.data();
  const double h0 = h16(start % stride, start / stride);
  if (!std::isfinite(h0)) return out;  // the field sees no way from the start
  BucketQueue& open = sc0.open;
  open.reset(h0, 1e-4);
  g[start] = 0;
  parent[start] = -1;
  st[start] = kOpen;
  open.push(h0, start);
  while (!open.empty()) {
    const int s = open.pop();
    if (st[s] == kClosed) continue;
    st[s] = kClosed;
    ++*expanded;
    if (s == goal) break;
    if (cancel && (*expanded & 1023) == 0 && cancel->cancelled()) {
      out.cancelled = true;
      return out;
    }
    const int sc = s % stride, sr = s / stride;
    const float hs = pg.h[s], gs = g[s];
    for (int k = 0; k < 16; ++k) {
      const int q = s + delta[k];
      const std::uint8_t sq = st[q];
      // A move's end must be free and not expanded, its via cells only free.
      if (!(sq & 1) || !ok[s + via0[k]] || !ok[s + via1[k]]) continue;
      if ((chk[s] | chk[q] | chk[s + via0[k]] | chk[s + via1[k]]) &&
          !(pg.factor == 1 ? step_clear(m, pg.fine(s), pg.fine(q))
                           : segment_clear(m, pg.fine(s), pg.fine(q))))
        continue;
      const float dz = pg.h[q] - hs;
      const float cand = gs + (dz == 0 ? len[k] : std::sqrt(len2[k] + dz * dz));
      if (!(sq & 2) || cand < g[q]) {
        const double f = cand + h16(sc + mv[k].dc, sr + mv[k].dr);
        if (f > f_limit || f == kInf) continue;  // (infinite: the field sees no way on)
        g[q] = cand;
        parent[q] = s;
        st[q] = kOpen;
        open.push(f, q);
      }
    }
  }
  if (st[goal] != kClosed) return out;
  for (int v = goal; v != -1; v = parent[v]) out.chain.push_back(pg.fine(v));
  std::reverse(out.chain.begin(), out.chain.end());
  // Cumulative surface costs along the chain, on the fine map (the floats above only order the
  // search). A coarse chain whose hop leaves the free pixels is dropped.
  out.g.assign(out.chain.size(), 0.0);
  for (std::size_t k = 1; k < out.chain.size(); ++k) {
    const double d = seg(m, out.chain[k - 1], out.chain[k]);
    if (d == kInf) {
      out.chain.clear();
      out.g.clear();
      return out;
    }
    out.g[k] = out.g[k - 1] + d;
  }
  return out;
}

/// Surface length of a polyline of pixels.
double path_length(const CostMap& m, const std::vector<int>& v) {
  double len = 0;
  for (std::size_t k = 1; k < v.size(); ++k) len += seg(m, v[k - 1], v[k]);
  return len;
}

/// The pixels under a polyline of free segments (their supercover), with cumulative surface
/// costs. A segment whose pixels are not all free with clear steps between them (beside an
/// edge the steps can come closer to it than the segment does) adds only its end.
Route densify(const CostMap& m, const std::vector<int>& v) {
  Route out;
  out.chain.push_back(v.front());
  out.g.push_back(0.0);
  thread_local std::vector<int> under;
  thread_local std::vector<double> cost;
  for (std::size_t k = 1; k < v.size(); ++k) {
    under.clear();
    segment_pixels(m, v[k - 1], v[k], &under);
    cost.clear();
    int prev = v[k - 1];
    for (int p : under) {
      const double d = m.free(p) ? seg(m, prev, p) : kInf;
      if (d == kInf) break;
      cost.push_back(d);
      prev = p;
    }
    if (cost.size() == under.size()) {
      for (std::size_t i = 0; i < under.size(); ++i) {
        out.chain.push_back(under[i]);
        out.g.push_back(out.g.back() + cost[i]);
      }
    } else {
      out.chain.push_back(v[k]);
      out.g.push_back(out.g.back() + seg(m, v[k - 1], v[k]));
    }
  }
  return out;
}

/// Pulls a route taut and returns its vertices and surface length. Relaxation moves one bend a
/// pixel at a time, so a bend that only two coordinated moves would remove can survive it;
/// pulling the result again over the pixels under it lets such bends go.
std::vector<int> taut(const CostMap& m, const Route& r, double* length) {
  std::vector<int> v = string_pull(m, r.chain, r.g);
  SegmentMemo memo;
  relax(m, v, memo);
  *length = path_length(m, v);
  for (int round = 0; round < 4 && v.size() > 2; ++round) {
    Route dense = densify(m, v);
    if (dense.g.back() == kInf) break;
    // Greedy pulling from the start keeps a bend that pulling from the goal removes (and the
    // other way round), so pull both ways and keep the shorter.
    std::vector<int> w = string_pull(m, dense.chain, dense.g);
    relax(m, w, memo);
    double len = path_length(m, w);
    std::reverse(dense.chain.begin(), dense.chain.end());
    const double total = dense.g.back();
    std::reverse(dense.g.begin(), dense.g.end());
    for (double& x : dense.g) x = total - x;
    std::vector<int> back = string_pull(m, dense.chain, dense.g);
    std::reverse(back.begin(), back.end());
    relax(m, back, memo);
    const double len_back = path_length(m, back);
    if (len_back < len) {
      w = std::move(back);
      len = len_back;
    }
    if (!(len < *length - 1e-9)) break;
    v = std::move(w);
    *length = len;
  }
  return v;
}

/// Most corner pixels the visibility graph takes (beyond it the walled-off second search runs).
constexpr std::size_t kMaxGraphCorners = 400;

/// The shortest path over a visibility graph whose nodes are the contacts, the bends of a known
/// path and the convex corners of the blocked pixels (a free pixel with a blocked diagonal
/// neighbour whose two side pixels are free: where taut paths bend round obstacles), with edges
/// the free straight segments at their 3D surface length. Only corners that can lie on a path
/// shorter than `bound` are taken (3D distance from the start plus to the goal below it). The
/// graph holds every route round every obstacle, so the shortest path over it picks the side of
/// each obstacle by true length, not by the lattice's. Returns false when there are more than
/// kMaxGraphCorners such corners; `out` is empty when no path was found (or `cancel` fired).
bool corner_graph_path(const CostMap& m, const std::vector<int>& known, double bound,
                       const CancelToken* cancel, std::vector<int>* out, double* length) {
  const int cols = m.cols(), rows = m.rows();
  const int start = m.start(), goal = m.goal();
  const std::uint8_t* fr = m.free_mask().data();
  auto is_free = [&](int c, int r) {
    return c >= 0 && r >= 0 && c < cols && r < rows && fr[r * cols + c] != 0;
  };
  std::vector<int> nodes{start};
  for (std::size_t k = 1; k + 1 < known.size(); ++k) nodes.push_back(known[k]);
  const std::size_t fixed = nodes.size();
  for (int r = 0; r < rows; ++r) {
    const std::uint8_t* row = fr + static_cast<std::ptrdiff_t>(r) * cols;
    const std::uint8_t* up = r + 1 < rows ? row + cols : nullptr;
    const std::uint8_t* dn = r > 0 ? row - cols : nullptr;
    for (int c = 0; c < cols; ++c) {
      // Skip runs where this row and both neighbours are free (no blocked diagonal) or this row
      // is blocked, 8 pixels at a time.
      if ((c & 7) == 0 && c + 9 <= cols && c > 0 && up && dn) {
        std::uint64_t a, b, d;
        std::memcpy(&a, row + c, 8);
        if (a == 0) {
          c += 7;
          continue;
        }
        std::memcpy(&b, up + c - 1, 8);
        std::uint64_t b2, d2;
        std::memcpy(&b2, up + c + 1, 8);
        std::memcpy(&d, dn + c - 1, 8);
        std::memcpy(&d2, dn + c + 1, 8);
        const std::uint64_t ones = 0x0101010101010101ull;
        if (b == ones && b2 == ones && d == ones && d2 == ones) {
          c += 7;
          continue;
        }
      }
      if (!row[c]) continue;
      bool corner = false;
      for (int sy = -1; sy <= 1 && !corner; sy += 2)
        for (int sx = -1; sx <= 1 && !corner; sx += 2)
          corner = !is_free(c + sx, r + sy) && is_free(c + sx, r) && is_free(c, r + sy);
      if (!corner) continue;
      const int p = r * cols + c;
      if (euclid3(m, start, p) + euclid3(m, p, goal) >= bound) continue;
      if (nodes.size() - fixed >= kMaxGraphCorners) return false;
      nodes.push_back(p);
    }
  }
  nodes.push_back(goal);
  // A* from the start over the graph, edges tested when first needed; the heuristic (3D distance
  // to the goal) is consistent, so each node is final when popped.
  const int n = static_cast<int>(nodes.size()), gi = n - 1;
  std::vector<double> g(n, kInf), h(n);
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  for (int i = 0; i < n; ++i) h[i] = euclid3(m, nodes[i], goal);
  GridQueue open;
  g[0] = 0;
  open.push(h[0], 0);
  out->clear();
  for (int pops = 1; !open.empty(); ++pops) {
    const int u = open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (u == gi) break;
    if (cancel && (pops & 63) == 0 && cancel->cancelled()) return true;  // (no path)
    for (int v = 1; v < n; ++v) {
      if (closed[v]) continue;
      const double lb = g[u] + euclid3(m, nodes[u], nodes[v]);
      if (lb + h[v] >= std::min(bound, g[gi]) || lb >= g[v]) continue;
      double len = 0;
      if (!segment_free(m, nodes[u], nodes[v], &len)) continue;
      if (g[u] + len < g[v]) {
        g[v] = g[u] + len;
        parent[v] = u;
        open.push(g[v] + h[v], v);
      }
    }
  }
  if (!closed[gi]) return true;
  for (int v = gi; v != -1; v = parent[v]) out->push_back(nodes[v]);
  std::reverse(out->begin(), out->end());
  *length = g[gi];
  return true;
}

}  // namespace

PathSearch find_path_anyangle(const CostMap& m, const CancelToken* cancel) {
  PathSearch res;
  auto cancelled = [&] {
    if (!cancel || !cancel->cancelled()) return false;
    res.status = PathSearch::Status::Cancelled;
    res.vertices.clear();
    return true;
  };
  if (cancelled()) return res;
  // A free straight segment whose surface length is within 0.05 % of the straight 3D distance
  // (which bounds every path from below) is as good as any search result: the usual case once
  // the scene is cleared. (Not exactly equal: the contacts sit on the bars, 0.5 mm up.)
  double direct = 0;
  if (m.start() >= 0 && m.goal() >= 0 && segment_free(m, m.start(), m.goal(), &direct) &&
      direct <= euclid3(m, m.start(), m.goal()) * (1 + 5e-4)) {
    res.status = PathSearch::Status::Found;
    res.vertices = {m.start(), m.goal()};
    res.cost = direct;
    return res;
  }
  Scratch& sc = scratch();
  const GoalField field(m);
  Route first =
      route16(PaddedGrid(m, 1, nullptr, sc.ok, sc.h), m, &field, kInf, cancel, &res.expanded);
  // The field never closes a gap the search can pass, so this is only a safety net.
  if (first.chain.empty() && !first.cancelled)
    first =
        route16(PaddedGrid(m, 1, nullptr, sc.ok, sc.h), m, nullptr, kInf, cancel, &res.expanded);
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
  if (cancelled()) return res;
  res.vertices = taut(m, first, &res.cost);
  if (cancelled()) return res;
  // The 16-move lattice overrates some directions by up to 2.7 %, which can pick the wrong
  // side of an obstacle when both sides are close. When the taut path bends, search once more
  // with that path walled off (except near the contacts) and keep the shorter taut result.
  // The veto is 3 px wide so that it also walls off the 2x coarser grid.
  // The lattice overrates some directions by up to 2.7 %, which can pick the wrong side of an
  // obstacle. When the path bends, the visibility graph over the obstacles' corners settles the
  // sides by true length; its path is pulled taut like the first and the shorter one wins.
  std::vector<int> graph;
  double graph_len = kInf;
  const bool graph_ok =
      res.vertices.size() > 2 &&
      corner_graph_path(m, res.vertices, res.cost + 1e-9, cancel, &graph, &graph_len);
  if (graph_ok && graph.size() >= 2) {
    Route dense = densify(m, graph);
    if (dense.g.back() < kInf) {
      double len2 = 0;
      std::vector<int> v2 = taut(m, dense, &len2);
      if (len2 < res.cost) {
        res.vertices = std::move(v2);
        res.cost = len2;
      }
    }
  }
  if (cancelled()) return res;
  if (res.vertices.size() > 2 && !graph_ok) {
    const int cols = m.cols();
    std::vector<char>& veto = sc.veto;
    veto.assign(static_cast<std::size_t>(cols) * m.rows(), 0);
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
    // When every bend turns the same way, a copy of the path just outside its bends avoids the
    // veto at almost the same cost, and the search would find it instead of the other side.
    // A ray from each bend outwards to the nearest blocked pixel cuts such copies off.
    const std::vector<int>& v = res.vertices;
    int left = 0, right = 0;
    for (std::size_t k = 1; k + 1 < v.size(); ++k) {
      const long cross =
          static_cast<long>(v[k] % cols - v[k - 1] % cols) * (v[k + 1] / cols - v[k] / cols) -
          static_cast<long>(v[k] / cols - v[k - 1] / cols) * (v[k + 1] % cols - v[k] % cols);
      (cross > 0 ? left : right) += cross != 0;
    }
    if (left == 0 || right == 0)
      for (std::size_t k = 1; k + 1 < v.size(); ++k) {
        const double c0 = v[k] % cols, r0 = v[k] / cols;
        double d1c = c0 - v[k - 1] % cols, d1r = r0 - v[k - 1] / cols;
        double d2c = v[k + 1] % cols - c0, d2r = v[k + 1] / cols - r0;
        const double l1 = std::hypot(d1c, d1r), l2 = std::hypot(d2c, d2r);
        const double oc = d1c / l1 - d2c / l2, orr = d1r / l1 - d2r / l2;  // outwards
        const double lo = std::hypot(oc, orr);
        if (!(lo > 0)) continue;
        for (int step = 1;; ++step) {
          const int c = static_cast<int>(std::lround(c0 + oc / lo * 0.5 * step));
          const int r = static_cast<int>(std::lround(r0 + orr / lo * 0.5 * step));
          if (!m.free(c, r)) break;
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
    // A route on the other side is only wanted if its taut length beats ours; its lattice
    // length is then below (1 + excess) times ours, so nothing beyond that bound is searched.
    // Plus two cells of the coarser grid it runs on: its cells stand for their corner pixel and
    // keep up to a pixel more clearance, so a route costs a little more there.
    const double limit = res.cost * (1 + lattice16_excess()) + 4 * m.resolution() + 1e-9;
    // Often no route is left at all (the path bends round the end of a long obstacle, whose
    // other end is walled in): a flood fill on the full map proves it much faster than the
    // search, which would first fill the pocket it starts in.
    std::vector<std::uint8_t>& open = sc.reachable;
    const int n = cols * m.rows();
    open.resize(n);
    const std::uint8_t* fm = m.free_mask().data();
    std::uint8_t* o = open.data();
    const char* vt = veto.data();
    for (int i = 0; i < n; ++i) o[i] = static_cast<std::uint8_t>(fm[i] & (vt[i] ^ 1));
    if (!four_connected(open.data(), cols, m.rows(), m.start(), m.goal())) {
      res.status = PathSearch::Status::Found;
      return res;
    }
    // The check runs on a 2x coarser grid: a quarter of the nodes, and only a hint (the result
    // is pulled taut on the full map and kept only when shorter).
    // It runs without the field: its limit prunes by f, which must not overrate.
    const Route second =
        route16(PaddedGrid(m, 2, &veto, sc.ok, sc.h), m, nullptr, limit, cancel, &res.expanded);
    if (second.cancelled || cancelled()) {
      res.status = PathSearch::Status::Cancelled;
      res.vertices.clear();
      return res;
    }
    if (!second.chain.empty()) {
      double len2 = 0;
      std::vector<int> v2 = taut(m, second, &len2);
      if (cancelled()) return res;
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
