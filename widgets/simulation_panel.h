#pragma once
// The Simulation tab: runs the scene's oracle, or an action list loaded from a file (the
// `inkctl sim --actions` format, read by core), in core's Environment (Bullet) step by step on a
// worker thread: Reset, Step, Run all, Stop (takes effect after the running step). Shows each
// pick and place with its primitive status, the observation after each step and the reward
// at the end; the final scene can be opened as a new scene. Another panel (the Policy tab) can
// act as the agent: stepWith() executes its action in the same environment, and observed()
// publishes every observation.

#include <QImage>
#include <QPointer>
#include <QWidget>
#include <memory>
#include <optional>

#include "core/sim/environment.h"
#include "widgets/job_runner.h"
#include "widgets/scene_document.h"

class QLabel;
class QTableWidget;
class QPushButton;
class QComboBox;
class QCheckBox;
class QSpinBox;

namespace ink::widgets {

class SimulationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SimulationPanel(SceneDocument* doc, QWidget* parent = nullptr);
  ~SimulationPanel() override;

  /// Uses the actions of a file instead of the oracle; false (with a message) on a bad file.
  bool loadActions(const QString& path);
  /// Back to the scene's oracle.
  void useOracle();
  /// Steps taken and the episode's total so far.
  int stepsTaken() const { return steps_; }
  int episodeSteps() const { return total_; }
  bool done() const { return done_; }
  double reward() const { return reward_; }
  bool busy() const { return busy_; }
  /// An episode was reset and is not done yet (stepWith() may be called).
  bool episodeRunning() const { return started_ && !done_; }
  /// The fused observation after the last reset or step (null before the first).
  std::shared_ptr<const ink::FusedHeightmap> latestObservation() const { return observation_; }
  /// Primitive status text of step k ("ok / ok").
  QString stepStatus(int k) const;
  /// The world read back into a scene after the last step (empty before a reset).
  const ink::Scene* finalScene() const { return hasFinal_ ? &final_ : nullptr; }

 public slots:
  /// Starts an episode on a copy of the document's scene.
  void resetEpisode();
  /// Executes the next action (resets first when no episode runs).
  void step();
  /// Steps until the episode is done or Stop is pressed.
  void runAll();
  /// Stops Run all after the running step.
  void stop();
  /// Executes `action`, chosen by an external agent (e.g. the Policy tab) from the latest
  /// observation, as the episode's next step. Refused (message, nothing runs) while busy or
  /// when no episode runs.
  void stepWith(const ink::Action& action);

 signals:
  /// A short message for the status bar.
  void message(const QString& text);
  /// "Open final scene as new scene".
  void openScene(const ink::Scene& scene);
  /// Reset or a step finished (UI updated).
  void progressed();
  /// The simulated world after a reset or a step, read back into a scene (for other views,
  /// e.g. a 3D preview), with the step's info (default-constructed after a reset).
  void worldUpdated(const ink::Scene& world, const ink::StepInfo& info);
  /// The fused observation after a reset or a step (emitted after worldUpdated); `step` is the
  /// number of steps taken (0 after a reset).
  void observed(const ink::FusedHeightmap& observation, int step);

 private:
  struct Session;
  struct Run;
  struct Result;
  void submit(bool reset, bool all, const std::optional<ink::Action>& external = {});
  /// One reset or step of `run` on the worker; Run all submits the next step from its result.
  void runStep(std::shared_ptr<const Run> run, bool first);
  void apply(const Result& r);
  void updateButtons();
  /// Shows colormap_ as large as the image area allows (whole pixels, aspect kept).
  void showColormap();
  bool eventFilter(QObject* watched, QEvent* event) override;

  QPointer<SceneDocument> doc_;
  std::shared_ptr<Session> session_;
  JobRunner jobs_;         ///< resets and steps, one at a time
  bool stopping_ = false;  ///< Stop pressed: Run all ends after the running step
  QTableWidget* table_ = nullptr;
  QLabel* image_ = nullptr;
  QImage colormap_;  ///< fused colormap of the latest observation
  std::shared_ptr<const ink::FusedHeightmap> observation_;
  QLabel* status_ = nullptr;
  QLabel* actionsLabel_ = nullptr;
  QPushButton *reset_ = nullptr, *step_ = nullptr, *run_ = nullptr, *stopButton_ = nullptr,
              *open_ = nullptr;
  QComboBox* planner_ = nullptr;
  QCheckBox* noise_ = nullptr;
  QSpinBox* seed_ = nullptr;
  std::vector<ink::Action> actions_;
  bool fromFile_ = false;
  int steps_ = 0, total_ = 0;
  bool done_ = false, busy_ = false, started_ = false;
  double reward_ = 0;
  ink::Scene final_;
  bool hasFinal_ = false;
};

}  // namespace ink::widgets
