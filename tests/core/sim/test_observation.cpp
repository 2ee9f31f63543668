// Observations as pictures: ink on ramp slopes, the arm drawn where it is, heightmap images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/planning/episode.h"
#include "core/scene/scene_io.h"
#include "core/sim/environment.h"
#include "core/terrain/terrain.h"

namespace ink {
namespace {

std::shared_ptr<const RobotModel> jaco() {
  static auto m = std::make_shared<const RobotModel>(
      RobotModel::load(std::string(INK_SOURCE_DIR) + "/resources/robots/j2n6s200/j2n6s200.urdf"));
  return m;
}

Scene shipped(const std::string& name) {
  return load_scene(std::string(INK_SOURCE_DIR) + "/scenes/" + name + ".json");
}

bool dark(const FusedHeightmap& m, int i) {
  const std::uint8_t* p = &m.rgb[3 * static_cast<std::size_t>(i)];
  return p[0] < 60 && p[1] < 60 && p[2] < 60;
}

/// Ink pixels (exact terrain of `s`: ink on top at the pixel centre) that show ink in `m`,
/// on ramp slopes and everywhere.
struct InkVisibility {
  int slope = 0, slope_dark = 0, all = 0, all_dark = 0;
};

InkVisibility ink_visibility(const Scene& s, const FusedHeightmap& m) {
  const Terrain t = build_terrain(s);
  InkVisibility v;
  for (int i = 0; i < t.size(); ++i) {
    if (t.label[i] != Label::Ink) continue;
    ++v.all;
    v.all_dark += dark(m, i);
    const int o = t.object[i];
    if (o < 0 || s.objects[o].kind != ObjectKind::Ramp) continue;
    const double h = t.height[i] - s.objects[o].z;
    if (h < 0.0005 || h > s.objects[o].size.z - 0.0005) continue;  // table or deck
    ++v.slope;
    v.slope_dark += dark(m, i);
    if (std::getenv("INK_TEST_VERBOSE") && !dark(m, i))
      std::printf("  slope ink pixel (%d, %d) h %.2f mm fused %.2f mm rgb %d %d %d\n", i % t.cols(),
                  i / t.cols(), t.height[i] * 1e3, m.height[i] * 1e3,
                  m.seen[i] * 1000 + m.rgb[3 * i], m.rgb[3 * i + 1], m.rgb[3 * i + 2]);
  }
  return v;
}

TEST(Observation, InkOnRampSlopesStaysVisible) {
  // The real-world all-in-one layout: both circuits cross the ramp. Ink that is continuous on
  // the surface must be continuous in the fused colormap the policy learns from.
  Environment env;
  const Scene s = shipped("real-world-all-in-one");
  env.reset(s, 1);
  StepResult last;
  Action a;
  while (env.steps_taken() < env.episode_steps() && env.oracle_action(&a)) last = env.step(a);
  ASSERT_TRUE(last.done);
  const InkVisibility v = ink_visibility(env.scene(), last.observation.heightmap);
  std::printf("ink pixels showing ink: on slopes %d/%d (%.1f %%), all %d/%d (%.1f %%)\n",
              v.slope_dark, v.slope, 100.0 * v.slope_dark / std::max(1, v.slope), v.all_dark, v.all,
              100.0 * v.all_dark / std::max(1, v.all));
  ASSERT_GT(v.slope, 20);
  EXPECT_GE(v.slope_dark, 0.98 * v.slope);
  EXPECT_GE(v.all_dark, 0.98 * v.all);
  // Along each drawn circuit no gap: every sample of its path shows ink within one pixel.
  const FusedHeightmap& m = last.observation.heightmap;
  for (const CircuitPlan& c : last.info.drawn) {
    int worst_gap = 0, gap = 0;
    for (std::size_t k = 0; k + 1 < c.path.size(); ++k)
      for (int q = 0; q < 8; ++q) {
        const Vec3 p = c.path[k], n = c.path[k + 1];
        const double x = p.x + (n.x - p.x) * q / 8, y = p.y + (n.y - p.y) * q / 8;
        const int col = static_cast<int>(x / m.resolution),
                  row = static_cast<int>(y / m.resolution);
        bool seen = false;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int cc = col + dc, rr = row + dr;
            if (cc >= 0 && rr >= 0 && cc < m.cols && rr < m.rows) seen |= dark(m, rr * m.cols + cc);
          }
        gap = seen ? 0 : gap + 1;
        worst_gap = std::max(worst_gap, gap);
      }
    std::printf("circuit %s: longest run of path samples without ink %d\n", to_string(c.circuit),
                worst_gap);
    EXPECT_EQ(worst_gap, 0) << to_string(c.circuit);
  }
}

TEST(Observation, InkAcrossSlopesAtEveryAngleStaysVisible) {
  // Strokes over a shipped-size ramp (12 mm, 45 mm slopes) at 12 headings, their points taken
  // from the exact terrain every 2.5 mm like a planned path: on the slopes the ink must win over
  // the bare surface in the fused colormap (the 0.2 mm ink lift is less than the slope's rise
  // within one pixel, 0.67 mm).
  const Observer obs;
  int slope = 0, slope_dark = 0;
  for (int k = 0; k < 12; ++k) {
    Scene s = make_empty_scene(false);
    s.objects.push_back(make_ramp("ramp", {0.40, 0.30, 0.3}, 0.06, 0.012, 0.05, 0.045));
    const Terrain t0 = build_terrain(s);
    const double a = M_PI * k / 12;
    InkStroke st;
    for (double u = -0.10; u <= 0.10 + 1e-9; u += 0.0025) {
      const Vec2 p{0.40 + u * std::cos(a), 0.30 + u * std::sin(a)};
      st.points.push_back({p.x, p.y, t0.height_at(p)});
    }
    SimWorld w(s, jaco());
    w.step(30);
    w.add_stroke(st);
    const InkVisibility v = ink_visibility(w.to_scene(), obs.observe(w).heightmap);
    slope += v.slope;
    slope_dark += v.slope_dark;
  }
  std::printf("ink across slopes at 12 headings: %d/%d slope ink pixels show ink (%.1f %%)\n",
              slope_dark, slope, 100.0 * slope_dark / std::max(1, slope));
  ASSERT_GT(slope, 100);
  EXPECT_GE(slope_dark, 0.975 * slope);
}

}  // namespace
}  // namespace ink
