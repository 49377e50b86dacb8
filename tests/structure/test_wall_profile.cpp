// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// The wall profile from a cylinder wall (cylinder_packing_profile): shells of known content, the
// shells adding up to each particle's volume, and each shell against a dense point count.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/dem/world.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/random_octahedron.hpp"
#include "grainpack/shapes/sphere.hpp"
#include "grainpack/structure/packing_statistics.hpp"
#include "grainpack/structure/world_structure.hpp"

namespace test_wall_profile {

using namespace grainpack;
using ProfileWorld = World<Sphere, Ellipsoid, ConvexPolyhedron>;

Eigen::Quaterniond random_rotation(Rng& rng) {
  const auto q = random_unit_quaternion_wxyz(rng);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

/// Whether the world point x lies in the posed shape (body-frame tests).
bool inside(const Sphere& s, const Pose& pose, const Vec3& x) { return (x - pose.position).norm() <= s.radius(); }
bool inside(const Ellipsoid& e, const Pose& pose, const Vec3& x) {
  const Vec3 body = pose.orientation.conjugate() * (x - pose.position);
  return body.cwiseQuotient(e.semi_axes()).squaredNorm() <= 1.0;
}
bool inside(const ConvexPolyhedron& p, const Pose& pose, const Vec3& x) {
  const Vec3 body = pose.orientation.conjugate() * (x - pose.position);
  for (std::size_t f = 0; f < p.faces().size(); ++f) {
    const Vec3 n = p.face_normals()[f];
    if (n.dot(body - Vec3(p.vertices()[p.faces()[f][0]])) > 0.0) return false;
  }
  return true;
}

/// Volume of the posed shape in each shell of `profile`'s geometry, by counting the points of a
/// 160^3 grid over its bounding box (cell centres).
template <class S>
std::vector<double> counted_shells(const S& shape, const Pose& pose, const CylinderSurface& wall, double thickness,
                                   std::size_t shells) {
  const double reach = shape.bounding_radius();
  const int n = 160;
  const double h = 2.0 * reach / n;
  std::vector<double> volume(shells, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const Vec3 x = pose.position + Vec3(-reach + (i + 0.5) * h, -reach + (j + 0.5) * h, -reach + (k + 0.5) * h);
        if (!inside(shape, pose, x)) continue;
        const double distance = wall.signed_distance(x);
        const auto shell = static_cast<std::size_t>(std::floor(distance / thickness));
        if (distance >= 0.0 && shell < shells) volume[shell] += h * h * h;
      }
    }
  }
  return volume;
}

// The test cases live in the namespace too: in the layer's unity build its helpers then hide
// other files' helpers of the same name.

TEST_CASE("Cylinder profile: a sphere inside one shell fills it by its volume over the shell's", "[structure][profile]") {
  ProfileWorld world;
  world.add(Sphere(0.4), Pose{Vec3(0.0, -7.5, 1.0)});  // distance 2.5 from the wall at R = 10: shell 2
  const CylinderSurface wall = CylinderSurface::through(Vec3::Zero(), Vec3::UnitZ(), 10.0);
  const CylinderPackingProfile profile = cylinder_packing_profile(world, wall, 0.0, 2.0, 1.0, 5);
  REQUIRE(profile.fraction.size() == 5);
  const double shell = std::numbers::pi * (8.0 * 8.0 - 7.0 * 7.0) * 2.0;
  CHECK(profile.fraction[2] == Approx(4.0 / 3.0 * std::numbers::pi * 0.064 / shell).epsilon(1e-9));
  for (const std::size_t k : {0u, 1u, 3u, 4u}) CHECK(profile.fraction[k] == 0.0);
  CHECK(profile.distance[2] == Approx(2.5).epsilon(1e-15));
}

