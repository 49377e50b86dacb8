// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"

// Rigid-body integration. Translation: velocity Verlet (kick-drift-kick). Rotation: the same
// kick-drift-kick on the world angular momentum L, with the torque-free drift done by the
// symplectic splitting of Dullweber, Leimkuhler & McLachlan 1997 (J. Chem. Phys. 107:5840), the
// scheme Miller et al. 2002 (J. Chem. Phys. 116:8649) call NO_SQUISH in quaternion form. Each
// sub-step is the exact flow of one term L_k^2 / (2 I_k) of the kinetic energy, a rotation about a
// principal axis, so the scheme is symplectic and time-reversible, keeps the world L exactly
// (every term is invariant under world rotations) and the quaternion unit up to rounding, and its
// energy error stays bounded, O(dt^2), with no drift. A Richardson or Euler-equation scheme
// conserves neither exactly.

namespace grainpack {

/// Principal moments of inertia and the rotation from the principal frame to the body frame:
/// I_body = R diag(moments) R^T with R = principal_to_body.
struct PrincipalFrame {
  Vec3 moments = Vec3::Ones();  ///< ascending, > 0
  Eigen::Quaterniond principal_to_body = Eigen::Quaterniond::Identity();
};

/// Diagonalises a symmetric positive definite inertia tensor (body frame) into a right-handed
/// principal frame. Throws std::invalid_argument if a moment is not finite and > 0.
inline PrincipalFrame principal_frame(const Mat3& inertia) {
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(0.5 * (inertia + inertia.transpose()));
  PrincipalFrame frame;
  frame.moments = solver.eigenvalues();
  for (int k = 0; k < 3; ++k) {
    detail::require_positive("principal_frame", "principal moment of inertia", frame.moments[k]);
  }
  Mat3 axes = solver.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);  // proper rotation
  frame.principal_to_body = Eigen::Quaterniond(axes).normalized();
  return frame;
}

namespace detail {

/// Pulls a quaternion that is unit up to rounding back to |q| = 1 by one Newton step on
/// |q|^2 = 1 (no square root; the error squares).
inline void renormalize(Eigen::Quaterniond& q) { q.coeffs() *= 0.5 * (3.0 - q.squaredNorm()); }

/// sin and cos of x; for |x| < 0.01 (every DEM rotation step) by their Taylor series to x^7 and
/// x^8, exact to rounding (next terms < 3e-21) and several times cheaper than libm's sincos.
inline void sin_cos(double x, double& s, double& c) {
  if (std::abs(x) < 0.01) {
    const double x2 = x * x;
    s = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0)));
    c = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0)));
  } else {
    s = std::sin(x);
    c = std::cos(x);
  }
}

/// Exact flow of L_k^2/(2 I_k) for a time h: the body turns by theta = L_k h / I_k about principal
/// axis k, so the principal components of the (fixed) world L turn by -theta.
inline void rotate_about_principal_axis(int axis, double theta, Eigen::Quaterniond& orientation,
                                        Vec3& momentum_principal) {
  double sh, ch;  // of the half angle; the full angle's follow by the double-angle formulas
  sin_cos(0.5 * theta, sh, ch);
  const double c = ch * ch - sh * sh, s = 2.0 * sh * ch;
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  const double li = momentum_principal[i], lj = momentum_principal[j];
  momentum_principal[i] = c * li + s * lj;
  momentum_principal[j] = -s * li + c * lj;
  Eigen::Quaterniond turn(ch, 0.0, 0.0, 0.0);
  turn.vec()[axis] = sh;
  orientation = orientation * turn;
}

/// rotate_free for an isotropic body (any frame principal): the turn by angle |L| dt / I about
/// L, exactly. The series' divisions by constants are written as products with their
/// reciprocals (a compiler may not do that by itself): World calls this for every sphere every
/// step.
inline void rotate_isotropic(Eigen::Quaterniond& orientation, const Vec3& angular_momentum,
                             double inverse_moment, double time_step) {
  const Vec3 turn = angular_momentum * (inverse_moment * time_step);
  const double angle2 = turn.squaredNorm();
  if (!(angle2 > 0.0)) return;
  double ch, sh_over_angle;  // cos(angle/2) and sin(angle/2)/angle
  if (angle2 < 1e-4) {       // Taylor series in the squared half angle, next terms < 1e-21
    const double h2 = 0.25 * angle2;
    ch = 1.0 - h2 * 0.5 * (1.0 - h2 * (1.0 / 12.0) * (1.0 - h2 * (1.0 / 30.0) * (1.0 - h2 * (1.0 / 56.0))));
    sh_over_angle = 0.5 * (1.0 - h2 * (1.0 / 6.0) * (1.0 - h2 * (1.0 / 20.0) * (1.0 - h2 * (1.0 / 42.0))));
  } else {
    const double angle = std::sqrt(angle2);
    ch = std::cos(0.5 * angle);
    sh_over_angle = std::sin(0.5 * angle) / angle;
  }
  const Vec3 axis = turn * sh_over_angle;
  orientation = Eigen::Quaterniond(ch, axis.x(), axis.y(), axis.z()) * orientation;
  renormalize(orientation);
}

}  // namespace detail

