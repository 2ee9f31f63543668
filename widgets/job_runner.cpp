#include "widgets/job_runner.h"

#include <QCoreApplication>
#include <QMetaObject>
#include <QPointer>
#include <algorithm>
#include <atomic>
#include <exception>

namespace ink::widgets {

namespace detail {

/// One submitted job, shared by the runner (GUI thread) and its worker.
struct JobState {
  explicit JobState(int k) : kind(k) {}
  const int kind;
  ink::CancelToken token;
  /// Set on the GUI thread by cancel(), a newer job or the destructor: nothing more is delivered
  /// (a job dropped before it started does not run).
  std::atomic<bool> dropped{false};
};

}  // namespace detail

// ---- JobContext (worker thread) -------------------------------------------------------------

JobContext::JobContext(JobRunner* runner, std::shared_ptr<detail::JobState> state)
    : runner_(runner), state_(std::move(state)) {
  progress_ = [runner = runner_, state = state_](double fraction, const std::string& what) {
    runner->post(state, [runner, fraction, text = QString::fromStdString(what)] {
      emit runner->progress(fraction, text);
    });
  };
}

const ink::CancelToken& JobContext::token() const {
  return state_->token;
}

void JobContext::post(std::function<void()> f) const {
  runner_->post(state_, std::move(f));
}

// ---- JobRunner ------------------------------------------------------------------------------

JobRunner::JobRunner(Mode mode, QObject* parent) : QObject(parent), mode_(mode) {
  pool_.setMaxThreadCount(1);
  pool_.setExpiryTimeout(-1);
}

JobRunner::~JobRunner() {
  for (const auto& job : jobs_) {
    job->dropped = true;
    job->token.cancel();
  }
  // The worker may still post to this object until it returns; ~QObject then discards what it
  // posted.
  pool_.waitForDone();
}

void JobRunner::start(int kind, Run run) {
  if (mode_ == Mode::NewestWins) {
    for (const auto& job : jobs_)
      if (job->kind == kind) drop(*job);
  }
  auto job = std::make_shared<detail::JobState>(kind);
  jobs_.push_back(job);
  const JobContext context(this, job);
  pool_.start([this, job, context, run = std::move(run)] {
    Deliver deliver;
    QString error;
    bool threw = false;
    if (!job->dropped) {  // superseded or cancelled while queued: skipped
      try {
        deliver = run(context);
      } catch (const std::exception& e) {
        threw = true;
        error = QString::fromStdString(e.what());
      } catch (...) {
        threw = true;
      }
      if (threw && error.isEmpty()) error = "the job failed (unknown exception)";
    }
    QMetaObject::invokeMethod(
        this,
        [this, job, deliver = std::move(deliver), threw, error] {
          finish(job, deliver, threw, error);
        },
        Qt::QueuedConnection);
  });
  if (jobs_.size() == 1) emit busyChanged(true);
}

void JobRunner::drop(detail::JobState& job) {
  if (job.dropped) return;
  job.dropped = true;
  job.token.cancel();
  ++dropped_;
}

void JobRunner::cancel() {
  for (const auto& job : jobs_) drop(*job);
}

void JobRunner::cancel(int kind) {
  for (const auto& job : jobs_)
    if (job->kind == kind) drop(*job);
}

void JobRunner::stop() {
  for (const auto& job : jobs_) job->token.cancel();
}

void JobRunner::wait() {
  pool_.waitForDone();
  QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);
}

void JobRunner::post(const std::shared_ptr<detail::JobState>& job, std::function<void()> f) {
  QMetaObject::invokeMethod(
      this,
      [job, f = std::move(f)] {
        if (!job->dropped) f();
      },
      Qt::QueuedConnection);
}

void JobRunner::finish(const std::shared_ptr<detail::JobState>& job, const Deliver& deliver,
                       bool threw, const QString& error) {
  jobs_.erase(std::remove(jobs_.begin(), jobs_.end(), job), jobs_.end());
  const QPointer<JobRunner> self(this);  // a callback may destroy the runner (with its panel)
  if (jobs_.empty()) emit busyChanged(false);
  if (!self || job->dropped) return;
  if (threw)
    emit failed(error);
  else if (deliver)
    deliver();
}

}  // namespace ink::widgets
