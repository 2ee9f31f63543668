#include "widgets/view3d.h"

#include "hw/device_session.h"
#include "widgets/live_planner.h"
#include "widgets/scene_document.h"
#include "widgets/simulation_session.h"

#include <QComboBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QSlider>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <cmath>

#include "core/perception/scene_mesh.h"
#include "core/program/gcode_writer.h"
#include "core/scene/scene_io.h"
#include "core/sim/arm_controller.h"
#include "core/sim/arm_kinematics.h"
#include "core/sim/environment.h"
#include "core/sim/robot_model.h"
#include "core/terrain/terrain.h"
#include "core/util/error.h"

namespace ink::widgets {

namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 p;
layout(location = 1) in vec3 n;
layout(location = 2) in vec3 c;
uniform mat4 mvp;
uniform mat3 nmat;
out vec3 vn;
out vec3 vc;
void main() {
  gl_Position = mvp * vec4(p, 1.0);
  vn = nmat * n;
  vc = c;
})";

const char* kFragment = R"(#version 330 core
in vec3 vn;
in vec3 vc;
uniform vec3 light;
uniform vec4 tint;
out vec4 frag;
void main() {
  vec3 n = normalize(vn);
  float d = abs(dot(n, light));  // two-sided: mesh windings vary
  vec3 col = mix(vc, tint.rgb, tint.a);
  frag = vec4(col * (0.38 + 0.62 * d), 1.0);
})";

constexpr Color kInkA{205, 35, 35};
constexpr Color kInkB{35, 80, 210};
constexpr const char* kBaseLink = "j2n6s200_link_base";
constexpr const char* kToolLink = "j2n6s200_end_effector";
constexpr double kFingersClosed = 1.2;

QMatrix4x4 qmat(const Eigen::Isometry3d& T) {
  QMatrix4x4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = float(T.matrix()(r, c));
  return m;
}

Eigen::Isometry3d world_from_base(const Scene& s) {
  Eigen::Isometry3d B = Eigen::Isometry3d::Identity();
  B.translation() = Eigen::Vector3d(s.robot.base.x, s.robot.base.y, s.robot.base.z);
  B.linear() = Eigen::AngleAxisd(s.robot.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return B;
}

Eigen::Isometry3d tool_pose(const MotionKey& k) {
  return ArmController::grasp_pose(Eigen::Vector3d(k.tool.x, k.tool.y, k.tool.z), k.yaw);
}

}  // namespace

/// IK of one motion key.
struct View3D::ArmKey {
  std::vector<double> q;  ///< chain joints
  bool ok = true;
  QString reason;
};

View3D::View3D(QWidget* parent) : QOpenGLWidget(parent) {
  QSurfaceFormat f;
  f.setVersion(3, 3);
  f.setProfile(QSurfaceFormat::CoreProfile);
  f.setDepthBufferSize(24);
  // Multisampling costs llvmpipe a factor of 2-3; INK_GL_SAMPLES=4 turns it on (real GPUs).
  f.setSamples(qEnvironmentVariableIntValue("INK_GL_SAMPLES"));
  setFormat(f);
  setMinimumSize(320, 240);
  setFocusPolicy(Qt::StrongFocus);
  try {
    robot_ = std::make_shared<RobotModel>(RobotModel::load(ink::Environment::default_urdf()));
    kin_ = std::make_unique<ArmKinematics>(*robot_, kBaseLink, kToolLink);
    home_ = ArmController::home();
    for (const char* name : {"j2n6s200_joint_finger_1", "j2n6s200_joint_finger_2"}) {
      const int j = robot_->joint_index(name);
      if (j >= 0) fingers_.push_back(j);
    }
  } catch (const std::exception& e) {
    robotError_ = QString::fromStdString(e.what());
    robot_.reset();
    kin_.reset();
  }
  scene_ = make_empty_scene(false);
  objectsScene_ = scene_;
  setPreset(Preset::Iso);
  updateState();
}

View3D::~View3D() {
  makeCurrent();
  terrain_.destroy();
  for (auto& o : objects_) o->destroy();
  for (auto& t : tubes_) t.mesh->destroy();
  tip_.destroy();
  liveToolMesh_.destroy();
  for (auto& l : links_)
    if (l) l->destroy();
  doneCurrent();
}

