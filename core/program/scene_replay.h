#pragma once
// The scene of a plan as its steps run, updated one pick/place at a time: the cost of a step
// grows with the objects near the moved one (a grid over the workspace), not with the steps
// before it (the old
// scene_before_step() replayed every earlier step, steps^2 x objects^2 for a whole plan). It also
// answers the surface height that ink::build_terrain(scene()).height_at(p) would, computed only
// at the pixels asked for, so validating a stroke after each move costs its own length, not a
// whole raster of the workspace.

#include <array>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/program/drawing_plan.h"

namespace ink {

/// A plan's scene, advanced step by step.
class SceneReplay {
 public:
  /// Starts from `start` (the plan's scene before its first step).
  explicit SceneReplay(const Scene& start);

  /// The scene now.
  const Scene& scene() const { return s_; }
  /// Index of the first object with id `id`, or -1 (a hash lookup).
  int find(const std::string& id) const;
  /// Applies one pick/place: the object takes its place pose and rests on the highest surface
  /// under its corners and centre (other objects; the table is 0). False when there is no such
  /// object (nothing changes).
  bool apply(const PickPlace& action);
  /// Applies step `step` when it is a pick/place (strokes change no object).
  void apply(const PlanStep& step);

  /// Highest object top under p ignoring object `skip` (-1: none), 0 for the bare table; exact.
  double surface_without(int skip, Vec2 p) const;
  /// Exactly what ink::build_terrain(scene()).height_at(p) returns (bilinear between pixel
  /// centres of electrodes and objects at the scene's resolution), computed on demand; the
  /// pixels are cached until the next move.
  double terrain_height_at(Vec2 p);

 private:
  struct Box {
    double x0, y0, x1, y1;
  };
  void update(int index);
  void grid_insert(int index);
  void grid_remove(int index);
  int cell_x(double x) const;
  int cell_y(double y) const;
  float pixel_height(int col, int row) const;

  Scene s_;
  std::unordered_map<std::string, int> index_;
  std::vector<Box> boxes_;  ///< axis-aligned bounds of each object's footprint
  /// A kGrid x kGrid grid over the workspace: each cell lists the objects whose bounds overlap
  /// it, so a height query looks only at the objects near its point.
  static constexpr int kGrid = 64;
  std::vector<std::vector<int>> cells_;
  double cell_w_ = 1, cell_h_ = 1;
  std::vector<std::array<Vec2, 4>> bars_;
  std::vector<Box> bar_boxes_;
  std::unordered_map<long long, float> pixels_;
  int cols_ = 0, rows_ = 0;
  double res_ = 0.0025;
};

}  // namespace ink
