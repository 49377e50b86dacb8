// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <Eigen/Geometry>

#include "grainpack/shapes/concepts.hpp"

namespace grainpack {

/// Placement of a body: world position of its centroid and orientation (body -> world).
struct Pose {
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  Vec3 to_world(const Vec3& body_point) const { return position + orientation * body_point; }
};

}  // namespace grainpack
