// Observations as pictures: ink on ramp slopes, the arm drawn where it is, heightmap images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/planning/episode.h"
#include "core/scene/scene_io.h"
#include "core/sim/arm_controller.h"
#include "core/sim/environment.h"
#include "core/sim/heightmap_picture.h"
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

/// Longest run of samples (every 1/8 of a path step) along `path` without a dark pixel in the
/// 3 x 3 pixels around it.
int longest_ink_gap(const FusedHeightmap& m, const std::vector<Vec3>& path) {
  int worst_gap = 0, gap = 0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    for (int q = 0; q < 8; ++q) {
      const Vec3 p = path[k], n = path[k + 1];
      const double x = p.x + (n.x - p.x) * q / 8, y = p.y + (n.y - p.y) * q / 8;
      const int col = static_cast<int>(x / m.resolution), row = static_cast<int>(y / m.resolution);
      bool seen = false;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int cc = col + dc, rr = row + dr;
          if (cc >= 0 && rr >= 0 && cc < m.cols && rr < m.rows) seen |= dark(m, rr * m.cols + cc);
        }
      if (!seen && std::getenv("INK_TEST_VERBOSE"))
        std::printf("    no ink near path sample (%.4f, %.4f) z %.2f mm, segment %zu/%zu\n", x, y,
                    (p.z + (n.z - p.z) * q / 8) * 1e3, k, path.size());
      if (!seen && std::getenv("INK_TEST_VERBOSE"))
        std::printf("    no ink near path sample (%.4f, %.4f) z %.2f mm, segment %zu/%zu\n", x, y,
                    (p.z + (n.z - p.z) * q / 8) * 1e3, k, path.size());
      gap = seen ? 0 : gap + 1;
      worst_gap = std::max(worst_gap, gap);
    }
  return worst_gap;
}

