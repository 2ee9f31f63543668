#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/program/gcode_writer.h"
#include "core/program/plan_io.h"
#include "core/program/plan_validation.h"
#include "core/scene/scene.h"
#include "core/scene/scene_io.h"
#include "core/terrain/terrain.h"
#include "core/util/atomic_file.h"

namespace {

ink::DrawingPlan sample_plan() {
  ink::DrawingPlan p;
  p.name = "sample";
  p.scene = ink::make_empty_scene(false);
  ink::Object box;
  box.id = "box1";
  box.pose = {0.40, 0.30, 0};
  box.size = {0.06, 0.06, 0.04};
  p.scene.objects.push_back(box);
  ink::PlanStep pp;
  pp.kind = ink::PlanStep::Kind::PickPlace;
  pp.pick_place = {"box1", {0.40, 0.30, 0}, {0.40, 0.50, 0.5}, ""};
  p.steps.push_back(pp);
  ink::PlanStep st;
  st.kind = ink::PlanStep::Kind::Stroke;
  st.stroke.circuit = "A";
  st.stroke.speed = 0.01;
  st.stroke.flow = 0.4;
  st.stroke.points = {{0.10, 0.30, 0.0}, {0.40, 0.30, 0.0}, {0.70, 0.30, 0.0}};
  p.steps.push_back(st);
  return p;
}

TEST(PlanIo, RoundTripKeepsContentAndUnknownFields) {
  ink::DrawingPlan p = sample_plan();
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ink::serialize_plan(p));
  j["operator_note"] = "keep me";
  j["steps"][1]["nozzle"] = 3;
  const ink::DrawingPlan q = ink::parse_plan(j.dump(), "mem.json");
  const nlohmann::ordered_json k = nlohmann::ordered_json::parse(ink::serialize_plan(q));
  EXPECT_EQ(k["operator_note"], "keep me");
  EXPECT_EQ(k["steps"][1]["nozzle"], 3);
  ASSERT_EQ(q.steps.size(), 2u);
  EXPECT_EQ(q.steps[0].pick_place.object, "box1");
  EXPECT_DOUBLE_EQ(q.steps[1].stroke.points[2].x, 0.70);
  EXPECT_EQ(ink::serialize_plan(ink::parse_plan(k.dump(), "")), ink::serialize_plan(q));
}

TEST(PlanIo, SaveLoadAtomic) {
  const std::string path =
      ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_plan_roundtrip.json";
  ink::DrawingPlan p = sample_plan();
  ink::save_plan(p, path);
  EXPECT_EQ(ink::plan_hash(ink::load_plan(path)), ink::plan_hash(p));
  std::remove(path.c_str());
}

TEST(PlanIo, ErrorsNameFileAndField) {
  try {
    ink::parse_plan(R"({"format":"inkstudio-plan","version":1,"scene":{},"steps":[]})", "p.json");
    FAIL() << "empty scene accepted";
  } catch (const ink::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("p.json:scene", 0), 0u) << e.what();
  }
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ink::serialize_plan(sample_plan()));
  j["steps"][1]["speed"] = "fast";
  try {
    ink::parse_plan(j.dump(), "p.json");
    FAIL();
  } catch (const ink::Error& e) {
    EXPECT_STREQ(e.what(), "p.json:steps[1].speed: expected a number, got string");
  }
  j["version"] = 2;
  EXPECT_THROW(ink::parse_plan(j.dump(), "p.json"), ink::Error);
}

TEST(PlanIo, RefusesHostileFiles) {
  const std::string deep = std::string(100, '[') + std::string(100, ']');
  try {
    ink::parse_plan(deep, "deep.json");
    FAIL();
  } catch (const ink::Error& e) {
    EXPECT_NE(std::string(e.what()).find("nested deeper"), std::string::npos) << e.what();
  }
  std::string wide = "{";
  for (int i = 0; i < 1001; ++i) wide += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":0";
  try {
    ink::parse_plan(wide + "}", "wide.json");
    FAIL();
  } catch (const ink::Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than 1000 keys"), std::string::npos) << e.what();
  }
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ink::serialize_plan(sample_plan()));
  const auto step = j["steps"][1];
  j["steps"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i <= ink::kMaxPlanSteps; ++i) j["steps"].push_back(step);
  try {
    ink::parse_plan(j.dump(), "long.json");
    FAIL();
  } catch (const ink::Error& e) {
    EXPECT_EQ(e.field(), "steps");
  }
}

