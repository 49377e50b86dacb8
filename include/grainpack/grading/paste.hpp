// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Cement paste by its mix proportions: the water/cement mass ratio w/c a concrete technologist
// specifies, and the cement volume fraction a packing targets. Fresh paste without air:
// cement takes 1/rho_c and water (w/c)/rho_w of the volume per unit mass of cement, so
//   phi_c = 1 / (1 + (w/c) rho_c / rho_w).

#include "grainpack/detail/validate.hpp"

namespace grainpack {

/// The largest w/c accepted (real pastes have 0.2 to 0.8; beyond this it is a suspension).
inline constexpr double max_water_cement_ratio = 100.0;

/// A fresh cement paste: water/cement ratio by mass and the two densities (kg/m^3).
struct PasteMix {
  double water_cement_ratio = 0.35;  ///< w/c by mass, (0, max_water_cement_ratio]
  double cement_density = 3150.0;    ///< Portland cement, 3.15 g/cm^3
  double water_density = 1000.0;
};

namespace detail {

inline void validate(const PasteMix& mix, const char* where) {
  if (!(mix.water_cement_ratio > 0.0 && mix.water_cement_ratio <= max_water_cement_ratio)) {
    throw_invalid(where, "water_cement_ratio", mix.water_cement_ratio,
                  "(0, " + to_text(max_water_cement_ratio) + "]");
  }
  require_positive(where, "cement_density", mix.cement_density);
  require_positive(where, "water_density", mix.water_density);
}

}  // namespace detail

/// Volume fraction of the cement in the fresh paste `mix` (the rest is water): w/c 0.35 with
/// the default densities gives 0.4756. Throws std::invalid_argument naming a field out of range.
inline double cement_volume_fraction(const PasteMix& mix) {
  detail::validate(mix, "cement_volume_fraction");
  return 1.0 / (1.0 + mix.water_cement_ratio * (mix.cement_density / mix.water_density));
}

/// The w/c of a paste whose cement takes `cement_fraction` of the volume, at the densities of
/// `densities` (its water_cement_ratio is ignored): the inverse of cement_volume_fraction.
/// Throws std::invalid_argument unless cement_fraction lies in (0, 1) and the densities are
/// positive, or if the answer exceeds max_water_cement_ratio.
inline double water_cement_ratio(double cement_fraction, const PasteMix& densities = {}) {
  constexpr const char* where = "water_cement_ratio";
  if (!(cement_fraction > 0.0 && cement_fraction < 1.0)) {
    detail::throw_invalid(where, "cement_fraction", cement_fraction, "(0, 1)");
  }
  detail::require_positive(where, "cement_density", densities.cement_density);
  detail::require_positive(where, "water_density", densities.water_density);
  const double ratio = (1.0 / cement_fraction - 1.0) * (densities.water_density / densities.cement_density);
  if (!(ratio > 0.0 && ratio <= max_water_cement_ratio)) {
    detail::throw_invalid(where, "cement_fraction", cement_fraction,
                          "a paste of w/c in (0, " + detail::to_text(max_water_cement_ratio) + "]");
  }
  return ratio;
}

}  // namespace grainpack
