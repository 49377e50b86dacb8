// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/contact/broadphase.hpp"
#include "grainpack/contact/contact.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/packing/container.hpp"
#include "grainpack/packing/progress.hpp"
#include "grainpack/packing/shape_set.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/concepts.hpp"

namespace grainpack {

/// Controls of insert_random.
struct InsertionOptions {
  /// Random placements tried for one particle before giving up, >= 1.
  std::size_t max_attempts_per_particle = 2000;
  /// Uniformly random orientations (Shoemake), else every particle keeps the identity.
  bool random_orientation = true;
  /// Insert in order of decreasing volume (stable): large grains first, as random sequential
  /// addition of a grading must, or the coarse ones find no room among the fines.
  bool largest_first = true;
  /// Throw PackingError when a particle finds no place; false returns the partial result.
  bool throw_on_failure = true;
  Vec3 velocity = Vec3::Zero();  ///< initial velocity of every inserted particle, m/s
  std::uint32_t material = 0;    ///< the World material of the inserted particles
  ProgressOptions progress{};    ///< interval counted in particles
};

/// Outcome of insert_random.
struct InsertionResult {
  std::size_t requested = 0;
  std::size_t placed = 0;
  std::size_t attempts = 0;          ///< placements tried in all
  std::vector<std::size_t> ids;      ///< World ids of the placed particles, in insertion order
  double placed_volume = 0.0;        ///< exact solid volume placed
  /// Solid volume of the grains already in the region or mould (centroid inside) before the call.
  double existing_volume = 0.0;
  double region_packing_fraction = 0.0;  ///< (existing_volume + placed_volume) / region (mould) volume
  bool complete = false;             ///< placed == requested
  bool stopped = false;              ///< the progress callback asked to stop
};

/// A packing protocol could not reach its target; carries the partial result.
class PackingError : public std::runtime_error {
 public:
  PackingError(const std::string& message, std::size_t placed, std::size_t requested)
      : std::runtime_error(message), placed_(placed), requested_(requested) {}
  std::size_t placed() const { return placed_; }
  std::size_t requested() const { return requested_; }

 private:
  std::size_t placed_, requested_;
};

namespace detail {

/// Calls f(set) with the World's particle set of type number `type`.
template <Shape... Ws, class F>
void with_particle_set(const World<Ws...>& world, std::uint32_t type, F&& f) {
  std::uint32_t i = 0;
  ((i++ == type ? f(world.template particles<Ws>()) : void()), ...);
}

/// Extent of a posed shape along each world axis, relative to its centroid: (min, max).
template <Shape S>
std::pair<Vec3, Vec3> axis_extents(const S& shape, const Eigen::Matrix3d& rotation) {
  Vec3 lo, hi;
  for (int a = 0; a < 3; ++a) {
    const Vec3 d = rotation.row(a).transpose();  // world axis a in the body frame
    hi[a] = d.dot(Vec3(shape.support(d)));
    lo[a] = d.dot(Vec3(shape.support(-d)));
  }
  return {lo, hi};
}

}  // namespace detail

namespace detail {

/// Solid volume of the World's particles whose centroid lies in `region` along its walled axes
/// (along periodic ones every particle is inside): the grains a call finds already there.
template <Shape... Ws>
double volume_in_region(const World<Ws...>& world, const Container& region) {
  double total = 0.0;
  for_each_particle_set(world, [&](const auto& set) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        if (!region.periodic[a] && !(set.position[i][a] >= region.lower[a] && set.position[i][a] <= region.upper[a])) {
          inside = false;
        }
      }
      if (inside) total += set.shape[i].volume();
    }
  });
  return total;
}