TEST(PlanHash, StableAndSensitiveToContentNotApproval) {
  ink::DrawingPlan p = sample_plan();
  const std::string h = ink::plan_hash(p);
  EXPECT_EQ(h.size(), 64u);
  EXPECT_EQ(h, ink::plan_hash(ink::parse_plan(ink::serialize_plan(p), "")));
  p.approval.hash = h;
  p.approval.by = "operator";
  EXPECT_EQ(ink::plan_hash(p), h);  // approving does not change the hash
  p.steps[1].stroke.points[1].z += 1e-6;
  EXPECT_NE(ink::plan_hash(p), h);
  ink::DrawingPlan q = sample_plan();
  q.extra = R"({"unknown":1})";
  EXPECT_NE(ink::plan_hash(q), h);  // unknown fields are content too
}

TEST(PlanValidation, SamplePlanIsValid) {
  const ink::DrawingPlan p = sample_plan();
  EXPECT_TRUE(ink::validate_plan(p).empty()) << ink::format_issues(ink::validate_plan(p));
}

TEST(PlanValidation, RefusesOutOfWorkspaceAndUnreachable) {
  ink::DrawingPlan p = sample_plan();
  p.steps[1].stroke.points[2].x = 0.85;
  auto issues = ink::validate_plan(p);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].field, "steps[1].points[2]");
  EXPECT_NE(issues[0].reason.find("outside the workspace"), std::string::npos);
  p = sample_plan();
  p.scene.robot.reach = 0.3;
  issues = ink::validate_plan(p);
  ASSERT_FALSE(issues.empty());
  EXPECT_NE(ink::format_issues(issues).find("out of reach"), std::string::npos);
  p = sample_plan();
  p.steps[0].pick_place.place.y = -0.01;
  issues = ink::validate_plan(p);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].field, "steps[0].place");
}

TEST(PlanValidation, RefusesZBelowSurface) {
  ink::DrawingPlan p = sample_plan();
  // After the pick/place the box stands at (0.40, 0.50): a stroke at z = 0 through the box's new
  // place is below its top, while the old place (0.40, 0.30) is now free table.
  p.steps[1].stroke.points = {{0.30, 0.50, 0.0}, {0.50, 0.50, 0.0}};
  auto issues = ink::validate_plan(p);
  ASSERT_EQ(issues.size(), 1u) << ink::format_issues(issues);
  EXPECT_NE(issues[0].reason.find("below the surface"), std::string::npos);
  // Within tolerance passes, just beyond fails, on the table.
  p.steps[1].stroke.points = {{0.10, 0.20, -0.0015}, {0.20, 0.20, -0.0015}};
  EXPECT_TRUE(ink::validate_plan(p).empty());
  p.steps[1].stroke.points[1].z = -0.0025;
  EXPECT_EQ(ink::validate_plan(p).size(), 1u);
  // The single-terrain overload sees the box where the scene has it.
  const ink::Terrain t = ink::build_terrain(p.scene);
  p.steps[1].stroke.points = {{0.30, 0.30, 0.0}, {0.50, 0.30, 0.0}};
  EXPECT_EQ(ink::validate_plan(p, t).size(), 1u);
  EXPECT_TRUE(ink::validate_plan(p).empty());
}

TEST(PlanValidation, RefusesBadSpeedsAndFlow) {
  ink::DrawingPlan p = sample_plan();
  p.steps[1].stroke.speed = 0.5;
  p.steps[1].stroke.flow = 0;
  p.approach_speed = -1;
  const auto issues = ink::validate_plan(p);
  ASSERT_EQ(issues.size(), 3u) << ink::format_issues(issues);
  EXPECT_EQ(issues[0].field, "approach_speed");
  EXPECT_EQ(issues[1].field, "steps[1].speed");
  EXPECT_EQ(issues[2].field, "steps[1].flow");
}

