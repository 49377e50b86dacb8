// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Closed-form contacts: sphere-sphere, and any shape against a plane by its support function.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <type_traits>

#include "grainpack/contact/contact.hpp"
#include "grainpack/contact/plane.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace grainpack {

namespace detail {

/// Sphere-sphere, exact. Coincident centres get the normal +x (any direction is a minimum).
inline Contact sphere_sphere(double radius_a, const Vec3& pa, double radius_b, const Vec3& pb) {
  Contact contact;
  const Vec3 delta = pb - pa;
  const double reach = radius_a + radius_b;
  const double distance2 = delta.squaredNorm();
  // The common case (every pair of a DEM step): the rejection on the squared distance, then one
  // square root and one division, exact to rounding while |delta|^2 is far from under- and
  // overflow.
  if (distance2 > 1e-200 && distance2 < 1e200) {
    if (!(distance2 < reach * reach)) return contact;
    const double distance = std::sqrt(distance2);
    contact.status = ContactStatus::overlap;
    contact.depth = reach - distance;
    contact.normal = delta * (1.0 / distance);
    contact.point = 0.5 * (pa + pb + (radius_a - radius_b) * contact.normal);
    if (!contact.point.allFinite()) {  // pa + pb overflowed: coordinates beyond 1e308 / 2
      contact.point = midpoint(pa + radius_a * contact.normal, pb - radius_b * contact.normal);
    }
    return contact;
  }
  // Rescaled first: |delta|^2 is subnormal for offsets below 1e-154, and its square root then
  // too inexact to normalise the normal (seen: |n| = 1 + 1.5e-7 at an offset of 2e-159).
  const double scale = delta.cwiseAbs().maxCoeff();
  const Vec3 scaled = scale > 0.0 ? Vec3(delta / scale) : Vec3(Vec3::Zero());
  const double scaled_norm = scaled.norm();
  const double distance = scale * scaled_norm;
  if (!(distance < reach)) return contact;
  contact.status = ContactStatus::overlap;
  contact.depth = reach - distance;
  contact.normal = distance > 0.0 ? Vec3(scaled / scaled_norm) : Vec3(Vec3::UnitX());
  // Midway between A's deepest point pa + ra n and B's deepest point pb - rb n.
  contact.point = 0.5 * (pa + pb + (radius_a - radius_b) * contact.normal);
  if (!contact.point.allFinite()) {  // pa + pb overflowed: coordinates beyond 1e308 / 2
    contact.point = midpoint(pa + radius_a * contact.normal, pb - radius_b * contact.normal);
  }
  return contact;
}

}  // namespace detail

/// Contact of a posed shape (A) with a wall (B), exact by the support function: the depth is
/// how far the shape's lowest point along the wall normal lies below the wall surface.
///
/// World frame. `normal` = -plane.normal (from the shape into the wall: moving the wall by
/// depth * normal separates them). `point` lies midway between the shape's deepest point and
/// the wall surface; for a Polytope it is the centre of the vertices below the wall, weighted
/// by detail::contact_patch_weight of their depth and lifted to mid-depth, so a face resting on the wall gets its centre,
/// and the point moves continuously as the body rocks (the deepest vertex alone would jump
/// across the face, and the torque with it).
/// Precondition: plane.normal has unit length (Plane::through guarantees it).
template <SupportMap S>
Contact collide_plane(const S& shape, const Pose& pose, const Plane& plane) {
  Contact contact;
  const Vec3& n = plane.normal;
  if constexpr (requires { shape.bounding_radius(); }) {
    if (n.dot(pose.position) - plane.offset >= shape.bounding_radius()) return contact;
  }
  Vec3 deepest;
  if constexpr (detail::is_sphere_v<S>) {
    deepest = pose.position - shape.radius() * n;
  } else {
    const Mat3 rotation = pose.orientation.toRotationMatrix();
    deepest = pose.position + rotation * Vec3(shape.support(Vec3(rotation.transpose() * Vec3(-n))));
  }
  const double depth = plane.offset - n.dot(deepest);
  if (!(depth > 0.0)) return contact;
  contact.status = ContactStatus::overlap;
  contact.depth = depth;
  contact.normal = -n;
  contact.point = deepest + 0.5 * depth * n;
  if constexpr (Polytope<S>) {
    const Mat3 rotation = pose.orientation.toRotationMatrix();
    const Vec3 up = rotation.transpose() * n;                    // body frame
    const double surface = plane.offset - n.dot(pose.position);  // the wall is up . x = surface
    double deepest_below = 0.0;
    for (const auto& vertex : shape.vertices()) deepest_below = std::max(deepest_below, surface - up.dot(Vec3(vertex)));
    Vec3 weighted = Vec3::Zero();
    double weight = 0.0;
    for (const auto& vertex : shape.vertices()) {
      const Vec3 v = vertex;
      const double below = surface - up.dot(v);
      if (below > 0.0) {
        const double w = detail::contact_patch_weight(below, deepest_below);
        weighted += w * (v + 0.5 * below * up);
        weight += w;
      }
    }
    if (weight > 0.0 && weighted.allFinite()) contact.point = pose.position + rotation * (weighted / weight);
  }
  return contact;
}

}  // namespace grainpack
