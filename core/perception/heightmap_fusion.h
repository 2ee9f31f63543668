#pragma once
// Fusion of calibrated RGB-D images into the top-down heightmap + colormap (the paper's
// observation): back-project each depth pixel with its intrinsics, transform by its
// extrinsics, keep points inside the workspace box, per heightmap pixel keep the highest
// point and its colour.

#include <cstdint>
#include <vector>

#include "core/perception/camera.h"
#include "core/perception/rgbd_image.h"
#include "core/scene/scene.h"

namespace ink {

/// Fused observation: 320 x 240 at 2.5 mm/px for the default workspace (DESIGN.md indexing,
/// row 0 at y = 0). Grids are row-major.
struct FusedHeightmap {
  int cols = 0, rows = 0;          ///< grid size (320 x 240 for the default workspace)
  double resolution = 0;           ///< meters per pixel
  std::vector<float> height;       ///< meters above the table
  std::vector<std::uint8_t> rgb;   ///< colormap, 3 per pixel
  std::vector<std::uint8_t> seen;  ///< 1 where at least one point fell into the pixel
  int filled = 0;                  ///< pixels with no point, filled from neighbours
  int empty = 0;                   ///< pixels left without data (height 0, black)

  /// Height at a pixel.
  float at(int col, int row) const { return height[static_cast<std::size_t>(row) * cols + col]; }
};

/// Height at which `m` shows the table (z = 0 in the world): the median of the heights within
/// +/- `band` of 0, which the bare table dominates in every workspace. 0 for a noise-free
/// rendering; depth noise lifts it (each pixel keeps the highest of several noisy points), by
/// about 1 mm for the D415-like noise. Consumers that need absolute heights (the pick z)
/// subtract it. 0 when no pixel lies in the band.
double table_level(const FusedHeightmap& m, double band = 0.005);

/// Fuses images of a fixed camera set into heightmaps. Per-pixel world rays are computed once
/// per camera, so fusing is one multiply-add per coordinate and point.
class HeightmapFusion {
 public:
  /// Points with z outside [z_min, z_max] are dropped (table clutter below, arm above).
  HeightmapFusion(std::vector<Camera> cameras, Workspace workspace, double z_min = -0.005,
                  double z_max = 0.30);

  /// Fuses one image per camera (same order as the cameras). Pixels that received no point
  /// take the lowest height (and its colour) among seen 8-neighbours, repeated `fill_passes`
  /// times; the rest stay at height 0.
  FusedHeightmap fuse(const std::vector<RgbdImage>& images, int fill_passes = 2) const;

  /// The cameras.
  const std::vector<Camera>& cameras() const { return cameras_; }
  /// The workspace the heightmap covers.
  const Workspace& workspace() const { return ws_; }

 private:
  std::vector<Camera> cameras_;
  Workspace ws_;
  double z_min_, z_max_;
  int cols_, rows_;
  std::vector<std::vector<float>>
      rays_;  ///< per camera: world ray (x, y, z) per pixel, per meter of depth
};

}  // namespace ink