TEST_CASE("Cylinder profile: each shell matches a dense point count, and the shells add up to the volume",
          "[structure][profile]") {
  Rng rng(21);
  const double thickness = 0.5;
  const std::size_t shells = 8;
  for (const Vec3& axis : {Vec3(Vec3::UnitZ()), Vec3(1.0, 0.5, -0.3)}) {
    const CylinderSurface wall = CylinderSurface::through(Vec3(0.2, -0.1, 0.0), axis, 6.0);
    const Vec3 out = detail::any_normal_to(wall.axis);
    // Each particle fully inside, 4.4 from the axis: it straddles several shells.
    const Pose pose{wall.point + 4.4 * out, random_rotation(rng)};
    const Sphere sphere(1.1);
    const Ellipsoid ellipsoid(1.3, 0.8, 0.35);
    const ConvexPolyhedron octahedron = random_octahedron(rng, 2.4);
    const auto check = [&](const auto& shape) {
      ProfileWorld world;
      world.add(shape, pose);
      const CylinderPackingProfile profile = cylinder_packing_profile(world, wall, -20.0, 20.0, thickness, shells);
      const std::vector<double> counted = counted_shells(shape, pose, wall, thickness, shells);
      double total = 0.0;
      for (std::size_t k = 0; k < shells; ++k) {
        INFO("shell " << k);
        // The point count's error: cells cut by the surface, ~ area x cell / 4 at worst.
        CHECK(profile.solid[k] == Approx(counted[k]).margin(3e-3 * shape.volume()));
        total += profile.solid[k];
      }
      CHECK(total == Approx(shape.volume()).epsilon(1e-6));
    };
    check(sphere);
    check(ellipsoid);
    check(octahedron);
  }
}

TEST_CASE("Cylinder profile: uniformly placed small spheres give a flat profile at their mean fraction",
          "[structure][profile]") {
  // Spheres on a fine square lattice in the plane (radius 0.04, spacing 0.2): their solid
  // fraction is 4/3 pi r^3 / (0.2^2 x 0.2) in any coaxial shell much thicker than the spacing.
  ProfileWorld world;
  const double spacing = 0.2, r = 0.04, radius = 5.0;
  for (int i = -30; i <= 30; ++i) {
    for (int j = -30; j <= 30; ++j) {
      const Vec3 at(i * spacing + 0.1, j * spacing + 0.1, 0.1);
      if (std::hypot(at.x(), at.y()) < radius) world.add(Sphere(r), Pose{at});  // may cut the wall: counted inside only
    }
  }
  const CylinderSurface wall = CylinderSurface::through(Vec3::Zero(), Vec3::UnitZ(), radius);
  const CylinderPackingProfile profile = cylinder_packing_profile(world, wall, 0.0, 0.2, 1.0, 4);
  const double expected = 4.0 / 3.0 * std::numbers::pi * r * r * r / (spacing * spacing * spacing);
  for (std::size_t k = 0; k < 4; ++k) {
    INFO("shell " << k);
    CHECK(profile.fraction[k] == Approx(expected).epsilon(0.02));  // a lattice in an annulus: ~1% off
  }
}

TEST_CASE("Cylinder profile: bad input names the value", "[structure][profile]") {
  ProfileWorld world;
  const CylinderSurface wall = CylinderSurface::through(Vec3::Zero(), Vec3::UnitZ(), 1.0);
  CHECK_THROWS_WITH(cylinder_packing_profile(world, wall, 1.0, 0.0, 0.1),
                    "cylinder_packing_profile: upper - lower = -1 is invalid; allowed: > 0");
  CHECK_THROWS_WITH(cylinder_packing_profile(world, wall, 0.0, 1.0, 0.0),
                    "cylinder_packing_profile: thickness = 0 is invalid; allowed: finite and > 0");
  CHECK_THROWS_WITH(cylinder_packing_profile(world, wall, 0.0, 1.0, 0.3, 4),
                    "cylinder_packing_profile: shell_count * thickness = 1.2 is invalid; allowed: > 0 and <= the radius 1");
}

}  // namespace test_wall_profile
