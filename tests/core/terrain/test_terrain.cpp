// Exact terrain: heights and labels of every kind of thing in a scene.
#include <gtest/gtest.h>

#include <cmath>

#include "core/scene/geometry2d.h"
#include "core/scene/task_generator.h"
#include "core/terrain/terrain.h"

namespace ink {
namespace {

constexpr double kPi = 3.14159265358979323846;

double h_at(const Terrain& t, double x, double y) {
  int c, r;
  EXPECT_TRUE(t.to_pixel({x, y}, &c, &r));
  return t.height[t.index(c, r)];
}

Label label_at(const Terrain& t, double x, double y) {
  int c, r;
  EXPECT_TRUE(t.to_pixel({x, y}, &c, &r));
  return t.label[t.index(c, r)];
}

/// The pixel centre nearest to p.
Vec2 t_center_grid(Vec2 p, double res) {
  return {(std::floor(p.x / res) + 0.5) * res, (std::floor(p.y / res) + 0.5) * res};
}

/// The rasterization by its definition: every pixel centre in the bounding box of every zone and
/// object tested with point_in_polygon() and object_height_at() (what build_terrain did before
/// it went row by row over runs of pixels).
Terrain terrain_by_definition(const Scene& s) {
  Terrain t(static_cast<int>(std::lround(s.workspace.size_x / s.workspace.resolution)),
            static_cast<int>(std::lround(s.workspace.size_y / s.workspace.resolution)),
            s.workspace.resolution);
  for (const auto& z : s.zones) {
    const auto poly = z.polygon();
    for (int r = 0; r < t.rows(); ++r)
      for (int c = 0; c < t.cols(); ++c)
        if (point_in_polygon(poly, t.center(c, r))) {
          t.forbidden[t.index(c, r)] = 1;
          t.label[t.index(c, r)] = Label::Forbidden;
        }
  }
  for (std::size_t k = 0; k < s.electrodes.bars.size(); ++k) {
    const auto corners = electrode_corners(s.electrodes.bars[k]);
    const std::vector<Vec2> poly(corners.begin(), corners.end());
    for (int r = 0; r < t.rows(); ++r)
      for (int c = 0; c < t.cols(); ++c) {
        const int i = t.index(c, r);
        if (point_in_polygon(poly, t.center(c, r)) &&
            s.electrodes.bars[k].thickness >= t.height[i]) {
          t.height[i] = static_cast<float>(s.electrodes.bars[k].thickness);
          t.label[i] = Label::Electrode;
          t.electrode[i] = static_cast<std::int8_t>(k);
        }
      }
  }
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const Object& o = s.objects[k];
    for (int r = 0; r < t.rows(); ++r)
      for (int c = 0; c < t.cols(); ++c) {
        const double h = object_height_at(o, t.center(c, r));
        const int i = t.index(c, r);
        if (h < 0 || o.z + h < t.height[i]) continue;
        t.height[i] = static_cast<float>(o.z + h);
        t.label[i] = o.kind == ObjectKind::Ramp ? Label::Ramp : Label::Obstacle;
        t.object[i] = static_cast<std::int32_t>(k);
      }
  }
  return t;
}

TEST(Terrain, RowRunsMatchTheDefinitionOnRandomScenes) {
  const int sizes[][2] = {{16, 16}, {37, 23}, {101, 77}, {320, 240}};
  for (const auto& size : sizes)
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      SeededRng rng(seed);
      Scene s = make_empty_scene(false);
      s.workspace.size_x = size[0] * s.workspace.resolution;
      s.workspace.size_y = size[1] * s.workspace.resolution;
      s.electrodes.bars.clear();
      const double w = s.workspace.size_x, h = s.workspace.size_y;
      // Yaws include the axis-aligned ones, where a slab's direction has no x component.
      const double yaws[] = {0, kPi / 2, kPi, kPi / 4};
      for (int k = 0; k < 12; ++k) {
        Object o;
        o.id = "o" + std::to_string(k);
        const double yaw = k < 4 ? yaws[k] : rng.uniform(-4, 4);
        if (k % 3 == 2) {
          o = make_ramp(o.id, {rng.uniform(0, w), rng.uniform(0, h), yaw}, rng.uniform(0.005, 0.1),
                        rng.uniform(0.001, 0.03), rng.uniform(0.005, 0.1),
                        rng.uniform(0.005, 0.06));
        } else {
          o.kind = k % 3 == 0 ? ObjectKind::Cuboid : ObjectKind::Prism;
          o.pose = {rng.uniform(0, w), rng.uniform(0, h), yaw};
          o.size = {rng.uniform(0.002, 0.2), rng.uniform(0.002, 0.2), rng.uniform(0.001, 0.05)};
        }
        o.z = k % 4 == 3 ? rng.uniform(0, 0.03) : 0;
        s.objects.push_back(o);
      }
      for (int k = 0; k < 6; ++k) {
        ForbiddenZone z;
        if (k % 2) {  // a random, possibly self-crossing polygon (even-odd rule)
          z.shape = ZoneShape::Polygon;
          const int n = 3 + rng.index(12);
          for (int p = 0; p < n; ++p) z.points.push_back({rng.uniform(0, w), rng.uniform(0, h)});
          if (k == 5)  // vertices exactly on pixel-centre rows and columns
            for (Vec2& p : z.points) p = t_center_grid(p, s.workspace.resolution);
        } else {
          z.center = {rng.uniform(0, w), rng.uniform(0, h), k == 0 ? 0 : rng.uniform(-4, 4)};
          z.size = {rng.uniform(0.002, 0.2), rng.uniform(0.002, 0.2)};
        }
        s.zones.push_back(z);
      }
      const Terrain fast = build_terrain(s), def = terrain_by_definition(s);
      int mismatches = 0, covered = 0, zoned = 0;
      for (int i = 0; i < fast.size(); ++i) {
        mismatches += fast.height[i] != def.height[i] || fast.label[i] != def.label[i] ||
                      fast.forbidden[i] != def.forbidden[i] || fast.object[i] != def.object[i];
        covered += def.object[i] >= 0;
        zoned += def.forbidden[i];
      }
      EXPECT_EQ(mismatches, 0) << size[0] << "x" << size[1] << " seed " << seed;
      EXPECT_GT(covered, 0);
      if (size[0] > 16) {
        EXPECT_GT(zoned, 0);
      }
    }
}

