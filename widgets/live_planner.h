#pragma once
// Live re-planning of both circuits off the GUI thread (a newest-wins JobRunner). Each request
// cancels the running job through its CancelToken; only the newest request's result is
// delivered (stale ones dropped). The planning itself is core's plan_scene / run_episode.

#include <QObject>
#include <QPointer>
#include <QString>
#include <array>

#include "core/planning/circuit_planner.h"
#include "core/planning/diagnosis.h"
#include "core/planning/episode.h"
#include "core/util/progress.h"
#include "widgets/job_runner.h"
#include "widgets/scene_document.h"

namespace ink::widgets {

/// What one planning job produced.
struct PlanOutcome {
  quint64 request = 0;       ///< request number (increases with every request)
  quint64 revision = 0;      ///< document revision the job planned
  bool planned = false;      ///< false: the scene was invalid or planning failed (see error)
  bool afterOracle = false;  ///< circuits of the paper's episode after the oracle's moves
  ink::PlannerKind planner = ink::PlannerKind::AnyAngle;
  ink::ScenePlan plan;    ///< circuits and total reward
  ink::Scene finalScene;  ///< afterOracle: the scene after the moves (with both circuits as ink)
  /// The scene each circuit was planned on (B's with A's planned ink): what the Heightmap tab
  /// shows under the paths and in its cost map layers.
  std::array<ink::Scene, 2> plannedOn;
  /// Why a circuit is infeasible or detours, and the single moves that fix it (planned as it
  /// is, not after the oracle).
  std::array<ink::CircuitDiagnosis, 2> diagnosis;
  QString error;            ///< why nothing was planned
  double milliseconds = 0;  ///< wall time of the job
};

class LivePlanner : public QObject {
  Q_OBJECT
 public:
  explicit LivePlanner(QObject* parent = nullptr);
  /// Cancels the running job and waits for it.
  ~LivePlanner() override;

  /// Plans `scene` (document revision `revision`): as it is, or after its oracle's moves by the
  /// paper's episode rule when `afterOracle`. Returns the request number.
  quint64 request(const ink::Scene& scene, quint64 revision, ink::PlannerKind planner,
                  bool afterOracle);
  /// Reports an invalid scene without planning it (cancels what is running).
  quint64 reject(quint64 revision, const QString& reason);
  /// Follows a document: every change is re-planned (an invalid scene is rejected, never
  /// planned). Null detaches.
  void setDocument(SceneDocument* doc);
  /// The planner used by replan().
  void setPlanner(ink::PlannerKind planner);
  ink::PlannerKind planner() const { return planner_; }
  /// Plan after the oracle's moves (paper episode rule) instead of the scene as it is.
  void setAfterOracle(bool on);
  bool afterOracle() const { return afterOracle_; }
  /// Plans the document's current scene now (what every document change does).
  void replan();

  /// The last delivered outcome.
  const PlanOutcome& latest() const { return latest_; }
  /// True while a job is queued or running.
  bool busy() const { return jobs_.busy(); }
  /// Jobs cancelled so far (for the benchmark and the log).
  quint64 cancelledJobs() const { return jobs_.dropped(); }

 signals:
  /// The newest request's outcome (queued to the GUI thread).
  void planned(const ink::widgets::PlanOutcome& outcome);
  /// A job started on the worker (request number).
  void started(quint64 request);

 private:
  void deliver(const PlanOutcome& outcome);

  QPointer<SceneDocument> doc_;
  QMetaObject::Connection docConnection_;
  ink::PlannerKind planner_ = ink::PlannerKind::AnyAngle;
  bool afterOracle_ = false;
  quint64 lastRequest_ = 0;
  PlanOutcome latest_;
  JobRunner jobs_{JobRunner::Mode::NewestWins};
};

}  // namespace ink::widgets

Q_DECLARE_METATYPE(ink::widgets::PlanOutcome)

namespace ink::widgets {
/// One line for the summary strip: reward per circuit, total, length, resistance, ink volume.
QString plan_summary(const PlanOutcome& outcome);
/// Why circuits are not drawn ("circuit B infeasible: ..."), empty when both are.
QString plan_problems(const PlanOutcome& outcome);
}  // namespace ink::widgets
