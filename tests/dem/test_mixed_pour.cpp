// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/test_shapes.hpp"
#include "grainpack/dem/walls.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"

namespace mixed_pour_tests {

using namespace grainpack;

Eigen::Quaterniond random_pose_orientation(Rng& rng) {
  const Eigen::Vector4d q = random_unit_quaternion_wxyz(rng);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

TEST_CASE("World: gravel among crushed rock pours with every contact resolved", "[dem]") {
  // The mix that blew up when a failed libccd answer was applied as an overlap (4-16 mm Table 2
  // polyhedra with gravel ellipsoids, E = 5e7, stopped at step 1834 of a 1500-grain pour): here
  // 216 grains of 4-16 mm, half of each kind, dropped from a loose lattice into a walled box.
  Rng rng(1834);
  Material stone;
  stone.youngs_modulus = 5e7;
  const int side = 6;
  std::vector<Ellipsoid> gravel;
  std::vector<ConvexPolyhedron> rock;
  double largest = 0.0;  // bounding radius
  for (int n = 0; n < side * side * side; ++n) {
    const double size = uniform(rng, 4e-3, 8e-3);  // semi-axis a, or half the polyhedron's size
    if (n % 2 == 0) {
      gravel.push_back(Ellipsoid::from_elongation_flatness(size, uniform(rng, 0.5, 1.0), uniform(rng, 0.5, 1.0)));
      largest = std::max(largest, gravel.back().bounding_radius());
    } else {
      rock.push_back(make_polyhedron(all_polyhedron_kinds[static_cast<std::size_t>(rng() % 9)], 2.0 * size));
      largest = std::max(largest, rock.back().bounding_radius());
    }
  }
  const double spacing = 2.1 * largest;  // a loose lattice: no grain touches another at first
  const Vec3 lower(0.0, 0.0, 0.0), upper(side * spacing, side * spacing, 4 * side * spacing);
  World<Ellipsoid, ConvexPolyhedron> world(WorldDef{}, {stone});
  world.add_walls(box_walls(lower, upper));
  std::size_t rocks = 0, gravels = 0;
  std::vector<bool> is_gravel;  // by id
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      for (int k = 0; k < side; ++k) {
        const Pose pose{Vec3((i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing),
                        random_pose_orientation(rng)};
        if ((i + j + k) % 2 == 0 && gravels < gravel.size()) {
          is_gravel.push_back(true);
          world.add(gravel[gravels++], pose);
        } else {
          is_gravel.push_back(false);
          world.add(rock[rocks++], pose);
        }
      }
    }
  }
  REQUIRE(rocks > 100);
  REQUIRE(gravels > 100);
  // 0.23 s at the default step (0.2 of the Rayleigh step, 19 us): the lattice has fallen onto
  // the floor and is still rearranging; gravel-rock contacts are counted at every step.
  std::size_t mixed_contacts = 0;
  for (int step = 0; step < 12000; ++step) {
    REQUIRE_NOTHROW(world.step());
    for (const ContactRecord& c : world.contacts()) {
      if (!c.with_wall && is_gravel[c.first] != is_gravel[c.second]) ++mixed_contacts;
    }
  }
  INFO("time " << world.time() << " s, contacts " << world.contact_count() << ", gravel-rock contact-steps "
               << mixed_contacts);
  CHECK(mixed_contacts > 1000);
  CHECK(world.narrowphase_failures() == 0);
  CHECK(world.overlap_statistics().max_relative < 0.05);
  // Every grain fell: the lattice's lowest layer started at half a spacing.
  double highest = 0.0;
  for (std::size_t id = 0; id < is_gravel.size(); ++id) highest = std::max(highest, world.pose(id).position.z());
  CHECK(highest < (side - 0.5) * spacing);
}

TEST_CASE("World: a contact the narrowphase could not resolve stops the step, never applied", "[dem]") {
  // Two host capsules (the certified path) crossing deeply, with a support-call budget of 6
  // that leaves EPA's bracket far wider than the tolerance in both argument orders: the step
  // throws naming the pair, and the bodies have not moved.
  WorldDef def{.gravity = Vec3::Zero(), .max_overlap = 2.0};  // the crossing is deep on purpose
  def.narrowphase.max_support_calls = 6;
  def.narrowphase.certified_max_calls = 6;
  World<grainpack_test::Capsule> world(def, {Material{}});
  const grainpack_test::Capsule capsule{2e-3, 1e-3};
  world.add(capsule, Pose{Vec3::Zero()});
  world.add(capsule, Pose{Vec3(0.4e-3, 0.0, 0.0), Eigen::Quaterniond(Eigen::AngleAxisd(1.2, Vec3::UnitX()))});
  const Pose before = world.pose(1);
  try {
    world.step();
    FAIL("the step applied a contact it could not resolve");
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    CHECK(message.find("particles 0 and 1") != std::string::npos);
    CHECK(message.find("not applied") != std::string::npos);
  }
  CHECK(world.narrowphase_failures() >= 1);
  CHECK(world.pose(1).position == before.position);
  // The same pair with the default budget is resolved (the bracket within 1e-10 L).
  World<grainpack_test::Capsule> resolved(WorldDef{.gravity = Vec3::Zero(), .max_overlap = 2.0}, {Material{}});
  resolved.add(capsule, Pose{Vec3::Zero()});
  resolved.add(capsule, before);
  REQUIRE_NOTHROW(resolved.step());
  CHECK(resolved.contact_count() == 1);
}

}  // namespace mixed_pour_tests
