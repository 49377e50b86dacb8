// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <type_traits>

#include "grainpack/detail/validate.hpp"
#include "grainpack/dem/walls.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/packing/container.hpp"
#include "grainpack/packing/progress.hpp"
#include "grainpack/shapes/concepts.hpp"

// Uniaxial (piston) compaction, as a lab mould does it: the grains rest in a container (walls on
// the sides and the floor, e.g. after deposit()), a flat piston comes down on them along -z at a
// controlled strain rate until a target stress or packing fraction, or holds a target stress by a
// servo on its velocity. Gravity may stay on: the bed's weight goes to the floor, the piston
// measures what it applies.

namespace grainpack {

/// What drives the piston.
enum class PistonControl {
  strain_rate,  ///< down at strain_per_step until a target; then hold (servo at the stress target, or still)
  stress,       ///< servo on the velocity towards target_stress from the start
};

enum class UniaxialStatus {
  running,                   ///< not finished: call run() again
  reached_stress,            ///< the piston stress is within stress_tolerance of the target, settled
  reached_packing_fraction,  ///< the packing fraction target was reached and the packing relaxed
  overlap_limit,             ///< the overlaps reached overlap_limit first: stiffer grains or a lower target
  max_steps,                 ///< UniaxialOptions::max_steps ran out first
  stopped,                   ///< the progress callback asked to stop
};

/// Controls of the uniaxial compaction. Stress in Pa; rates per step (the World's time step).
struct UniaxialOptions {
  PistonControl control = PistonControl::strain_rate;
  /// Piston stress (force of the grains on the piston / its area) to reach, Pa; 0: none. Needed
  /// (> 0) with PistonControl::stress.
  double target_stress = 0.0;
  /// Packing fraction under the piston to reach, in (0, 1); 0: none (strain_rate control only).
  double target_packing_fraction = 0.0;
  /// Largest piston strain per step (speed / height under the piston x time step), (0, 0.01]:
  /// the strain_rate control's speed and the servo's limit.
  double strain_per_step = 1e-5;
  /// The servo's proportional band: full speed while the stress is more than this fraction of
  /// the target away, proportionally slower inside, (0, 1].
  double servo_band = 0.25;
  /// Done at the stress target when |stress - target| <= this x target (and settled), (0, 1).
  double stress_tolerance = 0.05;
  /// Settled when the kinetic energy is at most this times the elastic energy of the contacts.
  double kinetic_energy_ratio = 1e-3;
  /// Compression stops (overlap_limit) when the largest overlap / smaller volume-equivalent
  /// radius exceeds this, in (0, WorldDef::max_overlap).
  double overlap_limit = 0.05;
  std::size_t check_interval = 10;   ///< steps between the checks, >= 1
  std::size_t max_steps = 2000000;   ///< steps in all (over every run() call)
  std::uint32_t material = 0;        ///< the piston's material, if the protocol adds it
  ProgressOptions progress{};
};

/// Where a uniaxial compaction is: everything needed to continue it after a checkpoint.
struct UniaxialState {
  /// press: down at the strain rate; hold_stress: the servo at target_stress; hold_position:
  /// still at the packing fraction target while the packing relaxes.
  enum class Phase : std::uint32_t { press, hold_stress, hold_position, done };
  Phase phase = Phase::press;
  UniaxialStatus status = UniaxialStatus::running;
  std::size_t piston = 0;       ///< the piston's wall index in the World
  std::size_t steps = 0;        ///< steps taken by the protocol
  double floor = 0.0;           ///< z of the container's floor
  double area = 0.0;            ///< the container's cross-section, m^2
  double solid_volume = 0.0;
  double start_fraction = 0.0;

