// Exact clearance (docs/planning.md): the cost map decides free pixels and straight segments
// from the real geometry. Checked against analytic gaps and against the exact continuous
// optimum (a visibility graph round the footprints grown by the clearance) on seeded random box
// scenes. INK_EXACT_SCENES=N sets how many random scenes (default 1000).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include "core/planning/circuit_planner.h"
#include "core/planning/cost_map.h"
#include "core/planning/path_search.h"
#include "core/planning/surface_path.h"
#include "core/scene/geometry2d.h"
#include "core/scene/scene_io.h"
#include "core/scene/task_generator.h"
#include "core/terrain/terrain.h"
#include "tests/core/planning/gap_scene.h"
#include "tests/core/planning/large_scenes.h"
#include "tests/core/planning/random_scenes.h"

namespace ink {
namespace {

using Rect = std::array<Vec2, 4>;  // counter-clockwise

constexpr double kPi = 3.14159265358979323846;

double distance_to_rect(Vec2 a, Vec2 b, const Rect& r) {
  const std::vector<Vec2> poly(r.begin(), r.end());
  if (point_in_polygon(poly, a) || point_in_polygon(poly, b)) return 0;
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) d = std::min(d, segment_distance(a, b, r[i], r[(i + 1) % 4]));
  return d;
}

/// Shortest path from s to g that keeps at least `c` from every rectangle and from the edges of
/// a w x h table: A* over the visibility graph of s, g and the vertices of polygons that
/// circumscribe the circles of radius c round the rectangles' corners (`per_quarter` edges per
/// quarter turn: each edge touches the circle, so the graph's paths keep c, and an arc's length
/// is overrated by at most (tan(x) / x - 1) with x = pi / (4 per_quarter), 0.3 % of the arcs
/// for 8). Infinity when there is none.
double exact_shortest(Vec2 s, Vec2 g, const std::vector<Rect>& rects, double c, double w, double h,
                      int per_quarter = 8) {
  const double tol = c * (1 - 1e-9);
  auto inside_table = [&](Vec2 p) {
    return p.x >= c - 1e-12 && p.y >= c - 1e-12 && p.x <= w - c + 1e-12 && p.y <= h - c + 1e-12;
  };
  auto clear = [&](Vec2 a, Vec2 b) {
    for (const Rect& r : rects)
      if (distance_to_rect(a, b, r) < tol) return false;
    return true;
  };
  std::vector<Vec2> nodes{s, g};
  const double step = kPi / 2 / per_quarter;
  for (const Rect& r : rects)
    for (int k = 0; k < 4; ++k) {
      const Vec2 p = r[(k + 3) % 4], q = r[k], n = r[(k + 1) % 4];
      // Outward normals of the edges into and out of corner q (right of a ccw edge).
      const double a_in = std::atan2(-(q.x - p.x), q.y - p.y);
      double a_out = std::atan2(-(n.x - q.x), n.y - q.y);
      while (a_out < a_in) a_out += 2 * kPi;
      const int m = std::max(1, static_cast<int>(std::ceil((a_out - a_in) / step - 1e-9)));
      const double st = (a_out - a_in) / m, rr = c / std::cos(st / 2);
      nodes.push_back({q.x + c * std::cos(a_in), q.y + c * std::sin(a_in)});
      for (int j = 0; j < m; ++j) {
        const double t = a_in + (j + 0.5) * st;
        nodes.push_back({q.x + rr * std::cos(t), q.y + rr * std::sin(t)});
      }
      nodes.push_back({q.x + c * std::cos(a_out), q.y + c * std::sin(a_out)});
    }
  std::vector<char> ok(nodes.size(), 1);
  for (std::size_t i = 2; i < nodes.size(); ++i) {
    ok[i] = inside_table(nodes[i]);
    for (const Rect& r : rects)
      if (ok[i] && distance_to_rect(nodes[i], nodes[i], r) < tol) ok[i] = 0;
  }
  auto dist = [](Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> gcost(nodes.size(), inf);
  std::vector<char> closed(nodes.size(), 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  gcost[0] = 0;
  open.push({dist(s, g), 0});
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (u == 1) return gcost[1];
    for (std::size_t v = 1; v < nodes.size(); ++v) {
      if (!ok[v] || closed[v]) continue;
      const double cand = gcost[u] + dist(nodes[u], nodes[v]);
      if (cand >= gcost[v] || !clear(nodes[u], nodes[v])) continue;
      gcost[v] = cand;
      open.push({cand + dist(nodes[v], g), static_cast<int>(v)});
    }
  }
  return inf;
}

/// The footprints circuit `c` keeps clear of in a scene of boxes on the table: every object
/// (boxes are walls all round) and the other circuit's bars.
std::vector<Rect> obstacles(const Scene& s, CircuitId c) {
  std::vector<Rect> out;
  for (const Object& o : s.objects) out.push_back(object_corners(o));
  for (const Electrode& e : s.electrodes.bars)
    if (e.polarity != circuit_polarity(c)) out.push_back(electrode_corners(e));
  return out;
}

/// Smallest distance from a planned polyline to the rectangles and the table's edges.
double path_clearance(const std::vector<Vec3>& path, const std::vector<Rect>& rects, double w,
                      double h) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < path.size(); ++k) {
    const Vec2 a{path[k].x, path[k].y};
    d = std::min({d, a.x, a.y, w - a.x, h - a.y});
    if (k == 0) continue;
    const Vec2 b{path[k - 1].x, path[k - 1].y};
    for (const Rect& r : rects) d = std::min(d, distance_to_rect(a, b, r));
  }
  return d;
}

