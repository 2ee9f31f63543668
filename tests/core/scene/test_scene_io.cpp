// Scene JSON: round trips, unknown fields, every validation message, hostile files, atomic saves.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/scene/scene_io.h"
#include "core/scene/scene_parameters.h"
#include "core/scene/scene_validation.h"
#include "core/util/atomic_file.h"

namespace ink {
namespace {

namespace fs = std::filesystem;

std::string minimal() {
  return R"({"format": "inkstudio-scene", "version": 1, "objects": [
    {"id": "box", "kind": "cuboid", "pose": {"x": 0.4, "y": 0.3, "yaw": 0.5}, "size": [0.05, 0.06, 0.04]},
    {"id": "r", "kind": "ramp", "pose": {"x": 0.2, "y": 0.1}, "width": 0.06, "height": 0.012,
     "deck_length": 0.05, "slope_length": 0.045}]})";
}

/// Parses text that must fail and returns the errors.
std::vector<SceneIssue> errors_of(const std::string& text) {
  try {
    parse_scene(text, "t.json");
  } catch (const SceneError& e) {
    return e.issues();
  }
  ADD_FAILURE() << "expected an error for: " << text.substr(0, 200);
  return {};
}

/// Replaces the first occurrence of `from` in the minimal scene and expects an error on `field`
/// whose reason contains `reason`.
void expect_error(const std::string& text, const std::string& field, const std::string& reason) {
  const auto errs = errors_of(text);
  bool found = false;
  for (const auto& e : errs)
    found = found || (e.field == field && e.reason.find(reason) != std::string::npos);
  std::string all;
  for (const auto& e : errs) all += e.field + ": " + e.reason + "\n";
  EXPECT_TRUE(found) << "wanted " << field << ": ..." << reason << "...\ngot:\n" << all;
}

