// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/detail/validate.hpp"
#include "grainpack/dem/contact_laws.hpp"
#include "grainpack/dem/material.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/packing/container.hpp"
#include "grainpack/packing/insertion.hpp"
#include "grainpack/packing/progress.hpp"
#include "grainpack/packing/shape_set.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/concepts.hpp"

// Gravity deposition (a poured, loose packing): the particles are inserted as a dilute cloud
// above the floor of an open-topped container and settle under gravity until their kinetic
// energy is negligible.

namespace grainpack {

enum class DepositionStatus {
  running,    ///< not finished: call Settling::run() again
  settled,    ///< the kinetic energy criterion was met
  max_steps,  ///< DepositionOptions::max_steps ran out first
  stopped,    ///< the progress callback asked to stop
};

/// Controls of deposit(). The World supplies gravity (along -z), materials and the time step.
struct DepositionOptions {
  /// Packing fraction of the inserted cloud in (0, 0.35]: sets the height of the insertion
  /// region above the floor (dilute enough for random sequential insertion to succeed).
  double insertion_fraction = 0.2;
  /// Settled when the kinetic energy is at most this times sum m |g| d over the particles
  /// (d the volume-equivalent diameter): the energy to lift every particle by its size.
  double kinetic_energy_ratio = 1e-6;
  std::size_t check_interval = 100;  ///< steps between checks, >= 1
  std::size_t max_steps = 2000000;
  /// Margin cut from the floor and from the free surface for the core packing fraction; 0 picks
  /// twice the largest volume-equivalent diameter.
  double core_margin = 0.0;
  InsertionOptions insertion{};
  ProgressOptions progress{};
};

/// Where a settling run is, for checkpoints.
struct SettlingState {
  DepositionStatus status = DepositionStatus::running;
  std::size_t steps = 0;
  double fall_time = 0.0;  ///< no settling check before this simulated time since the start
  double start_time = 0.0;

  template <class Self, class Archive>
  static void visit(Self& self, Archive& ar) {
    auto status = static_cast<std::uint32_t>(self.status);
    ar(status);
    if constexpr (!std::is_const_v<Self>) {
      if (status > 3) ar.fail("settling state: status out of range");
      self.status = static_cast<DepositionStatus>(status);
    }
    ar(self.steps), ar(self.fall_time), ar(self.start_time);
  }
};

/// Outcome of a deposition.
struct DepositionResult {
  DepositionStatus status = DepositionStatus::running;
  std::size_t steps = 0;
  double time = 0.0;                  ///< World::time(), s
  double kinetic_energy = 0.0;        ///< J
  OverlapStatistics overlaps;
  /// Height of the free surface above the floor: the median, over columns two largest
  /// diameters wide, of the highest particle top.
  double bed_height = 0.0;
  /// Packing fraction of the core slab [floor + margin, surface - margin] (slab_packing_fraction;
  /// exact particle volumes inside it). 0 if the bed is thinner than two margins.
  double packing_fraction = 0.0;
  double core_lower = 0.0, core_upper = 0.0;  ///< the slab, world z
  double bulk_packing_fraction = 0.0;  ///< solid volume / (base area x bed height)
  InsertionResult insertion;
  double wall_seconds = 0.0;
};

namespace detail {

inline void validate_deposition(const DepositionOptions& o, const char* where) {
  if (!(o.insertion_fraction > 0.0 && o.insertion_fraction <= 0.35)) {
    throw_invalid(where, "insertion_fraction", o.insertion_fraction, "(0, 0.35]");
  }
  if (!(o.kinetic_energy_ratio > 0.0 && std::isfinite(o.kinetic_energy_ratio))) {
    throw_invalid(where, "kinetic_energy_ratio", o.kinetic_energy_ratio, "finite and > 0");
  }
  if (o.check_interval == 0) throw_invalid(where, "check_interval", 0.0, ">= 1");
  if (o.progress.interval_steps == 0) throw_invalid(where, "progress.interval_steps", 0.0, ">= 1");
  require_non_negative(where, "core_margin", o.core_margin);
}

}  // namespace detail

/// Settling of the World's particles under gravity until the kinetic energy criterion
/// (resumable: state() goes into a checkpoint).
template <Shape... Ws>
class Settling {
 public:
  Settling(World<Ws...>& world, const DepositionOptions& options, double fall_height)
      : world_(world), options_(options) {
    detail::validate_deposition(options_, where);
    require_downward_gravity();
    detail::require_non_negative(where, "fall_height", fall_height);
    state_.fall_time = std::sqrt(2.0 * fall_height / -world.gravity().z());
    state_.start_time = world.time();
  }
  Settling(World<Ws...>& world, const DepositionOptions& options, const SettlingState& state)
      : world_(world), options_(options), state_(state) {
    detail::validate_deposition(options_, where);
    require_downward_gravity();
  }

