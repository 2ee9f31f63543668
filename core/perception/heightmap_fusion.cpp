#include "core/perception/heightmap_fusion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ink {

HeightmapFusion::HeightmapFusion(std::vector<Camera> cameras, Workspace workspace, double z_min,
                                 double z_max)
    : cameras_(std::move(cameras)), ws_(std::move(workspace)), z_min_(z_min), z_max_(z_max) {
  cols_ = static_cast<int>(std::lround(ws_.size_x / ws_.resolution));
  rows_ = static_cast<int>(std::lround(ws_.size_y / ws_.resolution));
  for (const Camera& cam : cameras_) {
    const CameraIntrinsics& k = cam.intrinsics();
    const Eigen::Matrix3d R = cam.world_from_camera().linear();
    std::vector<float> rays(static_cast<std::size_t>(k.width) * k.height * 3);
    for (int v = 0; v < k.height; ++v)
      for (int u = 0; u < k.width; ++u) {
        const Eigen::Vector3d d = R * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        const std::size_t i = (static_cast<std::size_t>(v) * k.width + u) * 3;
        rays[i] = static_cast<float>(d.x());
        rays[i + 1] = static_cast<float>(d.y());
        rays[i + 2] = static_cast<float>(d.z());
      }
    rays_.push_back(std::move(rays));
  }
}

FusedHeightmap HeightmapFusion::fuse(const std::vector<RgbdImage>& images, int fill_passes) const {
  if (images.size() != cameras_.size())
    throw std::invalid_argument("HeightmapFusion::fuse: one image per camera expected");
  FusedHeightmap m;
  m.cols = cols_;
  m.rows = rows_;
  m.resolution = ws_.resolution;
  const std::size_t n = static_cast<std::size_t>(cols_) * rows_;
  const float none = -std::numeric_limits<float>::infinity();
  m.height.assign(n, none);
  m.rgb.assign(n * 3, 0);
  m.seen.assign(n, 0);
  const float inv_res = static_cast<float>(1.0 / ws_.resolution);
  const float zmin = static_cast<float>(z_min_), zmax = static_cast<float>(z_max_);
  for (std::size_t c = 0; c < cameras_.size(); ++c) {
    const RgbdImage& img = images[c];
    const CameraIntrinsics& k = cameras_[c].intrinsics();
    if (img.width != k.width || img.height != k.height)
      throw std::invalid_argument("HeightmapFusion::fuse: image size differs from its camera");
    const Eigen::Vector3f t = cameras_[c].world_from_camera().translation().cast<float>();
    const float* ray = rays_[c].data();
    const std::size_t np = static_cast<std::size_t>(k.width) * k.height;
    for (std::size_t i = 0; i < np; ++i) {
      const float d = img.depth[i];
      if (!(d > 0)) continue;
      const float z = t.z() + d * ray[3 * i + 2];
      if (z < zmin || z > zmax) continue;
      const float fc = (t.x() + d * ray[3 * i]) * inv_res,
                  fr = (t.y() + d * ray[3 * i + 1]) * inv_res;
      if (!(fc >= 0 && fr >= 0 && fc < cols_ && fr < rows_)) continue;
      const std::size_t j = static_cast<std::size_t>(fr) * cols_ + static_cast<std::size_t>(fc);
      if (z <= m.height[j]) continue;
      m.height[j] = z;
      m.rgb[3 * j] = img.rgb[3 * i];
      m.rgb[3 * j + 1] = img.rgb[3 * i + 1];
      m.rgb[3 * j + 2] = img.rgb[3 * i + 2];
    }
  }
  for (std::size_t j = 0; j < n; ++j) m.seen[j] = m.height[j] != none;
  // Hole filling: lowest seen neighbour (conservative next to tall objects).
  for (int pass = 0; pass < fill_passes; ++pass) {
    std::vector<float> h = m.height;
    std::vector<std::uint8_t> rgb = m.rgb;
    bool any = false;
    for (int r = 0; r < rows_; ++r)
      for (int c = 0; c < cols_; ++c) {
        const std::size_t j = static_cast<std::size_t>(r) * cols_ + c;
        if (m.height[j] != none) continue;
        float best = std::numeric_limits<float>::infinity();
        std::size_t from = j;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (rr < 0 || cc < 0 || rr >= rows_ || cc >= cols_) continue;
            const std::size_t q = static_cast<std::size_t>(rr) * cols_ + cc;
            if (m.height[q] != none && m.height[q] < best) {
              best = m.height[q];
              from = q;
            }
          }
        if (from == j) continue;
        h[j] = best;
        for (int ch = 0; ch < 3; ++ch) rgb[3 * j + ch] = m.rgb[3 * from + ch];
        ++m.filled;
        any = true;
      }
    m.height.swap(h);
    m.rgb.swap(rgb);
    if (!any) break;
  }
  for (std::size_t j = 0; j < n; ++j)
    if (m.height[j] == none) {
      m.height[j] = 0;
      ++m.empty;
    }
  return m;
}

double table_level(const FusedHeightmap& m, double band) {
  std::vector<float> near;
  near.reserve(m.height.size());
  for (float h : m.height)
    if (std::abs(h) <= band) near.push_back(h);
  if (near.empty()) return 0;
  auto mid = near.begin() + static_cast<long>(near.size() / 2);
  std::nth_element(near.begin(), mid, near.end());
  return *mid;
}

}  // namespace ink