TEST(Terrain, GridFollowsDesignConvention) {
  const Terrain t = build_terrain(make_empty_scene(false));
  EXPECT_EQ(t.cols(), 320);
  EXPECT_EQ(t.rows(), 240);
  int c, r;
  ASSERT_TRUE(t.to_pixel({0.0026, 0.0051}, &c, &r));
  EXPECT_EQ(c, 1);  // floor(x / 0.0025)
  EXPECT_EQ(r, 2);
  EXPECT_FALSE(t.to_pixel({0.80, 0.1}, &c, &r));
  EXPECT_NEAR(t.center(0, 0).x, 0.00125, 1e-12);
}

TEST(Terrain, ObjectsHaveExactHeights) {
  Scene s = make_empty_scene(false);
  Object box;
  box.id = "box";
  box.kind = ObjectKind::Cuboid;
  box.pose = {0.30, 0.30, kPi / 6};
  box.size = {0.06, 0.04, 0.05};
  Object prism;
  prism.id = "prism";
  prism.kind = ObjectKind::Prism;
  prism.pose = {0.55, 0.15, 0};
  prism.size = {0.10, 0.05, 0.04};  // ridge along x at y = 0.15
  const Object ramp = make_ramp("ramp", {0.55, 0.45, 0}, 0.06, 0.012, 0.05, 0.045);
  s.objects = {box, prism, ramp};
  const Terrain t = build_terrain(s);
  EXPECT_FLOAT_EQ(h_at(t, 0.30, 0.30), 0.05f);
  EXPECT_EQ(label_at(t, 0.30, 0.30), Label::Obstacle);
  EXPECT_FLOAT_EQ(h_at(t, 0.30 + 0.04, 0.30), 0.0f);  // beyond the rotated half-length
  // Prism: linear from the ridge (0.04) to 0 at the base edge; pixel centres are exact samples.
  const Vec2 ridge = t.center(220, 60);  // x = 0.55125, y = 0.15125
  EXPECT_NEAR(h_at(t, ridge.x, ridge.y), 0.04 * (1 - std::abs(ridge.y - 0.15) / 0.025), 1e-7);
  const Vec2 side = t.center(220, 65);  // y = 0.16375
  EXPECT_NEAR(h_at(t, side.x, side.y), 0.04 * (1 - (side.y - 0.15) / 0.025), 1e-7);
  // Ramp: deck at 12 mm, slope halfway up at 6 mm.
  EXPECT_NEAR(h_at(t, 0.551, 0.451), 0.012, 1e-7);
  const Vec2 mid = t.center(static_cast<int>((0.55 + 0.025 + 0.0225) / 0.0025), 180);
  EXPECT_NEAR(h_at(t, mid.x, mid.y), 0.012 * (1 - (mid.x - 0.575) / 0.045), 1e-7);
  EXPECT_EQ(label_at(t, 0.551, 0.451), Label::Ramp);
  EXPECT_NEAR(t.height_at({0.551, 0.451}), 0.012, 1e-6);
}