  const SettlingState& state() const { return state_; }

  /// Steps until settled, max_steps, a stop, or `step_budget` steps in this call.
  DepositionStatus run(std::size_t step_budget = std::numeric_limits<std::size_t>::max()) {
    double lift = 0.0;  // sum m |g| d
    const double g = world_.gravity().norm();
    detail::for_each_particle_set(world_, [&](const auto& set) {
      for (std::size_t i = 0; i < set.size(); ++i) {
        lift += g * 2.0 * set.contact_radius[i] / set.inverse_mass[i];
      }
    });
    detail::ProgressClock clock;
    clock.restart_rate(world_.step_count());
    std::size_t taken = 0;
    while (state_.status == DepositionStatus::running && taken < step_budget) {
      if (state_.steps >= options_.max_steps) {
        state_.status = DepositionStatus::max_steps;
        break;
      }
      world_.step(1);
      ++state_.steps;
      ++taken;
      const double kinetic = (state_.steps % options_.check_interval == 0 ||
                              (options_.progress.callback &&
                               state_.steps % options_.progress.interval_steps == 0))
                                 ? world_.kinetic_energy()
                                 : 0.0;
      if (state_.steps % options_.check_interval == 0 &&
          world_.time() - state_.start_time >= state_.fall_time &&
          kinetic <= options_.kinetic_energy_ratio * lift) {
        state_.status = DepositionStatus::settled;
      }
      if (options_.progress.callback && state_.steps % options_.progress.interval_steps == 0) {
        Progress p;
        p.phase = "deposition";
        p.step = world_.step_count();
        p.time = world_.time();
        p.kinetic_energy = kinetic;
        p.max_overlap = world_.overlap_statistics().max_relative;
        clock.stamp(p, p.step);
        if (!options_.progress.callback(p)) state_.status = DepositionStatus::stopped;
      }
    }
    wall_seconds_ = clock.elapsed();
    return state_.status;
  }
  double wall_seconds() const { return wall_seconds_; }

 private:
  static constexpr const char* where = "deposit";
  void require_downward_gravity() const {
    const Vec3 g = world_.gravity();
    if (!(g.z() < 0.0)) detail::throw_invalid(where, "gravity.z", g.z(), "< 0 (the floor is at lower z)");
  }

