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
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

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
  double region_packing_fraction = 0.0;  ///< placed_volume / region volume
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

/// Spatial hash of bounding spheres in size classes (levels a factor 2 apart, cells twice the
/// level's largest radius), for incremental insertion: queries cost O(1) per neighbour whatever
/// the size ratio, as the hierarchical grid of broadphase.hpp (which only does all-pairs).
class InsertionGrid {
 public:
  struct Entry {
    Vec3 centre;
    double radius;
    std::uint32_t type, index;
  };

  InsertionGrid(double smallest_radius, const PeriodicDomain& domain)
      : base_(smallest_radius), domain_(domain) {}

  void insert(const Vec3& centre, double radius, std::uint32_t type, std::uint32_t index) {
    const std::size_t k = level_of(radius);
    if (k >= levels_.size()) levels_.resize(k + 1);
    Level& level = levels_[k];
    if (level.cells.empty()) setup(level, k);
    std::array<long, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = cell_coordinate(level, a, centre[a]);
    level.cells[key(c)].push_back({centre, radius, type, index});
  }

  /// Calls f(entry, image_of_query_offset) for every entry whose sphere meets (centre, radius);
  /// stops early when f returns false. `offset` is entry.centre's image nearest `centre`.
  template <class F>
  bool for_each_near(const Vec3& centre, double radius, F&& f) const {
    for (std::size_t k = 0; k < levels_.size(); ++k) {
      const Level& level = levels_[k];
      if (level.cells.empty()) continue;
      const double reach = radius + level.max_radius;
      std::array<std::vector<long>, 3> spans;
      for (int a = 0; a < 3; ++a) {
        const long lo = cell_coordinate(level, a, centre[a] - reach, false);
        const long hi = cell_coordinate(level, a, centre[a] + reach, false);
        if (domain_.periodic[a]) {
          const long n = level.count[a];
          if (hi - lo + 1 >= n) {
            for (long v = 0; v < n; ++v) spans[a].push_back(v);
          } else {
            for (long v = lo; v <= hi; ++v) spans[a].push_back(((v % n) + n) % n);
          }
        } else {
          for (long v = lo; v <= hi; ++v) spans[a].push_back(v);
        }
      }
      for (const long x : spans[0]) {
        for (const long y : spans[1]) {
          for (const long z : spans[2]) {
            const auto it = level.cells.find(key({x, y, z}));
            if (it == level.cells.end()) continue;
            for (const Entry& e : it->second) {
              const Vec3 image = nearest_image(centre, e.centre);
              const double touch = radius + e.radius;
              if ((image - centre).squaredNorm() < touch * touch && !f(e, image)) return false;
            }
          }
        }
      }
    }
    return true;
  }

  /// `to` moved by whole periods to the image nearest `from`.
  Vec3 nearest_image(const Vec3& from, const Vec3& to) const {
    return domain_.nearest_image(from, to);
  }

 private:
  struct Level {
    double max_radius = 0.0;
    Vec3 cell = Vec3::Ones();
    std::array<long, 3> count{1, 1, 1};  // cells per periodic axis
    std::unordered_map<std::uint64_t, std::vector<Entry>> cells;
  };

  std::size_t level_of(double radius) const {
    if (!(radius > base_)) return 0;
    return static_cast<std::size_t>(std::max(0.0, std::ceil(std::log2(radius / base_))));
  }
  void setup(Level& level, std::size_t k) const {
    level.max_radius = std::ldexp(base_, static_cast<int>(k));
    const double side = 2.0 * level.max_radius;
    for (int a = 0; a < 3; ++a) {
      if (domain_.periodic[a]) {
        const double period = domain_.upper[a] - domain_.lower[a];
        level.count[a] = std::max(1L, static_cast<long>(std::floor(period / side)));
        level.cell[a] = period / static_cast<double>(level.count[a]);
      } else {
        level.cell[a] = side;
      }
    }
  }
  long cell_coordinate(const Level& level, int a, double x, bool wrap = true) const {
    const double origin = domain_.periodic[a] ? domain_.lower[a] : 0.0;
    long c = static_cast<long>(std::floor((x - origin) / level.cell[a]));
    if (wrap && domain_.periodic[a]) c = ((c % level.count[a]) + level.count[a]) % level.count[a];
    return c;
  }
  static std::uint64_t key(const std::array<long, 3>& c) {
    // 21 bits per axis; a collision only merges two cells' lists (never loses an entry).
    const auto part = [](long v) { return static_cast<std::uint64_t>(v + (1L << 20)) & 0x1FFFFFu; };
    return part(c[0]) | (part(c[1]) << 21) | (part(c[2]) << 42);
  }