TEST(ExactClearance, AGapIsPassableFromTwiceTheClearanceAtAnyYaw) {
  // 2c - 0.5 mm is closed at every yaw: no path keeps the clearance through it. 2c + 0.5 mm
  // (0.25 mm to spare each side) is open at yaw 0, 17 and 45 deg for every planner. At yaw 0 a
  // row of pixel centres runs down the gap's middle; at 17 and 45 deg no row does, and the
  // path's vertices there are points round the gap's corners (find_path_through_gaps()). The
  // raster rule (centres clearance + half a pixel diagonal from blocked centres) opened it from
  // 2c + 5.1 mm at yaw 0, above 2c + 6 mm at 17 and 45 deg.
  const Scene base = make_empty_scene(false);
  const double c = base.ink.width / 2 + base.planner.clearance_margin;
  for (double yaw : {0.0, 17.0, 45.0}) {
    for (PlannerKind k : {PlannerKind::AnyAngle, PlannerKind::Paper, PlannerKind::Reference}) {
      const Scene closed = ink::testing::gap_scene(2 * c - 0.0005, yaw);
      EXPECT_FALSE(plan_circuit(closed, build_terrain(closed), CircuitId::A, k).feasible)
          << yaw << " deg " << to_string(k);
      const Scene open = ink::testing::gap_scene(2 * c + 0.0005, yaw);
      const Terrain t = build_terrain(open);
      const CircuitPlan p = plan_circuit(open, t, CircuitId::A, k);
      ASSERT_TRUE(p.feasible) << yaw << " deg " << to_string(k) << ": " << p.reason;
      EXPECT_GE(path_clearance(p.path, obstacles(open, CircuitId::A), open.workspace.size_x,
                               open.workspace.size_y),
                c - 1e-9)
          << yaw << " deg " << to_string(k);
      // Through the gap (the barrier spans the table), within 0.5 % of the exact optimum.
      const CostMap m(open, t, CircuitId::A);
      const Vec3 a = m.start_point(), b = m.goal_point();
      const double opt = exact_shortest({a.x, a.y}, {b.x, b.y}, obstacles(open, CircuitId::A), c,
                                        open.workspace.size_x, open.workspace.size_y);
      EXPECT_LE(p.length, 1.005 * opt) << yaw << " deg " << to_string(k);
      std::cout << yaw << " deg " << to_string(k) << ": " << p.length / opt << " of the optimum, "
                << p.path.size() << " points\n";
      // Where a pixel row runs through the gap the pixel searches find it themselves.
      const PathSearch r = find_path(CostMap(open, t, CircuitId::A), k);
      EXPECT_EQ(r.points.empty(), yaw == 0) << yaw << " deg " << to_string(k);
    }
  }
}

TEST(ExactClearance, AGapATenthOfAMillimetreWiderThanTwiceTheClearanceOpensAtEveryYaw) {
  // The corner points sit 1 um + (1 / cos(pi / 32) - 1) c = 0.025 mm beyond the clearance, so
  // 0.05 mm to spare each side is enough at any yaw (measured: 2c + 0.05 mm opens at every yaw
  // from 0 to 62 deg in 1 deg steps; from 63 deg on the barrier reaches the electrodes).
  const Scene base = make_empty_scene(false);
  const double c = base.ink.width / 2 + base.planner.clearance_margin;
  for (int yaw = 0; yaw <= 60; yaw += 4) {
    const Scene closed = ink::testing::gap_scene(2 * c - 0.0001, yaw);
    EXPECT_FALSE(
        plan_circuit(closed, build_terrain(closed), CircuitId::A, PlannerKind::AnyAngle).feasible)
        << yaw;
    const Scene open = ink::testing::gap_scene(2 * c + 0.0001, yaw);
    const CircuitPlan p =
        plan_circuit(open, build_terrain(open), CircuitId::A, PlannerKind::AnyAngle);
    ASSERT_TRUE(p.feasible) << yaw << " deg: " << p.reason;
    EXPECT_LT(p.length, 1.02 * p.mincost) << yaw;
    EXPECT_GE(path_clearance(p.path, obstacles(open, CircuitId::A), open.workspace.size_x,
                             open.workspace.size_y),
              c - 1e-9)
        << yaw;
  }
}