void View3D::setScene(const Scene& scene) {
  scene_ = scene;
  if (hasPlan_) {
    // The plan's episode is shown while the document is the plan's scene; an edit makes the
    // plan out of date, and the view shows the document again.
    if (serialize_scene(scene) == planSceneText_) return;
    hasPlan_ = false;
    keys_.clear();
    armKeys_.clear();
    time_ = 0;
    emit timeChanged(time_);
  }
  objectsScene_ = scene;
  staticDirty_ = objectsDirty_ = strokesDirty_ = true;
  updateState();
  update();
}

void View3D::setCircuitPaths(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  circuits_[0] = a;
  circuits_[1] = b;
  strokesDirty_ = true;
  update();
}

void View3D::setPlan(const DrawingPlan& plan) {
  plan_ = plan;
  planSceneText_ = serialize_scene(plan.scene);
  hasPlan_ = true;
  keys_.clear();
  try {
    keys_ = plan_motion(make_program(plan));
  } catch (const Error&) {  // a plan the arm rig cannot run: shown without motion
  }
  solveKeys();
  staticDirty_ = objectsDirty_ = strokesDirty_ = true;
  time_ = duration();
  updateState();
  update();
  emit timeChanged(time_);
}

void View3D::clearPlan() {
  hasPlan_ = false;
  keys_.clear();
  armKeys_.clear();
  time_ = 0;
  objectsScene_ = scene_;
  staticDirty_ = objectsDirty_ = strokesDirty_ = true;
  updateState();
  update();
  emit timeChanged(time_);
}

double View3D::duration() const {
  return keys_.empty() ? 0 : keys_.back().t;
}

int View3D::unreachableKeys() const {
  int n = 0;
  for (const auto& k : armKeys_) n += !k.ok;
  return n;
}

void View3D::setTime(double t) {
  time_ = std::clamp(t, 0.0, duration());
  updateState();
  update();
  emit timeChanged(time_);
}

void View3D::solveKeys() {
  armKeys_.assign(keys_.size(), ArmKey());
  if (!kin_) return;
  const Eigen::Isometry3d B = world_from_base(plan_.scene).inverse();
  std::vector<double> seed = home_;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    const MotionKey& k = keys_[i];
    ArmKey& a = armKeys_[i];
    if (i > 0 && k.tool.x == keys_[i - 1].tool.x && k.tool.y == keys_[i - 1].tool.y &&
        k.tool.z == keys_[i - 1].tool.z && k.yaw == keys_[i - 1].yaw) {
      a = armKeys_[i - 1];  // a gripper or pump change: same pose
      continue;
    }
    // The tool may turn by pi about z (the fingers are symmetric): take the nearer solution.
    IkResult best;
    for (double flip : {0.0, M_PI}) {
      MotionKey kk = k;
      kk.yaw += flip;
      IkResult r = kin_->inverse(B * tool_pose(kk), seed, 1e-3, 1e-2, 8);
      if (r.status == IkStatus::Ok) {
        best = r;
        break;
      }
      if (best.q.empty()) best = r;
    }
    a.q = best.q.empty() ? seed : best.q;
    a.ok = best.status == IkStatus::Ok;
    if (!a.ok) {
      const double r =
          std::hypot(k.tool.x - plan_.scene.robot.base.x, k.tool.y - plan_.scene.robot.base.y);
      a.reason = tr("unreachable: tool at (%1, %2, %3) mm, yaw %4 deg has no IK solution within "
                    "the joint limits (%5 mm from the base axis, reach %6 mm; error %7 mm)")
                     .arg(k.tool.x * 1000, 0, 'f', 1)
                     .arg(k.tool.y * 1000, 0, 'f', 1)
                     .arg(k.tool.z * 1000, 0, 'f', 1)
                     .arg(k.yaw * 180 / M_PI, 0, 'f', 1)
                     .arg(r * 1000, 0, 'f', 0)
                     .arg(plan_.scene.robot.reach * 1000, 0, 'f', 0)
                     .arg(best.position_error * 1000, 0, 'f', 1);
    } else {
      seed = a.q;
    }
  }
}