TEST(Observation, InkAcrossSlopesAtEveryAngleAndOffsetStaysVisible) {
  // Not one path but many: strokes over a shipped-size ramp at 12 headings, each at 5 lateral
  // offsets (0 to 2 mm, so the strip's edges fall anywhere between pixel centres, plus 0, 4 or
  // 8 mm across the ramp), with points every 2.5 mm (dense) or, like a planned path, only at
  // the terrain's kinks, up to 0.6 mm before or after them (sparse: one segment runs from the
  // table up a whole slope; such a stroke stops at a side wall of the ramp, as a planned path
  // does). Every ink pixel on a slope must show ink (>= 98 %) and no stroke may show
  // a gap, wherever it runs; the dense strokes on the bare table for comparison.
  const Observer obs;
  int slope = 0, slope_dark = 0, table = 0, table_dark = 0, worst_gap = 0;
  for (int variant = 0; variant < 3; ++variant)  // dense on the table, dense, sparse on the ramp
    for (int k = 0; k < 12; ++k)
      for (int off = 0; off < 5; ++off) {
        const bool on_ramp = variant > 0, sparse = variant == 2;
        Scene s = make_empty_scene(false);
        if (on_ramp)
          s.objects.push_back(make_ramp("ramp", {0.40, 0.30, 0.3}, 0.06, 0.012, 0.05, 0.045));
        const Terrain t0 = build_terrain(s);
        const double a = M_PI * k / 12 + 0.01 * off, o = 0.0005 * off + 0.004 * (k % 3);
        const Vec2 c{0.40 - o * std::sin(a), 0.30 + o * std::cos(a)};
        InkStroke st;
        const double step = 0.0025;
        // A planned path climbs only by slopes: a sparse stroke ends where it would meet a side
        // wall of the ramp (a jump of the terrain).
        double u0 = -0.10, u1 = 0.10;
        if (sparse) {
          auto h = [&](double u) {
            return t0.height_at({c.x + u * std::cos(a), c.y + u * std::sin(a)});
          };
          for (double u = 0; u < 0.10; u += 0.0005)
            if (std::abs(h(u + 0.0005) - h(u)) > 0.0005) {
              u1 = u;
              break;
            }
          for (double u = 0; u > -0.10; u -= 0.0005)
            if (std::abs(h(u - 0.0005) - h(u)) > 0.0005) {
              u0 = u;
              break;
            }
        }
        std::vector<double> us{u0};
        if (sparse) {
          // Points only where the terrain's slope changes (foot, deck edges), up to 0.6 mm
          // before or after the kink.
          auto h = [&](double u) {
            return t0.height_at({c.x + u * std::cos(a), c.y + u * std::sin(a)});
          };
          const double d = 0.00025;
          for (double u = u0 + d; u < u1 - d; u += d)
            if (std::abs(h(u + d) - 2 * h(u) + h(u - d)) > 1e-5 && u > us.back() + 0.002)
              us.push_back(u + 0.0003 * (off - 2));
        } else {
          for (double u = u0 + step; u < u1 - 1e-9; u += step) us.push_back(u);
        }
        us.push_back(u1);
        for (double u : us) {
          const Vec2 p{c.x + u * std::cos(a), c.y + u * std::sin(a)};
          st.points.push_back({p.x, p.y, t0.height_at(p)});
        }
        SimWorld w(s, jaco());
        w.add_stroke(st);
        const Scene now = w.to_scene();
        const FusedHeightmap m = obs.observe(w).heightmap;
        const InkVisibility v = ink_visibility(now, m);
        slope += v.slope;
        slope_dark += v.slope_dark;
        if (!on_ramp) {
          table += v.all;
          table_dark += v.all_dark;
        }
        const int gap = longest_ink_gap(m, st.points);
        if (gap > 0)
          std::printf("  gap of %d samples: variant %d heading %d offset %d\n", gap, variant, k,
                      off);
        worst_gap = std::max(worst_gap, gap);
      }
  std::printf("ink at 12 headings x 5 offsets, dense and sparse: slopes %d/%d (%.1f %%), table %d/%d (%.1f %%), "
              "longest gap %d\n",
              slope_dark, slope, 100.0 * slope_dark / std::max(1, slope), table_dark, table,
              100.0 * table_dark / std::max(1, table), worst_gap);
  ASSERT_GT(slope, 2000);
  EXPECT_GE(slope_dark, 0.98 * slope);
  EXPECT_GE(table_dark, 0.98 * table);
  EXPECT_EQ(worst_gap, 0);
}

TEST(Observation, WithTheArmItsPixelsAppearWhereItsLinksProject) {
  // The gripper 10 cm above the middle of an empty table: in every camera, at each link's
  // visual centroid that projects into the image the arm is seen (something at most as deep as
  // the centroid, well in front of what the camera sees there without the arm).
  Scene s = make_empty_scene(false);
  SimWorld w(s, jaco());
  ArmController arm(w);
  arm.reset_home();
  const IkResult r = arm.solve({0.40, 0.30, 0.10}, 0.3, arm.joints());
  ASSERT_EQ(r.status, IkStatus::Ok);
  ASSERT_EQ(arm.move_joints(r.q), MotionStatus::Ok);
  const Observer obs;
  const Observation with = obs.observe(w, 0, true), without = obs.observe(w, 0, false);
  const auto poses = w.robot().link_poses(w.joint_positions());
  int checked = 0;
  for (std::size_t c = 0; c < obs.cameras().size(); ++c) {
    const Camera& cam = obs.cameras()[c];
    for (std::size_t l = 0; l < poses.size(); ++l) {
      const auto& V = w.robot().links()[l].visual.vertices();
      if (V.empty()) continue;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (const auto& p : V) centroid += w.world_from_base() * poses[l] * p.cast<double>();
      centroid /= static_cast<double>(V.size());
      double u, v, depth;
      if (!cam.project(centroid, &u, &v, &depth)) continue;
      const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
      if (iu < 0 || iv < 0 || iu >= cam.intrinsics().width || iv >= cam.intrinsics().height)
        continue;
      const std::size_t i = static_cast<std::size_t>(iv) * cam.intrinsics().width + iu;
      const double d_with = with.images[c].depth[i], d_without = without.images[c].depth[i];
      EXPECT_GT(d_with, 0) << cam.name() << " " << w.robot().links()[l].name;
      EXPECT_LE(d_with, depth + 1e-3) << cam.name() << " " << w.robot().links()[l].name;
      if (d_without > 0) {
        EXPECT_LT(d_with, d_without - 0.01) << cam.name() << " " << w.robot().links()[l].name;
      }
      ++checked;
    }
  }
  std::printf("arm links checked in the camera images: %d\n", checked);
  EXPECT_GE(checked, 12);
  // The fused heightmap shows the fingers (0.10-0.17 m up) around the grasp point, only with
  // the arm (points above z_max = 0.30 m are cut, as for any arm over the table).
  float hw = 0, hwo = 0;
  for (int row = 96; row <= 144; ++row)
    for (int col = 136; col <= 184; ++col) {
      hw = std::max(hw, with.heightmap.at(col, row));
      hwo = std::max(hwo, without.heightmap.at(col, row));
    }
  EXPECT_GT(hw, 0.09);
  EXPECT_LT(hwo, 0.001);
}

