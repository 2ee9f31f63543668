#pragma once
// Per-circuit traversability of a terrain: which pixel centres ink of one circuit may cover.
//
// A pixel is blocked for circuit C when it is (1) an electrode of the other circuit, (2) an
// uncovered forbidden zone (covered = an object's surface at least planner.insulation_height
// above the table), (3) over ink of the other circuit with less than insulation_height between
// that ink and the surface, or (4) next to a wall: an 8-neighbour whose height differs by more
// than max_slope * distance. A pixel is free when it is not blocked, its centre is at least
// clearance() (ink half-width + margin) from the real geometry (blocking_edges(): the exact
// distance to footprints, zone outlines, bars, strokes and walls) and from the table's edge.
// Straight segments between free centres are checked against the same edges (segment_clear()),
// so every point of a path keeps clearance() at any angle (docs/planning.md, "Exact
// clearance").

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/planning/blocking_edges.h"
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
  /// True when pixel i is blocked by rule (1)-(4) above, whatever its clearance.
  bool blocked(int i) const { return blocked_[i] != 0; }
  const std::vector<std::uint8_t>& blocked_mask() const { return blocked_; }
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
  /// only where both side pixels are free, as the searches move): otherwise no path over pixel
  /// centres exists (find_path_through_gaps() may still find one off them).
  bool connected() const { return connected_; }

  /// Clearance radius in meters (ink half-width + margin).
  double clearance() const { return clearance_; }

  /// True when free pixels and segments are decided from the real geometry (edges()); false
  /// for a measured terrain (Terrain::measured) and for scenes too complex for it within a few
  /// passes over the map (many overlapping items, blocking_edges()), which get the raster rule:
  /// centres clearance() + half a pixel diagonal from every blocked centre (the ink then keeps the
  /// clearance from walls, and the clearance less half a pixel diagonal from zones, bars and ink).
  bool exact() const { return exact_; }
  /// The edges this circuit keeps clearance() from (blocking_edges(); empty unless exact()).
  const std::vector<Segment2>& edges() const { return edges_; }
  /// Radius (m) round the edges within which pixels are classified (near(), tight(), the
  /// clearance): clearance() + half a pixel diagonal or more, so a pixel beyond it has all of
  /// its square clear.
  double band() const { return band_; }
  /// True when some point of pixel i's square may lie closer than clearance() to an edge (its
  /// centre within near_radius() of one): a straight segment through it needs the exact test.
  bool near(int i) const { return (zone_[i] & kNear) != 0; }
  /// True when a grid step (up to a knight's move) from or to free pixel i needs the exact
  /// test (its centre within tight_radius() of an edge): between two free centres farther than
  /// sqrt(c^2 + (step/2)^2) from every edge, no point of the step comes closer than c.
  bool tight(int i) const { return (zone_[i] & kTight) != 0; }
  /// Per pixel: which radii round the edges its centre lies within (bits kClear: the
  /// clearance, kTight: tight_radius(), kNear: near_radius(), kDeep: the clearance less half a
  /// pixel diagonal, so that no point of its square keeps the clearance), row-major.
  const std::vector<std::uint8_t>& zone_mask() const { return zone_; }
  enum : std::uint8_t { kClear = 1, kTight = 2, kNear = 4, kDeep = 8 };
  double near_radius() const { return near_; }
  double tight_radius() const { return tight_; }
  /// Indices into edges() of the edges within band() of some centre of tile t (tile_of()).
  std::pair<const int*, const int*> tile_edges(int t) const {
    return {tile_edges_.data() + tile_start_[t], tile_edges_.data() + tile_start_[t + 1]};
  }
  /// The tile (a block of kTile x kTile pixels) holding pixel i.
  int tile_of(int i) const { return (i / cols_ / kTile) * tile_cols_ + (i % cols_) / kTile; }
  static constexpr int kTile = 8;
  const PlannerParams& params() const { return params_; }

 private:
  const Terrain* terrain_;
  CircuitId circuit_;
  PlannerParams params_;
  int cols_, rows_;
  double res_;
  double clearance_;
  std::vector<std::uint8_t> free_;
  std::vector<std::uint8_t> blocked_;
  std::vector<std::uint8_t> flat_;
  std::vector<Segment2> edges_;
  std::vector<std::uint8_t> zone_;
  double band_ = 0, near_ = 0, tight_ = 0;
  bool exact_ = false;
  int tile_cols_ = 0;
  std::vector<int> tile_start_, tile_edges_;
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
