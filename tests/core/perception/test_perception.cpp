#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/perception/camera.h"
#include "core/perception/depth_noise.h"
#include "core/perception/heightmap_fusion.h"
#include "core/perception/heightmap_io.h"
#include "core/perception/rasterizer.h"
#include "core/perception/rgbd_capture.h"
#include "core/perception/scene_mesh.h"
#include "core/terrain/terrain.h"
#include "core/util/error.h"
#include "tests/core/perception/test_scenes.h"

namespace ink {
namespace {

std::vector<RgbdImage> render_all(const Scene& s, const std::vector<Camera>& cams) {
  const TriangleMesh mesh = build_scene_mesh(s);
  Rasterizer rast;
  std::vector<RgbdImage> imgs;
  for (const auto& c : cams) imgs.push_back(rast.render(mesh, c));
  return imgs;
}

/// Pixels within `radius` px of a change of the topmost object in the exact terrain: there a
/// heightmap pixel straddles two surfaces and "highest point in the pixel" legitimately differs
/// from the terrain's pixel-centre value (documented occlusion/straddle borders).
std::vector<std::uint8_t> object_borders(const Terrain& t, int radius) {
  std::vector<std::uint8_t> edge(t.size(), 0), out(t.size(), 0);
  for (int r = 0; r < t.rows(); ++r)
    for (int c = 0; c < t.cols(); ++c)
      for (auto [dc, dr] : {std::pair{1, 0}, {0, 1}})
        if (t.contains(c + dc, r + dr) &&
            t.object[t.index(c, r)] != t.object[t.index(c + dc, r + dr)]) {
          edge[t.index(c, r)] = 1;
          edge[t.index(c + dc, r + dr)] = 1;
        }
  for (int r = 0; r < t.rows(); ++r)
    for (int c = 0; c < t.cols(); ++c) {
      if (!edge[t.index(c, r)]) continue;
      for (int dr = -radius; dr <= radius; ++dr)
        for (int dc = -radius; dc <= radius; ++dc)
          if (t.contains(c + dc, r + dr)) out[t.index(c + dc, r + dr)] = 1;
    }
  return out;
}

struct Stats {
  double median_top = 0;  // median |error| over object pixels (excluding borders)
  double within_3mm = 0;  // fraction of non-border pixels within 3 mm
  double max_interior = 0;
  double within_3mm_all = 0;  // the same over all pixels, borders included
  double border_fraction = 0;
};

Stats compare(const FusedHeightmap& m, const Terrain& t) {
  const auto border = object_borders(t, 2);
  std::vector<double> top;
  int n = 0, ok = 0, all_ok = 0;
  double mx = 0;
  for (int i = 0; i < t.size(); ++i) {
    if (border[i]) {
      all_ok += std::abs(m.height[i] - t.height[i]) <= 0.003;
      continue;
    }
    const double e = std::abs(m.height[i] - t.height[i]);
    all_ok += e <= 0.003;
    ++n;
    ok += e <= 0.003;
    mx = std::max(mx, e);
    if (t.object[i] >= 0) top.push_back(e);
  }
  std::sort(top.begin(), top.end());
  return {top.empty() ? 1.0 : top[top.size() / 2], static_cast<double>(ok) / n, mx,
          static_cast<double>(all_ok) / t.size(), 1.0 - static_cast<double>(n) / t.size()};
}

TEST(Camera, ProjectBackProjectRoundTrip) {
  for (const Camera& cam : default_rig_cameras()) {
    const Eigen::Vector3d p(0.31, 0.22, 0.04);
    double u, v, d;
    ASSERT_TRUE(cam.project(p, &u, &v, &d));
    EXPECT_GT(u, 0);
    EXPECT_LT(u, 640);
    EXPECT_GT(v, 0);
    EXPECT_LT(v, 480);
    EXPECT_LT((cam.back_project(u, v, d) - p).norm(), 1e-12);
  }
}

TEST(Camera, RigSeesWholeWorkspace) {
  // Every workspace corner projects inside every camera's image.
  for (const Camera& cam : default_rig_cameras())
    for (double x : {0.0, 0.8})
      for (double y : {0.0, 0.6}) {
        double u, v, d;
        ASSERT_TRUE(cam.project({x, y, 0}, &u, &v, &d)) << cam.name();
        EXPECT_TRUE(u >= 0 && u < 640 && v >= 0 && v < 480) << cam.name() << " " << x << "," << y;
      }
}

TEST(Rasterizer, DepthOfTablePlaneIsExact) {
  Scene s = make_empty_scene(false);
  s.electrodes.bars.clear();
  const Camera cam = default_rig_cameras()[0];
  const RgbdImage img = render_all(s, {cam})[0];
  int checked = 0;
  for (int v = 0; v < 480; v += 37)
    for (int u = 0; u < 640; u += 41) {
      const float d = img.depth[v * 640 + u];
      if (d <= 0) continue;
      const Eigen::Vector3d p = cam.back_project(u, v, d);
      if (p.x() < 0 || p.x() > 0.8 || p.y() < 0 || p.y() > 0.6) continue;
      EXPECT_NEAR(p.z(), 0.0, 2e-5);
      ++checked;
    }
  EXPECT_GT(checked, 50);
}

TEST(Rasterizer, SubPixelSliversKeepExactDepth) {
  // The 0.5 mm thick bars are sub-pixel slivers from every camera: every point seen on them
  // must lie on them (regression: float edge functions extrapolated their depth by 6 mm).
  const Scene s = make_empty_scene(false);
  const TriangleMesh mesh = build_static_mesh(s);
  int checked = 0;
  for (const Camera& cam : default_rig_cameras()) {
    const RgbdImage img = Rasterizer().render(mesh, cam);
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        const float d = img.depth[v * 640 + u];
        if (d <= 0) continue;
        const Eigen::Vector3d p = cam.back_project(u, v, d);
        if (p.x() < 0 || p.x() > 0.8 || p.y() < 0 || p.y() > 0.6) continue;
        ASSERT_GT(p.z(), -2e-5) << cam.name() << " " << u << "," << v;
        ASSERT_LT(p.z(), 0.0005 + 2e-5) << cam.name() << " " << u << "," << v;
        ++checked;
      }
  }
  EXPECT_GT(checked, 100000);
}

TEST(Rasterizer, NearerTriangleWins) {
  TriangleMesh m;
  const Color red{255, 0, 0}, blue{0, 0, 255};
  // Camera looking down from 1 m; two horizontal squares, the blue one higher, drawn first.
  auto square = [&](float z, Color c) {
    m.add_quad({0.3f, 0.2f, z}, {0.5f, 0.2f, z}, {0.5f, 0.4f, z}, {0.3f, 0.4f, z}, c);
  };
  square(0.05f, blue);
  square(0.0f, red);
  const Camera cam = Camera::look_at("top", d415_intrinsics(), {0.4, 0.3, 1.0}, {0.4, 0.3, 0.0});
  const RgbdImage img = Rasterizer().render(m, cam);
  const int i = 240 * 640 + 320;
  EXPECT_NEAR(img.depth[i], 0.95, 1e-5);
  EXPECT_GT(img.rgb[3 * i + 2], 200);
  EXPECT_EQ(img.rgb[3 * i], 0);
  EXPECT_EQ(img.depth[0], 0.0f);  // corner sees nothing
}

TEST(Fusion, SimulatedSceneMatchesExactTerrain) {
  const auto cams = default_rig_cameras();
  HeightmapFusion fusion(cams, Workspace{});
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Scene s = test::mixed_scene(seed);
    const Terrain t = build_terrain(s);
    const FusedHeightmap m = fusion.fuse(render_all(s, cams));
    ASSERT_EQ(m.cols, 320);
    ASSERT_EQ(m.rows, 240);
    const Stats st = compare(m, t);
    EXPECT_LT(st.median_top, 0.001) << "seed " << seed;
    EXPECT_GE(st.within_3mm, 0.98) << "seed " << seed;
    EXPECT_EQ(m.empty, 0) << "seed " << seed;
    std::printf(
        "seed %d: median top error %.3f mm, within 3 mm %.2f%% (%.2f%% incl. the %.2f%% "
        "border pixels), filled %d px, max interior error %.2f mm\n",
        static_cast<int>(seed), st.median_top * 1e3, st.within_3mm * 100, st.within_3mm_all * 100,
        st.border_fraction * 100, m.filled, st.max_interior * 1e3);
    // Colormap: the zone centre shows the zone colour, the table shows the table colour.
    int c, r;
    ASSERT_TRUE(t.to_pixel({s.zones[0].center.x, s.zones[0].center.y}, &c, &r));
    const std::uint8_t* px = &m.rgb[3 * t.index(c, r)];
    EXPECT_NEAR(px[0], s.zones[0].color.r, 10);
    EXPECT_NEAR(px[1], s.zones[0].color.g, 10);
    EXPECT_NEAR(px[2], s.zones[0].color.b, 10);
  }
}

