// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// The bodies of a World: the particles of one shape type, and how one is added.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/detail/validate.hpp"
#include "grainpack/dem/rigid_body.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/pose.hpp"

namespace grainpack {

/// Particles of one shape type in structure-of-arrays form: hot state first (read every step),
/// then cold properties. World frame; `orientation` is body -> world, body origin at the centroid.
template <Shape S>
struct ParticleSet {
  using shape_type = S;

  std::vector<Vec3> position;                     ///< m
  std::vector<Eigen::Quaterniond> orientation;    ///< body -> world
  std::vector<Vec3> velocity;                     ///< m/s
  std::vector<Vec3> angular_velocity;             ///< rad/s, derived from angular_momentum
  std::vector<Vec3> angular_momentum;             ///< kg m^2/s, the integrated variable
  std::vector<Vec3> force;                        ///< N, of the last force evaluation
  std::vector<Vec3> torque;                       ///< N m, about the centroid

  std::vector<S> shape;
  std::vector<double> inverse_mass;               ///< 1/kg
  std::vector<Vec3> inverse_moments;              ///< 1 / principal moments, 1/(kg m^2)
  std::vector<Eigen::Quaterniond> principal_to_body;  ///< principal frame -> body frame
  std::vector<double> bounding_radius;            ///< m
  std::vector<double> contact_radius;             ///< volume-equivalent radius, m (Hertz R, rolling)
  std::vector<std::uint32_t> material;
  std::vector<std::size_t> id;                    ///< the id add() returned
  std::vector<std::uint32_t> tag;                 ///< the host's kind or class id, 0 by default

  std::size_t size() const { return position.size(); }
};

/// Appends `shape` at `pose` to `set` with the mass and inertia of `density`: its mass
/// properties, principal frame and radii are computed here once. Throws std::invalid_argument
/// unless the shape has a positive volume and bounding radius.
template <Shape S, class T>
void append_particle(ParticleSet<S>& set, T&& shape, const Pose& pose, const Vec3& velocity,
                     const Vec3& angular_velocity, std::uint32_t material, double density, std::size_t id,
                     std::uint32_t tag = 0) {
  constexpr const char* where = "World::add";
  const double volume = detail::require_positive(where, "shape volume", shape.volume());
  const double bounding = detail::require_positive(where, "shape bounding_radius", shape.bounding_radius());
  const PrincipalFrame frame = principal_frame(density * Mat3(shape.unit_density_inertia()));
  const Eigen::Quaterniond q = pose.orientation.normalized();
  const Vec3 inverse_moments = frame.moments.cwiseInverse();
  const Eigen::Quaterniond principal = q * frame.principal_to_body;
  set.position.push_back(pose.position);
  set.orientation.push_back(q);
  set.velocity.push_back(velocity);
  set.angular_velocity.push_back(angular_velocity);
  set.angular_momentum.push_back(angular_momentum_from_velocity(principal, angular_velocity, inverse_moments));
  set.force.push_back(Vec3::Zero());
  set.torque.push_back(Vec3::Zero());
  set.shape.push_back(std::forward<T>(shape));
  set.inverse_mass.push_back(1.0 / (density * volume));
  set.inverse_moments.push_back(inverse_moments);
  set.principal_to_body.push_back(frame.principal_to_body);
  set.bounding_radius.push_back(bounding);
  set.contact_radius.push_back(std::cbrt(3.0 * volume / (4.0 * std::numbers::pi)));
  set.material.push_back(material);
  set.id.push_back(id);
  set.tag.push_back(tag);
}

}  // namespace grainpack
