#pragma once
// Scene files: versioned JSON ("format": "inkstudio-scene", "version": 1), validation with
// "file:json.path: reason" messages, atomic saves, unknown fields kept across load + save.
// The format is documented field by field in scenes/README.md.

#include <cstddef>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/util/error.h"

namespace ink {

/// One finding of validation: the JSON path of the field and why it is wrong.
struct SceneIssue {
  enum class Severity { Error, Warning };
  Severity severity = Severity::Error;
  std::string field;
  std::string reason;
};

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

/// Largest scene file accepted, deepest JSON nesting, most keys in one JSON object, and the
/// most items of each kind (so no file, however built, makes loading or planning crawl).
constexpr std::size_t kMaxSceneBytes = 16u << 20;
constexpr int kMaxJsonDepth = 32;
constexpr std::size_t kMaxJsonKeys = 1000;
constexpr std::size_t kMaxItems = 1000;  ///< objects, zones, strokes, oracle actions
constexpr std::size_t kMaxPolygonPoints = 100;
constexpr std::size_t kMaxStrokePoints = 2000;  ///< all strokes together
constexpr int kMaxRasterSide = 1024;  ///< workspace pixels per side (size / resolution)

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
/// Semantic checks of a scene (sizes, inside the workspace, overlaps, references, parameters).
std::vector<SceneIssue> validate_scene(const Scene& scene);
/// The part of validate_scene() that bounds the work a scene can cause: item counts, the
/// workspace's size and raster. A scene opened for repair must pass it too.
std::vector<SceneIssue> scene_limit_issues(const Scene& scene);
/// Scene as formatted JSON text (stable key order, unknown fields merged back).
std::string serialize_scene(const Scene& scene);
/// Writes the scene atomically (temp file + rename). Throws ink::Error on failure.
void save_scene(const Scene& scene, const std::string& path);

/// Names of the seven paper tasks, in the paper's order.
const std::vector<std::string>& paper_task_names();

}  // namespace ink
