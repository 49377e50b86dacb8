// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <numbers>
#include <type_traits>

#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"

namespace grainpack {

/// A sphere of given radius, centred on the origin.
class Sphere {
 public:
  /// Throws std::invalid_argument unless radius is finite and > 0.
  explicit Sphere(double radius) : radius_(detail::require_positive("Sphere", "radius", radius)) {}

  double radius() const { return radius_; }

  Vec3 support(const Vec3& d) const {
    // Rescale first: |d|^2 underflows for |d| < 1e-154 and overflows for |d| > 1e154.
    const double scale = d.cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) return Vec3::Zero();
    const Vec3 u = d / scale;
    return u * (radius_ / u.norm());
  }
  double volume() const { return 4.0 / 3.0 * std::numbers::pi * radius_ * radius_ * radius_; }
  double surface_area() const { return 4.0 * std::numbers::pi * radius_ * radius_; }
  Mat3 unit_density_inertia() const {
    return Mat3::Identity() * (0.4 * volume() * radius_ * radius_);
  }
  double bounding_radius() const { return radius_; }

 private:
  double radius_;
};

static_assert(Shape<Sphere>);

namespace detail {

/// True for grainpack's Sphere, which has exact fast paths in contact/ and dem/ (a host sphere
/// type goes through the general paths).
template <class S>
inline constexpr bool is_sphere_v = std::is_same_v<std::remove_cvref_t<S>, Sphere>;

}  // namespace detail

}  // namespace grainpack
