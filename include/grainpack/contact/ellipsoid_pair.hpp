// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Exact contact of two ellipsoids (a sphere counts as one) by Newton's method on the support
// function of their Minkowski difference over the unit sphere.
//
// For D = A - B, f(u) = h_A(u) + h_B(-u) = (p_A - p_B) . u + sqrt(u'Q_A u) + sqrt(u'Q_B u),
// Q = R diag(a^2, b^2, c^2) R' (support function of an ellipsoid). The penetration depth is
// min f over |u| = 1 when positive, and min f < 0 proves separation (u is then a separating
// axis). f is smooth, so Riemannian Newton on the sphere converges quadratically to a local
// minimum; several starts (centre line, then the principal axes of both bodies) guard against
// the other local minima of deep or flat configurations (narrowphase_findings.md: a single
// start failed on stacked flat ellipsoids and on coincident centres).

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <concepts>
#include <limits>

#include "grainpack/contact/contact.hpp"
#include "grainpack/shapes/concepts.hpp"

namespace grainpack {

namespace detail {

/// A shape that exposes semi-axes (a, b, c) along its body x, y, z: an ellipsoid.
template <class S>
concept EllipsoidLike = Shape<S> && requires(const S& s) {
  { s.semi_axes() } -> std::convertible_to<Vec3>;
};

/// One posed ellipsoid as a quadratic form: h(u) = p . u + sqrt(u' Q u).
struct EllipsoidForm {
  Mat3 q;
  Vec3 position;
  std::array<Vec3, 3> axes;  // world directions of the body axes
};

inline EllipsoidForm ellipsoid_form(const Vec3& semi_axes, const Mat3& rotation,
                                    const Vec3& position) {
  EllipsoidForm form;
  form.q = rotation * semi_axes.cwiseProduct(semi_axes).asDiagonal() * rotation.transpose();
  form.position = position;
  for (int i = 0; i < 3; ++i) form.axes[static_cast<std::size_t>(i)] = rotation.col(i);
  return form;
}

/// Value, gradient and Hessian of f(u) = d . u + sqrt(u'Q_A u) + sqrt(u'Q_B u) in R^3.
struct EllipsoidPairFunction {
  Mat3 qa, qb;
  Vec3 d;  // p_A - p_B