TEST(ExactClearance, GapsOpenWhereTheExactModelOpensThemAndNowhereElse) {
  // Seeded random gaps of 2c - 0.3 mm to 2c + 0.3 mm at random yaws (0-60 deg) and positions
  // along the barrier (off the pixel rows): a path only where the exact model has one (and then
  // within 0.5 % of its optimum); the exact model's gaps open from 2c + 0.05 mm on (the corner
  // points sit 0.025 mm beyond the clearance).
  std::uint64_t state = 2026;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  const Scene base = make_empty_scene(false);
  const double c = base.ink.width / 2 + base.planner.clearance_margin;
  int open_count = 0, closed_count = 0, missed = 0;
  for (int k = 0; k < 120; ++k) {
    const double extra = uniform(-0.0003, 0.0003), yaw = uniform(0, 60);
    const Scene s = ink::testing::gap_scene(2 * c + extra, yaw, uniform(-0.004, 0.004));
    const Terrain t = build_terrain(s);
    const CostMap m(s, t, CircuitId::A);
    const Vec3 a = m.start_point(), b = m.goal_point();
    const double opt = exact_shortest({a.x, a.y}, {b.x, b.y}, obstacles(s, CircuitId::A), c,
                                      s.workspace.size_x, s.workspace.size_y);
    const CircuitPlan p = plan_circuit(s, t, CircuitId::A, PlannerKind::AnyAngle);
    const std::string what =
        "gap 2c " + std::to_string(extra * 1e3) + " mm, yaw " + std::to_string(yaw) + " deg";
    EXPECT_FALSE(p.feasible && !std::isfinite(opt)) << what;  // a path through a closed gap
    if (p.feasible) {
      ++open_count;
      EXPECT_LE(p.length, 1.005 * opt) << what;
      EXPECT_GE(path_clearance(p.path, obstacles(s, CircuitId::A), s.workspace.size_x,
                               s.workspace.size_y),
                c - 1e-9)
          << what;
    } else if (std::isfinite(opt) && opt < 1.02 * p.mincost) {
      EXPECT_LT(extra, 0.00005) << what << ": open in the exact model";
      ++missed;
    } else {
      ++closed_count;
    }
  }
  std::cout << "random gaps: " << open_count << " open, " << closed_count << " closed, " << missed
            << " open only in the exact model (all within 0.05 mm of 2c)\n";
  EXPECT_GT(open_count, 40);
  EXPECT_GT(closed_count, 40);
}

