#include "core/util/version.h"
#include "core/program/plan_io.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/program/sha256.h"
#include "core/scene/scene_io.h"
#include "core/util/atomic_file.h"
#include "core/util/json_shape.h"
#include "core/util/json_text.h"

namespace ink {

using ojson = nlohmann::ordered_json;

namespace {

/// Reads typed fields; the first problem throws ink::Error with the JSON path.
struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& path, const std::string& reason) const {
    throw Error(file, path, reason);
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  const ojson& object(const ojson& j, const std::string& path) const {
    if (!j.is_object()) fail(path, std::string("expected an object, got ") + j.type_name());
    return j;
  }
  double number(const ojson& v, const std::string& path) const {
    if (!v.is_number()) fail(path, std::string("expected a number, got ") + v.type_name());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "must be a finite number");
    return d;
  }
  double number(const ojson& obj, const char* key, const std::string& path, double def,
                bool required = false) const {
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) fail(join(path, key), "required field is missing");
      return def;
    }
    return number(*it, join(path, key));
  }
  std::string string(const ojson& obj, const char* key, const std::string& path,
                     bool required = false) const {
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) fail(join(path, key), "required field is missing");
      return "";
    }
    if (!it->is_string())
      fail(join(path, key), std::string("expected a string, got ") + it->type_name());
    return it->get<std::string>();
  }
  Pose2 pose(const ojson& obj, const char* key, const std::string& path) const {
    auto it = obj.find(key);
    const std::string p = join(path, key);
    if (it == obj.end()) fail(p, "required field is missing");
    object(*it, p);
    return {number(*it, "x", p, 0, true), number(*it, "y", p, 0, true), number(*it, "yaw", p, 0)};
  }
  static std::string extras(const ojson& j, std::initializer_list<const char*> known) {
    ojson e = ojson::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool k = false;
      for (const char* n : known) k = k || it.key() == n;
      if (!k) e[it.key()] = it.value();
    }
    return e.empty() ? std::string() : e.dump();
  }
};

/// Refuses deep or key-heavy JSON before parsing (see core/util/json_shape.h).
void check_shape(const std::string& text, const std::string& file) {
  // A binary file (a PNG renamed .json) is said to be one, before its bytes are read as JSON.
  if (const std::string bad = utf8_problem(text); !bad.empty())
    throw Error(file, "json", "not a JSON text file (" + bad + ")");
  const JsonShape shape = scan_json_shape(text);
  if (shape.depth > kMaxPlanJsonDepth)
    throw Error(file, "json",
                "JSON nested deeper than " + std::to_string(kMaxPlanJsonDepth) + " levels");
  if (shape.keys > kMaxPlanJsonKeys)
    throw Error(file, "json",
                "a JSON object has more than " + std::to_string(kMaxPlanJsonKeys) + " keys");
}

void merge_extra(ojson& j, const std::string& extra) {
  if (extra.empty()) return;
  ojson e = ojson::parse(extra, nullptr, false);
  if (!e.is_object()) return;
  for (auto it = e.begin(); it != e.end(); ++it)
    if (!j.contains(it.key())) j[it.key()] = it.value();
}

