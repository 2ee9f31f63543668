// The one job runner of the panels (widgets/job_runner.h): results, progress and posts arrive
// on the GUI thread in order; cancel drops the result; newest wins drops older results and
// skips superseded jobs that have not started; stop still delivers; an exception is reported
// as failed(); destroying the runner (or its panel) while a job runs delivers nothing and does
// not crash. Workers wait on flags the test sets (no sleeps decide an outcome).
#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QThread>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "tests/widgets/widget_test_util.h"
#include "widgets/job_runner.h"

namespace ink::widgets {
namespace {

/// On the worker: polls `done` until it holds (true) or a minute passed (false).
bool spin_until(const std::function<bool()>& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

/// Runs the posted events of the GUI thread a few times (what a stray delivery would need).
void drain_events() {
  for (int i = 0; i < 5; ++i) {
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
  }
}

TEST(JobRunner, TheResultArrivesOnTheGuiThread) {
  JobRunner runner;
  QSignalSpy busy(&runner, &JobRunner::busyChanged);
  std::atomic<QThread*> worker{nullptr};
  QThread* doneThread = nullptr;
  int result = 0;
  runner.submit(
      [&worker](const JobContext&) {
        worker = QThread::currentThread();
        return 42;
      },
      [&](int r) {
        doneThread = QThread::currentThread();
        result = r;
      });
  EXPECT_TRUE(runner.busy());
  ASSERT_EQ(busy.count(), 1);
  EXPECT_TRUE(busy.at(0).at(0).toBool());
  ASSERT_TRUE(test::wait_until([&] { return result != 0; }));
  EXPECT_EQ(result, 42);
  EXPECT_EQ(doneThread, qApp->thread());
  EXPECT_NE(worker.load(), qApp->thread());
  EXPECT_FALSE(runner.busy());
  ASSERT_EQ(busy.count(), 2);
  EXPECT_FALSE(busy.at(1).at(0).toBool());
}

TEST(JobRunner, JobsOfARunnerRunOneAfterTheOtherOnOneThread) {
  JobRunner runner;
  std::vector<int> order;
  std::vector<QThread*> threads;
  for (int k = 0; k < 5; ++k)
    runner.submit([k](const JobContext&) { return std::make_pair(k, QThread::currentThread()); },
                  [&](std::pair<int, QThread*> r) {
                    order.push_back(r.first);
                    threads.push_back(r.second);
                  });
  ASSERT_TRUE(test::wait_until([&] { return !runner.busy(); }));
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
  for (QThread* t : threads) EXPECT_EQ(t, threads.front());
}

TEST(JobRunner, ProgressAndPostsArriveInOrderBeforeTheResult) {
  JobRunner runner;
  std::vector<QString> seen;
  std::vector<double> fractions;
  QObject::connect(&runner, &JobRunner::progress, [&](double f, const QString& what) {
    fractions.push_back(f);
    seen.push_back("progress " + what);
    EXPECT_EQ(QThread::currentThread(), qApp->thread());
  });
  runner.submit(
      [](const JobContext& job) {
        job.progress()(0.25, "a quarter");
        job.post([] {});
        job.progress()(1.0, "all");
        return QString("result");
      },
      [&](const QString& r) { seen.push_back(r); });
  runner.submit(
      [](const JobContext& job) {
        job.post([] {});  // a void job: done() takes nothing
      },
      [&] { seen.push_back("void done"); });
  ASSERT_TRUE(test::wait_until([&] { return !runner.busy(); }));
  EXPECT_EQ(seen,
            (std::vector<QString>{"progress a quarter", "progress all", "result", "void done"}));
  EXPECT_EQ(fractions, (std::vector<double>{0.25, 1.0}));

  // post() runs its closure on the GUI thread, between the job's progress reports.
  std::vector<QString> posted;
  runner.submit(
      [&posted](const JobContext& job) {
        job.post([&posted] {
          EXPECT_EQ(QThread::currentThread(), qApp->thread());
          posted.push_back("post 1");
        });
        job.progress()(0.5, "half");
        job.post([&posted] { posted.push_back("post 2"); });
        return 0;
      },
      [&](int) { posted.push_back("done"); });
  QObject::connect(&runner, &JobRunner::progress, [&](double, const QString& what) {
    if (what == "half") posted.push_back("progress");
  });
  ASSERT_TRUE(test::wait_until([&] { return !runner.busy(); }));
  EXPECT_EQ(posted, (std::vector<QString>{"post 1", "progress", "post 2", "done"}));
}

TEST(JobRunner, CancelStopsTheJobAndNothingArrives) {
  JobRunner runner;
  QSignalSpy progress(&runner, &JobRunner::progress);
  QSignalSpy failed(&runner, &JobRunner::failed);
  std::atomic<bool> started{false}, sawCancel{false};
  bool done = false, posted = false;
  runner.submit(
      [&](const JobContext& job) {
        started = true;
        sawCancel = spin_until([&] { return job.cancelled(); });
        job.progress()(1, "after the cancel");
        job.post([&posted] { posted = true; });
        return 1;
      },
      [&](int) { done = true; });
  ASSERT_TRUE(test::wait_until([&] { return started.load(); }));
  runner.cancel();
  EXPECT_TRUE(runner.busy());  // until the work has returned
  ASSERT_TRUE(test::wait_until([&] { return !runner.busy(); }));
  drain_events();
  EXPECT_TRUE(sawCancel);
  EXPECT_FALSE(done);
  EXPECT_FALSE(posted);
  EXPECT_EQ(progress.count(), 0);
  EXPECT_EQ(failed.count(), 0);
  EXPECT_EQ(runner.dropped(), 1u);

  // The runner goes on with the next job.
  int next = 0;
  runner.submit([](const JobContext&) { return 7; }, [&](int r) { next = r; });
  ASSERT_TRUE(test::wait_until([&] { return next == 7; }));
}

TEST(JobRunner, StopAsksTheJobToStopAndStillDeliversItsResult) {
  JobRunner runner;
  std::atomic<bool> started{false};
  QString result;
  runner.submit(
      [&](const JobContext& job) {
        started = true;
        return spin_until([&] { return job.cancelled(); }) ? QString("stopped at 3")
                                                           : QString("not stopped");
      },
      [&](const QString& r) { result = r; });
  ASSERT_TRUE(test::wait_until([&] { return started.load(); }));
  runner.stop();
  ASSERT_TRUE(test::wait_until([&] { return !result.isEmpty(); }));
  EXPECT_EQ(result, "stopped at 3");
  EXPECT_EQ(runner.dropped(), 0u);
}

TEST(JobRunner, WaitBlocksUntilTheJobReturnedAndDeliversItsResult) {
  JobRunner runner;
  std::atomic<bool> started{false};
  int result = 0;
  runner.submit(
      [&](const JobContext& job) {
        started = true;
        return spin_until([&] { return job.cancelled(); }) ? 5 : -1;
      },
      [&](int r) { result = r; });
  ASSERT_TRUE(test::wait_until([&] { return started.load(); }));
  runner.stop();
  runner.wait();  // no event loop ran in between
  EXPECT_EQ(result, 5);
  EXPECT_FALSE(runner.busy());
}

TEST(JobRunner, NewestWinsDropsTheOlderResultsAndSkipsSupersededJobs) {
  JobRunner runner(JobRunner::Mode::NewestWins);
  std::atomic<bool> firstStarted{false}, firstCancelled{false}, secondRan{false};
  std::vector<int> delivered;
  runner.submit(
      [&](const JobContext& job) {
        firstStarted = true;
        firstCancelled = spin_until([&] { return job.cancelled(); });
        return 1;
      },
      [&](int r) { delivered.push_back(r); });
  ASSERT_TRUE(test::wait_until([&] { return firstStarted.load(); }));
  // The second is queued behind the running first, then superseded by the third before it ran.
  runner.submit(
      [&](const JobContext&) {
        secondRan = true;
        return 2;
      },
      [&](int r) { delivered.push_back(r); });
  runner.submit([](const JobContext&) { return 3; }, [&](int r) { delivered.push_back(r); });
  ASSERT_TRUE(test::wait_until([&] { return !runner.busy(); }));
  drain_events();
  EXPECT_TRUE(firstCancelled);
  EXPECT_FALSE(secondRan);
  EXPECT_EQ(delivered, std::vector<int>{3});
  EXPECT_EQ(runner.dropped(), 2u);
}

TEST(JobRunner, NewestWinsPerKindAndCancelOfOneKind) {
  JobRunner runner(JobRunner::Mode::NewestWins);
  std::atomic<bool> gate{false};
  std::vector<QString> delivered;
  auto job = [&gate](QString name) {
    return [&gate, name](const JobContext&) {
      spin_until([&] { return gate.load(); });
      return name;
    };
  };
  auto done = [&](const QString& r) { delivered.push_back(r); };
  runner.submit(1, job("load"), done);
  runner.submit(2, job("infer old"), done);
  runner.submit(2, job("infer new"), done);  // supersedes "infer old" only
  runner.submit(3, job("pick"), done);
  runner.cancel(3);  // drops "pick" only
  gate = true;
  ASSERT_TRUE(test::wait_until([&] { return !runner.busy(); }));
  drain_events();
  EXPECT_EQ(delivered, (std::vector<QString>{"load", "infer new"}));
  EXPECT_EQ(runner.dropped(), 2u);
}

TEST(JobRunner, AnExceptionIsReportedAsFailedAndDoneIsNotCalled) {
  JobRunner runner;
  QSignalSpy failed(&runner, &JobRunner::failed);
  bool done = false;
  runner.submit(
      [](const JobContext&) -> int { throw std::runtime_error("scene.json: objects[0]: bad"); },
      [&](int) { done = true; });
  runner.submit([](const JobContext&) -> int { throw 3; }, [&](int) { done = true; });
  ASSERT_TRUE(test::wait_until([&] { return failed.count() == 2; }));
  EXPECT_EQ(failed.at(0).at(0).toString(), "scene.json: objects[0]: bad");
  EXPECT_TRUE(failed.at(1).at(0).toString().contains("unknown exception"));
  EXPECT_FALSE(done);
  ASSERT_TRUE(test::wait_until([&] { return !runner.busy(); }));

  // A dropped job's exception is dropped with it.
  JobRunner newest(JobRunner::Mode::NewestWins);
  QSignalSpy newestFailed(&newest, &JobRunner::failed);
  std::atomic<bool> started{false};
  newest.submit(
      [&](const JobContext& job) -> int {
        started = true;
        spin_until([&] { return job.cancelled(); });
        throw std::runtime_error("stale");
      },
      [](int) {});
  ASSERT_TRUE(test::wait_until([&] { return started.load(); }));
  int r = 0;
  newest.submit([](const JobContext&) { return 9; }, [&](int v) { r = v; });
  ASSERT_TRUE(test::wait_until([&] { return !newest.busy(); }));
  EXPECT_EQ(r, 9);
  EXPECT_EQ(newestFailed.count(), 0);
}

/// A panel that owns its runner (as a child) and whose callbacks use its members.
class Panel : public QObject {
 public:
  explicit Panel(std::atomic<int>* delivered) : delivered_(delivered) {}
  JobRunner* runner = new JobRunner(JobRunner::Mode::NewestWins, this);
  std::vector<int> results;  ///< destroyed before the runner (a member, the runner a child)
  std::atomic<int>* delivered_;
};

TEST(JobRunner, DestroyingTheRunnerWhileAJobRunsDeliversNothing) {
  std::atomic<int> delivered{0};
  for (int round = 0; round < 40; ++round) {
    std::atomic<bool> started{false}, returned{false};
    auto* runner = new JobRunner(round % 2 ? JobRunner::Mode::NewestWins : JobRunner::Mode::Queue);
    QObject::connect(runner, &JobRunner::progress, [&delivered] { ++delivered; });
    QObject::connect(runner, &JobRunner::failed, [&delivered] { ++delivered; });
    runner->submit(
        [&](const JobContext& job) {
          started = true;
          while (!job.cancelled()) {  // reports until the runner's destructor cancels it
            job.progress()(0.5, "running");
            job.post([&delivered] { ++delivered; });
            std::this_thread::sleep_for(std::chrono::microseconds(200));
          }
          returned = true;
          return round;
        },
        [&](int) { ++delivered; });
    // A second job (of another kind), queued behind the first: it must not run once the runner
    // is gone.
    runner->submit(
        1, [](const JobContext&) -> int { throw std::runtime_error("must not run"); },
        [&](int) { ++delivered; });
    ASSERT_TRUE(test::wait_until([&] { return started.load(); }));
    if (round % 4 == 0) QCoreApplication::processEvents();  // some progress delivered already
    const int before = delivered;
    delete runner;  // cancels and waits
    EXPECT_TRUE(returned);
    drain_events();
    EXPECT_EQ(delivered, before) << "round " << round;
  }

  // The finished job's result is queued but not delivered yet when the runner goes.
  for (int round = 0; round < 40; ++round) {
    std::atomic<bool> returned{false};
    auto* runner = new JobRunner;
    bool done = false;
    runner->submit(
        [&returned](const JobContext&) {
          returned = true;
          return 1;
        },
        [&done](int) { done = true; });
    spin_until([&] { return returned.load(); });  // on this thread, without an event loop
    delete runner;
    drain_events();
    EXPECT_FALSE(done) << "round " << round;
  }

  // A panel destroyed while its job runs: its runner (a child) goes with it.
  for (int round = 0; round < 40; ++round) {
    std::atomic<bool> started{false};
    auto* panel = new Panel(&delivered);
    const int before = delivered;
    panel->runner->submit(
        [&started](const JobContext& job) {
          started = true;
          spin_until([&] { return job.cancelled(); });
          return 1;
        },
        [panel](int r) {
          panel->results.push_back(r);
          ++*panel->delivered_;
        });
    if (round % 2) {
      ASSERT_TRUE(test::wait_until([&] { return started.load(); }));
    }
    delete panel;
    drain_events();
    EXPECT_EQ(delivered, before) << "round " << round;
  }
}

TEST(JobRunner, ACallbackMayDestroyTheRunner) {
  auto* runner = new JobRunner;
  bool destroyed = false;
  QObject::connect(runner, &QObject::destroyed, [&] { destroyed = true; });
  runner->submit([](const JobContext&) { return 1; }, [&runner](int) { delete runner; });
  ASSERT_TRUE(test::wait_until([&] { return destroyed; }));
  drain_events();
}

}  // namespace
}  // namespace ink::widgets