TEST(Fusion, InkStrokeShowsInColormap) {
  const auto cams = default_rig_cameras();
  HeightmapFusion fusion(cams, Workspace{});
  const Scene s = test::mixed_scene(1);
  Scene no_ink = s;
  no_ink.strokes.clear();
  const FusedHeightmap a = fusion.fuse(render_all(s, cams));
  const FusedHeightmap b = fusion.fuse(render_all(no_ink, cams));
  const int i = static_cast<int>(0.32 / 0.0025) * 320 + static_cast<int>(0.20 / 0.0025);
  EXPECT_LT(a.rgb[3 * i], 40);
  EXPECT_GT(b.rgb[3 * i], 150);
}

TEST(Fusion, DepthNoiseKeepsTopsAndIsDeterministic) {
  const auto cams = default_rig_cameras();
  HeightmapFusion fusion(cams, Workspace{});
  const Scene s = test::mixed_scene(4);
  auto noisy = [&](std::uint64_t seed) {
    auto imgs = render_all(s, cams);
    for (std::size_t k = 0; k < imgs.size(); ++k)
      apply_depth_noise(DepthNoise{0.0002, 0.0008}, seed * 10 + k, &imgs[k]);
    return fusion.fuse(imgs);
  };
  const FusedHeightmap a = noisy(7), b = noisy(7), c = noisy(8);
  EXPECT_EQ(a.height, b.height);
  EXPECT_NE(a.height, c.height);
  // Max-of-points fusion is biased upwards by noise; the bias stays a few millimetres.
  const Terrain t = build_terrain(s);
  EXPECT_LT(compare(a, t).median_top, 0.003);
}