std::string with(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

TEST(SceneParameters, ValidationChecksEachDeclaredRange) {
  // One declaration per scene-wide number: the default passes, a value beyond either end is
  // an error naming the parameter's key, the bound itself passes where it is inclusive.
  const Scene base = make_empty_scene(false);
  // Errors on `key` with the declared range's reason (a relation between two parameters,
  // e.g. max_slope > min_slope, is another finding).
  auto errors_of = [](const Scene& s, const std::string& key) {
    int n = 0;
    for (const SceneIssue& i : validate_scene(s))
      for (const SceneParameter& p : scene_parameters())
        n += i.severity == SceneIssue::Severity::Error && i.field == key && p.key == key &&
             !p.range_problem(p.get(s)).empty() && i.reason == p.range_problem(p.get(s));
    return n;
  };
  ASSERT_EQ(scene_parameters().size(), 11u);
  for (const SceneParameter& p : scene_parameters()) {
    EXPECT_GE(p.default_value(), p.min) << p.key;
    EXPECT_LE(p.default_value(), p.max) << p.key;
    EXPECT_EQ(errors_of(base, p.key), 0) << p.key;
    Scene s = base;
    p.set(s, p.max * 1.5);
    EXPECT_EQ(errors_of(s, p.key), 1) << p.key;
    EXPECT_EQ(p.get(s), p.max * 1.5) << p.key;
    s = base;
    p.set(s, p.min - 1);
    EXPECT_EQ(errors_of(s, p.key), 1) << p.key;
    s = base;
    p.set(s, p.min);
    EXPECT_EQ(p.range_problem(p.min).empty(), p.min_inclusive) << p.key;
  }
}

TEST(SceneParameters, ValidationChecksEachItemsDeclaredRange) {
  // Every declared number of every item kind: the valid scene has no finding on it, a value
  // beyond either end is an error at the item's path + the parameter's path with the declared
  // reason (the footprint check may add its own finding: it is another one).
  Scene base = make_empty_scene(false);
  Object cuboid;
  cuboid.id = "cuboid";
  cuboid.pose = {0.30, 0.30, 0.2};
  Object prism = cuboid;
  prism.id = "prism";
  prism.kind = ObjectKind::Prism;
  prism.pose = {0.45, 0.30, 0};
  base.objects = {cuboid, prism, make_ramp("ramp", {0.55, 0.45, 0}, 0.06, 0.012, 0.05, 0.045)};
  ForbiddenZone zone;
  zone.id = "zone";
  zone.center = {0.40, 0.15, 0.1};
  zone.size = {0.05, 0.04};
  base.zones = {zone};
  base.waste = WasteZone{{0.05, 0.45}, {0.15, 0.55}};
  InkStroke stroke;
  stroke.points = {{0.3, 0.5, 0}, {0.4, 0.5, 0}};
  base.strokes = {stroke};
  auto findings = [](const Scene& s, const std::string& field, const std::string& reason) {
    int n = 0;
    for (const SceneIssue& i : validate_scene(s))
      n += i.severity == SceneIssue::Severity::Error && i.field == field && i.reason == reason;
    return n;
  };
  auto any_on = [](const Scene& s, const std::string& field) {
    for (const SceneIssue& i : validate_scene(s))
      if (i.field == field) return true;
    return false;
  };
  int checked = 0;
  // For parameter q of the item `at(scene)` found at `prefix`.
  auto check = [&](const auto& params, auto at, const std::string& prefix) {
    for (const auto& q : params) {
      const std::string field = prefix + "." + q.path;
      EXPECT_FALSE(any_on(base, field)) << field;
      ParameterUnit unit = ParameterUnit::Plain;  // the unit the app shows findings in
      EXPECT_TRUE(declared_unit(base, field, &unit)) << field;
      EXPECT_EQ(unit, q.unit) << field;
      for (double v : {q.max * 1.5 + 1, q.min - 1}) {
        Scene s = base;
        q.set(at(s), v);
        EXPECT_EQ(q.get(at(s)), v) << field;
        EXPECT_EQ(findings(s, field, q.range_problem(v)), 1) << field << " = " << v;
      }
      EXPECT_EQ(q.range_problem(q.min).empty(), q.min_inclusive) << field;
      ++checked;
    }
  };
  for (int k = 0; k < 3; ++k)
    check(object_parameters(base.objects[k].kind),
          [k](Scene& s) -> Object& { return s.objects[k]; }, "objects[" + std::to_string(k) + "]");
  check(rect_zone_parameters(), [](Scene& s) -> ForbiddenZone& { return s.zones[0]; },
        "forbidden_zones[0]");
  check(electrode_parameters(), [](Scene& s) -> Electrode& { return s.electrodes.bars[2]; },
        "electrodes.bars[2]");
  check(waste_parameters(), [](Scene& s) -> WasteZone& { return *s.waste; }, "waste_zone");
  check(stroke_parameters(), [](Scene& s) -> InkStroke& { return s.strokes[0]; },
        "ink_strokes[0]");
  EXPECT_EQ(checked, 7 + 7 + 8 + 5 + 6 + 4 + 1);
  ParameterUnit unit;
  EXPECT_TRUE(declared_unit(base, "ink.width", &unit));
  EXPECT_EQ(unit, ParameterUnit::Length);
  for (const char* undeclared : {"workspace.resolution", "objects[9].z", "objects[0].pose",
                                 "ink_strokes[0].points[1]", "objects[x].z", "robot.yaw"})
    EXPECT_FALSE(declared_unit(base, undeclared, &unit)) << undeclared;
  // A ramp's total length follows its deck and slopes.
  Scene s = base;
  for (const auto& q : object_parameters(ObjectKind::Ramp))
    if (std::string(q.key) == "slope_length") q.set(s.objects[2], 0.03);
  EXPECT_DOUBLE_EQ(s.objects[2].size.x, 0.05 + 2 * 0.03);
}

TEST(SceneIo, MinimalSceneGetsDefaults) {
  const Scene s = parse_scene(minimal(), "t.json");
  EXPECT_DOUBLE_EQ(s.workspace.size_x, 0.80);
  EXPECT_DOUBLE_EQ(s.workspace.size_y, 0.60);
  ASSERT_EQ(s.electrodes.bars.size(), 4u);
  EXPECT_FALSE(s.electrodes.inverted);
  EXPECT_DOUBLE_EQ(s.reward.mu, 1.0);
  EXPECT_DOUBLE_EQ(s.reward.weight_a, 0.5);
  EXPECT_DOUBLE_EQ(s.ink.sheet_resistance, 2.0);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_DOUBLE_EQ(s.objects[1].size.x, 0.05 + 2 * 0.045);
  EXPECT_EQ(s.episode_steps(), 2);
  EXPECT_DOUBLE_EQ(s.robot.grasp_reach_min, 0.19);
  EXPECT_DOUBLE_EQ(s.robot.grasp_reach_max, 0.70);
  // A given grasp reach is read, and within_grasp_reach measures from the base axis.
  const Scene r = parse_scene(
      with(minimal(), R"("objects")", R"("robot": {"grasp_reach": [0.25, 0.6]}, "objects")"), "r.json");
  EXPECT_DOUBLE_EQ(r.robot.grasp_reach_min, 0.25);
  EXPECT_DOUBLE_EQ(r.robot.grasp_reach_max, 0.6);
  EXPECT_FALSE(within_grasp_reach(r.robot, {0.40, 0.14}));  // 0.24 m from (0.40, -0.10)
  EXPECT_TRUE(within_grasp_reach(r.robot, {0.40, 0.16}));
  EXPECT_FALSE(within_grasp_reach(r.robot, {0.40, 0.51}));
  EXPECT_NE(serialize_scene(r).find("\"grasp_reach\": [\n      0.25,"), std::string::npos);
}

TEST(SceneIo, RoundTripIsStableAndKeepsUnknownFields) {
  std::string text =
      with(minimal(), R"("format": "inkstudio-scene",)",
           R"("format": "inkstudio-scene", "lab_notes": {"who": "ana", "n": [1, 2]},)");
  text = with(text, R"("id": "box",)", R"("id": "box", "rfid": "04:A2",)");
  const Scene s = parse_scene(text, "t.json");
  const std::string once = serialize_scene(s);
  EXPECT_NE(once.find("\"lab_notes\""), std::string::npos);
  EXPECT_NE(once.find("\"rfid\": \"04:A2\""), std::string::npos);
  const Scene again = parse_scene(once, "t2.json");
  EXPECT_EQ(serialize_scene(again), once);
  EXPECT_DOUBLE_EQ(again.objects[0].pose.yaw, 0.5);
}

TEST(SceneIo, ShippedScenesLoadAndRoundTrip) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(INK_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    const Scene s = load_scene(entry.path().string());
    EXPECT_EQ(serialize_scene(parse_scene(serialize_scene(s), "x")), serialize_scene(s))
        << entry.path();
    ++n;
  }
  EXPECT_EQ(n, 8);  // seven tasks + the real-world layout
}

