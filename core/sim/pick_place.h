#pragma once
// Pick and place primitives of the 2-finger gripper: approach at a safe height, descend to a
// z computed from the heightmap under the gripper, close (grasp constraint) or open, lift.
// The pick z comes from a robust estimate of the object's top and of the surface beside it
// (high percentiles of the fused heightmap, relative to the table level it shows), and the
// grasp depth from the measured height, so depth noise and calibration error are tolerated.

#include <functional>
#include <string>
#include <vector>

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

/// How a closed gripper holds an object.
enum class GraspMode {
  Constraint,  ///< the paper's simulation: a fixed constraint when the pads overlap the object
  Contact,     ///< motor-driven fingers hold it by contact and friction (can slip)
};
/// Name of a grasp mode ("constraint", "contact").
const char* to_string(GraspMode m);
/// Parses "constraint" or "contact"; false otherwise.
bool parse_grasp_mode(const std::string& s, GraspMode* out);

/// Tunables of the primitives (meters, radians).
struct PickPlaceParams {
  double safe_height = 0.15;  ///< approach / transport height of the fingertips above the surface
  double grasp_depth = 0.02;  ///< fingertips go this far below the object's top (tall objects)
  double finger_clearance =
      0.003;  ///< fingertips must stay this far above the surface beside the object
  double min_engagement = 0.005;  ///< at least this much finger pad must overlap the object
  double grasp_threshold = 0.01;  ///< grasp point within this distance of the object's solid
  double finger_reach = GraspRule{}.finger_reach;  ///< open fingertips +/- this far across yaw
  double footprint_radius = 0.012;  ///< heightmap disc under the gripper read for the object top
  double surface_radius = 0.004;    ///< heightmap disc read where each open fingertip lands
  /// Quantile (0..1) of the object's pixels under the gripper read as its top: a high
  /// percentile, not the maximum, which depth noise lifts by several sigma.
  double top_percentile = 0.9;
  /// Quantile of the pixels where a fingertip lands read as the surface there: the median,
  /// unbiased on a flat surface once the table level is subtracted.
  double surface_percentile = 0.5;
  /// Pixels under the gripper at least this far above the surface belong to the object.
  double object_min_height = 0.002;
  double release_clearance = 0.004;  ///< object bottom this far above the surface when released
  double closed_angle = 0.9;         ///< finger angle drawn when holding (visual)
  /// Contact grasp (the world's SimOptions::contact_fingers): seconds the finger motors get to
  /// close on the object before lifting.
  double contact_close_time = 0.8;
  /// Calibration error injected into every commanded position (robustness tests).
  Eigen::Vector3d calibration_error = Eigen::Vector3d::Zero();
  /// When >= 0, pick at this fixed fingertip height instead of the heightmap-derived z.
  double fixed_pick_z = -1;
  /// How far the rig's z may be off (calibration), +/- meters; 0: trusted. When the window
  /// between "tips finger_clearance above the surface" and "min_engagement of pad on the
  /// object" is narrower than 2 z_uncertainty (a low object), no single z is safe and sure, so
  /// the pick starts where the tips stay clear at the worst error and, each time the fingers
  /// close on nothing (the gripper's finger position tells it on the rig), goes down by the
  /// window's width and tries again (pick_attempts(); docs/simulation.md).
  double z_uncertainty = 0;
  /// Extra depth of the lowest attempt (m): covers the measured height's own error (the
  /// D415-like depth noise reads the 12 mm ramp's deck 0.5-1.1 mm high).
  double regrasp_margin = 0.002;
  /// At most this many closes per pick.
  int max_pick_attempts = 6;
};

/// What a pick reads from the heightmap (meters, relative to the table level the heightmap
/// shows, see table_level()).
struct PickEstimate {
  double table_level = 0;  ///< height of the bare table in the heightmap (subtracted below)
  double surface = 0;      ///< surface where the open fingertips land (higher of the two)
  double top = 0;          ///< object's top: top_percentile of its pixels under the gripper
  double height = 0;       ///< top - surface (0: nothing under the gripper)
  int object_pixels = 0;   ///< pixels under the gripper that belong to the object
  double z = 0;            ///< fingertip height the pick descends to
};

/// Reads the pick at (x, y), fingers closing across `yaw`, from `hm` with params `p`:
/// fingertips at height_above = max(height - grasp_depth, middle of the window [finger_clearance,
/// height - min_engagement], finger_clearance) over the surface. Pure function of its inputs.
PickEstimate estimate_pick(const FusedHeightmap& hm, double x, double y, double yaw,
                           const PickPlaceParams& p);

/// The fingertip heights (as PickEstimate::z) a pick tries in order with params `p`: one
/// (`e.z`) when a single height tolerates +/-p.z_uncertainty, else from finger_clearance +
/// z_uncertainty over the surface down in steps of the window's width to
/// height - min_engagement - z_uncertainty - regrasp_margin. Each is at least finger_clearance
/// above the true surface given that the ones before closed on nothing.
std::vector<double> pick_attempts(const PickEstimate& e, const PickPlaceParams& p);

/// Executes pick / place on a SimWorld with heightmap-derived heights.
class PickPlaceRunner {
 public:
  /// Primitives on `world` driven by `arm`.
  PickPlaceRunner(SimWorld& world, ArmController& arm, PickPlaceParams params = {});
  /// Picks at (x, y) with the fingers closing across `yaw`. Returns home-ready at safe height.
  PrimitiveStatus pick(const FusedHeightmap& heightmap, double x, double y, double yaw);
  /// Places the held object with the gripper at (x, y, yaw); the drop height comes from the
  /// surface under the object's footprint there plus the object's extent below the grasp.
  PrimitiveStatus place(const FusedHeightmap& heightmap, double x, double y, double yaw);
  /// Moves back home (clears the cameras' view).
  PrimitiveStatus go_home();
  /// The fingertip height of the last pick's last attempt (before calibration error).
  double last_pick_z() const { return last_pick_z_; }
  /// How many times the last pick closed the fingers (1 unless it retried lower).
  int last_attempts() const { return last_attempts_; }
  /// What the last pick read from the heightmap.
  const PickEstimate& last_estimate() const { return last_estimate_; }
  /// True clearance of the open fingertips above what lies below them (table or object) at
  /// the bottom of the last pick's descents (the lowest over its attempts), from the world's
  /// geometry; negative: driven into the surface. NaN when the last pick did not descend.
  double last_tip_clearance() const { return last_tip_clearance_; }
  /// Parameters.
  PickPlaceParams& params() { return p_; }
  /// Called once per pick when the fingers have closed on an object, before lifting (e.g. to
  /// take a picture with the arm at the object). Empty: none.
  void set_on_grasp(std::function<void()> f) { on_grasp_ = std::move(f); }

 private:
  double tip_clearance(const Eigen::Vector3d& tip) const;
  PrimitiveStatus from_motion(MotionStatus s) const;

  SimWorld& world_;
  ArmController& arm_;
  PickPlaceParams p_;
  PrimitiveStatus attempt(double x, double y, double yaw, double z, double above_z);

  double last_pick_z_ = 0;
  int last_attempts_ = 0;
  PickEstimate last_estimate_;
  double last_tip_clearance_ = 0;
  std::function<void()> on_grasp_;
};

}  // namespace ink