  template <class Self, class Archive>
  static void visit(Self& self, Archive& ar) {
    auto phase = static_cast<std::uint32_t>(self.phase);
    auto status = static_cast<std::uint32_t>(self.status);
    ar(phase), ar(status);
    if constexpr (!std::is_const_v<Self>) {
      if (phase > 3 || status > 5) ar.fail("uniaxial state: phase or status out of range");
      self.phase = static_cast<Phase>(phase);
      self.status = static_cast<UniaxialStatus>(status);
    }
    ar(self.piston), ar(self.steps), ar(self.floor), ar(self.area), ar(self.solid_volume);
    ar(self.start_fraction);
  }
};

/// Outcome of a uniaxial compaction (or of one run() call while it is running).
struct UniaxialResult {
  UniaxialStatus status = UniaxialStatus::running;
  std::size_t steps = 0;
  double time = 0.0;              ///< World::time(), s
  double stress = 0.0;            ///< piston stress at the last force evaluation, Pa
  double piston_height = 0.0;     ///< piston z above the floor, m
  double packing_fraction = 0.0;  ///< solid volume / (area x piston height)
  double start_packing_fraction = 0.0;  ///< the same with the piston where it started
  double kinetic_energy = 0.0;    ///< J
  OverlapStatistics overlaps;
  std::size_t piston = 0;         ///< the piston's wall index in the World
  double wall_seconds = 0.0;      ///< of the last run() call
};

/// The uniaxial compaction of the World's grains in `container` (its cross-section is the
/// piston's area; the World holds its side walls and floor, or periodic sides). The piston is
/// the World's wall facing -z if it has one (the container's top), else a wall the protocol adds
/// at the top of the highest grain. Deterministic: every decision reads the World's state, which
/// is the same bits on any thread count.
template <Shape... Ws>
class UniaxialCompaction {
 public:
  UniaxialCompaction(World<Ws...>& world, const Container& container, const UniaxialOptions& options)
      : world_(world), options_(options) {
    validate_options();
    validate(container, where);
    detail::require_matching_domain(world, container, where);
    if (container.periodic[2]) detail::throw_invalid(where, "a container periodic along z has no floor for a piston");
    start(container.lower.z(), container.extent().x() * container.extent().y());
  }
  /// The compaction in a cylinder mould standing on z (axis 2): the piston's area is pi r^2. The
  /// mould's walls the World lacks (container_walls: side, floor and, unless open_top, the lid)
  /// are added of options.material; the piston is the World's wall facing -z (the lid) if it has
  /// one, else (an open mould) a wall added at the top of the highest grain, as in a box. The
  /// World must have no periodic axis. Throws std::invalid_argument for an invalid
  /// cylinder or an axis other than 2.
  UniaxialCompaction(World<Ws...>& world, const CylinderContainer& mould, const UniaxialOptions& options)
      : world_(world), options_(options) {
    validate_options();
    validate(mould, where);
    if (mould.axis != 2) detail::throw_invalid(where, "axis", mould.axis, "2 (the piston moves along -z)");
    detail::require_no_periodic_axis(world, where);
    if (world.size() == 0) detail::throw_invalid(where, "the World has no particles");
    detail::add_missing_walls(world, container_walls(mould, options_.material));
    start(mould.base.z(), std::numbers::pi * mould.radius * mould.radius);
  }
  /// Continues from `state` (e.g. read from a checkpoint with its World).
  UniaxialCompaction(World<Ws...>& world, const UniaxialState& state, const UniaxialOptions& options)
      : world_(world), options_(options), state_(state) {
    validate_options();
    if (state_.piston >= world.walls().size()) {
      detail::throw_invalid(where, "state.piston", static_cast<double>(state_.piston),
                            "< the World's wall count " + std::to_string(world.walls().size()));
    }
  }

  const UniaxialState& state() const { return state_; }

  /// Piston stress of the last force evaluation: the grains' force on it along +z / area, Pa.
  double stress() const { return world_.wall_force(state_.piston).z() / state_.area; }
  /// Piston z above the floor, m.
  double height() const { return -world_.walls()[state_.piston].plane.offset - state_.floor; }
  double fraction() const { return state_.solid_volume / (state_.area * height()); }

  /// Steps until a target, a limit, a stop, or `step_budget` steps in this call.
  UniaxialResult run(std::size_t step_budget = std::numeric_limits<std::size_t>::max()) {
    detail::ProgressClock clock;
    clock.restart_rate(world_.step_count());
    std::size_t taken = 0;
    while (state_.phase != UniaxialState::Phase::done && taken < step_budget) {
      if (state_.steps >= options_.max_steps) {
        finish(UniaxialStatus::max_steps);
        break;
      }
      world_.set_wall_velocity(state_.piston, Vec3(0.0, 0.0, -piston_speed()));
      world_.step(1);
      ++state_.steps;
      ++taken;
      if (state_.steps % options_.check_interval == 0) check();
      if (options_.progress.callback && state_.steps % options_.progress.interval_steps == 0) {
        if (!report(clock)) finish(UniaxialStatus::stopped);
      }
    }
    if (state_.phase == UniaxialState::Phase::done) world_.set_wall_velocity(state_.piston, Vec3::Zero());
    UniaxialResult r;
    r.status = state_.status;
    r.steps = state_.steps;
    r.time = world_.time();
    r.stress = stress();
    r.piston_height = height();
    r.packing_fraction = fraction();
    r.start_packing_fraction = state_.start_fraction;
    r.kinetic_energy = world_.kinetic_energy();
    r.overlaps = world_.overlap_statistics();
    r.piston = state_.piston;
    r.wall_seconds = clock.elapsed();
    return r;
  }

