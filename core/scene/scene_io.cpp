#include "core/scene/scene_io.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "core/scene/geometry2d.h"
#include "core/util/atomic_file.h"
#include "core/util/json_shape.h"
#include "core/util/json_text.h"

namespace ink {

using json = nlohmann::ordered_json;

namespace {

/// One composed line per error, at most kMaxListedIssues, then one line with the count left.
std::string join_issues(const std::string& file, const std::vector<SceneIssue>& issues) {
  std::string s;
  std::size_t listed = 0, more = 0;
  std::string more_field;
  for (const auto& i : issues) {
    if (i.severity != SceneIssue::Severity::Error) continue;
    if (listed == kMaxListedIssues) {
      if (more++ == 0) more_field = i.field;
      continue;
    }
    s += (listed++ ? "\n" : "") + Error::compose(file, i.field, i.reason);
  }
  if (more > 0)
    s += "\n" +
         Error::compose(file, more_field,
                        "and " + std::to_string(more) + " more error" + (more > 1 ? "s" : "") +
                            " not listed (the first " + std::to_string(kMaxListedIssues) + " are)");
  return s;
}

const SceneIssue* first_error(const std::vector<SceneIssue>& issues) {
  for (const auto& i : issues)
    if (i.severity == SceneIssue::Severity::Error) return &i;
  return nullptr;
}

std::string first_field(const std::vector<SceneIssue>& issues) {
  const SceneIssue* i = first_error(issues);
  return i ? i->field : "";
}

std::string first_reason(const std::vector<SceneIssue>& issues) {
  const SceneIssue* i = first_error(issues);
  return i ? i->reason : "";
}

/// Reads typed fields out of JSON while remembering the JSON path for messages.
/// Structural problems (wrong type, missing required field) are collected, not thrown, so
/// one pass reports everything.
class Reader {
 public:
  std::vector<SceneIssue> issues;

  void error(const std::string& path, const std::string& reason) {
    issues.push_back({SceneIssue::Severity::Error, path, reason});
  }

  bool is_object(const json& j, const std::string& path) {
    if (j.is_object()) return true;
    error(path, std::string("expected an object, got ") + j.type_name());
    return false;
  }

  /// Unknown keys of `j` as compact JSON text (empty when none).
  static std::string extras(const json& j, std::initializer_list<const char*> known) {
    json e = json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool k = false;
      for (const char* n : known) k = k || it.key() == n;
      if (!k) e[it.key()] = it.value();
    }
    return e.empty() ? std::string() : e.dump();
  }

  double number(const json& obj, const char* key, const std::string& path, double def,
                bool required = false) {
    auto it = obj.find(key);
    const std::string p = path.empty() ? key : path + "." + key;
    if (it == obj.end()) {
      if (required) error(p, "required field is missing");
      return def;
    }
    return as_number(*it, p, def);
  }

  double as_number(const json& v, const std::string& p, double def) {
    if (!v.is_number()) {
      error(p, std::string("expected a number, got ") + v.type_name());
      return def;
    }
    double d = v.get<double>();
    if (!std::isfinite(d)) {
      error(p, "must be a finite number");
      return def;
    }
    return d;
  }

  bool boolean(const json& obj, const char* key, const std::string& path, bool def) {
    auto it = obj.find(key);
    if (it == obj.end()) return def;
    if (!it->is_boolean()) {
      error(path + "." + key, std::string("expected true or false, got ") + it->type_name());
      return def;
    }
    return it->get<bool>();
  }

  std::string string(const json& obj, const char* key, const std::string& path,
                     const std::string& def, bool required = false) {
    auto it = obj.find(key);
    const std::string p = path.empty() ? key : path + "." + key;
    if (it == obj.end()) {
      if (required) error(p, "required field is missing");
      return def;
    }
    if (!it->is_string()) {
      error(p, std::string("expected a string, got ") + it->type_name());
      return def;
    }
    return it->get<std::string>();
  }

  /// Fixed-length array of numbers, e.g. [x, y] or [x, y, z] (z optional when allow_short).
  std::vector<double> numbers(const json& v, const std::string& p, std::size_t n,
                              std::size_t min_n) {
    std::vector<double> out;
    if (!v.is_array() || v.size() < min_n || v.size() > n) {
      error(p, "expected an array of " +
                   (min_n == n ? std::to_string(n)
                               : std::to_string(min_n) + " to " + std::to_string(n)) +
                   " numbers");
      return out;
    }
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(as_number(v[i], p + "[" + std::to_string(i) + "]", 0));
    return out;
  }