TEST(PlanValidation, RefusesPickPlaceOnGrblRigAndUnknownObject) {
  ink::DrawingPlan p = sample_plan();
  ink::ProgramOptions o;
  o.rig = ink::RigProfile::Grbl;
  auto issues = ink::validate_plan(p, {}, o);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].field, "steps[0]");
  p.steps[0].pick_place.object = "nope";
  issues = ink::validate_plan(p);
  ASSERT_GE(issues.size(), 1u);
  EXPECT_EQ(issues[0].field, "steps[0].object");  // then the stroke over the unmoved box
}

TEST(Gcode, StrokeSequenceFollowsThePaper) {
  ink::DrawingPlan p = sample_plan();
  p.steps.erase(p.steps.begin());
  const ink::MachineProgram prog = ink::make_program(p);
  std::vector<std::string> want = {"A G21 G90",
                                   "P M5",
                                   "A G0 Z90.000",
                                   "A (step 0 stroke A)",
                                   "A G0 Z90.000",
                                   "A G0 X100.000 Y300.000",
                                   "A G0 Z50.000",
                                   "A G1 Z0.000 F600",
                                   "P M3 S400",
                                   "A G1 X400.000 Y300.000 Z0.000 F600",
                                   "A G1 X700.000 Y300.000 Z0.000",
                                   "P M5",
                                   "A G1 Z50.000 F600",
                                   "A G0 Z90.000"};  // safe z clears the 4 cm box
  std::vector<std::string> got;
  for (const auto& l : prog.lines)
    got.push_back((l.device == ink::Device::Arm ? "A " : "P ") + l.text);
  EXPECT_EQ(got, want);
  EXPECT_EQ(prog.plan_hash, ink::plan_hash(p));
  EXPECT_EQ(prog.pump_rate_before(9), 400);
  EXPECT_EQ(prog.pump_rate_before(12), 0);
}

TEST(Gcode, PickPlaceUsesVendorCodesAndSurfaceHeights) {
  const ink::MachineProgram prog = ink::make_program(sample_plan());
  std::string all;
  for (const auto& l : prog.lines) {
    all += l.text + "\n";
    EXPECT_LE(l.text.size(), 79u);
  }
  // The simulation's grasp rule (grasp_tip_height): a 40 mm box 20 mm below its top.
  EXPECT_NE(all.find("M100 P0.00\nM102\nG1 Z20.000 F600\nM101\n"), std::string::npos) << all;
  EXPECT_NE(all.find("M100 P28.65\nG1 Z20.000 F600\nM102\n"), std::string::npos) << all;
  // Low objects at the middle of the window between tips 3 mm clear and 5 mm of pad on: the
  // 12 mm ramp at 5 mm (the rig's rule was min(15 mm, half the height): 6 mm), never below 3 mm.
  EXPECT_DOUBLE_EQ(ink::grasp_tip_height(0.04, {}), 0.02);
  EXPECT_DOUBLE_EQ(ink::grasp_tip_height(0.012, {}), 0.005);
  EXPECT_DOUBLE_EQ(ink::grasp_tip_height(0.006, {}), 0.003);
  ink::ProgramOptions grbl;
  grbl.rig = ink::RigProfile::Grbl;
  ink::DrawingPlan p = sample_plan();
  p.steps.erase(p.steps.begin());
  for (const auto& l : ink::make_program(p, grbl).lines) EXPECT_EQ(l.device, ink::Device::Arm);
}

