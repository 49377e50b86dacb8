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

/// Closest point to the origin of a convex set given by its support map, by GJK (Gilbert,
/// Johnson and Keerthi 1988), with the Voronoi-region simplex solver of Ericson, Real-Time
/// Collision Detection (2005), sections 5.1.2-5.1.6.
struct GjkDistance {
  double distance = 0.0;     ///< distance from the origin to the set; 0 when inside
  Vec3 closest = Vec3::Zero();
  bool inside = false;       ///< origin inside the set, or within the absolute tolerance of it
  bool converged = true;     ///< false if the iteration cap was reached
};

/// Closest point of the simplex w[0..count) to the origin; keeps only its supporting vertices.
inline Vec3 gjk_reduce(std::array<Vec3, 4>& w, int& count, bool& contains_origin) {
  contains_origin = false;
  const auto segment = [&](int ia, int ib, Vec3& point) -> int {  // returns mask of kept
    const Vec3& a = w[ia];
    const Vec3 ab = w[ib] - a;
    const double t = -a.dot(ab);
    if (t <= 0.0) { point = a; return 1; }
    const double denominator = ab.squaredNorm();
    if (t >= denominator) { point = w[ib]; return 2; }
    point = a + ab * (t / denominator);
    return 3;
  };
  // Ericson 5.1.5, ClosestPtPointTriangle with p = 0; mask bits select a, b, c.
  const auto triangle = [&](int ia, int ib, int ic, Vec3& point) -> int {
    const Vec3& a = w[ia];
    const Vec3& b = w[ib];
    const Vec3& c = w[ic];
    const Vec3 ab = b - a, ac = c - a, ap = -a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0) { point = a; return 1; }
    const Vec3 bp = -b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3) { point = b; return 2; }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
      point = a + ab * (d1 / (d1 - d3));
      return 3;
    }
    const Vec3 cp = -c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6) { point = c; return 4; }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
      point = a + ac * (d2 / (d2 - d6));
      return 5;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
      point = b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
      return 6;
    }
    // Inside the face: the projection onto its plane. The barycentric weights lose about
    // eps (L / h)^2 on a sliver of length L and height h (the sides of a needle of aspect 1e4:
    // up to 5.5e-4 rad of normal); a normal from the two shorter edges, each scaled to order 1
    // so that nothing overflows, loses about eps.
    const Vec3 bc = c - b;
    const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm(), bc2 = bc.squaredNorm();
    const auto unit_scaled = [](const Vec3& e) { return Vec3(e / e.cwiseAbs().maxCoeff()); };
    const Vec3 normal = ab2 >= ac2 && ab2 >= bc2 ? unit_scaled(ac).cross(unit_scaled(bc))
                        : ac2 >= bc2             ? unit_scaled(ab).cross(unit_scaled(bc))
                                                 : unit_scaled(ab).cross(unit_scaled(ac));
    const double normal2 = normal.squaredNorm();
    const Vec3& nearest = a.squaredNorm() <= b.squaredNorm()
                              ? (a.squaredNorm() <= c.squaredNorm() ? a : c)
                              : (b.squaredNorm() <= c.squaredNorm() ? b : c);
    if (normal2 > 0.0 && std::isfinite(normal2)) {
      point = normal * (normal.dot(nearest) / normal2);
    } else {  // a triangle flat to rounding: no plane to project on
      const double denominator = 1.0 / (va + vb + vc);
      point = a + ab * (vb * denominator) + ac * (vc * denominator);
    }
    return 7;
  };
  const auto keep_mask = [&](const int* indices, int mask) {
    std::array<Vec3, 4> kept;
    int k = 0;
    for (int bit = 0; bit < 3; ++bit) {
      if (mask & (1 << bit)) kept[k++] = w[indices[bit]];
    }
    w = kept;
    count = k;
  };
  Vec3 point;
  if (count == 1) return w[0];
  if (count == 2) {
    const int indices[3] = {0, 1, 0};
    keep_mask(indices, segment(0, 1, point));
    return point;
  }
  if (count == 3) {
    const int indices[3] = {0, 1, 2};
    keep_mask(indices, triangle(0, 1, 2, point));
    return point;
  }
  // Tetrahedron (Ericson 5.1.6): test the faces the origin lies outside of.
  static constexpr int face_index[4][4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 3, 2, 0}};
  // A flat tetrahedron has no inside: then the nearest of its four triangles is the answer.
  const Vec3 e1 = w[1] - w[0], e2 = w[2] - w[0], e3 = w[3] - w[0];
  const double volume6 = std::abs(e1.cross(e2).dot(e3));
  const double edge = std::max({e1.norm(), e2.norm(), e3.norm()});
  const bool flat = !(volume6 > 1e-12 * edge * edge * edge);
  double best = std::numeric_limits<double>::infinity();
  int best_face = -1, best_mask = 0;
  Vec3 best_point = Vec3::Zero();
  for (int f = 0; f < 4; ++f) {
    const Vec3& a = w[face_index[f][0]];
    const Vec3& b = w[face_index[f][1]];
    const Vec3& c = w[face_index[f][2]];
    const Vec3& d = w[face_index[f][3]];
    const Vec3 normal = (b - a).cross(c - a);
    const double side_origin = -a.dot(normal);
    const double side_d = (d - a).dot(normal);
    if (!flat && side_origin * side_d >= 0.0) continue;  // origin on d's side of this face
    const int mask = triangle(face_index[f][0], face_index[f][1], face_index[f][2], point);
    const double distance_squared = point.squaredNorm();
    if (distance_squared < best) {
      best = distance_squared;
      best_face = f;
      best_mask = mask;
      best_point = point;
    }
  }
  if (best_face < 0) {
    contains_origin = true;
    return Vec3::Zero();
  }
  keep_mask(face_index[best_face], best_mask);
  return best_point;
}

