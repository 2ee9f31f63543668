#include "core/learning/grasp_yaw.h"

#include <cmath>
#include <vector>

namespace ink {

double grasp_yaw(const FusedHeightmap& map, double x, double y, const GraspYawOptions& opt) {
  if (map.cols <= 0 || map.rows <= 0 || map.resolution <= 0) return 0;
  const int c0 = static_cast<int>(std::floor(x / map.resolution));
  const int r0 = static_cast<int>(std::floor(y / map.resolution));
  auto inside = [&](int c, int r) { return c >= 0 && r >= 0 && c < map.cols && r < map.rows; };
  // Seed: the pick pixel, or the nearest raised pixel within 3 pixels.
  int sc = -1, sr = -1;
  double best = 1e9;
  for (int dr = -3; dr <= 3; ++dr)
    for (int dc = -3; dc <= 3; ++dc) {
      const int c = c0 + dc, r = r0 + dr;
      if (!inside(c, r) || map.at(c, r) <= opt.raise) continue;
      const double d = dc * dc + dr * dr;
      if (d < best) best = d, sc = c, sr = r;
    }
  if (sc < 0) return 0;
  const float h0 = map.at(sc, sr);
  const double rad_px = opt.radius / map.resolution;
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(map.cols) * map.rows, 0);
  std::vector<int> stack{sr * map.cols + sc};
  seen[stack[0]] = 1;
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int c = i % map.cols, r = i / map.cols;
    n += 1, sx += c, sy += r, sxx += double(c) * c, syy += double(r) * r, sxy += double(c) * r;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const int cc = c + dc, rr = r + dr;
        if (!inside(cc, rr)) continue;
        const int j = rr * map.cols + cc;
        if (seen[j]) continue;
        const float h = map.height[j];
        if (h <= opt.raise || std::fabs(h - h0) >= opt.step) continue;
        if ((cc - c0) * (cc - c0) + (rr - r0) * (rr - r0) > rad_px * rad_px) continue;
        seen[j] = 1;
        stack.push_back(j);
      }
  }
  if (n < 3) return 0;
  const double mx = sx / n, my = sy / n;
  const double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
  if (std::fabs(cxx - cyy) < 1e-9 && std::fabs(cxy) < 1e-9) return 0;
  // Major-axis direction of the 2x2 covariance.
  double yaw = 0.5 * std::atan2(2 * cxy, cxx - cyy);
  if (yaw <= -M_PI / 2) yaw += M_PI;
  if (yaw > M_PI / 2) yaw -= M_PI;
  return yaw;
}

}  // namespace ink