TEST(Gcode, LineWhitelistFollowsGrbl) {
  EXPECT_EQ(ink::grbl_line_problem("G1 X1.000 Y2.000 F600"), "");
  EXPECT_EQ(ink::grbl_line_problem("(step 0 stroke A)"), "");
  EXPECT_EQ(ink::grbl_line_problem("$X"), "");
  EXPECT_NE(ink::grbl_line_problem("(step 0 stroke A(1))"), "");
  EXPECT_NE(ink::grbl_line_problem("(step 0 stroke B)x)"), "");
  EXPECT_NE(ink::grbl_line_problem("(open"), "");
  EXPECT_NE(ink::grbl_line_problem("G1 X1 ; c"), "");
  EXPECT_NE(ink::grbl_line_problem("(a?)"), "");
  EXPECT_NE(ink::grbl_line_problem("(a!)"), "");
  EXPECT_NE(ink::grbl_line_problem("(a~)"), "");
  EXPECT_NE(ink::grbl_line_problem("(\xC3\x91)").find("0xC3"), std::string::npos);
  EXPECT_NE(ink::grbl_line_problem("(a\nb)"), "");
  EXPECT_NE(ink::grbl_line_problem(std::string(80, 'G')), "");
  EXPECT_EQ(ink::comment_safe("A(1)"), "A_1_");
  EXPECT_EQ(ink::comment_safe("\xC3\x91"), "__");
  EXPECT_EQ(ink::comment_safe("box-1 #2"), "box-1 #2");
}

TEST(Gcode, NamesFromTheFileAreSanitisedInComments) {
  ink::DrawingPlan p = sample_plan();
  p.scene.objects[0].id = "b(o)x;\n?\xC3\x84";
  p.steps[0].pick_place.object = p.scene.objects[0].id;
  p.steps[1].stroke.circuit = "A(1)";
  const ink::MachineProgram prog = ink::make_program(p);
  std::string comments;
  for (const auto& l : prog.lines) {
    EXPECT_EQ(ink::grbl_line_problem(l.text), "") << l.text;
    if (l.text[0] == '(') comments += l.text + "|";
  }
  EXPECT_EQ(comments, "(step 0 pick b_o_x_____)|(step 1 stroke A_1_)|");
  EXPECT_TRUE(ink::validate_plan(p).empty()) << ink::format_issues(ink::validate_plan(p));
}

std::string what_of_plan(const std::string& text) {
  try {
    ink::parse_plan(text, "p.json");
  } catch (const ink::Error& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> v;
  std::size_t a = 0;
  while (a <= s.size()) {
    const auto b = s.find('\n', a);
    v.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return v;
}

TEST(PlanMessages, EveryErrorOfTheEmbeddedSceneKeepsItsScenePrefix) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ink::serialize_plan(sample_plan()));
  j["scene"]["objects"].push_back(j["scene"]["objects"][0]);
  j["scene"]["objects"][1]["id"] = "box2";
  j["scene"]["objects"][0]["size"][1] = -1;
  j["scene"]["objects"][1]["size"][1] = -2;
  const auto lines = lines_of(what_of_plan(j.dump()));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("p.json:scene.objects[0].size[1]: ", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("p.json:scene.objects[1].size[1]: ", 0), 0u) << lines[1];
}

TEST(PlanMessages, NoLibraryTextForANumberOverflow) {
  std::string text = ink::serialize_plan(sample_plan());
  const auto at = text.find("\"x\": 0.4");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 9, "\"x\": 1e400");
  const std::string w = what_of_plan(text);
  EXPECT_EQ(w.find("json.exception"), std::string::npos) << w;
  EXPECT_EQ(w,
            "p.json:json: number overflow: 1e400 is too large for a double (at most about 1.8e308)");
  EXPECT_EQ(what_of_plan("{\"format\": tru}"),
            "p.json:json: parse error at line 1, column 15 (not valid JSON)");
}

TEST(PlanMessages, ControlCharactersInIdsAreEscaped) {
  ink::DrawingPlan p = sample_plan();
  p.steps[0].pick_place.object = "bo\nx\r\x01";
  const auto issues = ink::validate_plan(p);
  ASSERT_FALSE(issues.empty());
  const std::string text = ink::format_issues(issues);
  EXPECT_EQ(lines_of(text).size(), issues.size()) << text;
  EXPECT_NE(text.find("no object \"bo\\nx\\r\\x01\""), std::string::npos) << text;
  // A newline inside a duplicate id in the embedded scene: still one line per error.
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ink::serialize_plan(sample_plan()));
  j["scene"]["objects"][0]["id"] = "a\nb";
  j["scene"]["objects"].push_back(j["scene"]["objects"][0]);
  const auto lines = lines_of(what_of_plan(j.dump()));
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "p.json:scene.objects[1].id: duplicate id \"a\\nb\"");
}