void View3D::updateState() {
  const QString old_problem = poseProblem_;
  carried_ = -1;
  strokeStep_ = -1;
  strokePoints_ = 0;
  hasTip_ = false;
  poseProblem_.clear();
  poseBad_ = false;
  std::vector<double> chain = home_;
  double fingers = 0;
  if (!hasPlan_ || keys_.empty()) {
    activity_ = hasPlan_ ? tr("plan without motion") : QString();
    if (hasPlan_ && objectsScene_.objects.size() != plan_.scene.objects.size()) {
      objectsScene_ = plan_.scene;
      objectsDirty_ = true;
    }
  } else {
    // Segment i -> i+1 holds time_; the state is key i's, the tool moves towards key i+1.
    std::size_t i = 0;
    while (i + 1 < keys_.size() && keys_[i + 1].t <= time_) ++i;
    const MotionKey& a = keys_[i];
    const MotionKey& b = i + 1 < keys_.size() ? keys_[i + 1] : a;
    const double span = b.t - a.t;
    const double f = span > 0 ? std::clamp((time_ - a.t) / span, 0.0, 1.0) : 0.0;
    const ArmKey& ka = armKeys_[i];
    const ArmKey& kb = armKeys_[i + 1 < keys_.size() ? i + 1 : i];
    if (!ka.q.empty() && ka.q.size() == kb.q.size()) {
      chain = ka.q;
      for (std::size_t j = 0; j < chain.size(); ++j) chain[j] += f * (kb.q[j] - ka.q[j]);
    }
    if (!ka.ok || (f > 0 && !kb.ok)) {
      poseBad_ = true;
      poseProblem_ = !ka.ok ? ka.reason : kb.reason;
    }
    fingers = a.closed ? kFingersClosed : 0;
    const int step = a.step < 0 ? (i == 0 ? 0 : int(plan_.steps.size())) : a.step;
    Scene now = scene_before_step(plan_, std::size_t(std::max(0, step)));
    const bool in_pick = step < int(plan_.steps.size()) && step >= 0 &&
                         plan_.steps[std::size_t(step)].kind == PlanStep::Kind::PickPlace;
    if (in_pick) {
      const auto& pp = plan_.steps[std::size_t(step)].pick_place;
      const int obj = now.find_object(pp.object);
      // Released already in this step: at its place.
      bool grasped_before = false;
      std::size_t grasp_key = 0;
      for (std::size_t j = 0; j <= i; ++j)
        if (keys_[j].step == step && keys_[j].closed) {
          if (!grasped_before) grasp_key = j;
          grasped_before = true;
        }
      if (obj >= 0 && a.closed) {
        carried_ = obj;
        const Eigen::Isometry3d grasp = tool_pose(keys_[grasp_key]);
        const Eigen::Isometry3d offset =
            grasp.inverse() * object_pose(now.objects[std::size_t(obj)]);
        MotionKey cur = a;
        cur.tool = {a.tool.x + f * (b.tool.x - a.tool.x), a.tool.y + f * (b.tool.y - a.tool.y),
                    a.tool.z + f * (b.tool.z - a.tool.z)};
        carriedPose_ = qmat(tool_pose(cur) * offset);
        activity_ = tr("step %1: carrying %2").arg(step).arg(QString::fromStdString(pp.object));
      } else if (obj >= 0 && grasped_before) {
        now = scene_before_step(plan_, std::size_t(step) + 1);
        activity_ = tr("step %1: %2 placed").arg(step).arg(QString::fromStdString(pp.object));
      } else {
        activity_ =
            tr("step %1: going to pick %2").arg(step).arg(QString::fromStdString(pp.object));
      }
    } else if (step < int(plan_.steps.size())) {
      strokeStep_ = step;
      strokePoints_ = a.ink_points;
      const auto& st = plan_.steps[std::size_t(step)].stroke;
      if (a.pumping && a.ink_points >= 1 && std::size_t(a.ink_points) <= st.points.size()) {
        hasTip_ = true;
        tipFrom_ = st.points[std::size_t(a.ink_points - 1)];
        tipTo_ = {a.tool.x + f * (b.tool.x - a.tool.x), a.tool.y + f * (b.tool.y - a.tool.y),
                  a.tool.z + f * (b.tool.z - a.tool.z)};
      }
      activity_ = tr("step %1: stroke %2, %3 of %4 points drawn")
                      .arg(step)
                      .arg(QString::fromStdString(st.circuit))
                      .arg(strokePoints_)
                      .arg(st.points.size());
    } else {
      activity_ = tr("episode done");
    }
    if (serialize_positions_differ(now)) {
      objectsScene_ = now;
      objectsDirty_ = true;
    }
  }
  if (robot_) {
    q_.assign(robot_->joints().size(), 0.0);
    for (std::size_t j = 0; j < kin_->joints().size() && j < chain.size(); ++j)
      q_[std::size_t(kin_->joints()[j])] = chain[j];
    for (int j : fingers_) q_[std::size_t(j)] = fingers;
  }
  if (poseProblem_ != old_problem) emit poseProblemChanged(poseProblem_);
}

