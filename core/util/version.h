#pragma once
// The build's identity: the CMake project version and the git commit it was built from
// (`git describe --always --dirty` at build time, "unknown" outside git). Recorded in every
// file InkStudio writes that a result depends on (plans, checkpoints, demonstrations, table
// cells, evaluations, session logs) and printed by `--version`.

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace ink {

const char* version();
const char* commit();
/// "0.1.0 (commit 1c0d15d)".
std::string version_string();
/// {"version": ..., "commit": ...}: the "inkstudio" field of written files.
nlohmann::json version_json();

}  // namespace ink
