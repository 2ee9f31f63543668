#pragma once
// One simulated episode of the document's scene in core's Environment (Bullet), shared by the
// views that show or drive it: the Simulation tab (Reset, Step, Run all, Stop), the Policy tab
// (acts on the latest observation through stepWith()) and the 3D view (the world after each
// step). Owned by MainWindow; no view holds another. Resets and steps run one at a time on a
// worker (JobRunner); Stop takes effect after the running step; the episode's actions come from
// the scene's oracle, an action file (the `inkctl sim --actions` format) or an external agent.

#include <QObject>
#include <QPointer>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

#include "core/sim/environment.h"
#include "widgets/job_runner.h"

namespace ink::widgets {

class SceneDocument;

/// How the next Reset builds its environment.
struct SimulationSettings {
  ink::PlannerKind planner = ink::PlannerKind::AnyAngle;
  bool depthNoise = false;  ///< the camera's depth noise (0.2 mm + 0.8 mm per meter)
  std::uint64_t seed = 0;   ///< the episode's seed (noise, sensor draws)
};

/// One row of the episode's log: what a reset drew (step -1, inverted electrodes with one
/// step) or one executed step.
struct SimulationRecord {
  int step = -1;  ///< 0-based step index; -1: the reset
  ink::Action action;
  ink::StepInfo info;
};

class SimulationSession : public QObject {
  Q_OBJECT
 public:
  explicit SimulationSession(SceneDocument* doc, QObject* parent = nullptr);
  ~SimulationSession() override;  // drops a running step and waits for it

  void setSettings(const SimulationSettings& s) { settings_ = s; }
  const SimulationSettings& settings() const { return settings_; }
  /// Uses the actions of a file instead of the oracle; false (reason in status and message())
  /// on a bad file, the previous source kept.
  bool loadActions(const QString& path);
  /// Back to the scene's oracle.
  void useOracle();
  /// Where the actions come from: "the scene's oracle" or "FILE (N)".
  QString actionsSource() const { return actionsSource_; }

  int stepsTaken() const { return steps_; }
  int episodeSteps() const { return total_; }
  bool done() const { return done_; }
  double reward() const { return reward_; }
  bool busy() const { return busy_; }
  /// An episode was reset and is not done yet (stepWith() may be called).
  bool episodeRunning() const { return started_ && !done_; }
  /// The fused observation after the last reset or step (null before the first).
  std::shared_ptr<const ink::FusedHeightmap> latestObservation() const { return observation_; }
  /// The world read back into a scene after the last reset or step (null before a reset).
  const ink::Scene* finalScene() const { return hasFinal_ ? &final_ : nullptr; }
  /// The episode's rows since its reset, in order.
  const std::vector<SimulationRecord>& log() const { return log_; }
  /// Primitive status text of step k ("ok / ok"), empty when not taken.
  QString stepStatus(int k) const;
  /// One line on the episode (plain text): "no episode", "step 2 running…", the reward, an
  /// error; statusIsError() tells an error apart.
  QString status() const { return status_; }
  bool statusIsError() const { return statusError_; }

 public slots:
  /// Starts an episode on a copy of the document's scene.
  void resetEpisode();
  /// Executes the next action (resets first when no episode runs).
  void step();
  /// Steps until the episode is done or stop() is called.
  void runAll();
  /// Stops Run all after the running step.
  void stop();
  /// Executes `action`, chosen by an external agent from the latest observation, as the
  /// episode's next step. Refused (message(), nothing runs) while busy or when no episode runs.
  void stepWith(const ink::Action& action);

 signals:
  /// A short message for the status bar.
  void message(const QString& text);
  /// Anything shown changed: busy, the log, the status, the action source.
  void changed();
  /// The simulated world after a reset or a step, with the step's info (the reset's drawn
  /// circuits after a reset).
  void worldUpdated(const ink::Scene& world, const ink::StepInfo& info);
  /// The fused observation after a reset or a step (emitted after worldUpdated and changed);
  /// `step` is the number of steps taken (0 after a reset).
  void observed(const ink::FusedHeightmap& observation, int step);

 private:
  struct Worker;
  struct Run;
  struct Result;
  void submit(bool reset, bool all, const std::optional<ink::Action>& external = {});
  /// One reset or step of `run` on the worker; Run all submits the next step from its result.
  void runStep(std::shared_ptr<const Run> run, bool first);
  void apply(const Result& r);
  void setStatus(const QString& text, bool error = false);

  QPointer<SceneDocument> doc_;
  std::shared_ptr<Worker> worker_;
  JobRunner jobs_;
  SimulationSettings settings_;
  std::vector<ink::Action> actions_;
  bool fromFile_ = false;
  QString actionsSource_ = "the scene's oracle";
  bool stopping_ = false;
  int steps_ = 0, total_ = 0;
  bool done_ = false, busy_ = false, started_ = false;
  double reward_ = 0;
  std::shared_ptr<const ink::FusedHeightmap> observation_;
  ink::Scene final_;
  bool hasFinal_ = false;
  std::vector<SimulationRecord> log_;
  QString status_ = "no episode";
  bool statusError_ = false;
};

}  // namespace ink::widgets
