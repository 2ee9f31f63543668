#include "widgets/live_planner.h"

#include <QElapsedTimer>
#include <exception>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace ink::widgets {

LivePlanner::LivePlanner(QObject* parent) : QObject(parent) {
  qRegisterMetaType<ink::widgets::PlanOutcome>();
}

LivePlanner::~LivePlanner() = default;

quint64 LivePlanner::request(const ink::Scene& scene, quint64 revision, ink::PlannerKind planner,
                             bool afterOracle) {
  const quint64 n = ++lastRequest_;
  // Newest wins: this request cancels the running job and replaces a queued one.
  jobs_.submit(
      [this, n, scene, revision, planner, afterOracle](const JobContext& job) {
#ifdef __linux__
        // Planning yields to the GUI thread when they share a core (nice +5 for the runner's
        // thread only; it keeps the value for its life).
        thread_local bool niced = false;
        if (!niced)
          niced = setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 5) == 0;
#endif
        job.post([this, n] { emit started(n); });
        PlanOutcome o;
        o.request = n;
        o.revision = revision;
        o.planner = planner;
        o.afterOracle = afterOracle;
        QElapsedTimer t;
        t.start();
        try {
          if (afterOracle) {
            ink::EpisodeOutcome e =
                ink::run_episode(scene, scene.task.oracle, planner, &job.token());
            o.plan.planner = planner;
            o.plan.circuits[0] = e.circuits[0];
            o.plan.circuits[1] = e.circuits[1];
            o.plan.total_reward = e.total_reward;
            o.finalScene = std::move(e.final_scene);
            o.plannedOn = {std::move(e.planned_on[0]), std::move(e.planned_on[1])};
          } else {
            o.plan = ink::plan_scene(scene, planner, &job.token());
            o.plannedOn = {scene, ink::circuit_scene(scene, o.plan, ink::CircuitId::B)};
            o.diagnosis = ink::diagnose_scene(scene, o.plan, planner, {}, &job.token());
          }
          o.planned = true;
        } catch (const std::exception& e) {
          o.error = QString::fromStdString(e.what());
        }
        o.milliseconds = t.nsecsElapsed() / 1e6;
        return o;
      },
      [this](const PlanOutcome& o) { deliver(o); });
  return n;
}

quint64 LivePlanner::reject(quint64 revision, const QString& reason) {
  jobs_.cancel();
  PlanOutcome o;
  o.request = ++lastRequest_;
  o.revision = revision;
  o.error = reason;
  deliver(o);
  return o.request;
}

void LivePlanner::setDocument(SceneDocument* doc) {
  if (docConnection_) disconnect(docConnection_);
  doc_ = doc;
  if (doc_) {
    docConnection_ = connect(doc_, &SceneDocument::changed, this, &LivePlanner::replan);
    replan();
  }
}

void LivePlanner::setPlanner(ink::PlannerKind planner) {
  planner_ = planner;
  replan();
}

void LivePlanner::setAfterOracle(bool on) {
  afterOracle_ = on;
  replan();
}

void LivePlanner::replan() {
  if (!doc_) return;
  if (!doc_->isValid()) {
    int errors = 0;
    for (const auto& is : doc_->issues()) errors += is.severity == ink::SceneIssue::Severity::Error;
    reject(doc_->revision(),
           QString("scene invalid (%1 errors, see Validation): not planned").arg(errors));
    return;
  }
  if (afterOracle_ && doc_->scene().task.oracle.empty()) {
    reject(doc_->revision(), "the scene has no oracle moves to plan after");
    return;
  }
  request(doc_->scene(), doc_->revision(), planner_, afterOracle_);
}

void LivePlanner::deliver(const PlanOutcome& outcome) {
  if (outcome.request != lastRequest_) return;  // stale (the runner drops those already)
  latest_ = outcome;
  emit planned(latest_);
}

QString plan_summary(const PlanOutcome& o) {
  if (!o.planned) return o.error.isEmpty() ? QString("not planned") : o.error;
  QString s;
  double length = 0, ohm = 0, volume = 0;
  for (int c = 0; c < 2; ++c) {
    const auto& cp = o.plan.circuits[c];
    s += QString("%1: %2  ")
             .arg(c == 0 ? "A" : "B")
             .arg(cp.feasible ? QString::number(cp.reward, 'f', 3) : QString("\u2014"));
    if (cp.feasible) length += cp.length, ohm += cp.resistance, volume += cp.ink_volume;
  }
  auto ohms = [&](int c) {
    const auto& cp = o.plan.circuits[c];
    return cp.feasible ? QString::number(cp.resistance, 'f', 1) + " \u03a9" : QString("\u2014");
  };
  s += QString(
           "| total reward %1 | length %2 mm | resistance A %3, B %4 | ink %5 \u00b5l | %6 %7 ms%8")
           .arg(o.plan.total_reward, 0, 'f', 3)
           .arg(length * 1000, 0, 'f', 1)
           .arg(ohms(0), ohms(1))
           .arg(volume * 1e9, 0, 'f', 2)
           .arg(ink::to_string(o.planner))
           .arg(o.milliseconds, 0, 'f', 0)
           .arg(o.afterOracle ? " (after oracle)" : "");
  (void)ohm;
  return s;
}

QString plan_problems(const PlanOutcome& o) {
  if (!o.planned) return o.error;
  QStringList p;
  for (int c = 0; c < 2; ++c) {
    const auto& cp = o.plan.circuits[c];
    const ink::CircuitDiagnosis& d = o.diagnosis[c];
    QString why;
    if (!cp.feasible && !d.blocked_by.empty()) {
      QStringList items;
      for (const auto& b : d.blocked_by) items << QString::fromStdString(b.text());
      why = QString(" \u2014 cut by %1").arg(items.join(", "));
      if (d.has_cut)
        why +=
            QString(" at (%1, %2) mm").arg(d.cut.x * 1e3, 0, 'f', 0).arg(d.cut.y * 1e3, 0, 'f', 0);
    }
    if (!cp.feasible && !d.suggestions.empty()) {
      const ink::Suggestion& s = d.suggestions[0];
      why += QString("; %1 would make it feasible (reward %2 \u2192 %3)")
                 .arg(QString::fromStdString(s.text()))
                 .arg(s.reward_before, 0, 'f', 2)
                 .arg(s.reward_after, 0, 'f', 2);
    } else if (!cp.feasible && d.no_single_move) {
      why += "; no single move makes it feasible";
    }
    if (!cp.feasible)
      p << QString("circuit %1 infeasible: %2%3")
               .arg(c == 0 ? "A" : "B", QString::fromStdString(cp.reason), why);
  }
  return p.join("; ");
}

}  // namespace ink::widgets
