#pragma once
// Headless CPU z-buffer rasterizer (the role PyBullet's TinyRenderer plays): renders a coloured
// triangle mesh through a pinhole camera into colour + depth. No GPU, no window, deterministic.

#include "core/perception/camera.h"
#include "core/perception/rgbd_image.h"
#include "core/perception/triangle_mesh.h"

namespace ink {

/// Renders meshes. Pixels are sampled at their centres (integer (u, v), OpenCV convention);
/// triangles are clipped against a near plane; colour is the triangle colour times a
/// Lambert term of a fixed light from above (tops keep ~97% of their colour).
class Rasterizer {
 public:
  /// Near clipping distance (meters) and the background colour of pixels with no geometry.
  explicit Rasterizer(double near = 0.02, Color background = {0, 0, 0});
  /// Renders `mesh` as seen by `camera` into `out` (resized to the camera's image size).
  void render(const TriangleMesh& mesh, const Camera& camera, RgbdImage* out) const;
  /// Convenience form returning the image.
  RgbdImage render(const TriangleMesh& mesh, const Camera& camera) const;

 private:
  double near_;
  Color background_;
};

}  // namespace ink
