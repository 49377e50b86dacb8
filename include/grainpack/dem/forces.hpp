// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// The forces of a World's step: the contact laws of every material pair, the contact and force
// of one candidate pair (written into its own records only), and the sum of one particle's
// forces (gravity, its pairs' records in incidence order, its walls, local damping). Both
// kernels touch nothing another call of the same pass writes, so each pass runs on any number
// of threads with the same bits.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "grainpack/contact/cylinder_wall.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/contact/plane.hpp"
#include "grainpack/dem/contact_cache.hpp"
#include "grainpack/dem/contact_laws.hpp"
#include "grainpack/dem/material.hpp"
#include "grainpack/dem/particle_set.hpp"
#include "grainpack/dem/step_errors.hpp"
#include "grainpack/dem/walls.hpp"
#include "grainpack/dem/world_def.hpp"
#include "grainpack/shapes/pose.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace grainpack::detail {

/// The contact laws of every ordered material pair (index a * materials + b), built from the
/// materials and the WorldDef: a pure function of both.
class LawTable {
 public:
  void build(const std::vector<Material>& materials, const WorldDef& def) {
    const std::size_t m = materials.size();
    materials_ = m;
    hertz_law_ = def.contact_law == ContactLawKind::hertz_mindlin;
    hertz_.assign(m * m, HertzMindlin{});
    linear_.assign(m * m, LinearSpringDashpot{});
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t j = 0; j < m; ++j) {
        // A rigid wall against a rigid wall never happens; particles are finite.
        if (std::isinf(materials[i].youngs_modulus) && std::isinf(materials[j].youngs_modulus)) continue;
        const PairMaterial pair = combine(materials[i], materials[j]);
        HertzMindlin h = HertzMindlin::from(pair);
        h.allow_tension = def.allow_tension;
        hertz_[i * m + j] = h;
        LinearSpringDashpot l = LinearSpringDashpot::from(
            pair, def.linear_normal_stiffness, def.linear_normal_stiffness * def.linear_tangential_stiffness_ratio);
        l.allow_tension = def.allow_tension;
        linear_[i * m + j] = l;
      }
    }
  }

  /// What the law of a candidate pair needs that does not change while the pair exists.
  template <class SetA, class SetB>
  PairConstants pair_constants(const SetA& a, std::size_t i, const SetB& b, std::size_t j) const {
    PairConstants c;
    const double ra = a.contact_radius[i], rb = b.contact_radius[j];
    c.effective_mass = 1.0 / (a.inverse_mass[i] + b.inverse_mass[j]);
    c.effective_radius = ra * rb / (ra + rb);
    c.effective_inertia = 1.0 / (a.inverse_moments[i].maxCoeff() + b.inverse_moments[j].maxCoeff());
    c.law = static_cast<std::uint32_t>(a.material[i] * materials_ + b.material[j]);
    c.hertz = hertz_pair_terms(hertz_[c.law], c.effective_mass, std::sqrt(c.effective_radius));
    return c;
  }

  /// The law of a candidate pair from its cached constants (k.effective_* as in them).
  ContactForce pair(const ContactKinematics& k, const PairConstants& constants, const Vec3& history,
                    double dt) const {
    if (hertz_law_) return hertz_mindlin_force(k, hertz_[constants.law], constants.hertz, history, dt);
    return contact_force(k, linear_[constants.law], history, dt);
  }

  /// The law between materials ma and mb (a particle and a wall).
  ContactForce wall(const ContactKinematics& k, std::uint32_t ma, std::uint32_t mb, const Vec3& history,
                    double dt) const {
    const std::size_t index = ma * materials_ + mb;
    if (hertz_law_) {
      const HertzMindlin& law = hertz_[index];
      return hertz_mindlin_force(k, law, hertz_pair_terms(law, k.effective_mass, std::sqrt(k.effective_radius)),
                                 history, dt);
    }
    return contact_force(k, linear_[index], history, dt);
  }

 private:
  std::size_t materials_ = 0;
  bool hertz_law_ = true;
  std::vector<HertzMindlin> hertz_;
  std::vector<LinearSpringDashpot> linear_;
};

/// What the force kernels of one step read.
struct StepContext {
  const WorldDef& def;
  const LawTable& laws;
  double time_step;
  std::size_t step;  ///< for error messages
  bool periodic;     ///< any periodic axis
};

