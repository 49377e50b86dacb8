// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Exact contact of two ellipsoids (a sphere counts as one): the global minimum of the support
// function of their Minkowski difference over the unit sphere.
//
// For D = A - B, f(u) = h_A(u) + h_B(-u) = (p_A - p_B) . u + |S_A R_A' u| + |S_B R_B' u|,
// S = diag(a, b, c) (support function of an ellipsoid, evaluated in the body frame so that a
// thin axis stays exact). The penetration depth is min f over |u| = 1 when positive, and
// min f < 0 proves separation (u is then a separating axis). f is smooth, so Riemannian Newton
// on the sphere converges quadratically to a local minimum. A local minimum no deeper than
// rho_A + rho_B (rho = the smallest radius of curvature) is the global one (Blaschke's rolling
// theorem, see ellipsoid_pair_certified): the common shallow contact stops there. Deeper or thin
// pairs take the lowest of Newton minima from 15 starts (narrowphase_findings.md: a single
// start failed on stacked flat ellipsoids and on coincident centres). Pairs are evaluated in a
// canonical order, so swapping A and B gives the same depth bits and the negated normal.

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

/// One posed ellipsoid: h(u) = p . u + |S R' u|, S = diag(semi-axes), R its rotation. The
/// factored form keeps a thin axis exact: R S^2 R' rounds a 1e-62 axis to about 1e-8.
struct EllipsoidForm {
  Mat3 rotation;             // columns: world directions of the body axes
  Vec3 semi_axes;
  Vec3 position;
  double curvature = 0.0;    // smallest radius of curvature of the surface: c^2 / a, a >= b >= c
  int shortest = 2;          // index of the smallest semi-axis
};

inline EllipsoidForm ellipsoid_form(const Vec3& semi_axes, const Mat3& rotation,
                                    const Vec3& position) {
  EllipsoidForm form;
  form.rotation = rotation;
  form.semi_axes = semi_axes;
  form.position = position;
  const double largest = semi_axes.maxCoeff();
  const double smallest = semi_axes.minCoeff(&form.shortest);
  // Written c * (c / a): no underflow of c^2 for tiny bodies. Radii of curvature of an ellipsoid
  // lie in [c^2/a, a^2/c] (at the ends of its longest and shortest axis).
  if (largest > 0.0 && smallest >= 0.0) form.curvature = smallest * (smallest / largest);
  return form;
}

/// f(u) = d . u + h_A(u) + h_B(u), each h(u) = |S R' u| evaluated in the body frame.
struct EllipsoidPairFunction {
  const EllipsoidForm* a;
  const EllipsoidForm* b;
  Vec3 d;  // p_A - p_B

  double value(const Vec3& u) const {
    return d.dot(u) + a->semi_axes.cwiseProduct(a->rotation.transpose() * u).norm() +
           b->semi_axes.cwiseProduct(b->rotation.transpose() * u).norm();
  }
  /// Value, tangent gradient (g1, g2) and Riemannian Hessian in the orthonormal tangent basis
  /// (e1, e2) at u. Per body, with M = S R' and w = M u: grad h = M'w / h and the Euclidean
  /// Hessian is M'(I - w w'/h^2) M / h; projecting w out of the tangent images keeps it
  /// positive semidefinite to rounding. On the sphere the Riemannian Hessian is P H P - f P,
  /// since u . grad f = f (f is positively homogeneous of degree 1). A body whose axes
  /// underflow (h = 0) is a point: it adds nothing.
  double tangent_model(const Vec3& u, const Vec3& e1, const Vec3& e2, double& g1, double& g2,
                       double& h11, double& h12, double& h22) const {
    double value = d.dot(u);
    g1 = d.dot(e1);
    g2 = d.dot(e2);
    h11 = h12 = h22 = 0.0;
    for (const EllipsoidForm* e : {a, b}) {
      const Mat3 rt = e->rotation.transpose();
      const Vec3 w = e->semi_axes.cwiseProduct(rt * u);
      const double h = w.norm();
      if (!(h > 0.0)) continue;
      const Vec3 w1 = e->semi_axes.cwiseProduct(rt * e1);
      const Vec3 w2 = e->semi_axes.cwiseProduct(rt * e2);
      const Vec3 n = w / h;
      const double c1 = n.dot(w1), c2 = n.dot(w2);
      const Vec3 b1 = w1 - c1 * n, b2 = w2 - c2 * n;
      value += h;
      g1 += c1;
      g2 += c2;
      h11 += b1.squaredNorm() / h;
      h12 += b1.dot(b2) / h;
      h22 += b2.squaredNorm() / h;
    }
    h11 -= value;
    h22 -= value;
    return value;
  }
};

