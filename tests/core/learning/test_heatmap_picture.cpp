// Heatmap pictures and readings (core/learning/heatmap_picture.h): the three scales and their
// inverse, heat over the colormap (+y up), the inkctl overview, the query crop's rotation,
// the most probable pixels and ranks. Plain C++, no network.
#include <gtest/gtest.h>

#include <cmath>

#include "core/learning/heatmap_picture.h"

namespace ink {
namespace {

/// A cols x rows colormap with the colour (10 c, 5 r, 100) at pixel (c, r).
FusedHeightmap gradient(int cols, int rows) {
  FusedHeightmap m;
  m.cols = cols, m.rows = rows, m.resolution = 0.01;
  m.height.assign(static_cast<std::size_t>(cols) * rows, 0.f);
  m.rgb.resize(3u * cols * rows);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = (static_cast<std::size_t>(r) * cols + c) * 3;
      m.rgb[i] = static_cast<std::uint8_t>(10 * c), m.rgb[i + 1] = static_cast<std::uint8_t>(5 * r);
      m.rgb[i + 2] = 100;
    }
  return m;
}

Heatmap map_of(int cols, int rows, const std::vector<float>& p) {
  return Heatmap{cols, rows, p};
}

TEST(HeatmapImage, ScalesAndTheirInverse) {
  for (HeatScale s : {HeatScale::Linear, HeatScale::Sqrt, HeatScale::Log}) {
    EXPECT_DOUBLE_EQ(heat_level(0.2, 0.2, s), 1.0) << to_string(s);
    for (double t : {0.25, 0.5, 0.75})
      EXPECT_NEAR(heat_level(heat_probability(t, 0.2, s), 0.2, s), t, 1e-6) << to_string(s);
  }
  EXPECT_NEAR(heat_level(0.05, 0.2, HeatScale::Linear), 0.25, 1e-7);
  EXPECT_NEAR(heat_level(0.05, 0.2, HeatScale::Sqrt), 0.5, 1e-7);
  EXPECT_NEAR(heat_level(0.02, 0.2, HeatScale::Log), 0.75, 1e-6);  // one decade below
  EXPECT_EQ(heat_level(0.2e-5, 0.2, HeatScale::Log), 0.0);         // five decades: clamped
  EXPECT_EQ(heat_level(0, 0.2, HeatScale::Log), 0.0);
  std::uint8_t c[3];
  heat_color(0, c);
  EXPECT_EQ(c[0] + c[1] + c[2], 0);
  heat_color(1, c);
  EXPECT_EQ(c[0] & c[1] & c[2], 255);
  heat_color(0.5, c);  // red full, green half, no blue
  EXPECT_EQ(c[0], 255);
  EXPECT_EQ(c[2], 0);
}

TEST(HeatmapImage, HeatOverTheColormapHasYUp) {
  const FusedHeightmap obs = gradient(8, 6);
  const Heatmap m = map_of(4, 3, std::vector<float>(12, 0.f));
  const RgbImage plain = heat_over_colormap(obs, m, 1, HeatScale::Linear, 0);
  ASSERT_EQ(plain.width, 8);
  ASSERT_EQ(plain.height, 6);
  // Picture row 0 is the top: the map's last row (largest y).
  EXPECT_EQ(plain.at(3, 0)[0], 30);
  EXPECT_EQ(plain.at(3, 0)[1], 25);
  EXPECT_EQ(plain.at(3, 5)[1], 0);
  Heatmap hot = m;
  hot.p[1 * 4 + 2] = 1;  // map pixel (2, 1) covers picture columns 4-5 and map rows 2-3
  const RgbImage full = heat_over_colormap(obs, hot, 1, HeatScale::Linear, 1);
  EXPECT_EQ(full.at(4, 6 - 1 - 2)[2], 255);  // white
  EXPECT_EQ(full.at(5, 6 - 1 - 3)[2], 255);
  EXPECT_EQ(full.at(3, 6 - 1 - 2)[0], 0);  // black next to it
  // Thumbnails at the map's resolution: one picture pixel per map pixel, still +y up.
  const RgbImage thumb = heat_over_colormap(obs, hot, 1, HeatScale::Linear, 1, 2);
  ASSERT_EQ(thumb.width, 4);
  ASSERT_EQ(thumb.height, 3);
  EXPECT_EQ(thumb.at(2, 3 - 1 - 1)[2], 255);
  const RgbImage half = heat_over_colormap(obs, m, 1, HeatScale::Linear, 0.5, 2);
  EXPECT_EQ(half.at(3, 0)[0], (128 * 60 + 127) / 255);  // the block (6, 4)'s colour, halved
}

TEST(HeatmapImage, OverviewMarksBothArgmaxes) {
  const FusedHeightmap obs = gradient(16, 12);
  PolicyOutput out;
  out.pick = map_of(16, 12, std::vector<float>(16 * 12, 1.f / 192));
  out.pick_pixel = {5, 4};
  for (int b = 0; b < 8; ++b) out.place.push_back(map_of(16, 12, std::vector<float>(192, 0.f)));
  out.place_bin = 6;
  out.place_pixel = {9, 2};
  out.place[6].p[2 * 16 + 9] = 1;
  const RgbImage img = heatmaps_overview(obs, out);
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48 + 2 * 12);
  auto cyan = [&](int x, int y) {
    const std::uint8_t* p = img.at(x, y);
    return p[0] == 0 && p[1] == 255 && p[2] == 255;
  };
  EXPECT_TRUE(cyan(5 * 4, 48 - 1 - 4 * 4));  // pick map zoomed 4x, +y up
  // Bin 6 is the third of the second row of small multiples.
  EXPECT_TRUE(cyan(2 * 16 + 9 + 3, 48 + 12 + (12 - 1 - 2)));
  EXPECT_FALSE(cyan(2 * 16 + 9 + 3, 48 + (12 - 1 - 2)));  // nothing in bin 2
}

