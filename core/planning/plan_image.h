#pragma once
// Picture of a terrain with its labels and planned circuits (for `inkctl plan --png`).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/planning/circuit_planner.h"

namespace ink {

/// An RGB8 picture, row 0 at the top (+y drawn upward, DESIGN.md).
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

/// The colour ramp of these pictures' heights (violet, blue, teal, green, yellow over
/// [0, max_height]; clamped outside), e.g. for a fused heightmap's picture.
std::array<std::uint8_t, 3> height_ramp_color(double h, double max_height = 0.06);

/// Heightmap colour-mapped, labels tinted (zones, waste, electrodes, ink), circuit A in red and
/// B in blue with their contacts marked; `scale` output pixels per terrain pixel.
Image render_plan_image(const Scene& scene, const Terrain& terrain, const ScenePlan* plan,
                        int scale);

/// Renders and writes a PNG atomically; throws ink::Error on failure.
void write_plan_png(const std::string& path, const Scene& scene, const ScenePlan* plan,
                    int scale = 2);

}  // namespace ink