/// The insertion itself (see insert_random): positions drawn in `region` by the exact extents,
/// kept if `fits_region(shape, pose)` (a mould's holds) and apart from every grain; the fractions count
/// `existing_volume` with the placed grains over `region_volume`.
template <Shape... Ws, Shape... Ss, class Fits>
InsertionResult insert_random_into(World<Ws...>& world, const Container& region, ParticleMix<Ss...> particles,
                                   Rng& rng, const InsertionOptions& options, double region_volume,
                                   double existing_volume, Fits&& fits_region) {
  static_assert(((World<Ws...>::template type_index<Ss> < sizeof...(Ws)) && ...),
                "insert_random: every shape type of the mix must be one of the World's");
  constexpr const char* where = "insert_random";
  if (options.max_attempts_per_particle == 0) {
    detail::throw_invalid(where, "max_attempts_per_particle", 0.0, ">= 1");
  }
  if (options.progress.interval_steps == 0) {
    detail::throw_invalid(where, "progress.interval_steps", 0.0, ">= 1");
  }
  const PeriodicDomain& domain = world.def().domain;
  for (int a = 0; a < 3; ++a) {
    if (region.periodic[a] != domain.periodic[a] ||
        (region.periodic[a] &&
         !(region.lower[a] == domain.lower[a] && region.upper[a] == domain.upper[a]))) {
      detail::throw_invalid(where, "region axis " + std::to_string(a) +
                                       " must be periodic exactly when the World's is, with the "
                                       "World's period (see with_container)");
    }
  }
  InsertionResult result;
  result.existing_volume = existing_volume;
  result.region_packing_fraction = result.existing_volume / region_volume;
  if (particles.size() == 0) {
    result.complete = true;
    return result;
  }

  // Insertion order over every type: decreasing volume, stable (type by type, then draw order),
  // so equal grains keep their draw order.
  struct Item {
    std::uint32_t type, index;
    double volume;
  };
  std::vector<Item> order;
  order.reserve(particles.size());
  {
    std::uint32_t type = 0;
    std::apply([&](const auto&... parts) {
      ((void)[&](const auto& part) {
         for (std::size_t i = 0; i < part.size(); ++i) {
           order.push_back({type, static_cast<std::uint32_t>(i), part[i].volume});
         }
         ++type;
       }(parts), ...);
    }, particles.parts);
  }
  if (options.largest_first) {
    std::stable_sort(order.begin(), order.end(), [](const Item& a, const Item& b) { return a.volume > b.volume; });
  }

  // A periodic pair must touch through one image only (World's rule for its broadphase).
  const double largest = particles.largest_bounding_radius();
  for (int a = 0; a < 3; ++a) {
    const double needed = 4.0 * (1.0 + world.def().neighbor_skin) * largest;
    if (region.periodic[a] && !(region.upper[a] - region.lower[a] > needed)) {
      detail::throw_invalid(where, "periodic length along axis " + std::to_string(a),
                            region.upper[a] - region.lower[a],
                            "> 4 (1 + neighbor_skin) x the largest bounding radius = " +
                                detail::to_text(needed));
    }
  }

  // The broadphase grid holds the bounding spheres of the World's particles (any type) and of
  // those placed here; its size classes come from all of their radii.
  std::vector<double> radii;
  Vec3 lower = region.lower, upper = region.upper;
  detail::for_each_particle_set(world, [&](const auto& set) {
    radii.insert(radii.end(), set.bounding_radius.begin(), set.bounding_radius.end());
    for (const Vec3& x : set.position) {
      lower = lower.cwiseMin(x);
      upper = upper.cwiseMax(x);
    }
  });
  std::apply([&](const auto&... parts) {
    ((void)[&](const auto& part) {
       for (const auto& p : part) radii.push_back(p.shape.bounding_radius());
     }(parts), ...);
  }, particles.parts);
  detail::require_positive(where, "smallest bounding radius", *std::min_element(radii.begin(), radii.end()));
  HierarchicalGrid grid;
  grid.start(radii, lower, upper, domain);
  struct Entry {
    std::uint32_t type, index;
  };
  std::vector<Entry> entries;  // per grid index: the particle's World type and index in its set
  entries.reserve(radii.size());
  {
    std::uint32_t type = 0;
    detail::for_each_particle_set(world, [&](const auto& set) {
      for (std::size_t i = 0; i < set.size(); ++i) {
        grid.add(set.position[i], set.bounding_radius[i]);
        entries.push_back({type, static_cast<std::uint32_t>(i)});
      }
      ++type;
    });
  }
  const NarrowphaseSettings& settings = world.def().narrowphase;

  result.requested = particles.size();
  result.ids.reserve(particles.size());
  detail::ProgressClock clock;
  for (std::size_t n = 0; n < order.size(); ++n) {
    bool placed = false;
    double size = 0.0, volume = 0.0;
    detail::with_tuple_element(particles.parts, order[n].type, [&](auto& part) {
      auto& particle = part[order[n].index];
      using S = std::remove_cvref_t<decltype(particle.shape)>;
      constexpr auto own_type = static_cast<std::uint32_t>(World<Ws...>::template type_index<S>);
      size = particle.size;
      volume = particle.volume;
      const S& shape = particle.shape;
      const double bounding = shape.bounding_radius();
      for (std::size_t attempt = 0; attempt < options.max_attempts_per_particle && !placed; ++attempt) {
        ++result.attempts;
        Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
        if (options.random_orientation) {
          const Eigen::Vector4d wxyz = random_unit_quaternion_wxyz(rng);
          q = Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
        }
        const auto [low, high] = detail::axis_extents(shape, q.toRotationMatrix());
        Vec3 x;
        bool fits = true;
        for (int a = 0; a < 3; ++a) {
          if (region.periodic[a]) {
            x[a] = uniform(rng, region.lower[a], region.upper[a]);
            continue;
          }
          const double lo = region.lower[a] - low[a], hi = region.upper[a] - high[a];
          const double u = uniform01(rng);  // drawn even when it does not fit: fixed consumption
          if (!(hi >= lo)) fits = false;
          x[a] = lo + (hi - lo) * u;
        }
        if (!fits) continue;
        const Pose pose{x, q};
        if (!fits_region(shape, pose)) continue;
        const bool free = grid.for_each_near(x, bounding, [&](std::uint32_t k, const Vec3& image) {
          const Entry& entry = entries[k];
          bool apart = true;
          detail::with_particle_set(world, entry.type, [&](const auto& set) {
            const Contact c = collide(shape, pose, set.shape[entry.index],
                                      Pose{image, set.orientation[entry.index]}, settings);
            apart = (c.status == ContactStatus::separated) ||
                    (c.status == ContactStatus::overlap && !(c.depth > 0.0));
          });
          return apart;
        });
        if (!free) continue;
        const double exact = shape.volume();
        const std::uint32_t tag = particle.tag;
        const std::size_t id = world.add(std::move(particle.shape), pose, options.velocity, Vec3::Zero(),
                                         options.material, tag);
        const auto index = static_cast<std::uint32_t>(world.template particles<S>().size() - 1);
        grid.add(x, bounding);
        entries.push_back({own_type, index});
        result.ids.push_back(id);
        result.placed_volume += exact;
        ++result.placed;
        placed = true;
      }
    });
    result.region_packing_fraction = (result.existing_volume + result.placed_volume) / region_volume;
    const bool report = options.progress.callback &&
                        ((n + 1) % options.progress.interval_steps == 0 || n + 1 == order.size());
    if (report) {
      Progress p;
      p.phase = "insertion";
      p.step = n + 1;
      p.fraction_done = static_cast<double>(result.placed) / static_cast<double>(result.requested);
      p.packing_fraction = result.region_packing_fraction;
      clock.stamp(p, n + 1);
      if (!options.progress.callback(p)) {
        result.stopped = true;
        return result;
      }
    }
    if (!placed) {
      if (!options.throw_on_failure) return result;
      throw PackingError(
          std::string(where) + ": placed " + std::to_string(result.placed) + " of " +
              std::to_string(result.requested) + " particles; particle " + std::to_string(n) +
              " in insertion order (size " + detail::to_text(size) + ", volume " +
              detail::to_text(volume) + ") found no free place in " +
              std::to_string(options.max_attempts_per_particle) +
              " attempts at region packing fraction " +
              detail::to_text(result.region_packing_fraction) + " (all grains in the region, " +
              detail::to_text(result.existing_volume / region_volume) +
              " of it there before this call); random sequential insertion saturates near 0.38 "
              "(spheres): use a larger region and compact",
          result.placed, result.requested);
    }
  }
  result.complete = true;
  return result;
}

