// The paper's double-layer A* (Sec. III-B, Fig. "3D path planning").
//
// Free pixels are classified by their surface gradient (central differences): level below
// planner.min_slope, slope from min_slope up (steeper than max_slope never reaches here: those
// pixels are walls in the CostMap). Level regions and slope regions are the 8-connected
// components of each class. A groove is where a level region meets a slope region (the foot
// and the top of a ramp's slope); each groove is sampled every planner.groove_spacing.
//
// Layer 1 runs A* over {start, goal, groove samples}: from a node it expands to the grooves of
// the regions it touches, "whether uphill or downhill", or straight to the goal when the goal is
// in the same region. Layer 2 is grid A* (8-connected, 3D step costs, 3D Euclidean heuristic)
// restricted to that region, and gives the layer-1 edge costs.
// The result is the chain of layer-2 paths.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "core/planning/grid_queue.h"
#include "core/planning/path_search.h"
#include "core/planning/surface_path.h"

namespace ink {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A layer-1 edge: its two nodes (smaller first) and the region it runs through.
struct EdgeKey {
  int u, v, reg;
  bool operator==(const EdgeKey& o) const { return u == o.u && v == o.v && reg == o.reg; }
};
struct EdgeKeyHash {
  std::size_t operator()(const EdgeKey& k) const {
    std::size_t h = std::hash<int>()(k.u);
    h = h * 1000003u ^ std::hash<int>()(k.v);
    return h * 1000003u ^ std::hash<int>()(k.reg);
  }
};

struct Node {
  int pixel;
  int regions[2];  ///< region ids (level ids first, slope ids offset by level count); -1 unused
};

class PaperPlanner {
 public:
  PaperPlanner(const CostMap& m, const CancelToken* cancel) : m_(m), cancel_(cancel) {}

  PathSearch run() {
    classify();
    build_nodes();
    return layer1();
  }

 private:
  void classify() {
    const int cols = m_.cols(), rows = m_.rows(), n = cols * rows;
    const double res = m_.resolution(), min_slope = m_.params().min_slope;
    slope_.assign(n, 0);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const int i = r * cols + c;
        if (!m_.free(i)) continue;
        const int cl = std::max(c - 1, 0), cr = std::min(c + 1, cols - 1);
        const int rd = std::max(r - 1, 0), ru = std::min(r + 1, rows - 1);
        const double gx = (m_.height(r * cols + cr) - m_.height(r * cols + cl)) / ((cr - cl) * res);
        const double gy = (m_.height(ru * cols + c) - m_.height(rd * cols + c)) / ((ru - rd) * res);
        slope_[i] = std::hypot(gx, gy) >= min_slope ? 1 : 0;
      }
    // Connected components per class.
    region_.assign(n, -1);
    level_count_ = label_components(0, 0);
    slope_count_ = label_components(1, level_count_);
  }

  int label_components(char cls, int offset) {
    const int cols = m_.cols(), rows = m_.rows(), n = cols * rows;
    int count = 0;
    std::vector<int> stack;
    for (int i = 0; i < n; ++i) {
      if (!m_.free(i) || slope_[i] != cls || region_[i] >= 0) continue;
      const int id = offset + count++;
      region_[i] = id;
      stack.push_back(i);
      while (!stack.empty()) {
        const int s = stack.back();
        stack.pop_back();
        const int sc = s % cols, sr = s / cols;
        for (int k = 0; k < 8; ++k) {
          const int c = sc + kNbrDc[k], r = sr + kNbrDr[k];
          if (c < 0 || r < 0 || c >= cols || r >= rows) continue;
          const int q = r * cols + c;
          if (m_.free(q) && slope_[q] == cls && region_[q] < 0) {
            region_[q] = id;
            stack.push_back(q);
          }
        }
      }
    }
    return count;
  }

