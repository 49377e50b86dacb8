// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "grainpack/analysis/mixture.hpp"
#include "grainpack/analysis/particle_size.hpp"
#include "grainpack/analysis/sieve_size.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/grading/achieved_grading.hpp"
#include "grainpack/grading/size_distribution.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/random_octahedron.hpp"
#include "grainpack/shapes/sphere.hpp"

// What to pack: shape kinds with volume proportions, each particle sized by one size measure
// that must be the one the grading was measured in.

namespace grainpack {


/// Customization point for resizing a shape about its centroid: specialise for a host shape,
/// or give it a member `S scaled(double factor) const` (as ConvexPolyhedron has).
template <class S>
struct ShapeScaling {
  static S scaled(const S& shape, double factor)
    requires requires { { shape.scaled(factor) } -> std::convertible_to<S>; }
  {
    return shape.scaled(factor);
  }
};
template <>
struct ShapeScaling<Sphere> {
  static Sphere scaled(const Sphere& s, double factor) { return Sphere(s.radius() * factor); }
};
template <>
struct ShapeScaling<Ellipsoid> {
  static Ellipsoid scaled(const Ellipsoid& e, double factor) {
    const Vec3 axes = e.semi_axes() * factor;
    return Ellipsoid(axes.x(), axes.y(), axes.z());
  }
};

/// A shape that ShapeScaling can resize.
template <class S>
concept ScalableShape = Shape<S> && requires(const S& s, double factor) {
  { ShapeScaling<S>::scaled(s, factor) } -> std::convertible_to<S>;
};

/// `shape` scaled by `factor` (finite, > 0) about its centroid.
template <ScalableShape S>
S scaled_shape(const S& shape, double factor) {
  detail::require_positive("scaled_shape", "factor", factor);
  return ShapeScaling<S>::scaled(shape, factor);
}


/// One kind of particle in a ShapeSet: its share of the solid volume and how to make a
/// particle of it whose size (in the set's SizeMeasure) is a given d.
template <Shape S>
struct ShapeKind {
  std::string name;
  double proportion = 1.0;  ///< volume fraction of the kind; the set's proportions sum to 1
  /// make(rng, d): a particle of size d, centred on its centroid. A fixed shape ignores rng; a
  /// random one (cement octahedra, gravel ellipsoids) draws from it.
  std::function<S(Rng&, double)> make;
};

/// What to pack: particle kinds of shape type S with volume proportions, all sized by one
/// SizeMeasure. The factories below build the paper's sets; `from_shapes` takes any list.
template <Shape S>
class ShapeSet {
 public:
  /// Throws std::invalid_argument unless kinds is non-empty, each kind has a `make`, and the
  /// proportions are finite, >= 0 and sum to 1 within 1e-9.
  ShapeSet(std::vector<ShapeKind<S>> kinds, SizeMeasure measure)
      : kinds_(std::move(kinds)), measure_(measure) {
    constexpr const char* where = "ShapeSet";
    if (kinds_.empty()) detail::throw_invalid(where, "kinds is empty; allowed: >= 1 kind");
    double sum = 0.0;
    for (std::size_t i = 0; i < kinds_.size(); ++i) {
      sum += detail::require_non_negative(where, "proportion of kind " + std::to_string(i) + " (" +
                                                     kinds_[i].name + ")",
                                          kinds_[i].proportion);
      if (!kinds_[i].make) {
        detail::throw_invalid(where, "kind " + std::to_string(i) + " has no make function");
      }
    }
    if (!(std::abs(sum - 1.0) <= 1e-9)) {
      detail::throw_invalid(where, "sum of proportions", sum, "1 within 1e-9");
    }
  }

  /// Fixed shapes with volume proportions: each is resized to the drawn size in `measure`
  /// (its size is measured once here; sieve_size costs about 1 ms per shape).
  static ShapeSet from_shapes(const std::vector<S>& shapes, const std::vector<double>& proportions,
                              SizeMeasure measure, const std::vector<std::string>& names = {})
    requires ScalableShape<S>
  {
    constexpr const char* where = "ShapeSet::from_shapes";
    if (shapes.size() != proportions.size()) {
      detail::throw_invalid(where, "proportions.size() = " + std::to_string(proportions.size()) +
                                       " differs from shapes.size() = " +
                                       std::to_string(shapes.size()) + "; allowed: equal sizes");
    }
    if (!names.empty() && names.size() != shapes.size()) {
      detail::throw_invalid(where, "names must be empty or one per shape");
    }
    std::vector<ShapeKind<S>> kinds;
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      const double size = particle_size(shapes[i], measure);
      detail::require_positive(where, "size of shape " + std::to_string(i), size);
      S unit = scaled_shape(shapes[i], 1.0 / size);
      kinds.push_back({names.empty() ? "shape " + std::to_string(i) : names[i], proportions[i],
                       [unit = std::move(unit)](Rng&, double d) { return scaled_shape(unit, d); }});
    }
    return ShapeSet(std::move(kinds), measure);
  }

