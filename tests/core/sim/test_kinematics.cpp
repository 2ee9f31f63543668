#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/sim/arm_kinematics.h"
#include "core/scene/scene.h"
#include "core/sim/robot_model.h"
#include "core/util/error.h"

namespace ink {
namespace {

const std::string kUrdf = std::string(INK_SOURCE_DIR) + "/resources/robots/j2n6s200/j2n6s200.urdf";
constexpr const char* kBase = "j2n6s200_link_base";
constexpr const char* kTip = "j2n6s200_end_effector";

/// Classic DH forward kinematics straight from the DESIGN.md table.
Eigen::Isometry3d dh_forward(const std::vector<double>& q) {
  const double a[6][3] = {{M_PI / 2, 0, 0.2755},   {M_PI, 0.41, 0},         {M_PI / 2, 0, -0.0098},
                          {M_PI / 3, 0, -0.25008}, {M_PI / 3, 0, -0.08556}, {M_PI, 0, -0.20278}};
  const double th[6] = {-q[0], q[1] - M_PI / 2, q[2] + M_PI / 2,
                        q[3],  q[4] - M_PI,     q[5] + M_PI / 2};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
    A.rotate(Eigen::AngleAxisd(th[i], Eigen::Vector3d::UnitZ()));
    A.translate(Eigen::Vector3d(0, 0, a[i][2]));
    A.translate(Eigen::Vector3d(a[i][1], 0, 0));
    A.rotate(Eigen::AngleAxisd(a[i][0], Eigen::Vector3d::UnitX()));
    T = T * A;
  }
  return T;
}

/// Base of the arm in the world (scene.robot default: (0.40, -0.10, 0), yaw pi/2).
Eigen::Isometry3d world_from_base() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.40, -0.10, 0.0);
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

/// Gripper pointing straight down at (x, y, z), fingers closing across `yaw`.
Eigen::Isometry3d top_down(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

const std::vector<double> kHome = {4.71, 2.84, 0.90, 4.0, 1.5, 1.5};

TEST(RobotModel, LoadsJacoWithMeshes) {
  const RobotModel m = RobotModel::load(kUrdf);
  EXPECT_EQ(m.name(), "j2n6s200");
  EXPECT_EQ(m.links().size(), 10u);  // base, 6 links, end effector, 2 fingers
  for (const auto& l : m.links()) {
    EXPECT_GT(l.visual.size(), 10u) << l.name;
    EXPECT_EQ(l.collision_hulls.size(), 1u) << l.name;
    EXPECT_GT(l.mass, 0) << l.name;
  }
  const RobotJoint& j2 = m.joints()[m.joint_index("j2n6s200_joint_2")];
  EXPECT_NEAR(j2.lower, 47 * M_PI / 180, 1e-6);
  EXPECT_NEAR(j2.upper, 313 * M_PI / 180, 1e-6);
  EXPECT_NEAR(j2.velocity, 36 * M_PI / 180, 1e-6);
  const RobotJoint& j5 = m.joints()[m.joint_index("j2n6s200_joint_5")];
  EXPECT_EQ(j5.type, RobotJoint::Type::Continuous);
  EXPECT_NEAR(j5.velocity, 48 * M_PI / 180, 1e-6);
  const RobotJoint& f = m.joints()[m.joint_index("j2n6s200_joint_finger_1")];
  EXPECT_NEAR(f.upper, 1.4, 1e-9);
}

TEST(RobotModel, LoadsAnotherUrdfWithStlMesh) {
  const auto dir =
      std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + "ink_two_link");
  std::filesystem::create_directories(dir / "meshes");
  {  // A unit-ish tetrahedron as ASCII STL.
    std::ofstream stl(dir / "meshes" / "tet.stl");
    stl << "solid tet\n";
    const double v[4][3] = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
    const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (auto& t : f) {
      stl << " facet normal 0 0 0\n  outer loop\n";
      for (int k : t) stl << "   vertex " << v[k][0] << " " << v[k][1] << " " << v[k][2] << "\n";
      stl << "  endloop\n endfacet\n";
    }
    stl << "endsolid tet\n";
  }
  {
    std::ofstream u(dir / "two_link.urdf");
    u << R"(<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"><visual><geometry><box size="0.1 0.1 0.05"/></geometry></visual></link>
  <link name="upper">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://two_link/meshes/tet.stl" scale="2 2 2"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/tet.stl"/></geometry></collision>
  </link>
  <link name="tip"><visual><geometry><cylinder radius="0.01" length="0.05"/></geometry></visual></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="tip"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>)";
  }
  const RobotModel m = RobotModel::load((dir / "two_link.urdf").string());
  ASSERT_EQ(m.links().size(), 3u);
  EXPECT_EQ(m.links()[1].visual.size(), 4u);
  float maxc = 0;
  for (const auto& v : m.links()[1].visual.vertices()) maxc = std::max(maxc, v.maxCoeff());
  EXPECT_NEAR(maxc, 0.2, 1e-6);  // scale 2 applied
  EXPECT_EQ(m.links()[1].collision_hulls[0].size(), 12u);
  ArmKinematics k(m, "base", "tip");
  EXPECT_EQ(k.dof(), 2);
  const Eigen::Isometry3d T = k.forward({M_PI / 2, 0});
  EXPECT_NEAR(T.translation().y(), 0.3, 1e-12);
  EXPECT_NEAR(T.translation().z(), 0.1, 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(RobotModel, BadFilesRaiseErrors) {
  EXPECT_THROW(RobotModel::load("/nonexistent.urdf"), Error);
  const auto p =
      std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + "ink_bad.urdf");
  std::ofstream(p)
      << R"(<robot name="r"><link name="a"><visual><geometry><mesh filename="missing.obj"/></geometry></visual></link></robot>)";
  try {
    RobotModel::load(p.string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "link[a].visual[0]");
  }
  std::ofstream(p) << "<robot";
  EXPECT_THROW(RobotModel::load(p.string()), Error);
  std::filesystem::remove(p);
}

