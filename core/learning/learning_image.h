#pragma once
// The Transporter input: a fused observation as normalised float channels R, G, B, height,
// optionally downsampled, plus the pixel <-> world conversions and the seeded rigid-transform
// augmentation used in training. Plain C++ (no torch): the CLI, the app and tests include it.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/perception/heightmap_fusion.h"

namespace ink {

/// Input normalisation (DESIGN.md "Transporter tensors"): colour channel c in 0..255 becomes
/// (c / 255 - kColorMean) / kColorStd, height h in meters becomes (h - kHeightMean) / kHeightStd.
/// Measured with `inkctl demos --stats` over 30 oracle demonstrations of each of the seven
/// tasks (train seeds 0..~76 of base seed 0, 390 observations, 30.0 M pixels; docs/learning.md)
/// and kept fixed so checkpoints stay comparable.
constexpr float kColorMean = 0.7771f;
constexpr float kColorStd = 0.1576f;
constexpr float kHeightMean = 0.00065f;
constexpr float kHeightStd = 0.00433f;

/// A pixel of a learning image (col = x, row = y, row 0 at y = 0).
struct Pixel {
  int col = 0, row = 0;
};

/// Planar float image, 4 channels (R, G, B, height), normalised; `resolution` meters per pixel.
struct LearnImage {
  int cols = 0, rows = 0;
  double resolution = 0;
  std::vector<float> data;  ///< channel-major: data[(ch * rows + row) * cols + col]

  float& at(int ch, int col, int row) {
    return data[(static_cast<std::size_t>(ch) * rows + row) * cols + col];
  }
  float at(int ch, int col, int row) const {
    return data[(static_cast<std::size_t>(ch) * rows + row) * cols + col];
  }
  bool contains(Pixel p) const { return p.col >= 0 && p.row >= 0 && p.col < cols && p.row < rows; }
  /// The pixel containing world point (x, y) (may lie outside the image).
  Pixel pixel_of(double x, double y) const;
  /// World (x, y) of a pixel's centre.
  void world_of(Pixel p, double* x, double* y) const;
};

/// Normalises a fused heightmap; `downsample` >= 1 averages downsample x downsample blocks
/// (the quick profile uses 2: 160 x 120 at 5 mm).
LearnImage make_learn_image(const FusedHeightmap& m, int downsample = 1);

/// One training label set in image pixels: pick pixel, place pixel, rotation bin.
struct PlaceLabel {
  Pixel pick, place;
  int bin = 0;
};

/// The distribution of the training augmentation's random rigid transform (a checkpointed
/// setting, docs/learning.md).
enum class AugmentKind {
  None,     ///< no augmentation
  Uniform,  ///< rotation uniform in [0, 2 pi), shift uniform in +-max_shift_px per axis (the
            ///< A/B baseline and checkpoints made before the choice existed)
  Ravens,   ///< Ravens': rotation ~ N(0, rotation_sigma), shift ~ N(0, shift_sigma x min(H, W))
            ///< per axis, in pixels of the image in use; the default
};
/// What the augmentation puts where the transform uncovers the image (no source pixel).
enum class AugmentFill {
  Black,   ///< an empty black table at height 0: raw (0, 0, 0, 0), a colour no test image shows
           ///< (checkpoints made before the choice existed)
  Median,  ///< each channel's median over the image: what covers most of it, the table; the
           ///< default (docs/learning.md "The corner picks of one demonstration")
};
struct Augmentation {
  AugmentKind kind = AugmentKind::Ravens;
  AugmentFill fill = AugmentFill::Median;
  double rotation_sigma = M_PI / 3;  ///< Ravens: radians (60 deg)
  double shift_sigma = 1.0 / 6;      ///< Ravens: fraction of min(rows, cols)
  int max_shift_px = 20;             ///< Uniform: pixels
};
const char* to_string(AugmentKind k);
bool parse_augment_kind(const std::string& s, AugmentKind* out);
const char* to_string(AugmentFill f);
bool parse_augment_fill(const std::string& s, AugmentFill* out);

/// A rigid transform of the image plane: rotation by `angle` (radians) about the image
/// centre, then a shift by (tx, ty) pixels.
struct RigidTransform {
  double angle = 0, tx = 0, ty = 0;
};
/// One draw from `how` (kind Uniform or Ravens) for a rows x cols image.
RigidTransform draw_transform(const Augmentation& how, int rows, int cols,
                              std::uint64_t* rng_state);

/// Seeded random rigid transform (rotation about the image centre, then translation) of an
/// image and its labels, drawn from `how`; resampled (at most 100 times, then the identity)
/// until both label pixels stay inside the image. Nearest-neighbour resampling (heights are
/// not blurred); pixels from outside the image take `how.fill`. The rotation bin is kept: the
/// transform turns the object at pick and at place alike. `rng_state` is a splitmix64 state
/// advanced by the call. Kind None does nothing.
void augment(LearnImage* image, PlaceLabel* label, std::uint64_t* rng_state,
             const Augmentation& how = {});

/// splitmix64 step (the learning code's seeded generator; its state is checkpointed).
std::uint64_t splitmix64(std::uint64_t* state);
/// Uniform double in [0, 1) from splitmix64.
double uniform01(std::uint64_t* state);
/// Standard normal from splitmix64 (Box-Muller, one value per call).
double normal01(std::uint64_t* state);

}  // namespace ink