TEST(HeatmapImage, QueryCropTurnsLikeTheTransport) {
  FusedHeightmap obs = gradient(20, 20);
  const Pixel pick{10, 10};
  auto paint = [&](int c, int r) {
    std::uint8_t* p = &obs.rgb[(static_cast<std::size_t>(r) * obs.cols + c) * 3];
    p[0] = 255, p[1] = 0, p[2] = 0;
  };
  paint(11, 10);  // one pixel to the right of the pick (+x)
  const int crop = 8, h = crop / 2;
  auto red = [&](const RgbImage& im, int dx, int dy) {  // crop pixel at d from the pick, +y up
    const std::uint8_t* p = im.at(h + dx, crop - 1 - (h + dy));
    return p[0] == 255 && p[1] == 0 && p[2] == 0;
  };
  const RgbImage straight = query_crop(obs, 1, pick, crop, 0);
  EXPECT_TRUE(red(straight, 1, 0));
  // Bin angle +90 degrees: the crop pixel at d samples pick + R(-90) d, so what lies at +x
  // shows at +y (the neighbourhood turned counter-clockwise).
  const RgbImage turned = query_crop(obs, 1, pick, crop, M_PI / 2);
  EXPECT_TRUE(red(turned, 0, 1));
  EXPECT_FALSE(red(turned, 1, 0));
  // Downsampled: the learning-image pixel is the block's average colour.
  const RgbImage coarse = query_crop(gradient(20, 20), 2, {5, 5}, 4, 0);
  EXPECT_EQ(coarse.at(2, 4 - 1 - 2)[0], (100 + 110) / 2);
}

TEST(HeatmapImage, TopPixelsAndRanks) {
  const Heatmap a = map_of(3, 2, {0.1f, 0.3f, 0.05f, 0.2f, 0.0f, 0.15f});
  const auto top = top_pixels(a, 3);
  ASSERT_EQ(top.size(), 3u);
  EXPECT_EQ(top[0].pixel.col, 1);
  EXPECT_EQ(top[0].pixel.row, 0);
  EXPECT_EQ(top[1].pixel.col, 0);
  EXPECT_EQ(top[1].pixel.row, 1);
  EXPECT_FLOAT_EQ(top[2].p, 0.15f);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(heat_rank(a, top[i].pixel), i + 1);
  EXPECT_EQ(heat_rank(a, {1, 1}), 6);
  const Heatmap b = map_of(3, 2, {0.0f, 0.0f, 0.25f, 0.0f, 0.0f, 0.0f});
  const auto both = top_pixels(std::vector<Heatmap>{a, b}, 2);
  EXPECT_EQ(both[0].map, 0);
  EXPECT_EQ(both[1].map, 1);
  EXPECT_EQ(both[1].pixel.col, 2);
  EXPECT_EQ(heat_rank(std::vector<Heatmap>{a, b}, 1, {2, 0}), 2);
  EXPECT_FLOAT_EQ(heat_max(std::vector<Heatmap>{a, b}), 0.3f);
}

TEST(HeatmapImage, TopPeaksNameSeparateBlobsNotNeighboursOfOne) {
  // Three Gaussian blobs of falling height on a 120 x 80 map.
  Heatmap m;
  m.cols = 120;
  m.rows = 80;
  m.p.assign(std::size_t(m.cols * m.rows), 0.0f);
  const int centres[3][2] = {{30, 20}, {80, 50}, {100, 10}};
  const float heights[3] = {1.0f, 0.6f, 0.3f};
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      for (int b = 0; b < 3; ++b) {
        const double dc = c - centres[b][0], dr = r - centres[b][1];
        m.p[std::size_t(r * m.cols + c)] += heights[b] * float(std::exp(-(dc * dc + dr * dr) / 18));
      }
  // The plain top 3 are the first blob's centre and two of its neighbours...
  const auto plain = top_pixels(m, 3);
  for (const auto& t : plain) EXPECT_LE(std::hypot(t.pixel.col - 30, t.pixel.row - 20), 1.5);
  // ...the peaks are the three centres, best first, with their values.
  const auto peaks = top_peaks(m, 3, 8);
  ASSERT_EQ(peaks.size(), 3u);
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(peaks[b].pixel.col, centres[b][0]) << b;
    EXPECT_EQ(peaks[b].pixel.row, centres[b][1]) << b;
    EXPECT_NEAR(peaks[b].p, m.at(centres[b][0], centres[b][1]), 1e-7);
  }
  // Asking for more than there are blobs fills with the best pixels 8 px from all others.
  const auto five = top_peaks(m, 5, 8);
  ASSERT_EQ(five.size(), 5u);
  for (std::size_t i = 0; i < five.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE(
          std::hypot(five[i].pixel.col - five[j].pixel.col, five[i].pixel.row - five[j].pixel.row),
          8.0);
  EXPECT_TRUE(top_peaks(m, 0, 8).empty());
  // A pixel of probability 0 is no pick (a trained softmax underflows to 0 far from its peaks):
  // with two non-zero pixels, five peaks asked for are those two.
  m.p.assign(m.p.size(), 0.0f);
  m.p[std::size_t(20 * m.cols + 30)] = 0.9f;
  m.p[std::size_t(50 * m.cols + 80)] = 0.1f;
  const auto two = top_peaks(m, 5, 8);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].pixel.col, 80);
  EXPECT_EQ(two[1].pixel.row, 50);
}

}  // namespace
}  // namespace ink