TEST(SceneIo, StructuralErrorsNameFileFieldAndReason) {
  expect_error(with(minimal(), R"("version": 1)", R"("version": 2)"), "version",
               "unsupported version 2");
  expect_error(with(minimal(), R"("inkstudio-scene")", R"("other")"), "format",
               "expected \"inkstudio-scene\"");
  expect_error(with(minimal(), R"("kind": "cuboid")", R"("kind": "sphere")"), "objects[0].kind",
               "unknown kind \"sphere\"");
  expect_error(with(minimal(), R"("size": [0.05, 0.06, 0.04])", R"("size": [0.05, "big", 0.04])"),
               "objects[0].size[1]", "expected a number");
  expect_error(with(minimal(), R"("size": [0.05, 0.06, 0.04])", R"("size": [0.05, 0.06])"),
               "objects[0].size", "expected an array of 3 numbers");
  expect_error(with(minimal(), R"("width": 0.06,)", ""), "objects[1].width",
               "required field is missing");
  expect_error(R"({"format": "inkstudio-scene"})", "version", "required field is missing");
  expect_error("[1, 2]", "json", "expected an object");
}

TEST(SceneIo, AScenesThatFailsOnlyValidationOpensForRepair) {
  // A negative size and an object off the table: parse_scene refuses, the repair parse gives
  // the scene as written, and validate_scene lists exactly those problems.
  const std::string bad =
      with(with(minimal(), R"("size": [0.05, 0.06, 0.04])", R"("size": [0.05, -0.06, 0.04])"),
           R"("pose": {"x": 0.2, "y": 0.1})", R"("pose": {"x": 0.9, "y": 0.1})");
  EXPECT_FALSE(errors_of(bad).empty());
  const Scene s = parse_scene_for_repair(bad, "t.json");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_DOUBLE_EQ(s.objects[0].size.y, -0.06);
  EXPECT_DOUBLE_EQ(s.objects[1].pose.x, 0.9);
  const auto issues = validate_scene(s);
  std::set<std::string> fields;
  for (const auto& i : issues)
    if (i.severity == SceneIssue::Severity::Error) fields.insert(i.field);
  EXPECT_TRUE(fields.count("objects[0].size[1]"));
  EXPECT_TRUE(fields.count("objects[1].pose"));
  // What cannot be read is still refused, and so is a scene past the limits.
  EXPECT_THROW(parse_scene_for_repair(with(minimal(), R"("kind": "cuboid")", R"("kind": "cone")"),
                                      "t.json"),
               SceneError);
  EXPECT_THROW(parse_scene_for_repair("not json", "t.json"), SceneError);
  EXPECT_THROW(parse_scene_for_repair(with(minimal(), R"("objects")",
                                           R"("workspace": {"resolution": 0.00001}, "objects")"),
                                      "t.json"),
               SceneError);
}