TEST(ArmKinematics, UrdfMatchesDhTable) {
  const RobotModel m = RobotModel::load(kUrdf);
  ArmKinematics k(m, kBase, kTip);
  ASSERT_EQ(k.dof(), 6);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 2 * M_PI);
  for (int i = 0; i < 50; ++i) {
    std::vector<double> q(6);
    for (double& v : q) v = u(rng);
    const Eigen::Isometry3d a = k.forward(q), b = dh_forward(q);
    EXPECT_LT((a.matrix() - b.matrix()).norm(), 1e-9);
  }
}

TEST(ArmKinematics, ReachesRandomReachablePoses) {
  // 200 poses over the workspace: random joint vectors within the limits whose gripper ends
  // up above the workspace (0 <= x <= 0.8, 0 <= y <= 0.6, 0.01 <= z <= 0.25, pointing down
  // within 45 degrees), so each pose is reachable by construction. IK starts from home.
  const RobotModel m = RobotModel::load(kUrdf);
  ArmKinematics k(m, kBase, kTip);
  const Eigen::Isometry3d W = world_from_base(), B = W.inverse();
  std::mt19937_64 rng(11);
  int found = 0, ok = 0, tries = 0;
  double worst_p = 0, worst_a = 0;
  while (found < 200 && tries < 2000000) {
    ++tries;
    std::vector<double> q(6);
    for (int i = 0; i < 6; ++i) {
      const double lo = std::isfinite(k.lower()[i]) ? k.lower()[i] : 0.0;
      const double hi = std::isfinite(k.upper()[i]) ? k.upper()[i] : 2 * M_PI;
      q[i] = lo + (hi - lo) * (static_cast<double>(rng() >> 11) / 9007199254740992.0);
    }
    const Eigen::Isometry3d T = W * k.forward(q);
    const Eigen::Vector3d p = T.translation();
    if (p.x() < 0 || p.x() > 0.8 || p.y() < 0 || p.y() > 0.6 || p.z() < 0.01 || p.z() > 0.25)
      continue;
    if (T.linear().col(2).z() > -std::cos(M_PI / 4)) continue;
    ++found;
    const IkResult r = k.inverse(B * T, kHome);
    if (r.status != IkStatus::Ok) continue;
    const Eigen::Isometry3d R = W * k.forward(r.q);
    const double ep = (R.translation() - p).norm();
    const double ea = Eigen::AngleAxisd(R.linear().transpose() * T.linear()).angle();
    worst_p = std::max(worst_p, ep);
    worst_a = std::max(worst_a, ea);
    ok += (ep <= 0.001 && ea <= M_PI / 180 && k.within_limits(r.q));
  }
  ASSERT_EQ(found, 200);
  std::printf("IK: %d/200 reached, worst %.4f mm, %.4f deg\n", ok, worst_p * 1e3,
              worst_a * 180 / M_PI);
  EXPECT_EQ(ok, 200);
}

