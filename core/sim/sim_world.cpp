#include "core/sim/sim_world.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include "core/perception/scene_mesh.h"
#include "core/util/error.h"

namespace ink {
namespace {

btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
Eigen::Vector3d eig(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

btTransform bt(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return btTransform(
      btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
      bt(T.translation()));
}

Eigen::Isometry3d eig(const btTransform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const btQuaternion q = t.getRotation();
  T.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  T.translation() = eig(t.getOrigin());
  return T;
}

/// Volume centroid of a closed triangle mesh (divergence theorem).
Eigen::Vector3d centroid(const TriangleMesh& m) {
  double vol = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  const auto& V = m.vertices();
  for (std::size_t t = 0; t < m.size(); ++t) {
    const Eigen::Vector3d a = V[3 * t].cast<double>(), b = V[3 * t + 1].cast<double>(),
                          d = V[3 * t + 2].cast<double>();
    const double v = a.dot(b.cross(d)) / 6.0;
    vol += v;
    c += v * (a + b + d) / 4.0;
  }
  return std::abs(vol) > 1e-15 ? Eigen::Vector3d(c / vol) : Eigen::Vector3d::Zero();
}

double volume(const TriangleMesh& m) {
  double vol = 0;
  const auto& V = m.vertices();
  for (std::size_t t = 0; t < m.size(); ++t)
    vol += V[3 * t].cast<double>().dot(
               V[3 * t + 1].cast<double>().cross(V[3 * t + 2].cast<double>())) /
           6.0;
  return std::abs(vol);
}

}  // namespace

struct SimWorld::ObjectState {
  Object spec;  ///< kind and sizes (pose fields are the initial pose)
  std::vector<Eigen::Vector3d> hull;
  Eigen::Vector3d com;  ///< in the object frame
  std::unique_ptr<btConvexHullShape> shape;
  std::unique_ptr<btDefaultMotionState> motion;
  std::unique_ptr<btRigidBody> body;
  std::vector<InkStroke> ink;  ///< in the object frame
};

struct SimWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::vector<std::unique_ptr<btDefaultMotionState>> motions;
  std::unique_ptr<btMultiBody> arm;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::map<const btCollisionObject*, std::string> arm_parts;  ///< collider -> link name
  std::vector<int> mb_index_of_joint;  ///< model joint -> multibody link (-1: none)
  std::unique_ptr<btMultiBodyFixedConstraint> grasp;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> finger_motors;
  std::unique_ptr<btMultiBodyGearConstraint> finger_gear;
  std::vector<const btCollisionObject*> finger_colliders;
  std::vector<double> qdot;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;

  /// True when multibody link l is a finger (a motor-driven joint of the contact grasp).
  bool is_finger_link(int l) const {
    return std::find(finger_links.begin(), finger_links.end(), l) != finger_links.end();
  }
  std::vector<int> finger_links;  ///< multibody link indices of the finger joints

  Impl() {
    world = std::make_unique<btMultiBodyDynamicsWorld>(&dispatcher, &broadphase, &solver, &config);
  }
  ~Impl() {
    if (grasp) world->removeMultiBodyConstraint(grasp.get());
    for (auto& m : finger_motors) world->removeMultiBodyConstraint(m.get());
    if (finger_gear) world->removeMultiBodyConstraint(finger_gear.get());
    for (auto& c : colliders) world->removeCollisionObject(c.get());
    if (arm) world->removeMultiBody(arm.get());
    for (auto& s : statics) world->removeRigidBody(s.get());
  }