TEST(SceneIo, SemanticErrors) {
  expect_error(with(minimal(), R"("size": [0.05, 0.06, 0.04])", R"("size": [0.05, 0, 0.04])"),
               "objects[0].size[1]", "must be > 0");
  expect_error(with(minimal(), R"("size": [0.05, 0.06, 0.04])", R"("size": [0.05, -0.06, 0.04])"),
               "objects[0].size[1]", "must be > 0");
  expect_error(with(minimal(), R"("x": 0.4, "y": 0.3)", R"("x": 0.79, "y": 0.3)"),
               "objects[0].pose", "outside the workspace");
  expect_error(with(minimal(), R"("id": "r")", R"("id": "box")"), "objects[1].id", "duplicate id");
  expect_error(with(minimal(), R"("objects")", R"("reward": {"mu": 0}, "objects")"), "reward.mu",
               "must be > 0");
  expect_error(with(minimal(), R"("objects")", R"("planner": {"min_slope": 0.6}, "objects")"),
               "planner.max_slope", "greater than planner.min_slope");
  expect_error(
      with(minimal(), R"("objects")", R"("robot": {"grasp_reach": [0.5, 0.4]}, "objects")"),
      "robot.grasp_reach[1]", "greater than robot.grasp_reach[0]");
  expect_error(
      with(minimal(), R"("objects")", R"("robot": {"grasp_reach": [0.2, 0.95]}, "objects")"),
      "robot.grasp_reach[1]", "must not exceed robot.reach");
  expect_error(with(minimal(), R"("objects")", R"("robot": {"grasp_reach": [0.2]}, "objects")"),
               "robot.grasp_reach", "");
  expect_error(with(minimal(), R"("objects")", R"("task": {"name": "juggle"}, "objects")"),
               "task.name", "unknown task");
  expect_error(
      with(
          minimal(), R"("objects")",
          R"("task": {"oracle": [{"object": "ghost", "place": {"x": 0.1, "y": 0.1}}]}, "objects")"),
      "task.oracle[0].object", "no object with id \"ghost\"");
  expect_error(
      with(
          minimal(), R"("objects")",
          R"("forbidden_zones": [{"shape": "polygon", "points": [[0.1, 0.1], [0.2, 0.1]]}], "objects")"),
      "forbidden_zones[0].points", "at least 3 points");
  expect_error(with(minimal(), R"("objects")",
                    R"("waste_zone": {"min": [0.3, 0.3], "max": [0.2, 0.5]}, "objects")"),
               "waste_zone", "min must be below max");
  expect_error(
      with(minimal(), R"("objects")",
           R"("ink_strokes": [{"circuit": "C", "points": [[0.1, 0.1], [0.2, 0.1]]}], "objects")"),
      "ink_strokes[0].circuit", "unknown circuit");
}

