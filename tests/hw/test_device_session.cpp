// DeviceSession (the app's device I/O, hw/device_session.h) against the emulator on
// pseudo-terminals: open, stream with per-line progress that never goes back, the devices'
// own state after an E-STOP and an Abort, refusals, consoles, closing.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QThread>

#include "core/program/gcode_writer.h"
#include "core/program/plan_builder.h"
#include "hw/device_session.h"
#include "tests/hw/hw_test_util.h"

namespace {

using namespace ink::hw;
using inktest::engine;
using inktest::fast_options;

/// Runs the event loop until `done` holds or `seconds` pass; true once it holds.
template <class Pred>
bool wait_for(Pred done, double seconds = 10) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > seconds * 1000) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    QThread::msleep(1);
  }
  return true;
}

/// The emulated arm and pump and a session with both open.
struct SessionRig {
  PtyEmulator arm, pump;
  DeviceSession session;
  std::vector<std::pair<long, long>> progress;  // (acked, done) as signalled
  std::vector<StreamReport> reports;
  explicit SessionRig(double time_scale)
      : arm(engine(EmulatorProfile::Arm, time_scale)),
        pump(engine(EmulatorProfile::Pump, time_scale)) {
    session.setLogDir(QString::fromStdString(::testing::TempDir()));
    session.setStreamerOptions(fast_options());
    QObject::connect(&session, &DeviceSession::progress,
                     [this](long acked, long done, long) { progress.emplace_back(acked, done); });
    QObject::connect(&session, &DeviceSession::streamFinished,
                     [this](const StreamReport& r) { reports.push_back(r); });
  }
  bool open() {
    session.open(ink::Device::Arm, QString::fromStdString(arm.slave_path()), 115200);
    session.open(ink::Device::Pump, QString::fromStdString(pump.slave_path()), 115200);
    return wait_for([&] { return session.rigOpen(); });
  }
  /// Streams and waits for the report.
  StreamReport stream(const ink::MachineProgram& p, long from = 0) {
    const std::size_t before = reports.size();
    session.stream(p, p.plan_hash, from);
    EXPECT_TRUE(wait_for([&] { return reports.size() > before; }, 60));
    return reports.size() > before ? reports.back() : StreamReport{};
  }
};

ink::MachineProgram program() {
  // A 30-point stroke, twice: travel, pump on at the start, trace, pump off.
  std::vector<ink::Vec3> pts;
  for (int i = 0; i < 30; ++i) pts.push_back({0.25 + 0.004 * i, 0.30, 0.002});
  return ink::make_program(inktest::two_strokes(pts));
}

TEST(DeviceSession, OpensWithTheDevicesBannerAndState) {
  SessionRig rig(0);
  ASSERT_TRUE(rig.open());
  EXPECT_TRUE(rig.session.banner(ink::Device::Arm).startsWith("InkArm"));
  EXPECT_EQ(rig.session.status(ink::Device::Arm).state, "Idle");
  EXPECT_EQ(rig.session.status(ink::Device::Pump).state, "Idle");
  EXPECT_FALSE(rig.session.inMotion());
  EXPECT_FALSE(rig.session.logPath().isEmpty());
  // The rig cannot change while devices are open.
  EXPECT_FALSE(rig.session.setRig(ink::RigProfile::Grbl));
  rig.session.closeAll("test");
  EXPECT_FALSE(rig.session.anyOpen());
  EXPECT_TRUE(rig.session.status(ink::Device::Arm).state.isEmpty());
  EXPECT_TRUE(rig.session.setRig(ink::RigProfile::Grbl));
}

TEST(DeviceSession, StreamsEveryLineWithProgressThatNeverGoesBack) {
  SessionRig rig(0);
  ASSERT_TRUE(rig.open());
  const ink::MachineProgram p = program();
  const StreamReport r = rig.stream(p);
  EXPECT_EQ(r.status, StreamStatus::Done) << r.message;
  EXPECT_EQ(r.last_acked, long(p.lines.size()) - 1);
  ASSERT_FALSE(rig.progress.empty());
  for (std::size_t i = 1; i < rig.progress.size(); ++i) {
    EXPECT_GE(rig.progress[i].first, rig.progress[i - 1].first) << i;
    EXPECT_GE(rig.progress[i].second, rig.progress[i - 1].second) << i;
    EXPECT_LE(rig.progress[i].second, rig.progress[i].first) << "done <= acknowledged";
  }
  EXPECT_EQ(rig.progress.back(), std::make_pair(long(p.lines.size()), long(p.lines.size())));
  EXPECT_EQ(rig.arm.stats().lines.size() + rig.pump.stats().lines.size(), p.lines.size());
}

