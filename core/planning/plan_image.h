#pragma once
// Picture of a terrain with its labels and planned circuits (for `inkctl plan --png`).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/planning/circuit_planner.h"
#include "core/planning/palette.h"

namespace ink {

/// An RGB8 picture, row 0 at the top (+y drawn upward, DESIGN.md).
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

/// Each terrain pixel in terrain_color() (core/planning/palette.h), circuit A's path in
/// circuit_color(A) and B's in circuit_color(B) with their contacts marked; `scale` output
/// pixels per terrain pixel.
Image render_plan_image(const Scene& scene, const Terrain& terrain, const ScenePlan* plan,
                        int scale);

/// Renders and writes a PNG atomically; throws ink::Error on failure.
void write_plan_png(const std::string& path, const Scene& scene, const ScenePlan* plan,
                    int scale = 2);

}  // namespace ink
