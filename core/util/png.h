#pragma once
// Minimal PNG encoder (RGB8), enough for heightmap/plan pictures; zlib does the deflate.

#include <cstdint>
#include <string>
#include <vector>

namespace ink {

/// Encodes a row-major RGB8 image (row 0 first) as PNG bytes.
std::string encode_png_rgb8(int width, int height, const std::vector<std::uint8_t>& rgb);

/// Encodes and writes atomically; throws ink::Error on failure.
void write_png_rgb8(const std::string& path, int width, int height,
                    const std::vector<std::uint8_t>& rgb);

}  // namespace ink
