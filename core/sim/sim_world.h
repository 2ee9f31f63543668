#pragma once
// The Bullet world compiled from a scene spec: table, electrode bars (static), the scene's
// objects as dynamic rigid bodies (convex hulls: cuboid, prism, ramp), the arm as a
// btMultiBody built from a RobotModel, grasp constraints and ink drawn in simulation.
// The spec is never edited: to_scene() reads the world back into a new spec.

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/perception/triangle_mesh.h"
#include "core/scene/scene.h"
#include "core/sim/robot_model.h"

namespace ink {

/// Physics settings.
struct SimOptions {
  double time_step = 1.0 / 240.0;  ///< seconds per physics step
  int solver_iterations = 30;
  double object_density = 600.0;  ///< kg/m^3 (wood-like blocks)
  double friction = 0.8;
  double gravity = 9.81;
  /// Contact grasp: the fingers get colliders and are driven by joint motors (position targets,
  /// torque limited by finger_torque), so a held object stays only by contact and friction.
  /// Off: the fingers are visual only and grasping is a fixed constraint (the paper's).
  bool contact_fingers = false;
  double finger_torque = 0.2;    ///< N m per finger motor (0.2 N m = about 3 N at the tips)
  double finger_friction = 1.5;  ///< friction of the finger pads (rubber-like)
  /// Torsional friction of a pad's contact patch (m): it resists twisting about the contact
  /// normal with a torque up to this x the object's friction x the normal force (Bullet's
  /// spinning friction); 5 mm is a patch of about 1 cm across.
  double finger_spinning_friction = 0.005;
};

/// A contact point between a finger pad and an object (contact grasp), from the last step.
struct FingerContact {
  int finger = -1;                                  ///< index into SimWorld::finger_joints()
  int object = -1;                                  ///< object index
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< on the object's surface (world)
  /// Unit normal along which the pad pushes the object (away from the finger), world.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double distance = 0;      ///< signed gap (negative: penetration), meters
  double normal_force = 0;  ///< N (the solver's normal impulse / time step)
  /// Friction force on the object, N (the solver's lateral impulses / time step), world.
  Eigen::Vector3d friction = Eigen::Vector3d::Zero();
};

/// Names of the arm's links in the j2n6s200 URDF (or any URDF that uses them).
struct ArmLinks {
  std::string base = "j2n6s200_link_base";
  std::string tool = "j2n6s200_end_effector";
  std::vector<std::string> fingers = {"j2n6s200_joint_finger_1", "j2n6s200_joint_finger_2"};
};

/// A physics world. Not copyable; one per episode.
class SimWorld {
 public:
  /// Compiles `spec` into a world with `robot` standing at spec.robot (base pose). Throws
  /// ink::Error if the robot lacks the named links.
  SimWorld(const Scene& spec, std::shared_ptr<const RobotModel> robot, SimOptions options = {},
           ArmLinks arm = {});
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// The spec the world was compiled from (unchanged).
  const Scene& spec() const { return spec_; }
  /// The world read back into a spec: object poses (x, y, yaw, base z) and all ink.
  Scene to_scene() const;
  /// Triangle mesh of what cameras see: statics, ink and objects at their simulated 3D poses;
  /// the arm too when `with_robot`.
  TriangleMesh render_mesh(bool with_robot = false) const;

  /// Advances the physics by n steps.
  void step(int n = 1);
  /// Simulated time in seconds.
  double time() const { return time_; }
  /// Seconds per step.
  double time_step() const { return options_.time_step; }

