// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "grainpack/detail/validate.hpp"
#include "grainpack/dem/material.hpp"
#include "grainpack/shapes/concepts.hpp"

// Contact force laws: pure functions of the overlap, the relative motion at the contact point and
// the tangential history. Sign convention: the normal n points from body A to body B, the force
// returned acts on B at the contact point, and A receives its opposite.

namespace grainpack {

/// Damping ratio zeta of the linear oscillator whose coefficient of restitution is e:
/// e = exp(-pi zeta / sqrt(1 - zeta^2)), so zeta = -ln e / sqrt(pi^2 + ln^2 e) (exact; e = 0 gives
/// critical damping, zeta = 1). Throws unless 0 <= e <= 1.
inline double restitution_damping_ratio(double restitution) {
  detail::require_in_range("restitution_damping_ratio", "restitution", restitution, 0.0, 1.0);
  if (restitution == 0.0) return 1.0;
  const double log_e = std::log(restitution);
  return -log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
}

/// Relative motion at one contact, in the world frame.
struct ContactKinematics {
  double overlap = 0.0;                     ///< delta >= 0, m
  Vec3 normal = Vec3::UnitX();              ///< unit, from A towards B
  Vec3 relative_velocity = Vec3::Zero();    ///< velocity of B minus that of A at the contact point
  Vec3 relative_angular_velocity = Vec3::Zero();  ///< omega_B - omega_A, rad/s
  double effective_mass = 1.0;              ///< m* = mA mB / (mA + mB); mA for a wall
  double effective_radius = 1.0;            ///< R* = RA RB / (RA + RB); RA for a flat wall
  /// I* = IA IB / (IA + IB) (scalar moments): caps the rolling torque so that one step cannot
  /// reverse the relative rolling, which removes the chatter of the constant-torque model.
  double effective_inertia = std::numeric_limits<double>::infinity();
  /// How far `relative_velocity` lags the positions, s: dt/2 for the half-step velocity of
  /// velocity Verlet. The normal damping then acts on the end-of-step normal velocity, solved
  /// for the pair, u = (u_lag + lag F_el / m*) / (1 + lag c / m*): implicit, so the dissipation
  /// is second-order accurate instead of first (0: velocities are synchronous).
  double velocity_lag = 0.0;
};

namespace detail {

/// Normal relative speed (> 0 separating) at which to evaluate the damping c u, see
/// ContactKinematics::velocity_lag.
inline double damped_normal_speed(const ContactKinematics& k, double elastic_force, double damping) {
  const double u = k.normal.dot(k.relative_velocity);
  if (!(k.velocity_lag > 0.0)) return u;
  const double lag = k.velocity_lag / k.effective_mass;
  return (u + lag * elastic_force) / (1.0 + lag * damping);
}

}  // namespace detail

/// Result of a contact law.
struct ContactForce {
  Vec3 force = Vec3::Zero();                    ///< on B, at the contact point; A gets -force
  Vec3 rolling_torque = Vec3::Zero();           ///< pure torque on B; A gets -rolling_torque
  Vec3 tangential_displacement = Vec3::Zero();  ///< history to pass in at the next step
  double normal_force = 0.0;                    ///< n . force (> 0 repulsive)
  double elastic_energy = 0.0;                  ///< energy stored in the normal and tangential springs
  bool sliding = false;                         ///< the Coulomb limit was reached
};

/// Linear spring-dashpot (Cundall & Strack 1979) with Coulomb friction and a tangential spring.
///
/// F_n = k_n delta + c_n (-v_n), c_n = 2 zeta sqrt(m* k_n): the restitution of an isolated
/// collision is exactly `restitution` when the contact ends at delta = 0 (tension allowed).
struct LinearSpringDashpot {
  double normal_stiffness = 1.0e4;      ///< k_n, N/m
  double tangential_stiffness = 2.0e3;  ///< k_t, N/m (2/7 k_n matches the normal and tangential periods of a sphere)
  double damping_ratio = 0.0;           ///< zeta, see restitution_damping_ratio()
  double friction = 0.5;                ///< Coulomb coefficient mu
  double rolling_friction = 0.0;        ///< mu_r: rolling torque mu_r R* F_n
  bool allow_tension = true;  ///< false clips F_n at 0 (then e exceeds the input; Schwager & Poeschel 2007)

