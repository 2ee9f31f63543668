// Two-port rig (arm bridge + pump) over pseudo-terminals: coordination, every fault injection
// case with its resume, and E-STOP latency.
#include <gtest/gtest.h>

#include <QThread>
#include <atomic>
#include <cmath>
#include <thread>

#include <fcntl.h>
#include <unistd.h>

#include "core/program/gcode_writer.h"
#include "core/program/plan_io.h"
#include "hw/program_streamer.h"
#include "hw/pty_emulator.h"
#include "tests/hw/hw_test_util.h"

namespace {

using namespace ink::hw;
using inktest::open_port;

ink::DrawingPlan three_strokes() {
  ink::DrawingPlan p;
  p.scene = ink::make_empty_scene(false);
  ink::Object box;
  box.id = "box";
  box.pose = {0.72, 0.45, 0};
  box.size = {0.04, 0.04, 0.04};
  p.scene.objects.push_back(box);
  ink::PlanStep pp;
  pp.kind = ink::PlanStep::Kind::PickPlace;
  pp.pick_place = {"box", {0.72, 0.45, 0}, {0.72, 0.55, 1.0}, ""};
  p.steps.push_back(pp);
  for (int k = 0; k < 3; ++k) {
    ink::PlanStep s;
    s.kind = ink::PlanStep::Kind::Stroke;
    s.stroke.speed = 0.02;
    s.stroke.flow = 0.5;
    for (int i = 0; i < 12; ++i)
      s.stroke.points.push_back({0.1 + 0.5 * i / 11.0, 0.15 + 0.1 * k, 0.0});
    p.steps.push_back(s);
  }
  return p;
}

using inktest::engine;

StreamerOptions rig_options() {
  StreamerOptions o = inktest::fast_options();
  o.arm.banner_prefix = kArmBanners;
  o.pump.banner_prefix = kPumpBanners;
  return o;
}

/// Program index of the k-th (1-based) line of a device.
long index_of(const ink::MachineProgram& p, ink::Device d, long k) {
  for (long i = 0; i < static_cast<long>(p.lines.size()); ++i)
    if (p.lines[i].device == d && --k == 0) return i;
  return -1;
}

/// Number of lines of device d in [0, index].
long count_upto(const ink::MachineProgram& p, ink::Device d, long index) {
  long c = 0;
  for (long i = 0; i <= index; ++i) c += p.lines[i].device == d;
  return c;
}

std::vector<std::string> device_lines_from(const ink::MachineProgram& p, ink::Device d, long from) {
  std::vector<std::string> v;
  for (long i = from; i < static_cast<long>(p.lines.size()); ++i)
    if (p.lines[i].device == d) v.push_back(p.lines[i].text);
  return v;
}

struct Rig {
  explicit Rig(const std::string& log_name, double scale = 0.004)
      : arm_emu(engine(EmulatorProfile::Arm, scale)),
        pump_emu(engine(EmulatorProfile::Pump, scale)),
        log_path(inktest::temp_path(log_name)),
        log(log_path) {
    arm = open_port(arm_emu.slave_path());
    pump = open_port(pump_emu.slave_path());
    streamer = std::make_unique<ProgramStreamer>(arm.get(), pump.get(), rig_options(), &log);
  }
  bool connect() {
    std::string err;
    const bool ok = streamer->connect(&err);
    EXPECT_TRUE(ok) << err;
    return ok;
  }
  PtyEmulator arm_emu, pump_emu;
  std::string log_path;
  SessionLog log;
  std::unique_ptr<QSerialPort> arm, pump;
  std::unique_ptr<ProgramStreamer> streamer;
};

TEST(RigStreaming, PumpSwitchesOnlyAtStrokeBoundariesAfterTheArmIsIdle) {
  const ink::DrawingPlan plan = three_strokes();
  const ink::MachineProgram prog = ink::make_program(plan);
  Rig rig("rig_clean.log");
  ASSERT_TRUE(rig.connect());
  const StreamReport rep = rig.streamer->run(prog, ink::plan_hash(plan));
  ASSERT_EQ(rep.status, StreamStatus::Done) << rep.message;
  EXPECT_EQ(rep.last_acked, static_cast<long>(prog.lines.size()) - 1);
  EXPECT_EQ(rig.arm_emu.stats().lines, device_lines_from(prog, ink::Device::Arm, 0));
  EXPECT_EQ(rig.pump_emu.stats().lines, device_lines_from(prog, ink::Device::Pump, 0));
  EXPECT_EQ(rig.pump_emu.stats().pump_rate, 0);
  // Replay the log: every pump line was sent with no arm line outstanding and after an Idle
  // report that followed the arm's last ok; no arm line was sent while a pump line was pending.
  long arm_out = 0, pump_out = 0, pump_lines = 0;
  bool idle_after_last_ok = false;
  for (const auto& r : inktest::read_log(rig.log_path)) {
    const bool line = r.dir == '>' && r.bytes.size() > 1;
    if (r.device == "arm" && line) {
      EXPECT_EQ(pump_out, 0) << r.bytes;
      ++arm_out;
      idle_after_last_ok = false;
    } else if (r.device == "pump" && line) {
      EXPECT_EQ(arm_out, 0) << r.bytes;
      EXPECT_TRUE(idle_after_last_ok) << r.bytes;
      ++pump_out;
      ++pump_lines;
    } else if (r.dir == '<' && (r.bytes == "ok\r\n" || r.bytes.rfind("error:", 0) == 0)) {
      (r.device == "arm" ? arm_out : pump_out)--;
      if (r.device == "arm") idle_after_last_ok = false;
    } else if (r.device == "arm" && r.dir == '<' && r.bytes.rfind("<Idle", 0) == 0 &&
               arm_out == 0) {
      idle_after_last_ok = true;
    }
  }
  EXPECT_EQ(pump_lines, static_cast<long>(device_lines_from(prog, ink::Device::Pump, 0).size()));
  EXPECT_EQ(arm_out, 0);
  EXPECT_EQ(pump_out, 0);
}

// The pump's commands (M3 S, M5, $X) are plain GRBL: a stock GRBL 1.1h board is a valid pump.
TEST(RigStreaming, AStockGrblBoardIsAcceptedAsThePump) {
  const ink::DrawingPlan plan = three_strokes();
  const ink::MachineProgram prog = ink::make_program(plan);
  PtyEmulator arm_emu(engine(EmulatorProfile::Arm, 0.002));
  PtyEmulator pump_emu(engine(EmulatorProfile::Grbl, 0.002));
  auto arm = open_port(arm_emu.slave_path());
  auto pump = open_port(pump_emu.slave_path());
  StreamerOptions o = inktest::fast_options();
  o.arm.banner_prefix = kArmBanners;
  o.pump.banner_prefix = kPumpBanners;
  ProgramStreamer s(arm.get(), pump.get(), o, nullptr);
  std::string err;
  ASSERT_TRUE(s.connect(&err)) << err;
  const StreamReport rep = s.run(prog, ink::plan_hash(plan));
  ASSERT_EQ(rep.status, StreamStatus::Done) << rep.message;
  EXPECT_EQ(pump_emu.stats().lines, device_lines_from(prog, ink::Device::Pump, 0));
  EXPECT_EQ(pump_emu.stats().pump_rate, 0);
  // The arm still needs the bridge: a stock GRBL board there is refused.
  PtyEmulator grbl_arm(engine(EmulatorProfile::Grbl, 0));
  auto port = open_port(grbl_arm.slave_path());
  auto pump2 = open_port(pump_emu.slave_path());
  pump.reset();
  ProgramStreamer s2(port.get(), pump2.get(), o, nullptr);
  EXPECT_FALSE(s2.connect(&err));
  EXPECT_NE(err.find("want InkArm"), std::string::npos) << err;
}

TEST(RigStreaming, KeepAliveHoldsOffThePumpWatchdogDuringLongStrokes) {
  ink::DrawingPlan plan = three_strokes();
  plan.steps = {plan.steps[1]};  // one stroke
  const ink::MachineProgram prog = ink::make_program(plan);
  Rig rig("keepalive.log", 0.12);  // the stroke takes 3 s: longer than the 2 s watchdog
  ASSERT_TRUE(rig.connect());
  const StreamReport rep = rig.streamer->run(prog, ink::plan_hash(plan));
  ASSERT_EQ(rep.status, StreamStatus::Done) << rep.message;
  long keepalives = 0;
  for (const auto& r : inktest::read_log(rig.log_path)) {
    EXPECT_EQ(r.bytes.find("watchdog"), std::string::npos);
    keepalives += r.device == "pump" && r.dir == '>' && r.bytes == "?";
  }
  EXPECT_GE(keepalives, 4);  // one every 500 ms while pumping
}

TEST(RigStreaming, PumpWatchdogStopIsAFault) {
  ink::DrawingPlan plan = three_strokes();
  plan.steps = {plan.steps[1]};
  const ink::MachineProgram prog = ink::make_program(plan);
  EngineOptions pe = engine(EmulatorProfile::Pump, 0.12);
  pe.watchdog = 0.3;  // stricter than the host's 500 ms keep-alive: the pump gives up
  PtyEmulator arm_emu(engine(EmulatorProfile::Arm, 0.12)), pump_emu(pe);
  auto arm = open_port(arm_emu.slave_path());
  auto pump = open_port(pump_emu.slave_path());
  ProgramStreamer s(arm.get(), pump.get(), rig_options(), nullptr);
  std::string err;
  ASSERT_TRUE(s.connect(&err)) << err;
  const StreamReport rep = s.run(prog, ink::plan_hash(plan));
  EXPECT_EQ(rep.status, StreamStatus::Fault);
  EXPECT_EQ(rep.device, "pump");
  EXPECT_NE(rep.message.find("watchdog"), std::string::npos) << rep.message;
}

enum class Case { ErrorOnLine, AlarmOnLine, GarbleReply, DropReply, Delay, Door, Hold, Sleep };

class FaultCase : public ::testing::TestWithParam<Case> {};

TEST_P(FaultCase, StopsPumpOffResumesFromLastAcknowledgedLine) {
  const ink::DrawingPlan plan = three_strokes();
  const std::string hash = ink::plan_hash(plan);
  const ink::MachineProgram prog = ink::make_program(plan);
  // Target: the 4th trace line of the second stroke, while the pump is on.
  const long m3 = index_of(prog, ink::Device::Pump, 1 + 2 * 1 + 1);  // M5, (M3 M5), M3
  ASSERT_EQ(prog.lines[m3].text, "M3 S500");
  const long target = m3 + 4;
  ASSERT_EQ(prog.lines[target].device, ink::Device::Arm);
  ASSERT_GT(prog.pump_rate_before(target), 0);
  const long n_arm = count_upto(prog, ink::Device::Arm, target);

  Rig rig(std::string("fault_") + std::to_string(static_cast<int>(GetParam())) + ".log");
  ASSERT_TRUE(rig.connect());
  FaultOptions f;
  FaultKind want = FaultKind::None;
  long want_last = target - 1;
  switch (GetParam()) {
    case Case::ErrorOnLine:
      f.error_on_line = n_arm;
      want = FaultKind::DeviceError;
      break;
    case Case::AlarmOnLine:
      f.alarm_on_line = n_arm;
      want = FaultKind::Alarm;
      break;
    case Case::GarbleReply:
      f.garble_reply = n_arm;
      want = FaultKind::Garbled;
      break;
    case Case::DropReply: {
      // Character counting cannot see a lost ok until the arm falls silent with a line
      // outstanding: at the next stroke boundary (the pump's M5).
      f.drop_reply = n_arm;
      want = FaultKind::Timeout;
      long m5 = target;
      while (prog.lines[m5].device != ink::Device::Pump) ++m5;
      want_last = m5 - 2;
      break;
    }
    case Case::Delay:
      f.reply_delay = 1.0;  // longer than the 400 ms ack timeout
      want = FaultKind::Timeout;
      want_last = -1;
      break;
    case Case::Door:
    case Case::Hold:
    case Case::Sleep:
      // The controller leaves Run on its own: Door (safety door), Hold (a hold nobody asked
      // for), Sleep. GRBL still queues (and acknowledges) lines behind a door or a hold, so the
      // last acknowledged line is the target's predecessor or later.
      f.state_on_line = n_arm;
      f.state_fault = GetParam() == Case::Door   ? "door"
                      : GetParam() == Case::Hold ? "hold"
                                                 : "sleep";
      want = FaultKind::State;
      want_last = -2;
      break;
  }
  rig.arm_emu.set_faults(f);
  const StreamReport rep = rig.streamer->run(prog, hash);
  ASSERT_EQ(rep.status, StreamStatus::Fault) << rep.message;
  EXPECT_EQ(rep.fault, want) << rep.message;
  EXPECT_EQ(rep.device, "arm");
  if (want_last == -2) {
    EXPECT_GE(rep.last_acked, target - 1) << rep.message;
    EXPECT_LT(rep.last_acked, static_cast<long>(prog.lines.size()) - 1) << rep.message;
    const std::string state = GetParam() == Case::Door   ? "state Door"
                              : GetParam() == Case::Hold ? "state Hold"
                                                         : "state Sleep";
    EXPECT_NE(rep.message.find(state), std::string::npos) << rep.message;
    // Seen at the next status poll, well within the ack timeout of the line it stopped.
    EXPECT_LT(rep.seconds, 5.0);
  } else {
    EXPECT_EQ(rep.last_acked, want_last) << rep.message;
  }

  // The pump is off: the host sent M5, then a soft reset. M5 normally runs first (the host
  // waits up to 40 ms for its ok); on a loaded machine the reset may flush it unexecuted, and
  // then the reset itself stops the pump, as on GRBL. Either way the rate is 0.
  ASSERT_TRUE(inktest::eventually(
      [&] { return rig.pump_emu.stats().resets == 1 && rig.arm_emu.stats().resets == 1; }));
  const EmulatorStats pump = rig.pump_emu.stats();
  EXPECT_EQ(pump.pump_rate, 0);
  ASSERT_FALSE(pump.lines.empty());
  if (pump.lines.back() != "M5") {
    EXPECT_EQ(pump.lines.back(), "M3 S500");  // flushed by the reset
  }
  std::string last_pump_line;
  bool m5_before_reset = false;
  for (const auto& r : inktest::read_log(rig.log_path)) {
    if (r.device != "pump" || r.dir != '>') continue;
    if (r.bytes == "\x18") {
      m5_before_reset = last_pump_line == "M5\n";
      break;
    }
    if (r.bytes.size() > 1) last_pump_line = r.bytes;
  }
  EXPECT_TRUE(m5_before_reset);
  ASSERT_FALSE(pump.realtime.empty());
  EXPECT_EQ(pump.realtime.back().byte, 0x18);
  const EmulatorStats arm = rig.arm_emu.stats();
  EXPECT_EQ(arm.realtime.back().byte, 0x18);

  // Resume after the operator confirms: nothing before the resume point is sent again.
  rig.arm_emu.set_faults({});
  const long from = rep.resume_from();
  const StreamReport rep2 = rig.streamer->run(prog, hash, from);
  ASSERT_EQ(rep2.status, StreamStatus::Done) << rep2.message;
  EXPECT_EQ(rep2.last_acked, static_cast<long>(prog.lines.size()) - 1);
  std::vector<std::string> want_arm = {"$X", "G21 G90"};
  if (prog.feed_before(from) > 0)
    want_arm.push_back("F" + std::to_string(std::lround(prog.feed_before(from))));
  for (const auto& s : device_lines_from(prog, ink::Device::Arm, from)) want_arm.push_back(s);
  std::vector<std::string> want_pump = {"$X", "M5"};
  if (prog.pump_rate_before(from) > 0)
    want_pump.push_back("M3 S" + std::to_string(prog.pump_rate_before(from)));
  for (const auto& s : device_lines_from(prog, ink::Device::Pump, from)) want_pump.push_back(s);
  const auto arm_all = rig.arm_emu.stats().lines;
  const auto pump_all = rig.pump_emu.stats().lines;
  EXPECT_EQ(std::vector<std::string>(arm_all.begin() + arm.lines.size(), arm_all.end()), want_arm);
  EXPECT_EQ(std::vector<std::string>(pump_all.begin() + pump.lines.size(), pump_all.end()),
            want_pump);
  EXPECT_EQ(rig.pump_emu.stats().pump_rate, 0);
}

INSTANTIATE_TEST_SUITE_P(Faults, FaultCase,
                         ::testing::Values(Case::ErrorOnLine, Case::AlarmOnLine, Case::GarbleReply,
                                           Case::DropReply, Case::Delay, Case::Door, Case::Hold,
                                           Case::Sleep));

// The operator's Pause and Resume (a GUI sends '!' and '~' and tells the streamer). Status
// reports the controller sent before it got the '~' still say Hold: they must not be taken for a
// hold nobody asked for; a controller that stays in Hold after the resume is a fault.
void operator_pause_then_resume(bool resume_arrives) {
  const ink::DrawingPlan plan = three_strokes();
  const ink::MachineProgram prog = ink::make_program(plan);
  Rig rig(resume_arrives ? "operator_resume.log" : "operator_resume_lost.log", 0.02);
  ASSERT_TRUE(rig.connect());
  // A real-time byte to the controller, as the GUI's serial tap sends it (a second writer on
  // the pty slave).
  auto send_realtime = [&](char c) {
    const int fd = ::open(rig.arm_emu.slave_path().c_str(), O_WRONLY | O_NOCTTY);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::write(fd, &c, 1), 1);
    ::close(fd);
  };
  std::atomic<bool> quit{false};
  auto wait_state = [&](const char* prefix) {
    while (!quit && rig.arm_emu.stats().state.rfind(prefix, 0) != 0) QThread::msleep(2);
  };
  std::thread op([&] {
    wait_state("Run");
    rig.streamer->set_operator_hold(true);  // Pause: the streamer is told, then '!'
    send_realtime('!');
    wait_state("Hold");
    QThread::msleep(100);
    rig.streamer->set_operator_hold(false);  // Resume pressed ...
    QThread::msleep(150);  // ... its '~' is still on the way: Hold reports keep coming
    if (resume_arrives && !quit) send_realtime('~');
  });
  const StreamReport rep = rig.streamer->run(prog, ink::plan_hash(plan));
  quit = true;
  op.join();
  if (resume_arrives) {
    EXPECT_EQ(rep.status, StreamStatus::Done) << rep.message;
    EXPECT_EQ(rep.last_acked, static_cast<long>(prog.lines.size()) - 1);
  } else {
    ASSERT_EQ(rep.status, StreamStatus::Fault) << rep.message;
    EXPECT_EQ(rep.fault, FaultKind::State);
    EXPECT_NE(rep.message.find("after Resume"), std::string::npos) << rep.message;
    EXPECT_EQ(rig.pump_emu.stats().pump_rate, 0);
  }
}