/// Candidate pair e of particles a[e.a] and b[e.b]: its contact, the law's force and the
/// tangential spring, into `e` and `out` only. A failed narrowphase answer is retried in the
/// other argument order (counted in `unconverged`), never applied.
template <class SetA, class SetB>
[[gnu::flatten]] void pair_contact(const StepContext& s, const SetA& a, const SetB& b, PairState& e,
                                   PairOutput& out, const PairConstants& constants, std::size_t& unconverged) {
  using SA = typename SetA::shape_type;
  using SB = typename SetB::shape_type;
  const std::size_t i = e.a, j = e.b;
  const Vec3& xa = a.position[i];
  Contact c;
  Vec3 xb;
  if constexpr (is_sphere_v<SA> && is_sphere_v<SB>) {
    // No periodic image without a periodic axis, and no bounding-radius test: sphere_sphere
    // rejects on the squared distance first.
    xb = s.periodic ? s.def.domain.nearest_image(xa, b.position[j]) : b.position[j];
    c = sphere_sphere(a.shape[i].radius(), xa, b.shape[j].radius(), xb);
    if (c.status == ContactStatus::separated) {
      e.separate();
      return;
    }
  } else {
    xb = s.def.domain.nearest_image(xa, b.position[j]);
    const double reach = a.bounding_radius[i] + b.bounding_radius[j];
    if (!((xb - xa).squaredNorm() < reach * reach)) {  // cheap exact rejection
      e.separate();
      return;
    }
    c = collide(a.shape[i], Pose{xa, a.orientation[i]}, b.shape[j], Pose{xb, b.orientation[j]},
                s.def.narrowphase, &e.hint);
    if (c.status == ContactStatus::failed) {
      // A failed answer's depth is only an estimate (libccd's bound can be a whole grain):
      // never applied. The other argument order walks a different simplex.
      ++unconverged;
      c = swapped(collide(b.shape[j], Pose{xb, b.orientation[j]}, a.shape[i],
                                  Pose{xa, a.orientation[i]}, s.def.narrowphase));
      if (c.status == ContactStatus::failed) unresolved_contact(s.step, a.id[i], b.id[j]);
    }
  }
  if (c.status == ContactStatus::separated || !(c.depth > 0.0)) {
    e.separate();
    return;
  }
  const double ra = a.contact_radius[i], rb = b.contact_radius[j];
  if (!(c.depth <= s.def.max_overlap * std::min(ra, rb))) {
    pair_overlap_blow_up(s.step, a.id[i], b.id[j], c.depth / std::min(ra, rb), s.def.max_overlap);
  }
  const Vec3 arm_a = c.point - xa, arm_b = c.point - xb;
  const Vec3& wa = a.angular_velocity[i];
  const Vec3& wb = b.angular_velocity[j];
  ContactKinematics k;
  k.overlap = c.depth;
  k.normal = c.normal;
  k.relative_velocity = b.velocity[j] + wb.cross(arm_b) - a.velocity[i] - wa.cross(arm_a);
  k.relative_angular_velocity = wb - wa;
  k.effective_mass = constants.effective_mass;
  k.effective_radius = constants.effective_radius;
  k.effective_inertia = constants.effective_inertia;
  k.velocity_lag = 0.5 * s.time_step;  // velocities are at the half step
  const ContactForce f = s.laws.pair(k, constants, e.history, s.time_step);
  e.history = f.tangential_displacement;
  e.touching = true;
  out.overlap = c.depth;
  out.point = c.point;
  out.normal = c.normal;
  out.force = f.force;
  out.torque_a = arm_a.cross(f.force) + f.rolling_torque;
  out.torque_b = arm_b.cross(f.force) + f.rolling_torque;
  out.elastic_energy = f.elastic_energy;
}

inline double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

/// Gravity on particle i of `set` plus its pair forces and torques, summed from its pairs'
/// records in incidence order (shape type `type` of the cache): the threaded path.
template <class Set, std::size_t types>
[[gnu::flatten]] void gather_pair_forces(const StepContext& s, const Set& set, std::size_t i, std::size_t type,
                                         const ContactCache<types>& cache, Vec3& force, Vec3& torque) {
  force = s.def.gravity / set.inverse_mass[i];
  torque = Vec3::Zero();
  const auto& offsets = cache.incidence_offsets[type];
  const Incidence* at = cache.incidence[type].data();
  for (std::uint32_t n = offsets[i], end = offsets[i + 1]; n < end; ++n) {
    const std::uint32_t list = at[n].list_and_side >> 1;
    if (!cache.pairs[list][at[n].index].touching) continue;
    const PairOutput& o = cache.outputs[list][at[n].index];
    if (at[n].list_and_side & 1u) {
      force += o.force;
      torque += o.torque_b;
    } else {
      force -= o.force;
      torque -= o.torque_a;
    }
  }
}

