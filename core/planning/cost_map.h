#pragma once
// Per-circuit traversability of a terrain: which pixel centres ink of one circuit may cover.
//
// A pixel is blocked for circuit C when it is (1) an electrode of the other circuit, (2) an
// uncovered forbidden zone (covered = an object's surface at least planner.insulation_height
// above the table), (3) over ink of the other circuit with less than insulation_height between
// that ink and the surface, or (4) next to a wall: an 8-neighbour whose height differs by more
// than max_slope * distance. A pixel is free when it is not blocked, its centre is at least
// clearance() + half a pixel diagonal from the centre of every blocked pixel, and its square is
// at least clearance() from the table's edge. Then every point of a path over free pixels keeps
// clearance() (ink half-width + margin) from every blocked region's real edge, at any angle
// (docs/planning.md).

#include <cstdint>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/terrain/terrain.h"

namespace ink {

class CostMap {
 public:
  /// Builds the map of `circuit` on `terrain` (built from `scene`).
  CostMap(const Scene& scene, const Terrain& terrain, CircuitId circuit);

  const Terrain& terrain() const { return *terrain_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double resolution() const { return res_; }
  CircuitId circuit() const { return circuit_; }
  bool free(int i) const { return free_[i] != 0; }
  /// The free flags (1 free, 0 blocked), row-major.
  const std::vector<std::uint8_t>& free_mask() const { return free_; }
  /// The flat flags (see flat()), row-major.
  const std::vector<std::uint8_t>& flat_mask() const { return flat_; }
  bool free(int col, int row) const {
    return col >= 0 && row >= 0 && col < cols_ && row < rows_ && free_[row * cols_ + col] != 0;
  }
  /// Height at a pixel centre.
  double height(int i) const { return terrain_->height[i]; }
  /// True when the pixel and its 8 neighbours have exactly the same height.
  bool flat(int i) const { return flat_[i] != 0; }
  /// 3D point of a pixel centre on the surface.
  Vec3 point(int i) const;

  /// Start (robot electrode) and goal (power electrode) pixels; -1 when off the map.
  int start() const { return start_; }
  int goal() const { return goal_; }
  /// Electrode contact points (3D), the ends of the direct connection used for mincost.
  Vec3 start_point() const { return point(start_); }
  Vec3 goal_point() const { return point(goal_); }
  /// Direct 3D length between the two contact points ("mincost" of the reward); 0 if off map.
  double direct_length() const;
  /// Empty when start and goal are free; otherwise why the circuit cannot be planned.
  const std::string& problem() const { return problem_; }

  /// True when start and goal lie in one 8-connected region of free pixels (diagonal steps
  /// only where both side pixels are free, as the searches move): otherwise no path exists.
  bool connected() const { return connected_; }

  /// Clearance radius in meters (ink half-width + margin).
  double clearance() const { return clearance_; }
  const PlannerParams& params() const { return params_; }

 private:
  const Terrain* terrain_;
  CircuitId circuit_;
  PlannerParams params_;
  int cols_, rows_;
  double res_;
  double clearance_;
  std::vector<std::uint8_t> free_;
  std::vector<std::uint8_t> flat_;
  int start_ = -1, goal_ = -1;
  bool connected_ = false;
  std::string problem_;
};

/// Squared distance (in pixels^2) from each pixel centre to the nearest centre of a pixel whose
/// `blocked` flag is set (cols x rows, row-major), exact, in linear time; infinity when no pixel
/// is blocked.
void squared_distance_to_blocked(const std::uint8_t* blocked, int cols, int rows,
                                 std::vector<double>* out);

/// How keep_clear() finds the pixels near blocked ones (the result is the same).
enum class ClearanceMethod {
  Auto,               ///< the cheaper of the two for this map
  Discs,              ///< a disc stamped round every boundary pixel: cost boundary x radius
  DistanceTransform,  ///< squared_distance_to_blocked(): linear in the pixels
};

/// Free flags (1 free) of a cols x rows map: a pixel is free when it is not blocked and no blocked
/// pixel centre lies at a squared distance (pixels^2) below `need`.
void keep_clear(const std::uint8_t* blocked, int cols, int rows, double need,
                ClearanceMethod method, std::uint8_t* free);

/// True when pixel b is reachable from pixel a through 4-connected pixels whose `open` flag is
/// set (cols x rows, row-major; a must be open).
bool four_connected(const std::uint8_t* open, int cols, int rows, int a, int b);

}  // namespace ink
