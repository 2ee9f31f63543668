#include "core/learning/heatmap_picture.h"

#include <algorithm>
#include <cmath>

#include "core/util/png.h"

namespace ink {
namespace {

/// Sets the pixel to cyan where a 7-pixel cross centred on `mark` passes (map pixels).
bool on_cross(int col, int row, Pixel mark) {
  return (row == mark.row && std::abs(col - mark.col) <= 3) ||
         (col == mark.col && std::abs(row - mark.row) <= 3);
}

std::vector<RankedPixel> top_of(const Heatmap* const* maps, int count, int n) {
  std::vector<RankedPixel> best;
  if (n <= 0) return best;
  for (int m = 0; m < count; ++m) {
    const Heatmap& h = *maps[m];
    for (std::size_t i = 0; i < h.p.size(); ++i) {
      const float v = h.p[i];
      if (static_cast<int>(best.size()) == n && v <= best.back().p) continue;
      RankedPixel r{m, {static_cast<int>(i % h.cols), static_cast<int>(i / h.cols)}, v};
      auto at =
          std::find_if(best.begin(), best.end(), [v](const RankedPixel& b) { return v > b.p; });
      best.insert(at, r);
      if (static_cast<int>(best.size()) > n) best.pop_back();
    }
  }
  return best;
}

long rank_of(const Heatmap* const* maps, int count, int map, Pixel p) {
  const float v = maps[map]->at(p.col, p.row);
  long larger = 0;
  for (int m = 0; m < count; ++m)
    for (float q : maps[m]->p) larger += q > v;
  return larger + 1;
}

std::vector<const Heatmap*> pointers(const std::vector<Heatmap>& maps) {
  std::vector<const Heatmap*> out;
  for (const auto& m : maps) out.push_back(&m);
  return out;
}

}  // namespace

double heat_level(double p, double max, HeatScale scale) {
  // The ratio in float, as the maps are: pictures stay byte-identical to the ones written
  // before this function existed (float p / max, float sqrt).
  const float r = max > 0 ? std::clamp(static_cast<float>(p / max), 0.f, 1.f) : 0.f;
  switch (scale) {
    case HeatScale::Linear:
      return r;
    case HeatScale::Sqrt:
      return std::sqrt(r);
    case HeatScale::Log:
      return r > 0 ? std::max(0.0, 1 + std::log10(r) / kHeatDecades) : 0.0;
  }
  return r;
}

double heat_probability(double level, double max, HeatScale scale) {
  level = std::clamp(level, 0.0, 1.0);
  switch (scale) {
    case HeatScale::Linear:
      return level * max;
    case HeatScale::Sqrt:
      return level * level * max;
    case HeatScale::Log:
      return max * std::pow(10.0, (level - 1) * kHeatDecades);
  }
  return level * max;
}

const char* to_string(HeatScale s) {
  return s == HeatScale::Linear ? "linear" : s == HeatScale::Sqrt ? "sqrt" : "log";
}

float heat_max(const Heatmap& m) {
  float mx = 1e-12f;
  for (float v : m.p) mx = std::max(mx, v);
  return mx;
}

float heat_max(const std::vector<Heatmap>& maps) {
  float mx = 1e-12f;
  for (const auto& m : maps) mx = std::max(mx, heat_max(m));
  return mx;
}

RgbImage heat_over_colormap(const FusedHeightmap& obs, const Heatmap& m, float max, HeatScale scale,
                            double opacity, int step) {
  step = std::max(1, step);
  RgbImage img(obs.cols / step, obs.rows / step);
  const int s =
      m.cols > 0 ? std::max(1, obs.cols / m.cols) : 1;  // observation pixels per map pixel
  const int a = static_cast<int>(std::lround(255 * std::clamp(opacity, 0.0, 1.0)));
  // The heat colour of each map pixel once, then an integer blend per picture pixel.
  std::vector<std::uint8_t> heat(static_cast<std::size_t>(m.cols) * m.rows * 3, 0);
  for (std::size_t i = 0; i < m.p.size(); ++i)
    heat_color(heat_level(m.p[i], max, scale), &heat[3 * i]);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const int r = y * step, c = x * step;  // the block's first observation pixel
      const std::uint8_t* src = &obs.rgb[(static_cast<std::size_t>(r) * obs.cols + c) * 3];
      const int mc = c / s, mr = r / s;
      const std::uint8_t* h = mc < m.cols && mr < m.rows
                                  ? &heat[(static_cast<std::size_t>(mr) * m.cols + mc) * 3]
                                  : nullptr;
      std::uint8_t* d = img.at(x, img.height - 1 - y);
      for (int q = 0; q < 3; ++q)
        d[q] = static_cast<std::uint8_t>(((255 - a) * src[q] + a * (h ? h[q] : 0) + 127) / 255);
    }
  return img;
}