TEST(SceneIo, ElectrodeErrors) {
  Scene s = make_empty_scene(false);
  s.electrodes.bars[1].center = s.electrodes.bars[0].center;  // robot- on top of robot+
  bool overlap = false;
  for (const auto& i : validate_scene(s))
    overlap = overlap ||
              (i.field == "electrodes.bars[1]" && i.reason.find("overlaps") != std::string::npos);
  EXPECT_TRUE(overlap);

  Scene inv = make_empty_scene(true);
  inv.electrodes.inverted = false;  // geometry crosses, flag says it does not
  bool flag = false;
  for (const auto& i : validate_scene(inv)) flag = flag || i.field == "electrodes.inverted";
  EXPECT_TRUE(flag);
  EXPECT_TRUE(validate_scene(make_empty_scene(true)).empty());

  Scene dup = make_empty_scene(false);
  dup.electrodes.bars[3].polarity = Polarity::Positive;
  dup.electrodes.bars[3].center.y = 0.5;
  bool second = false;
  for (const auto& i : validate_scene(dup))
    second = second || i.reason.find("second power+") != std::string::npos;
  EXPECT_TRUE(second);
}

TEST(SceneIo, WarningsDoNotFailTheLoad) {
  std::vector<SceneIssue> warnings;
  const Scene s =
      parse_scene(with(minimal(), R"("height": 0.012)", R"("height": 0.004)"), "t.json", &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].field, "objects[1].height");
  EXPECT_NE(warnings[0].reason.find("insulation"), std::string::npos);
  EXPECT_EQ(s.objects.size(), 2u);
}

TEST(SceneIo, AnOraclePickWithoutRoomForTheFingersIsAWarning) {
  // A 31 mm box 22 mm beside a 46 mm one, across the fingers' direction: taking the low one
  // first puts a fingertip on the tall one.
  Scene s = make_empty_scene(false);
  Object low;
  low.kind = ObjectKind::Cuboid;
  low.size = {0.05, 0.13, 0.031};
  low.pose = {0.40, 0.30, 0.0};
  Object tall = low;
  low.id = "low";
  tall.id = "tall";
  tall.pose.x = 0.40 + 0.072;
  tall.size.z = 0.046;
  s.objects = {low, tall};
  s.task.oracle = {{"low", {0.16, 0.535, 0}}, {"tall", {0.32, 0.535, 0}}};
  std::vector<SceneIssue> found;
  for (const SceneIssue& i : validate_scene(s))
    if (i.field.rfind("task.oracle", 0) == 0) found.push_back(i);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].severity, SceneIssue::Severity::Warning);
  EXPECT_EQ(found[0].field, "task.oracle[0].object");
  EXPECT_NE(found[0].reason.find("lands on \"tall\""), std::string::npos) << found[0].reason;
  EXPECT_NE(found[0].reason.find("8 mm"), std::string::npos) << found[0].reason;
  // The tall one first: its fingertip lands on the low one's top, 15 mm lower; then the low
  // one stands alone.
  std::swap(s.task.oracle[0], s.task.oracle[1]);
  for (const SceneIssue& i : validate_scene(s))
    EXPECT_NE(i.field.rfind("task.oracle", 0), 0u) << i.field << ": " << i.reason;
}

