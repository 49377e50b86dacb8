// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// One hash of a World's motion state for the tests that compare runs bit for bit (threads,
// restarts): FNV-1a over the raw bytes of every position, orientation (x, y, z, w) and
// velocity, shape type by shape type.

#include <cstddef>
#include <cstdint>

#include "grainpack/detail/fnv1a.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/packing/container.hpp"

namespace grainpack_test {

template <grainpack::Shape... Ws>
std::uint64_t motion_hash(const grainpack::World<Ws...>& world) {
  grainpack::detail::Fnv1a64 h;
  grainpack::detail::for_each_particle_set(world, [&](const auto& set) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      h.doubles(set.position[i].data(), 3);
      h.doubles(set.orientation[i].coeffs().data(), 4);
      h.doubles(set.velocity[i].data(), 3);
    }
  });
  return h.value();
}

}  // namespace grainpack_test
