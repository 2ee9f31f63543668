// Streaming through the emulator over real pseudo-terminals, opened with QSerialPort by path.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <algorithm>
#include <cmath>
#include <thread>

#include "core/program/gcode_writer.h"
#include "core/program/plan_io.h"
#include "core/program/plan_validation.h"
#include "hw/program_streamer.h"
#include "hw/pty_emulator.h"
#include "tests/hw/hw_test_util.h"

namespace {

using namespace ink::hw;
using inktest::open_port;

ink::MachineProgram synthetic_program(int n) {
  ink::MachineProgram p;
  p.rig = ink::RigProfile::Grbl;
  p.plan_hash = "synthetic";
  p.lines.push_back({ink::Device::Arm, "G21 G90", -1});
  for (int i = 1; i < n; ++i) {
    char b[64];
    std::snprintf(b, sizeof b, "G1 X%.3f Y%.3f F6000", 100 + 50 * std::sin(i * 0.01),
                  100 + 0.01 * i);
    p.lines.push_back({ink::Device::Arm, b, 0});
  }
  return p;
}

using inktest::engine;
using inktest::fast_options;

/// An emulated device on a pseudo-terminal, a port open on it and a streamer on that port.
struct Rig {
  PtyEmulator emu;
  std::unique_ptr<QSerialPort> port;
  std::unique_ptr<ProgramStreamer> streamer;
  Rig(EmulatorProfile profile, double time_scale, const StreamerOptions& o = fast_options())
      : emu(engine(profile, time_scale)), port(open_port(emu.slave_path())) {
    if (port) streamer = std::make_unique<ProgramStreamer>(port.get(), nullptr, o, nullptr);
  }
  /// Opens the port and runs the streamer's handshake; false with `err` set otherwise.
  bool connect(std::string* err) {
    if (!streamer) {
      *err = "cannot open " + emu.slave_path();
      return false;
    }
    return streamer->connect(err);
  }
};

void stream_synthetic(StreamMode mode, int n, const std::string& log_name) {
  PtyEmulator emu(engine(EmulatorProfile::Grbl, 0));
  auto port = open_port(emu.slave_path());
  ASSERT_TRUE(port) << emu.slave_path();
  const std::string log_path = inktest::temp_path(log_name);
  const ink::MachineProgram prog = synthetic_program(n);
  StreamReport rep;
  {
    SessionLog log(log_path);
    StreamerOptions o = fast_options();
    o.arm.mode = mode;
    o.arm.banner_prefix = "Grbl 1.1";
    ProgramStreamer s(port.get(), nullptr, o, &log);
    std::string err;
    ASSERT_TRUE(s.connect(&err)) << err;
    rep = s.run(prog, prog.plan_hash);
  }
  EXPECT_EQ(rep.status, StreamStatus::Done) << rep.message;
  EXPECT_EQ(rep.last_acked, n - 1);
  EXPECT_EQ(rep.lines_sent, n);
  const EmulatorStats st = emu.stats();
  EXPECT_EQ(st.overflows, 0) << "the host overran GRBL's 127-byte receive buffer";
  ASSERT_EQ(st.lines.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) ASSERT_EQ(st.lines[i], prog.lines[i].text) << "line " << i;
  // The log holds every line sent, in order, and one ok per line.
  std::vector<std::string> sent;
  long oks = 0;
  std::string last_stamp;
  for (const auto& r : inktest::read_log(log_path)) {
    EXPECT_GE(r.stamp, last_stamp);
    last_stamp = r.stamp;
    if (r.device == "arm" && r.dir == '>' && r.bytes.size() > 1) sent.push_back(r.bytes);
    if (r.device == "arm" && r.dir == '<' && r.bytes == "ok\r\n") ++oks;
  }
  ASSERT_EQ(sent.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) ASSERT_EQ(sent[i], prog.lines[i].text + "\n");
  EXPECT_EQ(oks, n);
}

TEST(Streaming, TenThousandLinesCharacterCounting) {
  stream_synthetic(StreamMode::CharacterCounting, 10000, "stream10k.log");
}

TEST(Streaming, SendResponse) {
  stream_synthetic(StreamMode::SendResponse, 1000, "stream_sr.log");
}

TEST(Streaming, CharacterCountingKeepsTheBufferBusyWithoutOverflow) {
  // With motion taking time, the planner fills and the host must wait on the budget.
  Rig rig(EmulatorProfile::Grbl, 0.1);
  std::string err;
  ASSERT_TRUE(rig.connect(&err)) << err;
  PtyEmulator& emu = rig.emu;
  ProgramStreamer& s = *rig.streamer;
  const ink::MachineProgram prog = synthetic_program(400);
  const StreamReport rep = s.run(prog, prog.plan_hash);
  EXPECT_EQ(rep.status, StreamStatus::Done) << rep.message;
  EXPECT_EQ(emu.stats().overflows, 0);
  EXPECT_EQ(emu.stats().state, "Idle");  // completion confirmed by status, not by the last ok
}

using inktest::two_strokes;

/// Its program for one stock GRBL controller.
ink::MachineProgram grbl_program(const ink::DrawingPlan& plan) {
  ink::ProgramOptions po;
  po.rig = ink::RigProfile::Grbl;
  return ink::make_program(plan, po);
}

TEST(Streaming, SingleGrblControllerDrivesThePumpOnTheSpindle) {
  const ink::DrawingPlan plan = two_strokes({{0.1, 0.3, 0}, {0.3, 0.3, 0}, {0.5, 0.35, 0}});
  const ink::MachineProgram prog = grbl_program(plan);
  StreamerOptions o = fast_options();
  o.arm.banner_prefix = "Grbl 1.1";
  Rig rig(EmulatorProfile::Grbl, 0.002, o);
  std::string err;
  ASSERT_TRUE(rig.connect(&err)) << err;
  PtyEmulator& emu = rig.emu;
  ProgramStreamer& s = *rig.streamer;
  const StreamReport rep = s.run(prog, ink::plan_hash(plan));
  ASSERT_EQ(rep.status, StreamStatus::Done) << rep.message;
  std::vector<std::string> want;
  for (const auto& l : prog.lines) want.push_back(l.text);
  const EmulatorStats st2 = emu.stats();
  EXPECT_EQ(st2.lines, want);
  EXPECT_EQ(std::count(want.begin(), want.end(), "M3 S250"), 2);
  EXPECT_EQ(st2.pump_rate, 0);
  EXPECT_EQ(st2.state, "Idle");
}

// GRBL answers ok when a motion line is queued, not when it has run: a stop while the queue is
// still drawing a stroke must not resume after the stroke (the real GRBL 1.1h skipped it and
// said done) nor inside it with the ink on, but from the stroke's start.
TEST(Streaming, AStopWhileTheQueueDrawsResumesFromTheStrokesStart) {
  const ink::DrawingPlan plan = two_strokes({{0.1, 0.3, 0}, {0.14, 0.3, 0}, {0.18, 0.31, 0},
                                             {0.22, 0.3, 0}, {0.26, 0.31, 0}, {0.30, 0.3, 0}});
  const ink::MachineProgram prog = grbl_program(plan);
  long first_on = -1, first_off = -1;  // the first stroke's M3 and M5
  for (std::size_t i = 0; i < prog.lines.size(); ++i) {
    if (first_on < 0 && prog.lines[i].text.rfind("M3 ", 0) == 0) first_on = long(i);
    if (first_on >= 0 && first_off < 0 && prog.lines[i].text == "M5") first_off = long(i);
  }
  ASSERT_GT(first_on, 0);
  ASSERT_GT(first_off, first_on + 4);
  long step_start = first_on;
  while (step_start > 0 &&
         prog.lines[std::size_t(step_start - 1)].step == prog.lines[std::size_t(first_on)].step)
    --step_start;
  StreamerOptions o = fast_options();
  o.arm.banner_prefix = "Grbl 1.1";
  Rig rig(EmulatorProfile::Grbl, 0.1, o);  // 0.2 m at 20 mm/s: about a second of real motion
  std::string err;
  ASSERT_TRUE(rig.connect(&err)) << err;
  ink::CancelToken cancel;
  std::thread stop([&] {
    // Every trace line of the first stroke queued (the emulator has parsed them all; its M5
    // waits for the queue to empty): the operator stops while the arm is still drawing.
    inktest::eventually([&] { return long(rig.emu.stats().lines.size()) >= first_off; }, 10.0);
    cancel.cancel();
  });
  const StreamReport rep = rig.streamer->run(prog, ink::plan_hash(plan), 0, &cancel);
  stop.join();
  ASSERT_EQ(rep.status, StreamStatus::Cancelled) << rep.message;
  EXPECT_GE(rep.last_acked, first_off - 1);  // the whole trace was acknowledged (queued)...
  EXPECT_GE(rep.last_done, first_on);         // ...only up to the M3 is known to have run
  EXPECT_LT(rep.last_done, first_off);
  EXPECT_EQ(rep.resume_from(), step_start);
}

// Circuit names that broke a stock GRBL 1.1h: "A(1)" (error:1), "B)x" (error:2), "Ñ" (C3 91:
// feed override +10 %) and "Ä" (C3 84: safety door, then an endless wait).
TEST(Streaming, NamesFromThePlanReachTheControllerOnlyThroughTheWhitelist) {
  ink::DrawingPlan plan;
  plan.scene = ink::make_empty_scene(false);
  for (const char* name : {"A(1)", "B)x", "\xC3\x91", "\xC3\x84", "a;b?!~"}) {
    ink::PlanStep st;
    st.kind = ink::PlanStep::Kind::Stroke;
    st.stroke.circuit = name;
    st.stroke.speed = 0.05;
    st.stroke.flow = 0.5;
    st.stroke.points = {{0.1, 0.3, 0}, {0.2, 0.3, 0}};
    plan.steps.push_back(st);
  }
  ink::ProgramOptions po;
  po.rig = ink::RigProfile::Grbl;
  const auto issues = ink::validate_plan(plan, {}, po);
  EXPECT_TRUE(issues.empty()) << ink::format_issues(issues);
  const ink::MachineProgram prog = ink::make_program(plan, po);
  StreamerOptions o = fast_options();
  o.arm.banner_prefix = "Grbl 1.1";
  Rig rig(EmulatorProfile::Grbl, 0.001, o);
  std::string err;
  ASSERT_TRUE(rig.connect(&err)) << err;
  const StreamReport rep = rig.streamer->run(prog, ink::plan_hash(plan));
  ASSERT_EQ(rep.status, StreamStatus::Done) << rep.message;
  const EmulatorStats st = rig.emu.stats();
  EXPECT_EQ(st.lines.size(), prog.lines.size());
  EXPECT_EQ(st.extended_realtime, "");
  EXPECT_EQ(st.feed_override, 100);
  EXPECT_EQ(st.state, "Idle");
}

TEST(Streaming, RefusesAProgramWithALineOutsideTheWhitelist) {
  for (const std::string bad : {"(stroke \xC3\x84)", "(a(b))", "G1 X1 ; note", "G1 X1?"}) {
    Rig rig(EmulatorProfile::Grbl, 0);
    std::string err;
    ASSERT_TRUE(rig.connect(&err)) << err;
    ink::MachineProgram prog = synthetic_program(10);
    prog.lines[5].text = bad;
    const StreamReport rep = rig.streamer->run(prog, prog.plan_hash);
    EXPECT_EQ(rep.status, StreamStatus::Refused) << bad;
    EXPECT_EQ(rep.fault, FaultKind::UnsafeLine) << bad;
    EXPECT_NE(rep.message.find("program line 5"), std::string::npos) << rep.message;
    EXPECT_TRUE(rig.emu.stats().lines.empty()) << bad;  // nothing was sent, not even line 0
  }
}

// After a fault GRBL stays in alarm; a fresh session must see that at the handshake and clear
// it with $X only once the operator confirmed (or asked for it up front).
TEST(Streaming, AFreshSessionFindsTheAlarmAndUnlocksOnlyWhenConfirmed) {
  EngineOptions eo = engine(EmulatorProfile::Grbl, 0);
  eo.faults.alarm_on_line = 3;
  PtyEmulator emu(eo);
  const ink::MachineProgram prog = synthetic_program(20);
  StreamerOptions o = fast_options();
  o.arm.banner_prefix = "Grbl";
  {
    auto port = open_port(emu.slave_path());
    ProgramStreamer s(port.get(), nullptr, o, nullptr);
    std::string err;
    ASSERT_TRUE(s.connect(&err)) << err;
    EXPECT_EQ(s.run(prog, prog.plan_hash).fault, FaultKind::Alarm);
  }
  ASSERT_TRUE(inktest::eventually([&] { return emu.stats().state == "Alarm"; }));
  const std::size_t before = emu.stats().lines.size();
  const std::string log_path = inktest::temp_path("alarm_handshake.log");
  {
    SessionLog log(log_path);
    auto port = open_port(emu.slave_path());  // a new `inkctl send`
    ProgramStreamer s(port.get(), nullptr, o, &log);
    std::string err;
    EXPECT_FALSE(s.connect(&err));
    EXPECT_TRUE(s.alarmed());
    EXPECT_NE(err.find("arm is in alarm"), std::string::npos) << err;
    EXPECT_NE(err.find("--unlock"), std::string::npos) << err;
    EXPECT_EQ(s.run(prog, prog.plan_hash).status, StreamStatus::Refused);
    EXPECT_EQ(emu.stats().lines.size(), before);  // nothing sent before the operator confirmed
    ASSERT_TRUE(s.unlock(&err)) << err;
    const StreamReport rep = s.run(prog, prog.plan_hash);
    EXPECT_EQ(rep.status, StreamStatus::Done) << rep.message;
  }
  bool refusal_logged = false;
  for (const auto& r : inktest::read_log(log_path))
    refusal_logged = refusal_logged || (r.dir == '#' && r.bytes.find("handshake refused") == 0);
  EXPECT_TRUE(refusal_logged);
  const auto lines = emu.stats().lines;
  ASSERT_GT(lines.size(), before);
  EXPECT_EQ(lines[before], "$X");
  EXPECT_EQ(lines[before + 1], "G21 G90");
  EXPECT_EQ(emu.stats().state, "Idle");
}

TEST(Streaming, AlarmAtHandshakeIsClearedWithUnlockAlarm) {
  EngineOptions eo = engine(EmulatorProfile::Grbl, 0);
  eo.faults.alarm_on_line = 1;
  PtyEmulator emu(eo);
  StreamerOptions o = fast_options();
  {
    auto port = open_port(emu.slave_path());
    ProgramStreamer s(port.get(), nullptr, o, nullptr);
    std::string err;
    ASSERT_TRUE(s.connect(&err)) << err;
    s.run(synthetic_program(5), "synthetic");
  }
  ASSERT_TRUE(inktest::eventually([&] { return emu.stats().state == "Alarm"; }));
  o.unlock_alarm = true;
  auto port = open_port(emu.slave_path());
  ProgramStreamer s(port.get(), nullptr, o, nullptr);
  std::string err;
  ASSERT_TRUE(s.connect(&err)) << err;
  EXPECT_FALSE(s.alarmed());
  EXPECT_EQ(emu.stats().lines.back(), "$X");
  EXPECT_EQ(s.run(synthetic_program(5), "synthetic").status, StreamStatus::Done);
}

// A board whose safety-door switch is open reports Door from its start: nothing to unlock, the
// rig needs a look first.
TEST(Streaming, ADoorOpenAtTheHandshakeIsRefused) {
  EngineOptions eo = engine(EmulatorProfile::Grbl, 0);
  eo.door_switch_open = true;
  PtyEmulator emu(eo);
  auto port = open_port(emu.slave_path());
  StreamerOptions o = fast_options();
  o.unlock_alarm = true;  // even so: a door is not an alarm
  ProgramStreamer s(port.get(), nullptr, o, nullptr);
  std::string err;
  EXPECT_FALSE(s.connect(&err));
  EXPECT_NE(err.find("arm: safety door open (state Door:0)"), std::string::npos) << err;
  EXPECT_TRUE(emu.stats().lines.empty());
}

TEST(Streaming, CancelStopsTheMachineAndReportsProgress) {
  Rig rig(EmulatorProfile::Grbl, 0);
  std::string err;
  ASSERT_TRUE(rig.connect(&err)) << err;
  PtyEmulator& emu = rig.emu;
  ProgramStreamer& s = *rig.streamer;
  const ink::MachineProgram prog = synthetic_program(3000);
  ink::CancelToken cancel;
  double last_fraction = 0;
  int reports = 0;
  const StreamReport rep =
      s.run(prog, prog.plan_hash, 0, &cancel, [&](double f, const std::string&) {
        EXPECT_GE(f, last_fraction);
        last_fraction = f;
        if (++reports == 5) cancel.cancel();  // the operator presses Stop
      });
  EXPECT_EQ(rep.status, StreamStatus::Cancelled);
  EXPECT_GE(rep.last_acked, 499);
  EXPECT_LT(rep.last_acked, 2999);
  ASSERT_TRUE(inktest::eventually([&] { return emu.stats().resets == 1; }));
  const EmulatorStats st = emu.stats();
  EXPECT_LT(st.lines.size(), 3000u);
  ASSERT_GE(st.realtime.size(), 2u);
  EXPECT_EQ(st.realtime[st.realtime.size() - 2].byte, '!');  // feed hold, then reset
  EXPECT_EQ(st.realtime.back().byte, 0x18);
}

TEST(Streaming, RefusesAChangedPlan) {
  Rig rig(EmulatorProfile::Grbl, 0);
  std::string err;
  ASSERT_TRUE(rig.connect(&err)) << err;
  PtyEmulator& emu = rig.emu;
  ProgramStreamer& s = *rig.streamer;
  const ink::MachineProgram prog = synthetic_program(10);
  const StreamReport rep = s.run(prog, "0123456789abcdef");
  EXPECT_EQ(rep.status, StreamStatus::Refused);
  EXPECT_EQ(rep.fault, FaultKind::HashMismatch);
  EXPECT_TRUE(emu.stats().lines.empty());
}

TEST(Streaming, RefusesATwoPortProgramOnOnePort) {
  Rig rig(EmulatorProfile::Grbl, 0);
  std::string err;
  ASSERT_TRUE(rig.connect(&err)) << err;
  PtyEmulator& emu = rig.emu;
  ProgramStreamer& s = *rig.streamer;
  ink::MachineProgram prog = synthetic_program(10);
  prog.rig = ink::RigProfile::ArmAndPump;  // would send M3/M5 to the arm
  const StreamReport rep = s.run(prog, prog.plan_hash);
  EXPECT_EQ(rep.status, StreamStatus::Refused);
  EXPECT_TRUE(emu.stats().lines.empty());
}

TEST(Streaming, WrongDeviceOnThePortIsRefused) {
  StreamerOptions o = fast_options();
  o.arm.banner_prefix = "InkArm";
  Rig rig(EmulatorProfile::Pump, 0, o);
  ASSERT_TRUE(rig.port);
  std::string err;
  EXPECT_FALSE(rig.connect(&err));
  EXPECT_NE(err.find("unexpected device"), std::string::npos) << err;
}

TEST(Streaming, EveryHandshakeRefusalIsInTheSessionLog) {
  StreamerOptions o = fast_options();
  o.arm.banner_prefix = "InkArm";
  PtyEmulator emu(engine(EmulatorProfile::Grbl, 0));
  auto port = open_port(emu.slave_path());
  const std::string log_path = inktest::temp_path("refusal.log");
  {
    SessionLog log(log_path);
    ProgramStreamer s(port.get(), nullptr, o, &log);
    std::string err;
    EXPECT_FALSE(s.connect(&err));
  }
  std::string notes;
  for (const auto& r : inktest::read_log(log_path))
    if (r.dir == '#') notes += r.bytes + "\n";
  EXPECT_NE(notes.find("handshake refused: arm: unexpected device \"Grbl 1.1h ['$' for help]\" "
                       "(want InkArm)"),
            std::string::npos)
      << notes;
}

}  // namespace
