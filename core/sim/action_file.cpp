#include "core/sim/action_file.h"

#include <nlohmann/json.hpp>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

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
  }
  return p;
}

}  // namespace

std::vector<Action> parse_actions(const std::string& text, const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(file, "", std::string("not JSON: ") + e.what());
  }
  const nlohmann::json& arr = j.is_object() && j.contains("actions") ? j["actions"] : j;
  if (!arr.is_array()) throw Error(file, "actions", "expected an array of {pick, place}");
  std::vector<Action> out;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string f = "actions[" + std::to_string(i) + "]";
    if (!arr[i].is_object() || !arr[i].contains("pick") || !arr[i].contains("place"))
      throw Error(file, f, "expected {\"pick\": {...}, \"place\": {...}}");
    out.push_back({parse_pose(arr[i]["pick"], file, f + ".pick"),
                   parse_pose(arr[i]["place"], file, f + ".place")});
  }
  return out;
}

std::vector<Action> load_actions(const std::string& path) {
  return parse_actions(read_file(path, 1 << 20), path);
}

}  // namespace ink
