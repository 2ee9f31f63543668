#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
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
    case ObjectKind::Cuboid:
      o.size = {0.05, 0.04, 0.04};
      break;
    case ObjectKind::Prism:
      o.size = {0.08, 0.06, 0.03};
      break;
    case ObjectKind::Ramp:
      o.size = {0, 0.05, 0.02};
      o.deck_length = 0.06;
      o.slope_length = 0.04;
      break;
  }
  return o;
}

/// An empty scene with one standard cuboid at (x, y), yaw 0.
Scene one_cuboid_at(double x, double y) {
  Scene s = make_empty_scene(false);
  Object o = make_object(ObjectKind::Cuboid);
  o.pose = {x, y, 0.0};
  s.objects.push_back(o);
  return s;
}

/// Smallest difference of two yaws for objects symmetric under a half turn.
double yaw_error(double a, double b) {
  return std::abs(std::remainder(a - b, M_PI));
}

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
      EXPECT_LT(Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle(), 1e-4)
          << w.robot().links()[l].name;
    }
  }
  arm.reset_home();
  // The arm at home does not touch anything and stays out of the workspace the cameras fuse.
  const auto poses = w.robot().link_poses(w.joint_positions());
  double max_y = -1;
  for (std::size_t l = 0; l < poses.size(); ++l)
    for (const auto& v : w.robot().links()[l].visual.vertices())
      max_y = std::max(max_y, (w.world_from_base() * poses[l] * v.cast<double>()).y());
  EXPECT_LT(max_y, 0.01);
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

