#include "core/sim/arm_kinematics.h"

#include <cmath>
#include <random>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

namespace ink {
namespace {

KDL::Frame to_kdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

Eigen::Isometry3d from_kdl(const KDL::Frame& f) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = f.M(r, c);
  T.translation() = Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
  return T;
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

}  // namespace

const char* to_string(IkStatus s) {
  return s == IkStatus::Ok ? "ok" : "unreachable";
}

struct ArmKinematics::Impl {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainIkSolverPos_LMA> ik;
};

ArmKinematics::ArmKinematics(const RobotModel& model, const std::string& base,
                             const std::string& tip)
    : impl_(std::make_unique<Impl>()) {
  for (int j : model.chain(base, tip)) {
    const RobotJoint& rj = model.joints()[j];
    const KDL::Frame F = to_kdl(rj.origin);
    const KDL::Vector axis = F.M * KDL::Vector(rj.axis.x(), rj.axis.y(), rj.axis.z());
    KDL::Joint kj(rj.name, KDL::Joint::None);
    if (rj.type == RobotJoint::Type::Revolute || rj.type == RobotJoint::Type::Continuous)
      kj = KDL::Joint(rj.name, F.p, axis, KDL::Joint::RotAxis);
    else if (rj.type == RobotJoint::Type::Prismatic)
      kj = KDL::Joint(rj.name, F.p, axis, KDL::Joint::TransAxis);
    impl_->chain.addSegment(KDL::Segment(model.links()[rj.child].name, kj, F));
    if (rj.movable()) {
      joints_.push_back(j);
      lower_.push_back(rj.lower);
      upper_.push_back(rj.upper);
      vmax_.push_back(rj.velocity);
    }
  }
  impl_->fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(impl_->chain);
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1, 1, 1, 0.2, 0.2, 0.2;  // 1 rad of orientation error weighs like 0.2 m
  impl_->ik = std::make_unique<KDL::ChainIkSolverPos_LMA>(impl_->chain, weights, 1e-9, 500, 1e-12);
}

ArmKinematics::~ArmKinematics() = default;
ArmKinematics::ArmKinematics(ArmKinematics&&) noexcept = default;
ArmKinematics& ArmKinematics::operator=(ArmKinematics&&) noexcept = default;

int ArmKinematics::dof() const {
  return static_cast<int>(joints_.size());
}

bool ArmKinematics::within_limits(const std::vector<double>& q) const {
  for (int i = 0; i < dof(); ++i)
    if (q[i] < lower_[i] - 1e-9 || q[i] > upper_[i] + 1e-9) return false;
  return true;
}

Eigen::Isometry3d ArmKinematics::forward(const std::vector<double>& q) const {
  KDL::JntArray a(dof());
  for (int i = 0; i < dof(); ++i) a(i) = q[i];
  KDL::Frame f;
  impl_->fk->JntToCart(a, f);
  return from_kdl(f);
}

IkResult ArmKinematics::inverse(const Eigen::Isometry3d& target, const std::vector<double>& seed,
                                double tol_p, double tol_a, int restarts) const {
  const int n = dof();
  const KDL::Frame goal = to_kdl(target);
  std::mt19937_64 rng(0x1c0ffee);
  auto uni = [&rng](double a, double b) {
    return a + (b - a) * (static_cast<double>(rng() >> 11) / 9007199254740992.0);
  };
  IkResult best;
  best.position_error = best.orientation_error = 1e9;
  for (int attempt = 0; attempt <= restarts; ++attempt) {
    KDL::JntArray init(n), out(n);
    for (int i = 0; i < n; ++i) {
      if (attempt == 0) {
        init(i) = seed[i];
      } else {
        const bool bounded = std::isfinite(lower_[i]) && std::isfinite(upper_[i]);
        init(i) = bounded ? uni(lower_[i], upper_[i]) : seed[i] + uni(-M_PI, M_PI);
      }
    }
    impl_->ik->CartToJnt(init, goal, out);
    std::vector<double> q(n);
    bool ok = true;
    for (int i = 0; i < n; ++i) {
      double v = out(i);
      if (!std::isfinite(v)) {
        ok = false;
        break;
      }
      if (!std::isfinite(lower_[i]) || !std::isfinite(upper_[i])) {
        // Continuous: the 2*pi-equivalent nearest to the seed.
        v = seed[i] + std::remainder(v - seed[i], 2 * M_PI);
      } else {
        // Bounded revolute: shift by whole turns into the limits when possible.
        while (v < lower_[i] && v + 2 * M_PI <= upper_[i] + 1e-12) v += 2 * M_PI;
        while (v > upper_[i] && v - 2 * M_PI >= lower_[i] - 1e-12) v -= 2 * M_PI;
        if (v < lower_[i] || v > upper_[i]) ok = false;
      }
      q[i] = v;
    }
    if (!ok) continue;
    const Eigen::Isometry3d T = forward(q);
    const double ep = (T.translation() - target.translation()).norm();
    const double ea = angle_between(T.linear(), target.linear());
    if (ep + 0.1 * ea < best.position_error + 0.1 * best.orientation_error) {
      best.q = q;
      best.position_error = ep;
      best.orientation_error = ea;
    }
    if (ep <= tol_p && ea <= tol_a) {
      best.status = IkStatus::Ok;
      return best;
    }
  }
  return best;
}

}  // namespace ink
