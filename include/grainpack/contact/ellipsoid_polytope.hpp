// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Exact contact of an ellipsoid E and a convex polytope P (gravel among crushed rock).
//
// The depth is the minimum over unit u of f(u) = h_E(u) + h_P(-u) - (p_P - p_E) . u, the
// support function of D = E - P; min f < 0 means separated. Because E is smooth, D's boundary is
// C^1 and the minimiser u* is a normal through the origin: s_D(u*) = f(u*) u*. The normal fan of
// -P splits the sphere into vertex cones, edge arcs and face normals, so u* is one of
// - a face normal of P (negated);
// - a normal from a vertex q of P to E's surface, on the cone of q: the point-ellipsoid
//   stationarity x - q || grad, x_i = a_i^2 q_i / (a_i^2 + t) with
//   F(t) = sum (a_i q_i / (a_i^2 + t))^2 = 1 (Eberly, "Distance from a point to an ellipse, an
//   ellipsoid, or a hyperellipsoid", 2013); only the roots that are local minima of f count:
//   t in (-a_min^2, inf), one root, and t between the two smallest poles, 0 or 2 roots;
// - a normal from an edge's line to the shadow of E on the plane across the edge: the same
//   problem in 2D.
// Every candidate's f is an upper bound of the depth, and the set contains u*, so the least
// candidate value is the depth (to rounding). The answer is computed in E's frame, whatever the
// argument order, so both orders give the same bits.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "grainpack/contact/contact.hpp"
#include "grainpack/contact/gjk.hpp"
#include "grainpack/contact/polytope_sat.hpp"
#include "grainpack/shapes/concepts.hpp"