TEST(DeviceSession, ReportsThePlansTimeWhereTheProgramIsKnownExecuted) {
  SessionRig rig(0);
  ASSERT_TRUE(rig.open());
  std::vector<std::pair<long, double>> executed;
  QObject::connect(&rig.session, &DeviceSession::executed,
                   [&](long lines, double t) { executed.emplace_back(lines, t); });
  const ink::MachineProgram p = program();
  const std::vector<ink::MotionKey> motion = ink::plan_motion(p);
  ASSERT_GT(motion.size(), 2u);
  ASSERT_EQ(rig.stream(p).status, StreamStatus::Done);
  // From the start (0 lines, 0 s) forward only, to every line at the motion's last moment.
  ASSERT_GE(executed.size(), 2u);
  EXPECT_EQ(executed.front(), std::make_pair(0L, 0.0));
  for (std::size_t i = 1; i < executed.size(); ++i) {
    EXPECT_GT(executed[i].first, executed[i - 1].first) << i;
    EXPECT_GE(executed[i].second, executed[i - 1].second) << i;
  }
  EXPECT_EQ(executed.back().first, long(p.lines.size()));
  EXPECT_DOUBLE_EQ(executed.back().second, motion.back().t);
  // Each moment is the last key of the lines executed (a mid-program value is checked exactly).
  for (const auto& [lines, t] : executed) {
    if (lines == 0 || lines == long(p.lines.size())) continue;
    double want = 0;
    for (const ink::MotionKey& k : motion)
      if (k.line < lines) want = k.t;
    EXPECT_DOUBLE_EQ(t, want) << lines;
  }
  // The program sent again from line 0 starts again at 0 lines, 0 s.
  executed.clear();
  const StreamReport again = rig.stream(p);
  ASSERT_EQ(again.status, StreamStatus::Done) << again.message;
  ASSERT_FALSE(executed.empty());
  EXPECT_EQ(executed.front(), std::make_pair(0L, 0.0));
}

TEST(DeviceSession, AfterAnEStopAndAnAbortTheStateIsTheDevicesOwnReport) {
  SessionRig rig(0.2);  // timed motion: the arm is running when the stop comes
  ASSERT_TRUE(rig.open());
  const ink::MachineProgram p = program();
  for (bool estop : {true, false}) {
    const std::size_t before = rig.reports.size();
    rig.session.stream(p, p.plan_hash, 0);
    ASSERT_TRUE(wait_for([&] { return rig.session.status(ink::Device::Arm).state == "Run"; }));
    EXPECT_TRUE(rig.session.inMotion());
    if (estop)
      rig.session.estop();
    else
      rig.session.cancel();
    ASSERT_TRUE(wait_for([&] { return rig.reports.size() > before; }));
    EXPECT_EQ(rig.reports.back().status, estop ? StreamStatus::EStopped : StreamStatus::Cancelled);
    // GRBL alarms after a reset during motion; the session has asked and says so.
    EXPECT_EQ(rig.arm.stats().state, "Alarm");
    EXPECT_EQ(rig.session.status(ink::Device::Arm).state, "Alarm");
    EXPECT_EQ(rig.session.status(ink::Device::Pump).state,
              QString::fromStdString(rig.pump.stats().state));
    EXPECT_EQ(rig.pump.stats().pump_rate, 0);
    EXPECT_FALSE(rig.session.inMotion());
    // A resume unlocks and finishes; the state follows.
    const StreamReport r = rig.stream(p, rig.reports.back().resume_from());
    EXPECT_EQ(r.status, StreamStatus::Done) << r.message;
    ASSERT_TRUE(wait_for([&] { return rig.session.status(ink::Device::Arm).state == "Idle"; }));
  }
}

TEST(DeviceSession, RefusesAProgramOfAnotherPlanAndSendsNothing) {
  SessionRig rig(0);
  ASSERT_TRUE(rig.open());
  const ink::MachineProgram p = program();
  const std::size_t before = rig.reports.size();
  rig.session.stream(p, std::string(64, '0'), 0);
  ASSERT_TRUE(wait_for([&] { return rig.reports.size() > before; }));
  EXPECT_EQ(rig.reports.back().status, StreamStatus::Refused);
  EXPECT_EQ(rig.reports.back().fault, FaultKind::HashMismatch);
  EXPECT_TRUE(rig.arm.stats().lines.empty());
  EXPECT_TRUE(rig.pump.stats().lines.empty());
}

TEST(DeviceSession, TheConsoleGetsTheDevicesReplies) {
  SessionRig rig(0);
  ASSERT_TRUE(rig.open());
  QStringList seen;
  QObject::connect(&rig.session, &DeviceSession::consoleText, [&](ink::Device d, const QString& t) {
    if (d == ink::Device::Arm) seen << t;
  });
  rig.session.console(ink::Device::Arm, "$I");
  ASSERT_TRUE(wait_for([&] { return seen.contains("ok"); }));
  EXPECT_EQ(rig.arm.stats().lines.back(), "$I");
}

TEST(DeviceSession, AFailedOpenSaysWhy) {
  DeviceSession s;
  std::vector<QString> why;
  QObject::connect(&s, &DeviceSession::opened, [&](ink::Device, bool ok, const QString& m) {
    if (!ok) why.push_back(m);
  });
  s.open(ink::Device::Arm, "/nonexistent/tty", 115200);
  ASSERT_TRUE(wait_for([&] { return !why.empty(); }));
  EXPECT_TRUE(why[0].startsWith("/nonexistent/tty: ")) << why[0].toStdString();
  EXPECT_FALSE(s.isOpen(ink::Device::Arm));
  EXPECT_FALSE(s.isOpening(ink::Device::Arm));
}

}  // namespace
