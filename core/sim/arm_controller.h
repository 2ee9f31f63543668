#pragma once
// Joint position control of the simulated arm within its velocity limits, top-down grasp IK
// in the world frame, straight-line Cartesian moves, and checks while moving (collisions,
// the held object slipping out of the grasp).

#include <vector>

#include <Eigen/Geometry>

#include "core/sim/arm_kinematics.h"
#include "core/sim/sim_world.h"

namespace ink {

/// Outcome of a motion.
enum class MotionStatus {
  Ok,
  Unreachable,  ///< IK found no joint solution within the limits
  Collision,    ///< an arm link (fingers excluded) or the held object penetrated something
  Dropped,      ///< the held object left the grasp
};
/// Name of a status ("ok", "unreachable", "collision", "dropped").
const char* to_string(MotionStatus s);

/// Drives a SimWorld's arm. The kinematic chain runs from the URDF root to the tool link.
class ArmController {
 public:
  /// Controller of `world`'s arm (links named by `arm`).
  explicit ArmController(SimWorld& world, const ArmLinks& arm = {});

  /// Joint positions of the chain at "home": arm folded above its base, out of the cameras'
  /// workspace view.
  static std::vector<double> home();
  /// Puts the arm at home with the fingers open, instantly (episode reset).
  void reset_home();

  /// Tool pose with the gripper pointing down at `p`, fingers closing across `yaw` (world).
  static Eigen::Isometry3d grasp_pose(const Eigen::Vector3d& p, double yaw, double tilt = 0,
                                      const Eigen::Vector3d& tilt_axis = Eigen::Vector3d::UnitX());
  /// IK for a downward grasp at `p` and `yaw` (or yaw + pi, whichever needs less motion from
  /// `seed`); where straight down is out of reach, tilts the gripper up to 0.6 rad towards or
  /// away from the base. `used_yaw` receives the yaw solved for.
  IkResult solve(const Eigen::Vector3d& p, double yaw, const std::vector<double>& seed,
                 double* used_yaw = nullptr) const;
  /// Joint-space move to `q` (chain order) at the largest speed the limits allow (all joints
  /// arrive together), stepping the physics; stops early on collision or a dropped object.
  MotionStatus move_joints(const std::vector<double>& q);
  /// Straight line of the tool to `p` keeping yaw `yaw` (waypoints every `spacing` m).
  MotionStatus move_line(const Eigen::Vector3d& p, double yaw, double spacing = 0.01);
  /// Sets both finger joints (0 open .. 1.4 closed), over `seconds` of simulated time (contact
  /// fingers: drives their motors towards the angle for that time, at least until they are
  /// there when opening; closing, they stop on contact and squeeze).
  void set_fingers(double angle, double seconds = 0.25);
  /// Waits (steps the physics with the arm still).
  void wait(double seconds);

  /// Chain joint positions now.
  std::vector<double> joints() const;
  /// Kinematics of the chain (base-link frame).
  const ArmKinematics& kinematics() const { return kin_; }
  /// Penetration depth above which a motion reports Collision (default 3 mm).
  void set_collision_limit(double meters) { collision_limit_ = meters; }
  /// Physics steps taken by this controller.
  long steps() const { return steps_; }

 private:
  MotionStatus check() const;
  void write(const std::vector<double>& chain_q, const std::vector<double>& chain_qd);

  SimWorld& world_;
  ArmKinematics kin_;
  double collision_limit_ = 0.003;
  long steps_ = 0;
};

}  // namespace ink
