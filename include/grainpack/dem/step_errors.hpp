// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// The errors World::step() stops with: each names the step, the particles or wall, and the
// limit that was passed. Out of line and cold, so that the checks cost a compare in the loops.

#include <cstddef>
#include <stdexcept>
#include <string>

#include "grainpack/detail/validate.hpp"

namespace grainpack::detail {

/// What to change when an overlap passes WorldDef::max_overlap.
inline constexpr const char* overlap_remedy =
    ". The contacts are too soft for the impact speeds or loads: raise Material::youngs_modulus "
    "(youngs_modulus_for_overlap gives it for a target overlap and impact speed, e.g. the fall speed "
    "sqrt(2 g h) of a pour from height h), or insert lower or slower; WorldDef::max_overlap raises the limit";

[[noreturn, gnu::noinline, gnu::cold]] inline void particle_blow_up(std::size_t step, std::size_t id,
                                                                    const std::string& what) {
  throw std::runtime_error("World::step: blow-up at step " + std::to_string(step) + ": particle " +
                           std::to_string(id) + " " + what);
}

[[noreturn, gnu::noinline, gnu::cold]] inline void particle_runs_away(std::size_t step, std::size_t id, double speed,
                                                                      double dt, double bounding, double limit) {
  particle_blow_up(step, id,
                   "runs away at " + to_text(speed) + " m/s, " + to_text(speed * dt / bounding) +
                       " of its bounding radius per step (limit " + to_text(limit) +
                       "). The time step is too long for the contact stiffness: lower WorldDef::time_step "
                       "(0 picks 0.2 of the Rayleigh step) or Material::youngs_modulus; "
                       "WorldDef::max_step_displacement raises the limit");
}

[[noreturn, gnu::noinline, gnu::cold]] inline void pair_overlap_blow_up(std::size_t step, std::size_t id_a,
                                                                        std::size_t id_b, double relative,
                                                                        double limit) {
  throw std::runtime_error("World::step: blow-up at step " + std::to_string(step) + ": particles " +
                           std::to_string(id_a) + " and " + std::to_string(id_b) + " overlap by " +
                           to_text(relative) + " of the smaller equivalent radius (limit " + to_text(limit) + ")" +
                           overlap_remedy);
}

[[noreturn, gnu::noinline, gnu::cold]] inline void unresolved_contact(std::size_t step, std::size_t id_a,
                                                                      std::size_t id_b) {
  throw std::runtime_error(
      "World::step: the contact of particles " + std::to_string(id_a) + " and " + std::to_string(id_b) +
      " at step " + std::to_string(step) +
      " could not be resolved in either argument order (the general GJK/EPA path did not converge); "
      "it is not applied as an overlap. Try a larger WorldDef::narrowphase.max_support_calls (libccd) "
      "or certified_max_calls (host shapes), or a smaller time step");
}

[[noreturn, gnu::noinline, gnu::cold]] inline void wall_overlap_blow_up(std::size_t step, std::size_t id,
                                                                        std::size_t wall, double relative,
                                                                        double limit) {
  throw std::runtime_error("World::step: blow-up at step " + std::to_string(step) + ": particle " +
                           std::to_string(id) + " overlaps wall " + std::to_string(wall) + " by " +
                           to_text(relative) + " of its equivalent radius (limit " + to_text(limit) + ")" +
                           overlap_remedy);
}

}  // namespace grainpack::detail
