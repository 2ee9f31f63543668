#pragma once
// A robot description loaded from a URDF file (urdfdom) with its meshes (assimp: OBJ, STL,
// DAE...). Library-neutral: links carry a render mesh and convex collision hulls in their
// own frame; joints carry origin, axis and limits. The Bullet world and the kinematics are
// built from this model.

#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/perception/triangle_mesh.h"

namespace ink {

/// One joint of the tree (URDF semantics: `origin` maps child-link coordinates into the parent
/// link at q = 0; the joint moves about/along `axis`, given in the child frame).
struct RobotJoint {
  enum class Type { Fixed, Revolute, Continuous, Prismatic };
  std::string name;
  Type type = Type::Fixed;
  int parent = -1;  ///< link index
  int child = -1;   ///< link index
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis{0, 0, 1};
  double lower = 0, upper = 0;  ///< position limits (continuous: -inf, +inf)
  double velocity = 0;          ///< speed limit (rad/s or m/s); 0 = none given
  double effort = 0;
  /// True for joints that move.
  bool movable() const { return type != Type::Fixed; }
};

/// One link: inertia, render mesh and collision hulls, all in the link frame.
struct RobotLink {
  std::string name;
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d inertia_diagonal = Eigen::Vector3d::Zero();  ///< about the COM (principal)
  TriangleMesh visual;
  std::vector<std::vector<Eigen::Vector3d>> collision_hulls;  ///< convex point sets
  int parent_joint = -1;
  std::vector<int> child_joints;
};

/// A loaded URDF robot.
class RobotModel {
 public:
  /// Loads a URDF file and every mesh it references (paths relative to the URDF's folder,
  /// absolute, file:// or package://name/... searched upwards from the URDF's folder).
  /// Throws ink::Error ("file:field: reason") when the file, a mesh or a value is invalid.
  static RobotModel load(const std::string& urdf_path);

  /// Robot name from the URDF.
  const std::string& name() const { return name_; }
  /// Links; index 0 is the root.
  const std::vector<RobotLink>& links() const { return links_; }
  /// Joints.
  const std::vector<RobotJoint>& joints() const { return joints_; }
  /// Index of a link by name, or -1.
  int link_index(const std::string& name) const;
  /// Index of a joint by name, or -1.
  int joint_index(const std::string& name) const;
  /// Joint indices from link `from` down to link `to` (which must descend from it);
  /// throws ink::Error when there is no such path.
  std::vector<int> chain(const std::string& from, const std::string& to) const;
  /// Pose of every link in the root frame for the given joint positions (indexed by joint;
  /// missing entries count as 0).
  std::vector<Eigen::Isometry3d> link_poses(const std::vector<double>& q) const;

 private:
  std::string name_;
  std::string path_;
  std::vector<RobotLink> links_;
  std::vector<RobotJoint> joints_;
};

}  // namespace ink
