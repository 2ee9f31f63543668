#pragma once
// Seeded scenes shared by perception and simulation tests.

#include <cmath>
#include <cstdint>
#include <random>

#include "core/scene/scene.h"

namespace ink::test {

/// A cuboid, a triangular prism and a ramp at seeded poses in the middle of the workspace,
/// one forbidden zone, a waste zone and one ink stroke.
inline Scene mixed_scene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uni = [&rng](double a, double b) {
    return a + (b - a) * (static_cast<double>(rng() >> 11) / 9007199254740992.0);
  };
  Scene s = make_empty_scene(false);
  s.name = "mixed";
  ForbiddenZone z;
  z.id = "zone";
  z.center = {0.60, 0.42, uni(-0.3, 0.3)};
  z.size = {0.10, 0.06};
  s.zones.push_back(z);
  s.waste = WasteZone{{0.02, 0.50}, {0.12, 0.58}, {70, 110, 220}, ""};
  Object c;
  c.id = "cuboid";
  c.kind = ObjectKind::Cuboid;
  c.pose = {uni(0.25, 0.35), uni(0.15, 0.25), uni(-3.1, 3.1)};
  c.size = {0.05, 0.04, 0.04};
  c.color = {200, 60, 60};
  Object p;
  p.id = "prism";
  p.kind = ObjectKind::Prism;
  p.pose = {uni(0.45, 0.55), uni(0.15, 0.25), uni(-3.1, 3.1)};
  p.size = {0.08, 0.06, 0.03};
  p.color = {60, 170, 80};
  Object r;
  r.id = "ramp";
  r.kind = ObjectKind::Ramp;
  r.pose = {uni(0.30, 0.45), uni(0.38, 0.45), uni(-0.5, 0.5)};
  r.size = {0.0, 0.05, 0.02};
  r.deck_length = 0.06;
  r.slope_length = 0.04;
  r.color = {230, 200, 40};
  s.objects = {c, p, r};
  InkStroke st;
  st.points = {{0.07, 0.40, 0.0}, {0.20, 0.34, 0.0}, {0.20, 0.30, 0.0}};
  s.strokes.push_back(st);
  return s;
}

}  // namespace ink::test