namespace grainpack::detail {

/// Up to this many candidate normals come from one point-ellipse(oid) problem.
inline constexpr int point_normal_capacity = 10;

/// Normals at E's surface points that lie on a normal line through the point z (E centred,
/// axis-aligned, semi-axes `alpha`, dimension N = 2 or 3), restricted to the ones that can be
/// local minima of h_E(u) - z . u on the unit sphere (see the file comment). Writes unnormalised
/// finite normals into `out` and returns their count. Lengths are O(1) (the caller scales).
/// `nearest` = false leaves out the root beyond the last pole: for a point outside E it is the
/// nearest normal, whose value is negative (a separating direction).
template <int N>
int point_ellipsoid_normals(const Eigen::Matrix<double, N, 1>& alpha,
                            const Eigen::Matrix<double, N, 1>& z,
                            std::array<Eigen::Matrix<double, N, 1>, point_normal_capacity>& out,
                            bool nearest = true) {
  using VecN = Eigen::Matrix<double, N, 1>;
  // Axes sorted by decreasing semi-axis: order[0] longest, order[N - 1] shortest.
  int order[N];
  for (int i = 0; i < N; ++i) order[i] = i;
  std::sort(order, order + N, [&](int i, int j) { return alpha[i] > alpha[j] || (alpha[i] == alpha[j] && i < j); });
  double a[N], q[N], gap[N];  // sorted semi-axes, point, a_k^2 - a_min^2
  for (int k = 0; k < N; ++k) {
    a[k] = alpha[order[k]];
    q[k] = z[order[k]];
  }
  const double a_min = a[N - 1];
  for (int k = 0; k < N; ++k) gap[k] = (a[k] - a_min) * (a[k] + a_min);
  int count = 0;
  // The normal at the stationary point of parameter delta = t + a_min^2: n_i = q_i / (gap_i + delta).
  const auto emit = [&](const std::array<double, N>& sorted_normal) {
    VecN n;
    double largest = 0.0;
    for (int k = 0; k < N; ++k) largest = std::max(largest, std::abs(sorted_normal[k]));
    if (!(largest > 0.0) || !std::isfinite(largest) || count == point_normal_capacity) return;
    for (int k = 0; k < N; ++k) n[order[k]] = sorted_normal[k] / largest;
    out[count++] = n;
  };
  const auto emit_delta = [&](double delta) {
    std::array<double, N> n;
    for (int k = 0; k < N; ++k) n[k] = q[k] == 0.0 ? 0.0 : q[k] / (gap[k] + delta);
    emit(n);
  };
  // F(delta) - 1 and its derivative.
  const auto residual = [&](double delta, double* slope) {
    double value = -1.0, derivative = 0.0;
    for (int k = 0; k < N; ++k) {
      if (q[k] == 0.0) continue;  // a removable pole
      const double denominator = gap[k] + delta;
      const double ratio = a[k] * q[k] / denominator;
      value += ratio * ratio;
      derivative -= 2.0 * ratio * ratio / denominator;
    }
    if (slope != nullptr) *slope = derivative;
    return value;
  };
  // A root of the convex residual on [lo, hi] with residual(lo) >= 0 >= residual(hi) when
  // `decreasing`, else residual(lo) <= 0 <= residual(hi): Newton kept inside the bracket.
  const auto bracketed_root = [&](double lo, double hi, bool decreasing) {
    double x = decreasing ? lo : hi;  // Newton from the convex side moves monotonically
    for (int iteration = 0; iteration < 200; ++iteration) {
      double slope = 0.0;
      const double value = residual(x, &slope);
      if (value == 0.0) return x;
      if ((value > 0.0) == decreasing) lo = x; else hi = x;
      double next = slope != 0.0 ? x - value / slope : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (next == x || !(hi - lo > 1e-17 * std::max(std::abs(lo), std::abs(hi)))) return next;
      x = next;
    }
    return x;
  };
  // The root beyond the last pole by Newton on 1 - (F + 1)^(-1/2), concave and increasing there,
  // so that Newton from the left converges monotonically and fast (the secular equation of
  // More & Sorensen, "Computing a trust region step", 1983; Newton on F itself crawls from a
  // pole, F ~ 1 / delta^2).
  const auto last_root = [&](double x, double hi) {
    for (int iteration = 0; iteration < 100; ++iteration) {
      double slope = 0.0;
      const double sum = residual(x, &slope) + 1.0;
      if (!(sum > 0.0) || !(slope < 0.0)) return x;
      const double root = std::sqrt(sum);
      // psi = 1 - 1/root, psi' = -slope / (2 root^3) > 0: step = -psi / psi'.
      const double step = 2.0 * (root - 1.0) * sum / (-slope);
      const double next = std::min(hi, x + step);
      if (!(next > x) || step <= 1e-16 * x) return next > x ? next : x;
      x = next;
    }
    return x;
  };

  // Stationary points at a removable pole: q_j = 0 lets t = -a_j^2 with x_j from the surface.
  // Near-zero q_j counts too: the regular root is then within rounding of this one.
  for (int j = 0; j < N; ++j) {
    if (!(std::abs(q[j]) <= 1e-9 * a[j])) continue;
    std::array<double, N> x{};
    double rest = 1.0;
    for (int k = 0; k < N; ++k) {
      if (k == j) continue;
      const double difference = (a[k] - a[j]) * (a[k] + a[j]);
      // Equal axes: a circle of stationary points; its point on axis j stands for it.
      x[k] = difference != 0.0 ? a[k] * a[k] * q[k] / difference : 0.0;
      if (!std::isfinite(x[k])) x[k] = 0.0;
      const double r = x[k] / a[k];
      rest -= r * r;
    }
    if (!(rest >= 0.0)) continue;
    for (const double sign : {1.0, -1.0}) {
      std::array<double, N> n;
      for (int k = 0; k < N; ++k) n[k] = x[k] / (a[k] * a[k]);
      n[j] = sign * std::sqrt(rest) / a[j];
      emit(n);
    }
  }

  // The root beyond the last pole, delta in (0, inf): the nearest normal. residual > 0 where
  // one term alone reaches 1, residual < 0 beyond |a . q| (each term is then below its share).
  double lo = 0.0;
  double norm2 = 0.0;
  for (int k = 0; k < N; ++k) {
    lo = std::max(lo, std::abs(a[k] * q[k]) - gap[k]);
    norm2 += a[k] * a[k] * q[k] * q[k];
  }
  const double hi = std::max(lo, std::sqrt(norm2));  // sqrt(x^2) may round below |x| = lo
  // residual(lo) >= 0 by construction; rounding may show it negative when the root is at lo
  // (a point on a principal axis: only one term is nonzero).
  if (nearest && hi > 0.0 && lo <= hi) {
    emit_delta(residual(lo, nullptr) > 0.0 ? last_root(lo, hi) : lo);
  }

  // Between the two smallest poles, delta in (-gap_mid, 0): 0 or 2 roots of a convex residual,
  // only for a point inside the evolute, (A^(2/3) + B^(2/3))^(3/2) < gap_mid with A, B its two
  // shortest-axis terms (the other terms only add; A + B >= gap_mid rules it out cheaply).
  // A zero term makes its pole removable: the residual is then finite at that end, and a point on
  // an axis or a principal plane (a concentric, aligned pair) has fewer roots, not none.
  const double gap_mid = gap[N - 2];
  const double term_a = std::abs(a[N - 1] * q[N - 1]), term_b = std::abs(a[N - 2] * q[N - 2]);
  if (!(gap_mid > 0.0 && term_a + term_b < gap_mid)) return count;
  if (term_a == 0.0) {
    // No pole at 0: the residual decreases across the interval, one root if it ends below 0.
    const double left_end = term_b > 0.0 ? -gap_mid + term_b : -gap_mid;
    if (residual(left_end, nullptr) >= 0.0 && residual(0.0, nullptr) < 0.0) {
      emit_delta(bracketed_root(left_end, 0.0, true));
    }
    return count;
  }
  const double share_a = std::cbrt(term_a * term_a), share_b = std::cbrt(term_b * term_b);
  if (!(std::pow(share_a + share_b, 1.5) < gap_mid)) return count;
  // Minimum of the residual: Newton on its increasing derivative, from the minimiser of the two
  // pole terms alone, kept inside the bracket.
  double left = -gap_mid, right = 0.0;
  double x = -gap_mid * share_a / (share_a + share_b);
  for (int iteration = 0; iteration < 100; ++iteration) {
    double slope = 0.0, curvature = 0.0;
    for (int k = 0; k < N; ++k) {
      if (q[k] == 0.0) continue;
      const double denominator = gap[k] + x;
      const double ratio = a[k] * q[k] / denominator;
      slope -= 2.0 * ratio * ratio / denominator;
      curvature += 6.0 * ratio * ratio / (denominator * denominator);
    }
    if (slope < 0.0) left = x; else right = x;
    double next = curvature > 0.0 ? x - slope / curvature : 0.5 * (left + right);
    if (!(next > left && next < right)) next = 0.5 * (left + right);
    if (next == x || !(right - left > 1e-16 * gap_mid)) break;
    x = next;
  }
  const double bottom = x;
  if (residual(bottom, nullptr) < 0.0) {
    // Each side: the pole term alone reaches 1 at -gap_mid + B (left) and -A (right), so the
    // residual is >= 0 there; the pole itself when that point is past the bottom. Without the
    // left pole (B = 0) the residual may stay below 0 up to -gap_mid: no left root.
    const double near_left = -gap_mid + term_b < bottom ? -gap_mid + term_b : -gap_mid;
    const double near_right = -term_a > bottom ? -term_a : 0.0;
    if (term_b > 0.0 || residual(near_left, nullptr) >= 0.0) emit_delta(bracketed_root(near_left, bottom, true));
    emit_delta(bracketed_root(bottom, near_right, false));
  }
  return count;
}

/// Result of the ellipsoid-polytope minimisation in E's body frame, lengths scaled by 1 / L.
struct EllipsoidPolytopeMinimum {
  double value = 0.0;  // min f: depth if > 0
  Vec3 normal = Vec3::UnitX();  // from E to P
};

/// Contact of ellipsoid E (semi-axes, pose) with polytope P (pose), in the world frame, normal
/// from E to P. `handled` is false when P exceeds the fixed buffers (then nothing is computed).
// Flattened for the reason given at ellipsoid_pair_minimum_ordered: the same bits, less call cost.
template <Polytope P>
[[gnu::flatten]] Contact ellipsoid_polytope_contact(const Vec3& semi_axes, const Pose& pe, const P& p,
                                                    const Pose& pp, bool& handled) {
  Contact contact;
  handled = false;
  if (!sat_fits(p)) return contact;
  std::array<SatEdge, sat_max_edges> edges;
  const int edge_count = sat_edges(p, edges);
  if (edge_count < 0) return contact;
  handled = true;

  // E's body frame, scaled by the pair size L so that squares of lengths stay normal.
  const Mat3 re = pe.orientation.toRotationMatrix();
  const Mat3 relative = re.transpose() * pp.orientation.toRotationMatrix();
  const double scale = semi_axes.maxCoeff() + p.bounding_radius();
  const double inv_scale = 1.0 / scale;
  const Vec3 s = semi_axes * inv_scale;
  const Vec3 offset = re.transpose() * (pp.position - pe.position) * inv_scale;
  const auto& body_vertices = p.vertices();
  const std::size_t vertex_count = body_vertices.size();
  std::array<Vec3, sat_max_vertices> q;
  for (std::size_t k = 0; k < vertex_count; ++k) {
    q[k] = relative * Vec3(body_vertices[k]) * inv_scale + offset;
  }
  // f(u) for unit u: E's extent along u plus P's extent along -u.
  const auto overlap_along = [&](const Vec3& u) {
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < vertex_count; ++k) lowest = std::min(lowest, q[k].dot(u));
    return s.cwiseProduct(u).norm() - lowest;
  };
  EllipsoidPolytopeMinimum best;
  best.value = std::numeric_limits<double>::infinity();
  const auto consider = [&](Vec3 u) {
    const double length = u.norm();
    if (!(length > 0.0) || !std::isfinite(length)) return false;
    u /= length;
    const double value = overlap_along(u);
    if (value < best.value) {
      best.value = value;
      best.normal = u;
    }
    return value < 0.0;
  };
  // Separated along the centre line: the common exit of pairs in the broadphase's reach.
  if (consider(offset)) return contact;