  /// Law for a pair of materials with the given stiffnesses.
  static LinearSpringDashpot from(const PairMaterial& pair, double normal_stiffness,
                                  double tangential_stiffness) {
    LinearSpringDashpot law;
    law.normal_stiffness =
        detail::require_positive("LinearSpringDashpot", "normal_stiffness", normal_stiffness);
    law.tangential_stiffness = detail::require_non_negative(
        "LinearSpringDashpot", "tangential_stiffness", tangential_stiffness);
    law.damping_ratio = restitution_damping_ratio(pair.restitution);
    law.friction = pair.friction;
    law.rolling_friction = pair.rolling_friction;
    return law;
  }
};

/// Hertz-Mindlin: Hertz normal force, Mindlin no-slip tangential stiffness, Coulomb limit, and the
/// viscous damping of Tsuji et al. 1992 (Powder Technol. 71:239), as in LIGGGHTS and Yade.
///
/// F_n = k_H delta^(3/2) + alpha sqrt(m* k_H) delta^(1/4) (-v_n), k_H = 4/3 E* sqrt(R*). Antypov &
/// Elliott 2011 (EPL 94:50004) showed this maps exactly onto a linear oscillator, giving
/// alpha = sqrt(5) zeta(e) with zeta from restitution_damping_ratio(): the restitution is exact and
/// independent of the impact velocity. Tangential: k_t = 8 G* sqrt(R* delta), damping
/// 2 sqrt(5/6) zeta sqrt(m* k_t) (Tsuji; LIGGGHTS).
struct HertzMindlin {
  double effective_youngs_modulus = 1.0e7;  ///< E*, Pa
  double effective_shear_modulus = 4.0e6;   ///< G*, Pa
  double damping_ratio = 0.0;               ///< zeta, see restitution_damping_ratio()
  double friction = 0.5;                    ///< Coulomb coefficient mu
  double rolling_friction = 0.0;            ///< mu_r: rolling torque mu_r R* F_n
  bool allow_tension = true;  ///< false clips F_n at 0 (then e exceeds the input)

