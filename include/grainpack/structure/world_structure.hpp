// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// The World as a structure source: with this header included, every writer of io/ and every
// function of structure/packing_statistics.hpp accepts a World where it accepts a StructureView.
// No other header of structure/ or analysis/ names the World, so host codes with their own
// stepper use them unchanged.

#include <tuple>

#include "grainpack/analysis/structure.hpp"
#include "grainpack/dem/world.hpp"

namespace grainpack {

/// A view of the World's particles (no copy) and its periodic domain. Invalidated by the next
/// add() or step() of the World.
template <Shape... Shapes>
StructureView<Shapes...> structure_of(const World<Shapes...>& world) {
  return StructureView<Shapes...>(
      std::tuple<ParticleSpan<Shapes>...>(ParticleSpan<Shapes>{
          world.template particles<Shapes>().shape, world.template particles<Shapes>().position,
          world.template particles<Shapes>().orientation,
          world.template particles<Shapes>().velocity, world.template particles<Shapes>().id,
          world.template particles<Shapes>().tag}...),
      world.def().domain);
}

}  // namespace grainpack
