// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "grainpack/contact/cylinder_wall.hpp"
#include "grainpack/contact/plane.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"

namespace grainpack {

/// The surface a wall has: a plane, or the inside of a circular cylinder.
enum class WallKind : std::uint32_t { plane = 0, cylinder = 1 };

/// A container wall that may move at a prescribed velocity. A plane wall (the default) is
/// solid below `plane`; a piston moves along its normal, a tangential component is a sliding
/// surface felt through friction only. A cylinder wall (kind == cylinder, built by
/// cylinder_wall) is solid outside `cylinder`; it translates with the velocity (a component
/// along the axis only slides). The World switches on `kind` per particle-wall pair.
struct Wall {
  Plane plane;                         ///< free side towards plane.normal (unit); kind plane
  Vec3 velocity = Vec3::Zero();        ///< m/s, world frame, prescribed
  std::uint32_t material = 0;          ///< index into the World's materials
  WallKind kind = WallKind::plane;
  CylinderSurface cylinder{};          ///< free inside; kind cylinder
};

/// The side wall of a cylinder of `radius` about the line through `point` along `axis` (any
/// non-zero direction), particles inside. Throws std::invalid_argument as
/// CylinderSurface::through.
inline Wall cylinder_wall(const Vec3& point, const Vec3& axis, double radius, std::uint32_t material = 0) {
  Wall wall;
  wall.kind = WallKind::cylinder;
  wall.cylinder = CylinderSurface::through(point, axis, radius);
  wall.material = material;
  return wall;
}

/// Which walls of a box to leave out.
struct BoxOpenings {
  std::array<bool, 3> lower{false, false, false};  ///< no wall at lower[axis]
  std::array<bool, 3> upper{false, false, false};  ///< no wall at upper[axis]
};

/// The inward-facing walls of the box [lower, upper] (up to six), in the order x-, x+, y-, y+,
/// z-, z+, skipping the openings (use them for periodic axes and an open top). Throws
/// std::invalid_argument unless lower < upper on every axis.
inline std::vector<Wall> box_walls(const Vec3& lower, const Vec3& upper, BoxOpenings openings = {},
                                   std::uint32_t material = 0) {
  for (int a = 0; a < 3; ++a) {
    if (!(lower[a] < upper[a]) || !std::isfinite(lower[a]) || !std::isfinite(upper[a])) {
      detail::throw_invalid("box_walls", "upper - lower", upper[a] - lower[a], "finite and > 0");
    }
  }
  std::vector<Wall> walls;
  for (int a = 0; a < 3; ++a) {
    const Vec3 axis = Vec3::Unit(a);
    if (!openings.lower[a]) walls.push_back({Plane::through(lower, axis), Vec3::Zero(), material});
    if (!openings.upper[a]) walls.push_back({Plane::through(upper, -axis), Vec3::Zero(), material});
  }
  return walls;
}

}  // namespace grainpack