TrialResult pick_place_trial(ObjectKind kind, std::uint64_t seed, const Observer& obs,
                             double* seconds = nullptr, PickPlaceParams params = {}) {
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
  PickPlaceRunner pp(w, arm, params);
  TrialResult r;
  const auto t0 = std::chrono::steady_clock::now();
  r.pick = pp.pick(obs.observe(w).heightmap, o.pose.x, o.pose.y, o.pose.yaw);
  if (r.pick == PrimitiveStatus::Ok)
    r.place = pp.place(obs.observe(w).heightmap, target.x, target.y, target.yaw);
  r.steps = arm.steps();
  if (seconds)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

class PickPlaceStats : public ::testing::TestWithParam<ObjectKind> {};

TEST_P(PickPlaceStats, HundredRandomTrials) {
  // 100 seeded trials: the object at a random pose, picked at its pose, placed at a random
  // target >= 15 cm away; success = both primitives ok and the object within 5 mm / 5 deg.
  const Observer obs;
  int ok = 0;
  double worst_pos = 0, worst_yaw = 0;
  std::map<std::string, int> failures;
  for (int t = 0; t < 100; ++t) {
    const TrialResult r = pick_place_trial(GetParam(), 1000 + t, obs);
    const bool good = r.pick == PrimitiveStatus::Ok && r.place == PrimitiveStatus::Ok &&
                      r.pos_err <= 0.005 && r.yaw_err <= 5 * M_PI / 180;
    ok += good;
    if (r.pick == PrimitiveStatus::Ok && r.place == PrimitiveStatus::Ok) {
      worst_pos = std::max(worst_pos, r.pos_err);
      worst_yaw = std::max(worst_yaw, r.yaw_err);
    }
    if (!good)
      ++failures[std::string(to_string(r.pick)) + "/" + to_string(r.place) +
                 (r.pos_err > 0.005 ? "/off" : "")];
  }
  std::printf("%s: %d/100 ok, worst landing %.2f mm %.2f deg\n", to_string(GetParam()), ok,
              worst_pos * 1e3, worst_yaw * 180 / M_PI);
  for (const auto& [k, v] : failures) std::printf("  failure %s: %d\n", k.c_str(), v);
  EXPECT_GE(ok, 95);
}

INSTANTIATE_TEST_SUITE_P(Kinds, PickPlaceStats,
                         ::testing::Values(ObjectKind::Cuboid, ObjectKind::Prism, ObjectKind::Ramp),
                         [](const auto& info) { return std::string(to_string(info.param)); });

/// Pick success over seeded trials with a calibration error of +/-5 mm in z (random sign) and
/// up to +/-3 mm in x and y injected into every commanded position.
int calibrated_picks(ObjectKind kind, bool heightmap_z, int trials, const Observer& obs) {
  int ok = 0;
  for (int t = 0; t < trials; ++t) {
    std::mt19937_64 rng(5000 + t);
    Scene s = make_empty_scene(false);
    Object o = make_object(kind);
    o.pose = {uni(rng, 0.15, 0.65), uni(rng, 0.15, 0.50), uni(rng, -M_PI, M_PI)};
    s.objects.push_back(o);
    PickPlaceParams p;
    p.calibration_error = {uni(rng, -0.003, 0.003), uni(rng, -0.003, 0.003),
                           (rng() & 1) ? 0.005 : -0.005};
    if (!heightmap_z) p.fixed_pick_z = 0.015;  // one nominal fingertip height for every object
    SimWorld w(s, jaco());
    ArmController arm(w);
    arm.reset_home();
    PickPlaceRunner pp(w, arm, p);
    const PrimitiveStatus st = pp.pick(obs.observe(w).heightmap, o.pose.x, o.pose.y, o.pose.yaw);
    ok += st == PrimitiveStatus::Ok && w.held() == 0;
    if (std::getenv("INK_TEST_VERBOSE"))
      std::printf("  %s e=(%.4f %.4f %.4f) -> %s\n", heightmap_z ? "hm" : "fixed",
                  p.calibration_error.x(), p.calibration_error.y(), p.calibration_error.z(),
                  to_string(st));
  }
  return ok;
}

TEST(PickPlace, RobustToCalibrationErrorWithHeightmapZ) {
  const Observer obs;
  const int n = 40;
  int hm_total = 0, fixed_total = 0;
  for (auto kind : {ObjectKind::Cuboid, ObjectKind::Prism, ObjectKind::Ramp}) {
    const int hm = calibrated_picks(kind, true, n, obs),
              fixed = calibrated_picks(kind, false, n, obs);
    std::printf("calibration error: %s pick success heightmap z %d/%d, fixed z %d/%d\n",
                to_string(kind), hm, n, fixed, n);
    hm_total += hm;
    fixed_total += fixed;
  }
  std::printf("calibration error: all kinds heightmap z %.1f%%, fixed z %.1f%%\n",
              100.0 * hm_total / (3 * n), 100.0 * fixed_total / (3 * n));
  EXPECT_GE(hm_total, 0.95 * 3 * n);
  EXPECT_GE(hm_total, fixed_total);
}

/// The rig's D415-like depth noise (inkctl sim --noise).
constexpr DepthNoise kD415Noise{0.0002, 0.0008};

/// One condition of the pick experiment: depth noise and/or calibration error.
struct PickCondition {
  const char* name;
  bool noise, calibration;
};
constexpr PickCondition kPickConditions[] = {
    {"depth noise", true, false}, {"calibration", false, true}, {"both", true, true}};

/// Pick outcomes over seeded trials.
struct PickTally {
  int ok = 0, trials = 0, into_surface = 0, attempts = 0;
  double min_clearance = 1;  ///< lowest true fingertip clearance over the trials (m)
  std::map<std::string, int> failures;
};

/// Seeded picks of one object (random pose and yaw, picked at its pose across its narrower
/// side, turned by `extra_turn`) under a condition: depth noise seeded per trial; calibration error
/// +/-5 mm in z (random sign) and up to +/-3 mm in x and y. Success = pick ok, the object held, and
/// the open fingertips never below the true surface under them.
PickTally seeded_picks(const Object& proto, PickCondition cond, int trials,
                       PickPlaceParams base = {}, SimOptions sim = {},
                       std::vector<bool>* outcomes = nullptr, double extra_turn = 0) {
  const Observer obs(default_rig_cameras(), Workspace{}, cond.noise ? kD415Noise : DepthNoise{});
  PickTally tally;
  for (int t = 0; t < trials; ++t) {
    std::mt19937_64 rng(9000 + t);
    Scene s = make_empty_scene(false);
    Object o = proto;
    o.pose = {uni(rng, 0.15, 0.65), uni(rng, 0.15, 0.50), uni(rng, -M_PI, M_PI)};
    s.objects.push_back(o);
    PickPlaceParams p = base;
    const Eigen::Vector3d err(uni(rng, -0.003, 0.003), uni(rng, -0.003, 0.003),
                              (rng() & 1) ? 0.005 : -0.005);
    if (cond.calibration) p.calibration_error = err;
    SimWorld w(s, jaco(), sim);
    ArmController arm(w);
    arm.reset_home();
    w.step(60);  // settle, as Environment::reset does
    PickPlaceRunner pp(w, arm, p);
    const double turn = (object_length(o) < o.size.y ? M_PI / 2 : 0.0) + extra_turn;
    const PrimitiveStatus st =
        pp.pick(obs.observe(w, 31 * t + 7).heightmap, o.pose.x, o.pose.y, o.pose.yaw + turn);
    const double clear = pp.last_tip_clearance();
    const bool into = std::isnan(clear) || clear <= 0;
    const bool good = st == PrimitiveStatus::Ok && w.held() == 0 && !into;
    // Held after the lift: still in the grasp, well above the table.
    const bool lifted = good && w.object_pose(0).translation().z() > 0.05;
    if (outcomes) outcomes->push_back(lifted);
    ++tally.trials;
    tally.ok += good;
    tally.attempts += pp.last_attempts();
    tally.into_surface += !std::isnan(clear) && clear <= 0;
    if (!std::isnan(clear)) tally.min_clearance = std::min(tally.min_clearance, clear);
    if (!good) ++tally.failures[to_string(st)];
    if (std::getenv("INK_TEST_VERBOSE"))
      std::printf("  %s %s t=%d e=(%.4f %.4f %.4f) z=%.2f mm h=%.2f mm clear=%.2f mm -> %s\n",
                  o.id.c_str(), cond.name, t, p.calibration_error.x(), p.calibration_error.y(),
                  p.calibration_error.z(), pp.last_pick_z() * 1e3, pp.last_estimate().height * 1e3,
                  clear * 1e3, to_string(st));
  }
  return tally;
}

/// Trials per kind and condition: INK_PICK_TRIALS (the documented table uses 50), default 6
/// so that the test stays a few seconds on CI.
int pick_trials() {
  const char* v = std::getenv("INK_PICK_TRIALS");
  return v && std::atoi(v) > 0 ? std::atoi(v) : 6;
}

TEST(PickPlace, PicksSurviveDepthNoiseAndCalibrationError) {
  // The paper's real-world failure mode: the pick z. Every kind, every condition >= 98 %, and no
  // pick drives the open fingertips into the surface below them.
  const int n = pick_trials();
  std::printf("| object | depth noise | calibration +/-5 mm z, +/-3 mm xy | both |\n");
  for (auto kind : {ObjectKind::Cuboid, ObjectKind::Prism, ObjectKind::Ramp}) {
    std::string row = std::string("| ") + to_string(kind);
    for (const PickCondition& c : kPickConditions) {
      const PickTally t = seeded_picks(make_object(kind), c, n);
      char cell[96];
      std::snprintf(cell, sizeof cell, " | %d/%d (%.0f %%), min clearance %.1f mm", t.ok, t.trials,
                    100.0 * t.ok / t.trials, t.min_clearance * 1e3);
      row += cell;
      for (const auto& [k, v] : t.failures)
        std::printf("  %s %s: %d %s\n", to_string(kind), c.name, v, k.c_str());
      EXPECT_GE(t.ok, 0.98 * t.trials) << to_string(kind) << " " << c.name;
      EXPECT_EQ(t.into_surface, 0) << to_string(kind) << " " << c.name;
    }
    std::printf("%s |\n", row.c_str());
  }
}

TEST(PickPlace, ContactAndConstraintGraspsOverTheSameSeededPicks) {
  // The same seeded picks with the paper's constraint grasp and with motor-driven fingers that
  // hold by contact and friction: success of each and how often they disagree (held well above
  // the table after the lift). The three kinds picked across their narrower side are the
  // documented comparison; the prism is also picked on its vertical end faces (across its
  // length), which the hinged fingers can hold, unlike its 45-degree slopes. One pick per cell
  // on CI; INK_PICK_TRIALS for the report (the documented table uses 50).
  const int n = std::getenv("INK_PICK_TRIALS") ? pick_trials() : 1;
  SimOptions contact;
  contact.contact_fingers = true;
  struct Row {
    const char* name;
    ObjectKind kind;
    double extra_turn;
    bool compared;  ///< part of the documented comparison (the three kinds, narrower side)
  };
  const Row rows[] = {{"cuboid", ObjectKind::Cuboid, 0.0, true},
                      {"prism", ObjectKind::Prism, 0.0, true},
                      {"ramp", ObjectKind::Ramp, 0.0, true},
                      {"prism on its end faces", ObjectKind::Prism, M_PI / 2, false}};
  int disagree = 0, total = 0, constraint_ok = 0, contact_ok = 0;
  int holdable = 0, holdable_ok = 0;  // cuboid, ramp, prism on its end faces
  std::printf("| object | depth noise | calibration | both |\n");
  for (const Row& r : rows) {
    std::string line = std::string("| ") + r.name;
    for (const PickCondition& c : kPickConditions) {
      std::vector<bool> a, b;
      seeded_picks(make_object(r.kind), c, n, {}, {}, &a, r.extra_turn);
      const PickTally t = seeded_picks(make_object(r.kind), c, n, {}, contact, &b, r.extra_turn);
      int d = 0;
      for (std::size_t i = 0; i < a.size(); ++i) d += a[i] != b[i];
      const int ca = static_cast<int>(std::count(a.begin(), a.end(), true)),
                cb = static_cast<int>(std::count(b.begin(), b.end(), true));
      char cell[160];
      std::snprintf(cell, sizeof cell, " | contact %d/%d, constraint %d/%d, disagree %d", cb, n, ca,
                    n, d);
      line += cell;
      for (const auto& [k, v] : t.failures) line += ", " + std::to_string(v) + " " + k;
      if (r.compared) {
        disagree += d;
        total += n;
        constraint_ok += ca;
        contact_ok += cb;
      }
      if (r.kind != ObjectKind::Prism || !r.compared) {
        holdable += n;
        holdable_ok += cb;
      }
      EXPECT_GE(ca, 0.98 * n) << r.name << " " << c.name;
      EXPECT_EQ(t.into_surface, 0) << r.name << " " << c.name;
    }
    std::printf("%s |\n", line.c_str());
  }
  std::printf(
      "grasp modes over %d seeded picks: constraint %d ok, contact %d ok, disagree %d "
      "(%.0f %%); contact on cuboid, ramp and prism end faces %d/%d\n",
      total, constraint_ok, contact_ok, disagree, 100.0 * disagree / total, holdable_ok, holdable);
  EXPECT_GE(holdable_ok, 0.9 * holdable);
}

TEST(PickPlace, ContactGraspPrismSlipsOnItsSlopes) {
  // What the constraint grasp cannot show: the hinged fingers closing on a prism's 45-degree
  // slopes. Closing moves each fingertip in and up, almost along the slope, so the squeeze
  // drives the pads up the slopes instead of pressing on them, and holding a 45-degree wedge
  // needs friction > 1 even for flat pads: the pads touch the slopes, then slide up and off
  // while the gripper lifts and the prism stays on the table (dropped). The constraint grasp
  // holds the same pick.
  const Observer obs;
  Scene s = make_empty_scene(false);
  Object o = make_object(ObjectKind::Prism);
  o.pose = {0.4, 0.3, 0.0};
  s.objects.push_back(o);
  PickPlaceParams p;
  p.fixed_pick_z = 0.009;  // low enough that the pads meet the slopes
  for (bool contact : {false, true}) {
    SimOptions opt;
    opt.contact_fingers = contact;
    SimWorld w(s, jaco(), opt);
    ArmController arm(w);
    arm.reset_home();
    w.step(60);
    PickPlaceRunner pp(w, arm, p);
    bool touched = false;
    pp.set_on_grasp([&] { touched = w.fingers_touch(0); });
    const PrimitiveStatus st = pp.pick(obs.observe(w).heightmap, 0.4, 0.3, 0.0);
    if (!contact) {
      EXPECT_EQ(st, PrimitiveStatus::Ok);
      continue;
    }
    EXPECT_TRUE(touched);  // both pads were on the slopes when the lift began
    EXPECT_EQ(st, PrimitiveStatus::Dropped);
    EXPECT_LT(w.object_pose(0).translation().z(), 0.005);  // still on the table
  }
}

/// The 12 mm ramp of the shipped scenes.
Object shipped_low_ramp() {
  Object ramp = make_object(ObjectKind::Ramp);
  ramp.id = "ramp12";
  ramp.size = {0, 0.06, 0.012};
  ramp.deck_length = 0.05;
  ramp.slope_length = 0.045;
  return ramp;
}

TEST(PickPlace, ShippedLowRampSurvivesDepthNoise) {
  // The 12 mm ramp of the shipped scenes leaves a window of 4 mm between "tips clear the table"
  // and "5 mm of pad engage": depth noise alone (which lifted the noisy maximum by 2.7 mm and
  // failed 17 of 18 shipped runs) must not matter.
  const PickTally t = seeded_picks(shipped_low_ramp(), kPickConditions[0], 2 * pick_trials());
  std::printf("12 mm ramp under depth noise: %d/%d, min clearance %.1f mm\n", t.ok, t.trials,
              t.min_clearance * 1e3);
  EXPECT_GE(t.ok, 0.98 * t.trials);
  EXPECT_EQ(t.into_surface, 0);
}

TEST(PickPlace, RegraspHeightsAreSafeAndSureForEveryZError) {
  // pick_attempts() for a low object: whatever the z error within +/-z_uncertainty, the tips
  // stay at least finger_clearance above the surface on every attempt the pick makes (it makes
  // the next only when the one before closed on nothing, i.e. was too high) and one engages,
  // unless max_pick_attempts runs out first (a 9 mm object leaves a 1 mm window: 10 closes).
  PickPlaceParams p;
  p.z_uncertainty = 0.005;
  for (double height : {0.009, 0.0105, 0.012, 0.015}) {
    PickEstimate e;
    e.surface = 0.001;
    e.top = e.surface + height;
    e.height = height;
    e.z = 0.5 * (e.surface + p.finger_clearance + e.top - p.min_engagement);
    const std::vector<double> z = pick_attempts(e, p);
    ASSERT_GE(z.size(), 2u) << height;
    const bool capped = height < 0.01;
    EXPECT_EQ(z.size(), capped ? static_cast<std::size_t>(p.max_pick_attempts) : z.size());
    const double lo = e.surface + p.finger_clearance, hi = e.top - p.min_engagement;
    for (double err = -p.z_uncertainty; err <= p.z_uncertainty + 1e-12; err += 1e-4) {
      bool engaged = false;
      for (double c : z) {
        EXPECT_GE(c + err, lo - 1e-9) << "height " << height << " err " << err;
        if (c + err <= hi) {
          engaged = true;
          break;
        }
      }
      if (!capped) {
        EXPECT_TRUE(engaged) << "height " << height << " err " << err;
      }
    }
  }
  // Tall objects, and a rig whose z is trusted, keep the single open-loop height.
  PickEstimate tall;
  tall.top = tall.height = 0.04;
  tall.z = 0.02;
  EXPECT_EQ(pick_attempts(tall, p), std::vector<double>{0.02});
  PickEstimate low;
  low.top = low.height = 0.012;
  low.z = 0.005;
  EXPECT_EQ(pick_attempts(low, PickPlaceParams{}), std::vector<double>{0.005});
}

TEST(PickPlace, ShippedLowRampSurvivesCalibrationErrorByRegrasping) {
  // Open loop, no single z takes +/-5 mm on the 12 mm ramp (window 4 mm): too high closes on
  // nothing, too low drives the tips into the table. With the rig's z uncertainty given, the
  // pick starts high and goes down after each empty close.
  const int n = 2 * pick_trials();
  PickPlaceParams open_loop, regrasp;
  regrasp.z_uncertainty = 0.005;
  for (const PickCondition& c : {kPickConditions[1], kPickConditions[2]}) {
    const PickTally before = seeded_picks(shipped_low_ramp(), c, n, open_loop);
    const PickTally t = seeded_picks(shipped_low_ramp(), c, n, regrasp);
    std::printf("12 mm ramp, %s: open loop %d/%d (%d into the surface), regrasp %d/%d, "
                "%.2f closes per pick, min clearance %.1f mm\n",
                c.name, before.ok, n, before.into_surface, t.ok, n,
                static_cast<double>(t.attempts) / n, t.min_clearance * 1e3);
    EXPECT_LT(before.ok, 0.98 * n) << c.name;  // why the regrasp exists
    EXPECT_GE(t.ok, 0.98 * n) << c.name;
    EXPECT_EQ(t.into_surface, 0) << c.name;
  }
}

/// Sum over the finger-object contacts of finger f (-1: both): normal force and the vertical
/// component of the friction force on the object (N).
std::pair<double, double> finger_forces(const std::vector<FingerContact>& contacts, int f) {
  double n = 0, fz = 0;
  for (const FingerContact& c : contacts)
    if (f < 0 || c.finger == f) {
      n += c.normal_force;
      fz += c.friction.z();
    }
  return {n, fz};
}

TEST(PickPlace, ContactGraspHoldsByFriction) {
  // Motor-driven fingers (SimOptions::contact_fingers) hold a cuboid and a ramp across their
  // vertical sides and a prism on its vertical end faces by friction alone: the object rises
  // 10 cm with the gripper, the pads' friction carries its weight, the squeeze is what the
  // finger motors give, both fingers stay at one angle, and the place lands where asked.
  const Observer obs;
  SimOptions contact;
  contact.contact_fingers = true;
  struct Case {
    ObjectKind kind;
    double turn;  ///< pick yaw relative to the object's
  };
  for (const Case& c : {Case{ObjectKind::Cuboid, 0.0}, Case{ObjectKind::Ramp, 0.0},
                        Case{ObjectKind::Prism, M_PI / 2}}) {
    SCOPED_TRACE(to_string(c.kind));
    Scene s = make_empty_scene(false);
    Object o = make_object(c.kind);
    o.pose = {0.4, 0.3, 0.3};
    s.objects.push_back(o);
    SimWorld w(s, jaco(), contact);
    ArmController arm(w);
    arm.reset_home();
    w.step(60);
    PickPlaceRunner pp(w, arm);
    std::vector<FingerContact> closed;
    pp.set_on_grasp([&] { closed = w.finger_contacts(); });
    ASSERT_EQ(pp.pick(obs.observe(w).heightmap, 0.4, 0.3, 0.3 + c.turn), PrimitiveStatus::Ok);
    ASSERT_EQ(w.held(), 0);
    const double weight = w.object_mass(0) * 9.81;
    EXPECT_GT(w.object_pose(0).translation().z(), 0.10);  // lifted with the gripper
    const auto& q = w.joint_positions();
    EXPECT_NEAR(q[w.finger_joints()[0]], q[w.finger_joints()[1]], 0.01);  // geared together
    const auto held = w.finger_contacts();
    for (int f : {0, 1}) {
      // Each pad squeezes with about the motor's 0.2 N m over the 6.5 cm finger (3 N).
      EXPECT_GT(finger_forces(held, f).first, 2.0) << "finger " << f;
      EXPECT_LT(finger_forces(held, f).first, 4.5) << "finger " << f;
    }
    // Held by friction: the pads' friction carries the weight (the object is at rest).
    EXPECT_NEAR(finger_forces(held, -1).second, weight, 0.1 * weight);
    // Closing on the table, the pads do not rub the object down into it (before, with the
    // falling arm and GJK contacts 2-5 mm deep, they pressed it down with 4-8 N).
    EXPECT_GT(finger_forces(closed, -1).second, -weight);
    std::printf(
        "contact grasp %s: %.3f kg, squeeze %.2f / %.2f N, friction up %.3f N held, "
        "%.3f N at the close\n",
        to_string(c.kind), w.object_mass(0), finger_forces(held, 0).first,
        finger_forces(held, 1).first, finger_forces(held, -1).second,
        finger_forces(closed, -1).second);
    ASSERT_EQ(pp.place(obs.observe(w).heightmap, 0.3, 0.4, 0.5 + c.turn), PrimitiveStatus::Ok);
    // Released: the fingers opened and the object stays on the table where it was placed.
    EXPECT_EQ(w.held(), -1);
    EXPECT_TRUE(w.finger_contacts().empty());
    EXPECT_LT(q[w.finger_joints()[0]], 0.01);
    const Scene after = w.to_scene();
    EXPECT_EQ(after.objects[0].z, 0.0);
    EXPECT_LT(std::hypot(after.objects[0].pose.x - 0.3, after.objects[0].pose.y - 0.4), 0.005);
  }
}

TEST(PickPlace, StatusesOfFailedPrimitives) {
  const Observer obs;
  const Scene s = one_cuboid_at(0.4, 0.3);
  SimWorld w(s, jaco());
  ArmController arm(w);
  arm.reset_home();
  PickPlaceRunner pp(w, arm);
  const FusedHeightmap hm = obs.observe(w).heightmap;
  EXPECT_EQ(pp.place(hm, 0.3, 0.3, 0), PrimitiveStatus::NothingGrasped);  // nothing held
  EXPECT_EQ(pp.pick(hm, 0.2, 0.45, 0), PrimitiveStatus::NothingGrasped);  // empty table
  EXPECT_EQ(pp.pick(hm, 0.4, 1.4, 0), PrimitiveStatus::Unreachable);      // beyond reach
  EXPECT_EQ(w.held(), -1);
  // Commanded 3 cm too low: the open fingertips would go through the table.
  pp.params().calibration_error = {0, 0, -0.03};
  EXPECT_EQ(pp.pick(hm, 0.4, 0.3, 0), PrimitiveStatus::Collision);
  pp.params().calibration_error = {0, 0, 0};
  ASSERT_EQ(pp.pick(hm, 0.4, 0.3, 0), PrimitiveStatus::Ok);
  EXPECT_EQ(w.held(), 0);
}

TEST(PickPlace, ArmHittingAnObjectIsACollision) {
  // A straight descent of the gripper into the top of a 12 cm immovable block: the hand
  // (fingers are visual only) meets it and the motion stops with Collision.
  const Observer obs;
  Scene s = make_empty_scene(false);
  Object wall = make_object(ObjectKind::Cuboid);
  wall.size = {0.20, 0.20, 0.12};
  wall.pose = {0.4, 0.3, 0};
  wall.movable = false;
  s.objects.push_back(wall);
  SimWorld w(s, jaco());
  ArmController arm(w);
  arm.reset_home();
  const IkResult above = arm.solve({0.4, 0.3, 0.35}, 0, arm.joints());
  ASSERT_EQ(above.status, IkStatus::Ok);
  ASSERT_EQ(arm.move_joints(above.q), MotionStatus::Ok);
  EXPECT_EQ(arm.move_line({0.4, 0.3, 0.05}, 0), MotionStatus::Collision);
}

TEST(PickPlace, DeterministicForTheSameSeed) {
  const Observer obs;
  const TrialResult a = pick_place_trial(ObjectKind::Prism, 77, obs),
                    b = pick_place_trial(ObjectKind::Prism, 77, obs);
  EXPECT_EQ(a.pos_err, b.pos_err);
  EXPECT_EQ(a.yaw_err, b.yaw_err);
  EXPECT_EQ(a.steps, b.steps);
}

TEST(SimWorld, RampDeckAndSlopesAreSurfaces) {
  // A block dropped onto the ramp's deck rests on the deck; one dropped onto a slope slides
  // down or rests on the slope, never sinking through it.
  Scene s = make_empty_scene(false);
  Object ramp = make_object(ObjectKind::Ramp);
  ramp.pose = {0.4, 0.3, 0.0};
  s.objects.push_back(ramp);
  Object block = make_object(ObjectKind::Cuboid);
  block.size = {0.03, 0.03, 0.02};
  block.pose = {0.4, 0.3, 0.0};
  block.z = ramp.size.z + 0.003;
  s.objects.push_back(block);
  SimWorld w(s, jaco());
  w.step(240);
  const Scene after = w.to_scene();
  EXPECT_NEAR(after.objects[1].z, ramp.size.z, 1.5e-3);
  EXPECT_NEAR(after.objects[1].pose.x, 0.4, 2e-3);
  // The world's read-back terrain shows the block on the deck.
  Observer obs;
  const FusedHeightmap hm = obs.observe(w).heightmap;
  EXPECT_NEAR(hm.at(static_cast<int>(0.4 / 0.0025), static_cast<int>(0.3 / 0.0025)),
              ramp.size.z + 0.02, 2e-3);
}

TEST(SimWorld, InkOnADeckMovesWithTheRamp) {
  Scene s = make_empty_scene(false);
  Object ramp = make_object(ObjectKind::Ramp);
  ramp.pose = {0.35, 0.30, 0.0};
  s.objects.push_back(ramp);
  SimWorld w(s, jaco());
  ArmController arm(w);
  arm.reset_home();
  w.step(30);
  InkStroke st;
  st.points = {
      {0.25, 0.30, 0.0}, {0.30, 0.30, 0.0}, {0.32, 0.30, ramp.size.z}, {0.38, 0.30, ramp.size.z}};
  w.add_stroke(st);
  Scene before = w.to_scene();
  // Table part and ramp part, split at the ramp's foot (x = 0.28): from there the stroke is
  // on the slope (its z = 0 at x = 0.30 is inside the slope, the slope's top is what it meets).
  ASSERT_EQ(before.strokes.size(), 2u);
  EXPECT_LT(before.strokes[0].points.front().z, 0.001);
  EXPECT_NEAR(before.strokes[0].points.back().x, 0.28, 0.001);
  EXPECT_NEAR(before.strokes[1].points.front().x, 0.28, 0.001);
  EXPECT_GT(before.strokes[1].points.back().z, 0.019);
  // Move the ramp 10 cm in +y: the ramp's ink moves along, the table's ink stays.
  PickPlaceRunner pp(w, arm);
  Observer obs;
  ASSERT_EQ(pp.pick(obs.observe(w).heightmap, 0.35, 0.30, 0.0), PrimitiveStatus::Ok);
  ASSERT_EQ(pp.place(obs.observe(w).heightmap, 0.35, 0.40, 0.0), PrimitiveStatus::Ok);
  const Scene after = w.to_scene();
  ASSERT_EQ(after.strokes.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const bool on_ramp = before.strokes[i].points.back().z > 0.01;
    for (std::size_t k = 0; k < before.strokes[i].points.size(); ++k) {
      const Vec3 a = before.strokes[i].points[k], b = after.strokes[i].points[k];
      EXPECT_NEAR(b.y - a.y, on_ramp ? 0.10 : 0.0, 0.003);
      EXPECT_NEAR(b.z, a.z, 0.002);
    }
  }
  // ... and the next observation shows it on the deck at the new place.
  const FusedHeightmap hm = obs.observe(w).heightmap;
  const std::uint8_t* px = &hm.rgb[3 * (static_cast<std::size_t>(0.40 / 0.0025) * hm.cols +
                                        static_cast<int>(0.36 / 0.0025))];
  EXPECT_LT(px[0], 60);
}

TEST(PickPlace, LowRampIsPickedStraightDownOnlyWithinTheGraspReach) {
  // The task generators' ramp (12 mm deck, 60 mm wide) parked with its axis tangential to the
  // base, so that the fingers close along the radial direction. At the limits of
  // scene.robot.grasp_reach the pick goes straight down; closer to the base (where the
  // generator used to park ramps) or farther away the grasp IK tilts the gripper, one open
  // fingertip lands 15 mm lower, below the table, and the pick stops with Collision.
  const Observer obs;
  const RobotPlacement rp;
  auto pick = [&](double r, double theta, double* clearance) {
    Scene s = make_empty_scene(false);
    const Pose2 at{rp.base.x + r * std::cos(theta), rp.base.y + r * std::sin(theta),
                   theta + M_PI / 2};
    s.objects.push_back(make_ramp("ramp", at, 0.06, 0.012, 0.05, 0.045));
    SimWorld w(s, jaco());
    ArmController arm(w);
    arm.reset_home();
    w.step(60);
    PickPlaceRunner pp(w, arm);
    const PrimitiveStatus st = pp.pick(obs.observe(w).heightmap, at.x, at.y, at.yaw);
    *clearance = pp.last_tip_clearance();
    return st;
  };
  double c = 0;
  for (double theta : {1.2, M_PI / 2, 1.94}) {
    EXPECT_EQ(pick(rp.grasp_reach_min, theta, &c), PrimitiveStatus::Ok) << theta;
    EXPECT_GT(c, 0.002) << theta;
  }
  for (double theta : {1.128, 2.013}) {  // the outer limit crosses the table near its corners
    EXPECT_EQ(pick(rp.grasp_reach_max, theta, &c), PrimitiveStatus::Ok) << theta;
    EXPECT_GT(c, 0.002) << theta;
  }
  EXPECT_EQ(pick(0.17, M_PI / 2, &c), PrimitiveStatus::Collision);  // draw-above-circuit seed 10
  EXPECT_LT(c, 0.0);
  EXPECT_EQ(pick(0.709, 1.11, &c), PrimitiveStatus::Collision);  // all-in-one seed 38
  EXPECT_LT(c, 0.0);
}

TEST(PickPlace, HeldObjectPushedIntoTheTableIsACollision) {
  // Holding a block and driving the gripper down into the table: what the arm holds counts as
  // part of the arm, so the motion stops with Collision.
  const Observer obs;
  const Scene s = one_cuboid_at(0.4, 0.3);
  SimWorld w(s, jaco());
  ArmController arm(w);
  arm.reset_home();
  PickPlaceRunner pp(w, arm);
  ASSERT_EQ(pp.pick(obs.observe(w).heightmap, 0.4, 0.3, 0.0), PrimitiveStatus::Ok);
  ASSERT_EQ(w.held(), 0);
  EXPECT_EQ(arm.move_line({0.4, 0.3, -0.01}, 0.0), MotionStatus::Collision);
  EXPECT_GT(w.tool_pose().translation().z(), 0.01);  // stopped before going through
}

TEST(PickPlace, TooHeavyObjectIsDropped) {
  // A 2.4 t "block": the grasp constraint's impulse limit cannot carry it, it slips out while
  // lifting and pick reports Dropped.
  const Observer obs;
  const Scene s = one_cuboid_at(0.4, 0.3);
  SimOptions heavy;
  heavy.object_density = 3.0e7;
  SimWorld w(s, jaco(), heavy);
  ArmController arm(w);
  arm.reset_home();
  PickPlaceRunner pp(w, arm);
  EXPECT_EQ(pp.pick(obs.observe(w).heightmap, 0.4, 0.3, 0.0), PrimitiveStatus::Dropped);
  EXPECT_EQ(w.held(), -1);
}

}  // namespace
}  // namespace ink
