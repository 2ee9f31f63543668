#include "core/perception/depth_noise.h"

#include <cmath>
#include <random>

namespace ink {

void apply_depth_noise(const DepthNoise& noise, std::uint64_t seed, RgbdImage* image) {
  if (!noise.enabled()) return;
  std::mt19937_64 rng(seed);
  // Box-Muller on raw engine output, so the values do not depend on the standard library's
  // distribution implementation.
  auto uniform = [&rng]() {
    return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  };
  for (float& z : image->depth) {
    if (z <= 0) continue;
    const double g =
        std::sqrt(-2.0 * std::log(uniform())) * std::cos(6.283185307179586 * uniform());
    const double s = noise.sigma0 + noise.sigma_z2 * z * z;
    z = static_cast<float>(std::max(1e-4, z + g * s));
  }
}

}  // namespace ink
