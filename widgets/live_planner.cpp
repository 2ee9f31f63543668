#include "widgets/live_planner.h"

#include <QElapsedTimer>
#include <QMetaObject>
#include <exception>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace ink::widgets {

LivePlanner::LivePlanner(QObject* parent) : QObject(parent) {
  qRegisterMetaType<ink::widgets::PlanOutcome>();
  worker_ = std::thread([this] { loop(); });
}

LivePlanner::~LivePlanner() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
    if (running_) running_->cancel();
  }
  wake_.notify_all();
  worker_.join();
}

quint64 LivePlanner::request(const ink::Scene& scene, quint64 revision, ink::PlannerKind planner,
                             bool afterOracle) {
  auto job = std::make_unique<Job>();
  job->scene = scene;
  job->revision = revision;
  job->planner = planner;
  job->afterOracle = afterOracle;
  quint64 n;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    n = job->request = ++lastRequest_;
    if (pending_) ++cancelled_;
    pending_ = std::move(job);
    if (running_ && !running_->cancelled()) {
      running_->cancel();
      ++cancelled_;
    }
  }
  wake_.notify_one();
  return n;
}

quint64 LivePlanner::reject(quint64 revision, const QString& reason) {
  PlanOutcome o;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    o.request = ++lastRequest_;
    pending_.reset();
    if (running_) running_->cancel();
  }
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

bool LivePlanner::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_ != nullptr || runningJob_;
}

quint64 LivePlanner::cancelledJobs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cancelled_;
}

void LivePlanner::loop() {
#ifdef __linux__
  // Planning yields to the GUI thread when they share a core (nice +5 for this thread only).
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 5);
#endif
  for (;;) {
    std::unique_ptr<Job> job;
    std::shared_ptr<ink::CancelToken> token = std::make_shared<ink::CancelToken>();
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return quit_ || pending_ != nullptr; });
      if (quit_) return;
      job = std::move(pending_);
      running_ = token;
      runningJob_ = true;
    }
    QMetaObject::invokeMethod(
        this, [this, n = job->request] { emit started(n); }, Qt::QueuedConnection);
    PlanOutcome o;
    o.request = job->request;
    o.revision = job->revision;
    o.planner = job->planner;
    o.afterOracle = job->afterOracle;
    QElapsedTimer t;
    t.start();
    try {
      if (job->afterOracle) {
        ink::EpisodeOutcome e =
            ink::run_episode(job->scene, job->scene.task.oracle, job->planner, token.get());
        o.plan.planner = job->planner;
        o.plan.circuits[0] = e.circuits[0];
        o.plan.circuits[1] = e.circuits[1];
        o.plan.total_reward = e.total_reward;
        o.finalScene = std::move(e.final_scene);
      } else {
        o.plan = ink::plan_scene(job->scene, job->planner, token.get());
        o.diagnosis = ink::diagnose_scene(job->scene, o.plan, job->planner, {}, token.get());
      }
      o.planned = true;
    } catch (const std::exception& e) {
      o.error = QString::fromStdString(e.what());
    }
    o.milliseconds = t.nsecsElapsed() / 1e6;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      running_.reset();
      runningJob_ = false;
      if (token->cancelled()) continue;  // a newer request replaced it: drop
    }
    QMetaObject::invokeMethod(
        this, [this, o = std::move(o)] { deliver(o); }, Qt::QueuedConnection);
  }
}

void LivePlanner::deliver(const PlanOutcome& outcome) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (outcome.request != lastRequest_) return;  // stale
  }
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
        why += QString(" at (%1, %2) mm").arg(d.cut.x * 1e3, 0, 'f', 0).arg(d.cut.y * 1e3, 0, 'f', 0);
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
