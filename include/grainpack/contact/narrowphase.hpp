// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Narrowphase dispatch: contact between any two grainpack (or host) shapes.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "grainpack/contact/analytic.hpp"
#include "grainpack/contact/ccd.hpp"
#include "grainpack/contact/contact.hpp"
#include "grainpack/contact/ellipsoid_pair.hpp"
#include "grainpack/contact/epa.hpp"
#include "grainpack/contact/gjk.hpp"
#include "grainpack/contact/ellipsoid_polytope.hpp"
#include "grainpack/contact/plane.hpp"
#include "grainpack/contact/polytope_sat.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace grainpack {

namespace detail {

/// The pair length scale L = r_A + r_B used to make tolerances relative.
template <Shape A, Shape B>
double pair_scale(const A& a, const B& b) {
  return a.bounding_radius() + b.bounding_radius();
}

/// A's contact with B, given B's contact with A.
inline Contact swapped(Contact contact) {
  contact.normal = -contact.normal;
  return contact;
}

/// Ellipsoid-like shapes, and grainpack's Sphere, as quadratic forms for the Newton path.
template <class S>
concept EllipsoidOrSphere = EllipsoidLike<S> || is_sphere_v<S>;

template <EllipsoidOrSphere S>
EllipsoidForm posed_form(const S& s, const Pose& pose) {
  if constexpr (is_sphere_v<S>) {
    return ellipsoid_form(Vec3::Constant(s.radius()), Mat3::Identity(), pose.position);
  } else {
    return ellipsoid_form(Vec3(s.semi_axes()), pose.orientation.toRotationMatrix(), pose.position);
  }
}

/// A point, for libccd's penetration of a sphere's centre into a shape.
struct PointSupport {
  Vec3 support(const Vec3&) const { return Vec3::Zero(); }
};

/// Sphere (A) against any shape (B): GJK distance from the centre to B, then the radius is
/// subtracted (rounding after convergence, never inside GJK: STYLE.md). A centre inside B
/// gets its penetration exactly from the faces of a Polytope, or from libccd EPA of the point.
template <Shape B>
Contact sphere_convex(const Sphere& a, const Pose& pa, const B& b, const Pose& pb,
                      const NarrowphaseSettings& settings) {
  Contact contact;
  const double radius = a.radius();
  const double scale = radius + b.bounding_radius();
  const Mat3 rotation = pb.orientation.toRotationMatrix();
  // Work in B's body frame: X = B - c, c the sphere centre.
  const Vec3 c = rotation.transpose() * (pa.position - pb.position);
  const auto support = [&](const Vec3& d) { return Vec3(Vec3(b.support(d)) - c); };
  const GjkDistance gjk = gjk_origin_distance(support, Vec3(-c), 1e-12 * scale,
                                              settings.dist_tolerance, radius,
                                              static_cast<int>(settings.gjk_max_iterations));
  if (!gjk.inside) {
    // At the iteration cap the distance is still bracketed: within 1e-6 L it is an answer (the
    // accuracy of the general path on curved host shapes), beyond it a failure.
    const bool bracketed = gjk.converged || gjk.distance - gjk.lower_bound <= 1e-6 * scale;
    if (!(gjk.distance < radius)) {
      if (!bracketed && !(gjk.lower_bound >= radius)) contact.status = ContactStatus::failed;
      return contact;
    }
    const Vec3 n_local = gjk.closest / gjk.distance;  // from the centre to B's nearest point
    const Vec3 n = rotation * n_local;
    contact.status = bracketed ? ContactStatus::overlap : ContactStatus::failed;
    contact.depth = radius - gjk.distance;
    contact.normal = n;
    const Vec3 nearest_b = pa.position + n * gjk.distance;
    contact.point = midpoint(pa.position + radius * n, nearest_b);
    return contact;
  }
  // Centre inside B (or within 1e-12 L of its surface).
  if constexpr (Polytope<B>) {
    const auto& normals = b.face_normals();
    double least = std::numeric_limits<double>::infinity();
    Vec3 face_normal = Vec3::UnitX();
    for (std::size_t f = 0; f < b.faces().size(); ++f) {
      const Vec3 m = normals[f];
      const double inside = sat_face_offset(b, f) - m.dot(c);
      if (inside < least) {
        least = inside;
        face_normal = m;
      }
    }
    const Vec3 n = -(rotation * face_normal);  // B moves against its face normal to free A
    contact.status = ContactStatus::overlap;
    contact.depth = radius + std::max(0.0, least);
    contact.normal = n;
    contact.point = pa.position + 0.5 * (radius - std::max(0.0, least)) * n;
    return contact;
  } else {
    const PointSupport point;
    Contact inner = ccd_collide(point, Mat3::Identity(), pa.position, b, rotation, pb.position,
                                scale, NarrowphaseMethod::gjk_epa, settings);
    if (inner.status == ContactStatus::separated) {
      // EPA saw the centre on the surface: a touching point; the sphere's whole radius overlaps.
      inner.normal = rotation * (-c).normalized();
      if (!inner.normal.allFinite()) inner.normal = Vec3::UnitX();
      inner.status = ContactStatus::overlap;
    }
    contact.status = inner.status;
    contact.depth = inner.depth + radius;
    contact.normal = inner.normal;
    contact.point = pa.position + 0.5 * (radius - inner.depth) * inner.normal;
    return contact;
  }
}

/// Two polytopes by the separating-axis test, in A's body frame.
template <Polytope A, Polytope B>
Contact polytope_pair(const A& a, const Pose& pa, const B& b, const Pose& pb, bool& handled,
                      int* hint) {
  Contact contact;
  handled = false;
  if (!sat_fits(a) || !sat_fits(b)) return contact;
  const Mat3 ra = pa.orientation.toRotationMatrix();
  const Mat3 r = ra.transpose() * pb.orientation.toRotationMatrix();
  const Vec3 t = ra.transpose() * (pb.position - pa.position);
  const SatResult sat = polytope_sat_local(a, b, r, t, hint);
  if (!sat.valid) return contact;
  handled = true;
  if (sat.separated) return contact;
  const Vec3 n = ra * sat.axis;
  contact.status = ContactStatus::overlap;
  contact.depth = sat.depth;
  contact.normal = n;
  contact.point = ra * polytope_contact_point_local(a, b, r, t, sat) + pa.position;
  return contact;
}

/// The certified path for any two support maps (contact/epa.hpp), in A's frame scaled by L:
/// GJK proves separation; otherwise EPA brackets the depth and Newton places the normal, and
/// the answer stands only when the bracket is below `certified_tolerance` L. Status failed (the
/// depth then an upper bound, never NaN) when it could not be shown within the support budget.
template <SupportMap A, SupportMap B>
Contact certified_collide(const A& a, const Mat3& ra, const Vec3& pa, const B& b, const Mat3& rb,
                          const Vec3& pb, double scale, const NarrowphaseSettings& settings) {
  const double inv_scale = 1.0 / scale;
  const Vec3 t = (pb - pa) * inv_scale;  // exact difference for nearby bodies far from the origin
  const auto support = [&](const Vec3& u) {
    const Vec3 sa = ra * Vec3(a.support(ra.transpose() * u));
    const Vec3 sb = rb * Vec3(b.support(-(rb.transpose() * u)));
    return Vec3((sa - sb) * inv_scale - t);
  };
  const double tolerance = settings.certified_tolerance;
  // A separating plane ends GJK at once (give_up_beyond 0): a separated pair needs no distance.
  const GjkDistance gjk = gjk_origin_distance(support, Vec3(-t), tolerance, 1e-12, 0.0, 64);
  if (!gjk.inside && gjk.lower_bound > 0.0) return Contact{};
  const CertifiedDepth r = certified_penetration(support, gjk, tolerance,
                                                 static_cast<int>(settings.certified_max_calls));
  Contact contact;
  if (r.verdict == CertifiedDepth::Verdict::separated) return contact;
  contact.status = r.verdict == CertifiedDepth::Verdict::overlap ? ContactStatus::overlap : ContactStatus::failed;
  contact.depth = std::isfinite(r.upper) ? std::max(0.0, r.upper) * scale : 0.0;
  contact.normal = r.normal;
  contact.point = midpoint(world_support(a, ra, pa, r.normal), world_support(b, rb, pb, Vec3(-r.normal)));
  return contact;
}

/// The libccd general path. Exact (1e-13) on polytopes; on curved host shapes EPA's polytope
/// stops near 1e-6 of the size within the support-call budget (capsule: 1.2e-6 relative depth,
/// 0.09 degrees on the normal; tests/shapes/test_shape_invariants.cpp).
template <Shape A, Shape B>
Contact general_collide(const A& a, const Pose& pa, const B& b, const Pose& pb,
                        NarrowphaseMethod method, const NarrowphaseSettings& settings) {
  if (method == NarrowphaseMethod::certified) {
    return certified_collide(a, pa.orientation.toRotationMatrix(), pa.position, b,
                             pb.orientation.toRotationMatrix(), pb.position, pair_scale(a, b), settings);
  }
  return ccd_collide(a, pa.orientation.toRotationMatrix(), pa.position, b,
                     pb.orientation.toRotationMatrix(), pb.position, pair_scale(a, b),
                     method == NarrowphaseMethod::mpr ? NarrowphaseMethod::mpr
                                                      : NarrowphaseMethod::gjk_epa,
                     settings);
}

}  // namespace detail

