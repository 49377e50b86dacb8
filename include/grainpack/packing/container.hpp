// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/analysis/section.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/dem/walls.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/periodic_domain.hpp"
#include "grainpack/shapes/pose.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace grainpack {

/// An axis-aligned box container. Along a periodic axis the box is one period of the World's
/// domain (no walls); along the others it has walls, except an open top (upper z) if asked.
struct Container {
  Vec3 lower = Vec3::Zero();
  Vec3 upper = Vec3::Ones();
  std::array<bool, 3> periodic{false, false, false};
  bool open_top = false;  ///< no wall at upper z (a poured bed); not with a periodic z

  Vec3 extent() const { return upper - lower; }
  double volume() const { return extent().prod(); }
  Vec3 centre() const { return 0.5 * (lower + upper); }
};

/// Throws std::invalid_argument unless lower < upper (finite) and open_top is not combined with
/// a periodic z.
inline void validate(const Container& c, const char* where = "Container") {
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(c.lower[a]) && std::isfinite(c.upper[a]) && c.lower[a] < c.upper[a])) {
      detail::throw_invalid(where, "container upper - lower along axis " + std::to_string(a),
                            c.upper[a] - c.lower[a], "finite and > 0");
    }
  }
  if (c.open_top && c.periodic[2]) {
    detail::throw_invalid(where, "open_top with a periodic z axis; allowed: one or the other");
  }
}

/// The broadphase domain a World needs for `container`: set it as WorldDef::domain.
inline PeriodicDomain periodic_domain(const Container& container) {
  validate(container, "periodic_domain");
  return PeriodicDomain{container.lower, container.upper, container.periodic};
}

/// `def` with its domain set to the container's periodic axes.
inline WorldDef with_container(WorldDef def, const Container& container) {
  def.domain = periodic_domain(container);
  return def;
}

/// The container's walls (non-periodic axes; no top if open_top), in box_walls order.
inline std::vector<Wall> container_walls(const Container& container, std::uint32_t material = 0) {
  validate(container, "container_walls");
  BoxOpenings openings;
  for (int a = 0; a < 3; ++a) openings.lower[a] = openings.upper[a] = container.periodic[a];
  openings.upper[2] = openings.upper[2] || container.open_top;
  return box_walls(container.lower, container.upper, openings, material);
}