  World<Ws...>& world_;
  DepositionOptions options_;
  SettlingState state_;
  double wall_seconds_ = 0.0;
};

namespace detail {

/// Bed height, core and bulk packing fractions of a settled bed on a floor at lower.z(): the
/// surface is the median, over columns two largest diameters wide laid over the rectangle
/// [lower, lower + extent] in x and y, of the highest particle top; the floor's cross-section is
/// `area` and slab_fraction(lo, hi) the packing fraction of the slab lo <= z < hi.
template <Shape... Ws, class SlabFraction>
void measure_bed_over(const World<Ws...>& world, const Vec3& lower, const Vec3& extent, double area, double margin,
                      DepositionResult& result, SlabFraction&& slab_fraction) {
  double largest = 0.0;
  std::vector<std::pair<Vec3, double>> tops;  // centroid and top height
  for_each_particle_set(world, [&](const auto& set) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      largest = std::max(largest, 2.0 * set.contact_radius[i]);
      const Vec3 up = set.orientation[i].conjugate() * Vec3::UnitZ();
      tops.push_back({set.position[i], set.position[i].z() + up.dot(Vec3(set.shape[i].support(up)))});
    }
  });
  if (tops.empty()) return;
  if (!(margin > 0.0)) margin = 2.0 * largest;
  const Vec3& e = extent;
  const int nx = std::max(1, static_cast<int>(e.x() / (2.0 * largest)));
  const int ny = std::max(1, static_cast<int>(e.y() / (2.0 * largest)));
  std::vector<double> column(static_cast<std::size_t>(nx) * ny, -std::numeric_limits<double>::infinity());
  for (const auto& [x, top] : tops) {
    const int ix = std::clamp(static_cast<int>((x.x() - lower.x()) / e.x() * nx), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>((x.y() - lower.y()) / e.y() * ny), 0, ny - 1);
    double& c = column[static_cast<std::size_t>(iy) * nx + ix];
    c = std::max(c, top);
  }
  std::vector<double> filled;
  for (double c : column) {
    if (std::isfinite(c)) filled.push_back(c);
  }
  std::nth_element(filled.begin(), filled.begin() + filled.size() / 2, filled.end());
  const double surface = filled[filled.size() / 2];
  const double floor = lower.z();
  result.bed_height = surface - floor;
  result.bulk_packing_fraction = solid_volume(world) / (area * result.bed_height);
  result.core_lower = floor + margin;
  result.core_upper = surface - margin;
  result.packing_fraction =
      result.core_upper > result.core_lower ? slab_fraction(result.core_lower, result.core_upper) : 0.0;
}

}  // namespace detail

/// Bed height, core and bulk packing fractions of a settled bed on the floor of `container`.
template <Shape... Ws>
void measure_bed(const World<Ws...>& world, const Container& container, double margin,
                 DepositionResult& result) {
  const Vec3 e = container.extent();
  detail::measure_bed_over(world, container.lower, e, e.x() * e.y(), margin, result, [&](double lo, double hi) {
    return slab_packing_fraction(world, container, lo, hi);
  });
}

/// The same in a cylinder standing on z (axis 2): columns over its bounding square, the bulk
/// and core fractions over its cross-section pi r^2 (the core with its wall zone).
template <Shape... Ws>
void measure_bed(const World<Ws...>& world, const CylinderContainer& mould, double margin,
                 DepositionResult& result) {
  constexpr const char* where = "measure_bed";
  validate(mould, where);
  if (mould.axis != 2) detail::throw_invalid(where, "axis", mould.axis, "2 (the bed's floor is at lower z)");
  const Container square = mould.bounding_box();
  detail::measure_bed_over(world, square.lower, square.extent(), std::numbers::pi * mould.radius * mould.radius,
                           margin, result,
                           [&](double lo, double hi) { return slab_packing_fraction(world, mould, lo, hi); });
}

