// The fast cost map, segment walk and ink painting against their plain definitions, on random
// scenes of odd sizes (the fast versions are vectorized, skip pixels and walk raw indices).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/planning/cost_map.h"
#include "core/planning/surface_path.h"
#include "core/scene/geometry2d.h"
#include "core/scene/task_generator.h"
#include "core/terrain/terrain.h"

namespace ink {
namespace {

/// A random scene on a cols x rows raster: boxes, a ramp, zones, and ink of circuit A at
/// random heights, so every rule of the cost map has work to do.
Scene random_scene(int cols, int rows, std::uint64_t seed) {
  SeededRng rng(seed);
  Scene s = make_empty_scene(false);
  s.workspace.size_x = cols * s.workspace.resolution;
  s.workspace.size_y = rows * s.workspace.resolution;
  const double w = s.workspace.size_x, h = s.workspace.size_y;
  for (int k = 0; k < 6; ++k) {
    Object o;
    o.id = "box" + std::to_string(k);
    o.kind = k % 3 == 2 ? ObjectKind::Prism : ObjectKind::Cuboid;
    o.pose = {rng.uniform(0, w), rng.uniform(0, h), rng.uniform(0, 3.2)};
    o.size = {rng.uniform(0.005, 0.08), rng.uniform(0.005, 0.08), rng.uniform(0.0005, 0.04)};
    s.objects.push_back(o);
  }
  s.objects.push_back(make_ramp("ramp", {rng.uniform(0, w), rng.uniform(0, h), rng.uniform(0, 3)},
                                0.06, 0.012, 0.05, 0.045));
  for (int k = 0; k < 3; ++k) {
    ForbiddenZone z;
    z.center = {rng.uniform(0, w), rng.uniform(0, h), rng.uniform(0, 3)};
    z.size = {rng.uniform(0.005, 0.1), rng.uniform(0.005, 0.1)};
    s.zones.push_back(z);
  }
  for (int k = 0; k < 2; ++k) {
    InkStroke st;
    st.circuit = CircuitId::A;
    for (int p = 0; p < 4; ++p)
      st.points.push_back({rng.uniform(0, w), rng.uniform(0, h), rng.uniform(0, 0.02)});
    s.strokes.push_back(st);
  }
  return s;
}

const int kSizes[][2] = {{1, 9}, {9, 1}, {7, 5}, {37, 23}, {64, 48}, {321, 239}};

TEST(Definitions, SquaredDistanceTransformIsTheNearestBlockedCentre) {
  SeededRng rng(3);
  for (const auto& size : kSizes)
    for (double density : {0.0, 0.002, 0.05, 0.5}) {
      const int cols = size[0], rows = size[1], n = cols * rows;
      if (n > 4000) continue;  // (the brute force is quadratic)
      std::vector<std::uint8_t> blocked(n);
      for (auto& b : blocked) b = rng.uniform(0, 1) < density;
      std::vector<double> d2;
      squared_distance_to_blocked(blocked.data(), cols, rows, &d2);
      int mismatches = 0;
      for (int i = 0; i < n; ++i) {
        double best = std::numeric_limits<double>::infinity();
        for (int j = 0; j < n; ++j)
          if (blocked[j]) {
            const double dc = i % cols - j % cols, dr = i / cols - j / cols;
            best = std::min(best, dc * dc + dr * dr);
          }
        mismatches += d2[i] != best;
      }
      EXPECT_EQ(mismatches, 0) << cols << "x" << rows << " density " << density;
    }
}

TEST(Definitions, BothClearanceMethodsKeepEveryFreePixelClearOfEveryBlockedOne) {
  SeededRng rng(4);
  for (const auto& size : kSizes)
    for (double density : {0.0, 0.01, 0.2})
      for (double rad : {0.0, 1.0, 2.0, 2.7071, 6.5}) {
        const int cols = size[0], rows = size[1], n = cols * rows;
        if (n > 4000) continue;  // (the brute force is quadratic)
        std::vector<std::uint8_t> blocked(n), discs(n), edt(n);
        for (auto& b : blocked) b = rng.uniform(0, 1) < density;
        const double need = rad * rad - 1e-6;
        keep_clear(blocked.data(), cols, rows, need, ClearanceMethod::Discs, discs.data());
        keep_clear(blocked.data(), cols, rows, need, ClearanceMethod::DistanceTransform,
                   edt.data());
        int mismatches = 0;
        for (int i = 0; i < n; ++i) {
          bool free = !blocked[i];
          for (int j = 0; j < n && free; ++j) {
            const double dc = i % cols - j % cols, dr = i / cols - j / cols;
            if (blocked[j] && dc * dc + dr * dr < need) free = false;
          }
          mismatches += (discs[i] != 0) != free;
          mismatches += (edt[i] != 0) != free;
        }
        EXPECT_EQ(mismatches, 0) << cols << "x" << rows << " radius " << rad;
      }
}

TEST(Definitions, CostMapFreeAndFlatMatchTheRules) {
  for (const auto& size : kSizes)
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      Scene s = random_scene(size[0], size[1], seed);
      if (seed == 4) s.planner.clearance_margin = 0.03;  // 13 px: a wide band
      const Terrain t = build_terrain(s);
      const int cols = t.cols(), rows = t.rows();
      ASSERT_EQ(cols, size[0]);
      ASSERT_EQ(rows, size[1]);
      const double res = t.resolution();
      const PlannerParams& pp = s.planner;
      for (CircuitId circuit : {CircuitId::B}) {  // B: A's ink is the foreign one
        const CostMap m(s, t, circuit);
        const Polarity own = circuit_polarity(circuit);
        std::vector<char> blocked(t.size(), 0), flat(t.size(), 1);
        for (int r = 0; r < rows; ++r)
          for (int c = 0; c < cols; ++c) {
            const int i = t.index(c, r);
            for (int dr = -1; dr <= 1; ++dr)
              for (int dc = -1; dc <= 1; ++dc) {
                if (!t.contains(c + dc, r + dr) || (dc == 0 && dr == 0)) continue;
                const float dh = std::fabs(t.height[t.index(c + dc, r + dr)] - t.height[i]);
                const float limit = static_cast<float>(pp.max_slope * res *
                                                       (dc != 0 && dr != 0 ? std::sqrt(2.0) : 1.0));
                if (dh != 0) flat[i] = 0;
                if (dh > limit) blocked[i] = 1;
              }
            const int e = t.electrode[i];
            if (e >= 0 && s.electrodes.bars[e].polarity != own) blocked[i] = 1;
            const float insul = static_cast<float>(pp.insulation_height);
            if (t.forbidden[i] && !(t.object[i] >= 0 && t.height[i] >= insul)) blocked[i] = 1;
            const float iz = t.ink_z[0][i];
            if (!std::isnan(iz) && t.height[i] - iz < insul) blocked[i] = 1;
          }
        // Free: not blocked, the centre at least the clearance from every edge of the real
        // geometry and from the table's edge; near() and tight() as their radii say.
        ASSERT_TRUE(m.exact()) << cols << "x" << rows << " seed " << seed;
        int mismatches = 0, free_count = 0, distance_errors = 0, unexplained = 0;
        for (int r = 0; r < rows; ++r)
          for (int c = 0; c < cols; ++c) {
            const int i = t.index(c, r);
            const Vec2 p = t.center(c, r);
            double d = std::numeric_limits<double>::infinity();
            for (const Segment2& e : m.edges()) d = std::min(d, distance_to_segment(p, e.a, e.b));
            distance_errors += m.near(i) != (d < m.near_radius());
            distance_errors += m.tight(i) != (d < m.tight_radius());
            bool free = !blocked[i] && d >= m.clearance();
            const double edge =
                (std::min(std::min(c, cols - 1 - c), std::min(r, rows - 1 - r)) + 0.5) * res;
            if (edge < m.clearance() - 1e-9) free = false;
            mismatches += (free != m.free(i)) + ((flat[i] != 0) != m.flat(i));
            free_count += free;
            // The edges explain the raster: a blocked pixel beside an unblocked one has an edge
            // within a pixel diagonal of its centre.
            bool border = false;
            for (int k = 0; k < 4; ++k) {
              const int cc = c + (k == 0) - (k == 1), rr = r + (k == 2) - (k == 3);
              border = border || (t.contains(cc, rr) && !blocked[t.index(cc, rr)]);
            }
            if (blocked[i] && border && d > res * std::sqrt(2.0) + 1e-9) ++unexplained;
          }
        EXPECT_EQ(distance_errors, 0) << cols << "x" << rows << " seed " << seed;
        EXPECT_EQ(unexplained, 0) << cols << "x" << rows << " seed " << seed;
        EXPECT_EQ(mismatches, 0) << cols << "x" << rows << " seed " << seed;
        if (cols > (seed == 4 ? 100 : 30)) {
          EXPECT_GT(free_count, 0);
        }
      }
    }
}

TEST(Definitions, SegmentFreeIsTheSupercoverPassedAndTheExactClearanceKept) {
  for (const auto& size : kSizes) {
    const Scene s = random_scene(size[0], size[1], 11);
    const Terrain t = build_terrain(s);
    const CostMap m(s, t, CircuitId::B);
    SeededRng rng(5);
    int free_segments = 0;
    for (int k = 0; k < 400; ++k) {
      const int a = rng.index(t.size()), b = rng.index(t.size());
      std::vector<int> pixels{a};
      segment_pixels(m, a, b, &pixels);
      // Free: a is free, every pixel on the way is free and clear of the edges all over its
      // square, or near an edge (free or not); where one is near, the segment keeps the
      // clearance from every edge (brute force over all of them).
      bool all_free = m.free(a), all_flat = true, near = false;
      for (int p : pixels) {
        all_free = all_free && (m.free(p) || m.near(p));
        near = near || m.near(p);
        all_flat = all_flat && m.flat(p);
      }
      if (all_free && near) {
        const Vec2 pa = t.center(a % t.cols(), a / t.cols()),
                   pb = t.center(b % t.cols(), b / t.cols());
        for (const Segment2& e : m.edges())
          all_free = all_free && segment_distance(pa, pb, e.a, e.b) >= m.clearance() - 1e-9;
      }
      double len = -1;
      ASSERT_EQ(segment_free(m, a, b, &len), all_free) << a << " " << b;
      if (!all_free) continue;
      ++free_segments;
      const int cols = t.cols();
      const double planar = std::hypot((b % cols - a % cols) * t.resolution(),
                                       (b / cols - a / cols) * t.resolution());
      if (all_flat)
        EXPECT_EQ(len, planar);
      else
        EXPECT_GE(len, euclid3(m, a, b) * (1 - 1e-12));
    }
    if (size[0] > 100) {  // (small maps are mostly covered by the random boxes)
      EXPECT_GT(free_segments, 20);
    }
  }
}

TEST(Definitions, PaintInkMarksEveryPixelWithinHalfAWidthOfTheStroke) {
  for (const auto& size : kSizes) {
    const Scene s = random_scene(size[0], size[1], 21);
    Terrain t = build_terrain(s);
    const Terrain before = t;
    SeededRng rng(9);
    InkStroke st;
    st.circuit = CircuitId::B;
    st.width = 0.006;
    for (int p = 0; p < 6; ++p)
      st.points.push_back({rng.uniform(-0.01, s.workspace.size_x + 0.01),
                           rng.uniform(-0.01, s.workspace.size_y + 0.01), rng.uniform(0, 0.03)});
    st.points.push_back(st.points.back());  // a zero-length segment too
    paint_ink(t, st);
    // The definition: every pixel centre within width / 2 of a segment, z interpolated at the
    // nearest point, the highest segment winning; a label of ink where it lies on top.
    std::vector<float> z(t.size(), std::numeric_limits<float>::quiet_NaN());
    std::vector<Label> label = before.label;
    const double hw = st.width / 2;
    for (std::size_t k = 0; k + 1 < st.points.size(); ++k) {
      const Vec3 a = st.points[k], b = st.points[k + 1];
      const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
      for (int r = 0; r < t.rows(); ++r)
        for (int c = 0; c < t.cols(); ++c) {
          const Vec2 p = t.center(c, r);
          double u = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;
          u = std::clamp(u, 0.0, 1.0);
          if (std::hypot(p.x - (a.x + u * dx), p.y - (a.y + u * dy)) > hw) continue;
          const int i = t.index(c, r);
          const float zi = static_cast<float>(a.z + u * (b.z - a.z));
          if (std::isnan(z[i]) || zi > z[i]) z[i] = zi;
          if (zi >= t.height[i] - 0.003f) label[i] = Label::Ink;
        }
    }
    int mismatches = 0, painted = 0;
    for (int i = 0; i < t.size(); ++i) {
      const float got = t.ink_z[1][i];
      mismatches += !(std::isnan(got) ? std::isnan(z[i]) : got == z[i]);
      mismatches += t.label[i] != label[i];
      painted += !std::isnan(got);
    }
    EXPECT_EQ(mismatches, 0) << size[0] << "x" << size[1];
    if (size[0] > 30) {
      EXPECT_GT(painted, 0);
    }
  }
}

}  // namespace
}  // namespace ink
