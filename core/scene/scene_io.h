#pragma once
// Scene files: versioned JSON ("format": "inkstudio-scene", "version": 1), read with
// "file:json.path: reason" messages (the checks: scene_validation.h), atomic saves, unknown
// fields kept across load + save.
// The format is documented field by field in scenes/README.md.

#include <cstddef>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_validation.h"
#include "core/util/error.h"

namespace ink {

/// Most errors what() lists, one line each; one more line says how many were left out.
constexpr std::size_t kMaxListedIssues = 50;

/// A scene that could not be loaded: every error found in issues(); what() has one line
/// "file:field: reason" per error (control characters escaped), at most kMaxListedIssues and a
/// last line with the count of the others; field() and reason() are the first error's.
class SceneError : public Error {
 public:
  SceneError(const std::string& file, std::vector<SceneIssue> issues);
  const std::vector<SceneIssue>& issues() const { return issues_; }

 private:
  std::vector<SceneIssue> issues_;
};

/// Parses scene JSON text (`file` names it in messages). Throws SceneError on any error;
/// warnings are returned through `warnings` when given.
Scene parse_scene(const std::string& text, const std::string& file,
                  std::vector<SceneIssue>* warnings = nullptr);
/// Reads and parses a scene file.
Scene load_scene(const std::string& path, std::vector<SceneIssue>* warnings = nullptr);
/// Like parse_scene() / load_scene() without validate_scene()'s checks: the scene as written,
/// for an editor to open and repair (an out-of-range size, an object off the table). Throws
/// SceneError only for what cannot be read: not text or JSON, the wrong format or version, a
/// field of the wrong type or an unknown kind, scene_limit_issues().
Scene parse_scene_for_repair(const std::string& text, const std::string& file);
Scene load_scene_for_repair(const std::string& path);
/// Scene as formatted JSON text (stable key order, unknown fields merged back).
std::string serialize_scene(const Scene& scene);
/// Writes the scene atomically (temp file + rename). Throws ink::Error on failure.
void save_scene(const Scene& scene, const std::string& path);

/// Names of the seven paper tasks, in the paper's order.
const std::vector<std::string>& paper_task_names();

}  // namespace ink