  Vec2 vec2(const json& obj, const char* key, const std::string& path, Vec2 def, bool required) {
    auto it = obj.find(key);
    const std::string p = path + "." + key;
    if (it == obj.end()) {
      if (required) error(p, "required field is missing");
      return def;
    }
    auto v = numbers(*it, p, 2, 2);
    return v.size() == 2 ? Vec2{v[0], v[1]} : def;
  }

  Color color(const json& obj, const std::string& path, Color def) {
    auto it = obj.find("color");
    if (it == obj.end()) return def;
    const std::string p = path + ".color";
    if (!it->is_array() || it->size() != 3) {
      error(p, "expected [r, g, b] with integers 0..255");
      return def;
    }
    Color c;
    std::uint8_t* ch[3] = {&c.r, &c.g, &c.b};
    for (int i = 0; i < 3; ++i) {
      const json& x = (*it)[i];
      if (!x.is_number_integer() || x.get<long long>() < 0 || x.get<long long>() > 255) {
        error(p + "[" + std::to_string(i) + "]", "expected an integer 0..255");
        return def;
      }
      *ch[i] = static_cast<std::uint8_t>(x.get<int>());
    }
    return c;
  }

  Pose2 pose(const json& obj, const char* key, const std::string& path,
             std::string* extra = nullptr) {
    Pose2 out;
    auto it = obj.find(key);
    const std::string p = path + "." + key;
    if (it == obj.end()) {
      error(p, "required field is missing");
      return out;
    }
    if (!is_object(*it, p)) return out;
    out.x = number(*it, "x", p, 0, true);
    out.y = number(*it, "y", p, 0, true);
    out.yaw = number(*it, "yaw", p, 0);
    if (extra) *extra = extras(*it, {"x", "y", "yaw"});
    return out;
  }