namespace detail {

/// Throws std::invalid_argument before a pour whose impacts would pass WorldDef::max_overlap:
/// grains falling `fall_height` meet at up to sqrt(2 |g| h), and two like grains of the poured
/// material then overlap elastically by relative_hertz_impact_overlap of their radius (linear
/// law: v sqrt(m* / k_n) of the largest, `largest_radius`). An estimate from above (damping and
/// collisions in flight slow them), so a pour it lets pass may still need a stiffer grain.
template <Shape... Ws>
void require_pour_stiffness(const World<Ws...>& world, std::uint32_t material, double fall_height,
                            double largest_radius, const char* where) {
  if (material >= world.materials().size()) return;  // insert_random names the bad index
  const Material& m = world.materials()[material];
  const WorldDef& def = world.def();
  const double speed = std::sqrt(2.0 * std::abs(world.gravity().z()) * fall_height);
  const bool hertz = def.contact_law == ContactLawKind::hertz_mindlin;
  double overlap = 0.0;
  if (hertz) {
    overlap = relative_hertz_impact_overlap(m, speed);
  } else {
    const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * std::pow(largest_radius, 3);
    overlap = speed * std::sqrt(0.5 * mass / def.linear_normal_stiffness) / largest_radius;
  }
  if (!(overlap > def.max_overlap)) return;
  const double aim = 0.2 * def.max_overlap;
  const std::string remedy =
      hertz ? "raise Material::youngs_modulus of material " + std::to_string(material) + " (" +
                  to_text(m.youngs_modulus) + " Pa) to at least " +
                  to_text(youngs_modulus_for_overlap(1.0, m.density, speed, aim, m.poisson_ratio)) +
                  " Pa (impacts of " + to_text(aim) + " of the radius: youngs_modulus_for_overlap)"
            : "raise WorldDef::linear_normal_stiffness (" + to_text(def.linear_normal_stiffness) +
                  " N/m) to at least " + to_text(def.linear_normal_stiffness * std::pow(overlap / aim, 2)) + " N/m";
  throw_invalid(where, "grains falling " + to_text(fall_height) + " m meet at up to " + to_text(speed) +
                           " m/s and would overlap by up to " + to_text(overlap) +
                           " of their radius, above WorldDef::max_overlap = " + to_text(def.max_overlap) +
                           ": " + remedy + ", or pour from lower (a larger DepositionOptions::insertion_fraction)");
}

/// Settles the poured grains (fallen from `fall_height` above the floor at most) and fills
/// the settling fields of `result`.
template <Shape... Ws>
void settle_poured(World<Ws...>& world, const DepositionOptions& options, double fall_height,
                   DepositionResult& result) {
  Settling<Ws...> settling(world, options, fall_height);
  result.status = settling.run();
  result.steps = settling.state().steps;
  result.time = world.time();
  result.kinetic_energy = world.kinetic_energy();
  result.overlaps = world.overlap_statistics();
  result.wall_seconds = settling.wall_seconds();
}

}  // namespace detail

/// Poured packing: inserts `particles` (any of the World's shape types, in one order: see
/// insert_random) at random into the region above the container's floor, or above the grains
/// already in the World (a second pour lands on the first), whose height makes their packing
/// fraction options.insertion_fraction (at least the largest bounding diameter); adds the container's walls it lacks with an open top
/// (and none along its periodic axes, which must be the World's), and lets every grain settle
/// under the World's gravity (along -z) until the kinetic energy criterion. The bed measures
/// count all grains present. The container's upper z is not used: its side walls are infinite
/// planes and its top is open, so the cloud may start above it. The walls are of the particles'
/// material (options.insertion.material). Every random choice comes from `rng`. Before anything
/// is added, a pour whose fall would overlap grains past WorldDef::max_overlap is refused with
/// std::invalid_argument naming the stiffness to use (require_pour_stiffness).
template <Shape... Ws, Shape... Ss>
DepositionResult deposit(World<Ws...>& world, Container container, ParticleMix<Ss...> particles, Rng& rng,
                         const DepositionOptions& options = {}) {
  constexpr const char* where = "deposit";
  detail::validate_deposition(options, where);
  container.open_top = true;
  validate(container, where);
  detail::require_matching_domain(world, container, where);
  if (!(world.gravity().z() < 0.0)) {
    detail::throw_invalid(where, "gravity.z", world.gravity().z(), "< 0 (the floor is at lower z)");
  }
  const double volume = particles.volume();
  const Vec3 e = container.extent();
  Container region = container;
  region.open_top = false;
  region.lower.z() = std::max(container.lower.z(), detail::highest_top(world));
  // Tall enough for the largest grain in any orientation, however few the grains.
  const double largest = particles.largest_bounding_radius();
  region.upper.z() =
      region.lower.z() + std::max(volume / (e.x() * e.y() * options.insertion_fraction), 2.0 * largest);
  detail::require_pour_stiffness(world, options.insertion.material, region.upper.z() - region.lower.z(), largest,
                                 where);
  DepositionResult result;
  result.insertion = insert_random(world, region, std::move(particles), rng, options.insertion);
  detail::add_missing_walls(world, container_walls(container, options.insertion.material));
  detail::settle_poured(world, options, region.upper.z() - container.lower.z(), result);
  measure_bed(world, container, options.core_margin, result);
  return result;
}