  /// The robot model.
  const RobotModel& robot() const { return *robot_; }
  /// Base frame of the robot in the world.
  const Eigen::Isometry3d& world_from_base() const { return world_from_base_; }
  /// Current joint positions, indexed like robot().joints().
  const std::vector<double>& joint_positions() const { return q_; }
  /// Drives the arm: sets joint positions now and the joint velocities that each following
  /// step integrates exactly (kinematic drive; the caller keeps speeds within limits).
  void set_joint_state(const std::vector<double>& q, const std::vector<double>& qdot);
  /// World pose of a robot link (model index) at the current joint positions.
  Eigen::Isometry3d link_pose(int link) const;
  /// World pose of a link's Bullet collider (model link index; identity if it has none).
  /// Equals link_pose() after every step: the physics uses the kinematics' geometry.
  Eigen::Isometry3d collider_pose(int link) const;
  /// World pose of the tool frame.
  Eigen::Isometry3d tool_pose() const;
  /// Model joint indices of the finger joints.
  const std::vector<int>& finger_joints() const { return finger_joints_; }

  /// Number of objects (same order as spec().objects).
  int object_count() const { return static_cast<int>(objects_.size()); }
  /// World pose of an object's local frame (footprint centre on its base).
  Eigen::Isometry3d object_pose(int i) const;
  /// Corner points of object i's convex solid in its local frame.
  const std::vector<Eigen::Vector3d>& object_hull(int i) const;
  /// Linear speed of an object (m/s).
  double object_speed(int i) const;
  /// Mass of an object (kg; 0 for an immovable one).
  double object_mass(int i) const;
  /// Lowest object whose solid contains `p` or lies within `threshold` of it (distance from a
  /// point to the solid's footprint and height range), nearest first; -1 when none.
  int object_near(const Eigen::Vector3d& p, double threshold) const;

  /// Attaches object i to the tool link with a fixed constraint at their current relative
  /// pose; the arm stops colliding with it. Returns false if something is already held.
  /// With `constraint` false (contact grasp) it only records the hold: the fingers keep
  /// colliding with the object and hold it by friction, the other links stop colliding with it.
  bool attach(int i, bool constraint = true);
  /// Releases the held object, if any.
  void detach();
  /// Index of the held object, or -1.
  int held() const { return held_; }
  /// Pose of the held object in the tool frame when it was attached.
  const Eigen::Isometry3d& held_offset() const { return held_offset_; }

  /// Contact grasp: sets the finger motors' target angle (0 open .. 1.4 closed); the fingers
  /// move there over the following steps unless something stops them. No-op otherwise.
  void set_finger_target(double angle);
  /// The finger motors' target angle (contact grasp).
  double finger_target() const { return finger_target_; }
  /// True when both fingers touch object i (contact grasp; false otherwise).
  bool fingers_touch(int i) const;
  /// Finger-object contact points of the last step with the forces the solver applied
  /// (contact grasp; empty otherwise).
  std::vector<FingerContact> finger_contacts() const;
  /// True when the fingers are physical (SimOptions::contact_fingers).
  bool contact_fingers() const { return options_.contact_fingers; }

  /// Deepest penetration (meters, >= 0) between the arm (its links, fingers excluded, and the
  /// object it holds) and anything else, from the last step's contacts; `what` names the part.
  double arm_penetration(std::string* what = nullptr) const;

  /// Adds ink drawn along a stroke (world frame, z on the surface). Each part lies on the
  /// surface below it: on an object it is stored in that object's frame and moves with it. The
  /// stroke is split where its support changes (checked every kInkDrapeSpacing along each
  /// segment, located to 10 um), so a segment running from the table up a slope becomes a
  /// table part and a slope part that is draped onto the slope.
  void add_stroke(const InkStroke& stroke);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Scene spec_;
  std::shared_ptr<const RobotModel> robot_;
  SimOptions options_;
  Eigen::Isometry3d world_from_base_;
  std::vector<double> q_;
  std::vector<int> finger_joints_;
  int tool_link_ = -1;
  struct ObjectState;
  std::vector<std::unique_ptr<ObjectState>> objects_;
  int held_ = -1;
  double finger_target_ = 0;
  Eigen::Isometry3d held_offset_ = Eigen::Isometry3d::Identity();
  double time_ = 0;
  std::vector<InkStroke> table_ink_;
};

}  // namespace ink
