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

/// A superball |x|^4 + |y|^4 + |z|^4 <= r^4, known by its support mapping only: smooth and
/// strictly convex, but flat to third order at its six face centres (the support point moves like
/// the cube root of the direction there) and nearly edged between them.
/// Support (Lagrange, 1/p + 1/q = 1, q = 4/3): s_i = r sign(d_i) |d_i|^(1/3) / (sum |d_j|^(4/3))^(1/4).
/// Volume and inertia by Dirichlet's integral, int prod |x_i|^(a_i - 1) over the unit p-ball =
/// 8 prod Gamma(a_i / p) / (p^3 Gamma(1 + sum a_i / p)).
struct Superball {
  double radius;

  Vec3 support(const Vec3& d) const {
    const double scale = d.cwiseAbs().maxCoeff();  // no overflow or underflow in the powers
    if (!(scale > 0.0)) return Vec3::Zero();
    const Vec3 u = d / scale;
    const Vec3 c(std::cbrt(u.x()), std::cbrt(u.y()), std::cbrt(u.z()));
    const double sum = u.cwiseProduct(c).sum();  // sum |u_i|^(4/3) >= 1
    return c * (radius / std::sqrt(std::sqrt(sum)));
  }
  double volume() const {
    return 8.0 * std::pow(std::tgamma(1.25), 3) / std::tgamma(1.75) * radius * radius * radius;
  }
  /// By quadrature over directions (dA = rho^2 |w^3| / |w|_4^4 dw with rho = r / |w|_4), to about
  /// 1e-4: not used by the narrowphase.
  double surface_area() const {
    const int n = 20000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z), phi = 2.399963229728653 * i;
      const Vec3 w(r * std::cos(phi), r * std::sin(phi), z);
      const Vec3 w2 = w.cwiseProduct(w);
      const double p4 = w2.squaredNorm();
      const double rho = radius / std::sqrt(std::sqrt(p4));
      sum += rho * rho * w2.cwiseProduct(w).cwiseAbs().norm() / p4;
    }
    return 4.0 * std::numbers::pi * sum / n;
  }
  Mat3 unit_density_inertia() const {
    const double r5 = std::pow(radius, 5);
    const double x2 = 8.0 * std::tgamma(0.75) * std::pow(std::tgamma(0.25), 2) / (64.0 * std::tgamma(2.25)) * r5;
    return Mat3::Identity() * (2.0 * x2);
  }
  double bounding_radius() const { return radius * std::sqrt(std::sqrt(3.0)); }  // the corners
};
static_assert(grainpack::Shape<Superball>);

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
