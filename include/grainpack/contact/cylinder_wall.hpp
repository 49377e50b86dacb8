// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Contact of a particle with the inside of a circular cylinder (a mould's side wall). The depth
// is max over the particle of (distance from the axis) - radius, a convex function's maximum:
// - Sphere: closed form, at the centre's radial direction;
// - Polytope: at a vertex (exact);
// - Ellipsoid: the particle's projection on the plane normal to the axis is an ellipse, and the
//   deepest point lies over the point of that ellipse farthest from the axis, a 1D root (the
//   farthest-point twin of Eberly's point-ellipse equation, "Distance from a point to an
//   ellipse, an ellipsoid, or a hyperellipsoid", 2013); the 3D point is the support point in
//   that radial direction;
// - any other SupportMap: the same maximum over radial directions of the projection's support
//   function, by sampling the angle and refining (to about 1e-12 of the size for smooth shapes).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "grainpack/contact/contact.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/pose.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace grainpack {

/// The inside of a circular cylinder as a wall: free where the distance from the axis is below
/// `radius`, solid beyond. `axis` is unit; `point` any point on the axis (world frame, m).
/// Build one with CylinderSurface::through to get the values checked and the axis normalised.
struct CylinderSurface {
  Vec3 point = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  double radius = 1.0;

  /// Throws std::invalid_argument for a non-finite point, a zero or non-finite axis, or a
  /// radius that is not finite and > 0.
  static CylinderSurface through(const Vec3& point, const Vec3& axis, double radius) {
    constexpr const char* where = "CylinderSurface::through";
    const double scale = axis.cwiseAbs().maxCoeff();
    if (!axis.allFinite() || !(scale > 0.0)) detail::throw_invalid(where, "axis must be finite and non-zero");
    if (!point.allFinite()) detail::throw_invalid(where, "point must be finite");
    detail::require_positive(where, "radius", radius);
    return {point, (axis / scale).normalized(), radius};
  }

  /// The part of x - point normal to the axis.
  Vec3 radial(const Vec3& x) const {
    const Vec3 r = x - point;
    return r - axis.dot(r) * axis;
  }
  /// Distance of x from the surface, positive inside (the free side).
  double signed_distance(const Vec3& x) const { return radius - radial(x).norm(); }
};

namespace detail {

/// A unit vector normal to the unit vector `n`, a function of n only (Duff et al. 2017).
inline Vec3 any_normal_to(const Vec3& n) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  return Vec3(1.0 + sign * n.x() * n.x() * a, sign * n.x() * n.y() * a, -sign * n.x());
}

/// Unit radial direction of `radial` (a vector normal to the axis), or a fixed normal to the
/// axis where it vanishes (a particle centred on the axis: every direction is as deep).
inline Vec3 radial_direction(const Vec3& radial, const Vec3& axis) {
  const double length = radial.norm();
  if (length > 0.0 && std::isfinite(length)) return radial / length;
  return any_normal_to(axis);
}

/// The point of the ellipse y1^2 / a1^2 + y2^2 / a2^2 = 1 (a1 >= a2 >= 0, centred, principal
/// axes) farthest from z, as the direction y - z (unnormalised). Stationarity gives
/// y_i = -a_i^2 z_i / (s + a1^2 - a_i^2) for z_i >= 0 with s > 0 the root of
/// F(s) = (a1 z1 / s)^2 + (a2 z2 / (s + a1^2 - a2^2))^2 = 1, decreasing in s and bracketed by
/// [a1 z1, a1 z1 + a2 z2]; Newton on 1 - F^(-1/2) from the left converges monotonically (as
/// last_root of ellipsoid_polytope.hpp). Mirror symmetry handles the signs of z.
inline Eigen::Vector2d farthest_on_ellipse_direction(double a1, double a2, const Eigen::Vector2d& z) {
  const double w1 = std::abs(z.x()), w2 = std::abs(z.y());
  const double gap = (a1 - a2) * (a1 + a2);
  double y1 = -a1, y2 = 0.0;  // z at the centre: a major vertex
  const double t1 = a1 * w1, t2 = a2 * w2;
  if (w1 == 0.0 && !(t2 > gap)) {
    // z on the minor axis inside the evolute: two mirror-image farthest points off the axis.
    y2 = gap > 0.0 ? -a2 * a2 * w2 / gap : 0.0;
    const double ratio = a2 > 0.0 ? y2 / a2 : 0.0;
    y1 = -a1 * std::sqrt(std::max(0.0, (1.0 - ratio) * (1.0 + ratio)));
  } else if (t1 + t2 > 0.0) {
    const auto sum = [&](double s, double& slope) {
      double value = 0.0;
      slope = 0.0;
      if (w1 > 0.0) {
        const double r = t1 / s;
        value += r * r;
        slope -= 2.0 * r * r / s;
      }
      const double d = s + gap;
      if (w2 > 0.0 && d > 0.0) {
        const double r = t2 / d;
        value += r * r;
        slope -= 2.0 * r * r / d;
      }
      return value;
    };
    const double hi = t1 + t2;
    double s = w1 > 0.0 ? t1 : std::max(0.0, t2 - gap);  // F(s) >= 1 there
    if (w1 > 0.0) {
      for (int iteration = 0; iteration < 100; ++iteration) {
        double slope = 0.0;
        const double f = sum(s, slope);
        if (!(f > 1.0) || !(slope < 0.0)) break;
        const double root = std::sqrt(f);
        const double step = 2.0 * (root - 1.0) * f / (-slope);
        const double next = std::min(hi, s + step);
        if (!(next > s)) break;
        s = next;
        if (step <= 1e-16 * s) break;
      }
      y1 = -a1 * a1 * w1 / s;
    } else {
      y1 = 0.0;  // z on the minor axis outside the evolute: the far minor vertex
    }
    y2 = (s + gap) > 0.0 ? -a2 * a2 * w2 / (s + gap) : 0.0;
  }
  const double sign1 = z.x() < 0.0 ? -1.0 : 1.0, sign2 = z.y() < 0.0 ? -1.0 : 1.0;
  return Eigen::Vector2d(sign1 * (y1 - w1), sign2 * (y2 - w2));
}

