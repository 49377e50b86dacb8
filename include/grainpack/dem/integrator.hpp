// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Velocity Verlet for a ParticleSet: the first half kick and drift (with the symplectic
// rotation of rigid_body.hpp), and the second half kick with the blow-up checks of the new
// state. Each particle is independent, so any range of them may run on any thread.

#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/dem/particle_set.hpp"
#include "grainpack/dem/rigid_body.hpp"
#include "grainpack/dem/step_errors.hpp"
#include "grainpack/shapes/periodic_domain.hpp"

namespace grainpack::detail {

/// The angular velocity of every particle from its angular momentum and orientation.
template <class Set>
void update_angular_velocity(Set& set) {
  for (std::size_t i = 0; i < set.size(); ++i) {
    set.angular_velocity[i] = angular_velocity_from_momentum(set.orientation[i] * set.principal_to_body[i],
                                                             set.angular_momentum[i], set.inverse_moments[i]);
  }
}

/// First half kick (h = dt / 2) and drift of particles [begin, end), positions wrapped into the
/// periodic domain. True if one of them moved more than `half_skin` of its bounding radius from
/// its `reference` position (the candidate pairs must be rebuilt).
template <class Set>
[[gnu::flatten]] bool kick_and_drift(Set& set, std::size_t begin, std::size_t end, double h, double dt,
                                     double half_skin, const PeriodicDomain& domain,
                                     const std::vector<Vec3>& reference) {
  const bool periodic = domain.any_periodic();
  bool moved_far = false;
  for (std::size_t i = begin; i < end; ++i) {
    set.velocity[i] += set.force[i] * (set.inverse_mass[i] * h);
    set.angular_momentum[i] += set.torque[i] * h;
    set.position[i] += set.velocity[i] * dt;
    if (is_isotropic(set.inverse_moments[i])) {  // any frame is principal: skip the change
      rotate_isotropic(set.orientation[i], set.angular_momentum[i], set.inverse_moments[i][0], dt);
      set.angular_velocity[i] = set.angular_momentum[i] * set.inverse_moments[i][0];
    } else {
      const Eigen::Quaterniond to_body = set.principal_to_body[i];
      Eigen::Quaterniond principal = set.orientation[i] * to_body;
      rotate_free(principal, set.angular_momentum[i], set.inverse_moments[i], dt);
      set.orientation[i] = principal * to_body.conjugate();
      renormalize(set.orientation[i]);
      set.angular_velocity[i] = angular_velocity_from_momentum(principal, set.angular_momentum[i], set.inverse_moments[i]);
    }
    Vec3 moved;
    if (periodic) {
      set.position[i] = domain.wrap(set.position[i]);
      moved = domain.nearest_image(reference[i], set.position[i]) - reference[i];
    } else {
      moved = set.position[i] - reference[i];
    }
    // The negated test also catches NaN: a non-finite particle forces a rebuild, and the
    // blow-up check of this step reports it.
    if (!(moved.squaredNorm() < half_skin * half_skin * set.bounding_radius[i] * set.bounding_radius[i])) {
      moved_far = true;
    }
  }
  return moved_far;
}

/// The second half kick of particle i, then the blow-up checks of its new state: finite, and
/// moving at most `max_step_displacement` of its bounding radius per step.
template <class Set>
[[gnu::always_inline]] inline void final_kick(Set& set, std::size_t i, double h, double dt,
                                              double max_step_displacement, std::size_t step) {
  set.velocity[i] += set.force[i] * (set.inverse_mass[i] * h);
  set.angular_momentum[i] += set.torque[i] * h;
  set.angular_velocity[i] = is_isotropic(set.inverse_moments[i])
                                ? Vec3(set.angular_momentum[i] * set.inverse_moments[i][0])
                                : angular_velocity_from_momentum(set.orientation[i] * set.principal_to_body[i],
                                                                 set.angular_momentum[i], set.inverse_moments[i]);
  const double reach = max_step_displacement * set.bounding_radius[i];
  const bool finite = set.position[i].allFinite() && set.velocity[i].allFinite() &&
                      set.angular_momentum[i].allFinite() && set.orientation[i].coeffs().allFinite();
  if (!finite) particle_blow_up(step, set.id[i], "has a non-finite position, orientation or velocity");
  // Squared, so that the square root is taken only for the message.
  if (!(set.velocity[i].squaredNorm() * (dt * dt) <= reach * reach)) {
    particle_runs_away(step, set.id[i], set.velocity[i].norm(), dt, set.bounding_radius[i], max_step_displacement);
  }
}

}  // namespace grainpack::detail