/// Poured packing into a cylinder mould standing on z (axis 2): as into a box (see above), the
/// cloud inserted in a taller cylinder of the mould's radius above the floor or the grains
/// already there (insert_random into a mould: every grain wholly inside it), the mould's side
/// wall and floor added if the World lacks them, its top open (the height is not used), and the
/// bed measured over its cross-section pi r^2 (measure_bed). The World must have no periodic
/// axis. Throws std::invalid_argument for an invalid cylinder, an axis other than 2 or a pour
/// too soft for its fall (as into a box).
template <Shape... Ws, Shape... Ss>
DepositionResult deposit(World<Ws...>& world, CylinderContainer mould, ParticleMix<Ss...> particles, Rng& rng,
                         const DepositionOptions& options = {}) {
  constexpr const char* where = "deposit";
  detail::validate_deposition(options, where);
  mould.open_top = true;
  validate(mould, where);
  if (mould.axis != 2) detail::throw_invalid(where, "axis", mould.axis, "2 (gravity is along -z)");
  detail::require_no_periodic_axis(world, where);
  if (!(world.gravity().z() < 0.0)) {
    detail::throw_invalid(where, "gravity.z", world.gravity().z(), "< 0 (the floor is at lower z)");
  }
  const double area = std::numbers::pi * mould.radius * mould.radius;
  CylinderContainer region = mould;
  region.open_top = false;
  region.base.z() = std::max(mould.base.z(), detail::highest_top(world));
  // Tall enough for the largest grain in any orientation, however few the grains.
  region.height = std::max(particles.volume() / (area * options.insertion_fraction),
                           2.0 * particles.largest_bounding_radius());
  detail::require_pour_stiffness(world, options.insertion.material, region.height,
                                 particles.largest_bounding_radius(), where);
  DepositionResult result;
  result.insertion = insert_random(world, region, std::move(particles), rng, options.insertion);
  detail::add_missing_walls(world, container_walls(mould, options.insertion.material));
  detail::settle_poured(world, options, region.base.z() + region.height - mould.base.z(), result);
  measure_bed(world, mould, options.core_margin, result);
  return result;
}

/// Not provided: a convex mould has no single floor to pour onto; pour into a box or a cylinder.
template <Shape... Ws, Shape... Ss>
DepositionResult deposit(World<Ws...>& world, const ConvexContainer& mould, ParticleMix<Ss...> particles, Rng& rng,
                         const DepositionOptions& options = {}) = delete;

/// deposit for particles of one shape type.
template <Shape... Ws, Shape S>
DepositionResult deposit(World<Ws...>& world, Container container, std::vector<SampledParticle<S>> particles,
                         Rng& rng, const DepositionOptions& options = {}) {
  return deposit(world, std::move(container), ParticleMix<S>(std::move(particles)), rng, options);
}
/// deposit into a cylinder mould for particles of one shape type.
template <Shape... Ws, Shape S>
DepositionResult deposit(World<Ws...>& world, CylinderContainer mould, std::vector<SampledParticle<S>> particles,
                         Rng& rng, const DepositionOptions& options = {}) {
  return deposit(world, std::move(mould), ParticleMix<S>(std::move(particles)), rng, options);
}

}  // namespace grainpack