/// GJK distance from the origin to the convex set with support map `support` (a callable
/// Vec3 -> Vec3). `start` is any point of the set. Stops when the gap between the upper bound
/// |v| and the lower bound v.w/|v| is below `relative_tolerance` |v|, when |v| is below
/// `inside_tolerance`, or, as soon as the lower bound exceeds `give_up_beyond`, with that bound
/// as the distance (the caller only needs to know it is larger).
template <class SupportFunction>
GjkDistance gjk_origin_distance(const SupportFunction& support, const Vec3& start,
                                double inside_tolerance, double relative_tolerance,
                                double give_up_beyond, int max_iterations) {
  GjkDistance out;
  std::array<Vec3, 4> w;
  int count = 0;
  Vec3 v = start;
  double v2 = v.squaredNorm();
  const double inside2 = inside_tolerance * inside_tolerance;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    if (v2 <= inside2) {
      out.inside = true;
      out.distance = 0.0;
      out.closest = v;
      return out;
    }
    const Vec3 p = support(Vec3(-v));
    const double vp = v.dot(p);
    if (vp > 0.0 && vp * vp > give_up_beyond * give_up_beyond * v2) {
      out.distance = vp / std::sqrt(v2);
      out.closest = v;
      return out;
    }
    if (v2 - vp <= relative_tolerance * v2) {
      out.distance = std::sqrt(v2);
      out.closest = v;
      return out;
    }
    const bool start_was_outside_simplex = count == 0;
    w[count++] = p;
    bool contains_origin = false;
    const Vec3 next = gjk_reduce(w, count, contains_origin);
    if (contains_origin) {
      out.inside = true;
      out.distance = 0.0;
      out.closest = Vec3::Zero();
      return out;
    }
    const double next2 = next.squaredNorm();
    // No progress left in double precision: v is the answer. (The start point is not a vertex
    // of the simplex, so the first step may move away from the origin.)
    if (!start_was_outside_simplex && !(next2 < v2)) {
      out.distance = std::sqrt(v2);
      out.closest = v;
      return out;
    }
    v = next;
    v2 = next2;
    if (count == 4) {  // cannot happen unless the origin is inside; keep the solver safe
      out.inside = true;
      out.distance = 0.0;
      return out;
    }
  }
  out.distance = std::sqrt(v2);
  out.closest = v;
  out.converged = false;
  return out;
}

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
    if (!(gjk.distance < radius)) {
      if (!gjk.converged) contact.status = ContactStatus::failed;
      return contact;
    }
    const Vec3 n_local = gjk.closest / gjk.distance;  // from the centre to B's nearest point
    const Vec3 n = rotation * n_local;
    contact.status = gjk.converged ? ContactStatus::overlap : ContactStatus::failed;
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
                      int* separating_axis) {
  Contact contact;
  handled = false;
  if (!sat_fits(a) || !sat_fits(b)) return contact;
  const Mat3 ra = pa.orientation.toRotationMatrix();
  const Mat3 r = ra.transpose() * pb.orientation.toRotationMatrix();
  const Vec3 t = ra.transpose() * (pb.position - pa.position);
  const SatResult sat = polytope_sat_local(a, b, r, t, separating_axis);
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

/// The libccd general path. Exact (1e-13) on polytopes; on curved host shapes EPA's polytope
/// stops near 1e-6 of the size within the support-call budget (capsule: 1.2e-6 relative depth,
/// 0.09 degrees on the normal; tests/shapes/test_shape_invariants.cpp).
template <Shape A, Shape B>
Contact general_collide(const A& a, const Pose& pa, const B& b, const Pose& pb,
                        NarrowphaseMethod method, const NarrowphaseSettings& settings) {
  return ccd_collide(a, pa.orientation.toRotationMatrix(), pa.position, b,
                     pb.orientation.toRotationMatrix(), pb.position, pair_scale(a, b),
                     method == NarrowphaseMethod::mpr ? NarrowphaseMethod::mpr
                                                      : NarrowphaseMethod::gjk_epa,
                     settings);
}

}  // namespace detail

