#pragma once
// Picture of a fused heightmap for people: heights colour-mapped with the plan pictures' ramp
// (inkctl plan --png), +y up, and a colour bar with ticks every 10 mm labelled in mm.

#include <string>

#include "core/perception/heightmap_fusion.h"
#include "core/planning/plan_image.h"

namespace ink {

/// Renders `m` with `scale` output pixels per heightmap pixel, heights 0..max_height over the
/// ramp (higher ones clamped, shown at its top), and a scale bar on the right.
Image render_heightmap_picture(const FusedHeightmap& m, double max_height = 0.06, int scale = 2);

/// Renders and writes a PNG atomically; throws ink::Error on failure.
void write_heightmap_png(const std::string& path, const FusedHeightmap& m, double max_height = 0.06,
                         int scale = 2);

}  // namespace ink
