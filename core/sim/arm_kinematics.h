#pragma once
// Forward and inverse kinematics of a serial chain of a RobotModel, with orocos-kdl (the KDL
// chain is built from the urdfdom model here; kdl_parser is not used).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/sim/robot_model.h"

namespace ink {

/// Outcome of an IK query.
enum class IkStatus {
  Ok,           ///< a solution within the joint limits reaches the pose within tolerance
  Unreachable,  ///< no solution found within the limits (out of reach, or a bad orientation)
};
/// Name of a status ("ok", "unreachable").
const char* to_string(IkStatus s);

/// Result of an IK query; q has one entry per chain joint.
struct IkResult {
  IkStatus status = IkStatus::Unreachable;
  std::vector<double> q;
  double position_error = 0;     ///< meters, of the returned q
  double orientation_error = 0;  ///< radians, of the returned q
};

/// Kinematics of the movable joints between two links.
class ArmKinematics {
 public:
  /// Chain from `base_link` to `tip_link` of `model`. Throws ink::Error if there is none.
  ArmKinematics(const RobotModel& model, const std::string& base_link, const std::string& tip_link);
  ~ArmKinematics();
  /// Movable, not copyable.
  ArmKinematics(ArmKinematics&&) noexcept;
  ArmKinematics& operator=(ArmKinematics&&) noexcept;

  /// Number of movable joints in the chain.
  int dof() const;
  /// Model joint indices of the chain's movable joints, base first.
  const std::vector<int>& joints() const { return joints_; }
  /// Lower / upper limits (continuous joints: -inf / +inf) and speed limits.
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  const std::vector<double>& max_velocity() const { return vmax_; }
  /// True when every entry of q is within its limits.
  bool within_limits(const std::vector<double>& q) const;

  /// Pose of the tip in the base-link frame.
  Eigen::Isometry3d forward(const std::vector<double>& q) const;
  /// Joint positions placing the tip at `target` (base-link frame) within `tol_position`
  /// meters and `tol_angle` radians. Starts from `seed`, then from seeded random restarts
  /// (deterministic: the same inputs give the same answer). Continuous joints are returned
  /// as the equivalent angle nearest to the seed.
  IkResult inverse(const Eigen::Isometry3d& target, const std::vector<double>& seed,
                   double tol_position = 5e-4, double tol_angle = 5e-3, int restarts = 24) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<int> joints_;
  std::vector<double> lower_, upper_, vmax_;
};

}  // namespace ink