bool View3D::serialize_positions_differ(const Scene& now) const {
  if (now.objects.size() != objectsScene_.objects.size()) return true;
  for (std::size_t i = 0; i < now.objects.size(); ++i) {
    const Object& a = now.objects[i];
    const Object& b = objectsScene_.objects[i];
    if (a.pose.x != b.pose.x || a.pose.y != b.pose.y || a.pose.yaw != b.pose.yaw || a.z != b.z ||
        a.id != b.id)
      return true;
  }
  return false;
}

void View3D::initializeGL() {
  initializeOpenGLFunctions();
  program_.addShaderFromSourceCode(QOpenGLShader::Vertex, kVertex);
  program_.addShaderFromSourceCode(QOpenGLShader::Fragment, kFragment);
  program_.link();
  glEnable(GL_DEPTH_TEST);
  if (robot_) {
    links_.clear();
    for (const RobotLink& l : robot_->links()) {
      if (l.visual.empty()) {
        links_.push_back(nullptr);
        continue;
      }
      auto m = std::make_unique<GlMesh>();
      m->create(mesh_geometry(l.visual));
      links_.push_back(std::move(m));
    }
  }
  glReady_ = true;
}

void View3D::resizeGL(int, int) {}

void View3D::rebuildStatic() {
  // The terrain of the scene without objects (drawn as solids, so they can be carried) and
  // without ink (drawn as tubes).
  Scene bare = hasPlan_ ? plan_.scene : scene_;
  bare.objects.clear();
  bare.strokes.clear();
  terrain_.create(terrain_geometry(build_terrain(bare), bare));
  staticDirty_ = false;
}

void View3D::rebuildObjects(const Scene& s) {
  for (auto& o : objects_) o->destroy();
  objects_.clear();
  for (const Object& o : s.objects) {
    auto m = std::make_unique<GlMesh>();
    m->create(mesh_geometry(build_object_mesh(o)));
    objects_.push_back(std::move(m));
  }
  objectsDirty_ = false;
}

void View3D::rebuildStrokes() {
  for (auto& t : tubes_) t.mesh->destroy();
  tubes_.clear();
  const Scene& s = hasPlan_ ? plan_.scene : scene_;
  const double r = s.ink.width / 2;
  auto add = [&](const std::vector<Vec3>& pts, Color c, int step) {
    if (pts.size() < 2) return;
    Tube t;
    t.mesh = std::make_unique<GlMesh>();
    t.mesh->create(tube_geometry(pts, r, c));
    t.step = step;
    tubes_.push_back(std::move(t));
  };
  for (const InkStroke& st : s.strokes)
    add(st.points, st.circuit == CircuitId::A ? kInkA : kInkB, -1);
  if (hasPlan_) {
    for (std::size_t i = 0; i < plan_.steps.size(); ++i)
      if (plan_.steps[i].kind == PlanStep::Kind::Stroke)
        add(plan_.steps[i].stroke.points, plan_.steps[i].stroke.circuit == "B" ? kInkB : kInkA,
            int(i));
  } else {
    add(circuits_[0], kInkA, -1);
    add(circuits_[1], kInkB, -1);
  }
  strokesDirty_ = false;
}