/// Orthonormal tangent basis (e1, e2) at unit v.
inline void ellipsoid_pair_basis(const Vec3& v, Vec3& e1, Vec3& e2) {
  const Vec3 helper = std::abs(v.x()) < 0.57 ? Vec3::UnitX() : Vec3::UnitY();
  e1 = v.cross(helper).normalized();
  e2 = v.cross(e1);
}

/// Riemannian Newton minimisation of f over the unit sphere from unit u; returns min value and
/// leaves the minimiser in u. Steps that do not decrease f are halved (line search), an
/// indefinite Hessian is shifted to positive definite, so f decreases monotonically. A
/// stationary point is accepted only where the Riemannian Hessian is positive semidefinite to
/// rounding; at a saddle or maximum (e.g. the axis start of a concentric pair, where the
/// gradient vanishes by symmetry) it steps along the most negative curvature and goes on.
/// It stops at the first negative value (a separating axis).
inline double ellipsoid_pair_newton(const EllipsoidPairFunction& f, Vec3& u, double scale,
                                    int max_iterations, bool& converged) {
  converged = false;
  Vec3 e1, e2;
  ellipsoid_pair_basis(u, e1, e2);
  double g1, g2, h11, h12, h22;
  double value = f.tangent_model(u, e1, e2, g1, g2, h11, h12, h22);
  bool stationary = false;
  const auto accept = [&](const Vec3& trial, const Vec3& t1, const Vec3& t2, double q1, double q2,
                          double q11, double q12, double q22, double trial_value) {
    u = trial;
    e1 = t1;
    e2 = t2;
    g1 = q1;
    g2 = q2;
    h11 = q11;
    h12 = q12;
    h22 = q22;
    value = trial_value;
  };
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    if (!std::isfinite(value)) return value;
    const double mean = 0.5 * (h11 + h22);
    const double radius = std::sqrt(0.25 * (h11 - h22) * (h11 - h22) + h12 * h12);
    const double smallest = mean - radius;
    if (stationary || std::sqrt(g1 * g1 + g2 * g2) <= 1e-15 * scale) {
      // Rounding of the Hessian entries is ~1e-16 of their size (curvatures and f).
      const double tolerance = 1e-12 * (std::abs(mean) + radius + std::abs(value));
      if (smallest >= -tolerance) {
        converged = true;
        return value;
      }
      // Negative curvature: eigenvector of the smallest eigenvalue, oriented downhill.
      double v1 = h12, v2 = smallest - h11;
      if (std::abs(smallest - h22) + std::abs(h12) > std::abs(v1) + std::abs(v2)) {
        v1 = smallest - h22;
        v2 = h12;
      }
      Vec3 direction = v1 * e1 + v2 * e2;
      if (!(direction.squaredNorm() > 0.0)) direction = e1;
      direction.normalize();
      if (direction.dot(g1 * e1 + g2 * e2) > 0.0) direction = -direction;
      bool escaped = false;
      for (double step = 1.0; step > 1e-12; step *= 0.5) {
        const Vec3 trial = (u + step * direction).normalized();
        Vec3 t1, t2;
        ellipsoid_pair_basis(trial, t1, t2);
        double q1, q2, q11, q12, q22;
        const double trial_value = f.tangent_model(trial, t1, t2, q1, q2, q11, q12, q22);
        if (trial_value < value) {
          accept(trial, t1, t2, q1, q2, q11, q12, q22, trial_value);
          escaped = true;
          break;
        }
      }
      if (!escaped) {  // no descent in double precision: flat to rounding, a minimum
        converged = true;
        return value;
      }
      stationary = false;
      continue;
    }
    // Shift to positive definite if needed (smallest eigenvalue of the 2x2 block).
    const double floor = 1e-3 * std::max(std::abs(mean) + radius, 1e-300);
    double k11 = h11, k22 = h22;
    if (smallest < floor) {
      k11 += floor - smallest;
      k22 += floor - smallest;
    }
    const double det = k11 * k22 - h12 * h12;
    const double s1 = -(k22 * g1 - h12 * g2) / det;
    const double s2 = -(k11 * g2 - h12 * g1) / det;
    if (!std::isfinite(s1) || !std::isfinite(s2)) return value;
    double step = 1.0;
    bool moved = false;
    for (int halving = 0; halving < 40; ++halving) {
      const Vec3 trial = (u + step * (s1 * e1 + s2 * e2)).normalized();
      Vec3 t1, t2;
      ellipsoid_pair_basis(trial, t1, t2);
      double q1, q2, q11, q12, q22;
      const double trial_value = f.tangent_model(trial, t1, t2, q1, q2, q11, q12, q22);
      if (trial_value <= value) {
        const double step_length = step * std::sqrt(s1 * s1 + s2 * s2);
        accept(trial, t1, t2, q1, q2, q11, q12, q22, trial_value);
        moved = true;
        // A separating axis proves separation: all the callers need (they stop there too).
        if (value < 0.0) {
          converged = true;
          return value;
        }
        // Quadratic convergence: after a step this small the minimiser is exact to rounding.
        if (step_length < 1e-8) stationary = true;
        break;
      }
      step *= 0.5;
    }
    if (!moved) stationary = true;  // no descent left in double precision
  }
  return value;
}

