#pragma once
// The picture vocabulary: every colour the app and inkctl's pictures give terrain, labels,
// circuits, cost maps, heights, height differences and heatmaps. One table, so the Heightmap
// tab, `inkctl plan --png`, `inkctl sim`'s heightmaps and the Policy tab colour a map alike.

#include <array>
#include <cstdint>

#include "core/planning/cost_map.h"

namespace ink {

using Rgb8 = std::array<std::uint8_t, 3>;

/// Heights: violet, blue, teal, green, yellow over [0, max_height] (clamped outside).
Rgb8 height_ramp_color(double h, double max_height = 0.06);
/// Heatmap level in [0, 1] (clamped): black, red, yellow, white ("hot"); writes rgb[0..2].
void heat_color(double level, std::uint8_t* rgb);
/// A signed value in [-1, 1] (clamped): blue, white at 0, red.
Rgb8 diverging_color(double t);
/// Circuit A red, B blue: paths, contacts, the electrodes a blocked circuit cannot join.
Rgb8 circuit_color(CircuitId circuit);
/// One terrain pixel as a plan picture shows it: the table, objects by height, ramps, forbidden
/// and waste zones, ink, electrodes in their bar's colour; covered zones and ink as a tint.
Rgb8 terrain_color(const Scene& scene, const Terrain& terrain, int i);
/// One cost map pixel: free and flat white, free on a slope yellow, blocked dark red.
Rgb8 cost_color(const CostMap& map, int i);

}  // namespace ink