QMatrix4x4 View3D::viewMatrix() const {
  const float p = qDegreesToRadians(pitch_), y = qDegreesToRadians(yaw_);
  const QVector3D eye = target_ + dist_ * QVector3D(std::cos(p) * std::cos(y),
                                                    std::cos(p) * std::sin(y), std::sin(p));
  QMatrix4x4 v;
  v.lookAt(eye, target_, QVector3D(0, 0, 1));
  return v;
}

QMatrix4x4 View3D::projMatrix() const {
  QMatrix4x4 m;
  m.perspective(35.0f, float(width()) / float(std::max(1, height())), 0.02f, 20.0f);
  return m;
}

QPointF View3D::project(const Vec3& p) const {
  const QVector3D ndc =
      (projMatrix() * viewMatrix()).map(QVector3D(float(p.x), float(p.y), float(p.z)));
  return {(ndc.x() + 1) / 2 * width(), (1 - ndc.y()) / 2 * height()};
}

void View3D::drawMesh(GlMesh& m, const QMatrix4x4& model, const QVector4D& tint, int count) {
  const QMatrix4x4 vp = projMatrix() * viewMatrix();
  program_.setUniformValue("mvp", vp * model);
  program_.setUniformValue("nmat", model.normalMatrix());
  program_.setUniformValue("tint", tint);
  m.draw(this, count);
}

