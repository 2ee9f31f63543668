#include "core/planning/plan_image.h"

#include <algorithm>
#include <cmath>

#include "core/util/png.h"

namespace ink {

namespace {

struct Rgb {
  double r, g, b;
};

Rgb mix(Rgb a, Rgb b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

// Height colour ramp (dark blue -> teal -> green -> yellow) over [0, 6 cm].
Rgb height_color(double h) {
  static const Rgb stops[] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  const double t = std::clamp(h / 0.06, 0.0, 1.0) * 4;
  const int k = std::min(3, static_cast<int>(t));
  return mix(stops[k], stops[k + 1], t - k);
}

void put(Image& im, int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= im.width || y >= im.height) return;
  std::uint8_t* p = &im.rgb[(static_cast<std::size_t>(y) * im.width + x) * 3];
  p[0] = static_cast<std::uint8_t>(std::clamp(c.r, 0.0, 255.0));
  p[1] = static_cast<std::uint8_t>(std::clamp(c.g, 0.0, 255.0));
  p[2] = static_cast<std::uint8_t>(std::clamp(c.b, 0.0, 255.0));
}

void disc(Image& im, double cx, double cy, double rad, Rgb c) {
  for (int y = static_cast<int>(cy - rad); y <= static_cast<int>(cy + rad) + 1; ++y)
    for (int x = static_cast<int>(cx - rad); x <= static_cast<int>(cx + rad) + 1; ++x)
      if ((x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy) <= rad * rad)
        put(im, x, y, c);
}

}  // namespace

std::array<std::uint8_t, 3> height_ramp_color(double h, double max_height) {
  const Rgb c = height_color(max_height > 0 ? h * (0.06 / max_height) : 0.0);
  return {static_cast<std::uint8_t>(std::lround(c.r)), static_cast<std::uint8_t>(std::lround(c.g)),
          static_cast<std::uint8_t>(std::lround(c.b))};
}

Image render_plan_image(const Scene& scene, const Terrain& t, const ScenePlan* plan, int scale) {
  scale = std::max(1, scale);
  Image im;
  im.width = t.cols() * scale;
  im.height = t.rows() * scale;
  im.rgb.assign(static_cast<std::size_t>(im.width) * im.height * 3, 0);
  for (int r = 0; r < t.rows(); ++r)
    for (int c = 0; c < t.cols(); ++c) {
      const int i = t.index(c, r);
      const double h = t.height[i];
      Rgb col{};
      switch (t.label[i]) {
        case Label::Table:
          col = {236, 232, 222};
          break;
        case Label::Obstacle:
          col = height_color(h);
          break;
        case Label::Ramp:
          col = mix({250, 200, 80}, {255, 240, 170}, std::clamp(h / 0.015, 0.0, 1.0));
          break;
        case Label::Forbidden:
          col = {140, 90, 50};
          break;
        case Label::Ink:
          col = {25, 25, 25};
          break;
        case Label::Electrode: {
          const Color ec = scene.electrodes.bars[t.electrode[i]].color;
          col = {double(ec.r), double(ec.g), double(ec.b)};
          break;
        }
        case Label::Waste:
          col = {185, 205, 240};
          break;
      }
      // Covered forbidden zones and covered ink show through as a tint.
      if (t.forbidden[i] && t.label[i] != Label::Forbidden) col = mix(col, {140, 90, 50}, 0.35);
      if (t.label[i] != Label::Ink && (!std::isnan(t.ink_z[0][i]) || !std::isnan(t.ink_z[1][i])))
        col = mix(col, {25, 25, 25}, 0.5);
      const int y0 = (t.rows() - 1 - r) * scale, x0 = c * scale;
      for (int dy = 0; dy < scale; ++dy)
        for (int dx = 0; dx < scale; ++dx) put(im, x0 + dx, y0 + dy, col);
    }
  if (plan) {
    const Rgb colors[2] = {{220, 30, 30}, {30, 90, 230}};
    const double px = scale / t.resolution();
    auto to_img = [&](const Vec3& p, double* x, double* y) {
      *x = p.x * px;
      *y = im.height - p.y * px;
    };
    for (int k = 0; k < 2; ++k) {
      const CircuitPlan& cp = plan->circuits[k];
      if (!cp.feasible || cp.path.empty()) continue;
      for (std::size_t j = 1; j < cp.path.size(); ++j) {
        double x0, y0, x1, y1;
        to_img(cp.path[j - 1], &x0, &y0);
        to_img(cp.path[j], &x1, &y1);
        const int steps = std::max(1, static_cast<int>(std::hypot(x1 - x0, y1 - y0) * 2));
        for (int s = 0; s <= steps; ++s) {
          const double u = double(s) / steps;
          disc(im, x0 + u * (x1 - x0), y0 + u * (y1 - y0), 0.6 * scale, colors[k]);
        }
      }
      double x, y;
      to_img(cp.path.front(), &x, &y);
      disc(im, x, y, 2.0 * scale, colors[k]);
      to_img(cp.path.back(), &x, &y);
      disc(im, x, y, 2.0 * scale, colors[k]);
    }
  }
  return im;
}

void write_plan_png(const std::string& path, const Scene& scene, const ScenePlan* plan, int scale) {
  const Terrain t = build_terrain(scene);
  const Image im = render_plan_image(scene, t, plan, scale);
  write_png_rgb8(path, im.width, im.height, im.rgb);
}

}  // namespace ink
