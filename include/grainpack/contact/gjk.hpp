// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// GJK distance from the origin to a convex set given by its support map.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>  // cross()

#include "grainpack/shapes/concepts.hpp"

namespace grainpack::detail {

/// Closest point to the origin of a convex set given by its support map, by GJK (Gilbert,
/// Johnson and Keerthi 1988), with the Voronoi-region simplex solver of Ericson, Real-Time
/// Collision Detection (2005), sections 5.1.2-5.1.6.
struct GjkDistance {
  double distance = 0.0;     ///< distance from the origin to the set; 0 when inside
  Vec3 closest = Vec3::Zero();
  bool inside = false;       ///< origin inside the set, or within the absolute tolerance of it
  bool converged = true;     ///< false if the iteration cap was reached
  /// A proven lower bound of the distance (the best v . w / |v|): with `distance` it brackets the
  /// answer also when the iteration cap was reached (curved shapes converge only linearly).
  double lower_bound = 0.0;
  /// The last simplex (points of the set): with `inside` from a tetrahedron, one that holds the
  /// origin, where EPA starts.
  std::array<Vec3, 4> simplex{};
  int simplex_size = 0;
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
  std::array<Vec3, 4>& w = out.simplex;
  int& count = out.simplex_size;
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
    if (vp > 0.0) out.lower_bound = std::max(out.lower_bound, vp / std::sqrt(v2));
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

}  // namespace grainpack::detail