  /// A whole number in [lo, hi] (rejects fractions and values a double cannot hold exactly).
  long long integer(const json& obj, const char* key, const std::string& path, long long def,
                    long long lo, long long hi) {
    auto it = obj.find(key);
    const std::string p = path + "." + key;
    if (it == obj.end()) return def;
    if (!it->is_number_integer()) {
      error(p, "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
      return def;
    }
    if (it->is_number_unsigned() &&
        it->get<unsigned long long>() > static_cast<unsigned long long>(hi)) {
      error(p, "must be at most " + std::to_string(hi));
      return def;
    }
    const long long v = it->get<long long>();
    if (v < lo || v > hi) {
      error(p, "must be from " + std::to_string(lo) + " to " + std::to_string(hi));
      return def;
    }
    return v;
  }
};

Side parse_side(Reader& r, const std::string& s, const std::string& p) {
  if (s == "robot") return Side::Robot;
  if (s == "power") return Side::Power;
  r.error(p, "unknown side \"" + s + "\" (expected robot or power)");
  return Side::Robot;
}

Polarity parse_polarity(Reader& r, const std::string& s, const std::string& p) {
  if (s == "+" || s == "positive") return Polarity::Positive;
  if (s == "-" || s == "negative") return Polarity::Negative;
  r.error(p, "unknown polarity \"" + s + "\" (expected + or -)");
  return Polarity::Positive;
}

Electrode parse_electrode(Reader& r, const json& j, const std::string& p) {
  Electrode e;
  if (!r.is_object(j, p)) return e;
  e.side = parse_side(r, r.string(j, "side", p, "robot", true), p + ".side");
  e.polarity = parse_polarity(r, r.string(j, "polarity", p, "+", true), p + ".polarity");
  e.center = r.vec2(j, "center", p, {}, true);
  e.yaw = r.number(j, "yaw", p, 0);
  e.length = r.number(j, "length", p, e.length);
  e.width = r.number(j, "width", p, e.width);
  e.thickness = r.number(j, "thickness", p, e.thickness);
  e.color = r.color(j, p, e.color);
  e.extra = Reader::extras(
      j, {"side", "polarity", "center", "yaw", "length", "width", "thickness", "color"});
  return e;
}

Object parse_object(Reader& r, const json& j, const std::string& p) {
  Object o;
  if (!r.is_object(j, p)) return o;
  o.id = r.string(j, "id", p, "", true);
  const std::string kind = r.string(j, "kind", p, "cuboid", true);
  if (kind == "cuboid")
    o.kind = ObjectKind::Cuboid;
  else if (kind == "prism")
    o.kind = ObjectKind::Prism;
  else if (kind == "ramp")
    o.kind = ObjectKind::Ramp;
  else
    r.error(p + ".kind", "unknown kind \"" + kind + "\" (expected cuboid, prism or ramp)");
  o.pose = r.pose(j, "pose", p, &o.pose_extra);
  o.z = r.number(j, "z", p, 0);
  o.movable = r.boolean(j, "movable", p, true);
  o.color = r.color(j, p, o.kind == ObjectKind::Ramp ? Color{230, 200, 60} : Color{200, 60, 60});
  if (o.kind == ObjectKind::Ramp) {
    o.size.y = r.number(j, "width", p, 0, true);
    o.size.z = r.number(j, "height", p, 0, true);
    o.deck_length = r.number(j, "deck_length", p, 0, true);
    o.slope_length = r.number(j, "slope_length", p, 0, true);
    o.size.x = o.deck_length + 2 * o.slope_length;
    o.extra = Reader::extras(j, {"id", "kind", "pose", "z", "movable", "color", "width", "height",
                                 "deck_length", "slope_length"});
  } else {
    auto it = j.find("size");
    if (it == j.end())
      r.error(p + ".size", "required field is missing");
    else {
      auto v = r.numbers(*it, p + ".size", 3, 3);
      if (v.size() == 3) o.size = {v[0], v[1], v[2]};
    }
    o.extra = Reader::extras(j, {"id", "kind", "pose", "z", "movable", "color", "size"});
  }
  return o;
}

ForbiddenZone parse_zone(Reader& r, const json& j, const std::string& p) {
  ForbiddenZone z;
  if (!r.is_object(j, p)) return z;
  z.id = r.string(j, "id", p, "");
  const std::string shape = r.string(j, "shape", p, "rect");
  z.color = r.color(j, p, z.color);
  if (shape == "rect") {
    z.shape = ZoneShape::Rect;
    Vec2 c = r.vec2(j, "center", p, {}, true);
    z.center = {c.x, c.y, r.number(j, "yaw", p, 0)};
    z.size = r.vec2(j, "size", p, {}, true);
    z.extra = Reader::extras(j, {"id", "shape", "color", "center", "yaw", "size"});
  } else if (shape == "polygon") {
    z.shape = ZoneShape::Polygon;
    auto it = j.find("points");
    if (it == j.end() || !it->is_array()) {
      r.error(p + ".points", "expected an array of [x, y] points");
    } else if (it->size() > kMaxPolygonPoints) {
      r.error(p + ".points", "more than " + std::to_string(kMaxPolygonPoints) + " entries (" +
                                 std::to_string(it->size()) + ")");
    } else {
      for (std::size_t i = 0; i < it->size(); ++i) {
        auto v = r.numbers((*it)[i], p + ".points[" + std::to_string(i) + "]", 2, 2);
        if (v.size() == 2) z.points.push_back({v[0], v[1]});
      }
    }
    z.extra = Reader::extras(j, {"id", "shape", "color", "points"});
  } else {
    r.error(p + ".shape", "unknown shape \"" + shape + "\" (expected rect or polygon)");
  }
  return z;
}

InkStroke parse_stroke(Reader& r, const json& j, const std::string& p) {
  InkStroke s;
  if (!r.is_object(j, p)) return s;
  const std::string c = r.string(j, "circuit", p, "A", true);
  if (c == "A")
    s.circuit = CircuitId::A;
  else if (c == "B")
    s.circuit = CircuitId::B;
  else
    r.error(p + ".circuit", "unknown circuit \"" + c + "\" (expected A or B)");
  s.width = r.number(j, "width", p, s.width);
  auto it = j.find("points");
  if (it == j.end() || !it->is_array()) {
    r.error(p + ".points", "expected an array of [x, y, z] points");
  } else if (it->size() > kMaxStrokePoints) {
    r.error(p + ".points", "more than " + std::to_string(kMaxStrokePoints) + " entries (" +
                               std::to_string(it->size()) + ")");
  } else {
    for (std::size_t i = 0; i < it->size(); ++i) {
      auto v = r.numbers((*it)[i], p + ".points[" + std::to_string(i) + "]", 3, 2);
      if (v.size() >= 2) s.points.push_back({v[0], v[1], v.size() == 3 ? v[2] : 0.0});
    }
  }
  s.extra = Reader::extras(j, {"circuit", "width", "points"});
  return s;
}

template <class T, class F>
void parse_array(Reader& r, const json& root, const char* key, std::vector<T>& out, F f) {
  auto it = root.find(key);
  if (it == root.end()) return;
  if (!it->is_array()) {
    r.error(key, std::string("expected an array, got ") + it->type_name());
    return;
  }
  if (it->size() > kMaxItems) {
    r.error(key, "more than " + std::to_string(kMaxItems) + " entries (" +
                     std::to_string(it->size()) + ")");
    return;
  }
  for (std::size_t i = 0; i < it->size(); ++i)
    out.push_back(f(r, (*it)[i], std::string(key) + "[" + std::to_string(i) + "]"));
}

const json* section(Reader& r, const json& root, const char* key) {
  auto it = root.find(key);
  if (it == root.end()) return nullptr;
  if (!r.is_object(*it, key)) return nullptr;
  return &*it;
}

}  // namespace

SceneError::SceneError(const std::string& file, std::vector<SceneIssue> issues)
    : Error(file, first_field(issues), first_reason(issues), join_issues(file, issues)),
      issues_(std::move(issues)) {}

const std::vector<std::string>& paper_task_names() {
  static const std::vector<std::string> names = {"remove-obstacle",
                                                 "remove-obstacles",
                                                 "bridge-forbidden-zone",
                                                 "bridge-forbidden-zones",
                                                 "draw-above-circuit",
                                                 "remove-obstacle+bridge-forbidden-zone",
                                                 "all-in-one"};
  return names;
}

Scene parse_scene_for_repair(const std::string& text, const std::string& file) {
  if (text.size() > kMaxSceneBytes)
    throw SceneError(file, {{SceneIssue::Severity::Error, "",
                             "file larger than " + std::to_string(kMaxSceneBytes) + " bytes"}});
  // A binary file (a PNG renamed .json) is said to be one, before its bytes are read as JSON.
  if (const std::string bad = utf8_problem(text); !bad.empty())
    throw SceneError(file, {{SceneIssue::Severity::Error, "json",
                             "not a JSON text file (" + bad + ")"}});
  const JsonShape shape = scan_json_shape(text);
  if (shape.depth > kMaxJsonDepth)
    throw SceneError(file,
                     {{SceneIssue::Severity::Error, "json",
                       "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels"}});
  if (shape.keys > kMaxJsonKeys)
    throw SceneError(file,
                     {{SceneIssue::Severity::Error, "json",
                       "a JSON object has more than " + std::to_string(kMaxJsonKeys) + " keys"}});
  json root;
  const std::string bad = parse_json_text(text, &root);
  if (!bad.empty()) throw SceneError(file, {{SceneIssue::Severity::Error, "json", bad}});
  Reader r;
  Scene s;
  if (!r.is_object(root, "json")) throw SceneError(file, r.issues);

  const std::string format = r.string(root, "format", "", "", true);
  if (!format.empty() && format != Scene::kFormat)
    r.error("format", "expected \"" + std::string(Scene::kFormat) + "\", got \"" + format + "\"");
  auto vit = root.find("version");
  if (vit == root.end())
    r.error("version", "required field is missing");
  else if (!vit->is_number_integer())
    r.error("version", "expected an integer");
  else if (vit->get<long long>() != Scene::kVersion)
    r.error("version", "unsupported version " + std::to_string(vit->get<long long>()) +
                           " (this build reads version " + std::to_string(Scene::kVersion) + ")");
  if (!r.issues.empty()) throw SceneError(file, r.issues);

  s.name = r.string(root, "name", "", "");
  s.description = r.string(root, "description", "", "");
  if (const json* w = section(r, root, "workspace")) {
    Vec2 sz = r.vec2(*w, "size", "workspace", {s.workspace.size_x, s.workspace.size_y}, false);
    s.workspace.size_x = sz.x;
    s.workspace.size_y = sz.y;
    s.workspace.resolution = r.number(*w, "resolution", "workspace", s.workspace.resolution);
    s.workspace.extra = Reader::extras(*w, {"size", "resolution"});
  }
  if (const json* e = section(r, root, "electrodes")) {
    s.electrodes.inverted = r.boolean(*e, "inverted", "electrodes", false);
    auto it = e->find("bars");
    if (it != e->end()) {
      if (!it->is_array())
        r.error("electrodes.bars", "expected an array of four bars");
      else if (it->size() != 4)
        r.error("electrodes.bars", "expected exactly 4 bars, got " + std::to_string(it->size()));
      else
        for (std::size_t i = 0; i < it->size(); ++i)
          s.electrodes.bars.push_back(
              parse_electrode(r, (*it)[i], "electrodes.bars[" + std::to_string(i) + "]"));
    } else {
      s.electrodes.bars = default_electrodes(s.workspace, s.electrodes.inverted);
    }
    s.electrodes.extra = Reader::extras(*e, {"inverted", "bars"});
  } else {
    s.electrodes.bars = default_electrodes(s.workspace, false);
  }
  parse_array(r, root, "objects", s.objects, parse_object);
  parse_array(r, root, "forbidden_zones", s.zones, parse_zone);
  parse_array(r, root, "ink_strokes", s.strokes, parse_stroke);
  if (const json* w = section(r, root, "waste_zone")) {
    WasteZone wz;
    wz.min = r.vec2(*w, "min", "waste_zone", {}, true);
    wz.max = r.vec2(*w, "max", "waste_zone", {}, true);
    wz.color = r.color(*w, "waste_zone", wz.color);
    wz.extra = Reader::extras(*w, {"min", "max", "color"});
    s.waste = wz;
  }
  if (const json* t = section(r, root, "task")) {
    s.task.name = r.string(*t, "name", "task", "");
    auto sit = t->find("seed");
    if (sit != t->end()) {
      if (sit->is_number_unsigned())
        s.task.seed = sit->get<std::uint64_t>();
      else if (sit->is_number_integer() && sit->get<long long>() >= 0)
        s.task.seed = static_cast<std::uint64_t>(sit->get<long long>());
      else
        r.error("task.seed", "expected a non-negative integer below 2^64");
    }
    s.task.steps = static_cast<int>(r.integer(*t, "steps", "task", -1, -1, 10000));
    auto it = t->find("oracle");
    if (it != t->end()) {
      if (!it->is_array())
        r.error("task.oracle", "expected an array of actions");
      else if (it->size() > kMaxItems)
        r.error("task.oracle", "more than " + std::to_string(kMaxItems) + " entries");
      else
        for (std::size_t i = 0; i < it->size(); ++i) {
          const std::string p = "task.oracle[" + std::to_string(i) + "]";
          if (!r.is_object((*it)[i], p)) continue;
          OracleAction a;
          a.object = r.string((*it)[i], "object", p, "", true);
          a.place = r.pose((*it)[i], "place", p, &a.place_extra);
          a.extra = Reader::extras((*it)[i], {"object", "place"});
          s.task.oracle.push_back(a);
        }
    }
    s.task.extra = Reader::extras(*t, {"name", "seed", "steps", "oracle"});
  }
  if (const json* j = section(r, root, "reward")) {
    s.reward.mu = r.number(*j, "mu", "reward", s.reward.mu);
    s.reward.weight_a = r.number(*j, "weight_a", "reward", s.reward.weight_a);
    s.reward.weight_b = r.number(*j, "weight_b", "reward", s.reward.weight_b);
    s.reward.extra = Reader::extras(*j, {"mu", "weight_a", "weight_b"});
  }
  if (const json* j = section(r, root, "ink")) {
    s.ink.width = r.number(*j, "width", "ink", s.ink.width);
    s.ink.sheet_resistance = r.number(*j, "sheet_resistance", "ink", s.ink.sheet_resistance);
    s.ink.wet_thickness = r.number(*j, "wet_thickness", "ink", s.ink.wet_thickness);
    s.ink.extra = Reader::extras(*j, {"width", "sheet_resistance", "wet_thickness"});
  }
  if (const json* j = section(r, root, "planner")) {
    PlannerParams& pp = s.planner;
    pp.min_slope = r.number(*j, "min_slope", "planner", pp.min_slope);
    pp.max_slope = r.number(*j, "max_slope", "planner", pp.max_slope);
    pp.clearance_margin = r.number(*j, "clearance_margin", "planner", pp.clearance_margin);
    pp.insulation_height = r.number(*j, "insulation_height", "planner", pp.insulation_height);
    pp.groove_spacing = r.number(*j, "groove_spacing", "planner", pp.groove_spacing);
    pp.extra = Reader::extras(
        *j, {"min_slope", "max_slope", "clearance_margin", "insulation_height", "groove_spacing"});
  }
  if (const json* j = section(r, root, "robot")) {
    auto it = j->find("base");
    if (it != j->end()) {
      auto v = r.numbers(*it, "robot.base", 3, 3);
      if (v.size() == 3) s.robot.base = {v[0], v[1], v[2]};
    }
    s.robot.yaw = r.number(*j, "yaw", "robot", s.robot.yaw);
    s.robot.reach = r.number(*j, "reach", "robot", s.robot.reach);
    it = j->find("grasp_reach");
    if (it != j->end()) {
      auto v = r.numbers(*it, "robot.grasp_reach", 2, 2);
      if (v.size() == 2) {
        s.robot.grasp_reach_min = v[0];
        s.robot.grasp_reach_max = v[1];
      }
    }
    s.robot.extra = Reader::extras(*j, {"base", "yaw", "reach", "grasp_reach"});
  }
  s.extra = Reader::extras(root, {"format", "version", "name", "description", "workspace",
                                  "electrodes", "objects", "forbidden_zones", "waste_zone",
                                  "ink_strokes", "task", "reward", "ink", "planner", "robot"});
  if (!r.issues.empty()) throw SceneError(file, r.issues);
  // The limits hold even for a scene opened to be repaired (nothing may make the app crawl).
  if (auto limits = scene_limit_issues(s); !limits.empty()) throw SceneError(file, limits);
  return s;
}

Scene parse_scene(const std::string& text, const std::string& file,
                  std::vector<SceneIssue>* warnings) {
  Scene s = parse_scene_for_repair(text, file);
  auto issues = validate_scene(s);
  std::vector<SceneIssue> errors;
  for (auto& i : issues) {
    if (i.severity == SceneIssue::Severity::Error)
      errors.push_back(i);
    else if (warnings)
      warnings->push_back(i);
  }
  if (!errors.empty()) throw SceneError(file, errors);
  return s;
}

namespace {

std::string read_scene_text(const std::string& path) {
  try {
    return read_file(path, kMaxSceneBytes);
  } catch (const Error& e) {
    throw SceneError(path, {{SceneIssue::Severity::Error, "", e.reason()}});
  }
}

}  // namespace

Scene load_scene(const std::string& path, std::vector<SceneIssue>* warnings) {
  return parse_scene(read_scene_text(path), path, warnings);
}

Scene load_scene_for_repair(const std::string& path) {
  return parse_scene_for_repair(read_scene_text(path), path);
}

// ---------------------------------------------------------------------------------------
// Writing

namespace {

void merge_extra(json& j, const std::string& extra) {
  if (extra.empty()) return;
  json e = json::parse(extra, nullptr, false);
  if (!e.is_object()) return;
  for (auto it = e.begin(); it != e.end(); ++it)
    if (!j.contains(it.key())) j[it.key()] = it.value();
}

json color_json(Color c) {
  return json::array({c.r, c.g, c.b});
}
json pose_json(const Pose2& p) {
  return json{{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
}
json vec2_json(Vec2 v) {
  return json::array({v.x, v.y});
}

}  // namespace

std::string serialize_scene(const Scene& s) {
  json root;
  root["format"] = Scene::kFormat;
  root["version"] = Scene::kVersion;
  if (!s.name.empty()) root["name"] = s.name;
  if (!s.description.empty()) root["description"] = s.description;
  json w{{"size", json::array({s.workspace.size_x, s.workspace.size_y})},
         {"resolution", s.workspace.resolution}};
  merge_extra(w, s.workspace.extra);
  root["workspace"] = w;

  json bars = json::array();
  for (const auto& e : s.electrodes.bars) {
    json b{{"side", e.side == Side::Robot ? "robot" : "power"},
           {"polarity", e.polarity == Polarity::Positive ? "+" : "-"},
           {"center", vec2_json(e.center)},
           {"yaw", e.yaw},
           {"length", e.length},
           {"width", e.width},
           {"thickness", e.thickness},
           {"color", color_json(e.color)}};
    merge_extra(b, e.extra);
    bars.push_back(b);
  }
  json el{{"inverted", s.electrodes.inverted}, {"bars", bars}};
  merge_extra(el, s.electrodes.extra);
  root["electrodes"] = el;

  json objs = json::array();
  for (const auto& o : s.objects) {
    json pose = pose_json(o.pose);
    merge_extra(pose, o.pose_extra);
    json j{{"id", o.id}, {"kind", to_string(o.kind)}, {"pose", pose}};
    if (o.z != 0) j["z"] = o.z;
    if (o.kind == ObjectKind::Ramp) {
      j["width"] = o.size.y;
      j["height"] = o.size.z;
      j["deck_length"] = o.deck_length;
      j["slope_length"] = o.slope_length;
    } else {
      j["size"] = json::array({o.size.x, o.size.y, o.size.z});
    }
    j["movable"] = o.movable;
    j["color"] = color_json(o.color);
    merge_extra(j, o.extra);
    objs.push_back(j);
  }
  root["objects"] = objs;

  json zones = json::array();
  for (const auto& z : s.zones) {
    json j;
    if (!z.id.empty()) j["id"] = z.id;
    if (z.shape == ZoneShape::Rect) {
      j["shape"] = "rect";
      j["center"] = json::array({z.center.x, z.center.y});
      j["yaw"] = z.center.yaw;
      j["size"] = vec2_json(z.size);
    } else {
      j["shape"] = "polygon";
      json pts = json::array();
      for (Vec2 p : z.points) pts.push_back(vec2_json(p));
      j["points"] = pts;
    }
    j["color"] = color_json(z.color);
    merge_extra(j, z.extra);
    zones.push_back(j);
  }
  root["forbidden_zones"] = zones;
  if (s.waste) {
    json j{{"min", vec2_json(s.waste->min)},
           {"max", vec2_json(s.waste->max)},
           {"color", color_json(s.waste->color)}};
    merge_extra(j, s.waste->extra);
    root["waste_zone"] = j;
  }
  json strokes = json::array();
  for (const auto& k : s.strokes) {
    json pts = json::array();
    for (const Vec3& p : k.points) pts.push_back(json::array({p.x, p.y, p.z}));
    json j{{"circuit", to_string(k.circuit)}, {"width", k.width}, {"points", pts}};
    merge_extra(j, k.extra);
    strokes.push_back(j);
  }
  root["ink_strokes"] = strokes;

  json t;
  if (!s.task.name.empty()) t["name"] = s.task.name;
  t["seed"] = s.task.seed;
  t["steps"] = s.task.steps;
  if (!s.task.oracle.empty()) {
    json o = json::array();
    for (const auto& a : s.task.oracle) {
      json place = pose_json(a.place);
      merge_extra(place, a.place_extra);
      json act{{"object", a.object}, {"place", place}};
      merge_extra(act, a.extra);
      o.push_back(act);
    }
    t["oracle"] = o;
  }
  merge_extra(t, s.task.extra);
  root["task"] = t;
  json rw{{"mu", s.reward.mu}, {"weight_a", s.reward.weight_a}, {"weight_b", s.reward.weight_b}};
  merge_extra(rw, s.reward.extra);
  root["reward"] = rw;
  json ink{{"width", s.ink.width},
           {"sheet_resistance", s.ink.sheet_resistance},
           {"wet_thickness", s.ink.wet_thickness}};
  merge_extra(ink, s.ink.extra);
  root["ink"] = ink;
  const PlannerParams& pp = s.planner;
  json pl{{"min_slope", pp.min_slope},
          {"max_slope", pp.max_slope},
          {"clearance_margin", pp.clearance_margin},
          {"insulation_height", pp.insulation_height},
          {"groove_spacing", pp.groove_spacing}};
  merge_extra(pl, pp.extra);
  root["planner"] = pl;
  json rb{{"base", json::array({s.robot.base.x, s.robot.base.y, s.robot.base.z})},
          {"yaw", s.robot.yaw},
          {"reach", s.robot.reach},
          {"grasp_reach", json::array({s.robot.grasp_reach_min, s.robot.grasp_reach_max})}};
  merge_extra(rb, s.robot.extra);
  root["robot"] = rb;
  merge_extra(root, s.extra);
  return root.dump(2) + "\n";
}

void save_scene(const Scene& scene, const std::string& path) {
  write_file_atomic(path, serialize_scene(scene));
}

}  // namespace ink
