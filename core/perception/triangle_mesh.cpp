#include "core/perception/triangle_mesh.h"

namespace ink {

void TriangleMesh::add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                const Eigen::Vector3f& c, Color color) {
  vertices_.push_back(a);
  vertices_.push_back(b);
  vertices_.push_back(c);
  colors_.push_back(color);
}

void TriangleMesh::add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                            const Eigen::Vector3f& c, const Eigen::Vector3f& d, Color color) {
  add_triangle(a, b, c, color);
  add_triangle(a, c, d, color);
}

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Isometry3d& pose) {
  const Eigen::Isometry3f T = pose.cast<float>();
  vertices_.reserve(vertices_.size() + other.vertices_.size());
  for (const auto& v : other.vertices_) vertices_.push_back(T * v);
  colors_.insert(colors_.end(), other.colors_.begin(), other.colors_.end());
}

void TriangleMesh::append(const TriangleMesh& other) {
  vertices_.insert(vertices_.end(), other.vertices_.begin(), other.vertices_.end());
  colors_.insert(colors_.end(), other.colors_.begin(), other.colors_.end());
}

}  // namespace ink