TEST(PlanMessages, EmbeddedSceneOverTheSizeLimitIsReportedAtScene) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ink::serialize_plan(sample_plan()));
  j["scene"]["padding"] = std::string(ink::kMaxSceneBytes, 'x');
  const std::string w = what_of_plan(j.dump());
  EXPECT_EQ(w.rfind("p.json:scene: embedded scene larger than", 0), 0u) << w.substr(0, 200);
}

TEST(PlanMessages, ARunOfBadSamplesIsReportedOnceWithItsExtentAndTheListIsCapped) {
  ink::DrawingPlan p = sample_plan();
  p.steps.erase(p.steps.begin());  // the box stays at (0.40, 0.30), 6 x 6 cm, 4 cm high
  ink::InkTrace& t = p.steps[0].stroke;
  t.points.clear();
  for (int i = 0; i <= 1000; ++i) t.points.push_back({0.1 + 0.5 * i / 1000.0, 0.30, 0.0});
  auto issues = ink::validate_plan(p);
  ASSERT_EQ(issues.size(), 1u) << ink::format_issues(issues);
  // The box spans x 0.37..0.43: points 540..660 (bilinear terrain: a pixel more each side).
  EXPECT_EQ(issues[0].field.rfind("steps[0].points[5", 0), 0u) << issues[0].field;
  EXPECT_NE(issues[0].reason.find("] to points[6"), std::string::npos) << issues[0].reason;
  EXPECT_NE(issues[0].reason.find("below the surface over 0.0"), std::string::npos)
      << issues[0].reason;
  // 120 strokes, each through the box: 50 listed, one more entry with the count of the rest.
  p.steps.assign(120, p.steps[0]);
  issues = ink::validate_plan(p);
  ASSERT_EQ(issues.size(), ink::kMaxPlanIssues + 1);
  EXPECT_EQ(issues.back().field.rfind("steps[50].points[", 0), 0u) << issues.back().field;
  EXPECT_EQ(issues.back().reason, "and 70 more problems not listed (the first 50 are)");
  // A run of points outside the workspace is one issue as well.
  p = sample_plan();
  p.steps[1].stroke.points = {{0.1, 0.3, 0}, {0.9, 0.3, 0}, {0.95, 0.3, 0}, {1.0, 0.3, 0}};
  issues = ink::validate_plan(p);
  ASSERT_EQ(issues.size(), 1u) << ink::format_issues(issues);
  EXPECT_EQ(issues[0].field, "steps[1].points[1]");
  EXPECT_NE(issues[0].reason.find("points[1] to points[3] (3 points) outside the workspace"),
            std::string::npos)
      << issues[0].reason;
}

TEST(PlanIo, RefusesAnythingButCleanUtf8JsonToTheEnd) {
  const std::string text = ink::serialize_plan(sample_plan());
  std::string nul = text + std::string(1, '\0') + "garbage after a NUL";
  EXPECT_NE(what_of_plan(nul).find("NUL byte at line"), std::string::npos) << what_of_plan(nul);
  std::string inner = text;
  inner.insert(inner.find("\"sample\"") + 1, std::string(1, '\0'));
  EXPECT_NE(what_of_plan(inner).find("NUL byte"), std::string::npos);
  std::string latin1 = text;
  latin1.replace(latin1.find("\"sample\"") + 1, 6, "sampl\xE9");
  EXPECT_NE(what_of_plan(latin1).find("invalid UTF-8 (byte 0xE9)"), std::string::npos)
      << what_of_plan(latin1);
  std::string overlong = text;
  overlong.replace(overlong.find("\"sample\"") + 1, 6,
                   "\xC0\xAF"
                   "ample");
  EXPECT_NE(what_of_plan(overlong).find("invalid UTF-8"), std::string::npos);
  std::string utf8 = text;
  utf8.replace(utf8.find("\"sample\"") + 1, 6,
               "\xC3\x91"
               "and"
               "\xE2\x82\xAC");  // Ñand€: fine
  EXPECT_EQ(what_of_plan(utf8), "");
}

}  // namespace
