#pragma once
// The one job runner of the desktop app (DESIGN.md "The desktop app": jobs off the GUI thread).
// Every panel that computes in the background (live planner, plan dock, heightmap view,
// simulation panel, policy tab, training dock, generate dialog) owns a JobRunner and submits its
// work to it; none of them starts threads of its own.
//
//   jobs_.submit([scene](const JobContext& job) { return plan(scene, &job.token()); },
//                [this](Plan p) { show(p); });
//
// - The work runs on the runner's worker thread (one thread per runner, kept for the runner's
//   life, so jobs of one runner run one after the other in submission order and thread-local
//   state such as torch's thread settings or a nice value stays with it). It gets a JobContext:
//   core's CancelToken and ProgressFn, and post() for other updates to the GUI thread.
// - Everything a job hands back (progress, posts, its result, its exception) is queued to the
//   GUI thread in the order it was sent, and dropped when the job was cancelled or superseded
//   or the runner is gone. An exception thrown by the work is emitted as failed() (done is not
//   called).
// - Newest wins (Mode::NewestWins): submitting a job cancels the queued and running jobs of its
//   kind and drops what they would deliver (live re-planning: the newest request wins).
// - The work must not touch the panel: it gets copies of what it needs, and closures that use
//   the panel are only run on the GUI thread (done and post()).
// - Destroying the runner cancels every job and waits for the running one to return; nothing is
//   delivered afterwards. A panel holds its runner as a member (or a QObject child), so no
//   callback runs once the panel is being destroyed.
//
// Not for device loops: hw/DeviceSession keeps its own long-lived QThread that owns a device's
// serial port and runs for as long as the device is connected; that is not a job.
//
// All members are for the GUI thread (the runner's thread); JobContext is for the worker.

#include <QObject>
#include <QString>
#include <QThreadPool>
#include <functional>
#include <memory>
#include <type_traits>
#include <vector>

#include "core/util/progress.h"

namespace ink::widgets {

class JobRunner;
namespace detail {
struct JobState;
}

/// What a job's work sees, on the worker thread, while it runs.
class JobContext {
 public:
  /// The job's token (cancel(), newest wins, stop() and the runner's destruction set it).
  const ink::CancelToken& token() const;
  bool cancelled() const { return token().cancelled(); }
  /// core's ProgressFn: each call is queued to the runner's progress() signal.
  const ink::ProgressFn& progress() const { return progress_; }
  /// Queues `f` to the GUI thread (after what the job sent before); dropped like the job's
  /// result. Only while the work runs.
  void post(std::function<void()> f) const;

 private:
  friend class JobRunner;
  JobContext(JobRunner* runner, std::shared_ptr<detail::JobState> state);
  JobRunner* runner_;
  std::shared_ptr<detail::JobState> state_;
  ink::ProgressFn progress_;
};

class JobRunner : public QObject {
  Q_OBJECT
 public:
  enum class Mode {
    Queue,      ///< jobs run one after the other; each delivers its result
    NewestWins  ///< a new job cancels the jobs of its kind; only the newest delivers
  };

  explicit JobRunner(Mode mode = Mode::Queue, QObject* parent = nullptr);
  /// Cancels every job and waits for the running one to return; nothing is delivered.
  ~JobRunner() override;

  /// Runs `work(const JobContext&) -> T` on the worker thread, then `done(T)` (or `done()` for
  /// void) on the GUI thread unless the job was dropped meanwhile. `kind` (default 0) groups the
  /// jobs newest-wins and cancel(kind) act on: the Policy tab's load, observe, infer and pick.
  template <class Work, class Done>
  void submit(Work work, Done done) {
    submit(0, std::move(work), std::move(done));
  }
  template <class Work, class Done>
  void submit(int kind, Work work, Done done);

  /// Cancels the queued and running jobs (of one kind) and drops what they would deliver.
  void cancel();
  void cancel(int kind);
  /// Asks the jobs to stop at their next check of the token and still delivers what they return
  /// (training stopped at an iteration reports where it stopped).
  void stop();
  /// Blocks until the jobs submitted so far have returned, then delivers their results now.
  void wait();
  /// True from submit until the last job's work has returned (false in its done callback).
  bool busy() const { return !jobs_.empty(); }
  /// Jobs dropped so far by cancel() or by a newer job (for the log and the benchmark).
  quint64 dropped() const { return dropped_; }

 signals:
  /// A job's ProgressFn was called (fraction in [0, 1], what it is doing).
  void progress(double fraction, const QString& what);
  /// A job threw; its done is not called.
  void failed(const QString& message);
  /// busy() changed: true at a submit when idle, false when the last job has returned (just
  /// before its result is delivered).
  void busyChanged(bool busy);

 private:
  friend class JobContext;
  using Deliver = std::function<void()>;
  using Run = std::function<Deliver(const JobContext&)>;
  void start(int kind, Run run);
  void drop(detail::JobState& job);
  void finish(const std::shared_ptr<detail::JobState>& job, const Deliver& deliver, bool threw,
              const QString& error);
  void post(const std::shared_ptr<detail::JobState>& job, std::function<void()> f);

  Mode mode_;
  QThreadPool pool_;                                     ///< one thread, never expires
  std::vector<std::shared_ptr<detail::JobState>> jobs_;  ///< submitted, not finished
  quint64 dropped_ = 0;
};

template <class Work, class Done>
void JobRunner::submit(int kind, Work work, Done done) {
  using T = std::invoke_result_t<Work&, const JobContext&>;
  if constexpr (std::is_void_v<T>) {
    static_assert(std::is_invocable_v<Done&>, "done must take no argument for a void job");
    start(kind, [work = std::move(work), done = std::move(done)](const JobContext& job) mutable {
      work(job);
      return Deliver([done]() mutable { done(); });
    });
  } else {
    static_assert(std::is_invocable_v<Done&, T>, "done must take the work's result");
    start(kind, [work = std::move(work), done = std::move(done)](const JobContext& job) mutable {
      auto result = std::make_shared<T>(work(job));
      return Deliver([done, result]() mutable { done(std::move(*result)); });
    });
  }
}

}  // namespace ink::widgets