 private:
  static constexpr const char* where = "UniaxialCompaction";

  /// The common start: the floor's z and the piston's area.
  void start(double floor, double area) {
    if (world_.size() == 0) detail::throw_invalid(where, "the World has no particles");
    state_.floor = floor;
    state_.area = area;
    state_.solid_volume = solid_volume(world_);
    state_.piston = find_or_add_piston();
    state_.start_fraction = fraction();
    if (!(height() > 0.0)) detail::throw_invalid(where, "piston height above the floor", height(), "> 0");
    if (options_.control == PistonControl::stress) {
      state_.phase = UniaxialState::Phase::hold_stress;
    } else if (options_.target_packing_fraction > 0.0 && !(options_.target_packing_fraction > state_.start_fraction)) {
      state_.phase = UniaxialState::Phase::hold_position;  // already there: only relax
    }
  }

  void validate_options() const {
    const UniaxialOptions& o = options_;
    if (static_cast<unsigned>(o.control) > static_cast<unsigned>(PistonControl::stress)) {
      detail::throw_invalid(where, "control", static_cast<double>(o.control), "strain_rate or stress");
    }
    if (!(o.target_stress >= 0.0 && std::isfinite(o.target_stress))) {
      detail::throw_invalid(where, "target_stress", o.target_stress, "finite and >= 0 (0: none)");
    }
    if (!(o.target_packing_fraction == 0.0 ||
          (o.target_packing_fraction > 0.0 && o.target_packing_fraction < 1.0))) {
      detail::throw_invalid(where, "target_packing_fraction", o.target_packing_fraction, "0 (none) or in (0, 1)");
    }
    if (o.control == PistonControl::stress && !(o.target_stress > 0.0)) {
      detail::throw_invalid(where, "target_stress", o.target_stress, "> 0 with PistonControl::stress");
    }
    if (o.control == PistonControl::stress && o.target_packing_fraction != 0.0) {
      detail::throw_invalid(where, "target_packing_fraction", o.target_packing_fraction,
                            "0 with PistonControl::stress (the stress sets the packing)");
    }
    if (o.control == PistonControl::strain_rate && o.target_stress == 0.0 && o.target_packing_fraction == 0.0) {
      detail::throw_invalid(where, "target_stress and target_packing_fraction are both 0; allowed: at least one "
                                   "target with PistonControl::strain_rate");
    }
    if (!(o.strain_per_step > 0.0 && o.strain_per_step <= 0.01)) {
      detail::throw_invalid(where, "strain_per_step", o.strain_per_step, "(0, 0.01]");
    }
    if (!(o.servo_band > 0.0 && o.servo_band <= 1.0)) detail::throw_invalid(where, "servo_band", o.servo_band, "(0, 1]");
    if (!(o.stress_tolerance > 0.0 && o.stress_tolerance < 1.0)) {
      detail::throw_invalid(where, "stress_tolerance", o.stress_tolerance, "(0, 1)");
    }
    if (!(o.kinetic_energy_ratio > 0.0 && std::isfinite(o.kinetic_energy_ratio))) {
      detail::throw_invalid(where, "kinetic_energy_ratio", o.kinetic_energy_ratio, "finite and > 0");
    }
    if (!(o.overlap_limit > 0.0 && o.overlap_limit < world_.def().max_overlap)) {
      detail::throw_invalid(where, "overlap_limit", o.overlap_limit,
                            "(0, WorldDef::max_overlap = " + detail::to_text(world_.def().max_overlap) + ")");
    }
    if (o.check_interval == 0) detail::throw_invalid(where, "check_interval", 0.0, ">= 1");
    if (o.progress.interval_steps == 0) detail::throw_invalid(where, "progress.interval_steps", 0.0, ">= 1");
  }