  std::size_t size() const { return kinds_.size(); }
  const std::vector<ShapeKind<S>>& kinds() const { return kinds_; }
  const ShapeKind<S>& kind(std::size_t i) const { return kinds_.at(i); }
  SizeMeasure measure() const { return measure_; }

 private:
  std::vector<ShapeKind<S>> kinds_;
  SizeMeasure measure_;
};

/// Monodisperse or graded spheres (every measure is the diameter).
template <class = void>  // a template: compiled only where called
ShapeSet<Sphere> sphere_set() {
  return ShapeSet<Sphere>({{"Sphere", 1.0, [](Rng&, double d) { return Sphere(0.5 * d); }}},
                          SizeMeasure::sieve_size);
}

/// The nine polyhedra of Table 2 of He et al. (2015) with the chosen column's volume
/// proportions, sized by sieve size (the default, as a grading sizes crushed rock) or another
/// measure. Kinds with proportion 0 are kept (they are never drawn).
template <class = void>  // a template: compiled only where called
ShapeSet<ConvexPolyhedron> nine_polyhedra_set(Table2Column column,
                                              SizeMeasure measure = SizeMeasure::sieve_size) {
  const ShapeMix<ConvexPolyhedron> mix = nine_polyhedra_mix(column);
  std::vector<std::string> names;
  for (const Table2Row& row : table2) names.emplace_back(name(row.kind));
  if (measure == SizeMeasure::sieve_size) {  // the mix measured them already
    std::vector<ShapeKind<ConvexPolyhedron>> kinds;
    for (std::size_t i = 0; i < mix.size(); ++i) {
      ConvexPolyhedron unit = mix.shape(i).scaled(1.0 / mix.sieve_sizes()[i]);
      kinds.push_back({names[i], mix.proportion(i),
                       [unit = std::move(unit)](Rng&, double d) { return unit.scaled(d); }});
    }
    return ShapeSet<ConvexPolyhedron>(std::move(kinds), measure);
  }
  return ShapeSet<ConvexPolyhedron>::from_shapes(mix.shapes(), mix.proportions(), measure, names);
}

/// Ranges of the gravel ellipsoids: elongation b/a and flatness c/b, each uniform in its range.
/// The defaults are the paper's preferred region for river gravel (IN, AZ): elongation above
/// 0.3 and flatness above 0.4 (He et al. 2015, section 2 and Figure 4).
struct GravelEllipsoidSpec {
  double elongation_min = 0.3;
  double elongation_max = 1.0;
  double flatness_min = 0.4;
  double flatness_max = 1.0;
};

/// River gravel as ellipsoids with random elongation and flatness (GravelEllipsoidSpec), sized by
/// sieve size (exact, ellipsoid_sieve_size) by default.
template <class = void>  // a template: compiled only where called
ShapeSet<Ellipsoid> gravel_ellipsoid_set(const GravelEllipsoidSpec& spec = {},
                                         SizeMeasure measure = SizeMeasure::sieve_size) {
  constexpr const char* where = "gravel_ellipsoid_set";
  const auto check_range = [&](const char* lo_name, double lo, const char* hi_name, double hi) {
    if (!(lo > 0.0 && lo <= 1.0)) detail::throw_invalid(where, lo_name, lo, "(0, 1]");
    if (!(hi >= lo && hi <= 1.0)) {
      detail::throw_invalid(where, hi_name, hi, "[" + detail::to_text(lo) + ", 1]");
    }
  };
  check_range("spec.elongation_min", spec.elongation_min, "spec.elongation_max", spec.elongation_max);
  check_range("spec.flatness_min", spec.flatness_min, "spec.flatness_max", spec.flatness_max);
  return ShapeSet<Ellipsoid>(
      {{"Gravel ellipsoid", 1.0,
        [spec, measure](Rng& rng, double d) {
          const double elongation = uniform(rng, spec.elongation_min, spec.elongation_max);
          const double flatness = uniform(rng, spec.flatness_min, spec.flatness_max);
          const Ellipsoid unit = Ellipsoid::from_elongation_flatness(1.0, elongation, flatness);
          return ShapeScaling<Ellipsoid>::scaled(unit, d / particle_size(unit, measure));
        }}},
      measure);
}

