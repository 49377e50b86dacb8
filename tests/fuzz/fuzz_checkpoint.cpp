// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Fuzz target: the checkpoint reader (io/checkpoint.hpp) on arbitrary bytes, for a World of
// spheres, ellipsoids and polyhedra. The first byte picks how the rest is used:
//   bit 0 clear: the rest is a whole checkpoint file (header checked: magic, version, length,
//                checksum); set: the rest is a payload and gets a correct header, so the fuzzer
//                reaches the payload parser without forging FNV-1a checksums;
//   bit 1:       the caller asks for one Rng after the World (else none).
// Contract: bad bytes throw std::runtime_error naming the file; never a crash, a sanitizer
// report, an allocation beyond a small multiple of the input, or another exception type. A
// World that loads saves back to the same payload (when every shape was rebuilt exactly), and
// a few steps of it either run or throw a std::exception (never crash).
// Seeds (tests/fuzz/corpus/checkpoint/): checkpoints written by save_checkpoint for small
// worlds (empty; spheres; mixed shapes in contact with walls and a periodic axis; with an
// Rng), each as a whole file and as a payload, plus truncated and bit-flipped copies.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "byte_reader.hpp"
#include "grainpack/io/checkpoint.hpp"

namespace {

using MixedWorld = grainpack::World<grainpack::Sphere, grainpack::Ellipsoid, grainpack::ConvexPolyhedron>;
const std::string file_name = "fuzz.gpck";

template <class... Extra>
void check_load(const std::vector<unsigned char>& file_bytes, Extra&... extra) {
  std::vector<unsigned char> payload;
  try {
    payload = grainpack::detail::checkpoint_payload(file_bytes, file_name);
  } catch (const std::runtime_error& error) {
    GRAINPACK_FUZZ_REQUIRE(std::strstr(error.what(), file_name.c_str()) != nullptr);
    return;
  }
  std::size_t inexact = 0;
  MixedWorld world;
  try {
    world = grainpack::detail::read_world_payload<MixedWorld>(payload, file_name, nullptr, &inexact,
                                                               extra...);
  } catch (const std::runtime_error& error) {
    GRAINPACK_FUZZ_REQUIRE(std::strstr(error.what(), file_name.c_str()) != nullptr);
    return;
  }
  // Saving what loaded and loading that again is a fixed point: the reader and the writer agree
  // on every field (the first save may normalise, e.g. the domain the state carries wins over
  // the WorldDef's, and polyhedra are rebuilt).
  const std::vector<unsigned char> saved = grainpack::detail::checkpoint_payload_of(world, extra...);
  const MixedWorld again =
      grainpack::detail::read_world_payload<MixedWorld>(saved, file_name, nullptr, &inexact, extra...);
  if (inexact == 0) GRAINPACK_FUZZ_REQUIRE(grainpack::detail::checkpoint_payload_of(again, extra...) == saved);
  // The loaded state is usable: stepping runs or reports a clear error. Bounded: few particles.
  // (A corrupt pair index once passed load_state and crashed the next step:
  // regression_step_pair_index_out_of_range.)
  if (world.size() <= 32) {
    try {
      world.step(2);
    } catch (const std::exception&) {
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  std::vector<unsigned char> bytes(data + 1, data + size);
  if (mode & 1) {
    std::vector<unsigned char> file = grainpack::detail::checkpoint_header(bytes);
    file.insert(file.end(), bytes.begin(), bytes.end());
    bytes = std::move(file);
  }
  if (mode & 2) {
    grainpack::Rng rng;
    check_load(bytes, rng);
  } else {
    check_load(bytes);
  }
  return 0;
}
