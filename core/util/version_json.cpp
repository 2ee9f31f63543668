#include <nlohmann/json.hpp>

#include "core/util/version.h"

namespace ink {

std::string version_string() {
  return std::string(version()) + " (commit " + commit() + ")";
}

nlohmann::json version_json() {
  return {{"version", version()}, {"commit", commit()}};
}

}  // namespace ink
