// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <cstddef>
#include <cstdint>

namespace grainpack::detail {

/// FNV-1a, 64 bits (Fowler, Noll, Vo; the IETF draft's offset basis and prime), over raw bytes
/// fed in any number of pieces: the checksum of io/checkpoint.hpp and the state hashes of the
/// determinism tests. Not a cryptographic hash.
class Fnv1a64 {
 public:
  static constexpr std::uint64_t offset_basis = 14695981039346656037ull;
  static constexpr std::uint64_t prime = 1099511628211ull;

  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= p[i];
      hash_ *= prime;
    }
  }
  /// The raw bytes of `count` doubles (so -0.0 and +0.0, or two NaNs, hash apart).
  void doubles(const double* values, std::size_t count) { bytes(values, count * sizeof(double)); }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = offset_basis;
};

/// FNV-1a, 64 bits, of `size` bytes.
inline std::uint64_t fnv1a64(const unsigned char* data, std::size_t size) {
  Fnv1a64 hash;
  hash.bytes(data, size);
  return hash.value();
}

}  // namespace grainpack::detail