TEST(Terrain, ZonesElectrodesInkAndCovering) {
  Scene s = make_empty_scene(false);
  ForbiddenZone z;
  z.center = {0.40, 0.30, 0};
  z.size = {0.03, 0.20};
  ForbiddenZone poly;
  poly.shape = ZoneShape::Polygon;
  poly.points = {{0.10, 0.05}, {0.20, 0.05}, {0.15, 0.12}};
  s.zones = {z, poly};
  s.waste = WasteZone{{0.08, 0.48}, {0.30, 0.59}, {}, ""};
  const Object ramp = make_ramp("ramp", {0.40, 0.35, 0}, 0.06, 0.012, 0.05, 0.045);
  s.objects = {ramp};
  InkStroke ink;
  ink.circuit = CircuitId::B;
  ink.points = {{0.30, 0.20, 0}, {0.50, 0.20, 0}};
  s.strokes = {ink};
  const Terrain t = build_terrain(s);
  EXPECT_EQ(label_at(t, 0.40, 0.25), Label::Forbidden);
  EXPECT_EQ(label_at(t, 0.15, 0.07), Label::Forbidden);
  EXPECT_EQ(label_at(t, 0.10, 0.55), Label::Waste);
  EXPECT_EQ(label_at(t, 0.401, 0.351), Label::Ramp);  // the ramp deck covers the zone
  int c, r;
  ASSERT_TRUE(t.to_pixel({0.401, 0.351}, &c, &r));
  EXPECT_EQ(t.forbidden[t.index(c, r)], 1);
  EXPECT_EQ(label_at(t, 0.35, 0.201), Label::Ink);
  ASSERT_TRUE(t.to_pixel({0.35, 0.201}, &c, &r));
  EXPECT_FLOAT_EQ(t.ink_z[1][t.index(c, r)], 0.0f);
  EXPECT_TRUE(std::isnan(t.ink_z[0][t.index(c, r)]));
  const Electrode& e = s.electrode(Side::Robot, Polarity::Positive);
  EXPECT_EQ(label_at(t, e.center.x, e.center.y), Label::Electrode);
  EXPECT_FLOAT_EQ(h_at(t, e.center.x, e.center.y), static_cast<float>(e.thickness));
}

TEST(Terrain, ResolutionIsAParameter) {
  const Terrain t = build_terrain(make_empty_scene(false), 0.005);
  EXPECT_EQ(t.cols(), 160);
  EXPECT_EQ(t.rows(), 120);
}

}  // namespace
}  // namespace ink