TEST(RigStreaming, HoldReportsBeforeTheResumeTakesEffectAreNotAFault) {
  operator_pause_then_resume(true);
}

TEST(RigStreaming, StillHeldAfterTheResumeIsAFaultWithinTheAckTimeout) {
  operator_pause_then_resume(false);
}

TEST(RigStreaming, DisconnectStopsPumpAndResumesOnReopenedPorts) {
  const ink::DrawingPlan plan = three_strokes();
  const std::string hash = ink::plan_hash(plan);
  const ink::MachineProgram prog = ink::make_program(plan);
  const long m3 = index_of(prog, ink::Device::Pump, 4);
  const long target = m3 + 4;
  StreamReport rep;
  {
    Rig rig("disconnect.log");
    ASSERT_TRUE(rig.connect());
    FaultOptions f;
    f.disconnect_after = count_upto(prog, ink::Device::Arm, target);
    rig.arm_emu.set_faults(f);
    rep = rig.streamer->run(prog, hash);
    ASSERT_EQ(rep.status, StreamStatus::Fault);
    EXPECT_EQ(rep.fault, FaultKind::Disconnect) << rep.message;
    ASSERT_TRUE(inktest::eventually([&] { return rig.pump_emu.stats().resets == 1; }));
    EXPECT_LE(rep.last_acked, target - 1);
    EXPECT_GE(rep.last_acked, m3);  // the pump was on when the arm vanished
    const EmulatorStats pump = rig.pump_emu.stats();
    EXPECT_EQ(pump.pump_rate, 0);
    EXPECT_EQ(pump.lines.back(), "M5");
    EXPECT_EQ(pump.realtime.back().byte, 0x18);
  }
  // The operator reconnects (new ports) and resumes from the last acknowledged line.
  Rig again("disconnect_resume.log");
  ASSERT_TRUE(again.connect());
  const long from = rep.resume_from();
  const StreamReport rep2 = again.streamer->run(prog, hash, from);
  ASSERT_EQ(rep2.status, StreamStatus::Done) << rep2.message;
  std::vector<std::string> want_arm = {"$X", "G21 G90",
                                       "F" + std::to_string(std::lround(prog.feed_before(from)))};
  for (const auto& s : device_lines_from(prog, ink::Device::Arm, from)) want_arm.push_back(s);
  EXPECT_EQ(again.arm_emu.stats().lines, want_arm);
  EXPECT_EQ(again.pump_emu.stats().lines[2], "M3 S500");  // back on inside the stroke
}