/// Solid volume of the World's particles whose centroid lies in the mould.
template <Shape... Ws, Mould M>
double volume_in_region(const World<Ws...>& world, const M& mould) {
  double total = 0.0;
  for_each_particle_set(world, [&](const auto& set) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      if (mould.contains(set.position[i])) total += set.shape[i].volume();
    }
  });
  return total;
}

}  // namespace detail

/// Random sequential insertion of `particles`, of any of the World's shape types, into `region`
/// (World frame), without overlap, in one order over all of them (by decreasing volume unless
/// options.largest_first is false; else type by type in draw order): each particle gets a
/// random orientation and a uniformly random position whose exact extent (support function)
/// lies inside the region along its walled axes; it is kept only if the exact narrowphase test
/// (collide) finds it apart from every particle already in the World, of any type, and those
/// placed before it (bounding-sphere hash first), else redrawn, up to max_attempts_per_particle
/// times. The region may already hold grains: the reported packing fraction counts them (by
/// centroid) with the placed ones. Along the region's periodic axes, which must be the World's,
/// distances are minimum images.
///
/// Every random choice comes from `rng`. When a particle finds no place the insertion stops
/// there: PackingError (placed and requested counts and the fraction reached in it and its
/// message), or, with throw_on_failure = false, the partial result; the placed particles stay in
/// the World. Random sequential addition saturates at about 0.38 for spheres (Zhang & Torquato
/// 2013, PRE 88:053312): insert loosely into a large container and compact (compaction.hpp).
template <Shape... Ws, Shape... Ss>
InsertionResult insert_random(World<Ws...>& world, const Container& region, ParticleMix<Ss...> particles,
                              Rng& rng, const InsertionOptions& options = {}) {
  validate(region, "insert_random");
  const double existing = detail::volume_in_region(world, region);
  return detail::insert_random_into(world, region, std::move(particles), rng, options, region.volume(), existing,
                                    [](const auto&, const Pose&) { return true; });
}

