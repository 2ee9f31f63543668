#pragma once
// Pinhole RGB-D camera: intrinsics (OpenCV convention, pixel centres at integer coordinates)
// and extrinsics (world_from_camera; camera frame x right, y down, z forward).

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace ink {

/// Pinhole intrinsics of a width x height image; u = fx * X/Z + cx, v = fy * Y/Z + cy.
struct CameraIntrinsics {
  int width = 640;    ///< pixels
  int height = 480;   ///< pixels
  double fx = 615.0;  ///< focal length, pixels
  double fy = 615.0;  ///< focal length, pixels
  double cx = 319.5;  ///< principal point, pixels
  double cy = 239.5;  ///< principal point, pixels
};

/// RealSense D415-like intrinsics at 640 x 480 (about 55 x 43 degrees field of view).
CameraIntrinsics d415_intrinsics();

/// A calibrated camera: intrinsics plus its pose in the world frame.
class Camera {
 public:
  /// An unnamed identity camera with D415-like intrinsics.
  Camera() = default;
  /// A camera with the given name, intrinsics and pose (world_from_camera).
  Camera(std::string name, CameraIntrinsics intrinsics, const Eigen::Isometry3d& world_from_camera);

  /// A camera at `eye` looking at `target`; image "up" points towards +z of the world.
  static Camera look_at(std::string name, CameraIntrinsics intrinsics, const Eigen::Vector3d& eye,
                        const Eigen::Vector3d& target);

  /// Short name used in file names ("front", "left", ...).
  const std::string& name() const { return name_; }
  /// Intrinsics.
  const CameraIntrinsics& intrinsics() const { return k_; }
  /// Extrinsics: maps camera-frame points to world points.
  const Eigen::Isometry3d& world_from_camera() const { return world_from_camera_; }
  /// Inverse extrinsics: maps world points to the camera frame.
  const Eigen::Isometry3d& camera_from_world() const { return camera_from_world_; }
  /// World position of the optical centre.
  Eigen::Vector3d position() const { return world_from_camera_.translation(); }

  /// Projects a world point; returns false when it is behind the camera. (u, v) may lie
  /// outside the image; `depth` is the camera-frame z.
  bool project(const Eigen::Vector3d& world, double* u, double* v, double* depth) const;
  /// World point seen at pixel (u, v) with camera-frame depth z.
  Eigen::Vector3d back_project(double u, double v, double depth) const;

 private:
  std::string name_;
  CameraIntrinsics k_;
  Eigen::Isometry3d world_from_camera_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d camera_from_world_ = Eigen::Isometry3d::Identity();
};

/// The three simulated rig cameras around the 0.8 x 0.6 m workspace (positions documented in
/// docs/simulation.md): "front" beyond the y = 0.6 edge, "left" beyond x = 0, "right" beyond
/// x = 0.8, all about 0.9 m above the table and aimed at the workspace centre.
std::vector<Camera> default_rig_cameras();

}  // namespace ink
