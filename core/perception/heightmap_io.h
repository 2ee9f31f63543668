#pragma once
// Raw heights of a fused heightmap as a 16-bit grey PNG (what tools read): value = height in
// units of 0.1 mm (kHeightPngScale), clamped to 0..65535 (0 .. 6.5535 m; below the table is 0),
// drawn +y up like the colormap (PNG row 0 = heightmap row rows-1).

#include <string>
#include <vector>

#include "core/perception/heightmap_fusion.h"

namespace ink {

/// Meters per unit of the 16-bit height PNG.
constexpr double kHeightPngScale = 0.0001;

/// Writes the heights of `m` atomically as a 16-bit PNG. Throws ink::Error.
void save_height_png16(const std::string& path, const FusedHeightmap& m);
/// Reads a 16-bit height PNG back into meters, row-major with row 0 at y = 0 (the heightmap's
/// indexing); sets cols and rows. Throws ink::Error naming the file.
std::vector<float> load_height_png16(const std::string& path, int* cols, int* rows);

}  // namespace ink