ojson pose_json(const Pose2& p) {
  return ojson{{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
}

ojson to_json(const DrawingPlan& plan, bool with_approval) {
  ojson root;
  root["format"] = DrawingPlan::kFormat;
  root["version"] = DrawingPlan::kVersion;
  if (!plan.name.empty()) root["name"] = plan.name;
  root["travel_height"] = plan.travel_height;
  root["approach_speed"] = plan.approach_speed;
  root["scene"] = ojson::parse(serialize_scene(plan.scene));
  ojson steps = ojson::array();
  for (const PlanStep& s : plan.steps) {
    ojson j;
    if (s.kind == PlanStep::Kind::PickPlace) {
      j["type"] = "pick_place";
      j["object"] = s.pick_place.object;
      j["pick"] = pose_json(s.pick_place.pick);
      j["place"] = pose_json(s.pick_place.place);
      merge_extra(j, s.pick_place.extra);
    } else {
      j["type"] = "stroke";
      if (!s.stroke.circuit.empty()) j["circuit"] = s.stroke.circuit;
      j["speed"] = s.stroke.speed;
      j["flow"] = s.stroke.flow;
      ojson pts = ojson::array();
      for (const Vec3& p : s.stroke.points) pts.push_back(ojson::array({p.x, p.y, p.z}));
      j["points"] = pts;
      merge_extra(j, s.stroke.extra);
    }
    steps.push_back(j);
  }
  root["steps"] = steps;
  if (with_approval && (!plan.approval.hash.empty() || !plan.approval.extra.empty())) {
    ojson a;
    a["hash"] = plan.approval.hash;
    if (!plan.approval.by.empty()) a["by"] = plan.approval.by;
    if (!plan.approval.at.empty()) a["at"] = plan.approval.at;
    merge_extra(a, plan.approval.extra);
    root["approval"] = a;
  }
  merge_extra(root, plan.extra);
  return root;
}

}  // namespace

DrawingPlan parse_plan(const std::string& text, const std::string& file) {
  Reader r{file};
  if (text.size() > kMaxPlanBytes)
    r.fail("", "file larger than " + std::to_string(kMaxPlanBytes) + " bytes");
  check_shape(text, file);
  ojson root;
  const std::string bad = parse_json_text(text, &root);
  if (!bad.empty()) r.fail("json", bad);  // the whole text, as scene and action files say
  r.object(root, "");
  if (r.string(root, "format", "", true) != DrawingPlan::kFormat)
    r.fail("format", std::string("expected \"") + DrawingPlan::kFormat + "\"");
  const double version = r.number(root, "version", "", 0, true);
  if (version != DrawingPlan::kVersion)
    r.fail("version", "unsupported version (this build reads version 1)");
  DrawingPlan plan;
  plan.name = r.string(root, "name", "");
  plan.travel_height = r.number(root, "travel_height", "", plan.travel_height);
  plan.approach_speed = r.number(root, "approach_speed", "", plan.approach_speed);
  auto sc = root.find("scene");
  if (sc == root.end()) r.fail("scene", "required field is missing");
  r.object(*sc, "scene");
  try {
    plan.scene = parse_scene(sc->dump(), file);
  } catch (const SceneError& e) {
    // Re-anchor every error of the scene under "scene." (a whole-scene error at "scene").
    std::vector<SceneIssue> issues = e.issues();
    for (SceneIssue& i : issues) {
      i.field = i.field.empty() || i.field == "json" ? "scene" : "scene." + i.field;
      if (i.reason.rfind("file larger than", 0) == 0)
        i.reason = "embedded scene " + i.reason.substr(5);
    }
    throw SceneError(file, std::move(issues));
  }
  auto st = root.find("steps");
  if (st == root.end()) r.fail("steps", "required field is missing");
  if (!st->is_array()) r.fail("steps", "expected an array");
  if (st->size() > kMaxPlanSteps)
    r.fail("steps", "more than " + std::to_string(kMaxPlanSteps) + " steps");
  std::size_t total_points = 0;
  double total_length = 0;
  for (std::size_t i = 0; i < st->size(); ++i) {
    const std::string p = "steps[" + std::to_string(i) + "]";
    const ojson& j = r.object((*st)[i], p);
    const std::string type = r.string(j, "type", p, true);
    PlanStep step;
    if (type == "pick_place") {
      step.kind = PlanStep::Kind::PickPlace;
      step.pick_place.object = r.string(j, "object", p, true);
      step.pick_place.pick = r.pose(j, "pick", p);
      step.pick_place.place = r.pose(j, "place", p);
      step.pick_place.extra = Reader::extras(j, {"type", "object", "pick", "place"});
    } else if (type == "stroke") {
      step.kind = PlanStep::Kind::Stroke;
      step.stroke.circuit = r.string(j, "circuit", p);
      step.stroke.speed = r.number(j, "speed", p, 0, true);
      step.stroke.flow = r.number(j, "flow", p, 0, true);
      auto pts = j.find("points");
      if (pts == j.end()) r.fail(p + ".points", "required field is missing");
      if (!pts->is_array()) r.fail(p + ".points", "expected an array");
      total_points += pts->size();
      if (total_points > kMaxPlanPoints)
        r.fail(p + ".points",
               "more than " + std::to_string(kMaxPlanPoints) + " points in all strokes");
      for (std::size_t k = 0; k < pts->size(); ++k) {
        const std::string pp = p + ".points[" + std::to_string(k) + "]";
        const ojson& v = (*pts)[k];
        if (!v.is_array() || v.size() != 3) r.fail(pp, "expected [x, y, z]");
        step.stroke.points.push_back({r.number(v[0], pp), r.number(v[1], pp), r.number(v[2], pp)});
      }
      if (step.stroke.points.size() < 2) r.fail(p + ".points", "a stroke needs at least 2 points");
      for (std::size_t k = 1; k < step.stroke.points.size(); ++k) {
        const Vec3& a = step.stroke.points[k - 1];
        const Vec3& b = step.stroke.points[k];
        total_length += std::hypot(b.x - a.x, b.y - a.y);
      }
      if (!(total_length <= kMaxPlanStrokeLength))
        r.fail(p + ".points", "strokes longer than " +
                                  std::to_string(static_cast<long>(kMaxPlanStrokeLength)) +
                                  " m in all");
      step.stroke.extra = Reader::extras(j, {"type", "circuit", "speed", "flow", "points"});
    } else {
      r.fail(p + ".type", "expected \"pick_place\" or \"stroke\", got \"" + type + "\"");
    }
    plan.steps.push_back(step);
  }
  auto ap = root.find("approval");
  if (ap != root.end()) {
    r.object(*ap, "approval");
    plan.approval.hash = r.string(*ap, "hash", "approval");
    plan.approval.by = r.string(*ap, "by", "approval");
    plan.approval.at = r.string(*ap, "at", "approval");
    plan.approval.extra = Reader::extras(*ap, {"hash", "by", "at"});
  }
  plan.extra = Reader::extras(root, {"format", "version", "name", "travel_height", "approach_speed",
                                     "scene", "steps", "approval", "inkstudio"});
  return plan;
}

DrawingPlan load_plan(const std::string& path) {
  return parse_plan(read_file(path, kMaxPlanBytes), path);
}

std::string serialize_plan(const DrawingPlan& plan) {
  ojson root = to_json(plan, true);
  // The build that wrote the file: not part of the plan (nor of its hash).
  root["inkstudio"] = version_json();
  return root.dump(2) + "\n";
}

void save_plan(const DrawingPlan& plan, const std::string& path) {
  write_file_atomic(path, serialize_plan(plan));
}

std::string canonical_plan_text(const DrawingPlan& plan) {
  // nlohmann::json (not ordered_json) keeps object keys sorted; numbers print round-trip exact.
  const nlohmann::json sorted = nlohmann::json::parse(to_json(plan, false).dump());
  return sorted.dump();
}

std::string plan_hash(const DrawingPlan& plan) {
  return Sha256::hex(canonical_plan_text(plan));
}

}  // namespace ink
