#pragma once
// Action list files (the `inkctl sim --actions` format), shared by the CLI and the app:
// {"actions": [{"pick": {"x":.., "y":.., "yaw":..}, "place": {...}}, ...]} or the bare array.

#include <string>
#include <vector>

#include "core/sim/environment.h"

namespace ink {

/// Parses action-list JSON text (`file` names it in errors "file:actions[i].pick.x: reason").
/// Throws ink::Error.
std::vector<Action> parse_actions(const std::string& text, const std::string& file);
/// Reads and parses an action-list file (at most 1 MiB). Throws ink::Error.
std::vector<Action> load_actions(const std::string& path);

}  // namespace ink