  static HertzMindlin from(const PairMaterial& pair) {
    HertzMindlin law;
    law.effective_youngs_modulus = pair.effective_youngs_modulus;
    law.effective_shear_modulus = pair.effective_shear_modulus;
    law.damping_ratio = restitution_damping_ratio(pair.restitution);
    law.friction = pair.friction;
    law.rolling_friction = pair.rolling_friction;
    return law;
  }
};

namespace detail {

/// Carries the tangential spring into the current tangent plane, keeping its length (as LAMMPS
/// and LIGGGHTS do): the contact frame has rotated since the spring was last stretched.
inline Vec3 rotate_into_tangent_plane(const Vec3& history, const Vec3& normal) {
  const double length2 = history.squaredNorm();
  if (length2 == 0.0) return history;
  const Vec3 projected = history - normal * normal.dot(history);
  const double projected2 = projected.squaredNorm();
  if (projected2 <= 1e-24 * length2) return Vec3::Zero();  // spring along n: nothing to carry
  return projected * std::sqrt(length2 / projected2);
}

/// Tangential spring-dashpot with Coulomb limit |F_t| <= mu F_n; on sliding the spring is reset to
/// the length that reproduces the limit force (LAMMPS gran/hooke/history).
inline void tangential_and_rolling(const ContactKinematics& k, double normal_force,
                                   double tangential_stiffness, double tangential_damping,
                                   double friction, double rolling_friction,
                                   const Vec3& history, double time_step, ContactForce& out) {
  const Vec3& n = k.normal;
  const Vec3 tangential_velocity = k.relative_velocity - n * n.dot(k.relative_velocity);
  Vec3 spring = rotate_into_tangent_plane(history, n) + tangential_velocity * time_step;
  Vec3 force = -tangential_stiffness * spring - tangential_damping * tangential_velocity;
  const double limit = friction * std::max(normal_force, 0.0);
  const double force2 = force.squaredNorm();
  if (force2 > limit * limit) {
    force *= limit / std::sqrt(force2);
    spring = tangential_stiffness > 0.0
                 ? Vec3(-(force + tangential_damping * tangential_velocity) / tangential_stiffness)
                 : Vec3::Zero();
    out.sliding = true;
  }
  out.force += force;
  out.tangential_displacement = spring;
  out.elastic_energy += 0.5 * tangential_stiffness * spring.squaredNorm();

  // Constant directional torque against relative rolling (Ai et al. 2011, Powder Technol.
  // 206:269, model A); the twist about n is not resisted.
  if (rolling_friction > 0.0 && normal_force > 0.0) {
    const Vec3 rolling = k.relative_angular_velocity - n * n.dot(k.relative_angular_velocity);
    const double rate = rolling.norm();
    if (rate > 0.0) {
      double magnitude = rolling_friction * k.effective_radius * normal_force;
      magnitude = std::min(magnitude, k.effective_inertia * rate / time_step);
      out.rolling_torque = rolling * (-magnitude / rate);
    }
  }
}

}  // namespace detail

/// Force of a linear spring-dashpot contact; `history` is the tangential spring of the last step
/// (zero for a new contact); `time_step` > 0.
inline ContactForce contact_force(const ContactKinematics& k, const LinearSpringDashpot& law,
                                  const Vec3& history, double time_step) {
  ContactForce out;
  const double damping = 2.0 * law.damping_ratio * std::sqrt(k.effective_mass * law.normal_stiffness);
  const double elastic = law.normal_stiffness * k.overlap;
  double fn = elastic - damping * detail::damped_normal_speed(k, elastic, damping);
  if (!law.allow_tension) fn = std::max(fn, 0.0);
  out.normal_force = fn;
  out.force = k.normal * fn;
  out.elastic_energy = 0.5 * law.normal_stiffness * k.overlap * k.overlap;
  const double tangential_damping =
      2.0 * law.damping_ratio * std::sqrt(k.effective_mass * law.tangential_stiffness);
  detail::tangential_and_rolling(k, fn, law.tangential_stiffness, tangential_damping, law.friction,
                                 law.rolling_friction, history, time_step, out);
  return out;
}

namespace detail {

/// The factors of the Hertz-Mindlin law that depend on the pair only, not on the overlap.
struct HertzPairTerms {
  double stiffness = 0.0;         ///< k_H = 4/3 E* sqrt(R*)
  double damping_scale = 0.0;     ///< sqrt(5) zeta sqrt(m* k_H): the damping is this times delta^(1/4)
  double tangential_scale = 0.0;  ///< 8 G* sqrt(R*): k_t is this times sqrt(delta)
};

inline HertzPairTerms hertz_pair_terms(const HertzMindlin& law, double effective_mass, double root_radius) {
  HertzPairTerms t;
  t.stiffness = 4.0 / 3.0 * law.effective_youngs_modulus * root_radius;
  t.damping_scale = std::sqrt(5.0) * law.damping_ratio * std::sqrt(effective_mass * t.stiffness);
  t.tangential_scale = 8.0 * law.effective_shear_modulus * root_radius;
  return t;
}

/// The Hertz-Mindlin force with the pair factors `terms` (hertz_pair_terms of k.effective_mass
/// and sqrt(k.effective_radius)) given, so that World computes them once per candidate pair
/// instead of per contact per step; inlined, as World calls it per contact per step.
[[gnu::flatten]] inline ContactForce hertz_mindlin_force(const ContactKinematics& k,
                                                         const HertzMindlin& law,
                                                         const HertzPairTerms& terms,
                                                         const Vec3& history, double time_step) {
  ContactForce out;
  const double overlap = std::max(k.overlap, 0.0);
  const double root_overlap = std::sqrt(overlap);
  const double damping = terms.damping_scale * std::sqrt(root_overlap);
  const double elastic = terms.stiffness * overlap * root_overlap;
  double fn = elastic - damping * damped_normal_speed(k, elastic, damping);
  if (!law.allow_tension) fn = std::max(fn, 0.0);
  out.normal_force = fn;
  out.force = k.normal * fn;
  out.elastic_energy = 0.4 * terms.stiffness * overlap * overlap * root_overlap;
  const double tangential_stiffness = terms.tangential_scale * root_overlap;
  const double tangential_damping = 2.0 * std::sqrt(5.0 / 6.0) * law.damping_ratio *
                                    std::sqrt(k.effective_mass * tangential_stiffness);
  tangential_and_rolling(k, fn, tangential_stiffness, tangential_damping, law.friction,
                         law.rolling_friction, history, time_step, out);
  return out;
}

}  // namespace detail

/// Force of a Hertz-Mindlin contact; arguments as for the linear law.
inline ContactForce contact_force(const ContactKinematics& k, const HertzMindlin& law,
                                  const Vec3& history, double time_step) {
  return detail::hertz_mindlin_force(
      k, law, detail::hertz_pair_terms(law, k.effective_mass, std::sqrt(k.effective_radius)), history,
      time_step);
}

/// Duration of a damped linear contact, pi / (omega_0 sqrt(1 - zeta^2)),
/// omega_0 = sqrt(k_n / m*); infinite at critical damping.
inline double linear_contact_duration(double effective_mass, double normal_stiffness,
                                      double damping_ratio) {
  const double omega = std::sqrt(normal_stiffness / effective_mass);
  if (damping_ratio >= 1.0) return std::numeric_limits<double>::infinity();
  return std::numbers::pi / (omega * std::sqrt(1.0 - damping_ratio * damping_ratio));
}

/// Duration of an elastic Hertz impact at normal speed v:
/// t = 2.868 (m*^2 / (R* E*^2 v))^(1/5) (Johnson 1985, Contact Mechanics, Sec. 11.4; 2.868 =
/// 2.9432 (15/16)^(2/5)).
inline double hertz_contact_duration(double effective_mass, double effective_radius,
                                     double effective_youngs_modulus, double impact_speed) {
  return 2.868 * std::pow(effective_mass * effective_mass /
                              (effective_radius * effective_youngs_modulus *
                               effective_youngs_modulus * impact_speed),
                          0.2);
}

/// Deepest overlap of an elastic Hertz impact at normal speed v:
/// delta = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985, Sec. 11.4). Damping only lowers it.
inline double hertz_impact_overlap(double effective_mass, double effective_radius,
                                   double effective_youngs_modulus, double impact_speed) {
  return std::pow(15.0 * effective_mass * impact_speed * impact_speed /
                      (16.0 * effective_youngs_modulus * std::sqrt(effective_radius)),
                  0.4);
}

/// The Young's modulus at which two like grains (volume-equivalent radius r, density rho, Poisson
/// ratio nu) meeting at normal speed v overlap by `relative_overlap` of r at the deepest, with the
/// Hertz law: hertz_impact_overlap inverted for m* = m / 2, R* = r / 2, E* = E / (2 (1 - nu^2)).
/// A grain hitting a rigid wall at v overlaps 2^(-1/5) as deep, a damped impact less: so this is
/// the softest modulus that keeps impacts up to v within the overlap. For a pour, v is the fall
/// speed sqrt(2 g h) from the insertion height h. Throws std::invalid_argument out of range.
inline double youngs_modulus_for_overlap(double radius, double density, double impact_speed,
                                         double relative_overlap, double poisson_ratio = 0.3) {
  constexpr const char* where = "youngs_modulus_for_overlap";
  detail::require_positive(where, "radius", radius);
  detail::require_positive(where, "density", density);
  detail::require_positive(where, "impact_speed", impact_speed);
  detail::require_in_range(where, "relative_overlap", relative_overlap, 1e-12, 1.0);
  detail::require_in_range(where, "poisson_ratio", poisson_ratio, 0.0, 0.4999999);
  const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double overlap = relative_overlap * radius;
  const double effective = 15.0 * (0.5 * mass) * impact_speed * impact_speed /
                           (16.0 * std::sqrt(0.5 * radius) * std::pow(overlap, 2.5));
  return 2.0 * (1.0 - poisson_ratio * poisson_ratio) * effective;
}

/// Deepest elastic overlap of two like grains of material `m` meeting head-on at `impact_speed`,
/// relative to their volume-equivalent radius, with the Hertz law (m* = m / 2, R* = r / 2,
/// E* = E / (2 (1 - nu^2))): the same for every radius, and youngs_modulus_for_overlap inverted.
/// Damping only lowers it. Throws std::invalid_argument unless the speed is finite and >= 0.
inline double relative_hertz_impact_overlap(const Material& m, double impact_speed) {
  constexpr const char* where = "relative_hertz_impact_overlap";
  detail::require_non_negative(where, "impact_speed", impact_speed);
  const double unit_mass = m.density * 4.0 / 3.0 * std::numbers::pi;  // radius 1: the ratio is size-free
  return hertz_impact_overlap(0.5 * unit_mass, 0.5, 0.5 * m.youngs_modulus / (1.0 - m.poisson_ratio * m.poisson_ratio),
                              impact_speed);
}

/// Rayleigh time step pi R sqrt(rho / G) / (0.1631 nu + 0.8766), the time a Rayleigh wave takes
/// to cross a sphere of radius R: the usual stability bound for Hertz contacts (Thornton; Li,
/// Xu & Thornton 2005, Powder Technol. 160:219). Use a fraction (0.1-0.3) of it.
inline double rayleigh_time_step(double radius, double density, double shear_modulus_value,
                                 double poisson_ratio) {
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus_value) /
         (0.1631 * poisson_ratio + 0.8766);
}

/// Stability limit of velocity Verlet for the stiffest linear contact, 2/omega_0 reduced by
/// damping: (2/omega_0)(sqrt(1 + zeta^2) - zeta) (the damped oscillator's leapfrog bound).
inline double linear_critical_time_step(double effective_mass, double normal_stiffness,
                                        double damping_ratio) {
  const double omega = std::sqrt(normal_stiffness / effective_mass);
  return 2.0 / omega * (std::sqrt(1.0 + damping_ratio * damping_ratio) - damping_ratio);
}

}  // namespace grainpack
