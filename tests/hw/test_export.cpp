// inkctl export's core: an approved plan's program as G-code files. The stock-GRBL file is
// streamed line by line (send-response) into the GRBL emulator with zero errors and holds
// exactly the lines `send --rig grbl` sends; the arm rig's two files go to the arm and pump
// profiles the same way; unapproved, changed and invalid plans are refused like send.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "core/program/plan_builder.h"
#include "core/program/plan_io.h"
#include "core/program/program_export.h"
#include "core/scene/scene.h"
#include "core/util/error.h"
#include "hw/grbl_engine.h"
#include "tests/hw/hw_test_util.h"

namespace {

using ink::hw::EmulatorProfile;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) v.push_back(l);
  return v;
}

/// Sends each line and waits for its reply (send-response); returns the replies.
std::vector<std::string> stream(EmulatorProfile profile, const std::vector<std::string>& lines) {
  ink::hw::EngineOptions o;
  o.profile = profile;
  o.time_scale = 0.001;
  ink::hw::GrblEngine e(o);
  double t = 0;
  e.reset(t);
  e.take_output(t);
  std::vector<std::string> replies;
  for (const std::string& l : lines) {
    const std::string s = l + "\n";
    e.receive(s.data(), s.size(), t);
    std::string got;
    for (int k = 0; k < 100000 && got.find('\n') == std::string::npos; ++k) {
      t += 0.01;
      e.advance(t);
      for (char c : e.take_output(t))
        if (c != '\r') got += c;
    }
    replies.push_back(got.substr(0, got.find('\n')));
  }
  return replies;
}

ink::DrawingPlan approved_drawing_plan() {
  ink::DrawingPlan plan = inktest::two_strokes({{0.1, 0.3, 0}, {0.3, 0.3, 0}, {0.5, 0.35, 0}});
  plan.approval.hash = ink::plan_hash(plan);
  plan.approval.by = "A. Operator (night shift)";
  plan.approval.at = "2026-12-23T13:00:00Z";
  return plan;
}

TEST(Export, StockGrblFileStreamsWithoutErrorsAndIsWhatSendSends) {
  const ink::DrawingPlan plan = approved_drawing_plan();
  ink::ProgramOptions po;
  po.rig = ink::RigProfile::Grbl;
  const auto files = ink::export_program(plan, po);
  ASSERT_EQ(files.size(), 1u);
  const std::vector<std::string> lines = lines_of(files[0].text);
  // The header: version, rig, plan and program hashes, approval; all ( ) comments.
  ASSERT_GE(lines.size(), 5u);
  EXPECT_EQ(lines[2], "(plan " + ink::plan_hash(plan) + ")");
  const ink::MachineProgram prog = ink::make_program(plan, po);
  EXPECT_EQ(lines[3], "(program " + prog.hash() + ")");
  EXPECT_EQ(lines[4], "(approved by A. Operator _night shift_ at 2026-12-23T13:00:00Z)");
  // Past the header exactly the program's lines, in order.
  std::vector<std::string> body(lines.begin() + 5, lines.end());
  ASSERT_EQ(body.size(), prog.lines.size());
  for (std::size_t i = 0; i < body.size(); ++i) EXPECT_EQ(body[i], prog.lines[i].text) << i;
  bool spindle = false;
  for (const std::string& l : body) spindle |= l.rfind("M3 S", 0) == 0;
  EXPECT_TRUE(spindle);  // the pump on the spindle output
  for (const std::string& l : lines) {
    EXPECT_EQ(ink::grbl_line_problem(l), "") << l;
    for (unsigned char c : l) EXPECT_LT(c, 0x80);
  }
  // Streamed to the stock-GRBL emulator one line at a time: an ok for every line.
  const auto replies = stream(EmulatorProfile::Grbl, lines);
  for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(replies[i], "ok") << lines[i];
}

TEST(Export, ArmRigGivesTwoBridgeDialectFilesThatTheirDevicesAccept) {
  const ink::DrawingPlan plan = approved_drawing_plan();
  const auto files = ink::export_program(plan, {});
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].suffix, ".arm");
  EXPECT_EQ(files[1].suffix, ".pump");
  const ink::MachineProgram prog = ink::make_program(plan, {});
  std::size_t arm = 0, pump = 0;
  for (const auto& l : prog.lines) (l.device == ink::Device::Arm ? arm : pump)++;
  EXPECT_EQ(lines_of(files[0].text).size(), 5 + arm);
  EXPECT_EQ(lines_of(files[1].text).size(), 5 + pump);
  for (const auto& [profile, f] : {std::pair{EmulatorProfile::Arm, files[0]},
                                   std::pair{EmulatorProfile::Pump, files[1]}}) {
    const auto lines = lines_of(f.text);
    const auto replies = stream(profile, lines);
    for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(replies[i], "ok") << lines[i];
  }
}

TEST(Export, TrajectoryCsvHasTheToolsTimedPath) {
  const ink::DrawingPlan plan = approved_drawing_plan();
  const ink::MachineProgram prog = ink::make_program(plan, {});
  const auto rows = lines_of(ink::trajectory_csv(prog));
  ASSERT_GT(rows.size(), 4u);
  EXPECT_EQ(rows[0], ink::kTrajectoryHeader);
  double last_t = -1;
  int pumping = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    double t, x, y, z, yaw;
    int step, grip, pump;
    long line;
    ASSERT_EQ(std::sscanf(rows[i].c_str(), "%lf,%d,%ld,%lf,%lf,%lf,%lf,%d,%d", &t, &step, &line,
                          &x, &y, &z, &yaw, &grip, &pump),
              9)
        << rows[i];
    EXPECT_GE(t, last_t);  // time never runs back
    last_t = t;
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 0.8);
    pumping += pump;
    if (pump) EXPECT_LT(z, 0.002) << rows[i];  // ink only at the surface
  }
  EXPECT_GT(pumping, 0);
  EXPECT_NEAR(last_t, ink::estimate_duration(prog), 1e-3 + 1e-3 * last_t);
}

TEST(Export, RefusesWhatSendRefuses) {
  ink::DrawingPlan plan = approved_drawing_plan();
  ink::ProgramOptions grbl;
  grbl.rig = ink::RigProfile::Grbl;
  EXPECT_TRUE(ink::sendable(plan, grbl).ok());
  ink::DrawingPlan unapproved = plan;
  unapproved.approval = {};
  EXPECT_EQ(ink::sendable(unapproved, grbl).status, ink::SendGate::Status::NotApproved);
  EXPECT_THROW(ink::export_program(unapproved, grbl), ink::Error);
  ink::DrawingPlan changed = plan;
  changed.steps[0].stroke.speed = 0.03;
  const ink::SendGate g = ink::sendable(changed, grbl);
  EXPECT_EQ(g.status, ink::SendGate::Status::Changed);
  EXPECT_NE(g.message.find("changed since approval"), std::string::npos) << g.message;
  try {
    ink::export_program(changed, grbl);
    FAIL() << "exported a changed plan";
  } catch (const ink::Error& e) {
    EXPECT_EQ(e.field(), "approval");
  }
  // An explicit approval hash is checked the same way.
  EXPECT_TRUE(ink::sendable(unapproved, grbl, ink::plan_hash(unapproved)).ok());
}

}  // namespace
