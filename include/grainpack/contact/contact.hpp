// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/pose.hpp"

namespace grainpack {

/// Outcome of a narrowphase query between bodies A and B.
enum class ContactStatus {
  separated,  ///< no overlap (depth, normal and point are not meaningful)
  overlap,    ///< overlapping: depth, normal and point are set
  failed,     ///< the method did not converge; the caller decides (never a silent NaN)
};

/// A contact between A and B, in the world frame.
struct Contact {
  ContactStatus status = ContactStatus::separated;
  double depth = 0.0;           ///< minimum translation distance separating A and B, >= 0
  Vec3 normal = Vec3::UnitX();  ///< unit, from A towards B: moving B by depth*normal separates
  Vec3 point = Vec3::Zero();    ///< contact point, midway through the overlap
};

namespace detail {

/// Weight of a point `below` (> 0) under a surface in a contact patch's force point. Any
/// weight that vanishes at zero depth moves the point continuously as points enter the patch.
/// Linear weights let a frictional face contact rock in a self-sustained cycle (a cube on a 20
/// degree incline with mu = 0.5 crept at 6 mm/s); squared weights settle it (tests/dem
/// test_world, incline). Higher powers approach the deepest vertex, the force point that
/// matches a potential of the depth, but move faster across near-ties.
/// `deepest` (>= below) is the largest depth in the patch: weights relative to it stay in
/// (0, 1], so that neither huge nor tiny coordinates overflow or underflow the sums.
inline double contact_patch_weight(double below, double deepest) {
  const double relative = below / deepest;
  return relative * relative;
}

/// (a + b) / 2, or a + (b - a) / 2 where a + b overflows (coordinates beyond half the largest
/// double); the first form wherever it is finite, so that results keep their bits.
inline Vec3 midpoint(const Vec3& a, const Vec3& b) {
  const Vec3 mean = 0.5 * (a + b);
  return mean.allFinite() ? mean : Vec3(a + 0.5 * (b - a));
}

}  // namespace detail

}  // namespace grainpack
