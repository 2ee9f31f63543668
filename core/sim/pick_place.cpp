#include "core/sim/pick_place.h"

#include <algorithm>
#include <cmath>

namespace ink {

const char* to_string(PrimitiveStatus s) {
  switch (s) {
    case PrimitiveStatus::Ok:
      return "ok";
    case PrimitiveStatus::NothingGrasped:
      return "nothing grasped";
    case PrimitiveStatus::Unreachable:
      return "unreachable";
    case PrimitiveStatus::Collision:
      return "collision";
    case PrimitiveStatus::Dropped:
      return "dropped";
  }
  return "?";
}

const char* to_string(GraspMode m) {
  return m == GraspMode::Contact ? "contact" : "constraint";
}

bool parse_grasp_mode(const std::string& s, GraspMode* out) {
  if (s == "constraint")
    *out = GraspMode::Constraint;
  else if (s == "contact")
    *out = GraspMode::Contact;
  else
    return false;
  return true;
}

PickPlaceRunner::PickPlaceRunner(SimWorld& world, ArmController& arm, PickPlaceParams params)
    : world_(world), arm_(arm), p_(params) {}

namespace {

/// Heights of the heightmap pixels whose centres lie within r (plus half a pixel) of (x, y).
std::vector<float> heights_within(const FusedHeightmap& hm, double x, double y, double r) {
  const double res = hm.resolution;
  const int c0 = std::max(0, static_cast<int>(std::floor((x - r) / res)));
  const int c1 = std::min(hm.cols - 1, static_cast<int>(std::floor((x + r) / res)));
  const int r0 = std::max(0, static_cast<int>(std::floor((y - r) / res)));
  const int r1 = std::min(hm.rows - 1, static_cast<int>(std::floor((y + r) / res)));
  std::vector<float> out;
  for (int rr = r0; rr <= r1; ++rr)
    for (int cc = c0; cc <= c1; ++cc) {
      const double dx = (cc + 0.5) * res - x, dy = (rr + 0.5) * res - y;
      if (dx * dx + dy * dy <= r * r + 0.5 * res * res) out.push_back(hm.at(cc, rr));
    }
  return out;
}

/// Quantile q (0..1, nearest rank) of v; `none` when v is empty.
double quantile(std::vector<float> v, double q, double none) {
  if (v.empty()) return none;
  const std::size_t k =
      std::min(v.size() - 1,
               static_cast<std::size_t>(std::lround(std::clamp(q, 0.0, 1.0) * (v.size() - 1))));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

}  // namespace

PickEstimate estimate_pick(const FusedHeightmap& hm, double x, double y, double yaw,
                           const PickPlaceParams& p) {
  PickEstimate e;
  e.table_level = table_level(hm);
  // Surface where the open fingertips land, +/- finger_reach across yaw.
  const Eigen::Vector2d across(-std::sin(yaw), std::cos(yaw));
  e.surface = 0;
  for (double s : {-1.0, 1.0}) {
    const double h = quantile(heights_within(hm, x + s * p.finger_reach * across.x(),
                                             y + s * p.finger_reach * across.y(), p.surface_radius),
                              p.surface_percentile, e.table_level);
    e.surface = std::max(e.surface, h - e.table_level);
  }
  // The object's pixels under the gripper: those clearly above that surface.
  std::vector<float> obj;
  for (float h : heights_within(hm, x, y, p.footprint_radius))
    if (h - e.table_level >= e.surface + p.object_min_height)
      obj.push_back(static_cast<float>(h - e.table_level));
  e.object_pixels = static_cast<int>(obj.size());
  e.top = std::max(e.surface, quantile(obj, p.top_percentile, e.surface));
  e.height = e.top - e.surface;
  // Grasp depth from the measured height: tall objects are held grasp_depth deep; low ones at
  // the middle of the window between "tips clear the surface" and "pads engage", which
  // tolerates the same z error up and down; never lower than the clearance.
  e.z = e.surface +
        grasp_tip_height(e.height, GraspRule{p.grasp_depth, p.finger_clearance, p.min_engagement});
  return e;
}

double PickPlaceRunner::tip_clearance(const Eigen::Vector3d& tip) const {
  double below = 0;  // the table
  for (int i = 0; i < world_.object_count(); ++i) {
    const Eigen::Isometry3d T = world_.object_pose(i);
    const Eigen::Vector3d l = T.inverse() * tip;
    Object o = world_.spec().objects[i];
    o.pose = {0, 0, 0};
    o.z = 0;
    const double h = object_height_at(o, {l.x(), l.y()});
    if (h >= 0 && l.z() >= -0.001)
      below = std::max(below, (T * Eigen::Vector3d(l.x(), l.y(), h)).z());
  }
  return tip.z() - below;
}

PrimitiveStatus PickPlaceRunner::from_motion(MotionStatus s) const {
  switch (s) {
    case MotionStatus::Ok:
      return PrimitiveStatus::Ok;
    case MotionStatus::Unreachable:
      return PrimitiveStatus::Unreachable;
    case MotionStatus::Collision:
      return PrimitiveStatus::Collision;
    case MotionStatus::Dropped:
      return PrimitiveStatus::Dropped;
  }
  return PrimitiveStatus::Collision;
}

std::vector<double> pick_attempts(const PickEstimate& e, const PickPlaceParams& p) {
  const double u = p.z_uncertainty;
  const double lo = e.surface + p.finger_clearance, hi = e.top - p.min_engagement;
  const double window = hi - lo;
  if (u <= 0 || window <= 0 || window >= 2 * u) return {e.z};
  // Attempt j at c_j: the tips are at c_j + err, err in [-u, u]. c_1 = lo + u keeps them clear
  // for any err; closing on nothing at c_j means err > hi - c_j, so c_j - window keeps them at
  // least at lo; the last, hi - u (- margin), engages for any err.
  const double last = hi - u - p.regrasp_margin;
  std::vector<double> z{lo + u};
  while (z.back() > last && static_cast<int>(z.size()) < std::max(1, p.max_pick_attempts))
    z.push_back(std::max(z.back() - window, last));
  return z;
}

PrimitiveStatus PickPlaceRunner::pick(const FusedHeightmap& hm, double x, double y, double yaw) {
  if (world_.held() >= 0) return PrimitiveStatus::Ok;
  // Heights the robot believes: object top under the gripper, surface where the fingertips land.
  last_estimate_ = estimate_pick(hm, x, y, yaw, p_);
  last_attempts_ = 0;
  last_tip_clearance_ = std::nan("");  // the lowest over all attempts
  const double above_z = std::max(last_estimate_.top, last_estimate_.surface) + p_.safe_height;
  const std::vector<double> heights = p_.fixed_pick_z >= 0
                                          ? std::vector<double>{p_.fixed_pick_z}
                                          : pick_attempts(last_estimate_, p_);
  PrimitiveStatus st = PrimitiveStatus::NothingGrasped;
  for (double z : heights) {
    ++last_attempts_;
    st = attempt(x, y, yaw, z, above_z);
    if (st != PrimitiveStatus::NothingGrasped) break;
  }
  return st;
}

PrimitiveStatus PickPlaceRunner::attempt(double x, double y, double yaw, double z, double above_z) {
  last_pick_z_ = z;
  const Eigen::Vector3d e = p_.calibration_error;
  const Eigen::Vector3d above(x + e.x(), y + e.y(), above_z);
  const Eigen::Vector3d grasp(x + e.x(), y + e.y(), z + e.z());
  // Plan before moving: both poses must be reachable.
  const std::vector<double> seed = arm_.joints();
  double used_yaw = yaw;
  const IkResult ra = arm_.solve(above, yaw, seed, &used_yaw);
  if (ra.status != IkStatus::Ok) return PrimitiveStatus::Unreachable;
  if (arm_.solve(grasp, used_yaw, ra.q).status != IkStatus::Ok) return PrimitiveStatus::Unreachable;
  arm_.set_fingers(0.0, 0.05);
  MotionStatus ms = arm_.move_joints(ra.q);
  if (ms != MotionStatus::Ok) return from_motion(ms);
  ms = arm_.move_line(grasp, used_yaw);
  if (ms != MotionStatus::Ok) return from_motion(ms);
  // Fingertips (open) jammed into what is really below them?
  const Eigen::Isometry3d tool = world_.tool_pose();
  for (double s : {-1.0, 1.0}) {
    const Eigen::Vector3d tip = tool * Eigen::Vector3d(0, s * p_.finger_reach, 0);
    const double c = tip_clearance(tip);
    last_tip_clearance_ = std::isnan(last_tip_clearance_) ? c : std::min(last_tip_clearance_, c);
  }
  for (double s : {-1.0, 1.0}) {
    const Eigen::Vector3d tip = tool * Eigen::Vector3d(0, s * p_.finger_reach, 0);
    if (tip.z() < 0.0 || world_.object_near(tip, 0.0) >= 0) {
      arm_.move_line(above, used_yaw);
      return PrimitiveStatus::Collision;
    }
  }
  const Eigen::Vector3d centre = tool.translation();
  if (world_.contact_fingers()) {
    // Contact grasp: the motors close the fingers until they stop on something; held when both
    // touch the object, and it must then stay in the fingers by friction while lifting.
    arm_.set_fingers(1.4, p_.contact_close_time);  // closes at 1 rad/s, squeezes on contact
    const int obj = world_.object_near(centre, p_.grasp_threshold);
    if (obj < 0 || !world_.fingers_touch(obj)) {
      arm_.set_fingers(0.0, 0.2);
      arm_.move_line(above, used_yaw);
      return PrimitiveStatus::NothingGrasped;
    }
    world_.attach(obj, false);
    if (on_grasp_) on_grasp_();
    ms = arm_.move_line(above, used_yaw);
    if (ms != MotionStatus::Ok) {
      world_.detach();
      arm_.set_fingers(0.0, 0.2);
      return from_motion(ms);
    }
    return PrimitiveStatus::Ok;
  }
  // Close: the paper's simulated grasp, a fixed constraint to an object within the threshold,
  // provided the finger pads overlap it by min_engagement.
  const int obj = world_.object_near(centre, p_.grasp_threshold);
  bool engaged = false;
  if (obj >= 0) {
    double obj_top = -1;
    for (const auto& hp : world_.object_hull(obj))
      obj_top = std::max(obj_top, (world_.object_pose(obj) * hp).z());
    engaged = obj_top - centre.z() >= p_.min_engagement;
  }
  arm_.set_fingers(p_.closed_angle);
  if (!engaged) {
    arm_.set_fingers(0.0, 0.1);
    arm_.move_line(above, used_yaw);
    return PrimitiveStatus::NothingGrasped;
  }
  world_.attach(obj);
  if (on_grasp_) on_grasp_();
  ms = arm_.move_line(above, used_yaw);
  if (ms != MotionStatus::Ok) {
    world_.detach();
    return from_motion(ms);
  }
  return PrimitiveStatus::Ok;
}

PrimitiveStatus PickPlaceRunner::place(const FusedHeightmap& hm, double x, double y, double yaw) {
  const int obj = world_.held();
  if (obj < 0) return PrimitiveStatus::NothingGrasped;
  const Eigen::Vector3d e = p_.calibration_error;
  // Where the object will be with the tool at (x, y, 0) and this yaw: its footprint gives the
  // surface below it, its hull the extent below the fingertips.
  const std::vector<double> seed = arm_.joints();
  double used_yaw = yaw;
  const Eigen::Vector3d probe(x + e.x(), y + e.y(), 0.2);
  const IkResult rp = arm_.solve(probe, yaw, seed, &used_yaw);
  if (rp.status != IkStatus::Ok) return PrimitiveStatus::Unreachable;
  const Eigen::Isometry3d tool0 = world_.world_from_base() * arm_.kinematics().forward(rp.q);
  const Eigen::Isometry3d obj_at = tool0 * world_.held_offset();
  double lowest = 1e9, surface = 0;
  std::vector<Eigen::Vector2d> foot;
  for (const auto& hp : world_.object_hull(obj)) {
    const Eigen::Vector3d w = obj_at * hp;
    lowest = std::min(lowest, w.z() - tool0.translation().z());
    foot.emplace_back(w.x() - e.x(), w.y() - e.y());  // where the robot believes it goes
  }
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& f : foot) {
    x0 = std::min(x0, f.x());
    x1 = std::max(x1, f.x());
    y0 = std::min(y0, f.y());
    y1 = std::max(y1, f.y());
  }
  // Highest heightmap value over the footprint's box (conservative for rotated footprints).
  Object o = world_.spec().objects[obj];
  o.pose = {obj_at.translation().x() - e.x(), obj_at.translation().y() - e.y(),
            std::atan2(obj_at.linear()(1, 0), obj_at.linear()(0, 0))};
  // Heights relative to the table level the heightmap shows (depth noise lifts it).
  const double level = table_level(hm);
  const double res = hm.resolution;
  for (int r = std::max(0, static_cast<int>(y0 / res));
       r <= std::min(hm.rows - 1, static_cast<int>(y1 / res)); ++r)
    for (int c = std::max(0, static_cast<int>(x0 / res));
         c <= std::min(hm.cols - 1, static_cast<int>(x1 / res)); ++c)
      if (object_height_at(o, {(c + 0.5) * res, (r + 0.5) * res}) >= 0)
        surface = std::max(surface, hm.at(c, r) - level);
  const double release_z = surface + p_.release_clearance - lowest;
  const Eigen::Vector3d above(x + e.x(), y + e.y(), release_z + p_.safe_height);
  const Eigen::Vector3d release(x + e.x(), y + e.y(), release_z + e.z());
  const IkResult ra = arm_.solve(above, used_yaw, seed, &used_yaw);
  if (ra.status != IkStatus::Ok) return PrimitiveStatus::Unreachable;
  if (arm_.solve(release, used_yaw, ra.q).status != IkStatus::Ok)
    return PrimitiveStatus::Unreachable;
  MotionStatus ms = arm_.move_joints(ra.q);
  if (ms != MotionStatus::Ok) {
    world_.detach();
    return from_motion(ms);
  }
  ms = arm_.move_line(release, used_yaw);
  if (ms != MotionStatus::Ok) {
    world_.detach();
    return from_motion(ms);
  }
  world_.detach();
  arm_.set_fingers(0.0, 0.2);
  ms = arm_.move_line(above, used_yaw);
  arm_.wait(0.3);  // let the object settle
  return from_motion(ms);
}

PrimitiveStatus PickPlaceRunner::go_home() {
  return from_motion(arm_.move_joints(ArmController::home()));
}

}  // namespace ink