TEST(ArmKinematics, GraspPosesCoverTheWorkspace) {
  // The gripper pointing down (tilted up to 0.6 rad towards or away from the base where
  // straight down is out of reach) at grasp height reaches a 5 cm grid over the whole
  // 0.8 x 0.6 m workspace at any yaw from the default base placement.
  const RobotModel m = RobotModel::load(kUrdf);
  ArmKinematics k(m, kBase, kTip);
  const Eigen::Isometry3d B = world_from_base().inverse();
  int n = 0, ok = 0;
  for (double x = 0; x <= 0.8001; x += 0.05)
    for (double y = 0; y <= 0.6001; y += 0.05)
      for (double z : {0.01, 0.15})
        for (double yaw : {0.0, 1.2, 2.4}) {
          ++n;
          IkResult r;
          for (double tilt : {0.0, 0.3, -0.3, 0.6, -0.6}) {
            const Eigen::Vector3d radial = Eigen::Vector3d(x - 0.40, y + 0.10, 0).normalized();
            const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(radial);
            Eigen::Isometry3d T = top_down(x, y, z, yaw);
            T.linear() = Eigen::AngleAxisd(tilt, axis).toRotationMatrix() * T.linear();
            r = k.inverse(B * T, kHome);
            if (r.status == IkStatus::Ok) break;
          }
          ok += r.status == IkStatus::Ok;
          if (r.status != IkStatus::Ok)
            std::printf("unreachable %.2f %.2f %.2f yaw %.1f (err %.1f mm)\n", x, y, z, yaw,
                        r.position_error * 1e3);
        }
  EXPECT_EQ(ok, n);
}

TEST(ArmKinematics, StraightDownExactlyWithinTheGraspReach) {
  // scene.robot.grasp_reach is the arm's: at its limits the gripper points straight down at
  // every height from 5 mm to 20 cm, fingers closing along or across the radial direction; 1 cm
  // outside it some height needs a tilted gripper.
  const RobotModel m = RobotModel::load(kUrdf);
  ArmKinematics k(m, kBase, kTip);
  const Eigen::Isometry3d B = world_from_base().inverse();
  const RobotPlacement rp;
  auto column = [&](double r, double theta) {
    const double x = rp.base.x + r * std::cos(theta), y = rp.base.y + r * std::sin(theta);
    for (double z = 0.005; z <= 0.2051; z += 0.02)
      for (double yaw : {theta, theta + M_PI / 2}) {
        bool ok = false;
        for (double yw : {yaw, yaw + M_PI})
          ok = ok || k.inverse(B * top_down(x, y, z, yw), kHome).status == IkStatus::Ok;
        if (!ok) return false;
      }
    return true;
  };
  for (double theta : {1.1, 1.5708, 2.0}) {
    EXPECT_TRUE(column(rp.grasp_reach_min, theta)) << theta;
    EXPECT_TRUE(column(rp.grasp_reach_max, theta)) << theta;
    EXPECT_FALSE(column(rp.grasp_reach_min - 0.01, theta)) << theta;
    EXPECT_FALSE(column(rp.grasp_reach_max + 0.01, theta)) << theta;
  }
}

TEST(ArmKinematics, FarPoseIsUnreachable) {
  const RobotModel m = RobotModel::load(kUrdf);
  ArmKinematics k(m, kBase, kTip);
  const IkResult r = k.inverse(world_from_base().inverse() * top_down(0.4, 1.3, 0.05, 0), kHome);
  EXPECT_EQ(r.status, IkStatus::Unreachable);
}

}  // namespace
}  // namespace ink
