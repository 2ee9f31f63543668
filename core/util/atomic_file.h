#pragma once
// Whole-file reads and atomic writes (temp file in the same folder + fsync + rename).

#include <cstddef>
#include <string>

namespace ink {

/// Writes `data` to `path` atomically: readers see the old file or the new one, never a mix.
/// Throws ink::Error naming the path on failure; the old file is left untouched.
void write_file_atomic(const std::string& path, const std::string& data);

/// Reads a whole file; throws ink::Error if it cannot be read or exceeds `max_bytes`.
std::string read_file(const std::string& path, std::size_t max_bytes);

}  // namespace ink