TEST(RigStreaming, EStopReachesBothDevicesWithin100ms) {
  ink::DrawingPlan plan = three_strokes();
  plan.steps.erase(plan.steps.begin());  // strokes only
  const ink::MachineProgram prog = ink::make_program(plan);
  PtyEmulator arm_emu(engine(EmulatorProfile::Arm, 0.2));  // a stroke takes 5 s
  PtyEmulator pump_emu(engine(EmulatorProfile::Pump, 0.2));
  std::atomic<ProgramStreamer*> live{nullptr};
  StreamReport rep;
  std::string err;
  QThread* worker = QThread::create([&] {
    auto arm = open_port(arm_emu.slave_path());
    auto pump = open_port(pump_emu.slave_path());
    ProgramStreamer s(arm.get(), pump.get(), rig_options(), nullptr);
    if (!s.connect(&err)) return;
    live = &s;
    rep = s.run(prog, ink::plan_hash(plan));
    live = nullptr;
  });
  worker->start();
  // Wait (bounded) until the pump is on: the arm is tracing the first stroke.
  const double deadline = PtyEmulator::now() + 30;
  while ((pump_emu.stats().pump_rate == 0 || arm_emu.stats().state != "Run") &&
         PtyEmulator::now() < deadline)
    QThread::msleep(2);
  ASSERT_GT(pump_emu.stats().pump_rate, 0) << err;
  const double t0 = PtyEmulator::now();
  live.load()->request_estop();
  ASSERT_TRUE(worker->wait(5000));
  delete worker;
  ASSERT_TRUE(inktest::eventually(
      [&] { return arm_emu.stats().resets == 1 && pump_emu.stats().resets == 1; }));
  EXPECT_EQ(rep.status, StreamStatus::EStopped);
  auto first_after = [&](const EmulatorStats& s, char byte) {
    for (const auto& e : s.realtime)
      if (e.time >= t0 && e.byte == byte) return e.time - t0;
    return 1e9;
  };
  const EmulatorStats arm = arm_emu.stats(), pump = pump_emu.stats();
  EXPECT_LT(first_after(arm, '!'), 0.100);
  EXPECT_LT(first_after(arm, 0x18), 0.100);
  EXPECT_LT(first_after(pump, 0x18), 0.100);
  EXPECT_LE(first_after(arm, '!'), first_after(arm, 0x18));  // feed hold before the reset
  EXPECT_EQ(pump.lines.back(), "M5");
  EXPECT_EQ(pump.pump_rate, 0);
  EXPECT_EQ(arm.state, "Alarm");  // reset while moving: GRBL's ALARM:3
}

}  // namespace
