#pragma once
// Plan dock: operator approval before drawing (DESIGN.md "The desktop app"). "Make plan" turns
// the scene and its actions into a DrawingPlan (core/program/plan_builder.h, on a worker
// thread); the summary shows each step (poses in mm/deg, stroke lengths, resistance, ink,
// duration), validate_plan problems and warnings, the G-code per device and the plan hash.
// Approve records the operator's name, the time and the hash in the plan; the approval shows as
// valid only while the hash matches and the scene is the one the plan was made from. This dock
// is the only road from a plan to a device: planForSendChanged() feeds the hardware dock.

#include <QDockWidget>
#include <memory>
#include <vector>

#include "core/program/drawing_plan.h"
#include "core/program/plan_builder.h"
#include "widgets/job_runner.h"

class QAction;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QTabWidget;
class QTreeWidget;
class QListWidget;
class QComboBox;

namespace ink::widgets {

class SceneDocument;

/// The plan dock (a QDockWidget, object name "PlanDock").
class PlanDock : public QDockWidget {
  Q_OBJECT

 public:
  /// An empty dock: no scene, no plan.
  explicit PlanDock(QWidget* parent = nullptr);
  ~PlanDock() override;

  /// The document's current scene. When a plan exists and this scene differs from the plan's
  /// scene, the plan (and its approval) is shown as out of date and cannot be sent.
  void setScene(const ink::Scene& scene);
  /// Follows `doc`'s scene (setScene() after every change; null detaches).
  void setDocument(SceneDocument* doc);
  /// A loaded action list (`inkctl sim --actions` format, parsed by core); empty = the scene's
  /// oracle. Takes effect at the next "Make plan".
  void setActions(const std::vector<ink::Action>& actions, const QString& source = {});
  /// Planner and stroke parameters of the next "Make plan".
  void setBuilderOptions(const ink::PlanBuilderOptions& options);
  /// The rig the G-code listing and validation are for (the hardware dock's rig).
  void setRig(ink::RigProfile rig);
  /// Shows an existing plan (loaded by the caller with ink::load_plan); `path` is where Approve
  /// saves it back (empty: only in memory until "Save plan...").
  void setPlan(const ink::DrawingPlan& plan, const QString& path = {});

  /// True when a plan is shown.
  bool hasPlan() const { return hasPlan_; }
  /// The plan shown (meaningful when hasPlan()).
  const ink::DrawingPlan& plan() const { return plan_; }
  /// Summary of the plan shown.
  const ink::PlanSummary& summary() const { return summary_; }
  /// Whether the plan may be sent; `why` gets the reason when not.
  bool sendable(QString* why = nullptr) const;
  /// True while "Make plan" runs.
  bool busy() const;
  /// The approval as the dock shows it (e.g. "Approved by Ada at ... - valid").
  QString approvalText() const;

  /// Actions for the main window's menus (Run > Make plan, Device > Approve plan).
  QAction* makePlanAction() const { return makeAction_; }
  QAction* approveAction() const { return approveAction_; }

 public slots:
  /// Plans the current scene with the current actions on a worker thread (the newest request
  /// wins: a running build is cancelled and its result dropped).
  void makePlan();
  /// A hand-off (e.g. the Policy tab's "Use policy as plan"): setActions(), then the dock shown
  /// and raised, then makePlan().
  void planActions(const std::vector<ink::Action>& actions, const QString& source);
  /// Approves the plan as `name` without asking; false (with a message) when it cannot be.
  bool approve(const QString& name);
  /// Asks for the operator's name, then approve().
  void approveInteractive();
  /// Asks for a file and saves the plan there (atomically, core's save_plan).
  void savePlanInteractive();
  /// Writes the approved plan's program as G-code for a stock sender (core's
  /// write_exported_program for the dock's rig: one file for a stock GRBL rig, FILE.arm.nc and
  /// FILE.pump.nc for the arm rig). False (after a message) when the plan cannot be sent.
  bool exportGcode(const QString& file);
  /// Asks for the file, then exportGcode().
  void exportGcodeInteractive();

 signals:
  /// A new plan is shown (made or set): for the 3D preview.
  void planChanged(const ink::DrawingPlan& plan);
  /// Whenever the plan, its approval or its currency changes: what the hardware dock may send.
  void planForSendChanged(const ink::DrawingPlan& plan, bool sendable, const QString& reason);
  /// "Make plan" finished (`ok` false: cancelled, invalid scene or bad action; see message).
  void planningFinished(bool ok, const QString& message);
  /// A line for the log dock / status bar.
  void message(const QString& text);

 private:
  QMetaObject::Connection docConnection_;
  struct Built;
  void showBuilt(const Built& b);
  void refresh();
  void updateApproval();
  void emitSendState();

  ink::Scene scene_;
  bool hasScene_ = false;
  std::vector<ink::Action> actions_;
  QString actionsSource_;
  ink::PlanBuilderOptions options_;
  ink::RigProfile rig_ = ink::RigProfile::ArmAndPump;
  ink::DrawingPlan plan_;
  bool hasPlan_ = false;
  bool sceneChanged_ = false;  ///< the document changed since the plan was made
  QString path_;
  std::string planSceneText_;  ///< serialize_scene(plan_.scene), compared on every change
  QStringList notes_;          ///< the builder's messages
  ink::PlanSummary summary_;
  JobRunner jobs_{JobRunner::Mode::NewestWins};  ///< "Make plan"

  QAction* makeAction_ = nullptr;
  QAction* approveAction_ = nullptr;
  QPushButton* makeButton_ = nullptr;
  QPushButton* approveButton_ = nullptr;
  QPushButton* saveButton_ = nullptr;
  QPushButton* exportButton_ = nullptr;
  QComboBox* plannerCombo_ = nullptr;
  QLabel* sourceLabel_ = nullptr;
  QLabel* totalsLabel_ = nullptr;
  QLabel* hashLabel_ = nullptr;
  QLabel* approvalLabel_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  QTreeWidget* steps_ = nullptr;
  QListWidget* problems_ = nullptr;
  QPlainTextEdit* gcodeArm_ = nullptr;
  QPlainTextEdit* gcodePump_ = nullptr;
};

}  // namespace ink::widgets