  /// The World's first plane wall facing -z, else a new one at the top of the highest grain.
  std::size_t find_or_add_piston() {
    const auto& walls = world_.walls();
    for (std::size_t w = 0; w < walls.size(); ++w) {
      if (walls[w].kind == WallKind::plane && walls[w].plane.normal == Vec3(0.0, 0.0, -1.0)) return w;
    }
    const double top = detail::highest_top(world_);
    return world_.add_wall({Plane::through(Vec3(0.0, 0.0, top), -Vec3::UnitZ()), Vec3::Zero(), options_.material});
  }

  /// Downward piston speed for the next step, m/s (negative moves it up).
  double piston_speed() const {
    const double dt = world_.time_step();
    const double full = options_.strain_per_step * height() / dt;
    switch (state_.phase) {
      case UniaxialState::Phase::press: {
        const double target = options_.target_packing_fraction;
        if (target > 0.0) {  // end the step exactly at the target height
          const double remaining = height() - state_.solid_volume / (state_.area * target);
          return std::clamp(remaining / dt, 0.0, full);
        }
        return full;
      }
      case UniaxialState::Phase::hold_stress: {
        // Proportional servo: full speed outside the band, proportionally slower inside.
        const double error = (options_.target_stress - stress()) / options_.target_stress;
        return full * std::clamp(error / options_.servo_band, -1.0, 1.0);
      }
      case UniaxialState::Phase::hold_position:
      case UniaxialState::Phase::done: break;
    }
    return 0.0;
  }

  bool settled() const {
    return world_.kinetic_energy() <= options_.kinetic_energy_ratio * world_.elastic_energy();
  }

  void check() {
    if (world_.overlap_statistics().max_relative > options_.overlap_limit) {
      finish(UniaxialStatus::overlap_limit);
      return;
    }
    const double target_fraction = options_.target_packing_fraction;
    switch (state_.phase) {
      case UniaxialState::Phase::press:
        if (options_.target_stress > 0.0 && stress() >= options_.target_stress) {
          state_.phase = UniaxialState::Phase::hold_stress;
        } else if (target_fraction > 0.0 && fraction() >= target_fraction * (1.0 - 1e-12)) {
          state_.phase = UniaxialState::Phase::hold_position;
        }
        break;
      case UniaxialState::Phase::hold_stress:
        if (std::abs(stress() - options_.target_stress) <= options_.stress_tolerance * options_.target_stress &&
            settled()) {
          finish(UniaxialStatus::reached_stress);
        }
        break;
      case UniaxialState::Phase::hold_position:
        if (settled()) finish(UniaxialStatus::reached_packing_fraction);
        break;
      case UniaxialState::Phase::done: break;
    }
  }

  void finish(UniaxialStatus status) {
    state_.status = status;
    state_.phase = UniaxialState::Phase::done;
  }

  bool report(detail::ProgressClock& clock) {
    Progress p;
    p.phase = state_.phase == UniaxialState::Phase::hold_position ? "relaxation" : "compression";
    p.step = world_.step_count();
    p.time = world_.time();
    p.packing_fraction = fraction();
    if (options_.target_stress > 0.0) {
      p.fraction_done = std::clamp(stress() / options_.target_stress, 0.0, 1.0);
    } else if (options_.target_packing_fraction > 0.0) {
      p.fraction_done = std::clamp((p.packing_fraction - state_.start_fraction) /
                                       (options_.target_packing_fraction - state_.start_fraction), 0.0, 1.0);
    }
    p.kinetic_energy = world_.kinetic_energy();
    p.max_overlap = world_.overlap_statistics().max_relative;
    clock.stamp(p, p.step);
    return options_.progress.callback(p);
  }

  World<Ws...>& world_;
  UniaxialOptions options_;
  UniaxialState state_;
};

/// Compacts the World's grains in `container` with a piston to the end (see UniaxialCompaction).
template <Shape... Ws>
UniaxialResult compact_uniaxial(World<Ws...>& world, const Container& container, const UniaxialOptions& options) {
  UniaxialCompaction<Ws...> compaction(world, container, options);
  return compaction.run();
}

/// Compacts the World's grains in a cylinder mould with a piston to the end (see
/// UniaxialCompaction): a lab's cylinder mould pressed by its piston.
template <Shape... Ws>
UniaxialResult compact_uniaxial(World<Ws...>& world, const CylinderContainer& mould, const UniaxialOptions& options) {
  UniaxialCompaction<Ws...> compaction(world, mould, options);
  return compaction.run();
}

}  // namespace grainpack
