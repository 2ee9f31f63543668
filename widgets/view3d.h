#pragma once
// 3D preview (DESIGN.md "The desktop app"): QOpenGLWidget with OpenGL 3.3 core shaders (runs
// on Mesa llvmpipe under Xvfb). Draws the terrain as a lit mesh from the scene's heightmap
// (table, forbidden zones, waste zone, electrode bars), the objects (core's meshes), ink as
// tubes of the real ink width lying on the surface (A red, B blue), and the Jaco arm from the
// bundled URDF and meshes (core's RobotModel), posed by core's kinematics (ArmKinematics IK of
// the top-down grasp pose). With a plan, the episode can be played: each pick and place with
// the object carried, then each stroke being drawn, in the plan's (the paper's) order, timed by
// core's plan_motion(); poses without an IK solution are drawn red with the reason.
// View3DPanel puts the view, the camera presets and the playback controls in one widget.

#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLWidget>
#include <QWidget>
#include <memory>
#include <vector>

#include "core/program/drawing_plan.h"
#include "core/program/plan_builder.h"
#include "widgets/gl_mesh.h"

class QLabel;
class QSlider;
class QPushButton;
class QComboBox;
class QTimer;

namespace ink {
class RobotModel;
class ArmKinematics;
namespace hw {
class DeviceSession;
}
}  // namespace ink

namespace ink::widgets {

/// The OpenGL view.
class View3D : public QOpenGLWidget, protected QOpenGLExtraFunctions {
  Q_OBJECT

 public:
  /// Camera presets.
  enum class Preset { Top, Front, Side, Iso };

  /// Loads the bundled robot (a robot that fails to load is reported by robotError(); the
  /// view then draws the scene without it).
  explicit View3D(QWidget* parent = nullptr);
  ~View3D() override;

  /// The document's scene. While a plan is shown and this is the plan's scene, nothing changes;
  /// a different scene ends the plan's preview (the plan is out of date) and is shown.
  void setScene(const ink::Scene& scene);
  /// Planned circuits shown as ink when there is no plan (e.g. the live planner's result).
  void setCircuitPaths(const std::vector<ink::Vec3>& a, const std::vector<ink::Vec3>& b);
  /// The episode to preview and play (its scene replaces setScene's). Shows its end (all ink).
  void setPlan(const ink::DrawingPlan& plan);
  /// Back to the plain scene.
  void clearPlan();
  /// Playback time, seconds from the plan's start (clamped to [0, duration()]).
  void setTime(double t);
  double time() const { return time_; }
  /// The scene last set (the document's or the simulated world).
  const ink::Scene& scene() const { return scene_; }
  /// Length of the episode, seconds (0 without a plan).
  double duration() const;
  /// Camera presets and "fit the workspace".
  void setPreset(Preset p);
  void fit();
  /// Widget coordinates of a world point under the current camera (for tests and picking).
  QPointF project(const ink::Vec3& p) const;
  /// Why the current pose is unreachable, or empty.
  const QString& poseProblem() const { return poseProblem_; }
  /// What is happening at the current time ("step 2: stroke A, 40 % drawn").
  const QString& activity() const { return activity_; }
  /// Number of keys of the plan whose pose has no IK solution.
  int unreachableKeys() const;
  /// The rig's tool where the arm's status reports put it (world frame, m; the machine frame
  /// is the world frame in mm), drawn as a green pin while a device is connected; `shown`
  /// false hides it.
  void setLiveTool(bool shown, const ink::Vec3& p = {});
  bool liveToolShown() const { return liveToolShown_; }
  const ink::Vec3& liveTool() const { return liveTool_; }
  /// Non-empty when the robot could not be loaded.
  const QString& robotError() const { return robotError_; }
  /// Frames drawn so far (for the frame-rate benchmark).
  long frames() const { return frames_; }

 signals:
  /// The playback time or what it shows changed.
  void timeChanged(double t);
  /// The pose became unreachable (`problem` says why) or reachable again (empty).
  void poseProblemChanged(const QString& problem);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  struct ArmKey;
  QMatrix4x4 viewMatrix() const;
  QMatrix4x4 projMatrix() const;
  void rebuildStatic();
  void rebuildObjects(const ink::Scene& scene);
  void rebuildStrokes();
  void solveKeys();
  void updateState();
  bool serialize_positions_differ(const ink::Scene& now) const;
  void drawMesh(GlMesh& m, const QMatrix4x4& model, const QVector4D& tint, int count = -1);