/// The serial path's equivalent of gather_pair_forces: a touching pair's record added to its
/// two particles at once, in list order, which is each particle's incidence order.
template <class SetA, class SetB>
[[gnu::always_inline]] inline void add_pair_record(SetA& a, SetB& b, const PairState& e, const PairOutput& o) {
  if (!e.touching) return;
  a.force[e.a] -= o.force;
  a.torque[e.a] -= o.torque_a;
  b.force[e.b] += o.force;
  b.torque[e.b] += o.torque_b;
}

/// Effective radius of a particle of radius r inside a cylinder of radius R: Johnson's
/// equivalent radius sqrt(R' R'') of the two relative curvatures, 1/r along the axis and
/// 1/r - 1/R around it (Contact Mechanics, 1985, section 4.2), so r / sqrt(1 - r/R); capped at
/// 2 r for a particle nearly as wide as the cylinder.
inline double concave_wall_effective_radius(double r, double cylinder_radius) {
  return r / std::sqrt(std::max(1.0 - r / cylinder_radius, 0.25));
}

/// Particle i of `set`: its wall contacts and the local damping added to `force` and `torque`
/// (gravity and its pairs), and the result stored as the particle's force and torque.
template <class Set, std::size_t types>
[[gnu::flatten]] void finish_body_force(const StepContext& s, Set& set, std::size_t i, std::size_t type,
                                        ContactCache<types>& cache, const std::vector<Wall>& walls, Vec3 force,
                                        Vec3 torque) {
  const std::size_t wall_count = walls.size();
  WallState* states = cache.walls[type].data() + i * wall_count;
  for (std::size_t w = 0; w < wall_count; ++w) {
    WallState& state = states[w];
    const Wall& wall = walls[w];
    const double r = set.contact_radius[i];
    Contact c;
    double effective_radius = r;  // flat wall: 1/R* = 1/R + 0
    if (wall.kind == WallKind::plane) [[likely]] {
      if (!(wall.plane.signed_distance(set.position[i]) < set.bounding_radius[i])) {
        state.separate();
        continue;
      }
      c = collide_plane(set.shape[i], Pose{set.position[i], set.orientation[i]}, wall.plane);
    } else {
      if (!(wall.cylinder.signed_distance(set.position[i]) < set.bounding_radius[i])) {
        state.separate();
        continue;
      }
      c = collide_cylinder(set.shape[i], Pose{set.position[i], set.orientation[i]}, wall.cylinder);
      effective_radius = concave_wall_effective_radius(r, wall.cylinder.radius);
    }
    if (c.status != ContactStatus::overlap || !(c.depth > 0.0)) {
      state.separate();
      continue;
    }
    if (!(c.depth <= s.def.max_overlap * r)) wall_overlap_blow_up(s.step, set.id[i], w, c.depth / r, s.def.max_overlap);
    const Vec3 arm = c.point - set.position[i];
    ContactKinematics k;
    k.overlap = c.depth;
    k.normal = c.normal;  // from the particle (A) into the wall (B)
    k.relative_velocity = wall.velocity - set.velocity[i] - set.angular_velocity[i].cross(arm);
    k.relative_angular_velocity = -set.angular_velocity[i];
    k.effective_mass = 1.0 / set.inverse_mass[i];
    k.effective_radius = effective_radius;
    k.effective_inertia = 1.0 / set.inverse_moments[i].maxCoeff();
    k.velocity_lag = 0.5 * s.time_step;
    const ContactForce f = s.laws.wall(k, set.material[i], wall.material, state.history, s.time_step);
    state.history = f.tangential_displacement;
    state.touching = true;
    state.overlap = c.depth;
    state.point = c.point;
    state.normal = c.normal;
    state.force = f.force;
    state.elastic_energy = f.elastic_energy;
    force -= f.force;
    torque -= arm.cross(f.force) + f.rolling_torque;
  }
  if (s.def.local_damping > 0.0) {
    const double lambda = s.def.local_damping;
    for (int c = 0; c < 3; ++c) {
      force[c] -= lambda * std::abs(force[c]) * sign_of(set.velocity[i][c]);
      torque[c] -= lambda * std::abs(torque[c]) * sign_of(set.angular_velocity[i][c]);
    }
  }
  set.force[i] = force;
  set.torque[i] = torque;
}

}  // namespace grainpack::detail
