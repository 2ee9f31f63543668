// The emulator's GRBL engine driven in-process with an explicit clock (deterministic).
#include "hw/grbl_engine.h"

#include <gtest/gtest.h>

#include <sstream>

namespace {

using ink::hw::EmulatorProfile;
using ink::hw::EngineOptions;
using ink::hw::GrblEngine;

std::vector<std::string> lines_of(const std::string& out) {
  std::vector<std::string> v;
  std::string cur;
  for (char c : out) {
    if (c == '\r') continue;
    if (c == '\n') {
      if (!cur.empty()) v.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return v;
}

struct Rig {
  explicit Rig(EmulatorProfile p, double scale = 1.0) : e(make(p, scale)) {
    e.reset(0);
    banner = lines_of(e.take_output(0));
  }
  static EngineOptions make(EmulatorProfile p, double scale) {
    EngineOptions o;
    o.profile = p;
    o.time_scale = scale;
    return o;
  }
  std::vector<std::string> send(const std::string& s, double t) {
    e.receive(s.data(), s.size(), t);
    return lines_of(e.take_output(t));
  }
  GrblEngine e;
  std::vector<std::string> banner;
};

TEST(GrblEngine, BannerPerProfile) {
  EXPECT_EQ(Rig(EmulatorProfile::Grbl).banner,
            std::vector<std::string>{"Grbl 1.1h ['$' for help]"});
  EXPECT_EQ(Rig(EmulatorProfile::Arm).banner,
            std::vector<std::string>{"InkArm 1.0 ['$' for help]"});
  EXPECT_EQ(Rig(EmulatorProfile::Pump).banner,
            std::vector<std::string>{"InkPump 1.0 ['$' for help]"});
}

TEST(GrblEngine, OneReplyPerLineAndErrorCodes) {
  Rig r(EmulatorProfile::Grbl);
  EXPECT_EQ(r.send("G21 G90\nG1 F600\n", 0), (std::vector<std::string>{"ok", "ok"}));
  EXPECT_EQ(r.send("G1 A5\n", 0), std::vector<std::string>{"error:20"});     // no A axis
  EXPECT_EQ(r.send("M100 P90\n", 0), std::vector<std::string>{"error:20"});  // vendor code
  EXPECT_EQ(r.send("G1 X1*\n", 0), std::vector<std::string>{"error:1"});
  EXPECT_EQ(r.send("G1 X-\n", 0), std::vector<std::string>{"error:2"});
  EXPECT_EQ(r.send(std::string(80, 'X') + "\n", 0), std::vector<std::string>{"error:11"});
  Rig fresh(EmulatorProfile::Grbl);
  EXPECT_EQ(fresh.send("G1 X5\n", 0), std::vector<std::string>{"error:22"});  // no feed yet
  Rig arm(EmulatorProfile::Arm);
  EXPECT_EQ(arm.send("M3 S100\n", 0), std::vector<std::string>{"error:20"});
  Rig pump(EmulatorProfile::Pump);
  EXPECT_EQ(pump.send("G0 X1\n", 0), std::vector<std::string>{"error:20"});
}

TEST(GrblEngine, OkMeansQueuedMotionTakesTime) {
  Rig r(EmulatorProfile::Grbl);
  // 60 mm at 600 mm/min = 6 s.
  EXPECT_EQ(r.send("G1 X60 F600\n", 0), std::vector<std::string>{"ok"});
  EXPECT_EQ(r.send("?", 3.0).at(0).rfind("<Run|MPos:30.000,0.000,0.000", 0), 0u);
  EXPECT_EQ(r.send("?", 6.5).at(0).rfind("<Idle|MPos:60.000,", 0), 0u);
}

TEST(GrblEngine, PlannerFullHoldsTheOkAndReceiveBufferOverflowIsCounted) {
  Rig r(EmulatorProfile::Grbl);
  std::string batch;
  for (int i = 1; i <= 15; ++i) batch += "G1 X" + std::to_string(i) + " F60\n";
  EXPECT_EQ(r.send(batch.substr(0, 100), 0).size(),
            0u + std::count(batch.begin(), batch.begin() + 100, '\n'));
  r.send(batch.substr(100), 0);
  // 15 blocks queued: the 16th line waits in the receive buffer without an ok.
  EXPECT_TRUE(r.send("G1 X99 F60\n", 0).empty());
  EXPECT_EQ(r.e.overflows(), 0);
  // Fill the 127-byte receive buffer beyond its size: bytes are lost, as on GRBL.
  r.send(std::string(200, ' '), 0);
  EXPECT_GT(r.e.overflows(), 0);
  // The first block (1 mm at 60 mm/min = 1 s) completes, freeing a block: the waiting line runs.
  EXPECT_EQ(r.send("", 1.01), std::vector<std::string>{"ok"});
}

TEST(GrblEngine, SynchronizingCommandsWaitForThePlanner) {
  Rig r(EmulatorProfile::Grbl);
  r.send("G1 X10 F600\n", 0);  // 1 s
  EXPECT_TRUE(r.send("M3 S500\n", 0.1).empty());
  EXPECT_EQ(r.e.pump_rate(), 0);
  EXPECT_EQ(r.send("", 1.1), std::vector<std::string>{"ok"});
  EXPECT_EQ(r.e.pump_rate(), 500);
  EXPECT_TRUE(r.send("G4 P0.5\n", 1.1).empty());
  EXPECT_EQ(r.send("", 1.7), std::vector<std::string>{"ok"});
}

TEST(GrblEngine, FeedHoldResumeAndResetWhileMovingAlarms) {
  Rig r(EmulatorProfile::Arm);
  r.send("G1 X60 F600\n", 0);
  r.send("!", 1.0);
  EXPECT_EQ(r.send("?", 5.0).at(0).rfind("<Hold:1|MPos:10.000,", 0), 0u);
  r.send("~", 5.0);
  EXPECT_EQ(r.send("?", 6.0).at(0).rfind("<Run|MPos:20.000,", 0), 0u);
  const auto out = r.send(std::string(1, 0x18), 6.0);
  ASSERT_GE(out.size(), 3u);
  EXPECT_EQ(out[0], "ALARM:3");
  EXPECT_EQ(out[1], "InkArm 1.0 ['$' for help]");
  EXPECT_EQ(r.send("G0 Z5\n", 6.0), std::vector<std::string>{"error:9"});
  EXPECT_EQ(r.send("$X\n", 6.0), (std::vector<std::string>{"[MSG:Caution: Unlocked]", "ok"}));
  EXPECT_EQ(r.send("G0 Z5\n", 6.0), std::vector<std::string>{"ok"});
  EXPECT_EQ(r.e.resets(), 1);
}

TEST(GrblEngine, GripperCodesTakeTime) {
  Rig r(EmulatorProfile::Arm);
  EXPECT_TRUE(r.send("M101\n", 0).empty());
  EXPECT_EQ(r.send("", 0.25), std::vector<std::string>{"ok"});
}

TEST(GrblEngine, PumpWatchdogStopsPumpingAfterTwoSilentSeconds) {
  Rig r(EmulatorProfile::Pump);
  EXPECT_EQ(r.send("M3 S400\n", 0), std::vector<std::string>{"ok"});
  EXPECT_EQ(r.e.pump_rate(), 400);
  r.send("?", 1.9);  // any byte counts as the host being alive
  r.e.advance(3.8);
  EXPECT_EQ(r.e.pump_rate(), 400);
  r.e.advance(3.95);
  EXPECT_EQ(r.e.pump_rate(), 0);
  EXPECT_EQ(lines_of(r.e.take_output(4)).back(), "[MSG:Pump watchdog: host silent, pump off]");
}

TEST(GrblEngine, FaultInjection) {
  EngineOptions o;
  o.profile = EmulatorProfile::Grbl;
  o.time_scale = 0;
  o.faults.drop_reply = 2;
  o.faults.garble_reply = 3;
  o.faults.error_on_line = 4;
  o.faults.error_code = 33;
  GrblEngine e(o);
  e.reset(0);
  e.take_output(0);
  const std::string in = "G0 X1\nG0 X2\nG0 X3\nG0 X4\nG0 X5\n";
  e.receive(in.data(), in.size(), 0);
  EXPECT_EQ(lines_of(e.take_output(0)),
            (std::vector<std::string>{"ok", "o\x7fk~", "error:33", "ok"}));
  o.faults = {};
  o.faults.disconnect_after = 2;
  GrblEngine d(o);
  d.reset(0);
  d.receive(in.data(), in.size(), 0);
  EXPECT_TRUE(d.hung_up());
  EXPECT_EQ(d.received_lines().size(), 2u);
}

// GRBL 1.1h's protocol.c ends a comment at the first ')': what follows is parsed as words.
TEST(GrblEngine, CommentsEndAtTheFirstClosingParenthesisAsOnGrbl) {
  Rig r(EmulatorProfile::Grbl);
  EXPECT_EQ(r.send("(step 0 stroke A)\n", 0), std::vector<std::string>{"ok"});
  EXPECT_EQ(r.send("(step 0 stroke A(1))\n", 0), std::vector<std::string>{"error:1"});
  EXPECT_EQ(r.send("(step 0 stroke B)x)\n", 0), std::vector<std::string>{"error:2"});
  EXPECT_EQ(r.send("G21 ; mm\n", 0), std::vector<std::string>{"ok"});
}

// Every byte above 0x7F is a real-time command on GRBL 1.1h, even inside a comment: "Ñ" (C3 91)
// raises the feed override by 10 %, "Ä" (C3 84) opens the safety door.
TEST(GrblEngine, BytesAbove0x7FAreRealTimeCommandsEvenInComments) {
  Rig r(EmulatorProfile::Grbl);
  EXPECT_EQ(r.send("(stroke \xC3\x91)\n", 0), std::vector<std::string>{"ok"});
  EXPECT_EQ(r.e.feed_override(), 110);
  EXPECT_EQ(r.e.extended_realtime(), "\xC3\x91");
  // 60 mm at 600 mm/min takes 6 s at 100 %, 6 / 1.1 = 5.45 s at 110 %.
  r.send("G1 X60 F600\n", 0);
  const auto st = r.send("?", 5.6);
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].rfind("<Idle|MPos:60.000,", 0), 0u) << st[0];
  EXPECT_NE(st[0].find("|Ov:110,100,100>"), std::string::npos) << st[0];
  // Spindle override: the pump runs at S times the override.
  r.send(
      "\x9A"
      "M3 S500\n",
      6);
  EXPECT_EQ(r.e.pump_rate(), 550);
  // Safety door while moving: motion held, spindle off, state Door until '~'.
  r.send("G1 X0 F600\n(door \xC3\x84)\n", 6);
  EXPECT_EQ(r.e.state().rfind("Door", 0), 0u) << r.e.state();
  EXPECT_EQ(r.e.pump_rate(), 0);
  const double x = r.e.position()[0];
  r.send("", 9);
  EXPECT_EQ(r.e.position()[0], x);  // nothing moves behind the open door
  r.send("~", 9);
  EXPECT_EQ(r.e.pump_rate(), 550);
  EXPECT_EQ(r.send("?", 9.1).at(0).rfind("<Run|", 0), 0u);
  r.send(std::string(1, 0x18), 20);  // a reset brings the overrides back to 100 %
  EXPECT_EQ(r.e.feed_override(), 100);
  EXPECT_EQ(r.e.spindle_override(), 100);
}

TEST(GrblEngine, InjectedStatesDoorHoldSleep) {
  for (const char* which : {"door", "hold", "sleep"}) {
    Rig r(EmulatorProfile::Grbl);
    ink::hw::FaultOptions f;
    f.state_on_line = 2;
    f.state_fault = which;
    r.e.set_faults(f);
    r.send("G1 X60 F600\n", 0);
    r.send("G1 X0\n", 1);
    const auto out = r.send("?", 1);
    const std::string want = std::string(which) == "door"   ? "<Door"
                             : std::string(which) == "hold" ? "<Hold"
                                                            : "<Sleep";
    ASSERT_FALSE(out.empty()) << which;
    EXPECT_EQ(out.back().rfind(want, 0), 0u) << which << ": " << out.back();
  }
  Rig s(EmulatorProfile::Grbl);  // $SLP, then a reset: GRBL wakes up in alarm
  EXPECT_EQ(s.send("$SLP\n", 0), std::vector<std::string>{"ok"});
  EXPECT_EQ(s.e.state(), "Sleep");
  EXPECT_TRUE(s.send("G0 X1\n", 0).empty());  // asleep: lines are not even answered
  s.send(std::string(1, 0x18), 1);
  EXPECT_EQ(s.e.state(), "Alarm");
}
}  // namespace