void View3D::paintGL() {
  ++frames_;
  glClearColor(0.82f, 0.86f, 0.90f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (staticDirty_) rebuildStatic();
  if (objectsDirty_) rebuildObjects(objectsScene_);
  if (strokesDirty_) rebuildStrokes();
  program_.bind();
  program_.setUniformValue("light", QVector3D(0.35f, -0.45f, 0.82f).normalized());
  const QVector4D none(0, 0, 0, 0);
  QMatrix4x4 id;
  drawMesh(terrain_, id, none);
  for (std::size_t i = 0; i < objects_.size() && i < objectsScene_.objects.size(); ++i) {
    const QMatrix4x4 pose =
        int(i) == carried_ ? carriedPose_ : qmat(object_pose(objectsScene_.objects[i]));
    drawMesh(*objects_[i], pose, none);
  }
  for (Tube& t : tubes_) {
    if (t.step < 0 || !hasPlan_ || keys_.empty()) {
      drawMesh(*t.mesh, id, none);
      continue;
    }
    // Plan strokes: done ones whole, the current one up to the point reached, later ones not.
    const int current = strokeStep_;
    bool done = false;
    if (time_ >= duration()) {
      done = true;
    } else {
      std::size_t i = 0;
      while (i + 1 < keys_.size() && keys_[i + 1].t <= time_) ++i;
      done = keys_[i].step > t.step || (keys_[i].step < 0 && i > 0);
    }
    if (done)
      drawMesh(*t.mesh, id, none);
    else if (current == t.step && strokePoints_ >= 2)
      drawMesh(*t.mesh, id, none, tube_index_count(strokePoints_));
  }
  if (hasTip_) {  // the ink between the last point reached and the pen, growing
    const Scene& sc = hasPlan_ ? plan_.scene : scene_;
    const auto& st = plan_.steps[std::size_t(strokeStep_)].stroke;
    tip_.create(
        tube_geometry({tipFrom_, tipTo_}, sc.ink.width / 2, st.circuit == "B" ? kInkB : kInkA));
    drawMesh(tip_, id, none);
  }
  if (liveToolShown_) {  // a pin standing on the reported tool point
    const Vec3& p = liveTool_;
    liveToolMesh_.create(tube_geometry({p, {p.x, p.y, p.z + 0.05}}, 0.004, {40, 200, 60}));
    drawMesh(liveToolMesh_, id, none);
  }
  if (robot_ && links_.size() == robot_->links().size()) {
    const std::vector<Eigen::Isometry3d> poses = robot_->link_poses(q_);
    const Eigen::Isometry3d B = world_from_base(hasPlan_ ? plan_.scene : scene_);
    const QVector4D tint = poseBad_ ? QVector4D(0.9f, 0.05f, 0.05f, 0.75f) : none;
    for (std::size_t l = 0; l < links_.size(); ++l)
      if (links_[l]) drawMesh(*links_[l], qmat(B * poses[l]), tint);
  }
  program_.release();
}

void View3D::setLiveTool(bool shown, const Vec3& p) {
  if (shown == liveToolShown_ &&
      (!shown || (p.x == liveTool_.x && p.y == liveTool_.y && p.z == liveTool_.z)))
    return;
  liveToolShown_ = shown;
  liveTool_ = p;
  update();
}

void View3D::setPreset(Preset p) {
  switch (p) {
    case Preset::Top:
      yaw_ = -90, pitch_ = 89.5f;
      break;
    case Preset::Front:
      yaw_ = -90, pitch_ = 18;
      break;
    case Preset::Side:
      yaw_ = 0, pitch_ = 18;
      break;
    case Preset::Iso:
      yaw_ = -55, pitch_ = 38;
      break;
  }
  fit();
}

void View3D::fit() {
  // The workspace and the arm standing beside it (base off the table edge, about 0.5 m tall).
  const Scene& s = hasPlan_ ? plan_.scene : scene_;
  const float y0 = float(std::min(0.0, s.robot.base.y)), y1 = float(s.workspace.size_y);
  target_ = QVector3D(float(s.workspace.size_x / 2), (y0 + y1) / 2, 0.08f);
  const float radius = 0.5f * std::hypot(float(s.workspace.size_x), y1 - y0) * 1.1f;
  dist_ = radius / std::sin(qDegreesToRadians(35.0f / 2));
  update();
}

void View3D::mousePressEvent(QMouseEvent* e) {
  lastMouse_ = e->position().toPoint();
}

void View3D::mouseMoveEvent(QMouseEvent* e) {
  const QPoint d = e->position().toPoint() - lastMouse_;
  lastMouse_ = e->position().toPoint();
  if (e->buttons() & Qt::LeftButton) {
    yaw_ -= 0.4f * d.x();
    pitch_ = std::clamp(pitch_ + 0.4f * d.y(), -5.0f, 89.5f);
  } else if (e->buttons() & (Qt::RightButton | Qt::MiddleButton)) {
    const QMatrix4x4 v = viewMatrix();
    const QVector3D right(v(0, 0), v(0, 1), v(0, 2)), up(v(1, 0), v(1, 1), v(1, 2));
    const float scale = dist_ * 0.0012f;
    target_ += (-d.x() * right + d.y() * up) * scale;
  }
  update();
}

void View3D::wheelEvent(QWheelEvent* e) {
  dist_ = std::clamp(dist_ * std::pow(0.9f, e->angleDelta().y() / 120.0f), 0.1f, 10.0f);
  update();
}

// ---------------------------------------------------------------------------------------------

View3DPanel::View3DPanel(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(0, 0, 0, 0);
  auto* bar = new QHBoxLayout;
  view_ = new View3D(this);
  const std::pair<const char*, View3D::Preset> presets[] = {{"Top", View3D::Preset::Top},
                                                            {"Front", View3D::Preset::Front},
                                                            {"Side", View3D::Preset::Side},
                                                            {"Iso", View3D::Preset::Iso}};
  for (const auto& [name, p] : presets) {
    auto* b = new QToolButton(this);  // compact: the bar must fit a narrow window
    b->setText(tr(name));
    b->setObjectName(QString("preset") + name);
    const View3D::Preset preset = p;
    connect(b, &QToolButton::clicked, this, [this, preset] { view_->setPreset(preset); });
    bar->addWidget(b);
  }
  auto* fitb = new QToolButton(this);
  fitb->setText(tr("Fit"));
  connect(fitb, &QToolButton::clicked, view_, &View3D::fit);
  bar->addWidget(fitb);
  bar->addSpacing(12);
  play_ = new QPushButton(tr("Play"), this);
  play_->setObjectName("play");
  connect(play_, &QPushButton::clicked, this, [this] { playing() ? pause() : play(); });
  bar->addWidget(play_);
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setRange(0, 1000);
  connect(slider_, &QSlider::sliderMoved, this,
          [this](int v) { view_->setTime(view_->duration() * v / 1000.0); });
  bar->addWidget(slider_, 1);
  speed_ = new QComboBox(this);
  for (int s : {1, 5, 10, 30}) speed_->addItem(QString("%1x").arg(s), s);
  speed_->setCurrentIndex(2);
  speed_->setToolTip(tr("Playback speed"));
  bar->addWidget(speed_);
  timeLabel_ = new QLabel(this);
  timeLabel_->setMinimumWidth(110);
  bar->addWidget(timeLabel_);
  v->addLayout(bar);
  v->addWidget(view_, 1);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  v->addWidget(status_);
  timer_ = new QTimer(this);
  timer_->setInterval(16);
  connect(timer_, &QTimer::timeout, this, [this] {
    const qint64 now = QDateTime::currentMSecsSinceEpoch();
    const double dt = (now - lastTick_) / 1000.0 * speed_->currentData().toInt();
    lastTick_ = now;
    view_->setTime(view_->time() + dt);
    if (view_->time() >= view_->duration()) pause();
  });
  connect(view_, &View3D::timeChanged, this, &View3DPanel::sync);
  connect(view_, &View3D::poseProblemChanged, this, &View3DPanel::sync);
  sync();
}

void View3DPanel::setPlan(const DrawingPlan& plan) {
  pause();
  view_->setPlan(plan);
  sync();
}

void View3DPanel::clearPlan() {
  pause();
  view_->clearPlan();
  sync();
}

void View3DPanel::observe(SceneDocument* doc, LivePlanner* planner, SimulationSession* simulation) {
  if (doc) {
    auto follow = [this, doc] { setScene(doc->scene()); };
    connect(doc, &SceneDocument::changed, this, follow);
    follow();
  }
  if (planner)
    connect(planner, &LivePlanner::planned, this, [this](const PlanOutcome& o) {
      if (o.planned) setCircuitPaths(o.plan.circuits[0].path, o.plan.circuits[1].path);
    });
  if (simulation)
    connect(simulation, &SimulationSession::worldUpdated, this,
            [this](const ink::Scene& world, const ink::StepInfo&) { setScene(world); });
}

void View3DPanel::observeRig(const ink::hw::DeviceSession* rig) {
  using ink::hw::DeviceSession;
  connect(rig, &DeviceSession::statusChanged, this,
          [this](ink::Device d, const ink::hw::DeviceStatus& s) {
            if (d != ink::Device::Arm || !s.has_position) return;
            view_->setLiveTool(true,
                               {s.position[0] / 1000, s.position[1] / 1000, s.position[2] / 1000});
          });
  connect(rig, &DeviceSession::closed, this, [this](ink::Device d, const QString&) {
    if (d == ink::Device::Arm) view_->setLiveTool(false);
  });
  connect(rig, &DeviceSession::executed, this,
          [this](long, double seconds) { view_->setTime(seconds); });
}

bool View3DPanel::playing() const {
  return timer_->isActive();
}

void View3DPanel::play() {
  if (view_->duration() <= 0) return;
  if (view_->time() >= view_->duration()) view_->setTime(0);
  lastTick_ = QDateTime::currentMSecsSinceEpoch();
  timer_->start();
  play_->setText(tr("Pause"));
}

void View3DPanel::pause() {
  timer_->stop();
  play_->setText(tr("Play"));
}

void View3DPanel::sync() {
  const double d = view_->duration();
  play_->setEnabled(d > 0);
  slider_->setEnabled(d > 0);
  if (!slider_->isSliderDown())
    slider_->setValue(d > 0 ? int(std::lround(1000 * view_->time() / d)) : 0);
  timeLabel_->setText(d > 0 ? tr("%1 / %2 s").arg(view_->time(), 0, 'f', 1).arg(d, 0, 'f', 0)
                            : tr("no plan"));
  QString text = view_->activity();
  if (d <= 0 && text.isEmpty())
    text = tr("No plan to play: make one with Run > Make plan (or Make plan in the Plan dock).");
  if (!view_->robotError().isEmpty())
    text += tr("  (robot not shown: %1)").arg(view_->robotError());
  if (!view_->poseProblem().isEmpty()) {
    status_->setStyleSheet("color:#c62828;font-weight:bold;");
    status_->setText(view_->poseProblem());
  } else {
    status_->setStyleSheet({});
    const int bad = view_->unreachableKeys();
    status_->setText(bad > 0 ? text + tr("  - %1 pose(s) of this plan unreachable").arg(bad)
                             : text);
  }
}

}  // namespace ink::widgets