  ink::Scene scene_;
  ink::DrawingPlan plan_;
  bool hasPlan_ = false;
  std::string planSceneText_;  ///< serialize_scene(plan_.scene)
  std::vector<ink::MotionKey> keys_;
  std::vector<ArmKey> armKeys_;
  std::vector<ink::Vec3> circuits_[2];
  double time_ = 0;

  // Robot.
  std::shared_ptr<ink::RobotModel> robot_;
  std::unique_ptr<ink::ArmKinematics> kin_;
  std::vector<double> home_;
  std::vector<int> fingers_;
  QString robotError_;

  // State at time_.
  std::vector<double> q_;  ///< all model joints
  bool poseBad_ = false;
  QString poseProblem_, activity_;
  ink::Scene objectsScene_;  ///< objects at rest now
  int carried_ = -1;         ///< object index carried, or -1
  QMatrix4x4 carriedPose_;
  int strokeStep_ = -1;   ///< plan step being drawn now
  int strokePoints_ = 0;  ///< its points drawn so far
  bool hasTip_ = false;   ///< the pen is down: ink from the last point reached to the pen
  ink::Vec3 tipFrom_, tipTo_;
  GlMesh tip_;
  bool liveToolShown_ = false;
  ink::Vec3 liveTool_;
  GlMesh liveToolMesh_;

  // GPU.
  bool glReady_ = false;
  bool staticDirty_ = true, objectsDirty_ = true, strokesDirty_ = true;
  QOpenGLShaderProgram program_;
  GlMesh terrain_;
  std::vector<std::unique_ptr<GlMesh>> objects_;
  struct Tube {
    std::unique_ptr<GlMesh> mesh;
    int step = -1;  ///< plan step, -1 for scene strokes and live circuits
  };
  std::vector<Tube> tubes_;
  std::vector<std::unique_ptr<GlMesh>> links_;  ///< per robot link, null without a visual
  ink::Scene glObjectsFor_;

  // Camera.
  QVector3D target_{0.4f, 0.3f, 0.0f};
  float yaw_ = -60, pitch_ = 35, dist_ = 1.6f;
  QPoint lastMouse_;
  long frames_ = 0;
};

/// The 3D view with its camera presets and the episode playback controls.
class SceneDocument;
class LivePlanner;
class SimulationSession;

class View3DPanel : public QWidget {
  Q_OBJECT

 public:
  /// A panel around a new View3D.
  explicit View3DPanel(QWidget* parent = nullptr);
  /// The view itself.
  View3D* view() const { return view_; }
  /// Forwards to the view.
  void setScene(const ink::Scene& scene) { view_->setScene(scene); }
  void setPlan(const ink::DrawingPlan& plan);
  void clearPlan();
  void setCircuitPaths(const std::vector<ink::Vec3>& a, const std::vector<ink::Vec3>& b) {
    view_->setCircuitPaths(a, b);
  }
  /// True while playing.
  bool playing() const;
  /// Follows the document's scene, the live planner's circuit paths and the simulated world
  /// (any may be null): the panel observes them, nobody feeds it.
  void observe(SceneDocument* doc, LivePlanner* planner, SimulationSession* simulation);
  /// Follows the rig: the tool pin where the arm reports it (hidden when the arm closes), and
  /// the time where the streamed program is known executed (DeviceSession::executed()).
  void observeRig(const ink::hw::DeviceSession* rig);

 public slots:
  /// Plays the episode from the current time (from the start when at the end).
  void play();
  /// Stops playing.
  void pause();

 private:
  void sync();
  View3D* view_ = nullptr;
  QPushButton* play_ = nullptr;
  QSlider* slider_ = nullptr;
  QComboBox* speed_ = nullptr;
  QLabel* timeLabel_ = nullptr;
  QLabel* status_ = nullptr;
  QTimer* timer_ = nullptr;
  qint64 lastTick_ = 0;
};

}  // namespace ink::widgets