  double base_;
  PeriodicDomain domain_;
  std::vector<Level> levels_;
};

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

/// Random sequential insertion of `particles` into `region` (World frame), without overlap:
/// each particle gets a random orientation and a uniformly random position whose exact extent
/// (support function) lies inside the region along its walled axes; it is kept only if the
/// exact narrowphase test (collide) finds it apart from every particle already in the World
/// (bounding-sphere hash first), else redrawn, up to max_attempts_per_particle times. Along the
/// region's periodic axes, which must be the World's, distances are minimum images.
///
/// Every random choice comes from `rng`. When a particle finds no place the insertion stops
/// there: PackingError (placed and requested counts in it and its message), or, with
/// throw_on_failure = false, the partial result; the placed particles stay in the World.
/// Random sequential addition saturates at about 0.38 for spheres (Zhang & Torquato 2013, PRE
/// 88:053312): insert loosely into a large container and compact (compaction.hpp).
template <Shape... Ws, Shape S>
InsertionResult insert_random(World<Ws...>& world, const Container& region,
                              std::vector<SampledParticle<S>> particles, Rng& rng,
                              const InsertionOptions& options = {}) {
  constexpr const char* where = "insert_random";
  validate(region, where);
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
  if (particles.empty()) {
    InsertionResult empty;
    empty.complete = true;
    return empty;
  }

  // Insertion order: decreasing volume, stable, so equal grains keep their draw order.
  std::vector<std::size_t> order(particles.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (options.largest_first) {
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return particles[a].volume > particles[b].volume;
    });
  }

  // A periodic pair must touch through one image only (World's rule for its broadphase).
  double largest = 0.0;
  for (const auto& p : particles) largest = std::max(largest, p.shape.bounding_radius());
  for (int a = 0; a < 3; ++a) {
    const double needed = 4.0 * (1.0 + world.def().neighbor_skin) * largest;
    if (region.periodic[a] && !(region.upper[a] - region.lower[a] > needed)) {
      detail::throw_invalid(where, "periodic length along axis " + std::to_string(a),
                            region.upper[a] - region.lower[a],
                            "> 4 (1 + neighbor_skin) x the largest bounding radius = " +
                                detail::to_text(needed));
    }
  }

  // The hash holds the World's particles (any type) and those placed here.
  double smallest = std::numeric_limits<double>::infinity();
  for (const auto& p : particles) smallest = std::min(smallest, p.shape.bounding_radius());
  detail::for_each_particle_set(world, [&](const auto& set) {
    for (double r : set.bounding_radius) smallest = std::min(smallest, r);
  });
  detail::require_positive(where, "smallest bounding radius", smallest);
  detail::InsertionGrid grid(smallest, domain);
  {
    std::uint32_t type = 0;
    detail::for_each_particle_set(world, [&](const auto& set) {
      for (std::size_t i = 0; i < set.size(); ++i) {
        grid.insert(set.position[i], set.bounding_radius[i], type, static_cast<std::uint32_t>(i));
      }
      ++type;
    });
  }
  constexpr auto own_type = static_cast<std::uint32_t>(World<Ws...>::template type_index<S>);
  const NarrowphaseSettings& settings = world.def().narrowphase;

  InsertionResult result;
  result.requested = particles.size();
  result.ids.reserve(particles.size());
  detail::ProgressClock clock;
  for (std::size_t n = 0; n < order.size(); ++n) {
    SampledParticle<S>& particle = particles[order[n]];
    const S& shape = particle.shape;
    const double bounding = shape.bounding_radius();
    bool placed = false;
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
      const bool free = grid.for_each_near(x, bounding, [&](const auto& entry, const Vec3& image) {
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
      const double volume = shape.volume();
      const std::size_t id = world.add(std::move(particle.shape), pose, options.velocity, Vec3::Zero(),
                                       options.material);
      const auto index = static_cast<std::uint32_t>(world.template particles<S>().size() - 1);
      grid.insert(x, bounding, own_type, index);
      result.ids.push_back(id);
      result.placed_volume += volume;
      ++result.placed;
      placed = true;
    }
    result.region_packing_fraction = result.placed_volume / region.volume();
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
              " in insertion order (size " + detail::to_text(particle.size) + ", volume " +
              detail::to_text(particle.volume) + ") found no free place in " +
              std::to_string(options.max_attempts_per_particle) +
              " attempts at region packing fraction " +
              detail::to_text(result.region_packing_fraction) +
              "; random sequential insertion saturates near 0.38 (spheres): use a larger region "
              "and compact",
          result.placed, result.requested);
    }
  }
  result.complete = true;
  return result;
}

}  // namespace grainpack
