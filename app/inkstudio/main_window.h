#pragma once
// InkStudio's main window: composes the panels of widgets/ around one SceneDocument and one
// LivePlanner, lays them out and wires the menus. No logic of its own beyond file handling
// (open / save / recent files / autosave recovery) and window state.

#include <QMainWindow>
#include <QPointer>
#include <QStringList>
#include <QTimer>

#include "widgets/live_planner.h"
#include "widgets/scene_document.h"

class QTabWidget;
class QDockWidget;
class QMenu;

namespace ink::widgets {
class SceneEditor;
class PropertiesPanel;
class ValidationPanel;
class LogPanel;
class HeightmapView;
class SimulationPanel;
class SimulationSession;
class View3DPanel;
class PlanDock;
class HardwareDock;
class PolicyTab;
class TrainingDock;
}  // namespace ink::widgets

namespace inkstudio {

/// Actions of the Device menu. Each triggers the Plan or Hardware dock's own action and is
/// enabled exactly when that action is (E-STOP: while a device is connected, Esc anywhere).
enum class DeviceAction { Connect, StartEmulator, ApprovePlan, Send, EStop };

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  MainWindow();
  ~MainWindow() override;

  /// Adds a central tab after the existing ones (Scene, Heightmap, Simulation, then e.g. "3D",
  /// "Policy"); returns its index. The window takes ownership. A panel's message(QString)
  /// signal, if it has one, shows in the status bar (tabs and docks alike).
  int addCentralTab(const QString& name, QWidget* widget);
  /// Adds a dock named `name` (its object name, title and View-menu entry; the layout is saved
  /// under that name); `widget` may itself be a QDockWidget. The window takes ownership. Adding
  /// "Plan" and "Hardware" enables the Device menu.
  QDockWidget* addDock(const QString& name, QWidget* widget,
                       Qt::DockWidgetArea area = Qt::RightDockWidgetArea);
  /// The Device menu action `a` (for the code that wires the Hardware and Plan docks). The
  /// actions exist from construction on.
  QAction* deviceAction(DeviceAction a) const;
  /// Restores dock layout and geometry from QSettings (call after every dock was added): the
  /// window where it was, never larger than the screen it is on nor partly off it.
  void restoreLayout();
  /// Shrinks and moves the window so its frame lies within the available screen area.
  void fitToScreen();
  /// Help > About's text: version, commit, libraries, where the docs are, the licence.
  QString aboutText() const;

  /// The document every panel observes.
  ink::widgets::SceneDocument* document() const { return doc_; }
  /// The live planner (its `planned` signal carries every new plan).
  ink::widgets::LivePlanner* planner() const { return planner_; }
  ink::widgets::SceneEditor* sceneEditor() const { return editor_; }
  ink::widgets::ValidationPanel* validationPanel() const { return validation_; }
  ink::widgets::LogPanel* logPanel() const { return log_; }
  ink::widgets::HeightmapView* heightmapView() const { return heightmap_; }
  ink::widgets::SimulationPanel* simulationPanel() const { return simulation_; }
  ink::widgets::SimulationSession* simulationSession() const { return simSession_; }
  ink::widgets::View3DPanel* view3dPanel() const { return view3d_; }
  ink::widgets::PlanDock* planDock() const { return plan_; }
  ink::widgets::HardwareDock* hardwareDock() const { return hardware_; }
  /// The Policy tab (a Training dock loads checkpoints into it with loadCheckpoint(path)).
  ink::widgets::PolicyTab* policyTab() const { return policy_; }
  ink::widgets::TrainingDock* trainingDock() const { return training_; }
  /// Shows the central tab named `name` (case-insensitive); false when there is none.
  bool showTab(const QString& name);

  /// Opens a scene file; on failure lists the problems (dialog when `interactive`, always in
  /// the Validation dock and the log) and keeps the current document. Returns success.
  bool openFile(const QString& path, bool interactive = true);
  /// Offers the autosave recovery file of a session that did not end cleanly, if there is one.
  void offerRecovery();
  /// Path of the autosave recovery file.
  static QString recoveryPath();
  /// Writes the recovery file now when the document is modified (what the 30 s timer does).
  void autosave();
  /// Learn > Training dock: shows and raises it (in a window under 900 px high: docked there it
  /// had no room for its form and chart).
  void showTrainingDock();
  /// Closes without asking (`--quit-after`, scripted runs): unsaved edits stay in the recovery
  /// file, offered at the next start, instead of a Save question nobody answers.
  void closeKeepingRecovery();

 protected:
  void closeEvent(QCloseEvent* e) override;

 private slots:
  void showStatusMessage(const QString& text);

 private:
  /// Connects `source`'s message(QString) signal, if any, to the status bar.
  void routeMessages(QObject* source);
  void buildMenus();
  void addOperatorPanels();
  void addLearningPanels();
  bool maybeSave();
  /// False (with the reason in the status bar and the log) while the scene has errors.
  bool savable();
  bool save();
  /// A file that did not load: the Validation dock, the log and a message box list why.
  void showLoadFailure(const QString& path, const std::vector<ink::SceneIssue>& issues,
                       const QStringList& lines, bool interactive);
  bool saveAs();
  void newScene();
  void openDialog();
  void exportPng();
  void generateTask();
  void addRecent(const QString& path);
  void rebuildRecentMenu();
  void updateTitle();

  ink::widgets::SceneDocument* doc_ = nullptr;
  ink::widgets::LivePlanner* planner_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  ink::widgets::SceneEditor* editor_ = nullptr;
  ink::widgets::HeightmapView* heightmap_ = nullptr;
  ink::widgets::SimulationSession* simSession_ = nullptr;
  ink::widgets::SimulationPanel* simulation_ = nullptr;
  ink::widgets::PropertiesPanel* properties_ = nullptr;
  ink::widgets::ValidationPanel* validation_ = nullptr;
  ink::widgets::LogPanel* log_ = nullptr;
  ink::widgets::View3DPanel* view3d_ = nullptr;
  ink::widgets::PlanDock* plan_ = nullptr;
  ink::widgets::HardwareDock* hardware_ = nullptr;
  ink::widgets::PolicyTab* policy_ = nullptr;
  ink::widgets::TrainingDock* training_ = nullptr;
  QMenu* viewMenu_ = nullptr;
  QString lastPlanLog_;  ///< the planner's last line in the log (not repeated)
  QMenu* runMenu_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QAction* device_[5] = {};
  QTimer autosave_;
  bool keepRecovery_ = false;  ///< closeKeepingRecovery(): no Save question, recovery kept
};

}  // namespace inkstudio