/// Result of the ellipsoid-pair minimisation, world frame.
struct EllipsoidPairResult {
  double value = 0.0;         // min f: depth if > 0, minus a lower bound of the gap if < 0
  Vec3 normal = Vec3::UnitX();
  bool converged = true;
  bool certified = false;     // proven global by ellipsoid_pair_certified
};

/// Whether a local minimum of f with value m is the global one: m <= rho_A + rho_B.
///
/// Why: h_D = h_A + h_B up to a linear term, so the radius-of-curvature tensors (the Hessians
/// of h at unit u, restricted to the tangent plane) add, and each body's is >= rho I; so
/// h_L = h_D - R|u|, R = rho_A + rho_B, is convex (its Hessian is that sum minus R(I - uu'),
/// >= 0): D = L + R Ball for a convex L, i.e. a ball of radius R rolls freely inside D
/// (Blaschke's rolling theorem, W. Blaschke, Kreis und Kugel, 1916; R. Schneider, Convex
/// Bodies, sec. 3.2). At a local
/// minimum u0 with h_D(u0) <= R, h_L(u0) <= 0. If some u1 had h_L(u1) < h_L(u0) <= 0, then on
/// the chord v = (1-t) u0 + t u1 (|v| <= 1, not through 0 as h_L(-u0) >= -h_L(u0) >= 0)
/// convexity gives h_L(v) < h_L(u0) <= 0, so h_L(v / |v|) = h_L(v) / |v| <= h_L(v) < h_L(u0)
/// arbitrarily close to u0: not a local minimum. So u0 minimises h_L, hence h_D = h_L + R, on
/// the sphere. (Also: the Riemannian Hessian K - m I >= (R - m) I there, so every stationary
/// point with m < R is a strict local minimum.)
/// The argument needs a true local minimum: Newton also stops where no descent is left in double
/// precision, which on a disc flat to rounding can be a point on its rim's kink with a steep
/// gradient (seen: 0.0101 reported for a touching pair). So the tangent gradient at u must
/// vanish to 1e-9 of the pair size as well.
inline bool ellipsoid_pair_certified(const EllipsoidForm& a, const EllipsoidForm& b, double value,
                                     const EllipsoidPairFunction& f, const Vec3& u, double scale) {
  // Margin for rounding of f (~1e-16 of the sizes): a near-tie goes to the multi-start path.
  if (!(value <= (a.curvature + b.curvature) * (1.0 - 1e-12))) return false;
  Vec3 e1, e2;
  ellipsoid_pair_basis(u, e1, e2);
  double g1, g2, h11, h12, h22;
  f.tangent_model(u, e1, e2, g1, g2, h11, h12, h22);
  return std::sqrt(g1 * g1 + g2 * g2) <= 1e-9 * scale;
}