/// Memory of one pair between collide() calls. Two Polytopes keep the axis that last separated
/// them (detail::polytope_sat_local); other pairs leave it alone.
struct PairHint {
  int separating_axis = -1;
};

/// Contact between shape A at pose pa and shape B at pose pb, in the world frame.
///
/// Order of work: (1) bounding-sphere rejection, |pb - pa| >= r_A + r_B -> separated, exact and
/// cheap; (2) with `method == automatic`, an exact path chosen at compile time when the pair has
/// one: sphere-sphere in closed form; two ellipsoids (types with `semi_axes()`), or an ellipsoid
/// and a Sphere, by Newton on the support function; two Polytopes (up to 64 vertices and faces
/// each) by separating axes; a Sphere and anything else by GJK distance minus the radius;
/// (3) otherwise libccd GJK/EPA, which serves any host type meeting `Shape`. `method` = gjk_epa
/// or mpr forces libccd after (1), for measurement.
///
/// Result: status overlap with depth = minimum translation distance (> 0; MPR's is along the
/// centre line instead), unit normal from A to B (moving B by depth * normal separates them) and
/// a point midway between A's deepest point along the normal and B's against it (for two
/// Polytopes: the centre of the contact patch, polytope_contact_point_local); or separated;
/// or failed when a method did not converge (depth, normal and point then hold its best
/// estimate, never NaN). Never throws; the exact paths never allocate (libccd's EPA does).
///
/// `hint`, when given, is what collide() remembers about this pair between calls (a DEM keeps one
/// per candidate pair): it makes separated polytope pairs cheaper and never changes the result.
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
  } else if constexpr (Polytope<A> && Polytope<B>) {
    bool handled = false;
    const Contact contact =
        detail::polytope_pair(a, pa, b, pb, handled, hint != nullptr ? &hint->separating_axis : nullptr);
    if (handled) return contact;
    return detail::general_collide(a, pa, b, pb, NarrowphaseMethod::gjk_epa, settings);
  } else {
    return detail::general_collide(a, pa, b, pb, NarrowphaseMethod::gjk_epa, settings);
  }
}

}  // namespace grainpack