TEST(SceneIo, HostileFilesGiveErrorsNotCrashes) {
  const std::string full = minimal();
  for (std::size_t cut : {std::size_t(0), std::size_t(1), full.size() / 3, full.size() - 1}) {
    const auto errs = errors_of(full.substr(0, cut));
    ASSERT_FALSE(errs.empty());
    EXPECT_EQ(errs[0].field, "json");
  }
  EXPECT_NE(errors_of(std::string(100000, '[') + std::string(100000, ']'))[0].reason.find(
                "nested deeper"),
            std::string::npos);
  EXPECT_EQ(errors_of("{\"a\": NaN}")[0].field, "json");
  expect_error(with(minimal(), "0.4, \"y\"", "1e999, \"y\""), "json", "number overflow");

  // A 100 MB file is refused by size before it is read into memory.
  const fs::path big =
      fs::temp_directory_path() / (std::to_string(::getpid()) + "_" + "inkstudio_huge_scene.json");
  {
    std::ofstream f(big, std::ios::binary);
    f.seekp(100u << 20);
    f.put(' ');
  }
  try {
    load_scene(big.string());
    ADD_FAILURE() << "huge file accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than"), std::string::npos);
    EXPECT_EQ(std::string(e.what()).rfind(big.string(), 0), 0u);
  }
  fs::remove(big);
  try {
    load_scene("/nonexistent/dir/scene.json");
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scene.json: cannot open"),
              std::string::npos);
  }
}

