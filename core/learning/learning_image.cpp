#include "core/learning/learning_image.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace ink {

std::uint64_t splitmix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double uniform01(std::uint64_t* state) {
  return static_cast<double>(splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

Pixel LearnImage::pixel_of(double x, double y) const {
  return {static_cast<int>(std::floor(x / resolution)),
          static_cast<int>(std::floor(y / resolution))};
}

void LearnImage::world_of(Pixel p, double* x, double* y) const {
  *x = (p.col + 0.5) * resolution;
  *y = (p.row + 0.5) * resolution;
}

LearnImage make_learn_image(const FusedHeightmap& m, int downsample) {
  const int s = downsample < 1 ? 1 : downsample;
  LearnImage im;
  im.cols = m.cols / s;
  im.rows = m.rows / s;
  im.resolution = m.resolution * s;
  im.data.assign(4u * im.cols * im.rows, 0.f);
  const float inv = 1.f / (s * s);
  for (int r = 0; r < im.rows; ++r)
    for (int c = 0; c < im.cols; ++c) {
      float acc[4] = {0, 0, 0, 0};
      for (int dr = 0; dr < s; ++dr)
        for (int dc = 0; dc < s; ++dc) {
          const std::size_t i = static_cast<std::size_t>(r * s + dr) * m.cols + (c * s + dc);
          for (int k = 0; k < 3; ++k) acc[k] += m.rgb[3 * i + k] / 255.f;
          acc[3] += m.height[i];
        }
      for (int k = 0; k < 3; ++k) im.at(k, c, r) = (acc[k] * inv - kColorMean) / kColorStd;
      im.at(3, c, r) = (acc[3] * inv - kHeightMean) / kHeightStd;
    }
  return im;
}

double normal01(std::uint64_t* state) {
  const double u1 = 1.0 - uniform01(state);  // (0, 1]
  const double u2 = uniform01(state);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

const char* to_string(AugmentKind k) {
  return k == AugmentKind::None ? "none" : k == AugmentKind::Uniform ? "uniform" : "ravens";
}

bool parse_augment_kind(const std::string& s, AugmentKind* out) {
  if (s == "none") return *out = AugmentKind::None, true;
  if (s == "uniform") return *out = AugmentKind::Uniform, true;
  if (s == "ravens") return *out = AugmentKind::Ravens, true;
  return false;
}

const char* to_string(AugmentFill f) {
  return f == AugmentFill::Black ? "black" : "median";
}

bool parse_augment_fill(const std::string& s, AugmentFill* out) {
  if (s == "black") return *out = AugmentFill::Black, true;
  if (s == "median") return *out = AugmentFill::Median, true;
  return false;
}

namespace {

/// The per-channel value of pixels the transform uncovers.
std::array<float, 4> fill_values(const LearnImage& image, AugmentFill fill) {
  if (fill == AugmentFill::Black)
    return {-kColorMean / kColorStd, -kColorMean / kColorStd, -kColorMean / kColorStd,
            -kHeightMean / kHeightStd};
  std::array<float, 4> v{};
  const std::size_t n = static_cast<std::size_t>(image.rows) * image.cols;
  if (n == 0) return v;
  std::vector<float> channel(n);
  for (int k = 0; k < 4; ++k) {
    std::copy_n(image.data.begin() + k * n, n, channel.begin());
    std::nth_element(channel.begin(), channel.begin() + n / 2, channel.end());
    v[k] = channel[n / 2];
  }
  return v;
}

}  // namespace

RigidTransform draw_transform(const Augmentation& how, int rows, int cols,
                              std::uint64_t* rng_state) {
  RigidTransform t;
  if (how.kind == AugmentKind::Uniform) {
    t.angle = 2 * M_PI * uniform01(rng_state);
    t.tx = (2 * uniform01(rng_state) - 1) * how.max_shift_px;
    t.ty = (2 * uniform01(rng_state) - 1) * how.max_shift_px;
  } else if (how.kind == AugmentKind::Ravens) {
    const double shift_sigma = how.shift_sigma * std::min(rows, cols);
    t.angle = how.rotation_sigma * normal01(rng_state);
    t.tx = shift_sigma * normal01(rng_state);
    t.ty = shift_sigma * normal01(rng_state);
  }
  return t;
}

void augment(LearnImage* image, PlaceLabel* label, std::uint64_t* rng_state,
             const Augmentation& how) {
  if (how.kind == AugmentKind::None) return;
  const double cx = (image->cols - 1) / 2.0, cy = (image->rows - 1) / 2.0;
  const int attempts = how.kind == AugmentKind::Uniform ? 20 : 100;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const RigidTransform t = draw_transform(how, image->rows, image->cols, rng_state);
    const double a = t.angle, tx = t.tx, ty = t.ty;
    const double ca = std::cos(a), sa = std::sin(a);
    // Forward map of a pixel centre: p' = R(a) (p - c) + c + t.
    auto fwd = [&](Pixel p) {
      const double dx = p.col - cx, dy = p.row - cy;
      return Pixel{static_cast<int>(std::lround(ca * dx - sa * dy + cx + tx)),
                   static_cast<int>(std::lround(sa * dx + ca * dy + cy + ty))};
    };
    const Pixel pick = fwd(label->pick), place = fwd(label->place);
    if (!image->contains(pick) || !image->contains(place)) continue;
    LearnImage out = *image;
    const std::array<float, 4> empty = fill_values(*image, how.fill);
    for (int r = 0; r < image->rows; ++r)
      for (int c = 0; c < image->cols; ++c) {
        // Inverse map: p = R(-a) (p' - c - t) + c.
        const double dx = c - cx - tx, dy = r - cy - ty;
        const Pixel src{static_cast<int>(std::lround(ca * dx + sa * dy + cx)),
                        static_cast<int>(std::lround(-sa * dx + ca * dy + cy))};
        const bool in = image->contains(src);
        for (int k = 0; k < 4; ++k)
          out.at(k, c, r) = in ? image->at(k, src.col, src.row) : empty[k];
      }
    *image = std::move(out);
    label->pick = pick;
    label->place = place;
    return;
  }
}

}  // namespace ink
