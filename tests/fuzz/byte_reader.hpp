// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Turns fuzzer bytes into numbers, deliberately including the awkward ones (NaN, infinities,
// signed zeros, huge, tiny, subnormal, repeats), and the contract check shared by the targets.
//
// Every read consumes input, so reads must be sequenced: one read per statement (into a named
// local), never two in one argument list or one operator expression such as
// Vec3(in.scalar(1), in.scalar(1), in.scalar(1)) or byte() | (byte() << 8). C++ leaves that
// order unspecified (for arguments clang goes left to right, g++ right to left), so an input
// would decode to different cases under the two compilers, and the g++ corpus replay would not
// test what clang's fuzzer saved. Reads are written left to right, clang's order, which the
// checked-in corpora were made with; read_vec3 below reads x, then y, then z. The same holds
// for draws from an Rng seeded by the input (random_unit_vector(rng) * uniform(rng, ...)).

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace grainpack::fuzz {

/// A broken contract: print what and where, then abort so that libFuzzer (or the corpus replay
/// test) records the input as a crash.
[[noreturn]] inline void contract_violation(const char* what, const char* file, int line) {
  std::fprintf(stderr, "contract violation at %s:%d: %s\n", file, line, what);
  std::abort();
}

}  // namespace grainpack::fuzz

#define GRAINPACK_FUZZ_REQUIRE(condition)                                                 \
  do {                                                                                    \
    if (!(condition)) ::grainpack::fuzz::contract_violation(#condition, __FILE__, __LINE__); \
  } while (false)

namespace grainpack::fuzz {

/// Reads fuzzer bytes front to back; past the end every read gives zero bytes, so any input,
/// even an empty one, decodes to a complete request.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  /// When false, scalar() never yields NaN or an infinity (it still yields 0, huge, tiny and
  /// subnormal values), so that the fuzzer also explores valid but extreme inputs.
  bool allow_non_finite = true;

  std::uint8_t byte() { return position_ < size_ ? data_[position_++] : 0; }
  std::uint16_t u16() {
    const std::uint8_t low = byte();  // first, as clang sequenced byte() | (byte() << 8)
    const std::uint8_t high = byte();
    return static_cast<std::uint16_t>(low | (high << 8));
  }
  std::uint64_t u64() {
    std::uint64_t value = 0;
    for (int i = 0; i < 8; ++i) value |= static_cast<std::uint64_t>(byte()) << (8 * i);
    return value;
  }
  bool exhausted() const { return position_ >= size_; }

  /// A number of order `typical` most of the time (tag bytes 32..255: a 16-bit fraction of
  /// +-typical), otherwise one of the awkward values chosen by the tag.
  double scalar(double typical) {
    const std::uint8_t tag = byte();
    double value;
    if (tag >= 32) {
      value = typical * (static_cast<double>(static_cast<std::int16_t>(u16())) / 32768.0);
    } else if (tag < 8) {
      value = special(tag);
    } else if (tag < 16) {
      value = last_;  // duplicates: coincident points, equal axes, repeated coordinates
    } else if (tag < 24) {
      value = std::bit_cast<double>(u64());  // any bit pattern
    } else {
      // A signed power of ten from 1e-320 to 1e308, times a small mantissa.
      const int exponent = static_cast<int>(u16() % 629) - 320;
      const double mantissa = 1.0 + static_cast<double>(byte()) / 256.0;
      value = (tag & 1 ? -1.0 : 1.0) * mantissa * std::pow(10.0, exponent);
    }
    if (!allow_non_finite && !std::isfinite(value)) value = typical;
    last_ = value;
    return value;
  }

  /// A value in [0, 1] (16-bit resolution), never special: for proportions of a range.
  double unit() { return static_cast<double>(u16()) / 65535.0; }

 private:
  static double special(std::uint8_t tag) {
    switch (tag) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return std::numeric_limits<double>::infinity();
      case 2: return -std::numeric_limits<double>::infinity();
      case 3: return 0.0;
      case 4: return -0.0;
      case 5: return 1e300;
      case 6: return 1e-300;
      default: return 5e-320;  // subnormal
    }
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
  double last_ = 1.0;
};

/// Three scalar(typical) reads as a vector (Vec3): x, then y, then z, each its own statement.
template <class Vector>
Vector read_vec3(ByteReader& in, double typical) {
  const double x = in.scalar(typical);
  const double y = in.scalar(typical);
  const double z = in.scalar(typical);
  return Vector(x, y, z);
}

}  // namespace grainpack::fuzz
