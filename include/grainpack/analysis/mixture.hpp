// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "grainpack/analysis/regression.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/analysis/sieve_size.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/polyhedra.hpp"

namespace grainpack {

/// A set of particle shapes with their volume proportions, e.g. the nine polyhedra of Table 2
/// of He et al. (2015). Each shape's sieve size (sieve_size.hpp) is computed once here, so that
/// particles can be sized by sieve size, as a grading curve sizes aggregate.
template <Shape S>
class ShapeMix {
 public:
  /// Throws std::invalid_argument unless shapes is non-empty, proportions has the same size,
  /// every proportion is finite and >= 0, and they sum to 1 within 1e-9.
  ShapeMix(std::vector<S> shapes, std::vector<double> proportions,
           const SieveSizeOptions& sieve_options = {})
      : shapes_(std::move(shapes)), proportions_(std::move(proportions)) {
    constexpr const char* where = "ShapeMix";
    if (shapes_.empty()) detail::throw_invalid(where, "shapes is empty; allowed: >= 1 shape");
    if (proportions_.size() != shapes_.size()) {
      detail::throw_invalid(where, "proportions.size() = " + std::to_string(proportions_.size()) +
                                       " differs from shapes.size() = " +
                                       std::to_string(shapes_.size()) + "; allowed: equal sizes");
    }
    double sum = 0.0;
    for (std::size_t i = 0; i < proportions_.size(); ++i) {
      sum += detail::require_non_negative(where, "proportions[" + std::to_string(i) + "]",
                                          proportions_[i]);
    }
    if (!(std::abs(sum - 1.0) <= 1e-9)) {
      detail::throw_invalid(where, "sum of proportions", sum, "1 within 1e-9");
    }
    sieve_sizes_.reserve(shapes_.size());
    for (const S& shape : shapes_) {
      const double sieve = sieve_size(shape, sieve_options);
      if (!(sieve > 0.0)) {
        detail::throw_invalid(where, "sieve size of a shape", sieve, "> 0");
      }
      sieve_sizes_.push_back(sieve);
    }
  }

  std::size_t size() const { return shapes_.size(); }
  const std::vector<S>& shapes() const { return shapes_; }
  const S& shape(std::size_t i) const { return shapes_.at(i); }
  /// Volume fractions, summing to 1.
  const std::vector<double>& proportions() const { return proportions_; }
  double proportion(std::size_t i) const { return proportions_.at(i); }
  /// Sieve size of each shape as given (not scaled).
  const std::vector<double>& sieve_sizes() const { return sieve_sizes_; }
  /// Volume of shape i scaled to sieve size 1: V_i / d_i^3, dimensionless.
  double volume_at_unit_sieve_size(std::size_t i) const {
    const double d = sieve_sizes_.at(i);
    return shapes_[i].volume() / (d * d * d);
  }

 private:
  std::vector<S> shapes_;
  std::vector<double> proportions_;
  std::vector<double> sieve_sizes_;
};

/// One sampled particle of a mix: shape `shape_index` of the mix scaled by `scale` about its
/// centroid, so that its sieve size is `sieve_size`.
struct MixParticle {
  std::size_t shape_index;
  double sieve_size;    ///< drawn from the sieve-size distribution, length units
  double scale;         ///< factor applied to mix.shape(shape_index)
  double volume;        ///< of the scaled particle
  double surface_area;  ///< of the scaled particle
};

/// How a sampled particle's shape is chosen.
enum class ShapeSelection {
  /// Deterministic: the shape whose volume lags most behind its proportion of the volume drawn
  /// so far (ties to the larger proportion, then the lower index). The realised volume
  /// fractions match the proportions to within one particle's volume.
  volume_deficit,
  /// Random and independent: shape i with probability proportional to p_i / v_i (v_i its
  /// volume at unit sieve size), so the expected volume fractions are the proportions.
  random,
};

/// Draws `count` particles of `mix` under our reading of He et al. (2015), who do not
/// spell it out: the proportions are volume fractions, every shape is sized by its sieve
/// size, all shapes share one sieve-size distribution. Each particle's shape is chosen first
/// (see ShapeSelection), then its sieve size is drawn by `draw_sieve_size(rng)`, so shape and
/// size are independent. Throws std::invalid_argument if count == 0 or a drawn sieve size is
/// not finite and > 0.
template <Shape S, class SieveSizeSampler>
  requires std::invocable<SieveSizeSampler&, Rng&> &&
           std::convertible_to<std::invoke_result_t<SieveSizeSampler&, Rng&>, double>
std::vector<MixParticle> sample_mix(const ShapeMix<S>& mix, std::size_t count,
                                    SieveSizeSampler&& draw_sieve_size, Rng& rng,
                                    ShapeSelection selection = ShapeSelection::volume_deficit) {
  constexpr const char* where = "sample_mix";
  if (count == 0) detail::throw_invalid(where, "count", 0.0, ">= 1");
  const std::size_t kinds = mix.size();
  std::vector<double> count_weights(kinds);  // p_i / v_i, for ShapeSelection::random
  double weight_sum = 0.0;
  for (std::size_t i = 0; i < kinds; ++i) {
    count_weights[i] = mix.proportion(i) / mix.volume_at_unit_sieve_size(i);
    weight_sum += count_weights[i];
  }
  std::vector<double> volume_drawn(kinds, 0.0);
  double total_volume = 0.0;
  std::vector<MixParticle> particles;
  particles.reserve(count);
  for (std::size_t n = 0; n < count; ++n) {
    std::size_t chosen = 0;
    if (selection == ShapeSelection::volume_deficit) {
      double best_deficit = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < kinds; ++i) {
        if (mix.proportion(i) <= 0.0) continue;
        const double deficit = mix.proportion(i) * total_volume - volume_drawn[i];
        if (deficit > best_deficit ||
            (deficit == best_deficit && mix.proportion(i) > mix.proportion(chosen))) {
          best_deficit = deficit;
          chosen = i;
        }
      }
    } else {
      double target = uniform01(rng) * weight_sum;
      chosen = kinds;
      for (std::size_t i = 0; i < kinds; ++i) {
        if (count_weights[i] <= 0.0) continue;
        chosen = i;  // last positive weight also catches rounding at the top end
        if (target < count_weights[i]) break;
        target -= count_weights[i];
      }
    }
    const double sieve = static_cast<double>(draw_sieve_size(rng));
    detail::require_positive(where, "drawn sieve size", sieve);
    const double scale = sieve / mix.sieve_sizes()[chosen];
    const S& shape = mix.shape(chosen);
    const MixParticle particle{chosen, sieve, scale, shape.volume() * scale * scale * scale,
                               shape.surface_area() * scale * scale};
    volume_drawn[chosen] += particle.volume;
    total_volume += particle.volume;
    particles.push_back(particle);
  }
  return particles;
}