  // The overlap decision is affine invariant: E is the unit ball in the frame x / s, where P
  // stays a polytope, so GJK's distance from the origin to P there decides it, up to GJK's
  // rounding; either verdict is used only with a certificate (below).
  std::array<Vec3, sat_max_vertices> unit_frame;
  for (std::size_t k = 0; k < vertex_count; ++k) unit_frame[k] = q[k].cwiseQuotient(s);
  const auto unit_frame_support = [&](const Vec3& d) {
    std::size_t farthest = 0;
    double reach = unit_frame[0].dot(d);
    for (std::size_t k = 1; k < vertex_count; ++k) {
      const double r = unit_frame[k].dot(d);
      if (r > reach) {
        reach = r;
        farthest = k;
      }
    }
    return unit_frame[farthest];
  };
  const GjkDistance gjk = gjk_origin_distance(unit_frame_support, unit_frame[0], 0.0, 1e-14, 2.0, 200);
  // A gap is trusted only when shown: GJK's plane v . y = |v| in the unit frame is the plane
  // (S^-1 v) . x in E's frame, and f must be negative there (GJK's simplex loses accuracy on
  // the slivers a thin E makes of P in the unit frame). Margins well above GJK's 1e-14:
  // near-touching pairs take the full enumeration below.
  double extent = 0.0;
  for (std::size_t k = 0; k < vertex_count; ++k) extent = std::max(extent, unit_frame[k].cwiseAbs().maxCoeff());
  const double margin = 1e-9 + 1e-13 * extent;  // GJK's rounding grows with the coordinates
  bool trusted = gjk.converged && margin < 0.5;
  if (trusted && gjk.distance > 1.0 + margin) {
    if (consider(Vec3(gjk.closest.cwiseQuotient(s)))) return contact;
    trusted = false;
  }
  // P's faces in E's frame: unit normal m and offset, m . x <= offset inside.
  const auto& normals = p.face_normals();
  const std::size_t face_count = p.faces().size();
  std::array<Vec3, sat_max_faces> face_normal;
  std::array<double, sat_max_faces> face_offset;
  for (std::size_t f = 0; f < face_count; ++f) {
    face_normal[f] = relative * Vec3(normals[f]);
    face_offset[f] = sat_face_offset(p, f) * inv_scale + face_normal[f].dot(offset);
  }
  // The overlap verdict is trusted only with a common point in hand: GJK's nearest point of P
  // in the unit frame (E's centre when it lies inside P), mapped back, must pass P's planes.
  const auto inside_p = [&](const Vec3& x) {
    for (std::size_t f = 0; f < face_count; ++f) {
      if (face_normal[f].dot(x) > face_offset[f] + 1e-12) return false;
    }
    return true;
  };
  // For an overlapping pair the minimiser is a positive local minimum of h_E(u) - q . u; for a
  // point q outside E the nearest normal is negative (it would separate), so only the far-side
  // minima, between the two smallest poles, remain (they exist for flat E: its evolute reaches
  // far outside). The same holds in 2D for an edge whose line misses E.
  const bool overlapping = trusted && (gjk.inside ? inside_p(Vec3::Zero())
                                                  : gjk.distance < 1.0 - margin && inside_p(s.cwiseProduct(gjk.closest)));

