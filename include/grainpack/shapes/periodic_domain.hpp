// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <array>
#include <cmath>

#include "grainpack/shapes/concepts.hpp"

namespace grainpack {

/// The space particles live in. Along a periodic axis the box [lower, upper) tiles space and
/// distances are minimum images; along the other axes lower/upper are ignored. The one place
/// that says how a periodic coordinate wraps, for the broadphase, the World, insertion and the
/// structure analysis alike.
struct PeriodicDomain {
  Vec3 lower = Vec3::Zero();
  Vec3 upper = Vec3::Ones();
  std::array<bool, 3> periodic{false, false, false};

  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }

  /// `to` moved by whole periods to the image nearest `from` (unchanged on non-periodic axes).
  Vec3 nearest_image(const Vec3& from, const Vec3& to) const {
    Vec3 out = to;
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a]) continue;
      const double period = upper[a] - lower[a];
      out[a] -= period * std::round((to[a] - from[a]) / period);
    }
    return out;
  }

  /// `x` moved by whole periods into the box along each periodic axis (unchanged on the
  /// others). The result lies in [lower, upper]: a coordinate just below lower can round up to
  /// upper, which is the same point of the periodic space.
  Vec3 wrap(const Vec3& x) const {
    Vec3 out = x;
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a]) continue;
      const double lo = lower[a];
      const double period = upper[a] - lo;
      out[a] -= period * std::floor((out[a] - lo) / period);
    }
    return out;
  }
};

}  // namespace grainpack