/// True when the three moments agree to 1e-12: then omega = L / I in any frame.
inline bool is_isotropic(const Vec3& inverse_moments) {
  const double lo = inverse_moments.minCoeff(), hi = inverse_moments.maxCoeff();
  return hi - lo <= 1e-12 * hi;
}

/// Advances the orientation (principal frame -> world) of a torque-free body with world angular
/// momentum L over `time_step`. Splitting 3(h/2) 2(h/2) 1(h) 2(h/2) 3(h/2) (second order); an
/// isotropic body turns exactly about L in one rotation.
inline void rotate_free(Eigen::Quaterniond& orientation, const Vec3& angular_momentum,
                        const Vec3& inverse_moments, double time_step) {
  if (is_isotropic(inverse_moments)) {  // sphere-like: omega = L / I in any frame
    detail::rotate_isotropic(orientation, angular_momentum, inverse_moments[0], time_step);
    return;
  } else {
    Vec3 momentum = orientation.conjugate() * angular_momentum;
    const double h = 0.5 * time_step;
    detail::rotate_about_principal_axis(2, momentum[2] * inverse_moments[2] * h, orientation, momentum);
    detail::rotate_about_principal_axis(1, momentum[1] * inverse_moments[1] * h, orientation, momentum);
    detail::rotate_about_principal_axis(0, momentum[0] * inverse_moments[0] * time_step, orientation, momentum);
    detail::rotate_about_principal_axis(1, momentum[1] * inverse_moments[1] * h, orientation, momentum);
    detail::rotate_about_principal_axis(2, momentum[2] * inverse_moments[2] * h, orientation, momentum);
  }
  detail::renormalize(orientation);
}

/// World angular velocity omega = Q diag(1/I) Q^T L.
inline Vec3 angular_velocity_from_momentum(const Eigen::Quaterniond& orientation,
                                           const Vec3& angular_momentum,
                                           const Vec3& inverse_moments) {
  if (is_isotropic(inverse_moments)) return angular_momentum * inverse_moments[0];
  return orientation * (inverse_moments.cwiseProduct(orientation.conjugate() * angular_momentum));
}

/// World angular momentum L = Q diag(I) Q^T omega.
inline Vec3 angular_momentum_from_velocity(const Eigen::Quaterniond& orientation,
                                           const Vec3& angular_velocity,
                                           const Vec3& inverse_moments) {
  return orientation * ((orientation.conjugate() * angular_velocity).cwiseQuotient(inverse_moments));
}

/// A single rigid body, integrated by the functions above (the World keeps the same quantities in
/// structure-of-arrays form). All vectors in the world frame; `orientation` is principal -> world.
struct RigidBody {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_momentum = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double inverse_mass = 1.0;
  Vec3 inverse_moments = Vec3::Ones();

  Vec3 angular_velocity() const {
    return angular_velocity_from_momentum(orientation, angular_momentum, inverse_moments);
  }
  /// Translational plus rotational kinetic energy, 1/2 m v^2 + 1/2 L . omega.
  double kinetic_energy() const {
    return 0.5 * velocity.squaredNorm() / inverse_mass +
           0.5 * angular_momentum.dot(angular_velocity());
  }
  /// Half kick: v += F h / m, L += T h.
  void kick(const Vec3& force, const Vec3& torque, double h) {
    velocity += force * (inverse_mass * h);
    angular_momentum += torque * h;
  }
  /// Drift: x += v dt and the torque-free rotation over dt.
  void drift(double time_step) {
    position += velocity * time_step;
    rotate_free(orientation, angular_momentum, inverse_moments, time_step);
  }
};

}  // namespace grainpack