/// Deterministic order of two forms (position, then semi-axes, then rotation, lexicographic).
inline bool ellipsoid_form_less(const EllipsoidForm& a, const EllipsoidForm& b) {
  for (int i = 0; i < 3; ++i) {
    if (a.position[i] != b.position[i]) return a.position[i] < b.position[i];
  }
  for (int i = 0; i < 3; ++i) {
    if (a.semi_axes[i] != b.semi_axes[i]) return a.semi_axes[i] < b.semi_axes[i];
  }
  for (int i = 0; i < 9; ++i) {
    if (a.rotation.data()[i] != b.rotation.data()[i]) return a.rotation.data()[i] < b.rotation.data()[i];
  }
  return false;
}

/// Global minimum of f over the unit sphere for the forms in the given order: Newton from the
/// centre line, certified at once when shallow (the common DEM contact); otherwise the lowest
/// converged Newton minimum from the +-principal axes of both bodies and the +-cross product of
/// their shortest axes (thin bodies have narrow valleys along those), lowest start first.
// Flattened: at -O2 g++ calls Eigen's small products out of line in Newton's loop; inlining
// keeps every operation, so the same bits.
[[gnu::flatten]] inline EllipsoidPairResult ellipsoid_pair_minimum_ordered(const EllipsoidForm& a,
                                                                           const EllipsoidForm& b,
                                                                           double scale) {
  EllipsoidPairResult result;
  const EllipsoidPairFunction f{&a, &b, a.position - b.position};
  const Vec3 line = b.position - a.position;
  const double line_length = line.norm();
  Vec3 u = line_length > 1e-12 * scale ? Vec3(line / line_length) : Vec3(a.rotation.col(0));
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
  if (best < 0.0 || (converged && ellipsoid_pair_certified(a, b, best, f, best_u, scale))) {
    result.value = best;
    result.normal = best_u;
    result.converged = converged;
    result.certified = best >= 0.0;
    return result;
  }
  // Uncertified (deep or thin): more starts, each converged minimum kept, the lowest wins.
  constexpr int count = 14;
  std::array<Vec3, count> starts;
  for (int i = 0; i < 3; ++i) {
    starts[static_cast<std::size_t>(2 * i)] = a.rotation.col(i);
    starts[static_cast<std::size_t>(2 * i + 1)] = -a.rotation.col(i);
    starts[static_cast<std::size_t>(6 + 2 * i)] = b.rotation.col(i);
    starts[static_cast<std::size_t>(7 + 2 * i)] = -b.rotation.col(i);
  }
  Vec3 cross = a.rotation.col(a.shortest).cross(b.rotation.col(b.shortest));
  const double cross_norm = cross.norm();
  cross = cross_norm > 1e-8 ? Vec3(cross / cross_norm) : Vec3(a.rotation.col((a.shortest + 1) % 3));
  starts[12] = cross;
  starts[13] = -cross;
  std::array<double, count> values;
  std::array<int, count> order;
  for (int i = 0; i < count; ++i) {
    const double value = f.value(starts[static_cast<std::size_t>(i)]);
    // NaN sorts last (as +inf): the comparison below must stay a strict weak order.
    values[static_cast<std::size_t>(i)] = std::isnan(value) ? std::numeric_limits<double>::infinity() : value;
    order[static_cast<std::size_t>(i)] = i;
  }
  std::sort(order.begin(), order.end(), [&values](int x, int y) {
    return values[static_cast<std::size_t>(x)] < values[static_cast<std::size_t>(y)] ||
           (values[static_cast<std::size_t>(x)] == values[static_cast<std::size_t>(y)] && x < y);
  });
  if (values[static_cast<std::size_t>(order[0])] < 0.0) {
    result.value = values[static_cast<std::size_t>(order[0])];
    result.normal = starts[static_cast<std::size_t>(order[0])];
    return result;
  }
  std::array<Vec3, count + 1> minima;
  int found = 0;
  if (converged) minima[static_cast<std::size_t>(found++)] = best_u;
  for (const int i : order) {
    Vec3 v = starts[static_cast<std::size_t>(i)];
    // A start within 1e-3 rad of a minimum already found is in its basin.
    bool known = false;
    for (int k = 0; k < found; ++k) known = known || v.dot(minima[static_cast<std::size_t>(k)]) > 1.0 - 5e-7;
    if (known) continue;
    const double value = ellipsoid_pair_newton(f, v, scale, 100, converged);
    if (converged) minima[static_cast<std::size_t>(found++)] = v;
    // The lowest value wins; a converged minimum beats an unconverged one of equal value.
    if (value < best || (value == best && converged && !best_converged)) {
      best = value;
      best_u = v;
      best_converged = converged;
    }
    if (best < 0.0) break;  // a separating axis
    if (best_converged && ellipsoid_pair_certified(a, b, best, f, best_u, scale)) {
      result.certified = true;
      break;
    }
  }
  result.value = best;
  result.normal = best_u;
  result.converged = best_converged;
  return result;
}

