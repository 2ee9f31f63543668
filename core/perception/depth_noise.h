#pragma once
// Optional depth noise of a simulated RGB-D camera (seeded, deterministic).

#include <cstdint>

#include "core/perception/rgbd_image.h"

namespace ink {

/// Gaussian depth noise: sigma(z) = sigma0 + sigma_z2 * z^2 (meters), like a stereo sensor.
/// A D415 at 1 m is about 1 mm (sigma0 = 0.0002, sigma_z2 = 0.0008). Zero disables it.
struct DepthNoise {
  double sigma0 = 0.0;    ///< meters
  double sigma_z2 = 0.0;  ///< meters per square meter of depth
  /// True when the noise is non-zero.
  bool enabled() const { return sigma0 > 0 || sigma_z2 > 0; }
};

/// Adds noise to every valid depth pixel; the same seed gives the same noise.
void apply_depth_noise(const DepthNoise& noise, std::uint64_t seed, RgbdImage* image);

}  // namespace ink
