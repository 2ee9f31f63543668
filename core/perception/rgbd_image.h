#pragma once
// One colour + depth frame of a camera.

#include <cstdint>
#include <vector>

namespace ink {

/// Row-major colour (RGB8) and depth image. Depth is the camera-frame z in meters (not the
/// ray length); 0 means no return.
struct RgbdImage {
  int width = 0;                  ///< pixels
  int height = 0;                 ///< pixels
  std::vector<std::uint8_t> rgb;  ///< 3 * width * height
  std::vector<float> depth;       ///< width * height

  /// Allocates a black image with no depth returns.
  void resize(int w, int h) {
    width = w;
    height = h;
    rgb.assign(static_cast<std::size_t>(w) * h * 3, 0);
    depth.assign(static_cast<std::size_t>(w) * h, 0.0f);
  }
};

}  // namespace ink