/// Random sequential insertion into a mould (a cylinder or a convex container), as into a box
/// (see above) with every grain wholly inside the mould: positions are drawn in its bounding box
/// and a placement the mould does not hold() counts as a failed attempt. The fractions count
/// the grains whose centroid lies in the mould over the mould's volume. The World must have no
/// periodic axis. Throws std::invalid_argument for an invalid cylinder (see validate).
template <Shape... Ws, Shape... Ss, Mould M>
InsertionResult insert_random(World<Ws...>& world, const M& mould, ParticleMix<Ss...> particles, Rng& rng,
                              const InsertionOptions& options = {}) {
  constexpr const char* where = "insert_random";
  if constexpr (std::same_as<M, CylinderContainer>) validate(mould, where);  // a convex one is valid when built
  detail::require_no_periodic_axis(world, where);
  const double existing = detail::volume_in_region(world, mould);
  return detail::insert_random_into(world, mould.bounding_box(), std::move(particles), rng, options, mould.volume(),
                                    existing,
                                    [&](const auto& shape, const Pose& pose) { return holds(mould, shape, pose); });
}

/// insert_random for particles of one shape type.
template <Shape... Ws, Shape S>
InsertionResult insert_random(World<Ws...>& world, const Container& region,
                              std::vector<SampledParticle<S>> particles, Rng& rng,
                              const InsertionOptions& options = {}) {
  return insert_random(world, region, ParticleMix<S>(std::move(particles)), rng, options);
}
/// insert_random into a mould for particles of one shape type.
template <Shape... Ws, Mould M, Shape S>
InsertionResult insert_random(World<Ws...>& world, const M& mould, std::vector<SampledParticle<S>> particles,
                              Rng& rng, const InsertionOptions& options = {}) {
  return insert_random(world, mould, ParticleMix<S>(std::move(particles)), rng, options);
}

}  // namespace grainpack
