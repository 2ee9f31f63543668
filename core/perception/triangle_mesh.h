#pragma once
// A coloured triangle soup: what the rasterizer draws and what Bullet's shapes are built from.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/scene/scene.h"

namespace ink {

/// Triangles with one flat colour each. Counter-clockwise winding seen from outside.
class TriangleMesh {
 public:
  /// Appends a triangle (counter-clockwise seen from outside) of one colour.
  void add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                    Color color);
  /// Appends a planar quad a-b-c-d (counter-clockwise) as two triangles.
  void add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                const Eigen::Vector3f& d, Color color);
  /// Appends another mesh transformed by `pose`.
  void append(const TriangleMesh& other, const Eigen::Isometry3d& pose);
  /// Appends another mesh as is.
  void append(const TriangleMesh& other);

  /// Number of triangles.
  std::size_t size() const { return colors_.size(); }
  /// True when there are no triangles.
  bool empty() const { return colors_.empty(); }
  /// Vertices, three per triangle.
  const std::vector<Eigen::Vector3f>& vertices() const { return vertices_; }
  /// One colour per triangle.
  const std::vector<Color>& colors() const { return colors_; }

 private:
  std::vector<Eigen::Vector3f> vertices_;
  std::vector<Color> colors_;
};

}  // namespace ink
