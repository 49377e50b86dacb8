// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Host shapes written outside include/, shared by the tests that check that a host code's own
// convex type works everywhere without a change to the library: a box (Polytope-free, support
// only) and a capsule, and a rotated view of any shape. One definition, so the tests agree on
// their formulas.

#include <cmath>
#include <numbers>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/ellipsoid.hpp"

namespace grainpack_test {

using grainpack::Mat3;
using grainpack::Vec3;

/// A box with full sides 2 * half, known only by its support mapping.
struct Box {
  Vec3 half;
  Vec3 support(const Vec3& d) const {
    return {d.x() >= 0 ? half.x() : -half.x(), d.y() >= 0 ? half.y() : -half.y(),
            d.z() >= 0 ? half.z() : -half.z()};
  }
  double volume() const { return 8.0 * half.prod(); }
  double surface_area() const {
    return 8.0 * (half.x() * half.y() + half.y() * half.z() + half.z() * half.x());
  }
  Mat3 unit_density_inertia() const {
    const Vec3 s = 4.0 * half.cwiseProduct(half);  // squared full sides
    const double m = volume();
    return Vec3(m / 12 * (s.y() + s.z()), m / 12 * (s.x() + s.z()), m / 12 * (s.x() + s.y()))
        .asDiagonal();
  }
  double bounding_radius() const { return half.norm(); }
};
static_assert(grainpack::Shape<Box>);

/// A capsule: the segment of half-length `half_length` along the body z axis, swept by a ball
/// of radius `radius`. V = pi r^2 L + 4/3 pi r^3 and S = 2 pi r L + 4 pi r^2 with L = 2 h.
struct Capsule {
  double half_length;
  double radius;

  Vec3 support(const Vec3& d) const {
    const double scale = d.cwiseAbs().maxCoeff();  // no overflow or underflow in the norm
    if (!(scale > 0.0)) return Vec3::Zero();
    const Vec3 u = d / scale;
    return u * (radius / u.norm()) + Vec3(0.0, 0.0, u.z() >= 0.0 ? half_length : -half_length);
  }
  double volume() const {
    constexpr double pi = std::numbers::pi;
    return pi * radius * radius * 2.0 * half_length + 4.0 / 3.0 * pi * radius * radius * radius;
  }
  double surface_area() const {
    constexpr double pi = std::numbers::pi;
    return 2.0 * pi * radius * 2.0 * half_length + 4.0 * pi * radius * radius;
  }
  Mat3 unit_density_inertia() const {
    // Cylinder plus two hemispheres whose centres are at +-h (parallel axes).
    constexpr double pi = std::numbers::pi;
    const double r = radius, h = half_length;
    const double cylinder = pi * r * r * 2.0 * h, ball = 4.0 / 3.0 * pi * r * r * r;
    const double axial = cylinder * r * r / 2.0 + ball * 0.4 * r * r;
    const double transverse = cylinder * (r * r / 4.0 + h * h / 3.0) +
                              ball * (0.4 * r * r + h * h + 0.75 * h * r);
    return Vec3(transverse, transverse, axial).asDiagonal();
  }
  double bounding_radius() const { return half_length + radius; }
};
static_assert(grainpack::Shape<Capsule>);

/// A host code's ellipsoid, known by its support mapping only (not the library's Ellipsoid).
struct HostEllipsoid {
  Vec3 axes;
  Vec3 support(const Vec3& d) const {
    const double scale = d.cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) return Vec3::Zero();
    const Vec3 s = axes.cwiseProduct(d / scale);
    return axes.cwiseProduct(s) / s.norm();
  }
  double volume() const { return 4.0 / 3.0 * std::numbers::pi * axes.prod(); }
  double surface_area() const { return grainpack::ellipsoid_surface_area(axes.x(), axes.y(), axes.z()); }
  Mat3 unit_density_inertia() const {
    const Vec3 s = axes.cwiseProduct(axes);
    return Mat3(Vec3(s.y() + s.z(), s.x() + s.z(), s.x() + s.y()).asDiagonal()) * (volume() / 5.0);
  }
  double bounding_radius() const { return axes.maxCoeff(); }
};
static_assert(grainpack::Shape<HostEllipsoid>);

/// Any support map turned by a rotation R (body -> rotated frame); a Shape if S is one.
template <grainpack::SupportMap S>
struct Rotated {
  S shape;
  Mat3 rotation;
  Vec3 support(const Vec3& d) const {
    return rotation * Vec3(shape.support(rotation.transpose() * d));
  }
  double volume() const requires grainpack::Shape<S> { return shape.volume(); }
  double surface_area() const requires grainpack::Shape<S> { return shape.surface_area(); }
  Mat3 unit_density_inertia() const requires grainpack::Shape<S> {
    return rotation * Mat3(shape.unit_density_inertia()) * rotation.transpose();
  }
  double bounding_radius() const requires grainpack::Shape<S> { return shape.bounding_radius(); }
};

/// A rotation with no symmetry of the test shapes (no axis aligned, angle not a fraction of pi).
inline Mat3 some_rotation() {
  return Eigen::AngleAxisd(2.1, Vec3(0.3, -1.0, 0.8).normalized()).toRotationMatrix();
}

}  // namespace grainpack_test
