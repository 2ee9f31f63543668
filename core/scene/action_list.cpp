#include "core/scene/action_list.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/json_text.h"

namespace ink {
namespace {

Pose2 parse_pose(const nlohmann::json& j, const std::string& file, const std::string& field) {
  if (!j.is_object()) throw Error(file, field, "expected an object {x, y, yaw}");
  Pose2 p;
  for (auto [key, dst] :
       {std::pair<const char*, double*>{"x", &p.x}, {"y", &p.y}, {"yaw", &p.yaw}}) {
    if (!j.contains(key) || !j[key].is_number())
      throw Error(file, field + "." + key, "missing or not a number");
    *dst = j[key].get<double>();
    if (!std::isfinite(*dst)) throw Error(file, field + "." + key, "not a finite number");
  }
  return p;
}

nlohmann::json pose_json(const Pose2& p) {
  return {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
}

}  // namespace

std::vector<Action> parse_actions(const std::string& text, const std::string& file) {
  nlohmann::json j;
  const std::string bad = parse_json_text(text, &j);
  if (!bad.empty()) throw Error(file, "json", bad);
  const nlohmann::json& arr = j.is_object() && j.contains("actions") ? j["actions"] : j;
  if (!arr.is_array()) throw Error(file, "actions", "expected an array of {pick, place}");
  if (arr.size() > kMaxActions)
    throw Error(file, "actions",
                "more than " + std::to_string(kMaxActions) + " entries (" +
                    std::to_string(arr.size()) + ")");
  std::vector<Action> out;
  out.reserve(arr.size());
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string f = "actions[" + std::to_string(i) + "]";
    if (!arr[i].is_object() || !arr[i].contains("pick") || !arr[i].contains("place"))
      throw Error(file, f, "expected {\"pick\": {...}, \"place\": {...}}");
    Action a;
    a.pick = parse_pose(arr[i]["pick"], file, f + ".pick");
    a.place = parse_pose(arr[i]["place"], file, f + ".place");
    if (arr[i].contains("object")) {
      if (!arr[i]["object"].is_string()) throw Error(file, f + ".object", "not a string");
      a.object = arr[i]["object"].get<std::string>();
    }
    out.push_back(std::move(a));
  }
  return out;
}

std::vector<Action> load_actions(const std::string& path) {
  return parse_actions(read_file(path, 1 << 20), path);
}

std::string actions_to_json(const std::vector<Action>& actions) {
  nlohmann::json arr = nlohmann::json::array();
  for (const Action& a : actions) {
    nlohmann::json e = {{"pick", pose_json(a.pick)}, {"place", pose_json(a.place)}};
    if (!a.object.empty()) e["object"] = a.object;
    arr.push_back(std::move(e));
  }
  return nlohmann::json{{"actions", arr}}.dump(2) + "\n";
}

}  // namespace ink