/// Radial direction (unit, normal to the axis) of the deepest point of an ellipsoid with
/// semi-axes `semi_axes` and rotation `rotation` centred at `centre`, in `cylinder`.
inline Vec3 ellipsoid_deepest_direction(const Vec3& semi_axes, const Mat3& rotation, const Vec3& centre,
                                        const CylinderSurface& cylinder) {
  const Vec3 u = any_normal_to(cylinder.axis), v = cylinder.axis.cross(u);
  // The projection on span(u, v): centre + B w, |w| <= 1, B = P R diag(a); S = B B^T.
  Eigen::Matrix<double, 2, 3> b;
  b.row(0) = (rotation.transpose() * u).cwiseProduct(semi_axes).transpose();
  b.row(1) = (rotation.transpose() * v).cwiseProduct(semi_axes).transpose();
  const double p = b.row(0).squaredNorm(), q = b.row(0).dot(b.row(1)), r = b.row(1).squaredNorm();
  const double angle = 0.5 * std::atan2(2.0 * q, p - r);  // of the major axis
  const Eigen::Vector2d e1(std::cos(angle), std::sin(angle)), e2(-e1.y(), e1.x());
  // Squared semi-axes as |B^T e|^2: no cancellation for a flat projection.
  double a1 = (b.transpose() * e1).norm(), a2 = (b.transpose() * e2).norm();
  Eigen::Vector2d major = e1, minor = e2;
  if (a2 > a1) {
    std::swap(a1, a2);
    std::swap(major, minor);
  }
  const Vec3 to_axis = -cylinder.radial(centre);  // the axis, seen from the ellipse's centre
  const Eigen::Vector2d in_plane(to_axis.dot(u), to_axis.dot(v));
  const Eigen::Vector2d z(in_plane.dot(major), in_plane.dot(minor));
  const Eigen::Vector2d d = farthest_on_ellipse_direction(a1, a2, z);
  const Eigen::Vector2d plane_direction = d.x() * major + d.y() * minor;
  return radial_direction(plane_direction.x() * u + plane_direction.y() * v, cylinder.axis);
}

