// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// What a World is configured with (WorldDef) and the check of it.

#include <cmath>

#include "grainpack/contact/ccd.hpp"  // NarrowphaseSettings
#include "grainpack/detail/validate.hpp"
#include "grainpack/executor.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/periodic_domain.hpp"

namespace grainpack {

/// The contact force law every contact of a World uses.
enum class ContactLawKind {
  hertz_mindlin,          ///< HertzMindlin from the two materials (E, nu, e, mu, mu_r)
  linear_spring_dashpot,  ///< LinearSpringDashpot with WorldDef's stiffnesses and the materials' e, mu, mu_r
};

/// Configuration of a World, an aggregate with defaults: `WorldDef{.gravity = {0, 0, -9.81},
/// .time_step = 1e-6}`. SI units.
struct WorldDef {
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  ///< m/s^2
  /// s; 0 picks 0.2 of the Rayleigh step (Hertz) or 1/50 of the linear contact duration, from the
  /// particles present at the first step(); see World::critical_time_step().
  double time_step = 0.0;
  ContactLawKind contact_law = ContactLawKind::hertz_mindlin;
  double linear_normal_stiffness = 1.0e4;          ///< N/m (linear law only)
  double linear_tangential_stiffness_ratio = 2.0 / 7.0;  ///< k_t / k_n (linear law only)
  bool allow_tension = true;  ///< false clips the normal force at 0 (see HertzMindlin)
  /// Cundall's non-viscous local damping (Cundall 1987; Yade's NewtonIntegrator): each force and
  /// torque component is reduced by damping |F_i| when it drives the motion. In [0, 1); 0 off.
  /// For quasi-static packing only: it is not a physical dissipation, and it resists
  /// rearrangement like a friction (frictionless jams stop lower with it; see the README).
  double local_damping = 0.0;
  /// Periodic axes and their period [lower, upper); non-periodic axes are unbounded (add walls).
  /// Along a periodic axis the period must exceed 4 (1 + neighbor_skin) x the largest bounding
  /// radius, so that a pair touches through one image only.
  PeriodicDomain domain{};
  /// Verlet skin as a fraction of each particle's bounding radius: candidate pairs are rebuilt
  /// only when a particle has moved more than half of it.
  double neighbor_skin = 0.2;
  /// Blow-up limits: overlap / (smaller volume-equivalent radius), and distance moved in one
  /// step / bounding radius. Beyond either, step() throws std::runtime_error.
  double max_overlap = 0.25;
  double max_step_displacement = 0.5;
  NarrowphaseSettings narrowphase{};
  /// Threads step() uses: 1 runs everything on the caller, 0 all hardware threads. The state
  /// is bit for bit the same on any count (each contact writes only its own record; each
  /// particle sums its contacts in a fixed order).
  unsigned threads = 1;
  /// A host's own parallel-for (its thread pool), used instead of grainpack's ThreadPool when
  /// set; `threads` then only sizes the chunks.
  ParallelFor parallel_for{};
};

/// Throws std::invalid_argument naming the first member of `def` out of its range.
inline void validate(const WorldDef& def) {
  constexpr const char* where = "WorldDef";
  detail::require_finite(where, "gravity.x", def.gravity.x());
  detail::require_finite(where, "gravity.y", def.gravity.y());
  detail::require_finite(where, "gravity.z", def.gravity.z());
  detail::require_non_negative(where, "time_step", def.time_step);
  detail::require_positive(where, "linear_normal_stiffness", def.linear_normal_stiffness);
  detail::require_non_negative(where, "linear_tangential_stiffness_ratio",
                               def.linear_tangential_stiffness_ratio);
  detail::require_in_range(where, "local_damping", def.local_damping, 0.0, 0.999);
  detail::require_positive(where, "neighbor_skin", def.neighbor_skin);
  detail::require_positive(where, "max_overlap", def.max_overlap);
  detail::require_positive(where, "max_step_displacement", def.max_step_displacement);
  const auto law = static_cast<unsigned>(def.contact_law);
  if (law > static_cast<unsigned>(ContactLawKind::linear_spring_dashpot)) {
    detail::throw_invalid(where, "contact_law", static_cast<double>(law), "hertz_mindlin or linear_spring_dashpot");
  }
  const NarrowphaseSettings& np = def.narrowphase;
  if (static_cast<unsigned>(np.method) > static_cast<unsigned>(NarrowphaseMethod::certified)) {
    detail::throw_invalid(where, "narrowphase.method", static_cast<double>(np.method),
                          "automatic, gjk_epa, mpr or certified");
  }
  detail::require_positive(where, "narrowphase.epa_tolerance", np.epa_tolerance);
  detail::require_positive(where, "narrowphase.mpr_tolerance", np.mpr_tolerance);
  detail::require_positive(where, "narrowphase.dist_tolerance", np.dist_tolerance);
  detail::require_positive(where, "narrowphase.certified_tolerance", np.certified_tolerance);
  if (np.certified_max_calls == 0) detail::throw_invalid(where, "narrowphase.certified_max_calls", 0.0, ">= 1");
  if (np.gjk_max_iterations == 0) detail::throw_invalid(where, "narrowphase.gjk_max_iterations", 0.0, ">= 1");
  if (np.max_support_calls < 2) {
    detail::throw_invalid(where, "narrowphase.max_support_calls", static_cast<double>(np.max_support_calls), ">= 2");
  }
  for (int a = 0; a < 3; ++a) {
    if (def.domain.periodic[a] && !(std::isfinite(def.domain.lower[a]) && std::isfinite(def.domain.upper[a]))) {
      detail::throw_invalid(where, "periodic domain bound", def.domain.periodic[a] ? def.domain.lower[a] : 0.0,
                            "finite lower and upper bounds on a periodic axis");
    }
    if (def.domain.periodic[a] && !(def.domain.upper[a] > def.domain.lower[a])) {
      detail::throw_invalid(where, "periodic domain length",
                            def.domain.upper[a] - def.domain.lower[a], "> 0");
    }
  }
  if (def.threads > 4096) detail::throw_invalid(where, "threads", def.threads, "0 (all hardware threads) to 4096");
}

}  // namespace grainpack