/// Cement grains as random octahedra (random_octahedron.hpp, He et al. 2015 section 3), sized by
/// the longest axis by default as in the paper; equivalent_diameter matches a laser-diffraction
/// PSD; sieve_size is allowed but costs a search (about 1 ms) per particle.
template <class = void>  // a template: compiled only where called
ShapeSet<ConvexPolyhedron> cement_octahedron_set(
    const RandomOctahedronSpec& spec = {}, SizeMeasure measure = SizeMeasure::longest_dimension) {
  if (!(spec.variation >= 0.0 && spec.variation < 1.0)) {
    detail::throw_invalid("cement_octahedron_set", "spec.variation", spec.variation, "[0, 1)");
  }
  return ShapeSet<ConvexPolyhedron>(
      {{"Random octahedron", 1.0,
        [spec, measure](Rng& rng, double d) {
          if (measure == SizeMeasure::longest_dimension) return random_octahedron(rng, d, spec);
          const ConvexPolyhedron unit = random_octahedron(rng, 1.0, spec);
          return unit.scaled(d / particle_size(unit, measure));
        }}},
      measure);
}

/// One particle drawn from a ShapeSet.
template <Shape S>
struct SampledParticle {
  using ShapeType = S;
  S shape;
  std::size_t kind = 0;  ///< index into the set's kinds
  double size = 0.0;     ///< in the set's SizeMeasure, as drawn from the grading
  double volume = 0.0;   ///< of `shape`
  /// The World tag insertion gives the particle (World::tag; kept in checkpoints and written by
  /// every writer): set it to tell rock from gravel or one size class from another.
  std::uint32_t tag = 0;
};

namespace detail {

/// The kind whose volume lags most behind its proportion (ties to the larger proportion, then
/// the lower index), as ShapeSelection::volume_deficit of mixture.hpp: deterministic, and the
/// realised volume fractions match the proportions to within one particle.
template <Shape S>
std::size_t most_lagging_kind(const ShapeSet<S>& set, const std::vector<double>& volume_drawn,
                              double total) {
  std::size_t chosen = 0;
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < set.size(); ++i) {
    const double p = set.kind(i).proportion;
    if (p <= 0.0) continue;
    const double deficit = p * total - volume_drawn[i];
    if (deficit > best || (deficit == best && p > set.kind(chosen).proportion)) {
      best = deficit;
      chosen = i;
    }
  }
  return chosen;
}

template <Shape S, class Done>
std::vector<SampledParticle<S>> sample_until(const ShapeSet<S>& set, const Grading& grading,
                                             Rng& rng, Done&& done) {
  std::vector<double> volume_drawn(set.size(), 0.0);
  double total = 0.0;
  std::vector<SampledParticle<S>> particles;
  while (!done(particles.size(), total)) {
    const std::size_t kind = most_lagging_kind(set, volume_drawn, total);
    const double d = grading.sample_size(rng);
    S shape = set.kind(kind).make(rng, d);
    const double volume = shape.volume();
    require_positive("sample_particles", "volume of a made particle", volume);
    volume_drawn[kind] += volume;
    total += volume;
    particles.push_back({std::move(shape), kind, d, volume});
  }
  return particles;
}

}  // namespace detail

/// `count` particles of `set`, sizes drawn BY NUMBER from `grading` (Grading::sample_size), so
/// that their volume follows the grading's volume curve; kinds chosen to follow the volume
/// proportions (most lagging first), independently of size. Throws if count == 0.
template <Shape S>
std::vector<SampledParticle<S>> sample_particles(const ShapeSet<S>& set, const Grading& grading,
                                                 std::size_t count, Rng& rng) {
  if (count == 0) detail::throw_invalid("sample_particles", "count", 0.0, ">= 1");
  return detail::sample_until(set, grading, rng,
                              [count](std::size_t n, double) { return n >= count; });
}