TEST(Observation, EnvironmentWithArmObservesTheGrasp) {
  EnvironmentOptions o;
  o.observe_with_arm = true;
  Environment env(o);
  env.reset(shipped("remove-obstacle"), 1);
  Action a;
  ASSERT_TRUE(env.oracle_action(&a));
  const StepResult r = env.step(a);
  EXPECT_EQ(r.info.pick, PrimitiveStatus::Ok);
  ASSERT_EQ(r.info.grasp_observation.images.size(), 3u);
  // At the grasp the hand stands above the object's top (about 3.6 cm) at the pick point.
  const FusedHeightmap& g = r.info.grasp_observation.heightmap;
  const int col = static_cast<int>(a.pick.x / g.resolution),
            row = static_cast<int>(a.pick.y / g.resolution);
  EXPECT_GT(g.at(col, row), 0.06);
  EXPECT_LT(r.observation.heightmap.at(col, row), 0.005);  // the arm went home, object moved
}

TEST(Observation, HeightmapPictureUsesThePlanRampAndHasAScale) {
  FusedHeightmap m;
  m.cols = 40;
  m.rows = 30;
  m.resolution = 0.0025;
  m.height.assign(40 * 30, 0.0f);
  m.height[5 * 40 + 7] = 0.012f;  // a ramp deck at (col 7, row 5)
  const Image im = render_heightmap_picture(m, 0.06, 2);
  ASSERT_GT(im.width, 80);  // picture plus the scale bar
  ASSERT_EQ(im.height, 60);
  auto px = [&](int x, int y) {
    const std::uint8_t* p = &im.rgb[(static_cast<std::size_t>(y) * im.width + x) * 3];
    return std::array<std::uint8_t, 3>{p[0], p[1], p[2]};
  };
  // +y up: row 5 is drawn at picture rows (29 - 5) * 2 .. +1.
  EXPECT_EQ(px(7 * 2, (29 - 5) * 2), height_ramp_color(0.012, 0.06));
  EXPECT_EQ(px(0, 0), height_ramp_color(0.0, 0.06));
  EXPECT_NE(height_ramp_color(0.012, 0.06), height_ramp_color(0.0, 0.06));
  // The bar runs from the ramp's bottom colour (0 mm) to its top (60 mm).
  const int bar_x = 40 * 2 + 4 * 2 + 2;
  EXPECT_EQ(px(bar_x, 60 - 6 * 2), height_ramp_color(0.0, 0.06));
  EXPECT_EQ(px(bar_x, 6 * 2), height_ramp_color(0.06, 0.06));
}

}  // namespace
}  // namespace ink
