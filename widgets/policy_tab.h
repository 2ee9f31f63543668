#pragma once
// The Policy tab (visual debugging of policy heatmaps, DESIGN.md): a Transporter checkpoint run
// on an observation, through core's Policy. Observation sources: the document's scene (rendered
// and fused as the simulation's first observation, like `inkctl infer --scene`), the simulation
// session's latest observation, or a file (a demonstration's first step or a capture folder). Shows
// the pick heatmap over the colormap (opacity, colour bar, linear / sqrt / log scale, argmax and
// top-5), the place heatmaps of every rotation for the chosen pick (the argmax or a clicked
// pixel) as small multiples and one large view, the gripper footprint at pick and place, the
// query crop, and the values under the cursor. Step / Run episode execute the policy's action in
// the shared simulation session (SimulationSession); "Use as plan" hands the actions to the Plan
// dock. All work runs on one worker thread (a newest-wins JobRunner): a newer request of a kind
// (load, observe, infer, pick) supersedes an older one of that kind.

#include <QPointer>
#include <QTimer>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "core/learning/heatmap_picture.h"
#include "core/learning/trainer.h"
#include "widgets/job_runner.h"
#include "widgets/scene_document.h"

class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSlider;
class QToolButton;

namespace ink::widgets {

class PickView;
class PolicyEpisode;
class PlaceView;
class SimulationSession;

class PolicyTab : public QWidget {
  Q_OBJECT
 public:
  /// Where the observation comes from.
  enum class Source { Document, Simulation, File };

  /// `sim` (may be null) is the simulation session whose episode Step and Run episode drive.
  PolicyTab(SceneDocument* doc, SimulationSession* sim, QWidget* parent = nullptr);
  ~PolicyTab() override;

  /// Loads a checkpoint on the worker thread (the current policy stays until it succeeds); the
  /// outcome is signalled by checkpointLoaded and shown in the status line.
  void loadCheckpoint(const QString& path);
  bool hasPolicy() const { return policy_ != nullptr; }
  /// The loaded checkpoint's header (weights dropped); meaningful when hasPolicy().
  const ink::Checkpoint& checkpoint() const { return checkpoint_; }
  QString checkpointPath() const { return checkpointPath_; }
  /// The one-line status (errors name the file).
  QString statusText() const;
  /// The checkpoint's configuration as shown.
  QString configText() const;

  /// Chooses the observation source (Document re-observes the scene, Simulation takes the
  /// Simulation tab's latest observation, File the last loaded file).
  void setSource(Source s);
  Source source() const { return source_; }
  /// Loads a demonstration file (.inkdemo, its first step) or a capture folder on the worker
  /// thread and makes it the source; errors go to the status line.
  void loadObservationFile(const QString& path);
  /// The observation shown (null before the first).
  const ink::FusedHeightmap* observation() const { return obs_.get(); }

  /// True while a job (load, observation, inference) is pending.
  bool busy() const { return jobs_.busy(); }
  /// Policy::act on the observation (null until inferred).
  const ink::PolicyOutput* decision() const { return decision_.get(); }
  /// What is shown: the decision, or the place heatmaps for a chosen pick.
  const ink::PolicyOutput* shown() const { return shown_.get(); }
  /// Computes the place heatmaps for pick pixel (col, row) of the learning image (a click).
  void choosePick(int col, int row);
  /// Back to the argmax pick.
  void useArgmaxPick();
  /// The rotation bin of the large place view.
  int rotation() const;
  void setRotation(int bin);
  void setScale(ink::HeatScale s);
  void setOpacity(double opacity);
  /// The readout for map pixel (col, row) of the pick map (`bin` < 0) or of place bin `bin`.
  QString readout(int col, int row, int bin) const;
  /// The readout line's text.
  QString readoutText() const;
  /// Writes the heatmaps overview (the picture `inkctl infer --png` writes) of what is shown.
  bool exportPng(const QString& path);
  /// The Simulation-tab loop Step and Run episode drive (its actions, the final reward).
  const PolicyEpisode* episode() const { return agent_; }

  PickView* pickView() const { return pick_; }
  PlaceView* placeView() const { return place_; }

 public slots:
  /// Observes the document's scene again (Document source).
  void refreshObservation();
  /// Executes the policy's action in the Simulation tab's environment (starting an episode of
  /// the document's scene first when none runs), then shows the new observation's heatmaps.
  void step();
  /// Steps until the episode is done; the final reward is shown.
  void runEpisode();
  /// Stops Run episode after the running step.
  void stopEpisode();
  /// Hands the policy's actions (those executed in the episode, else the current decision) to
  /// the Plan dock through planRequested.
  void useAsPlan();
  /// File dialogs.
  void loadCheckpointInteractive();
  void loadObservationInteractive();
  void exportPngInteractive();

 signals:
  void checkpointLoaded(bool ok, const QString& message);
  /// New heatmaps are shown (a decision or a chosen pick).
  void inferred();
  /// An episode driven by this tab ended with this total reward.
  void episodeFinished(double reward);
  /// "Use as plan": for PlanDock::setActions.
  void planRequested(const std::vector<ink::Action>& actions, const QString& source);
  /// A short message for the status bar.
  void message(const QString& text);

 private:
  enum Kind { Load, Observe, Infer, Pick };
  struct Worker;
  using Apply = std::function<void()>;
  void submit(Kind kind, std::function<Apply()> work);
  void invalidate(Kind kind);
  void setObservation(std::shared_ptr<const ink::FusedHeightmap> obs, const QString& what);
  void infer();
  void simulationObserved(int step);
  void startSteps(int n);
  void continueEpisode();
  void setShown(std::shared_ptr<const ink::PolicyOutput> out);
  void render();
  void setStatus(const QString& text, bool error = false);
  void updateButtons();
  void addRecent(const QString& path);
  void rebuildRecent();
  void showEvent(QShowEvent* e) override;

  QPointer<SceneDocument> doc_;
  QPointer<SimulationSession> sim_;
  std::shared_ptr<Worker> worker_;
  JobRunner jobs_{JobRunner::Mode::NewestWins};  ///< newest wins per Kind
  QTimer debounce_;
  bool dirty_ = true;

  std::shared_ptr<const ink::Policy> policy_;
  ink::Checkpoint checkpoint_;
  QString checkpointPath_;
  Source source_ = Source::Document;
  std::shared_ptr<const ink::FusedHeightmap> obs_, fileObs_;
  QString obsWhat_, fileWhat_;
  std::shared_ptr<const ink::PolicyOutput> decision_, shown_;
  const ink::FusedHeightmap* decisionFor_ = nullptr;
  ink::HeatScale scale_ = ink::HeatScale::Sqrt;
  double opacity_ = 0.7;
  PolicyEpisode* agent_ = nullptr;

  QPushButton *load_ = nullptr, *step_ = nullptr, *run_ = nullptr, *stop_ = nullptr,
              *plan_ = nullptr, *export_ = nullptr;
  QToolButton* recent_ = nullptr;
  QComboBox *sourceBox_ = nullptr, *scaleBox_ = nullptr;
  QSlider* opacitySlider_ = nullptr;
  QLabel *config_ = nullptr, *status_ = nullptr, *readout_ = nullptr, *action_ = nullptr,
         *episodeLabel_ = nullptr;
  QProgressBar* busyBar_ = nullptr;
  PickView* pick_ = nullptr;
  PlaceView* place_ = nullptr;
};

}  // namespace ink::widgets