  void build_nodes() {
    const int cols = m_.cols(), rows = m_.rows(), n = cols * rows;
    // Groove pixels per (level region, slope region).
    std::map<std::pair<int, int>, std::vector<int>> grooves;
    for (int i = 0; i < n; ++i) {
      if (!m_.free(i) || slope_[i]) continue;
      const int sc = i % cols, sr = i / cols;
      int last = -1;
      for (int k = 0; k < 8; ++k) {
        const int c = sc + kNbrDc[k], r = sr + kNbrDr[k];
        if (c < 0 || r < 0 || c >= cols || r >= rows) continue;
        const int q = r * cols + c;
        if (!m_.free(q) || !slope_[q] || region_[q] == last) continue;
        last = region_[q];
        auto& v = grooves[{region_[i], region_[q]}];
        if (v.empty() || v.back() != i) v.push_back(i);
      }
    }
    groove_of_slope_.assign(static_cast<std::size_t>(slope_count_), {});
    nodes_.push_back({m_.start(), {region_[m_.start()], -1}});
    nodes_.push_back({m_.goal(), {region_[m_.goal()], -1}});
    const double spacing = std::max(1.0, m_.params().groove_spacing / m_.resolution());
    for (auto& [key, pix] : grooves) {
      auto& gs = groove_of_slope_[key.second - level_count_];
      gs.insert(gs.end(), pix.begin(), pix.end());
      // Greedy sampling: a pixel becomes a node unless a chosen one is closer than spacing.
      std::vector<int> chosen;
      for (int p : pix) {
        bool near = false;
        for (int q : chosen)
          near = near || std::hypot(p % cols - q % cols, p / cols - q / cols) < spacing;
        if (!near) chosen.push_back(p);
      }
      for (int p : chosen) nodes_.push_back({p, {key.first, key.second}});
    }
    region_nodes_.assign(static_cast<std::size_t>(level_count_ + slope_count_), {});
    for (std::size_t k = 0; k < nodes_.size(); ++k)
      for (int reg : nodes_[k].regions)
        if (reg >= 0) region_nodes_[reg].push_back(static_cast<int>(k));
    stamp_.assign(n, 0);
  }

  /// Grid A* from pixel a to pixel b inside region `reg` (plus the grooves of a slope region).
  /// Returns the cost and fills `path` (pixels a..b), or kInf.
  double layer2(int a, int b, int reg, std::vector<int>* path) {
    const int cols = m_.cols(), rows = m_.rows(), n = cols * rows;
    ++stamp_id_;
    if (reg >= level_count_)
      for (int p : groove_of_slope_[reg - level_count_]) stamp_[p] = stamp_id_;
    auto allowed = [&](int q) { return region_[q] == reg || stamp_[q] == stamp_id_; };
    if (g2_.size() != static_cast<std::size_t>(n)) {
      g2_.assign(n, kInf);
      parent2_.assign(n, -1);
      seen2_.assign(n, 0);
      closed2_.assign(n, 0);
    }
    ++search_id_;
    auto g_of = [&](int q) { return seen2_[q] == search_id_ ? g2_[q] : kInf; };
    GridQueue open;
    seen2_[a] = search_id_;
    g2_[a] = 0;
    parent2_[a] = -1;
    open.push(euclid3(m_, a, b), a);
    bool found = false;
    while (!open.empty()) {
      const int s = open.pop();
      if (closed2_[s] == search_id_) continue;
      closed2_[s] = search_id_;
      ++expanded_;
      if (s == b) {
        found = true;
        break;
      }
      const int sc = s % cols, sr = s / cols;
      for (int k = 0; k < 8; ++k) {
        const int c = sc + kNbrDc[k], r = sr + kNbrDr[k];
        if (c < 0 || r < 0 || c >= cols || r >= rows) continue;
        const int q = r * cols + c;
        if (!m_.free(q) || !allowed(q) || closed2_[q] == search_id_) continue;
        if (k >= 4 && (!m_.free(sr * cols + c) || !m_.free(r * cols + sc)))
          continue;                           // no corner cutting
        if (!step_clear(m_, s, q)) continue;  // (exact only next to an edge)
        const double d = kNbrLen[k] * m_.resolution(), dz = m_.height(q) - m_.height(s);
        const double cand = g2_[s] + std::sqrt(d * d + dz * dz);
        if (cand < g_of(q)) {
          seen2_[q] = search_id_;
          g2_[q] = cand;
          parent2_[q] = s;
          open.push(cand + euclid3(m_, q, b), q);
        }
      }
    }
    if (!found) return kInf;
    if (path) {
      path->clear();
      for (int v = b; v != -1; v = parent2_[v]) path->push_back(v);
      std::reverse(path->begin(), path->end());
    }
    return g2_[b];
  }

