#pragma once
// Pick-and-place actions and their list file (the `inkctl sim --actions` format), shared by the
// simulation (Environment::step), the plan builder (core/program), the CLI and the app:
//   {"actions": [{"pick": {"x":.., "y":.., "yaw":..}, "place": {...}, "object": "id"?}, ...]}
// or the bare array. Poses in the world frame, meters and radians.

#include <cstddef>
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace ink {

/// One pick-and-place action: pick pose and place pose (x, y, yaw in the world frame).
struct Action {
  Pose2 pick;          ///< where the gripper picks (fingers close across yaw)
  Pose2 place;         ///< where the gripper releases
  std::string object;  ///< optional id of the object meant (empty: whatever lies under the pick)
};

/// Most actions in one list file (the plan limit of pick/place steps).
constexpr std::size_t kMaxActions = 10000;

/// Parses action-list JSON text (`file` names it in errors "file:actions[i].pick.x: reason").
/// Throws ink::Error.
std::vector<Action> parse_actions(const std::string& text, const std::string& file);
/// Reads and parses an action-list file (at most 1 MiB). Throws ink::Error.
std::vector<Action> load_actions(const std::string& path);
/// The list as JSON text in the same format ({"actions": [...]}, object ids where set).
std::string actions_to_json(const std::vector<Action>& actions);

}  // namespace ink
