// Planners on scenes with known answers, the reward formula and the electrical estimate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "core/planning/circuit_planner.h"
#include "core/planning/cost_map.h"
#include "core/planning/episode.h"
#include "core/planning/surface_path.h"
#include "core/scene/geometry2d.h"
#include "core/scene/scene_io.h"
#include "tests/core/planning/random_scenes.h"

namespace ink {
namespace {

constexpr double kPi = 3.14159265358979323846;
const PlannerKind kFast[] = {PlannerKind::AnyAngle, PlannerKind::Paper};

Object cuboid(const std::string& id, double x, double y, double sx, double sy, double sz,
              double yaw = 0) {
  Object o;
  o.id = id;
  o.kind = ObjectKind::Cuboid;
  o.pose = {x, y, yaw};
  o.size = {sx, sy, sz};
  return o;
}

Object ramp(const std::string& id, double x, double y, double yaw, double width, double height,
            double deck, double slope) {
  return make_ramp(id, {x, y, yaw}, width, height, deck, slope);
}

ForbiddenZone band(double x, double y0, double y1, double thickness) {
  ForbiddenZone z;
  z.center = {x, (y0 + y1) / 2, 0};
  z.size = {thickness, y1 - y0};
  return z;
}

TEST(Planning, OneListOfPlannersAndOfObjectKinds) {
  // The app's planner boxes, inkctl's --planner help, the Add palette and the Scene menu are
  // built from these lists: every kind once, names that parse back, anyangle (the default)
  // first.
  const auto& planners = all_planners();
  ASSERT_EQ(planners.size(), 3u);
  EXPECT_EQ(planners[0].kind, PlannerKind::AnyAngle);
  for (const PlannerInfo& p : planners) {
    PlannerKind k{};
    ASSERT_TRUE(parse_planner(p.name, &k)) << p.name;
    EXPECT_EQ(k, p.kind);
    EXPECT_STREQ(to_string(p.kind), p.name);
    EXPECT_GT(std::string(p.description).size(), 10u);
  }
  EXPECT_NE(planners[0].kind, planners[1].kind);
  EXPECT_NE(planners[1].kind, planners[2].kind);
  EXPECT_NE(planners[0].kind, planners[2].kind);
  const auto& kinds = all_object_kinds();
  ASSERT_EQ(kinds.size(), 3u);
  for (ObjectKind k : {ObjectKind::Cuboid, ObjectKind::Prism, ObjectKind::Ramp})
    EXPECT_EQ(std::count_if(kinds.begin(), kinds.end(),
                            [&](const ObjectKindInfo& i) { return i.kind == k; }),
              1)
        << to_string(k);
}

TEST(Reward, PaperFormula) {
  EXPECT_DOUBLE_EQ(circuit_reward(1.0, 1.0, 1.0), 1.0);
  EXPECT_NEAR(circuit_reward(0.5, 1.0, 1.0), std::exp(-0.5), 1e-15);
  EXPECT_NEAR(circuit_reward(1.0, 2.0, 2.0), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(circuit_reward(0.6725, 0.7440, 1.0), std::exp((0.6725 - 0.7440) / 0.7440), 1e-15);
  EXPECT_DOUBLE_EQ(circuit_reward(1.0, 0.0, 1.0), 0.0);  // no path
}

/// Default electrodes made flush with the table, so the straight line is exactly direct.
Scene flush_scene(bool inverted) {
  Scene s = make_empty_scene(inverted);
  for (auto& e : s.electrodes.bars) e.thickness = 0;
  return s;
}

TEST(Planning, StraightLineEqualsDirectLength) {
  for (PlannerKind k : kFast) {
    const ScenePlan p = plan_scene(flush_scene(false), k);
    for (const auto& c : p.circuits) {
      ASSERT_TRUE(c.feasible) << to_string(k);
      EXPECT_NEAR(c.length, c.mincost, 1e-9) << to_string(k);
      EXPECT_NEAR(c.mincost, 0.6725, 1e-9);  // contact pixel centres 0.06375 .. 0.73625
      EXPECT_DOUBLE_EQ(c.reward, 1.0);
    }
    EXPECT_DOUBLE_EQ(p.total_reward, 1.0);
  }
  // With the default 0.5 mm bars the ink steps down onto the table and up again: < 0.2 mm more.
  const ScenePlan bars = plan_scene(make_empty_scene(false), PlannerKind::AnyAngle);
  EXPECT_GT(bars.circuits[0].length, bars.circuits[0].mincost);
  EXPECT_LT(bars.circuits[0].length, bars.circuits[0].mincost + 0.0002);
  // A diagonal: any-angle is straight; the paper's 8-connected grid A* is not.
  Scene inv = flush_scene(true);
  const ScenePlan any = plan_scene(inv, PlannerKind::AnyAngle);
  EXPECT_NEAR(any.circuits[0].length, any.circuits[0].mincost, 1e-9);
  const ScenePlan paper = plan_scene(inv, PlannerKind::Paper);
  EXPECT_GT(paper.circuits[0].length, paper.circuits[0].mincost * 1.02);
  EXPECT_LT(paper.circuits[0].reward, any.circuits[0].reward);
}

TEST(Planning, ElectricalEstimate) {
  Scene s = flush_scene(false);
  s.ink.width = 0.004;
  s.ink.sheet_resistance = 2.0;
  s.ink.wet_thickness = 1e-4;
  const ScenePlan p = plan_scene(s, PlannerKind::AnyAngle);
  const auto& a = p.circuits[0];
  EXPECT_NEAR(a.resistance, 2.0 * a.length / 0.004, 1e-9);  // R_sq * L / w: 336 ohm for 672 mm
  EXPECT_NEAR(a.resistance, 336.25, 1e-6);
  EXPECT_NEAR(a.ink_volume, a.length * 0.004 * 1e-4, 1e-15);
}

TEST(Planning, DetourAroundBoxMatchesAnalyticLength) {
  // A 50 x 300 mm wall-high box centred on circuit A. With a negligible ink width the free
  // pixel centres nearest the box lie 1..2 pixels from its faces (the box pixels plus the ring
  // of wall-adjacent table pixels are blocked): analytic length around a box grown by 1.5 px.
  Scene s = make_empty_scene(false);
  s.ink.width = 0.0002;
  s.planner.clearance_margin = 0;
  s.objects = {cuboid("box", 0.40, 0.40125, 0.05, 0.30, 0.05)};
  const double d = 1.5 * 0.0025;
  const Vec2 a{0.06375, 0.40125}, b{0.73625, 0.40125};
  const Vec2 c1{0.375 - d, 0.40125 + 0.15 + d}, c2{0.425 + d, c1.y};
  const double analytic =
      std::hypot(c1.x - a.x, c1.y - a.y) + (c2.x - c1.x) + std::hypot(b.x - c2.x, b.y - c2.y);
  const ScenePlan p = plan_scene(s, PlannerKind::AnyAngle);
  ASSERT_TRUE(p.circuits[0].feasible);
  EXPECT_NEAR(p.circuits[0].length / analytic, 1.0, 0.01);
  EXPECT_GT(p.circuits[0].length, 0.6725 * 1.08);  // really detoured (analytic is +10.6 %)
  const ScenePlan paper = plan_scene(s, PlannerKind::Paper);
  ASSERT_TRUE(paper.circuits[0].feasible);
  EXPECT_GE(paper.circuits[0].length, p.circuits[0].length);
}

TEST(Planning, WallBlocks) {
  Scene s = make_empty_scene(false);
  s.objects = {cuboid("wall", 0.40, 0.30, 0.02, 0.599, 0.03)};
  for (PlannerKind k : kFast) {
    const ScenePlan p = plan_scene(s, k);
    EXPECT_FALSE(p.circuits[0].feasible) << to_string(k);
    EXPECT_FALSE(p.circuits[1].feasible);
    EXPECT_NE(p.circuits[0].reason.find("no path"), std::string::npos) << p.circuits[0].reason;
    EXPECT_DOUBLE_EQ(p.total_reward, 0.0);
  }
}

TEST(Planning, DrawableSlopeIsClimbedAndTooSteepBlocks) {
  // A ramp spanning the whole table: ink must go over it. Gradient 12/45 = 0.27 < 0.5.
  Scene s = make_empty_scene(false);
  s.objects = {ramp("hill", 0.40, 0.30, 0, 0.598, 0.012, 0.10, 0.045)};
  const double extra = 2 * (std::hypot(0.045, 0.012) - 0.045);
  for (auto& e : s.electrodes.bars) e.thickness = 0;
  for (PlannerKind k : kFast) {
    const ScenePlan p = plan_scene(s, k);
    ASSERT_TRUE(p.circuits[0].feasible) << to_string(k) << p.circuits[0].reason;
    // Any-angle: straight over the hill (exact up to bilinear sampling at the slope creases).
    // Paper: its grid path passes through sampled groove nodes, so within 1 %.
    const double tol = k == PlannerKind::AnyAngle ? 0.0002 : 0.01 * 0.6725;
    EXPECT_NEAR(p.circuits[0].length, 0.6725 + extra, tol) << to_string(k);
    double top = 0;
    for (const Vec3& q : p.circuits[0].path) top = std::max(top, q.z);
    EXPECT_NEAR(top, 0.012, 1e-6);
  }
  // Same height over 10 mm: gradient 1.2 > max_slope.
  s.objects = {ramp("cliff", 0.40, 0.30, 0, 0.598, 0.012, 0.10, 0.010)};
  for (PlannerKind k : kFast) EXPECT_FALSE(plan_scene(s, k).circuits[0].feasible) << to_string(k);
  // A looser max_slope makes the same cliff drawable.
  s.planner.max_slope = 1.5;
  EXPECT_TRUE(plan_scene(s, PlannerKind::AnyAngle).circuits[0].feasible);
}

TEST(Planning, ForbiddenZoneBlocksUnlessBridged) {
  Scene s = make_empty_scene(false);
  s.zones = {band(0.40, 0.0, 0.60, 0.02)};
  for (PlannerKind k : kFast) {
    const ScenePlan p = plan_scene(s, k);
    EXPECT_FALSE(p.circuits[0].feasible) << to_string(k);
    EXPECT_FALSE(p.circuits[1].feasible) << to_string(k);
  }
  // A ramp deck over the zone on circuit A's line bridges A only: 15 mm wide, room for one
  // trace (3 mm margin, 4 mm of ink, 3 mm margin); two need 17 mm: a 30 mm deck carries B beside
  // A when A keeps to the middle (the any-angle planner's straight line; the paper's grid path
  // runs 9 mm off it, on B's side).
  const double ya = electrode_tip(s.electrode(Side::Robot, Polarity::Positive), s.workspace).y;
  s.objects = {ramp("bridge", 0.40, ya, 0, 0.015, 0.012, 0.05, 0.045)};
  for (PlannerKind k : kFast) {
    const ScenePlan p = plan_scene(s, k);
    EXPECT_TRUE(p.circuits[0].feasible) << to_string(k) << p.circuits[0].reason;
    EXPECT_FALSE(p.circuits[1].feasible) << to_string(k);
    EXPECT_NEAR(p.total_reward, 0.5 * p.circuits[0].reward, 1e-12);
  }
  s.objects[0].size.y = 0.030;
  {
    const ScenePlan p = plan_scene(s, PlannerKind::AnyAngle);
    EXPECT_TRUE(p.circuits[0].feasible);
    EXPECT_TRUE(p.circuits[1].feasible) << p.circuits[1].reason;
  }
  // A deck lower than the insulation height does not count as covering.
  s.objects[0].size.z = 0.005;
  EXPECT_FALSE(plan_scene(s, PlannerKind::AnyAngle).circuits[0].feasible);
}

TEST(Planning, OtherCircuitIsCrossedOnlyOverADeck) {
  Scene s = make_empty_scene(true);
  const ScenePlan flat = plan_scene(s, PlannerKind::AnyAngle);
  ASSERT_TRUE(flat.circuits[0].feasible);
  EXPECT_FALSE(flat.circuits[1].feasible);  // B would have to cross A's ink on the table
  // A ramp at the crossing, deck across A's straight line: A drawn first runs under it.
  InkStroke a = plan_stroke(flat.circuits[0], s);
  s.strokes = {a};
  s.objects = {ramp("bridge", 0.40, 0.30, kPi / 2, 0.06, 0.012, 0.05, 0.045)};
  for (PlannerKind k : kFast) {
    const ScenePlan p = plan_scene(s, k);
    ASSERT_TRUE(p.circuits[0].drawn);
    ASSERT_TRUE(p.circuits[1].feasible) << to_string(k) << p.circuits[1].reason;
    // Where B passes over A's ink it is at least the insulation height above it.
    const Terrain t = build_terrain(s);
    for (const Vec3& q : p.circuits[1].path) {
      int c, r;
      ASSERT_TRUE(t.to_pixel({q.x, q.y}, &c, &r));
      const float iz = t.ink_z[0][t.index(c, r)];
      if (!std::isnan(iz)) {
        EXPECT_GE(q.z - iz, s.planner.insulation_height - 1e-9);
      }
    }
  }
  s.objects[0].size.z = 0.006;  // too thin to insulate
  EXPECT_FALSE(plan_scene(s, PlannerKind::AnyAngle).circuits[1].feasible);
}

TEST(Planning, CoveredElectrodeIsReported) {
  Scene s = make_empty_scene(false);
  const Vec2 tip = electrode_tip(s.electrode(Side::Robot, Polarity::Negative), s.workspace);
  s.objects = {cuboid("lid", tip.x + 0.01, tip.y, 0.05, 0.05, 0.03)};
  const ScenePlan p = plan_scene(s, PlannerKind::AnyAngle);
  EXPECT_TRUE(p.circuits[0].feasible);
  EXPECT_FALSE(p.circuits[1].feasible);
  EXPECT_NE(p.circuits[1].reason.find("robot electrode is covered by an object"), std::string::npos)
      << p.circuits[1].reason;
}

TEST(Planning, CancelledSearchReportsCancelled) {
  Scene s = make_empty_scene(false);
  s.objects = {cuboid("box", 0.40, 0.40125, 0.05, 0.30, 0.05)};
  const Terrain t = build_terrain(s);
  const CostMap m(s, t, CircuitId::A);
  CancelToken cancel;
  cancel.cancel();
  EXPECT_EQ(find_path(m, PlannerKind::Reference, &cancel).status, PathSearch::Status::Cancelled);
  EXPECT_EQ(find_path(m, PlannerKind::AnyAngle, &cancel).status, PathSearch::Status::Cancelled);
  EXPECT_EQ(find_path(m, PlannerKind::Paper, &cancel).status, PathSearch::Status::Cancelled);
  // Also when the answer is a straight segment found without a search.
  const Scene open = make_empty_scene(false);
  const Terrain t2 = build_terrain(open);
  const CostMap m2(open, t2, CircuitId::A);
  EXPECT_EQ(find_path(m2, PlannerKind::AnyAngle, &cancel).status, PathSearch::Status::Cancelled);
}

TEST(Planning, PlannerNames) {
  PlannerKind k;
  EXPECT_TRUE(parse_planner("paper", &k));
  EXPECT_EQ(k, PlannerKind::Paper);
  EXPECT_TRUE(parse_planner("anyangle", &k));
  EXPECT_EQ(k, PlannerKind::AnyAngle);
  EXPECT_FALSE(parse_planner("dijkstra", &k));
}

}  // namespace
}  // namespace ink

namespace ink {
namespace {

TEST(Planning, StrokesThatDoNotJoinTheElectrodesAreNotADrawnCircuit) {
  Scene s = make_empty_scene(false);
  InkStroke scrap;
  scrap.circuit = CircuitId::A;
  scrap.points = {{0.30, 0.40125, 0}, {0.31, 0.40125, 0}};  // 10 mm in the middle of A's line
  s.strokes = {scrap};
  const ScenePlan p = plan_scene(s, PlannerKind::AnyAngle);
  EXPECT_FALSE(p.circuits[0].drawn);
  ASSERT_TRUE(p.circuits[0].feasible);  // planned, over its own ink
  EXPECT_GE(p.circuits[0].length, p.circuits[0].mincost);
  // A complete stroke from contact to contact is taken as drawn.
  s.strokes = {plan_stroke(p.circuits[0], s)};
  const ScenePlan q = plan_scene(s, PlannerKind::AnyAngle);
  EXPECT_TRUE(q.circuits[0].drawn);
  EXPECT_NEAR(q.circuits[0].length, p.circuits[0].length, 1e-12);
}

TEST(Planning, CrossingKeepsClearanceAlongTheWholePath) {
  // Sample B every half pixel (not only at its vertices): wherever it is over A's ink, it is on
  // a surface at least the insulation height above it.
  Scene s = make_empty_scene(true);
  const ScenePlan flat = plan_scene(s, PlannerKind::AnyAngle);
  s.strokes = {plan_stroke(flat.circuits[0], s)};
  s.objects = {ramp("bridge", 0.40, 0.30, kPi / 2, 0.06, 0.012, 0.05, 0.045)};
  const ScenePlan p = plan_scene(s, PlannerKind::AnyAngle);
  ASSERT_TRUE(p.circuits[1].feasible);
  const Terrain t = build_terrain(s);
  int over = 0;
  const auto& path = p.circuits[1].path;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double len = std::hypot(path[k].x - path[k - 1].x, path[k].y - path[k - 1].y);
    const int n = std::max(1, static_cast<int>(len / 0.00125));
    for (int j = 0; j <= n; ++j) {
      const double u = double(j) / n;
      int c, r;
      ASSERT_TRUE(t.to_pixel({path[k - 1].x + u * (path[k].x - path[k - 1].x),
                              path[k - 1].y + u * (path[k].y - path[k - 1].y)},
                             &c, &r));
      const float iz = t.ink_z[0][t.index(c, r)];
      if (std::isnan(iz)) continue;
      ++over;
      EXPECT_GE(t.height[t.index(c, r)] - iz, s.planner.insulation_height - 1e-6);
    }
  }
  EXPECT_GT(over, 0);  // B really passes over A
}

/// Smallest distance from a path (its 2D centreline) to a convex polygon (0 when it enters).
double distance_to_polygon(const std::vector<Vec3>& path, const std::vector<Vec2>& poly) {
  double best = 1e9;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec2 a{path[k - 1].x, path[k - 1].y}, b{path[k].x, path[k].y};
    if (point_in_polygon(poly, a)) return 0;
    for (std::size_t i = 0; i < poly.size(); ++i)
      best = std::min(best, segment_distance(a, b, poly[i], poly[(i + 1) % poly.size()]));
  }
  return best;
}

TEST(Planning, InkKeepsTheClearanceFromEveryFootprintAtAnyAngle) {
  // The real distance, not between pixel centres: every point of every path is at least the ink
  // half-width plus the margin from every box's footprint (rotated any way), from the other
  // circuit's bars and from the table's edge, for the fast planners, on random box scenes.
  int paths = 0;
  double worst = 1e9;
  for (int k = 0; k < 80; ++k) {
    if (k % 4 == 1 || k % 4 == 2) continue;  // boxes only: every footprint is a wall
    const Scene s = testing::random_scene(2, k);
    for (PlannerKind kind : kFast) {
      const ScenePlan p = plan_scene(s, kind);
      for (const CircuitPlan& c : p.circuits) {
        if (!c.feasible) continue;
        ++paths;
        const double need = s.ink.width / 2 + s.planner.clearance_margin;
        std::vector<std::vector<Vec2>> footprints;
        for (const Object& o : s.objects) {
          const auto q = object_corners(o);
          footprints.emplace_back(q.begin(), q.end());
        }
        for (const Electrode& e : s.electrodes.bars)
          if (e.polarity != circuit_polarity(c.circuit)) {
            const auto q = electrode_corners(e);
            footprints.emplace_back(q.begin(), q.end());
          }
        for (const auto& f : footprints) {
          const double d = distance_to_polygon(c.path, f);
          worst = std::min(worst, d - need);
          EXPECT_GE(d, need - 1e-9)
              << s.name << " " << to_string(kind) << " circuit " << to_string(c.circuit);
        }
        for (const Vec3& q : c.path) {
          const double edge = std::min(std::min(q.x, s.workspace.size_x - q.x),
                                       std::min(q.y, s.workspace.size_y - q.y));
          EXPECT_GE(edge, need - 1e-9) << s.name;
        }
      }
    }
  }
  std::cout << "paths " << paths << ", smallest distance less the clearance " << worst * 1e3
            << " mm\n";
  EXPECT_GT(paths, 40);
}

TEST(Planning, InkKeepsTheClearanceLessHalfAPixelDiagonalFromZones) {
  // A zone blocks only the pixels whose centres it covers (no wall beside it blocks the pixels
  // just outside), so its real edge can lie up to half a pixel diagonal nearer than those
  // centres: the guarantee there is the clearance less half a pixel diagonal.
  int zones = 0;
  double worst = 1e9;
  for (int k = 2; k < 200; k += 4) {  // the family with zones
    const Scene s = testing::random_scene(3, k);
    const ScenePlan p = plan_scene(s, PlannerKind::AnyAngle);
    const double need = s.ink.width / 2 + s.planner.clearance_margin;
    for (const ForbiddenZone& z : s.zones) {
      bool bridged = false;  // a ramp or box over it may make it crossable
      for (const Object& o : s.objects) {
        const auto q = object_corners(o);
        for (const Vec2& v : z.polygon())
          bridged = bridged || point_in_polygon({q.begin(), q.end()}, v);
        for (const Vec2& v : q) bridged = bridged || point_in_polygon(z.polygon(), v);
      }
      if (bridged) continue;
      for (const CircuitPlan& c : p.circuits) {
        if (!c.feasible) continue;
        ++zones;
        const double d = distance_to_polygon(c.path, z.polygon());
        worst = std::min(worst, d - need);
        EXPECT_GE(d, need - s.workspace.resolution * std::sqrt(0.5) - 1e-9) << s.name;
      }
    }
  }
  std::cout << "zone distances " << zones << ", smallest less the clearance " << worst * 1e3
            << " mm\n";
  EXPECT_GT(zones, 20);
}

TEST(Planning, OddRasterWithContactInTheLastRow) {
  // 321 x 241 pixels, the + bars in the top row, a box that makes A bend (exercises the coarse
  // second-side check at the raster's edge).
  Scene s = make_empty_scene(false);
  s.workspace.size_x = 0.8025;
  s.workspace.size_y = 0.6025;
  s.ink.width = 0.002;
  s.planner.clearance_margin = 0;
  for (auto& e : s.electrodes.bars)
    if (e.polarity == Polarity::Positive) {
      e.center.y = 0.6;
      e.width = 0.005;
    }
  // Up to 0.5 mm from the table's top edge: no room for the ink (1 mm either side of its
  // centreline) between the two.
  s.objects = {cuboid("box", 0.40, 0.55, 0.05, 0.104, 0.05)};
  ASSERT_TRUE(validate_scene(s).empty())
      << validate_scene(s)[0].field << " " << validate_scene(s)[0].reason;
  const ScenePlan p = plan_scene(s, PlannerKind::AnyAngle);
  ASSERT_TRUE(p.circuits[0].feasible) << p.circuits[0].reason;
  EXPECT_GT(p.circuits[0].length, p.circuits[0].mincost * 1.01);
}

TEST(Planning, AMeasuredSurfaceIsPlannedOnItsOwnHeights) {
  // The scene after its expert rearrangement (a ramp across the zone), its heights as a camera
  // would measure them: planned on the measured surface (raster rule), both circuits as on the
  // scene itself, lengths within 1 %.
  const Scene scene =
      load_scene(std::string(INK_SOURCE_DIR) + "/scenes/bridge-forbidden-zone.json");
  const Scene after = run_episode(scene, scene.task.oracle, PlannerKind::AnyAngle).final_scene;
  const Terrain real = build_terrain(after);
  const Terrain seen =
      measured_terrain(after, real.height, real.cols(), real.rows(), real.resolution());
  EXPECT_TRUE(seen.measured);
  EXPECT_FALSE(CostMap(after, seen, CircuitId::A).exact());
  const ScenePlan p = plan_scene(after, seen, PlannerKind::AnyAngle);
  const ScenePlan q = plan_scene(after, PlannerKind::AnyAngle);
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(p.circuits[k].feasible, q.circuits[k].feasible) << k;
    if (q.circuits[k].feasible) {
      EXPECT_NEAR(p.circuits[k].length, q.circuits[k].length, 0.01 * q.circuits[k].length) << k;
    }
  }
  // A bare table measured under a scene that lists an obstacle on A's line: it is not there.
  const Scene blocked = load_scene(std::string(INK_SOURCE_DIR) + "/scenes/remove-obstacle.json");
  const std::vector<float> flat(static_cast<std::size_t>(real.cols()) * real.rows(), 0.0f);
  const ScenePlan bare = plan_scene(
      blocked, measured_terrain(blocked, flat, real.cols(), real.rows(), real.resolution()),
      PlannerKind::AnyAngle);
  ASSERT_TRUE(bare.circuits[0].feasible);
  EXPECT_NEAR(bare.circuits[0].length, bare.circuits[0].mincost, 1e-3);
  EXPECT_THROW(measured_terrain(scene, flat, 3, 3, 0.0025), std::invalid_argument);
}

}  // namespace
}  // namespace ink
