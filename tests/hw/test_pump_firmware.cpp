// The pump sketch's parser and state machine, compiled for the host.
#include "hw/firmware/pump/pump_parser.h"

#include <gtest/gtest.h>

#include <string>

namespace {

struct Board {
  Board() : parser(&Board::write, this) {
    parser.reset();
    out.clear();
  }
  static void write(void* self, const char* text) { static_cast<Board*>(self)->out += text; }
  std::string send(const std::string& s, uint32_t t) {
    out.clear();
    for (char c : s) parser.feed(c, t);
    return out;
  }
  inkpump::PumpParser parser;
  std::string out;
};

TEST(PumpFirmware, BannerOnReset) {
  Board b;
  EXPECT_EQ(b.send(std::string(1, 0x18), 0), "\r\nInkPump 1.0 ['$' for help]\r\n");
}

TEST(PumpFirmware, PumpOnOffAndPwm) {
  Board b;
  EXPECT_EQ(b.send("M3 S500\n", 0), "ok\r\n");
  EXPECT_EQ(b.parser.rate(), 500);
  EXPECT_EQ(b.parser.pwm(), 128);
  EXPECT_EQ(b.send("?", 0), "<Idle|FS:0,500>\r\n");
  EXPECT_EQ(b.send("m3 s1500\n", 0), "ok\r\n");  // lower case accepted, clamped to 1000
  EXPECT_EQ(b.parser.pwm(), 255);
  EXPECT_EQ(b.send("M5\n", 0), "ok\r\n");
  EXPECT_EQ(b.parser.pwm(), 0);
  EXPECT_EQ(b.send("M3\n", 0), "ok\r\n");  // M3 without S keeps the last rate (0 after M5)
  EXPECT_EQ(b.parser.rate(), 0);
}

TEST(PumpFirmware, ErrorsFollowGrblCodes) {
  Board b;
  EXPECT_EQ(b.send("G0 X1\n", 0), "error:20\r\n");
  EXPECT_EQ(b.send("M3 SX\n", 0), "error:2\r\n");
  EXPECT_EQ(b.send("3\n", 0), "error:1\r\n");
  EXPECT_EQ(b.send("M3 M5\n", 0), "error:21\r\n");
  EXPECT_EQ(b.send("$Q\n", 0), "error:3\r\n");
  EXPECT_EQ(b.send(std::string(85, 'M') + "\n", 0), "error:11\r\n");
  EXPECT_EQ(b.send("\n", 0), "ok\r\n");
  EXPECT_EQ(b.send("(comment) M5 ; \n", 0), "error:1\r\n");  // ';' is not supported by this parser
  EXPECT_EQ(b.send("(comment) M5\n", 0), "ok\r\n");
  EXPECT_EQ(b.send("$X\n", 0), "ok\r\n");
}

TEST(PumpFirmware, RealTimeBytesActMidLine) {
  Board b;
  b.send("M3 S400\n", 0);
  EXPECT_EQ(b.send("M5", 0), "");
  EXPECT_EQ(b.send("!", 0), "");
  EXPECT_TRUE(b.parser.held());
  EXPECT_EQ(b.parser.pwm(), 0);
  EXPECT_EQ(b.send("?", 0), "<Hold:0|FS:0,400>\r\n");
  b.send("~", 0);
  EXPECT_EQ(b.parser.pwm(), 102);
  EXPECT_EQ(b.send("\n", 0), "ok\r\n");  // the M5 typed around the real-time bytes
  EXPECT_EQ(b.parser.rate(), 0);
  b.send("M3 S400\n", 0);
  EXPECT_EQ(b.send(std::string(1, 0x18), 0), "\r\nInkPump 1.0 ['$' for help]\r\n");
  EXPECT_EQ(b.parser.rate(), 0);
}

TEST(PumpFirmware, WatchdogStopsPumpAfterTwoSilentSeconds) {
  Board b;
  b.send("M3 S300\n", 1000);
  b.parser.tick(2999);
  EXPECT_EQ(b.parser.rate(), 300);
  b.send("?", 2500);  // any byte keeps it alive
  b.parser.tick(4499);
  EXPECT_EQ(b.parser.rate(), 300);
  b.out.clear();
  b.parser.tick(4500);
  EXPECT_EQ(b.parser.rate(), 0);
  EXPECT_EQ(b.out, "[MSG:Pump watchdog: host silent, pump off]\r\n");
  b.out.clear();
  b.parser.tick(9000);  // idle pump: nothing to stop, nothing said
  EXPECT_EQ(b.out, "");
}

}  // namespace

// The emulator's pump profile and the firmware must answer the host alike (status reports aside:
// the emulator adds the Bf: field), so tests against the emulator speak for the real pump.
#include "hw/grbl_engine.h"

namespace {

std::vector<std::string> replies(const std::string& out) {
  std::vector<std::string> v;
  std::string cur;
  for (char c : out) {
    if (c == '\r') continue;
    if (c != '\n') {
      cur += c;
      continue;
    }
    if (!cur.empty() && cur[0] != '<') v.push_back(cur);
    cur.clear();
  }
  return v;
}

TEST(PumpFirmware, AnswersLikeTheEmulatorsPumpProfile) {
  const std::vector<std::string> inputs = {"M3 S500\n",
                                           "M5\n",
                                           "M3 S1500\n",
                                           "G0 X1\n",
                                           "M3 SX\n",
                                           "3\n",
                                           "$Q\n",
                                           "$X\n",
                                           "\n",
                                           "(note) M5\n",
                                           std::string(85, 'M') + "\n",
                                           "M3 S250\n",
                                           "?",
                                           std::string(1, 0x18),
                                           "M5\n"};
  Board fw;
  ink::hw::EngineOptions o;
  o.profile = ink::hw::EmulatorProfile::Pump;
  o.time_scale = 0;
  ink::hw::GrblEngine emu(o);
  emu.reset(0);
  emu.take_output(0);
  for (const std::string& in : inputs) {
    const std::string a = fw.send(in, 0);
    emu.receive(in.data(), in.size(), 0);
    const std::string b = emu.take_output(0);
    EXPECT_EQ(replies(a), replies(b)) << "input " << in;
    EXPECT_EQ(fw.parser.rate(), emu.pump_rate()) << "input " << in;
  }
}

}  // namespace