TEST(Fusion, TableLevelIsZeroWithoutNoiseAndShowsTheNoiseLift) {
  const auto cams = default_rig_cameras();
  HeightmapFusion fusion(cams, Workspace{});
  const Scene s = test::mixed_scene(4);
  auto imgs = render_all(s, cams);
  EXPECT_NEAR(table_level(fusion.fuse(imgs)), 0.0, 1e-4);
  for (std::size_t k = 0; k < imgs.size(); ++k)
    apply_depth_noise(DepthNoise{0.0002, 0.0008}, 70 + k, &imgs[k]);
  // Each pixel keeps the highest of several noisy points: the table reads about 1 mm high.
  const double level = table_level(fusion.fuse(imgs));
  std::printf("table level under D415-like noise: %.2f mm\n", level * 1e3);
  EXPECT_GT(level, 0.0008);
  EXPECT_LT(level, 0.002);
}

TEST(Capture, SaveLoadRoundTripFusesTheSame) {
  const auto cams = default_rig_cameras();
  const Scene s = test::mixed_scene(5);
  RgbdCapture cap{cams, render_all(s, cams)};
  const std::string dir = (std::filesystem::temp_directory_path() /
                           (std::to_string(::getpid()) + "_" + "ink_capture_test"))
                              .string();
  std::filesystem::remove_all(dir);
  save_capture(dir, cap);
  const RgbdCapture back = load_capture(dir);
  ASSERT_EQ(back.cameras.size(), 3u);
  // Sorted by name: front, left, right (the rig order).
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.cameras[i].name(), cams[i].name());
    EXPECT_LT((back.cameras[i].world_from_camera().matrix() - cams[i].world_from_camera().matrix())
                  .norm(),
              1e-9);
    EXPECT_EQ(back.images[i].rgb, cap.images[i].rgb);
  }
  HeightmapFusion direct(cams, Workspace{}), loaded(back.cameras, Workspace{});
  const FusedHeightmap a = direct.fuse(cap.images), b = loaded.fuse(back.images);
  double worst = 0;
  int big = 0;
  for (std::size_t i = 0; i < a.height.size(); ++i) {
    const double e = std::abs(a.height[i] - b.height[i]);
    worst = std::max(worst, e);
    big += e > 0.001;
  }
  // 0.1 mm depth quantisation moves points by < 0.1 mm; rarely a point changes pixel.
  EXPECT_LT(big, static_cast<int>(a.height.size() / 100));
  std::filesystem::remove_all(dir);
}