  PathSearch layer1() {
    PathSearch res;
    const int nn = static_cast<int>(nodes_.size());
    std::vector<double> g(nn, kInf);
    std::vector<int> parent(nn, -1), via(nn, -1);
    std::vector<char> closed(nn, 0);
    GridQueue open;
    const int goal_px = m_.goal();
    g[0] = 0;
    open.push(euclid3(m_, nodes_[0].pixel, goal_px), 0);
    while (!open.empty()) {
      const int u = open.pop();
      if (closed[u]) continue;
      closed[u] = 1;
      if (u == 1) break;
      if (cancel_ && cancel_->cancelled()) {
        res.status = PathSearch::Status::Cancelled;
        return res;
      }
      for (int reg : nodes_[u].regions) {
        if (reg < 0) continue;
        for (int v : region_nodes_[reg]) {
          if (v == u || closed[v]) continue;
          const double c = edge(u, v, reg);
          if (g[u] + c < g[v]) {
            g[v] = g[u] + c;
            parent[v] = u;
            via[v] = reg;
            open.push(g[v] + euclid3(m_, nodes_[v].pixel, goal_px), v);
          }
        }
      }
    }
    res.expanded = expanded_;
    if (!closed[1]) {
      res.status = PathSearch::Status::NoPath;
      res.reason = std::string("circuit ") + to_string(m_.circuit()) +
                   ": no path between the electrodes (walls, forbidden zones or the other "
                   "circuit's ink cut them off)";
      return res;
    }
    std::vector<int> chain{1};
    for (int v = 1; v != 0; v = parent[v]) chain.push_back(parent[v]);
    std::reverse(chain.begin(), chain.end());
    std::vector<int> pixels{nodes_[0].pixel}, seg;
    for (std::size_t k = 1; k < chain.size(); ++k) {
      layer2(nodes_[chain[k - 1]].pixel, nodes_[chain[k]].pixel, via[chain[k]], &seg);
      pixels.insert(pixels.end(), seg.begin() + 1, seg.end());
    }
    // Keep only the pixels where the grid path turns.
    const int cols = m_.cols();
    res.vertices.push_back(pixels[0]);
    for (std::size_t k = 1; k + 1 < pixels.size(); ++k) {
      const int d1c = pixels[k] % cols - pixels[k - 1] % cols,
                d1r = pixels[k] / cols - pixels[k - 1] / cols;
      const int d2c = pixels[k + 1] % cols - pixels[k] % cols,
                d2r = pixels[k + 1] / cols - pixels[k] / cols;
      if (d1c != d2c || d1r != d2r || !m_.flat(pixels[k])) res.vertices.push_back(pixels[k]);
    }
    if (pixels.size() > 1) res.vertices.push_back(pixels.back());
    res.cost = g[1];
    res.status = PathSearch::Status::Found;
    return res;
  }

  double edge(int u, int v, int reg) {
    const EdgeKey key{std::min(u, v), std::max(u, v), reg};
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    const double c = layer2(nodes_[u].pixel, nodes_[v].pixel, reg, nullptr);
    cache_[key] = c;
    return c;
  }

  const CostMap& m_;
  const CancelToken* cancel_;
  std::vector<char> slope_;
  std::vector<int> region_;
  int level_count_ = 0, slope_count_ = 0;
  std::vector<Node> nodes_;
  std::vector<std::vector<int>> region_nodes_;
  std::vector<std::vector<int>> groove_of_slope_;
  std::vector<unsigned> stamp_;
  unsigned stamp_id_ = 0;
  std::vector<double> g2_;
  std::vector<int> parent2_;
  std::vector<unsigned> seen2_, closed2_;
  unsigned search_id_ = 0;
  std::unordered_map<EdgeKey, double, EdgeKeyHash> cache_;
  std::size_t expanded_ = 0;
};

}  // namespace

PathSearch find_path_paper(const CostMap& m, const CancelToken* cancel) {
  return PaperPlanner(m, cancel).run();
}

}  // namespace ink
