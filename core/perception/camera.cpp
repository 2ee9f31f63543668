#include "core/perception/camera.h"

#include <utility>

namespace ink {

CameraIntrinsics d415_intrinsics() {
  return CameraIntrinsics{};
}

Camera::Camera(std::string name, CameraIntrinsics intrinsics,
               const Eigen::Isometry3d& world_from_camera)
    : name_(std::move(name)),
      k_(intrinsics),
      world_from_camera_(world_from_camera),
      camera_from_world_(world_from_camera.inverse()) {}

Camera Camera::look_at(std::string name, CameraIntrinsics intrinsics, const Eigen::Vector3d& eye,
                       const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d up(0, 0, 1);
  if (std::abs(z.dot(up)) > 0.999) up = Eigen::Vector3d(0, 1, 0);
  const Eigen::Vector3d x = z.cross(up).normalized();  // image right
  const Eigen::Vector3d y = z.cross(x);                // image down
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return Camera(std::move(name), intrinsics, T);
}

bool Camera::project(const Eigen::Vector3d& world, double* u, double* v, double* depth) const {
  const Eigen::Vector3d p = camera_from_world_ * world;
  if (p.z() <= 1e-9) return false;
  *u = k_.fx * p.x() / p.z() + k_.cx;
  *v = k_.fy * p.y() / p.z() + k_.cy;
  *depth = p.z();
  return true;
}

Eigen::Vector3d Camera::back_project(double u, double v, double depth) const {
  const Eigen::Vector3d p((u - k_.cx) / k_.fx * depth, (v - k_.cy) / k_.fy * depth, depth);
  return world_from_camera_ * p;
}

std::vector<Camera> default_rig_cameras() {
  const CameraIntrinsics k = d415_intrinsics();
  const Eigen::Vector3d centre(0.40, 0.30, 0.0);
  return {Camera::look_at("front", k, Eigen::Vector3d(0.40, 1.05, 0.85), centre),
          Camera::look_at("left", k, Eigen::Vector3d(-0.40, 0.30, 0.85), centre),
          Camera::look_at("right", k, Eigen::Vector3d(1.20, 0.30, 0.85), centre)};
}

}  // namespace ink
