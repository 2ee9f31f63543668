#pragma once
// Validation of a scene: the limits that bound the work any scene can cause, and the semantic
// checks (sizes, inside the workspace, overlaps, references, parameters). Each finding names
// its JSON path and says why; scene_io.h reads files and reports them as "file:path: reason".

#include <cstddef>
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace ink {

/// One finding of validation: the JSON path of the field and why it is wrong.
struct SceneIssue {
  enum class Severity { Error, Warning };
  Severity severity = Severity::Error;
  std::string field;
  std::string reason;
};

/// Largest scene file accepted, deepest JSON nesting, most keys in one JSON object, and the
/// most items of each kind (so no file, however built, makes loading or planning crawl).
constexpr std::size_t kMaxSceneBytes = 16u << 20;
constexpr int kMaxJsonDepth = 32;
constexpr std::size_t kMaxJsonKeys = 1000;
constexpr std::size_t kMaxItems = 1000;  ///< objects, zones, strokes, oracle actions
constexpr std::size_t kMaxPolygonPoints = 100;
constexpr std::size_t kMaxStrokePoints = 2000;  ///< all strokes together
constexpr int kMaxRasterSide = 1024;            ///< workspace pixels per side (size / resolution)

/// Semantic checks of a scene (sizes, inside the workspace, overlaps, references, parameters).
std::vector<SceneIssue> validate_scene(const Scene& scene);
/// The part of validate_scene() that bounds the work a scene can cause: item counts, the
/// workspace's size and raster. A scene opened for repair must pass it too.
std::vector<SceneIssue> scene_limit_issues(const Scene& scene);

}  // namespace ink
