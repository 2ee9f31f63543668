// Exact terrain: heights and labels of every kind of thing in a scene.
#include <gtest/gtest.h>

#include <cmath>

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