/// max over the radial directions n(theta) of the support of the posed shape along n: the
/// deepest point of a shape known by its support only. 64 samples, then golden-section search
/// around the best (the function is smooth for a smooth shape; a polytope takes its vertices).
template <SupportMap S>
Vec3 generic_deepest_point(const S& shape, const Mat3& rotation, const Vec3& centre,
                           const CylinderSurface& cylinder) {
  const Vec3 u = any_normal_to(cylinder.axis), v = cylinder.axis.cross(u);
  const auto point_at = [&](double theta) {
    const Vec3 n = std::cos(theta) * u + std::sin(theta) * v;
    return Vec3(centre + rotation * Vec3(shape.support(Vec3(rotation.transpose() * n))));
  };
  const auto reach = [&](double theta) { return cylinder.radial(point_at(theta)).norm(); };
  constexpr int samples = 64;
  const double step = 2.0 * std::numbers::pi / samples;
  int best = 0;
  double best_value = -1.0;
  for (int k = 0; k < samples; ++k) {
    const double value = reach(k * step);
    if (value > best_value) {
      best_value = value;
      best = k;
    }
  }
  double lo = (best - 1) * step, hi = (best + 1) * step;
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo);
  double f1 = reach(x1), f2 = reach(x2);
  for (int iteration = 0; iteration < 80 && hi - lo > 1e-13; ++iteration) {
    if (f1 < f2) {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + ratio * (hi - lo), f2 = reach(x2);
    } else {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - ratio * (hi - lo), f1 = reach(x1);
    }
  }
  Vec3 deepest = point_at(0.5 * (lo + hi));
  // Never worse than the best sample: the refinement only sharpens a maximum.
  const Vec3 sampled = point_at(best * step);
  if (cylinder.radial(sampled).norm() > cylinder.radial(deepest).norm()) deepest = sampled;
  return deepest;
}

}  // namespace detail

/// Contact of a posed shape (A) with the inside of a cylinder (B), exact as the file comment
/// says. World frame. `depth` = max over the shape of the distance from the axis - radius;
/// `normal` is the radial direction from the axis through the deepest point (from the shape
/// into the wall; the wall's own inward normal is -normal); `point` lies midway between the
/// deepest point and the wall surface. For a Polytope the point is the centre of the vertices
/// beyond the surface weighted as in collide_plane (contact_patch_weight), so that an edge
/// along the wall gets its middle and the torque stays continuous as the body rocks.
template <SupportMap S>
Contact collide_cylinder(const S& shape, const Pose& pose, const CylinderSurface& cylinder) {
  Contact contact;
  const Vec3 centre_radial = cylinder.radial(pose.position);
  if constexpr (requires { shape.bounding_radius(); }) {
    if (!(centre_radial.norm() + shape.bounding_radius() > cylinder.radius)) return contact;
  }
  Vec3 deepest = pose.position, normal = Vec3::UnitX();
  double depth = 0.0;
  if constexpr (detail::is_sphere_v<S>) {
    normal = detail::radial_direction(centre_radial, cylinder.axis);
    depth = centre_radial.norm() + shape.radius() - cylinder.radius;
    deepest = pose.position + shape.radius() * normal;
  } else if constexpr (Polytope<S>) {
    const Mat3 rotation = pose.orientation.toRotationMatrix();
    double reach = -1.0;
    for (const auto& vertex : shape.vertices()) {
      const Vec3 x = pose.position + rotation * Vec3(vertex);
      const double r = cylinder.radial(x).norm();
      if (r > reach) {
        reach = r;
        deepest = x;
      }
    }
    depth = reach - cylinder.radius;
    if (!(depth > 0.0)) return contact;
    normal = detail::radial_direction(cylinder.radial(deepest), cylinder.axis);
    Vec3 weighted = Vec3::Zero();
    double weight = 0.0;
    for (const auto& vertex : shape.vertices()) {
      const Vec3 x = pose.position + rotation * Vec3(vertex);
      const Vec3 radial = cylinder.radial(x);
      const double beyond = radial.norm() - cylinder.radius;
      if (beyond > 0.0) {
        const double w = detail::contact_patch_weight(beyond, depth);
        weighted += w * (x - 0.5 * beyond * detail::radial_direction(radial, cylinder.axis));
        weight += w;
      }
    }
    contact.status = ContactStatus::overlap;
    contact.depth = depth;
    contact.normal = normal;
    contact.point = (weight > 0.0 && weighted.allFinite()) ? Vec3(weighted / weight) : Vec3(deepest - 0.5 * depth * normal);
    return contact;
  } else {
    const Mat3 rotation = pose.orientation.toRotationMatrix();
    if constexpr (requires { shape.semi_axes(); }) {
      const Vec3 n = detail::ellipsoid_deepest_direction(Vec3(shape.semi_axes()), rotation, pose.position, cylinder);
      deepest = pose.position + rotation * Vec3(shape.support(Vec3(rotation.transpose() * n)));
    } else {
      deepest = detail::generic_deepest_point(shape, rotation, pose.position, cylinder);
    }
    const Vec3 radial = cylinder.radial(deepest);
    depth = radial.norm() - cylinder.radius;
    normal = detail::radial_direction(radial, cylinder.axis);
  }
  if (!(depth > 0.0)) return contact;
  contact.status = ContactStatus::overlap;
  contact.depth = depth;
  contact.normal = normal;
  contact.point = deepest - 0.5 * depth * normal;
  return contact;
}

}  // namespace grainpack