  void add_static(std::unique_ptr<btCollisionShape> shape, const btTransform& T, double friction) {
    auto ms = std::make_unique<btDefaultMotionState>(T);
    btRigidBody::btRigidBodyConstructionInfo ci(0, ms.get(), shape.get());
    ci.m_friction = btScalar(friction);
    auto body = std::make_unique<btRigidBody>(ci);
    world->addRigidBody(body.get());
    shapes.push_back(std::move(shape));
    motions.push_back(std::move(ms));
    statics.push_back(std::move(body));
  }
};

SimWorld::SimWorld(const Scene& spec, std::shared_ptr<const RobotModel> robot, SimOptions options,
                   ArmLinks arm)
    : impl_(std::make_unique<Impl>()), spec_(spec), robot_(std::move(robot)), options_(options) {
  auto& W = *impl_->world;
  W.setGravity(btVector3(0, 0, btScalar(-options_.gravity)));
  W.getSolverInfo().m_numIterations = options_.solver_iterations;
  W.getSolverInfo().m_erp = 0.8f;  // non-contact constraints (the grasp) correct errors fast

  // Table: a slab whose top is z = 0, larger than the workspace.
  const double sx = spec.workspace.size_x + 2 * kTableMargin,
               sy = spec.workspace.size_y + 2 * kTableMargin;
  impl_->add_static(
      std::make_unique<btBoxShape>(btVector3(btScalar(sx / 2), btScalar(sy / 2), 0.015f)),
      btTransform(btQuaternion::getIdentity(),
                  btVector3(btScalar(spec.workspace.size_x / 2),
                            btScalar(spec.workspace.size_y / 2), -0.015f)),
      options_.friction);
  for (const auto& e : spec.electrodes.bars) {
    btTransform T(btQuaternion(btVector3(0, 0, 1), btScalar(e.yaw)),
                  btVector3(btScalar(e.center.x), btScalar(e.center.y), btScalar(e.thickness / 2)));
    impl_->add_static(
        std::make_unique<btBoxShape>(
            btVector3(btScalar(e.length / 2), btScalar(e.width / 2), btScalar(e.thickness / 2))),
        T, options_.friction);
  }
  // Objects: convex hulls with the centre of mass at the body origin.
  for (const Object& o : spec.objects) {
    auto st = std::make_unique<ObjectState>();
    st->spec = o;
    st->hull = object_hull_points(o);
    const TriangleMesh mesh = build_object_mesh(o);
    st->com = centroid(mesh);
    st->shape = std::make_unique<btConvexHullShape>();
    for (const auto& p : st->hull) st->shape->addPoint(bt(Eigen::Vector3d(p - st->com)), false);
    st->shape->recalcLocalAabb();
    st->shape->setMargin(0.0002f);  // Bullet adds the margin outside the hull: keep it small
    // Contact grasp: face-against-face contacts between pads and objects (see below).
    if (options_.contact_fingers) st->shape->initializePolyhedralFeatures();
    const double mass = o.movable ? std::max(0.005, options_.object_density * volume(mesh)) : 0.0;
    btVector3 inertia(0, 0, 0);
    if (mass > 0) st->shape->calculateLocalInertia(btScalar(mass), inertia);
    Eigen::Isometry3d T = ink::object_pose(o);
    T.translate(st->com);
    st->motion = std::make_unique<btDefaultMotionState>(bt(T));
    btRigidBody::btRigidBodyConstructionInfo ci(btScalar(mass), st->motion.get(), st->shape.get(),
                                                inertia);
    ci.m_friction = btScalar(options_.friction);
    ci.m_rollingFriction = 0.0005f;
    st->body = std::make_unique<btRigidBody>(ci);
    st->body->setActivationState(DISABLE_DEACTIVATION);
    W.addRigidBody(st->body.get());
    objects_.push_back(std::move(st));
  }

  // The arm: a fixed-base multibody, one link per URDF link below the root; the centre of mass
  // of each link is taken at its frame origin.
  const RobotModel& m = *robot_;
  tool_link_ = m.link_index(arm.tool);
  if (tool_link_ < 0) throw Error("robot", "link[" + arm.tool + "]", "no such link");
  if (m.link_index(arm.base) != 0)
    throw Error("robot", "link[" + arm.base + "]", "must be the URDF root");
  for (const auto& f : arm.fingers) {
    const int j = m.joint_index(f);
    if (j >= 0) finger_joints_.push_back(j);
  }
  world_from_base_ = Eigen::Isometry3d::Identity();
  world_from_base_.translation() =
      Eigen::Vector3d(spec.robot.base.x, spec.robot.base.y, spec.robot.base.z);
  world_from_base_.linear() =
      Eigen::AngleAxisd(spec.robot.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  q_.assign(m.joints().size(), 0.0);
  impl_->qdot.assign(m.joints().size(), 0.0);
  impl_->mb_index_of_joint.assign(m.joints().size(), -1);
  const int nlinks = static_cast<int>(m.links().size()) - 1;
  // The arm is position-controlled exactly (set-points are written every step), so to the
  // contact and grasp solver it must behave like a very stiff, heavy body: scale link masses
  // and inertias so that impulses move the objects, not the arm.
  const double kArmMassScale = 1000.0;
  auto inertia_of = [&](const RobotLink& l) {
    return btVector3(btScalar(kArmMassScale * std::max(1e-5, l.inertia_diagonal.x())),
                     btScalar(kArmMassScale * std::max(1e-5, l.inertia_diagonal.y())),
                     btScalar(kArmMassScale * std::max(1e-5, l.inertia_diagonal.z())));
  };
  impl_->arm = std::make_unique<btMultiBody>(nlinks, btScalar(std::max(0.01, m.links()[0].mass)),
                                             inertia_of(m.links()[0]), true, false);
  btMultiBody& mb = *impl_->arm;
  mb.setBaseWorldTransform(bt(world_from_base_));
  for (int l = 1; l <= nlinks; ++l) {
    const RobotLink& link = m.links()[l];
    const RobotJoint& j = m.joints()[link.parent_joint];
    const Eigen::Quaterniond qp(j.origin.linear().transpose());
    const btQuaternion rot(btScalar(qp.x()), btScalar(qp.y()), btScalar(qp.z()), btScalar(qp.w()));
    const bool finger = std::find(finger_joints_.begin(), finger_joints_.end(),
                                  link.parent_joint) != finger_joints_.end();
    // Contact fingers are dynamic (motor-driven): their own mass, not the stiff arm's.
    const double scale = finger && options_.contact_fingers ? 1.0 : kArmMassScale;
    const btScalar mass = btScalar(scale * std::max(0.01, link.mass));
    const btVector3 link_inertia = finger && options_.contact_fingers
                                       ? inertia_of(link) / btScalar(kArmMassScale)
                                       : inertia_of(link);
    const int parent = j.parent - 1;
    const btVector3 off = bt(Eigen::Vector3d(j.origin.translation()));
    if (j.type == RobotJoint::Type::Revolute || j.type == RobotJoint::Type::Continuous)
      mb.setupRevolute(l - 1, mass, link_inertia, parent, rot, bt(j.axis), off, btVector3(0, 0, 0),
                       true);
    else if (j.type == RobotJoint::Type::Prismatic)
      mb.setupPrismatic(l - 1, mass, inertia_of(link), parent, rot, bt(j.axis), off,
                        btVector3(0, 0, 0), true);
    else
      mb.setupFixed(l - 1, mass, inertia_of(link), parent, rot, off, btVector3(0, 0, 0));
    impl_->mb_index_of_joint[link.parent_joint] = l - 1;
  }
  mb.finalizeMultiDof();
  mb.setHasSelfCollision(false);
  W.addMultiBody(&mb);
  if (options_.contact_fingers) impl_->finger_colliders.assign(finger_joints_.size(), nullptr);
  for (int l = 0; l <= nlinks; ++l) {
    const RobotLink& link = m.links()[l];
    if (link.collision_hulls.empty()) continue;
    const bool finger = l > 0 && std::find(finger_joints_.begin(), finger_joints_.end(),
                                           link.parent_joint) != finger_joints_.end();
    if (finger && !options_.contact_fingers)
      continue;  // fingers are visual only: grasping is a constraint (see attach())
    auto hull_shape = [&](const std::vector<Eigen::Vector3d>& points) {
      auto h = std::make_unique<btConvexHullShape>();
      for (const auto& p : points) h->addPoint(bt(p), false);
      h->recalcLocalAabb();
      if (finger) {
        // Contact fingers touch what they hold: a thin margin (Bullet's default is 4 cm), and
        // polyhedral features so that a pad meets an object face against face (see below).
        h->setMargin(0.0005f);
        h->initializePolyhedralFeatures();
      }
      return h;
    };
    std::unique_ptr<btCollisionShape> shape;
    if (link.collision_hulls.size() == 1) {
      shape = hull_shape(link.collision_hulls[0]);
    } else {
      auto c = std::make_unique<btCompoundShape>();
      for (const auto& hull : link.collision_hulls) {
        auto h = hull_shape(hull);
        c->addChildShape(btTransform::getIdentity(), h.get());
        impl_->shapes.push_back(std::move(h));
      }
      shape = std::move(c);
    }
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, l - 1);
    col->setCollisionShape(shape.get());
    col->setFriction(btScalar(finger ? options_.finger_friction : options_.friction));
    if (finger) {
      // Contact fingers: rubber-like pads. Their contact patch resists twisting about the
      // contact normal (else a held object pivots about one loaded point of the pad's edge),
      // and static friction anchors the contact points: without anchors the pads crept along
      // the object while squeezing it on the table (a hinged finger that slides rotates, so
      // one pad sank 3 mm in and the other wedged the object down with 5 N).
      col->setSpinningFriction(btScalar(options_.finger_spinning_friction));
      col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    }
    if (l == 0) {
      mb.setBaseCollider(col.get());
      W.addCollisionObject(col.get(), btBroadphaseProxy::StaticFilter,
                           btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    } else {
      mb.getLink(l - 1).m_collider = col.get();
      W.addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter,
                           btBroadphaseProxy::AllFilter);
      if (finger)  // expected to touch what they hold; indexed like finger_joints_
        impl_->finger_colliders[std::find(finger_joints_.begin(), finger_joints_.end(),
                                          link.parent_joint) -
                                finger_joints_.begin()] = col.get();
      else
        impl_->arm_parts[col.get()] = link.name;
    }
    impl_->shapes.push_back(std::move(shape));
    impl_->colliders.push_back(std::move(col));
  }
  if (options_.contact_fingers)
    for (int f : finger_joints_) {
      const int i = impl_->mb_index_of_joint[f];
      if (i < 0) continue;
      impl_->finger_links.push_back(i);
      auto motor = std::make_unique<btMultiBodyJointMotor>(
          &mb, i, btScalar(0), btScalar(options_.finger_torque * options_.time_step));
      motor->setPositionTarget(0, 0.2f);
      motor->setVelocityTarget(0, 1.0f);
      W.addMultiBodyConstraint(motor.get());
      impl_->finger_motors.push_back(std::move(motor));
    }
  // Contact grasp: pads and objects (convex hulls with polyhedral features) collide by
  // separating-axis test and face clipping, which gives every point of a pad edge or face
  // against an object face with its true normal and depth. Bullet's default (GJK, one new point
  // per step) produced pad contacts 2-5 mm deep with normals tilted by 10 degrees; the contact
  // solver pushed the hinged finger back out along its arc, which rubbed the object down and
  // wedged it against the table. The table and bars are boxes without polyhedral features, so
  // their contacts are computed as before.
  if (options_.contact_fingers) W.getDispatchInfo().m_enableSatConvex = true;
  if (options_.contact_fingers && finger_joints_.size() == 2) {
    // The two fingers geared to one angle (like a gripper whose fingers are commanded to the
    // same position): two independent torque-limited hinges pinch unstably, the finger touching
    // nearer its hinge wins and pushes the object out. Ratio -1 with Bullet's sign convention
    // (q_a - q_b = 0; ratio +1 would gear them to opposite angles and the motors would fight
    // it), and a position correction so the angles do not drift apart.
    const int a = impl_->mb_index_of_joint[finger_joints_[0]],
              b = impl_->mb_index_of_joint[finger_joints_[1]];
    if (a >= 0 && b >= 0) {
      impl_->finger_gear = std::make_unique<btMultiBodyGearConstraint>(
          &mb, a, &mb, b, btVector3(0, 0, 0), btVector3(0, 0, 0), btMatrix3x3::getIdentity(),
          btMatrix3x3::getIdentity());
      impl_->finger_gear->setGearRatio(-1);
      impl_->finger_gear->setErp(0.5f);
      impl_->finger_gear->setMaxAppliedImpulse(
          btScalar(10 * options_.finger_torque * options_.time_step));
      W.addMultiBodyConstraint(impl_->finger_gear.get());
    }
  }
  set_joint_state(q_, impl_->qdot);
  for (const auto& s : spec.strokes) add_stroke(s);
}

SimWorld::~SimWorld() {
  if (impl_->grasp) {
    impl_->world->removeMultiBodyConstraint(impl_->grasp.get());
    impl_->grasp.reset();
  }
  for (auto& o : objects_) impl_->world->removeRigidBody(o->body.get());
}

void SimWorld::set_joint_state(const std::vector<double>& q, const std::vector<double>& qdot) {
  q_ = q;
  impl_->qdot = qdot;
  btMultiBody& mb = *impl_->arm;
  for (std::size_t j = 0; j < q_.size(); ++j) {
    const int i = impl_->mb_index_of_joint[j];
    if (i < 0 || !robot_->joints()[j].movable()) continue;
    if (options_.contact_fingers && std::find(finger_joints_.begin(), finger_joints_.end(),
                                              static_cast<int>(j)) != finger_joints_.end()) {
      q_[j] = mb.getJointPos(i);  // motor-driven: read, never written
      continue;
    }
    mb.setJointPos(i, btScalar(q_[j]));
    mb.setJointVel(i, btScalar(j < qdot.size() ? qdot[j] : 0.0));
  }
  mb.forwardKinematics(impl_->scratch_q, impl_->scratch_m);
  mb.updateCollisionObjectWorldTransforms(impl_->scratch_q, impl_->scratch_m);
}

void SimWorld::step(int n) {
  btMultiBody& mb = *impl_->arm;
  for (int k = 0; k < n; ++k) {
    if (options_.contact_fingers) {
      // The kinematically driven arm must not fall during the step: gravity would give its
      // links a velocity of g * dt (4 cm/s) that the contact solver sees, and the fingers would
      // rub the object down at that speed (measured: friction pressing a held block into the
      // table at the friction limit). Cancel gravity on every arm link but the motor-driven
      // fingers, which are real dynamic bodies.
      for (int l = 0; l < mb.getNumLinks(); ++l)
        if (!impl_->is_finger_link(l))
          mb.addLinkForce(l, btVector3(0, 0, btScalar(options_.gravity)) * mb.getLinkMass(l));
    }
    impl_->world->stepSimulation(btScalar(options_.time_step), 0, btScalar(options_.time_step));
    // The arm follows its commanded velocity exactly (kinematic drive): contacts and the grasp
    // saw the same velocity during the step, so held objects keep up.
    for (std::size_t j = 0; j < q_.size(); ++j) q_[j] += impl_->qdot[j] * options_.time_step;
    set_joint_state(q_, impl_->qdot);  // contact fingers: reads their new angles back
    time_ += options_.time_step;
  }
}

Eigen::Isometry3d SimWorld::link_pose(int link) const {
  return world_from_base_ * robot_->link_poses(q_)[link];
}

Eigen::Isometry3d SimWorld::collider_pose(int link) const {
  const btMultiBody& mb = *impl_->arm;
  const btMultiBodyLinkCollider* c =
      link == 0 ? mb.getBaseCollider() : mb.getLink(link - 1).m_collider;
  return c ? eig(c->getWorldTransform()) : Eigen::Isometry3d::Identity();
}

Eigen::Isometry3d SimWorld::tool_pose() const {
  return link_pose(tool_link_);
}

Eigen::Isometry3d SimWorld::object_pose(int i) const {
  const ObjectState& o = *objects_[i];
  Eigen::Isometry3d T = eig(o.body->getWorldTransform());
  T.translate(-o.com);
  return T;
}

const std::vector<Eigen::Vector3d>& SimWorld::object_hull(int i) const {
  return objects_[i]->hull;
}

double SimWorld::object_speed(int i) const {
  return eig(objects_[i]->body->getLinearVelocity()).norm();
}

double SimWorld::object_mass(int i) const {
  const double inv = objects_[i]->body->getInvMass();
  return inv > 0 ? 1.0 / inv : 0.0;
}

int SimWorld::object_near(const Eigen::Vector3d& p, double threshold) const {
  int best = -1;
  double best_d = 1e9;
  for (int i = 0; i < object_count(); ++i) {
    if (i == held_ || !objects_[i]->spec.movable) continue;
    const Eigen::Vector3d l = object_pose(i).inverse() * p;
    Object o0 = objects_[i]->spec;
    o0.pose = {0, 0, 0};
    const double hl = object_length(o0) / 2, hw = o0.size.y / 2;
    const double cu = std::clamp(l.x(), -hl, hl), cv = std::clamp(l.y(), -hw, hw);
    const double top = std::max(0.0, object_height_at(o0, {cu, cv}));
    const double dz = l.z() > top ? l.z() - top : (l.z() < 0 ? -l.z() : 0.0);
    const double d = std::sqrt((l.x() - cu) * (l.x() - cu) + (l.y() - cv) * (l.y() - cv) + dz * dz);
    if (d <= threshold && d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

bool SimWorld::attach(int i, bool constraint) {
  if (held_ >= 0 || i < 0 || i >= object_count()) return false;
  ObjectState& o = *objects_[i];
  const Eigen::Isometry3d tool = tool_pose();
  if (!constraint) {
    // Contact grasp: the fingers hold it; the rest of the arm stops colliding with it.
    for (auto& c : impl_->colliders)
      if (std::find(impl_->finger_colliders.begin(), impl_->finger_colliders.end(), c.get()) ==
          impl_->finger_colliders.end())
        o.body->setIgnoreCollisionCheck(c.get(), true);
    held_ = i;
    held_offset_ = tool.inverse() * object_pose(i);
    return true;
  }
  const Eigen::Isometry3d body = eig(o.body->getWorldTransform());
  const Eigen::Isometry3d tool_from_body = tool.inverse() * body;
  // Constraint frames: on the tool link, the body's pose in the tool frame; on the body, identity.
  const int mb_link = tool_link_ - 1;
  const Eigen::Matrix3d R = tool_from_body.linear();
  btMatrix3x3 frameA(btScalar(R(0, 0)), btScalar(R(0, 1)), btScalar(R(0, 2)), btScalar(R(1, 0)),
                     btScalar(R(1, 1)), btScalar(R(1, 2)), btScalar(R(2, 0)), btScalar(R(2, 1)),
                     btScalar(R(2, 2)));
  impl_->grasp = std::make_unique<btMultiBodyFixedConstraint>(
      impl_->arm.get(), mb_link, o.body.get(), bt(Eigen::Vector3d(tool_from_body.translation())),
      btVector3(0, 0, 0), frameA, btMatrix3x3::getIdentity());
  impl_->grasp->setMaxAppliedImpulse(btScalar(5.0));
  impl_->world->addMultiBodyConstraint(impl_->grasp.get());
  for (auto& c : impl_->colliders) o.body->setIgnoreCollisionCheck(c.get(), true);
  held_ = i;
  held_offset_ = tool.inverse() * object_pose(i);
  return true;
}

void SimWorld::detach() {
  if (held_ < 0) return;
  if (impl_->grasp) impl_->world->removeMultiBodyConstraint(impl_->grasp.get());
  impl_->grasp.reset();
  ObjectState& o = *objects_[held_];
  for (auto& c : impl_->colliders) o.body->setIgnoreCollisionCheck(c.get(), false);
  held_ = -1;
}

double SimWorld::arm_penetration(std::string* what) const {
  double worst = 0;
  const btRigidBody* held_body = held_ >= 0 ? objects_[held_]->body.get() : nullptr;
  auto& d = impl_->dispatcher;
  for (int k = 0; k < d.getNumManifolds(); ++k) {
    const btPersistentManifold* mf = d.getManifoldByIndexInternal(k);
    const btCollisionObject* a = mf->getBody0();
    const btCollisionObject* b = mf->getBody1();
    auto ia = impl_->arm_parts.find(a), ib = impl_->arm_parts.find(b);
    const bool arm_a = ia != impl_->arm_parts.end() || (held_body && a == held_body);
    const bool arm_b = ib != impl_->arm_parts.end() || (held_body && b == held_body);
    if (arm_a == arm_b) continue;  // the arm (with what it holds) against something else only
    const auto& fc = impl_->finger_colliders;
    if (std::find(fc.begin(), fc.end(), a) != fc.end() ||
        std::find(fc.begin(), fc.end(), b) != fc.end())
      continue;  // contact fingers touching what they hold (or the held object) is expected
    for (int c = 0; c < mf->getNumContacts(); ++c) {
      const double pen = -mf->getContactPoint(c).getDistance();
      if (pen > worst) {
        worst = pen;
        if (what) {
          const auto it = arm_a ? ia : ib;
          *what = it != impl_->arm_parts.end() ? it->second : "held object";
        }
      }
    }
  }
  return worst;
}

void SimWorld::set_finger_target(double angle) {
  finger_target_ = angle;
  for (auto& m : impl_->finger_motors) m->setPositionTarget(btScalar(angle), 0.2f);
}

bool SimWorld::fingers_touch(int i) const {
  if (impl_->finger_colliders.empty() || i < 0 || i >= object_count()) return false;
  std::vector<bool> touch(impl_->finger_colliders.size(), false);
  for (const FingerContact& c : finger_contacts())
    if (c.object == i && c.distance < 0.001) touch[c.finger] = true;
  return std::all_of(touch.begin(), touch.end(), [](bool t) { return t; });
}

std::vector<FingerContact> SimWorld::finger_contacts() const {
  std::vector<FingerContact> out;
  const auto& fc = impl_->finger_colliders;
  const double dt = options_.time_step;
  auto& d = impl_->dispatcher;
  for (int k = 0; k < d.getNumManifolds(); ++k) {
    const btPersistentManifold* mf = d.getManifoldByIndexInternal(k);
    for (int i = 0; i < object_count(); ++i) {
      const btCollisionObject* body = objects_[i]->body.get();
      // Bullet's normal points from body 1 to body 0 (it pushes body 0 away from body 1).
      const bool obj_is_0 = mf->getBody0() == body;
      const btCollisionObject* other = obj_is_0                 ? mf->getBody1()
                                       : mf->getBody1() == body ? mf->getBody0()
                                                                : nullptr;
      if (!other) continue;
      const auto it = std::find(fc.begin(), fc.end(), other);
      if (it == fc.end()) continue;
      for (int c = 0; c < mf->getNumContacts(); ++c) {
        const btManifoldPoint& cp = mf->getContactPoint(c);
        FingerContact f;
        f.finger = static_cast<int>(it - fc.begin());
        f.object = i;
        const double s = obj_is_0 ? 1.0 : -1.0;
        f.point = eig(obj_is_0 ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB());
        f.normal = s * eig(cp.m_normalWorldOnB);
        f.distance = cp.getDistance();
        f.normal_force = cp.m_appliedImpulse / dt;
        f.friction = s *
                     (eig(cp.m_lateralFrictionDir1) * cp.m_appliedImpulseLateral1 +
                      eig(cp.m_lateralFrictionDir2) * cp.m_appliedImpulseLateral2) /
                     dt;
        out.push_back(f);
      }
    }
  }
  return out;
}

void SimWorld::add_stroke(const InkStroke& stroke_in) {
  if (stroke_in.points.size() < 2) return;
  std::vector<Object> now(objects_.size());
  for (int i = 0; i < object_count(); ++i) {
    now[i] = objects_[i]->spec;
    const Eigen::Isometry3d T = object_pose(i);
    now[i].pose = {T.translation().x(), T.translation().y(),
                   std::atan2(T.linear()(1, 0), T.linear()(0, 0))};
    now[i].z = T.translation().z();
  }
  // Support of a point: the highest object whose top is within 4 mm of the point, else -1
  // (the table) where the point is within 4 mm of the table and under no object, else -2
  // (none: hovering, or inside an object).
  auto support_of = [&](const Vec3& p) {
    double best = -1;
    int sup = std::abs(p.z) <= 0.004 ? -1 : -2;
    for (int i = 0; i < object_count(); ++i) {
      const double h = object_height_at(now[i], {p.x, p.y});
      if (h < 0) continue;
      const double top = now[i].z + h;
      if (top > p.z + 0.004 && sup == -1) sup = -2;
      if (std::abs(top - p.z) <= 0.004 && top > best) {
        best = top;
        sup = i;
      }
    }
    return sup;
  };
  // A planned path has few points: one segment may run from the table up a whole slope. Split
  // the stroke where its support changes (checked every kInkDrapeSpacing, the change located
  // to 10 um), so that each part lies on one surface: the slope part is then draped onto the
  // slope instead of being drawn as a table chord that cuts through it.
  InkStroke stroke = stroke_in;
  stroke.points.clear();
  std::vector<int> support;
  auto lerp = [](const Vec3& a, const Vec3& b, double t) {
    return Vec3{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t};
  };
  for (std::size_t k = 0; k < stroke_in.points.size(); ++k) {
    const Vec3 b = stroke_in.points[k];
    if (k > 0) {
      const Vec3 a = stroke_in.points[k - 1];
      const double l = std::hypot(b.x - a.x, b.y - a.y);
      const int n = std::max(1, static_cast<int>(std::ceil(l / kInkDrapeSpacing)));
      double t_prev = 0;
      for (int j = 1; j <= n; ++j) {
        const double t = static_cast<double>(j) / n;
        const int s = support_of(lerp(a, b, t));
        // A sample on no surface (a chord hovering more than 4 mm above it) changes nothing.
        if (s != -2 && s != support.back()) {
          double lo = t_prev, hi = t;  // not yet s at lo, s at hi
          while ((hi - lo) * l > 1e-5) {
            const double mid = (lo + hi) / 2;
            (support_of(lerp(a, b, mid)) == s ? hi : lo) = mid;
          }
          if (lo > 0) {
            stroke.points.push_back(lerp(a, b, lo));
            support.push_back(support.back());
          }
          if (hi < 1) {
            stroke.points.push_back(lerp(a, b, hi));
            support.push_back(s);
          }
        }
        t_prev = t;
      }
    }
    // A path point on no surface continues the current part (the first one: the table).
    const int sb = support_of(b);
    stroke.points.push_back(b);
    support.push_back(sb != -2 ? sb : support.empty() ? -1 : support.back());
  }
  std::size_t start = 0;
  while (start + 1 < stroke.points.size()) {
    std::size_t end = start + 1;
    while (end + 1 < stroke.points.size() && support[end] == support[start]) ++end;
    InkStroke part = stroke;
    part.points.assign(stroke.points.begin() + static_cast<long>(start),
                       stroke.points.begin() + static_cast<long>(end) + 1);
    // Points start..end-1 share a support; `end` is shared with the next part.
    const int s = support[start];
    if (s < 0) {
      table_ink_.push_back(part);
    } else {
      // In the object's frame, lying exactly on its top surface (the stroke's z came from a
      // terrain of the spec; the body may sit a contact margin higher).
      const Eigen::Isometry3d inv = object_pose(s).inverse();
      Object local = objects_[s]->spec;
      local.pose = {0, 0, 0};
      for (auto& p : part.points) {
        const Eigen::Vector3d l = inv * Eigen::Vector3d(p.x, p.y, p.z);
        const double top = object_height_at(local, {l.x(), l.y()});
        p = {l.x(), l.y(), top >= 0 ? top : l.z()};
      }
      objects_[s]->ink.push_back(part);
    }
    start = end;
  }
}

Scene SimWorld::to_scene() const {
  Scene s = spec_;
  s.strokes = table_ink_;
  for (int i = 0; i < object_count(); ++i) {
    const Eigen::Isometry3d T = object_pose(i);
    Object& o = s.objects[i];
    o.pose = {T.translation().x(), T.translation().y(),
              std::atan2(T.linear()(1, 0), T.linear()(0, 0))};
    o.z = std::max(0.0, T.translation().z());
    if (std::abs(o.z) < 5e-4) o.z = 0;  // resting on the table (contact margin)
    for (InkStroke st : objects_[i]->ink) {
      for (auto& p : st.points) {
        const Eigen::Vector3d w = T * Eigen::Vector3d(p.x, p.y, p.z);
        p = {w.x(), w.y(), w.z()};
      }
      s.strokes.push_back(st);
    }
  }
  return s;
}

TriangleMesh SimWorld::render_mesh(bool with_robot) const {
  TriangleMesh m = build_static_mesh(spec_);
  for (const auto& st : table_ink_) m.append(build_stroke_mesh(st));
  for (int i = 0; i < object_count(); ++i) {
    const Eigen::Isometry3d T = object_pose(i);
    m.append(build_object_mesh(objects_[i]->spec), T);
    if (objects_[i]->ink.empty()) continue;
    // Object ink lies on the object's top, in its frame: laid onto that surface.
    Object local = objects_[i]->spec;
    local.pose = {0, 0, 0};
    local.z = 0;
    const InkSurface surface = objects_ink_surface({local});
    for (const auto& st : objects_[i]->ink) m.append(build_stroke_mesh(st, surface), T);
  }
  if (with_robot) {
    const auto poses = robot_->link_poses(q_);
    for (std::size_t l = 0; l < robot_->links().size(); ++l)
      m.append(robot_->links()[l].visual, world_from_base_ * poses[l]);
  }
  return m;
}

}  // namespace ink