  double value(const Vec3& u) const {
    return d.dot(u) + std::sqrt(u.dot(qa * u)) + std::sqrt(u.dot(qb * u));
  }
  double value_gradient_hessian(const Vec3& u, Vec3& gradient, Mat3& hessian) const {
    gradient = d;
    hessian.setZero();
    double value = d.dot(u);
    // Per body: h = sqrt(u'Qu), grad = Qu / h, Hessian = (Q - grad grad') / h; written without
    // h^3, which under- or overflows for semi-axes beyond 1e+-103. A body whose form underflows
    // to zero (semi-axes below 1e-154) is a point: it adds nothing.
    for (const Mat3* q : {&qa, &qb}) {
      const Vec3 qu = *q * u;
      const double h = std::sqrt(u.dot(qu));
      if (!(h > 0.0)) continue;
      const Vec3 g = qu / h;
      gradient += g;
      hessian += (*q - g * g.transpose()) / h;
      value += h;
    }
    return value;
  }
};

/// Riemannian Newton minimisation of f over the unit sphere from unit u; returns min value and
/// leaves the minimiser in u. Steps that do not decrease f are halved (line search), an
/// indefinite Hessian is shifted to positive definite, so f decreases monotonically.
inline double ellipsoid_pair_newton(const EllipsoidPairFunction& f, Vec3& u, double scale,
                                    int max_iterations, bool& converged) {
  converged = false;
  Vec3 g;
  Mat3 h;
  double value = f.value_gradient_hessian(u, g, h);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    // Orthonormal tangent basis at u.
    const Vec3 helper = std::abs(u.x()) < 0.57 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 e1 = u.cross(helper).normalized();
    const Vec3 e2 = u.cross(e1);
    const double g1 = e1.dot(g), g2 = e2.dot(g);
    if (std::sqrt(g1 * g1 + g2 * g2) <= 1e-15 * scale) {
      converged = true;
      return value;
    }
    // Riemannian Hessian on the sphere: P H P - (u . grad f) P, and u . grad f = f (degree 1).
    const Vec3 he1 = h * e1, he2 = h * e2;
    double h11 = e1.dot(he1) - value, h12 = e1.dot(he2), h22 = e2.dot(he2) - value;
    // Shift to positive definite if needed (smallest eigenvalue of the 2x2 block).
    const double mean = 0.5 * (h11 + h22);
    const double radius = std::sqrt(0.25 * (h11 - h22) * (h11 - h22) + h12 * h12);
    const double smallest = mean - radius;
    const double floor = 1e-3 * std::max(std::abs(mean) + radius, 1e-300);
    if (smallest < floor) {
      h11 += floor - smallest;
      h22 += floor - smallest;
    }
    const double det = h11 * h22 - h12 * h12;
    const double s1 = -(h22 * g1 - h12 * g2) / det;
    const double s2 = -(h11 * g2 - h12 * g1) / det;
    double step = 1.0;
    bool moved = false;
    for (int halving = 0; halving < 40; ++halving) {
      Vec3 trial = u + step * (s1 * e1 + s2 * e2);
      trial.normalize();
      Vec3 g_trial;
      Mat3 h_trial;
      const double trial_value = f.value_gradient_hessian(trial, g_trial, h_trial);
      if (trial_value <= value) {
        const double step_length = step * std::sqrt(s1 * s1 + s2 * s2);
        u = trial;
        g = g_trial;
        h = h_trial;
        value = trial_value;
        moved = true;
        // Quadratic convergence: after a step this small the minimiser is exact to rounding.
        if (step_length < 1e-8) {
          converged = true;
          return value;
        }
        break;
      }
      step *= 0.5;
    }
    if (!moved) {  // no descent left in double precision: a minimum to rounding
      converged = true;
      return value;
    }
  }
  return value;
}

/// Result of the ellipsoid-pair minimisation, world frame.
struct EllipsoidPairResult {
  double value = 0.0;         // min f: depth if > 0, minus a lower bound of the gap if < 0
  Vec3 normal = Vec3::UnitX();
  bool converged = true;
};

/// Global minimum of f over the unit sphere by Newton from the centre line, then from the best
/// of the 12 principal directions (+-axes of A and B) if it is not in the same basin.
inline EllipsoidPairResult ellipsoid_pair_minimum(const EllipsoidForm& a, const EllipsoidForm& b,
                                                  double scale) {
  EllipsoidPairResult result;
  const EllipsoidPairFunction f{a.q, b.q, a.position - b.position};
  const Vec3 line = b.position - a.position;
  const double line_length = line.norm();
  Vec3 u = line_length > 1e-12 * scale ? Vec3(line / line_length) : Vec3(a.axes[0]);
  // A separating axis on the centre line: the common exit for separated pairs.
  const double first = f.value(u);
  if (first < 0.0) {
    result.value = first;
    result.normal = u;
    return result;
  }
  bool converged = false;
  double best = ellipsoid_pair_newton(f, u, scale, 50, converged);
  Vec3 best_u = u;
  bool best_converged = converged;
  if (best < 0.0) {
    result.value = best;
    result.normal = best_u;
    return result;
  }
  // Second start: the lowest principal direction of either body, unless it lies in the basin
  // already found (within 1e-3 rad of the minimiser).
  Vec3 candidates[12];
  for (int i = 0; i < 3; ++i) {
    candidates[2 * i] = a.axes[static_cast<std::size_t>(i)];
    candidates[2 * i + 1] = -a.axes[static_cast<std::size_t>(i)];
    candidates[6 + 2 * i] = b.axes[static_cast<std::size_t>(i)];
    candidates[6 + 2 * i + 1] = -b.axes[static_cast<std::size_t>(i)];
  }
  double lowest = std::numeric_limits<double>::infinity();
  int chosen = -1;
  for (int i = 0; i < 12; ++i) {
    if (candidates[i].dot(best_u) > 1.0 - 5e-7) continue;
    const double value = f.value(candidates[i]);
    if (value < lowest) {
      lowest = value;
      chosen = i;
    }
  }
  if (chosen >= 0) {
    Vec3 v = candidates[chosen];
    const double second = ellipsoid_pair_newton(f, v, scale, 50, converged);
    if (second < best) {
      best = second;
      best_u = v;
      best_converged = converged;
    }
  }
  result.value = best;
  result.normal = best_u;
  result.converged = best_converged;
  return result;
}

/// Contact of two posed ellipsoids given as forms; `scale` is the pair length (r_A + r_B).
inline Contact ellipsoid_pair_contact(const EllipsoidForm& a, const EllipsoidForm& b,
                                      double scale) {
  Contact contact;
  const EllipsoidPairResult minimum = ellipsoid_pair_minimum(a, b, scale);
  if (!std::isfinite(minimum.value) || !minimum.normal.allFinite()) {
    contact.status = ContactStatus::failed;
    return contact;
  }
  if (!(minimum.value > 0.0)) return contact;
  const Vec3& n = minimum.normal;
  contact.status = minimum.converged ? ContactStatus::overlap : ContactStatus::failed;
  contact.depth = minimum.value;
  contact.normal = n;
  // Deepest points: the support points of A along n and of B along -n.
  // (A body whose form underflowed to zero is a point at its centre.)
  const auto support_offset = [&n](const Mat3& q) {
    const Vec3 qn = q * n;
    const double h = std::sqrt(n.dot(qn));
    return h > 0.0 ? Vec3(qn / h) : Vec3(Vec3::Zero());
  };
  const Vec3 deepest_a = a.position + support_offset(a.q);
  const Vec3 deepest_b = b.position - support_offset(b.q);
  contact.point = midpoint(deepest_a, deepest_b);
  return contact;
}

}  // namespace detail

}  // namespace grainpack