/// Memory of one pair between collide() calls, one word (it sits in a DEM's per-pair record).
/// Two Polytopes keep the number of the axis that last decided them, separating or of least
/// overlap (detail::polytope_sat_local); other pairs leave it alone. -1: nothing yet.
struct PairHint {
  int memo = -1;
};

/// Contact between shape A at pose pa and shape B at pose pb, in the world frame.
///
/// Order of work: (1) bounding-sphere rejection, |pb - pa| >= r_A + r_B -> separated, exact and
/// cheap; (2) with `method == automatic`, an exact path chosen at compile time when the pair has
/// one: sphere-sphere in closed form; two ellipsoids (types with `semi_axes()`), or an ellipsoid
/// and a Sphere, by Newton on the support function; two Polytopes (up to 64 vertices and faces
/// each) by separating axes, an ellipsoid and such a Polytope by enumerating its features; a
/// Sphere and anything else by GJK distance minus the radius; two polytopes beyond the
/// separating-axis limits by libccd GJK/EPA (exact on polytopes); (3) any other pair (a host
/// type meeting `Shape`, or an ellipsoid and a polytope beyond the limits) by the certified
/// GJK/EPA of contact/epa.hpp. `method` = gjk_epa or mpr
/// forces libccd after (1), `certified` the certified path, for measurement.
///
/// Result: status overlap with depth = minimum translation distance (> 0; MPR's is along the
/// centre line instead), unit normal from A to B (moving B by depth * normal separates them) and
/// a point midway between A's deepest point along the normal and B's against it (for two
/// Polytopes: the centre of the contact patch, polytope_contact_point_local); or separated;
/// or failed when a method did not converge (depth, normal and point then hold its best
/// estimate, never NaN). Never throws; the exact and certified paths never allocate (libccd's
/// EPA does).
///
/// `hint`, when given, is what collide() remembers about this pair between calls (a DEM keeps one
/// per candidate pair): it makes separated and touching polytope pairs cheaper and never changes
/// the result (the same bits with any hint, or none).
template <Shape A, Shape B>
Contact collide(const A& a, const Pose& pa, const B& b, const Pose& pb,
                const NarrowphaseSettings& settings = {}, PairHint* hint = nullptr) {
  const double reach = a.bounding_radius() + b.bounding_radius();
  if (!((pb.position - pa.position).squaredNorm() < reach * reach)) return {};

  if (settings.method != NarrowphaseMethod::automatic) {
    return detail::general_collide(a, pa, b, pb, settings.method, settings);
  }
  if constexpr (detail::is_sphere_v<A> && detail::is_sphere_v<B>) {
    return detail::sphere_sphere(a.radius(), pa.position, b.radius(), pb.position);
  } else if constexpr (detail::EllipsoidOrSphere<A> && detail::EllipsoidOrSphere<B>) {
    return detail::ellipsoid_pair_contact(detail::posed_form(a, pa), detail::posed_form(b, pb),
                                          reach);
  } else if constexpr (detail::is_sphere_v<A>) {
    return detail::sphere_convex(a, pa, b, pb, settings);
  } else if constexpr (detail::is_sphere_v<B>) {
    return detail::swapped(detail::sphere_convex(b, pb, a, pa, settings));
  } else if constexpr (detail::EllipsoidLike<A> && Polytope<B>) {
    bool handled = false;
    const Contact contact = detail::ellipsoid_polytope_contact(Vec3(a.semi_axes()), pa, b, pb, handled);
    if (handled) return contact;
    // libccd's EPA is 1e-4 on a smooth shape and worse at wide size ratios (2e-3 at 1e93:1).
    return detail::general_collide(a, pa, b, pb, NarrowphaseMethod::certified, settings);
  } else if constexpr (Polytope<A> && detail::EllipsoidLike<B>) {
    bool handled = false;
    const Contact contact = detail::ellipsoid_polytope_contact(Vec3(b.semi_axes()), pb, a, pa, handled);
    if (handled) return detail::swapped(contact);
    // Ellipsoid first in both orders, so the two orders agree bit for bit.
    return detail::swapped(detail::general_collide(b, pb, a, pa, NarrowphaseMethod::certified, settings));
  } else if constexpr (Polytope<A> && Polytope<B>) {
    bool handled = false;
    const Contact contact =
        detail::polytope_pair(a, pa, b, pb, handled, hint != nullptr ? &hint->memo : nullptr);
    if (handled) return contact;
    return detail::general_collide(a, pa, b, pb, NarrowphaseMethod::gjk_epa, settings);
  } else {
    // A host's own shape: the certified path, 1e-10 L where libccd's EPA reaches about 1e-4
    // (bench_narrowphase, superball rows).
    return detail::general_collide(a, pa, b, pb, NarrowphaseMethod::certified, settings);
  }
}

}  // namespace grainpack
