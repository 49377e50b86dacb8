// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Fuzz target: the CSV particle-list reader (io/csv.hpp, read_particle_csv) on arbitrary text.
// Contract: bad text throws std::runtime_error naming the file and, for a bad row, its line;
// never a crash, a sanitizer report or another exception type. A list that reads has only
// finite numbers, sizes, volumes and areas > 0 and unit quaternions, no more particles than
// lines, and reads back the same after being written out again as rows.
// Seeds (tests/fuzz/corpus/csv/): lists written by write_particle_csv for a few mixed
// structures (m and mm, CRLF line ends), plus truncated and damaged copies.

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "byte_reader.hpp"
#include "grainpack/io/csv.hpp"

namespace {

const std::string file_name = "fuzz.csv";

/// The rows of `list` as write_particle_csv writes them (the header stated by the list).
std::string rows_of(const grainpack::CsvParticleList& list) {
  std::string text = "id,shape_type,shape,size,x,y,z,qw,qx,qy,qz,volume,surface_area\n";
  for (const auto& p : list.particles) {
    grainpack::detail::append_number(text, p.id);
    text += ',';
    grainpack::detail::append_number(text, p.shape_type);
    text += ',';
    text += p.shape;
    const auto& q = p.orientation;
    for (const double v : {p.size, p.position.x(), p.position.y(), p.position.z(), q.w(), q.x(), q.y(),
                           q.z(), p.volume, p.surface_area}) {
      text += ',';
      grainpack::detail::append_number(text, v);
    }
    text += '\n';
  }
  return text;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  grainpack::CsvParticleList list;
  try {
    list = grainpack::detail::parse_particle_csv(text, file_name);
  } catch (const std::runtime_error& error) {
    GRAINPACK_FUZZ_REQUIRE(std::strstr(error.what(), file_name.c_str()) != nullptr);
    return 0;
  }
  std::size_t lines = 1;
  for (const char c : text) lines += c == '\n';
  GRAINPACK_FUZZ_REQUIRE(list.particles.size() < lines);
  for (const auto& p : list.particles) {
    GRAINPACK_FUZZ_REQUIRE(p.position.allFinite() && p.orientation.coeffs().allFinite());
    GRAINPACK_FUZZ_REQUIRE(std::isfinite(p.size) && p.size > 0.0);
    GRAINPACK_FUZZ_REQUIRE(std::isfinite(p.volume) && p.volume > 0.0);
    GRAINPACK_FUZZ_REQUIRE(std::isfinite(p.surface_area) && p.surface_area > 0.0);
    GRAINPACK_FUZZ_REQUIRE(std::abs(p.orientation.norm() - 1.0) <= 1e-6);
    GRAINPACK_FUZZ_REQUIRE(p.shape.find(',') == std::string::npos && p.shape.find('\n') == std::string::npos);
  }
  // Written out again, the rows read back bit for bit.
  const grainpack::CsvParticleList again = grainpack::detail::parse_particle_csv(rows_of(list), file_name);
  GRAINPACK_FUZZ_REQUIRE(again.particles.size() == list.particles.size());
  for (std::size_t i = 0; i < list.particles.size(); ++i) {
    const auto& a = list.particles[i];
    const auto& b = again.particles[i];
    GRAINPACK_FUZZ_REQUIRE(a.id == b.id && a.shape_type == b.shape_type && a.shape == b.shape);
    for (int k = 0; k < 3; ++k) GRAINPACK_FUZZ_REQUIRE(same_bits(a.position[k], b.position[k]));
    for (int k = 0; k < 4; ++k) GRAINPACK_FUZZ_REQUIRE(same_bits(a.orientation.coeffs()[k], b.orientation.coeffs()[k]));
    GRAINPACK_FUZZ_REQUIRE(same_bits(a.size, b.size) && same_bits(a.volume, b.volume) &&
                           same_bits(a.surface_area, b.surface_area));
  }
  return 0;
}
