#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "core/sim/arm_controller.h"
#include "core/sim/observer.h"
#include "core/sim/pick_place.h"
#include "core/sim/sim_world.h"

namespace ink {
namespace {

std::shared_ptr<const RobotModel> jaco() {
  static auto m = std::make_shared<const RobotModel>(
      RobotModel::load(std::string(INK_SOURCE_DIR) + "/resources/robots/j2n6s200/j2n6s200.urdf"));
  return m;
}

double uni(std::mt19937_64& rng, double a, double b) {
  return a + (b - a) * (static_cast<double>(rng() >> 11) / 9007199254740992.0);
}

Object make_object(ObjectKind kind) {
  Object o;
  o.id = to_string(kind);
  o.kind = kind;
  switch (kind) {
    case ObjectKind::Cuboid: o.size = {0.05, 0.04, 0.04}; break;
    case ObjectKind::Prism: o.size = {0.08, 0.06, 0.03}; break;
    case ObjectKind::Ramp:
      o.size = {0, 0.05, 0.02};
      o.deck_length = 0.06;
      o.slope_length = 0.04;
      break;
  }
  return o;
}

/// Smallest difference of two yaws for objects symmetric under a half turn.
double yaw_error(double a, double b) { return std::abs(std::remainder(a - b, M_PI)); }

TEST(SimWorld, ArmCollidersFollowKinematics) {
  Scene s = make_empty_scene(false);
  SimWorld w(s, jaco());
  ArmController arm(w);
  arm.reset_home();
  const Eigen::Isometry3d T = w.tool_pose();
  const Eigen::Isometry3d K = w.world_from_base() * arm.kinematics().forward(ArmController::home());
  EXPECT_LT((T.translation() - K.translation()).norm(), 1e-9);
  // Bullet's link colliders sit where the URDF kinematics puts the links.
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> q = w.joint_positions();
    for (double& v : q) v = uni(rng, 0.9, 5.3);
    w.set_joint_state(q, std::vector<double>(q.size(), 0.0));
    for (int l = 1; l < static_cast<int>(w.robot().links().size()); ++l) {
      if (w.robot().links()[l].name.find("finger") != std::string::npos) continue;
      const Eigen::Isometry3d a = w.collider_pose(l), b = w.link_pose(l);
      EXPECT_LT((a.translation() - b.translation()).norm(), 1e-5) << w.robot().links()[l].name;
      EXPECT_LT(Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle(), 1e-4) << w.robot().links()[l].name;
    }
  }
  arm.reset_home();
  // The arm at home does not touch anything.
  w.step(2);
  std::string what;
  EXPECT_LT(w.arm_penetration(&what), 1e-3) << what;
}

TEST(SimWorld, ObjectsRestAndReadBack) {
  Scene s = make_empty_scene(false);
  for (auto k : {ObjectKind::Cuboid, ObjectKind::Prism, ObjectKind::Ramp}) {
    Object o = make_object(k);
    o.pose = {0.2 + 0.2 * static_cast<int>(k), 0.3, 0.4};
    s.objects.push_back(o);
  }
  const Scene before = s;
  SimWorld w(s, jaco());
  w.step(240);
  const Scene after = w.to_scene();
  ASSERT_EQ(after.objects.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(after.objects[i].pose.x, before.objects[i].pose.x, 5e-4);
    EXPECT_NEAR(after.objects[i].pose.y, before.objects[i].pose.y, 5e-4);
    EXPECT_NEAR(after.objects[i].pose.yaw, before.objects[i].pose.yaw, 5e-3);
    EXPECT_NEAR(after.objects[i].z, 0.0, 1e-3);
  }
  EXPECT_EQ(w.spec().objects[0].pose.x, before.objects[0].pose.x);  // spec untouched
}

struct TrialResult {
  PrimitiveStatus pick = PrimitiveStatus::Ok, place = PrimitiveStatus::Ok;
  double pos_err = 1, yaw_err = 1;
  long steps = 0;
};

TrialResult pick_place_trial(ObjectKind kind, std::uint64_t seed, const Observer& obs, double* seconds = nullptr,
                             PickPlaceParams params = {}) {
  std::mt19937_64 rng(seed);
  Scene s = make_empty_scene(false);
  Object o = make_object(kind);
  o.pose = {uni(rng, 0.15, 0.65), uni(rng, 0.15, 0.50), uni(rng, -M_PI, M_PI)};
  s.objects.push_back(o);
  Pose2 target{uni(rng, 0.15, 0.65), uni(rng, 0.15, 0.50), uni(rng, -M_PI, M_PI)};
  while (std::hypot(target.x - o.pose.x, target.y - o.pose.y) < 0.15)
    target = {uni(rng, 0.15, 0.65), uni(rng, 0.15, 0.50), uni(rng, -M_PI, M_PI)};
  SimWorld w(s, jaco());
  ArmController arm(w);
  arm.reset_home();
  PickPlace pp(w, arm, params);
  TrialResult r;
  const auto t0 = std::chrono::steady_clock::now();
  r.pick = pp.pick(obs.observe(w).heightmap, o.pose.x, o.pose.y, o.pose.yaw);
  if (r.pick == PrimitiveStatus::Ok) r.place = pp.place(obs.observe(w).heightmap, target.x, target.y, target.yaw);
  r.steps = arm.steps();
  if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Scene after = w.to_scene();
  r.pos_err = std::hypot(after.objects[0].pose.x - target.x, after.objects[0].pose.y - target.y);
  r.yaw_err = yaw_error(after.objects[0].pose.yaw, target.yaw);
  return r;
}

TEST(PickPlace, OneCuboid) {
  Observer obs;
  double sec = 0;
  const TrialResult r = pick_place_trial(ObjectKind::Cuboid, 1, obs, &sec);
  std::printf("pick %s place %s err %.2f mm %.2f deg, %.2f s, %ld steps\n", to_string(r.pick),
              to_string(r.place), r.pos_err * 1e3, r.yaw_err * 180 / M_PI, sec, r.steps);
  EXPECT_EQ(r.pick, PrimitiveStatus::Ok);
  EXPECT_EQ(r.place, PrimitiveStatus::Ok);
  EXPECT_LT(r.pos_err, 0.005);
}

}  // namespace
}  // namespace ink