  for (std::size_t f = 0; f < face_count; ++f) {
    if (consider(Vec3(-face_normal[f]))) return contact;
  }
  // A far-side minimum from a point outside E lies beyond E: its value is at least the point's
  // distance to E, which is at least (rho - 1) a_min for a point on the scaled surface rho E.
  const double shortest = s.minCoeff();
  const auto beyond_best = [&](double rho2) {
    return rho2 > 1.0 && (std::sqrt(rho2) - 1.0) * shortest >= best.value;
  };
  std::array<Vec3, point_normal_capacity> normals3;
  for (std::size_t k = 0; k < vertex_count; ++k) {
    const double rho2 = unit_frame[k].squaredNorm();
    const bool outside = overlapping && rho2 > 1.0;
    if (outside && beyond_best(rho2)) continue;
    const int found = point_ellipsoid_normals<3>(s, q[k], normals3, !outside);
    for (int i = 0; i < found; ++i) {
      if (consider(normals3[i])) return contact;
    }
  }
  std::array<Eigen::Vector2d, point_normal_capacity> normals2;
  for (int e = 0; e < edge_count; ++e) {
    const std::size_t k0 = static_cast<std::size_t>(edges[e].vertex0);
    const std::size_t k1 = static_cast<std::size_t>(edges[e].vertex1);
    // The edge's line misses E iff it stays beyond 1 from the origin in the unit frame.
    bool misses = false;
    if (overlapping) {
      const Vec3 w0 = unit_frame[k0], w = unit_frame[k1] - w0;
      const double w2 = w.squaredNorm();
      const Vec3 nearest = w2 > 0.0 ? Vec3(w0 - w * (w0.dot(w) / w2)) : w0;
      const double rho2 = nearest.squaredNorm();
      misses = rho2 > 1.0;
      if (misses && beyond_best(rho2)) continue;
    }
    const Vec3& q0 = q[k0];
    const Vec3 along = q[k1] - q0;
    const double length = along.norm();
    if (!(length > 0.0)) continue;
    const Vec3 direction = along / length;
    // Orthonormal basis of the plane across the edge.
    const Vec3 helper = std::abs(direction.x()) < 0.57 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 b1 = direction.cross(helper).normalized();
    const Vec3 b2 = direction.cross(b1);
    // Shadow of E on that plane: h_E(u) = |S u| = sqrt(w' M w) for u = B w, M = C'C, C = S B.
    const Vec3 c1 = s.cwiseProduct(b1), c2 = s.cwiseProduct(b2);
    const double m11 = c1.squaredNorm(), m22 = c2.squaredNorm(), m12 = c1.dot(c2);
    const double half_difference = 0.5 * (m11 - m22);
    const double radius = std::sqrt(half_difference * half_difference + m12 * m12);
    const double large = 0.5 * (m11 + m22) + radius;
    const double small = c1.cross(c2).squaredNorm() / large;  // det / large: no cancellation
    // Eigenvector of `large`, from whichever row of M - large I is better conditioned.
    const Eigen::Vector2d first = half_difference >= 0.0 ? Eigen::Vector2d(half_difference + radius, m12)
                                                         : Eigen::Vector2d(m12, radius - half_difference);
    const double first_norm = first.norm();
    const Eigen::Vector2d major = first_norm > 0.0 ? Eigen::Vector2d(first / first_norm) : Eigen::Vector2d(1.0, 0.0);
    const Vec3 d1 = major.x() * b1 + major.y() * b2;
    const Vec3 d2 = direction.cross(d1);
    const Eigen::Vector2d alpha(std::sqrt(large), std::sqrt(std::max(0.0, small)));
    const Eigen::Vector2d z(d1.dot(q0), d2.dot(q0));
    const int found = point_ellipsoid_normals<2>(alpha, z, normals2, !misses);
    for (int i = 0; i < found; ++i) {
      if (consider(Vec3(normals2[i].x() * d1 + normals2[i].y() * d2))) return contact;
    }
  }

