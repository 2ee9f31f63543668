#pragma once
// Exact top-down heightmap and label map of a scene (ground truth, computed from geometry).
// Pixel (col, row) covers x in [col*res, (col+1)*res), y in [row*res, (row+1)*res); its value
// is the geometry at the pixel centre. Row 0 is y = 0 (views draw +y upward).

#include <cstdint>
#include <vector>

#include "core/scene/scene.h"

namespace ink {

/// Topmost thing at a pixel.
enum class Label : std::uint8_t {
  Table = 0,
  Obstacle = 1,  ///< a cuboid or prism
  Ramp = 2,
  Forbidden = 3,  ///< uncovered forbidden zone
  Ink = 4,        ///< ink lying on top of the surface
  Electrode = 5,
  Waste = 6,  ///< uncovered waste zone
};
constexpr int kLabelCount = 7;
const char* to_string(Label l);

/// Rasterized scene. All grids are row-major with cols() * rows() entries.
class Terrain {
 public:
  Terrain() = default;
  Terrain(int cols, int rows, double resolution);
  /// Empties the grids to a bare table of the given size, keeping their memory.
  void reset(int cols, int rows, double resolution);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double resolution() const { return res_; }
  int size() const { return cols_ * rows_; }
  int index(int col, int row) const { return row * cols_ + col; }
  bool contains(int col, int row) const {
    return col >= 0 && row >= 0 && col < cols_ && row < rows_;
  }
  /// World coordinates of a pixel centre.
  Vec2 center(int col, int row) const { return {(col + 0.5) * res_, (row + 0.5) * res_}; }
  /// Pixel containing a world point (DESIGN.md: col = floor(x / res)); false when outside.
  bool to_pixel(Vec2 p, int* col, int* row) const;
  /// Bilinear interpolation of pixel-centre heights (clamped at the borders).
  double height_at(Vec2 p) const;

  std::vector<float> height;            ///< surface height above the table, meters
  std::vector<Label> label;             ///< topmost thing
  std::vector<std::uint8_t> forbidden;  ///< 1 where a forbidden zone lies beneath (covered or not)
  std::vector<float> ink_z[2];          ///< per circuit A/B: z of its ink here, NaN when none
  std::vector<std::int8_t> electrode;   ///< index into scene.electrodes.bars, -1 when none
  std::vector<std::int32_t> object;     ///< index of the topmost object, -1 when none

 private:
  int cols_ = 0, rows_ = 0;
  double res_ = 0;
};

/// Rasterizes a scene at its workspace resolution (or `resolution` when > 0).
Terrain build_terrain(const Scene& scene, double resolution = 0);
/// The same into an existing terrain, reusing its memory (for repeated planning).
void build_terrain(const Scene& scene, Terrain* out, double resolution = 0);

/// Paints an ink stroke onto a terrain: each covered pixel records the stroke's z for its
/// circuit, and the label becomes Ink where the ink lies on top (within 3 mm of the surface).
void paint_ink(Terrain& terrain, const InkStroke& stroke);

}  // namespace ink
