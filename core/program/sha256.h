#pragma once
// SHA-256 (FIPS 180-4), small and dependency-free; used to hash plans and programs.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace ink {

/// Incremental SHA-256. update() any number of times, then digest() once.
class Sha256 {
 public:
  /// A fresh hash state.
  Sha256();
  /// Feeds bytes.
  void update(const void* data, std::size_t size);
  /// Feeds a string's bytes.
  void update(const std::string& s) { update(s.data(), s.size()); }
  /// Finishes and returns the 32-byte digest (the object must not be updated afterwards).
  std::array<std::uint8_t, 32> digest();
  /// Finishes and returns the digest as 64 lowercase hex characters.
  std::string hex_digest();
  /// One-shot hex digest of a string.
  static std::string hex(const std::string& data);

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buf_{};
  std::size_t buf_len_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace ink