/// Particles as sample_particles until their volume reaches `solid_volume` (finite, > 0; the
/// last one crosses it). Throws once more than max_expected_sample_count have been drawn.
template <Shape S>
std::vector<SampledParticle<S>> sample_particles_to_volume(const ShapeSet<S>& set,
                                                           const Grading& grading,
                                                           double solid_volume, Rng& rng) {
  constexpr const char* where = "sample_particles_to_volume";
  detail::require_positive(where, "solid_volume", solid_volume);
  // Refuse absurd requests before drawing: the expected count from each kind's volume per d^3,
  // measured on one particle at size 1 drawn from a copy of the generator.
  Rng probe = rng;
  double count_per_volume = 0.0;
  for (const auto& kind : set.kinds()) {
    if (kind.proportion > 0.0) count_per_volume += kind.proportion / kind.make(probe, 1.0).volume();
  }
  const double expected = solid_volume * count_per_volume / grading.mean_cube_by_number();
  if (!(expected <= max_expected_sample_count)) {
    detail::throw_invalid(where, "solid_volume", solid_volume,
                          "small enough for at most " + detail::to_text(max_expected_sample_count) +
                              " particles (about " + detail::to_text(expected) + " requested)");
  }
  return detail::sample_until(set, grading, rng, [&](std::size_t n, double total) {
    if (n > static_cast<std::size_t>(max_expected_sample_count)) {
      detail::throw_invalid(where, "particle count", static_cast<double>(n),
                            "<= " + detail::to_text(max_expected_sample_count));
    }
    return total >= solid_volume;
  });
}

/// The particles' achieved grading against the target, at the given sieves (in the set's
/// SizeMeasure), from their sizes and exact volumes (compare_grading).
template <Shape S>
GradingComparison achieved_grading(const Grading& target, std::span<const SampledParticle<S>> particles,
                                   std::span<const double> sieve_sizes) {
  std::vector<double> sizes, volumes;
  sizes.reserve(particles.size());
  volumes.reserve(particles.size());
  for (const auto& p : particles) sizes.push_back(p.size), volumes.push_back(p.volume);
  return compare_grading(target, sizes, volumes, sieve_sizes);
}

namespace detail {

template <Shape S>
double volume_of(const std::vector<SampledParticle<S>>& particles) {
  double total = 0.0;
  for (const auto& p : particles) total += p.volume;
  return total;
}

/// Calls f(std::get<I>(t)) for the run-time index I of the tuple `t`.
template <class Tuple, class F>
void with_tuple_element(Tuple& t, std::size_t index, F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((I == index ? f(std::get<I>(t)) : void()), ...);
  }(std::make_index_sequence<std::tuple_size_v<std::remove_const_t<Tuple>>>{});
}

}  // namespace detail

/// Particles of several shape types to insert or deposit in one call (insert_random, deposit):
/// one vector per type, e.g. `ParticleMix mix(std::move(rock), std::move(gravel))`.
template <Shape... Ss>
struct ParticleMix {
  static_assert(sizeof...(Ss) >= 1, "ParticleMix needs at least one shape type");
  std::tuple<std::vector<SampledParticle<Ss>>...> parts;

  ParticleMix() = default;
  explicit ParticleMix(std::vector<SampledParticle<Ss>>... particles) : parts(std::move(particles)...) {}

  template <class S>
  std::vector<SampledParticle<S>>& of() { return std::get<std::vector<SampledParticle<S>>>(parts); }
  template <class S>
  const std::vector<SampledParticle<S>>& of() const { return std::get<std::vector<SampledParticle<S>>>(parts); }
  std::size_t size() const {
    return std::apply([](const auto&... v) { return (v.size() + ...); }, parts);
  }
  /// Sum of the particles' exact volumes.
  double volume() const {
    double total = 0.0;
    std::apply([&](const auto&... v) { ((total += detail::volume_of(v)), ...); }, parts);
    return total;
  }
  /// The largest bounding radius of any particle (0 for none).
  double largest_bounding_radius() const {
    double largest = 0.0;
    std::apply([&](const auto&... v) {
      ((void)[&](const auto& part) {
         for (const auto& p : part) largest = std::max(largest, p.shape.bounding_radius());
       }(v), ...);
    }, parts);
    return largest;
  }
};


/// Shape sets of several shape types with volume proportions (e.g. crushed rock as polyhedra and
/// river gravel as ellipsoids), all sized by one SizeMeasure, as one grading sizes a concrete mix.
template <Shape... Ss>
class MixedShapeSet {
 public:
  static constexpr std::size_t type_count = sizeof...(Ss);