TEST(ExactClearance, TheSegmentTestBetweenPointsIsTheOneBetweenPixelCentres) {
  // segment_free() between points (the gap search's vertices) decides as the pixel-centre
  // version and gives the same surface length, on seeded random scenes of every family (ramps
  // and prisms included) and pairs of free centres up to 40 px apart.
  std::uint64_t state = 12345;
  auto next = [&](int n) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>((state >> 33) % static_cast<std::uint64_t>(n));
  };
  int compared = 0, free_count = 0;
  for (int index = 0; index < 24; ++index) {
    const Scene s = ink::testing::random_scene(11, index);
    const Terrain t = build_terrain(s);
    const CostMap m(s, t, CircuitId::A);
    for (int k = 0; k < 400; ++k) {
      const int a = next(m.cols() * m.rows());
      if (!m.free(a)) continue;
      const int c = a % m.cols() + next(81) - 40, r = a / m.cols() + next(81) - 40;
      if (!m.free(c, r)) continue;
      const int b = r * m.cols() + c;
      double li = 0, lp = 0;
      const bool fi = segment_free(m, a, b, &li);
      const bool fp = segment_free(m, t.center(a % m.cols(), a / m.cols()), t.center(c, r), &lp);
      ASSERT_EQ(fi, fp) << s.name << " pixels " << a << " -> " << b;
      if (fi) {
        EXPECT_NEAR(li, lp, 1e-9) << s.name << " pixels " << a << " -> " << b;
        ++free_count;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 2000);
  EXPECT_GT(free_count, compared / 4);
  EXPECT_LT(free_count, compared);  // blocked segments were compared too
}

TEST(ExactClearance, AnyAngleIsWithinHalfAPercentOfTheExactOptimumOnRandomBoxScenes) {
  const char* env = std::getenv("INK_EXACT_SCENES");
  const int scenes = env ? std::atoi(env) : 1000;
  int compared = 0, pixel_decides = 0;
  double worst = 1, best = 1e9, closest = 1e9;
  std::string where;
  for (int index = 0, done = 0; done < scenes; ++index) {
    if (index % 4 != 0 && index % 4 != 3) continue;  // boxes only (families 0 and 3)
    ++done;
    const Scene s = ink::testing::random_scene(7, index);
    const Terrain t = build_terrain(s);
    for (CircuitId c : {CircuitId::A, CircuitId::B}) {
      const CostMap m(s, t, c);
      const std::vector<Rect> rects = obstacles(s, c);
      const double w = s.workspace.size_x, h = s.workspace.size_y;
      const Vec3 a = m.start_point(), b = m.goal_point();
      const double opt = m.problem().empty()
                             ? exact_shortest({a.x, a.y}, {b.x, b.y}, rects, m.clearance(), w, h)
                             : std::numeric_limits<double>::infinity();
      const PathSearch r = find_path(m, PlannerKind::AnyAngle);
      const bool found = r.status == PathSearch::Status::Found;
      const std::string what = s.name + " circuit " + to_string(c);
      // A path the exact model does not have would break the clearance.
      EXPECT_FALSE(found && !std::isfinite(opt)) << what;
      if (!found) {
        if (std::isfinite(opt)) {
          ++pixel_decides;
          std::cout << "a pixel decides: " << what << " (exact optimum " << opt << " m)\n";
        }
        continue;
      }
      const std::vector<Vec3> path = path_polyline(m, r);
      const double len = polyline_length(path), ratio = len / opt;
      closest = std::min(closest, path_clearance(path, rects, w, h) - m.clearance());
      EXPECT_GE(ratio, 1 - 1e-6) << what;  // shorter than the optimum: the clearance is broken
      if (ratio > 1.005) {
        // Where the dense lattice over the same pixels is no better, the optimum uses a gap that
        // the pixel centres do not open (a pixel decides): listed, not counted.
        const PathSearch ref = find_path(m, PlannerKind::Reference);
        const double lr = polyline_length(path_polyline(m, ref));
        if (lr / (1 + reference_lattice_error()) > 1.005 * opt) {
          ++pixel_decides;
          std::cout << "a pixel decides: " << what << ": any-angle " << len << " m, reference "
                    << lr << " m, exact optimum " << opt << " m\n";
          continue;
        }
      }
      EXPECT_LE(ratio, 1.005) << what << ": " << len << " m, optimum " << opt << " m";
      best = std::min(best, ratio);
      if (ratio > worst) {
        worst = ratio;
        where = what + ": " + std::to_string(len) + " m, optimum " + std::to_string(opt) + " m";
      }
      ++compared;
    }
  }
  std::cout << "random box scenes " << scenes << ", circuits compared " << compared
            << ", any-angle / exact optimum: worst " << worst << " (" << where << "), best " << best
            << "; smallest path clearance less the clearance " << closest * 1e3
            << " mm; a pixel decides (infeasible, or the optimum through a gap the pixel "
               "lattice does not open): "
            << pixel_decides << "\n";
  EXPECT_GE(closest, -1e-4);
  EXPECT_GT(compared, scenes);  // most circuits are feasible
  EXPECT_EQ(pixel_decides, 0);  // the gap search and shortcut open every gap the model has
}

TEST(ExactClearance, ShippedScenesUseTheGeometryAndTheWorstLargeScenesTheRasterRule) {
  int scenes = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(INK_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    const Scene s = load_scene(entry.path().string());
    const Terrain t = build_terrain(s);
    for (CircuitId c : {CircuitId::A, CircuitId::B})
      EXPECT_TRUE(CostMap(s, t, c).exact()) << entry.path() << " " << to_string(c);
    ++scenes;
  }
  EXPECT_GE(scenes, 8);
  // Every item as large as the table: outlines crossing everywhere (testing::large_scene()).
  for (auto kind : {ink::testing::LargeKind::Objects, ink::testing::LargeKind::RectZones}) {
    const Scene s = ink::testing::large_scene(kind);
    const Terrain t = build_terrain(s);
    const CostMap m(s, t, CircuitId::A);
    EXPECT_FALSE(m.exact()) << ink::testing::to_string(kind);
    EXPECT_TRUE(m.edges().empty());
  }
}

}  // namespace
}  // namespace ink
