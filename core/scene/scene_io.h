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
/// Semantic checks of a scene (sizes, inside the workspace, overlaps, references, parameters).
std::vector<SceneIssue> validate_scene(const Scene& scene);
/// Scene as formatted JSON text (stable key order, unknown fields merged back).
std::string serialize_scene(const Scene& scene);
/// Writes the scene atomically (temp file + rename). Throws ink::Error on failure.
void save_scene(const Scene& scene, const std::string& path);

/// Names of the seven paper tasks, in the paper's order.
const std::vector<std::string>& paper_task_names();

}  // namespace ink
