#pragma once
// Pick and place primitives of the 2-finger gripper: approach at a safe height, descend to a
// z computed from the heightmap under the gripper, close (grasp constraint) or open, lift.

#include <Eigen/Geometry>

#include "core/perception/heightmap_fusion.h"
#include "core/sim/arm_controller.h"
#include "core/sim/sim_world.h"

namespace ink {

/// Outcome of a primitive.
enum class PrimitiveStatus {
  Ok,
  NothingGrasped,  ///< fingers closed on nothing (or place without a held object)
  Unreachable,     ///< a pose of the primitive has no IK solution (nothing moved)
  Collision,       ///< the arm hit something, or the fingertips would jam into the surface
  Dropped,         ///< the object left the grasp while moving
};
/// Name of a status ("ok", "nothing grasped", "unreachable", "collision", "dropped").
const char* to_string(PrimitiveStatus s);

/// Tunables of the primitives (meters, radians).
struct PickPlaceParams {
  double safe_height = 0.15;  ///< approach / transport height of the fingertips above the surface
  double grasp_depth = 0.02;  ///< fingertips go this far below the object's top (tall objects)
  double finger_clearance =
      0.003;  ///< fingertips must stay this far above the surface beside the object
  double min_engagement = 0.005;    ///< at least this much finger pad must overlap the object
  double grasp_threshold = 0.01;    ///< grasp point within this distance of the object's solid
  double finger_reach = 0.05;       ///< open fingertips lie +/- this far from the centre across yaw
  double footprint_radius = 0.012;  ///< heightmap disc under the gripper read for the object top
  double release_clearance = 0.004;  ///< object bottom this far above the surface when released
  double closed_angle = 0.9;         ///< finger angle drawn when holding (visual)
  /// Calibration error injected into every commanded position (robustness tests).
  Eigen::Vector3d calibration_error = Eigen::Vector3d::Zero();
  /// When >= 0, pick at this fixed fingertip height instead of the heightmap-derived z.
  double fixed_pick_z = -1;
};

/// Executes pick / place on a SimWorld with heightmap-derived heights.
class PickPlace {
 public:
  /// Primitives on `world` driven by `arm`.
  PickPlace(SimWorld& world, ArmController& arm, PickPlaceParams params = {});
  /// Picks at (x, y) with the fingers closing across `yaw`. Returns home-ready at safe height.
  PrimitiveStatus pick(const FusedHeightmap& heightmap, double x, double y, double yaw);
  /// Places the held object with the gripper at (x, y, yaw); the drop height comes from the
  /// surface under the object's footprint there plus the object's extent below the grasp.
  PrimitiveStatus place(const FusedHeightmap& heightmap, double x, double y, double yaw);
  /// Moves back home (clears the cameras' view).
  PrimitiveStatus go_home();
  /// The fingertip height chosen by the last pick (before calibration error).
  double last_pick_z() const { return last_pick_z_; }
  /// Parameters.
  PickPlaceParams& params() { return p_; }

 private:
  double max_height(const FusedHeightmap& hm, double x, double y, double r) const;
  PrimitiveStatus from_motion(MotionStatus s) const;

  SimWorld& world_;
  ArmController& arm_;
  PickPlaceParams p_;
  double last_pick_z_ = 0;
};

}  // namespace ink
