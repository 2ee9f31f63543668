#pragma once
// The framing shared by the learning part's binary files (demonstrations, checkpoints):
//   8-byte magic | u32 format version | u32 header length | JSON header | payload
// little-endian. Private to core/learning (includes nlohmann/json).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

namespace ink::binfile {

/// Appends `v`'s bytes to `s` (little-endian hosts only: x86-64, aarch64).
template <typename T>
void put(std::string* s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s->append(b, sizeof(T));
}

/// Reads a T at *pos and advances it; false when the text is too short.
template <typename T>
bool get(const std::string& s, std::size_t* pos, T* v) {
  if (*pos + sizeof(T) > s.size()) return false;
  std::memcpy(v, s.data() + *pos, sizeof(T));
  *pos += sizeof(T);
  return true;
}

/// Magic, version and header: the start of a file (the payload is appended by the caller).
std::string begin(const char (&magic)[8], std::uint32_t version, const nlohmann::json& header);

/// What read_header() found.
struct Header {
  std::uint32_t version = 0;  ///< format version (1 .. max_version)
  nlohmann::json json;        ///< the JSON header, an object whose "format" is checked
  std::size_t payload = 0;    ///< offset of the payload in the file text
};

/// Checks magic, version (1..max_version), the header's JSON and its "format" field.
/// Throws ink::Error naming `path` and the field ("", "header", "version", "format").
/// `what` names the kind of file in messages ("demonstration file", "checkpoint").
Header read_header(const std::string& text, const std::string& path, const char (&magic)[8],
                   std::uint32_t max_version, const char* format, const char* what);

}  // namespace ink::binfile