/// Global minimum of f over the unit sphere, symmetric in argument order: the pair is evaluated
/// in canonical order (ellipsoid_form_less), so swapping A and B gives the same value bits and
/// the negated normal.
inline EllipsoidPairResult ellipsoid_pair_minimum(const EllipsoidForm& a, const EllipsoidForm& b,
                                                  double scale) {
  if (!ellipsoid_form_less(b, a)) return ellipsoid_pair_minimum_ordered(a, b, scale);
  EllipsoidPairResult result = ellipsoid_pair_minimum_ordered(b, a, scale);
  result.normal = -result.normal;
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
  // Deepest points: the support points of A along n and of B along -n, R S^2 R' n / h, again in
  // the body frame. (A body whose axes underflow is a point at its centre.)
  // S w / |w| for w = S R' n, with w scaled to order 1 first: S w overflows for semi-axes
  // beyond 1e154 (seen: an axis of 1.7e300 gave a NaN point).
  const auto support_offset = [](const EllipsoidForm& e, const Vec3& direction) {
    const Vec3 w = e.semi_axes.cwiseProduct(e.rotation.transpose() * direction);
    const double largest = w.cwiseAbs().maxCoeff();
    if (!(largest > 0.0) || !std::isfinite(largest)) return Vec3(Vec3::Zero());
    return Vec3(e.rotation * e.semi_axes.cwiseProduct(Vec3(w / largest).normalized()));
  };
  const Vec3 deepest_a = a.position + support_offset(a, n);
  const Vec3 deepest_b = b.position - support_offset(b, n);
  // The midpoint is symmetric in its arguments (0.5 (x + y)), so the point is too.
  contact.point = midpoint(deepest_a, deepest_b);
  if (!contact.point.allFinite()) contact.point = midpoint(a.position, b.position);
  return contact;
}

}  // namespace detail

}  // namespace grainpack
