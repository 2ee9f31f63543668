#include "core/sim/arm_controller.h"

#include <algorithm>
#include <cmath>

namespace ink {

const char* to_string(MotionStatus s) {
  switch (s) {
    case MotionStatus::Ok:
      return "ok";
    case MotionStatus::Unreachable:
      return "unreachable";
    case MotionStatus::Collision:
      return "collision";
    case MotionStatus::Dropped:
      return "dropped";
  }
  return "?";
}

ArmController::ArmController(SimWorld& world, const ArmLinks& arm)
    : world_(world), kin_(world.robot(), arm.base, arm.tool) {}

std::vector<double> ArmController::home() {
  // Gripper pointing down at (0.15, -0.05, 0.35) in the world for the default base: the whole
  // arm stays at y < 0.01, outside the workspace the cameras fuse.
  return {4.600, 3.191, 5.127, 2.733, 1.427, 4.191};
}

void ArmController::reset_home() {
  std::vector<double> q = world_.joint_positions();
  const auto h = home();
  for (std::size_t i = 0; i < h.size(); ++i) q[kin_.joints()[i]] = h[i];
  for (int f : world_.finger_joints()) q[f] = 0.0;  // open
  world_.set_joint_state(q, std::vector<double>(q.size(), 0.0));
}

Eigen::Isometry3d ArmController::grasp_pose(const Eigen::Vector3d& p, double yaw, double tilt,
                                            const Eigen::Vector3d& tilt_axis) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  T.linear() = Eigen::AngleAxisd(tilt, tilt_axis).toRotationMatrix() *
               (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

IkResult ArmController::solve(const Eigen::Vector3d& p, double yaw, const std::vector<double>& seed,
                              double* used_yaw) const {
  const Eigen::Isometry3d B = world_.world_from_base().inverse();
  const Eigen::Vector3d base = world_.world_from_base().translation();
  Eigen::Vector3d radial(p.x() - base.x(), p.y() - base.y(), 0);
  if (radial.norm() < 1e-6) radial = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(radial.normalized());
  IkResult best;
  for (double tilt : {0.0, 0.3, -0.3, 0.6, -0.6}) {
    double best_move = 1e9;
    for (double y : {yaw, yaw + M_PI}) {
      IkResult r = kin_.inverse(B * grasp_pose(p, y, tilt, axis), seed);
      if (r.status != IkStatus::Ok) continue;
      double move = 0;
      for (std::size_t i = 0; i < r.q.size(); ++i)
        move = std::max(move, std::abs(r.q[i] - seed[i]) / kin_.max_velocity()[i]);
      if (move < best_move) {
        best_move = move;
        best = r;
        if (used_yaw) *used_yaw = y;
      }
    }
    if (best.status == IkStatus::Ok) return best;
  }
  return best;
}

std::vector<double> ArmController::joints() const {
  std::vector<double> q;
  for (int j : kin_.joints()) q.push_back(world_.joint_positions()[j]);
  return q;
}

void ArmController::write(const std::vector<double>& cq, const std::vector<double>& cqd) {
  std::vector<double> q = world_.joint_positions(), qd(q.size(), 0.0);
  for (std::size_t i = 0; i < cq.size(); ++i) {
    q[kin_.joints()[i]] = cq[i];
    qd[kin_.joints()[i]] = cqd[i];
  }
  world_.set_joint_state(q, qd);
}

MotionStatus ArmController::check() const {
  if (world_.arm_penetration() > collision_limit_) return MotionStatus::Collision;
  if (world_.held() >= 0) {
    const Eigen::Isometry3d want = world_.tool_pose() * world_.held_offset();
    if ((world_.object_pose(world_.held()).translation() - want.translation()).norm() > 0.01)
      return MotionStatus::Dropped;
  }
  return MotionStatus::Ok;
}

MotionStatus ArmController::move_joints(const std::vector<double>& target) {
  const std::vector<double> q0 = joints();
  const double dt = world_.time_step();
  double T = 0;
  for (std::size_t i = 0; i < q0.size(); ++i)
    T = std::max(T, std::abs(target[i] - q0[i]) / kin_.max_velocity()[i]);
  const int n = std::max(1, static_cast<int>(std::ceil(T / dt)));
  std::vector<double> qd(q0.size());
  for (std::size_t i = 0; i < q0.size(); ++i) qd[i] = (target[i] - q0[i]) / (n * dt);
  write(q0, qd);  // constant joint velocities within the limits; n steps land on the target
  for (int k = 1; k <= n; ++k) {
    world_.step();
    ++steps_;
    const MotionStatus st = check();
    if (st != MotionStatus::Ok) {
      write(joints(), std::vector<double>(q0.size(), 0.0));
      return st;
    }
  }
  write(target, std::vector<double>(q0.size(), 0.0));
  return MotionStatus::Ok;
}

MotionStatus ArmController::move_line(const Eigen::Vector3d& p, double yaw, double spacing) {
  const Eigen::Vector3d p0 = world_.tool_pose().translation();
  const int n = std::max(1, static_cast<int>(std::ceil((p - p0).norm() / spacing)));
  std::vector<double> seed = joints();
  std::vector<std::vector<double>> path;
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d w = p0 + (p - p0) * (static_cast<double>(k) / n);
    double used = yaw;
    // Keep the yaw branch of the first waypoint for the whole line.
    IkResult r = solve(w, yaw, seed, &used);
    if (r.status != IkStatus::Ok) return MotionStatus::Unreachable;
    yaw = used;
    seed = r.q;
    path.push_back(r.q);
  }
  for (const auto& q : path) {
    const MotionStatus st = move_joints(q);
    if (st != MotionStatus::Ok) return st;
  }
  return MotionStatus::Ok;
}

void ArmController::set_fingers(double angle, double seconds) {
  const int n = std::max(1, static_cast<int>(std::ceil(seconds / world_.time_step())));
  if (world_.contact_fingers()) {
    // Motor-driven fingers: the target moves at the fingers' speed limit (1 rad/s, the URDF's)
    // and they follow until something stops them; the motors then squeeze with their torque.
    // Opening starts from where the fingers are (a squeezing target lies beyond them) and runs
    // until the target is reached: opening for less time would leave them squeezing.
    const double speed = 1.0;
    double from = world_.finger_target();
    if (angle < from) {
      double at = 0;
      for (int f : world_.finger_joints()) at = std::max(at, world_.joint_positions()[f]);
      from = std::min(from, at);
    }
    const int steps =
        angle < from
            ? std::max(n, static_cast<int>(std::ceil((from - angle) / speed / world_.time_step())))
            : n;
    for (int k = 1; k <= steps; ++k) {
      const double step = speed * k * world_.time_step();
      world_.set_finger_target(angle > from ? std::min(angle, from + step)
                                            : std::max(angle, from - step));
      world_.step();
      ++steps_;
    }
    return;
  }
  std::vector<double> q = world_.joint_positions();
  std::vector<double> start;
  for (int j : world_.finger_joints()) start.push_back(q[j]);
  for (int k = 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    for (std::size_t f = 0; f < start.size(); ++f)
      q[world_.finger_joints()[f]] = start[f] + s * (angle - start[f]);
    world_.set_joint_state(q, std::vector<double>(q.size(), 0.0));
    world_.step();
    ++steps_;
  }
}

void ArmController::wait(double seconds) {
  const int n = static_cast<int>(std::ceil(seconds / world_.time_step()));
  for (int k = 0; k < n; ++k) {
    world_.step();
    ++steps_;
  }
}

}  // namespace ink
