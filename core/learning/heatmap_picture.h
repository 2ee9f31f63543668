#pragma once
// Pictures and readings of the policy's heatmaps, as plain RGB8 buffers (no Qt, no torch): the
// heat colour scale and the scales a probability is read on, heat over the observation's
// colormap, the overview `inkctl infer --png` writes (and the app's Policy tab exports), the
// transport's query crop, the most probable pixels and the rank of a pixel. Every picture of
// the workspace has +y up, like every InkStudio picture.

#include <cstdint>
#include <string>
#include <vector>

#include "core/learning/policy.h"
#include "core/planning/palette.h"  // heat_color

namespace ink {

/// An RGB8 picture, row-major, row 0 at the top.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* at(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const std::uint8_t* at(int x, int y) const {
    return &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
  }
};

/// How a probability is read on the colour scale, relative to the largest one of the map.
enum class HeatScale {
  Linear,  ///< level = p / max
  Sqrt,    ///< level = sqrt(p / max): `inkctl infer --png`'s pictures
  Log,     ///< level = 1 + log10(p / max) / kHeatDecades, 0 at and below max * 10^-kHeatDecades
};
/// Decades the log scale spans below the maximum.
constexpr double kHeatDecades = 4;
/// Level in [0, 1] of probability `p` in a map whose largest value is `max`.
double heat_level(double p, double max, HeatScale scale);
/// The probability shown at `level` (the inverse of heat_level; colour bar labels).
double heat_probability(double level, double max, HeatScale scale);
/// "linear", "sqrt", "log".
const char* to_string(HeatScale s);

/// Largest value of a map, or of several maps together (at least 1e-12).
float heat_max(const Heatmap& m);
float heat_max(const std::vector<Heatmap>& maps);

/// Heat of `m` (levels against `max`) blended over the colormap of `obs`:
/// (1 - opacity) * colour + opacity * heat (opacity in 1/255 steps), one picture pixel per
/// `step` x `step` observation pixels (the colormap read at each block's first pixel; 1 = full
/// resolution, obs.cols / m.cols = the map's own, for thumbnails), +y up. A map pixel covers
/// obs.cols / m.cols observation pixels; an empty map gives the colormap dimmed by the opacity.
RgbImage heat_over_colormap(const FusedHeightmap& obs, const Heatmap& m, float max, HeatScale scale,
                            double opacity, int step = 1);

/// The overview of one decision: the pick heatmap over the dimmed colormap, zoomed 4x, and the k
/// place heatmaps below as small multiples (4 per row), each read on the sqrt scale against its
/// own maximum; the pick argmax and the place argmax (in its bin) marked with a cyan cross; +y
/// up. `inkctl infer --png` writes it, the Policy tab exports it.
RgbImage heatmaps_overview(const FusedHeightmap& obs, const PolicyOutput& out);
/// heatmaps_overview() as a PNG file (atomic; throws ink::Error on failure).
void write_heatmaps_png(const std::string& file, const FusedHeightmap& obs,
                        const PolicyOutput& out);

/// The transport's query as a picture: the crop x crop neighbourhood (learning-image pixels of
/// `downsample`) of `pick` in the colormap, turned by +`angle` about the pick pixel's centre the
/// way the transport rotates its crop for a bin (nearest neighbour; outside the image black),
/// +y up.
RgbImage query_crop(const FusedHeightmap& obs, int downsample, Pixel pick, int crop, double angle);

/// A pixel of one of several maps with its probability.
struct RankedPixel {
  int map = 0;  ///< index of the map (the rotation bin for place maps)
  Pixel pixel;
  float p = 0;
};
/// The n most probable pixels of the maps together, best first (ties: lower map, then index).
std::vector<RankedPixel> top_pixels(const std::vector<Heatmap>& maps, int n);
std::vector<RankedPixel> top_pixels(const Heatmap& m, int n);
/// The n most probable *distinct* picks of a map, best first: greedy non-maximum suppression,
/// each pixel kept only when it is at least `min_distance` pixels (Euclidean) from every pixel
/// kept before it, so the list names n separate blobs instead of n neighbours of one. Pixels of
/// probability 0 are never listed (fewer than n then).
std::vector<RankedPixel> top_peaks(const Heatmap& m, int n, double min_distance);
/// Rank of pixel `p` of map `map` among all pixels of all maps: 1 + the number of larger values.
long heat_rank(const std::vector<Heatmap>& maps, int map, Pixel p);
long heat_rank(const Heatmap& m, Pixel p);

}  // namespace ink