/// sample_mix with sieve sizes uniform in [d_min, d_max]. Throws std::invalid_argument unless
/// 0 < d_min <= d_max, both finite.
template <Shape S>
std::vector<MixParticle> sample_mix(const ShapeMix<S>& mix, std::size_t count, double d_min,
                                    double d_max, Rng& rng,
                                    ShapeSelection selection = ShapeSelection::volume_deficit) {
  detail::require_positive("sample_mix", "d_min", d_min);
  detail::require_positive("sample_mix", "d_max", d_max);
  if (d_max < d_min) {
    detail::throw_invalid("sample_mix", "d_max", d_max, ">= d_min = " + detail::to_text(d_min));
  }
  return sample_mix(
      mix, count, [d_min, d_max](Rng& g) { return uniform(g, d_min, d_max); }, rng, selection);
}

/// The particle as a shape value, for shape types with `scaled(factor)` (ConvexPolyhedron).
template <Shape S>
  requires requires(const S& s, double factor) {
    { s.scaled(factor) } -> std::convertible_to<S>;
  }
S particle_shape(const ShapeMix<S>& mix, const MixParticle& particle) {
  return mix.shape(particle.shape_index).scaled(particle.scale);
}

/// Realised volume fraction of each of the `kinds` shapes among `particles`.
inline std::vector<double> volume_fractions(std::span<const MixParticle> particles,
                                            std::size_t kinds) {
  std::vector<double> fractions(kinds, 0.0);
  double total = 0.0;
  for (const MixParticle& p : particles) {
    if (p.shape_index >= kinds) {
      detail::throw_invalid("volume_fractions", "particle shape_index",
                            static_cast<double>(p.shape_index),
                            "< kinds = " + std::to_string(kinds));
    }
    fractions[p.shape_index] += p.volume;
    total += p.volume;
  }
  if (total > 0.0) {
    for (double& f : fractions) f /= total;
  }
  return fractions;
}

/// Composite a': the fit of S = a' V^(2/3) over the sampled particles (regression.hpp).
inline APrimeFit composite_fit(std::span<const MixParticle> particles) {
  std::vector<double> surface_areas, volumes;
  surface_areas.reserve(particles.size());
  volumes.reserve(particles.size());
  for (const MixParticle& p : particles) {
    surface_areas.push_back(p.surface_area);
    volumes.push_back(p.volume);
  }
  return fit_a_prime(surface_areas, volumes);
}

/// Large-sample limit of the composite a' of a mix sized by sieve size, whatever the
/// sieve-size distribution: sum_i p_i v_i^(1/3) a'_i / sum_i p_i v_i^(1/3). Why: the fit
/// weights particles by V^(4/3) = v_i^(4/3) d^4, and shape i has a count share proportional
/// to p_i / v_i, with d independent of the shape.
template <Shape S>
double composite_a_prime_limit(const ShapeMix<S>& mix) {
  double numerator = 0.0, denominator = 0.0;
  for (std::size_t i = 0; i < mix.size(); ++i) {
    const double weight = mix.proportion(i) * std::cbrt(mix.volume_at_unit_sieve_size(i));
    numerator += weight * a_prime(mix.shape(i));
    denominator += weight;
  }
  return numerator / denominator;
}

/// Which proportion column of Table 2 of He et al. (2015) to use.
enum class Table2Column {
  guo,      ///< "Proportion by Guo [11]" (railway ballast)
  revised,  ///< "Revised proportion", which the paper finds closer to crushed rock GR and LS
};

/// The nine polyhedra of Table 2 (polyhedra.hpp), shape i being table2[i].kind made at unit
/// defining length, with the chosen column's volume proportions. Sample it with sample_mix:
/// particles are scaled to the drawn sieve size, so the unit size does not matter.
template <class = void>  // a template: compiled only where called
ShapeMix<ConvexPolyhedron> nine_polyhedra_mix(Table2Column column,
                                              const SieveSizeOptions& sieve_options = {}) {
  std::vector<ConvexPolyhedron> shapes;
  std::vector<double> proportions;
  shapes.reserve(table2.size());
  proportions.reserve(table2.size());
  for (const Table2Row& row : table2) {
    shapes.push_back(make_polyhedron(row.kind, 1.0));
    proportions.push_back(column == Table2Column::guo ? row.guo_proportion
                                                      : row.revised_proportion);
  }
  return ShapeMix<ConvexPolyhedron>(std::move(shapes), std::move(proportions), sieve_options);
}

}  // namespace grainpack
