#pragma once
// Exact top-down heightmap and label map of a scene (ground truth, computed from geometry).
// Pixel (col, row) covers x in [col*res, (col+1)*res), y in [row*res, (row+1)*res); its value
// is the geometry at the pixel centre. Row 0 is y = 0 (views draw +y upward).

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/scene/scene.h"

namespace ink {

/// Bilinear interpolation between pixel centres of a cols x rows grid of `res` m pixels, clamped
/// at the border: the one rule of Terrain::height_at(), shared with code that computes pixel
/// heights lazily (`pixel(c, r)` returns the height of pixel (c, r)).
template <class PixelHeight>
double interpolate_pixels(Vec2 p, double res, int cols, int rows, PixelHeight&& pixel) {
  double fx = p.x / res - 0.5, fy = p.y / res - 0.5;
  fx = std::clamp(fx, 0.0, cols - 1.0);
  fy = std::clamp(fy, 0.0, rows - 1.0);
  const int c0 = std::min(static_cast<int>(fx), cols - 2 < 0 ? 0 : cols - 2);
  const int r0 = std::min(static_cast<int>(fy), rows - 2 < 0 ? 0 : rows - 2);
  const int c1 = std::min(c0 + 1, cols - 1), r1 = std::min(r0 + 1, rows - 1);
  const double tx = fx - c0, ty = fy - r0;
  const double h00 = pixel(c0, r0), h10 = pixel(c1, r0);
  const double h01 = pixel(c0, r1), h11 = pixel(c1, r1);
  return (1 - ty) * ((1 - tx) * h00 + tx * h10) + ty * ((1 - tx) * h01 + tx * h11);
}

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
  /// True when the heights were measured (measured_terrain()), not built from the scene's
  /// objects: the scene's object geometry then says nothing about the surface.
  bool measured = false;

 private:
  int cols_ = 0, rows_ = 0;
  double res_ = 0;
};

/// Rasterizes a scene at its workspace resolution (or `resolution` when > 0).
Terrain build_terrain(const Scene& scene, double resolution = 0);

/// The scene's surface as measured: its zones, electrode bars and ink strokes rasterized as
/// build_terrain() does, its objects left out, and the heights those of a measured heightmap
/// (`cols` x `rows` pixels of `resolution` m, row 0 at y = 0, meters above the table, e.g. a
/// capture's fused heightmap less its table level) at each pixel centre (nearest pixel;
/// outside it, the table). measured is set: zones count as covered where the measured surface
/// is insulation_height above the table, whatever covers them. Throws std::invalid_argument
/// when `heights` does not hold cols x rows values.
Terrain measured_terrain(const Scene& scene, const std::vector<float>& heights, int cols, int rows,
                         double resolution);
/// The same into an existing terrain, reusing its memory (for repeated planning).
void build_terrain(const Scene& scene, Terrain* out, double resolution = 0);

/// Paints an ink stroke onto a terrain: each covered pixel records the stroke's z for its
/// circuit, and the label becomes Ink where the ink lies on top (within 3 mm of the surface).
void paint_ink(Terrain& terrain, const InkStroke& stroke);

}  // namespace ink
