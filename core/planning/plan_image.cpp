#include "core/planning/plan_image.h"

#include <algorithm>
#include <cmath>

#include "core/util/png.h"

namespace ink {

namespace {

void put(Image& im, int x, int y, const Rgb8& c) {
  if (x < 0 || y < 0 || x >= im.width || y >= im.height) return;
  std::uint8_t* p = &im.rgb[(static_cast<std::size_t>(y) * im.width + x) * 3];
  p[0] = c[0], p[1] = c[1], p[2] = c[2];
}

void disc(Image& im, double cx, double cy, double rad, const Rgb8& c) {
  for (int y = static_cast<int>(cy - rad); y <= static_cast<int>(cy + rad) + 1; ++y)
    for (int x = static_cast<int>(cx - rad); x <= static_cast<int>(cx + rad) + 1; ++x)
      if ((x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy) <= rad * rad)
        put(im, x, y, c);
}

}  // namespace

Image render_plan_image(const Scene& scene, const Terrain& t, const ScenePlan* plan, int scale) {
  scale = std::max(1, scale);
  Image im;
  im.width = t.cols() * scale;
  im.height = t.rows() * scale;
  im.rgb.assign(static_cast<std::size_t>(im.width) * im.height * 3, 0);
  for (int r = 0; r < t.rows(); ++r)
    for (int c = 0; c < t.cols(); ++c) {
      const int i = t.index(c, r);
      const Rgb8 col = terrain_color(scene, t, i);
      const int y0 = (t.rows() - 1 - r) * scale, x0 = c * scale;
      for (int dy = 0; dy < scale; ++dy)
        for (int dx = 0; dx < scale; ++dx) put(im, x0 + dx, y0 + dy, col);
    }
  if (plan) {
    const Rgb8 colors[2] = {circuit_color(CircuitId::A), circuit_color(CircuitId::B)};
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
