#include "core/sim/heightmap_picture.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/util/png.h"

namespace ink {
namespace {

/// 3 x 5 glyphs of the digits and "m", one row per 3 bits (most significant bit on the left).
const unsigned char* glyph(char ch) {
  static const unsigned char digits[10][5] = {
      {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
      {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
  static const unsigned char m[5] = {0, 5, 7, 5, 5};
  if (ch >= '0' && ch <= '9') return digits[ch - '0'];
  if (ch == 'm') return m;
  return nullptr;
}

void fill(Image& im, int x0, int y0, int w, int h, std::array<std::uint8_t, 3> c) {
  for (int y = std::max(0, y0); y < std::min(im.height, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(im.width, x0 + w); ++x)
      std::copy(c.begin(), c.end(), &im.rgb[(static_cast<std::size_t>(y) * im.width + x) * 3]);
}

/// Draws text with glyphs `px` pixels per dot, top-left at (x, y).
void text(Image& im, int x, int y, const std::string& s, int px, std::array<std::uint8_t, 3> c) {
  for (char ch : s) {
    if (const unsigned char* g = glyph(ch))
      for (int row = 0; row < 5; ++row)
        for (int col = 0; col < 3; ++col)
          if (g[row] & (4 >> col)) fill(im, x + col * px, y + row * px, px, px, c);
    x += 4 * px;
  }
}

}  // namespace

Image render_heightmap_picture(const FusedHeightmap& m, double max_height, int scale) {
  scale = std::max(1, scale);
  const int bar_w = 10 * scale, label_w = 18 * scale, margin = 4 * scale;
  Image im;
  im.width = m.cols * scale + margin + bar_w + label_w;
  im.height = m.rows * scale;
  im.rgb.assign(static_cast<std::size_t>(im.width) * im.height * 3, 255);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      fill(im, c * scale, (m.rows - 1 - r) * scale, scale, scale,
           height_ramp_color(m.at(c, r), max_height));
  // Colour bar: bottom = 0, top = max_height, between text margins.
  const int x0 = m.cols * scale + margin, top = 6 * scale, bottom = im.height - 6 * scale;
  const std::array<std::uint8_t, 3> black{0, 0, 0};
  for (int y = top; y <= bottom; ++y)
    fill(im, x0, y, bar_w, 1,
         height_ramp_color(max_height * (bottom - y) / std::max(1, bottom - top), max_height));
  const int ticks = static_cast<int>(std::floor(max_height / 0.010 + 1e-9));
  for (int k = 0; k <= ticks; ++k) {
    const int y = bottom - static_cast<int>(std::lround((bottom - top) * (0.010 * k / max_height)));
    fill(im, x0 + bar_w, y, 2 * scale, std::max(1, scale / 2), black);
    text(im, x0 + bar_w + 3 * scale, y - scale * 5 / 2, std::to_string(10 * k), scale, black);
  }
  text(im, x0, 0, "mm", scale, black);
  return im;
}

void write_heightmap_png(const std::string& path, const FusedHeightmap& m, double max_height,
                         int scale) {
  const Image im = render_heightmap_picture(m, max_height, scale);
  write_png_rgb8(path, im.width, im.height, im.rgb);
}

}  // namespace ink