TEST(SceneIo, SaveIsAtomicAndLeavesNoTemporaries) {
  const fs::path dir =
      fs::temp_directory_path() / (std::to_string(::getpid()) + "_" + "inkstudio_save_test");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path p = dir / "s.json";
  Scene s = parse_scene(minimal(), "t.json");
  save_scene(s, p.string());
  s.objects[0].pose.x = 0.5;
  save_scene(s, p.string());
  EXPECT_DOUBLE_EQ(load_scene(p.string()).objects[0].pose.x, 0.5);
  int files = 0;
  for (auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  // Writing into a folder that does not exist fails cleanly and names the path.
  try {
    save_scene(s, (dir / "missing" / "s.json").string());
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing/s.json"), std::string::npos);
  }
  EXPECT_DOUBLE_EQ(load_scene(p.string()).objects[0].pose.x, 0.5);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ink

namespace ink {
namespace {

TEST(SceneIoLimits, AbsurdSizesAndCountsAreErrorsNotHangs) {
  // Many keys in one object: refused while parsing (ordered objects would take quadratic time).
  std::string keys = R"({"format": "inkstudio-scene", "version": 1, "junk": {)";
  for (int i = 0; i < 200000; ++i) keys += (i ? ",\"k" : "\"k") + std::to_string(i) + "\": 0";
  keys += "}}";
  expect_error(keys, "json", "more than 1000 keys");
  // Five bars, a 2000-point polygon, 2000 objects: counted before any per-item work.
  Scene s = make_empty_scene(false);
  s.electrodes.bars.push_back(s.electrodes.bars[0]);
  EXPECT_EQ(validate_scene(s).at(0).field, "electrodes.bars");
  Scene z = make_empty_scene(false);
  ForbiddenZone poly;
  poly.shape = ZoneShape::Polygon;
  for (int i = 0; i < 2000; ++i)
    poly.points.push_back({0.4 + 0.1 * std::cos(i * 0.00314), 0.3 + 0.1 * std::sin(i * 0.00314)});
  z.zones = {poly};
  EXPECT_EQ(validate_scene(z).at(0).field, "forbidden_zones[0].points");
  Scene many = make_empty_scene(false);
  Object o;
  o.pose = {0.4, 0.3, 0};
  for (int i = 0; i < 2000; ++i) {
    o.id = "o" + std::to_string(i);
    many.objects.push_back(o);
  }
  EXPECT_EQ(validate_scene(many).at(0).field, "objects");

  auto field_error = [](Scene sc, const std::string& field) {
    bool found = false;
    for (const auto& i : validate_scene(sc)) found = found || i.field == field;
    return found;
  };
  Scene w = make_empty_scene(false);
  w.ink.width = 1e300;
  EXPECT_TRUE(field_error(w, "ink.width"));
  w = make_empty_scene(false);
  w.planner.clearance_margin = 5;
  EXPECT_TRUE(field_error(w, "planner.clearance_margin"));
  w = make_empty_scene(false);
  w.workspace.size_x = 1e7;
  EXPECT_TRUE(field_error(w, "workspace.size[0]"));
  w = make_empty_scene(false);
  w.workspace.resolution = 0.3;
  EXPECT_TRUE(field_error(w, "workspace.resolution"));  // fewer than 16 pixels
  w = make_empty_scene(false);
  w.electrodes.bars[0].width = 0.003;  // under 2 pixels
  EXPECT_TRUE(field_error(w, "electrodes.bars[0]"));
  expect_error(with(minimal(), R"("objects")", R"("task": {"steps": 1e12}, "objects")"),
               "task.steps", "expected an integer");
  expect_error(with(minimal(), R"("objects")", R"("task": {"steps": 100000}, "objects")"),
               "task.steps", "must be at most 10000");
}

TEST(SceneIoLimits, SeedsRoundTripExactlyAndUnknownFieldsSurviveInActionsAndPoses) {
  const std::string text = with(
      minimal(), R"("objects")",
      R"("task": {"seed": 18446744073709551615, "oracle": [{"object": "box", "why": "in the way",
                                   "place": {"x": 0.1, "y": 0.5, "yaw": 0, "frame": "table"}}]}, "objects")");
  std::string t2 = with(text, R"("pose": {"x": 0.4, "y": 0.3, "yaw": 0.5})",
                        R"("pose": {"x": 0.4, "y": 0.3, "yaw": 0.5, "tol": 0.01})");
  const Scene s = parse_scene(t2, "t.json");
  EXPECT_EQ(s.task.seed, 18446744073709551615ull);
  const std::string out = serialize_scene(s);
  const Scene back = parse_scene(out, "t2.json");
  EXPECT_EQ(back.task.seed, 18446744073709551615ull);
  EXPECT_NE(out.find("\"why\": \"in the way\""), std::string::npos);
  EXPECT_NE(out.find("\"frame\": \"table\""), std::string::npos);
  EXPECT_NE(out.find("\"tol\": 0.01"), std::string::npos);
  expect_error(with(minimal(), R"("objects")", R"("task": {"seed": -3}, "objects")"), "task.seed",
               "non-negative");
  expect_error(with(minimal(), R"("objects")", R"("task": {"seed": 1.5}, "objects")"), "task.seed",
               "non-negative");
}

TEST(SceneIo, RefusesBytesAfterANulAndInvalidUtf8) {
  const std::string full = minimal();
  expect_error(full + std::string(1, '\0') + "{garbage", "json", "NUL byte at line");
  std::string bad = full;
  bad.insert(bad.rfind('}'), "\xFF");
  expect_error(bad, "json", "invalid UTF-8 (byte 0xFF)");
  // A PNG renamed .json is said not to be JSON text (not "nested deeper than 32 levels").
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + std::string(40, '[');
  expect_error(png, "json", "not a JSON text file (invalid UTF-8 (byte 0x89) at line 1, column 1)");
}

TEST(SceneIo, ErrorListIsCappedOneLinePerError) {
  std::string objs;
  for (int i = 0; i < 80; ++i)
    objs += std::string(i ? "," : "") + R"({"id": "o)" + std::to_string(i) +
            R"(", "kind": "cuboid", "pose": {"x": 0.4, "y": 0.3}, "size": [-1, 0.1, 0.1]})";
  const std::string text =
      R"({"format": "inkstudio-scene", "version": 1, "objects": [)" + objs + "]}";
  try {
    parse_scene(text, "t.json");
    FAIL();
  } catch (const SceneError& e) {
    const std::string w = e.what();
    EXPECT_EQ(static_cast<std::size_t>(std::count(w.begin(), w.end(), '\n')), kMaxListedIssues);
    EXPECT_NE(w.find("\nt.json:objects["), std::string::npos);
    EXPECT_NE(w.find(" more errors not listed (the first 50 are)"), std::string::npos)
        << w.substr(w.size() - 300);
  }
}

}  // namespace
}  // namespace ink