  if (!(best.value > 0.0)) return contact;
  if (!std::isfinite(best.value)) {  // lengths beyond the double range after scaling
    contact.status = ContactStatus::failed;
    return contact;
  }
  const Vec3& n = best.normal;
  const Vec3 stretched = s.cwiseProduct(n);
  const double stretched_norm = stretched.norm();
  // E's support along n (a point where E's axes underflowed after scaling).
  const Vec3 deepest_e = stretched_norm > 0.0 ? Vec3(s.cwiseProduct(stretched) / stretched_norm) : Vec3(Vec3::Zero());
  contact.status = ContactStatus::overlap;
  contact.depth = best.value * scale;
  contact.normal = re * n;
  // On the line through E's deepest point along n, P's deepest point lies depth back: the
  // point is the middle of the stretch inside both bodies, which for shallow contacts is midway
  // between the two deepest points; a deep needle or disc is thinner than the depth, so the
  // stretch is clipped to E's chord and P's.
  const double depth = best.value;
  const double chord_e = 2.0 / (stretched_norm * n.cwiseQuotient(s).squaredNorm());
  const Vec3 deepest_p = deepest_e - depth * n;
  double chord_p = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < face_count; ++f) {
    const double rate = face_normal[f].dot(n);
    if (rate > 0.0) chord_p = std::min(chord_p, (face_offset[f] - face_normal[f].dot(deepest_p)) / rate);
  }
  // Distances back from E's deepest point: E covers [0, chord_e], P covers [depth - chord_p, depth].
  const double near_end = std::max(0.0, depth - chord_p), far_end = std::min(chord_e, depth);
  const double back = near_end <= far_end && std::isfinite(near_end + far_end) ? 0.5 * (near_end + far_end) : 0.5 * depth;
  contact.point = pe.position + re * (deepest_e - back * n) * scale;
  if (!contact.point.allFinite()) contact.point = pe.position;
  return contact;
}

}  // namespace grainpack::detail