TEST(HeightPng, RawHeightsRoundTripIn0p1Millimetres) {
  const auto cams = default_rig_cameras();
  HeightmapFusion fusion(cams, Workspace{});
  const FusedHeightmap m = fusion.fuse(render_all(test::mixed_scene(2), cams));
  const std::string path =
      (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_ink_height.png"))
          .string();
  save_height_png16(path, m);
  int cols = 0, rows = 0;
  const std::vector<float> h = load_height_png16(path, &cols, &rows);
  ASSERT_EQ(cols, m.cols);
  ASSERT_EQ(rows, m.rows);
  double worst = 0, top = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    worst = std::max(worst, static_cast<double>(std::abs(h[i] - std::max(0.0f, m.height[i]))));
    top = std::max(top, static_cast<double>(h[i]));
  }
  EXPECT_LE(worst, 0.5 * kHeightPngScale + 1e-7);  // rounding to 0.1 mm, same orientation
  EXPECT_NEAR(top, 0.04, 0.002);                   // the 40 mm cuboid
  std::filesystem::remove(path);
  EXPECT_THROW(load_height_png16(path, &cols, &rows), Error);
}

TEST(Capture, BadCameraJsonNamesTheField) {
  try {
    camera_from_json(R"({"format":"inkstudio-camera","version":1,"width":640,"height":480,
      "fx":-1,"fy":600,"cx":320,"cy":240,"depth_scale":0.001,"world_from_camera":[]})",
                     "cam.json", nullptr);
    FAIL() << "expected ink::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "fx");
    EXPECT_EQ(std::string(e.what()), "cam.json:fx: must be > 0");
  }
  EXPECT_THROW(load_capture("/nonexistent/folder"), Error);
  // Text that is not JSON, or not clean UTF-8, is said in our words (no library text).
  auto message = [](const std::string& text) {
    try {
      camera_from_json(text, "cam.json", nullptr);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("{\"format\": "), "cam.json: parse error: the text ends inside the JSON");
  const std::string nul = message(std::string("{}\0{\"x\":1}", 10));
  EXPECT_EQ(nul.rfind("cam.json: ", 0), 0u) << nul;
  EXPECT_EQ(nul.find("json.exception"), std::string::npos) << nul;
  EXPECT_NE(nul.find("NUL"), std::string::npos) << nul;
}

}  // namespace
}  // namespace ink