  /// Throws std::invalid_argument unless the proportions are finite, >= 0 and sum to 1 within
  /// 1e-9 and every set has the first set's SizeMeasure.
  MixedShapeSet(std::tuple<ShapeSet<Ss>...> sets, std::array<double, type_count> proportions)
      : sets_(std::move(sets)), proportions_(proportions) {
    constexpr const char* where = "MixedShapeSet";
    double sum = 0.0;
    for (std::size_t t = 0; t < type_count; ++t) {
      sum += detail::require_non_negative(where, "proportion of set " + std::to_string(t), proportions_[t]);
    }
    if (!(std::abs(sum - 1.0) <= 1e-9)) detail::throw_invalid(where, "sum of proportions", sum, "1 within 1e-9");
    const SizeMeasure first = std::get<0>(sets_).measure();
    std::apply([&](const auto&... set) {
      ((set.measure() != first ? detail::throw_invalid(where, "every set must use the first set's SizeMeasure")
                               : void()), ...);
    }, sets_);
  }

  template <class S>
  const ShapeSet<S>& set() const { return std::get<ShapeSet<S>>(sets_); }
  const std::tuple<ShapeSet<Ss>...>& sets() const { return sets_; }
  double proportion(std::size_t type) const { return proportions_.at(type); }
  SizeMeasure measure() const { return std::get<0>(sets_).measure(); }

 private:
  std::tuple<ShapeSet<Ss>...> sets_;
  std::array<double, type_count> proportions_;
};

/// `count` particles of `set`, sizes drawn by number from `grading` as sample_particles; each
/// particle's type and kind is the one whose volume lags most behind its share (type proportion
/// x kind proportion), as within one ShapeSet. Throws if count == 0.
template <Shape... Ss>
ParticleMix<Ss...> sample_particles(const MixedShapeSet<Ss...>& set, const Grading& grading,
                                    std::size_t count, Rng& rng) {
  if (count == 0) detail::throw_invalid("sample_particles", "count", 0.0, ">= 1");
  struct Slot {
    std::size_t type, kind;
    double share, drawn = 0.0;
  };
  std::vector<Slot> slots;
  {
    std::size_t type = 0;
    std::apply([&](const auto&... sets) {
      ((void)[&](const auto& one) {
         for (std::size_t k = 0; k < one.size(); ++k) {
           slots.push_back({type, k, set.proportion(type) * one.kind(k).proportion});
         }
         ++type;
       }(sets), ...);
    }, set.sets());
  }
  ParticleMix<Ss...> out;
  double total = 0.0;
  for (std::size_t n = 0; n < count; ++n) {
    // Most lagging slot; ties to the larger share, then the lower slot.
    std::size_t chosen = slots.size();
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < slots.size(); ++i) {
      if (!(slots[i].share > 0.0)) continue;
      const double deficit = slots[i].share * total - slots[i].drawn;
      if (chosen == slots.size() || deficit > best || (deficit == best && slots[i].share > slots[chosen].share)) {
        best = deficit;
        chosen = i;
      }
    }
    Slot& slot = slots[chosen];
    const double d = grading.sample_size(rng);
    detail::with_tuple_element(out.parts, slot.type, [&](auto& particles) {
      using S = typename std::remove_cvref_t<decltype(particles)>::value_type::ShapeType;
      S shape = std::get<ShapeSet<S>>(set.sets()).kind(slot.kind).make(rng, d);
      const double volume = shape.volume();
      detail::require_positive("sample_particles", "volume of a made particle", volume);
      slot.drawn += volume;
      total += volume;
      particles.push_back({std::move(shape), slot.kind, d, volume});
    });
  }
  return out;
}

/// Realised volume fraction of each of the set's kinds among `particles`.
template <Shape S>
std::vector<double> kind_volume_fractions(std::span<const SampledParticle<S>> particles,
                                          std::size_t kinds) {
  std::vector<double> fractions(kinds, 0.0);
  double total = 0.0;
  for (const auto& p : particles) {
    if (p.kind >= kinds) {
      detail::throw_invalid("kind_volume_fractions", "particle kind", static_cast<double>(p.kind),
                            "< kinds = " + std::to_string(kinds));
    }
    fractions[p.kind] += p.volume;
    total += p.volume;
  }
  if (total > 0.0) {
    for (double& f : fractions) f /= total;
  }
  return fractions;
}

}  // namespace grainpack