namespace detail {

/// Calls f(particle_set) for each shape type of the world.
template <Shape... Ws, class F>
void for_each_particle_set(const World<Ws...>& world, F&& f) {
  (f(world.template particles<Ws>()), ...);
}

/// Throws unless the World's periodic axes and periods are the container's.
template <Shape... Ws>
void require_matching_domain(const World<Ws...>& world, const Container& c, const char* where) {
  const PeriodicDomain& d = world.def().domain;
  for (int a = 0; a < 3; ++a) {
    if (d.periodic[a] != c.periodic[a]) {
      throw_invalid(where, "the World's periodic axes differ from the container's (axis " +
                               std::to_string(a) + "); build the World with with_container()");
    }
    if (c.periodic[a] && !(d.lower[a] == c.lower[a] && d.upper[a] == c.upper[a])) {
      throw_invalid(where, "the World's periodic domain differs from the container along axis " +
                               std::to_string(a));
    }
  }
}

/// Volume of a ball of radius r between the planes z = lo and z = hi (centre at 0): exact, from
/// the cap volume pi h^2 (3 r - h) / 3.
inline double ball_slab_volume(double r, double lo, double hi) {
  const auto below = [r](double z) {  // volume of the ball under z
    const double h = std::clamp(z + r, 0.0, 2.0 * r);
    return std::numbers::pi * h * h * (3.0 * r - h) / 3.0;
  };
  return std::max(0.0, below(hi) - below(lo));
}

/// Section area of a particle by the plane normal . x = t (world frame).
template <Shape S>
double section_area_at(const S& shape, const Pose& pose, const Vec3& normal, double t) {
  const SectionPlane plane{normal * t, normal};
  if constexpr (std::same_as<S, Ellipsoid> || std::same_as<S, Sphere>) {
    const std::optional<SectionEllipse> ellipse = section_ellipse(shape, pose, plane);
    return ellipse ? ellipse->area() : 0.0;
  } else {
    const std::optional<SectionPolygon> cut = section(shape, pose, plane);
    return cut ? cut->area : 0.0;
  }
}

/// Volume of the particle between the planes n . x = lo and n . x = hi (n unit). Exact for a
/// Sphere (caps) and, by 2-point Gauss-Legendre on each piece where the section area is a
/// quadratic in the height, for an Ellipsoid (one piece) and a Polytope (pieces between vertex
/// heights). Another shape counts whole if its centroid lies in the slab.
template <Shape S>
double slab_volume(const S& shape, const Pose& pose, const Vec3& n, double lo, double hi) {
  const Eigen::Matrix3d rotation = pose.orientation.toRotationMatrix();
  const Vec3 body_n = rotation.transpose() * n;
  const double centre = n.dot(pose.position);
  const double top = centre + body_n.dot(Vec3(shape.support(body_n)));
  const double bottom = centre + body_n.dot(Vec3(shape.support(-body_n)));
  if (!(hi > bottom && lo < top)) return 0.0;
  if (lo <= bottom && hi >= top) return shape.volume();
  if constexpr (std::same_as<S, Sphere>) {
    return ball_slab_volume(shape.radius(), lo - centre, hi - centre);
  } else if constexpr (std::same_as<S, Ellipsoid> || Polytope<S>) {
    std::vector<double> breaks{std::max(lo, bottom), std::min(hi, top)};
    if constexpr (Polytope<S>) {
      for (const auto& v : shape.vertices()) {
        const double h = centre + body_n.dot(Vec3(v));
        if (h > breaks[0] && h < breaks[1]) breaks.push_back(h);
      }
      std::sort(breaks.begin(), breaks.end());
    }
    const double node = 1.0 / (2.0 * std::numbers::sqrt3);  // (1 / sqrt 3) / 2 on [0, 1]
    double volume = 0.0;
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
      const double a = breaks[k], b = breaks[k + 1], mid = 0.5 * (a + b), half = b - a;
      if (!(half > 0.0)) continue;
      volume += 0.5 * half * (section_area_at(shape, pose, n, mid - node * half) +
                              section_area_at(shape, pose, n, mid + node * half));
    }
    return std::min(volume, shape.volume());
  } else {
    return (centre >= lo && centre < hi) ? shape.volume() : 0.0;
  }
}

}  // namespace detail

/// Total exact volume of the World's particles.
template <Shape... Ws>
double solid_volume(const World<Ws...>& world) {
  double total = 0.0;
  detail::for_each_particle_set(world, [&](const auto& set) {
    for (const auto& s : set.shape) total += s.volume();
  });
  return total;
}

/// Solid volume / container volume, from the exact particle volumes (every particle inside the
/// container, as the protocols keep them; the small contact overlaps with walls count inside).
template <Shape... Ws>
double container_packing_fraction(const World<Ws...>& world, const Container& container) {
  validate(container, "container_packing_fraction");  // a flat box would give inf or NaN
  return solid_volume(world) / container.volume();
}

/// Packing fraction in the horizontal slab lo <= z < hi of the container's cross-section:
/// particle volume inside the slab (detail::slab_volume: exact for spheres, ellipsoids and
/// polytopes) over the slab volume. Along periodic axes the slab spans the period, so there is
/// no wall effect; along walled ones it includes the wall zone.
template <Shape... Ws>
double slab_packing_fraction(const World<Ws...>& world, const Container& container, double lo,
                             double hi) {
  constexpr const char* where = "slab_packing_fraction";
  validate(container, where);
  detail::require_finite(where, "lo", lo);
  detail::require_finite(where, "hi", hi);
  if (!(hi > lo)) detail::throw_invalid(where, "hi - lo", hi - lo, "> 0");
  double inside = 0.0;
  detail::for_each_particle_set(world, [&](const auto& set) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      inside += detail::slab_volume(set.shape[i], Pose{set.position[i], set.orientation[i]},
                                    Vec3::UnitZ(), lo, hi);
    }
  });
  const Vec3 e = container.extent();
  return inside / (e.x() * e.y() * (hi - lo));
}

}  // namespace grainpack