RgbImage heatmaps_overview(const FusedHeightmap& obs, const PolicyOutput& out) {
  const int w = out.pick.cols, h = out.pick.rows, k = static_cast<int>(out.place.size());
  const int per_row = 4, small_rows = (k + per_row - 1) / per_row;
  RgbImage img(w * per_row, h * per_row + small_rows * h);  // big pick map on top
  const int scale = obs.cols / w;
  auto draw_map = [&](const Heatmap& m, int ox, int oy, int zoom, Pixel mark, bool colour) {
    const float mx = heat_max(m);
    for (int r = 0; r < m.rows * zoom; ++r)
      for (int c = 0; c < m.cols * zoom; ++c) {
        const int mr = r / zoom, mc = c / zoom;
        std::uint8_t* d = img.at(ox + c, oy + (m.rows * zoom - 1 - r));
        heat_color(heat_level(m.at(mc, mr), mx, HeatScale::Sqrt), d);
        if (colour) {
          const std::size_t i = static_cast<std::size_t>(mr * scale) * obs.cols + mc * scale;
          for (int q = 0; q < 3; ++q)
            d[q] = static_cast<std::uint8_t>(std::min(255, d[q] + obs.rgb[3 * i + q] / 3));
        }
        if (on_cross(mc, mr, mark)) d[0] = 0, d[1] = 255, d[2] = 255;
      }
  };
  draw_map(out.pick, 0, 0, per_row, out.pick_pixel, true);
  for (int b = 0; b < k; ++b)
    draw_map(out.place[b], (b % per_row) * w, h * per_row + (b / per_row) * h, 1,
             b == out.place_bin ? out.place_pixel : Pixel{-100, -100}, false);
  return img;
}

void write_heatmaps_png(const std::string& file, const FusedHeightmap& obs,
                        const PolicyOutput& out) {
  const RgbImage img = heatmaps_overview(obs, out);
  write_png_rgb8(file, img.width, img.height, img.rgb);
}

RgbImage query_crop(const FusedHeightmap& obs, int downsample, Pixel pick, int crop, double angle) {
  const int s = std::max(1, downsample);
  const int cols = obs.cols / s, rows = obs.rows / s, h = crop / 2;
  const double ca = std::cos(angle), sa = std::sin(angle);
  RgbImage img(crop, crop);
  for (int u = 0; u < crop; ++u)      // crop row (y)
    for (int v = 0; v < crop; ++v) {  // crop column (x)
      // The source point of crop pixel (v, u) is pick + R(-angle) (v - h, u - h), as in the
      // transport's rotated crops (bin 0: an exact copy).
      const double dx = v - h, dy = u - h;
      const int sc = static_cast<int>(std::lround(pick.col + ca * dx + sa * dy));
      const int sr = static_cast<int>(std::lround(pick.row - sa * dx + ca * dy));
      std::uint8_t* d = img.at(v, crop - 1 - u);
      if (sc < 0 || sr < 0 || sc >= cols || sr >= rows) continue;
      int acc[3] = {0, 0, 0};
      for (int dr = 0; dr < s; ++dr)
        for (int dc = 0; dc < s; ++dc) {
          const std::size_t i =
              (static_cast<std::size_t>(sr * s + dr) * obs.cols + sc * s + dc) * 3;
          for (int q = 0; q < 3; ++q) acc[q] += obs.rgb[i + q];
        }
      for (int q = 0; q < 3; ++q) d[q] = static_cast<std::uint8_t>(acc[q] / (s * s));
    }
  return img;
}

std::vector<RankedPixel> top_pixels(const std::vector<Heatmap>& maps, int n) {
  const auto p = pointers(maps);
  return top_of(p.data(), static_cast<int>(p.size()), n);
}

std::vector<RankedPixel> top_pixels(const Heatmap& m, int n) {
  const Heatmap* p = &m;
  return top_of(&p, 1, n);
}

std::vector<RankedPixel> top_peaks(const Heatmap& m, int n, double min_distance) {
  std::vector<RankedPixel> kept;
  if (n <= 0 || m.p.empty()) return kept;
  std::vector<int> order(m.p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  // Best first; ties by index, as top_pixels().
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return m.p[a] > m.p[b]; });
  const double d2 = min_distance * min_distance;
  for (int i : order) {
    if (!(m.p[static_cast<std::size_t>(i)] > 0)) break;  // probability 0 (underflow): no pick
    const Pixel q{i % m.cols, i / m.cols};
    const bool apart = std::all_of(kept.begin(), kept.end(), [&](const RankedPixel& k) {
      const double dc = k.pixel.col - q.col, dr = k.pixel.row - q.row;
      return dc * dc + dr * dr >= d2;
    });
    if (!apart) continue;
    kept.push_back({0, q, m.p[static_cast<std::size_t>(i)]});
    if (static_cast<int>(kept.size()) == n) break;
  }
  return kept;
}

long heat_rank(const std::vector<Heatmap>& maps, int map, Pixel p) {
  const auto ps = pointers(maps);
  return rank_of(ps.data(), static_cast<int>(ps.size()), map, p);
}

long heat_rank(const Heatmap& m, Pixel p) {
  const Heatmap* ps = &m;
  return rank_of(&ps, 1, 0, p);
}

}  // namespace ink
