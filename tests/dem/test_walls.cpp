// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Cylinder walls: collide_cylinder against independent references (closed forms, vertex sets
// and dense surface sampling in long double), and a World with cylinder walls: energy kept by a
// bouncing sphere, grains poured that stay inside, the same bits on any thread count.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "support/test_shapes.hpp"
#include "grainpack/contact/cylinder_wall.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/io/checkpoint.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace test_walls {

using namespace grainpack;
using Quat = Eigen::Quaterniond;
using Real = long double;

Quat random_rotation(Rng& rng) {
  const auto q = random_unit_quaternion_wxyz(rng);
  return Quat(q[0], q[1], q[2], q[3]);
}

/// Distance of a world point from the cylinder's axis, in long double.
Real reach_of(const Eigen::Matrix<Real, 3, 1>& x, const CylinderSurface& c) {
  const Eigen::Matrix<Real, 3, 1> axis = c.axis.cast<Real>();
  Eigen::Matrix<Real, 3, 1> r = x - c.point.cast<Real>();
  r -= axis.dot(r) * axis;
  return std::sqrt(r.dot(r));
}

/// Largest distance from the axis over the vertices, in long double.
template <Polytope P>
Real polytope_reach(const P& shape, const Pose& pose, const CylinderSurface& c) {
  const Eigen::Matrix<Real, 3, 3> rotation = pose.orientation.toRotationMatrix().cast<Real>();
  Real best = 0;
  for (const auto& v : shape.vertices()) {
    best = std::max(best, reach_of(pose.position.cast<Real>() + rotation * Vec3(v).cast<Real>(), c));
  }
  return best;
}

/// Largest distance from the axis over the ellipsoid's surface, by a 360 x 181 grid of its
/// angular parameters and eleven 5x zooms around the best cell, in long double.
Real ellipsoid_reach(const Vec3& semi_axes, const Pose& pose, const CylinderSurface& c) {
  const Eigen::Matrix<Real, 3, 3> rotation = pose.orientation.toRotationMatrix().cast<Real>();
  const Eigen::Matrix<Real, 3, 1> centre = pose.position.cast<Real>(), a = semi_axes.cast<Real>();
  const auto at = [&](Real theta, Real phi) {
    const Eigen::Matrix<Real, 3, 1> s(a.x() * std::cos(theta) * std::cos(phi), a.y() * std::sin(theta) * std::cos(phi),
                                      a.z() * std::sin(phi));
    return reach_of(centre + rotation * s, c);
  };
  const Real pi = std::numbers::pi_v<Real>;
  Real best = -1, best_theta = 0, best_phi = 0;
  Real d_theta = 2 * pi / 360, d_phi = pi / 180;
  // The coarse grid from tables of the sines and cosines (the zooms call at()).
  std::vector<Eigen::Matrix<Real, 3, 1>> columns(360);  // R diag(a) (cos t, sin t, 0)
  for (int i = 0; i < 360; ++i) {
    columns[i] = rotation * Eigen::Matrix<Real, 3, 1>(a.x() * std::cos(i * d_theta), a.y() * std::sin(i * d_theta), 0);
  }
  const Eigen::Matrix<Real, 3, 1> pole = rotation.col(2) * a.z();
  for (int j = 0; j <= 180; ++j) {
    const Real phi = -pi / 2 + j * d_phi, cos_phi = std::cos(phi), sin_phi = std::sin(phi);
    for (int i = 0; i < 360; ++i) {
      const Real value = reach_of(centre + cos_phi * columns[i] + sin_phi * pole, c);
      if (value > best) best = value, best_theta = i * d_theta, best_phi = phi;
    }
  }
  for (int zoom = 0; zoom < 11; ++zoom) {
    const Real t0 = best_theta, p0 = best_phi, span_t = 2 * d_theta, span_p = 2 * d_phi;
    for (int i = -10; i <= 10; ++i) {
      for (int j = -10; j <= 10; ++j) {
        const Real theta = t0 + span_t * i / 10, phi = std::clamp<Real>(p0 + span_p * j / 10, -pi / 2, pi / 2);
        const Real value = at(theta, phi);
        if (value > best) best = value, best_theta = theta, best_phi = phi;
      }
    }
    d_theta /= 5, d_phi /= 5;
  }
  return best;
}

/// The contact's own consistency, for the exact answer `reference` (max distance from the axis):
/// its depth, and the normal's support (the particle's reach along the normal equals the depth
/// only for the true radial direction of the deepest point).
template <SupportMap S>
void check_contact(const S& shape, const Pose& pose, const CylinderSurface& c, Real reference, double tolerance) {
  const Contact contact = collide_cylinder(shape, pose, c);
  const double expected = static_cast<double>(reference - c.radius);
  INFO("reference depth " << expected << ", tolerance " << tolerance);
  if (expected <= -tolerance) {
    CHECK(contact.status == ContactStatus::separated);
    return;
  }
  if (expected < tolerance) return;  // grazing: either answer
  REQUIRE(contact.status == ContactStatus::overlap);
  CHECK(contact.depth == Approx(expected).margin(tolerance).epsilon(0));
  CHECK(contact.normal.norm() == Approx(1.0).margin(1e-14).epsilon(0));
  CHECK(std::abs(contact.normal.dot(c.axis)) < 1e-12);
  const Mat3 rotation = pose.orientation.toRotationMatrix();
  const Vec3 along = pose.position + rotation * Vec3(shape.support(Vec3(rotation.transpose() * contact.normal)));
  CHECK(contact.normal.dot(c.radial(along)) - c.radius == Approx(expected).margin(tolerance).epsilon(0));
}

/// Poses that reach past the wall of `c` by up to `size` for a particle of bounding radius
/// `size`: centres at distance R - size (1 +- 0.3) from the axis, random axial offset.
Pose near_wall_pose(Rng& rng, const CylinderSurface& c, double size) {
  const Vec3 u = detail::any_normal_to(c.axis), v = c.axis.cross(u);
  const double angle = uniform(rng, 0.0, 2.0 * std::numbers::pi);
  const double distance = std::max(0.0, c.radius - size * uniform(rng, 0.7, 1.3));
  const Vec3 at = c.point + distance * (std::cos(angle) * u + std::sin(angle) * v) + uniform(rng, -3.0, 3.0) * c.axis;
  return Pose{at, random_rotation(rng)};
}

std::vector<CylinderSurface> test_cylinders() {
  return {CylinderSurface::through(Vec3::Zero(), Vec3::UnitZ(), 4.0),
          CylinderSurface::through(Vec3(1.0, -2.0, 0.5), Vec3::UnitX(), 2.5),
          CylinderSurface::through(Vec3(0.3, 0.1, -0.2), Vec3(1.0, 2.0, -0.5), 3.0),
          CylinderSurface::through(Vec3(5.0, 0.0, 0.0), Vec3::UnitY(), 1.0e4)};  // large R
}

std::vector<unsigned char> state_bytes(const World<Sphere, Ellipsoid, ConvexPolyhedron>& world) {
  CheckpointWriter writer;
  world.save_state(writer);
  return writer.buffer();
}

/// 150 spheres, ellipsoids and Table 2 polyhedra (1-1.6 mm) rained into a 12 mm cylinder (axis
/// z, floor at z = 0, open top), with friction: every kind of cylinder-wall contact.
World<Sphere, Ellipsoid, ConvexPolyhedron> pour_scene(unsigned threads) {
  WorldDef def;
  def.gravity = Vec3(0.0, 0.0, -9.81);
  def.threads = threads;
  World<Sphere, Ellipsoid, ConvexPolyhedron> world(def, {Material{2650.0, 5e7, 0.25, 0.4, 0.5, 0.05}});
  world.add_wall(cylinder_wall(Vec3::Zero(), Vec3::UnitZ(), 6e-3));
  world.add_wall(Wall{Plane::through(Vec3::Zero(), Vec3::UnitZ())});
  Rng rng(2026);
  const double spacing = 2.1e-3;
  std::size_t placed = 0;
  for (int layer = 0; placed < 150; ++layer) {
    for (int i = -2; i <= 2 && placed < 150; ++i) {
      for (int j = -2; j <= 2 && placed < 150; ++j) {
        const Vec3 at(i * spacing + uniform(rng, -1e-4, 1e-4), j * spacing + uniform(rng, -1e-4, 1e-4),
                      (1.0 + layer) * spacing);
        if (std::hypot(at.x(), at.y()) > 6e-3 - 1.1e-3) continue;
        const Pose pose{at, random_rotation(rng)};
        const double size = uniform(rng, 0.5e-3, 0.8e-3);
        const Vec3 velocity = 0.6 * Vec3(at.x(), at.y(), 0.0) / 4e-3 + Vec3(0.0, 0.0, uniform(rng, -0.3, 0.0));  // outwards
        switch (placed % 3) {
          case 0: world.add(Sphere(size), pose, velocity); break;
          case 1: world.add(Ellipsoid(size, 0.7 * size, 0.4 * size), pose, velocity); break;
          default: world.add(make_polyhedron(all_polyhedron_kinds[placed % 9], 0.75 * size), pose, velocity); break;
        }
        ++placed;
      }
    }
  }
  return world;
}

// The test cases live in the namespace too: in the layer's unity build its helpers then hide
// other files' helpers of the same name.

TEST_CASE("Cylinder wall: a sphere's depth is the closed form, also on the axis and for large R", "[dem][walls]") {
  Rng rng(11);
  for (const CylinderSurface& c : test_cylinders()) {
    for (int k = 0; k < 40; ++k) {
      const double r = uniform(rng, 0.05, 1.0) * std::min(1.0, 0.5 * c.radius);
      const Pose pose = near_wall_pose(rng, c, r);
      const Real reach = reach_of(pose.position.cast<Real>(), c) + r;
      check_contact(Sphere(r), pose, c, reach, 1e-12 * c.radius);
      const Contact contact = collide_cylinder(Sphere(r), pose, c);
      if (contact.status == ContactStatus::overlap) {
        // Midway through the overlap, on the centre's radial line.
        CHECK(c.radial(contact.point).norm() == Approx(c.radius + 0.5 * contact.depth).margin(1e-12 * c.radius).epsilon(0));
        CHECK((c.radial(contact.point).normalized() - contact.normal).norm() < 1e-12);
      }
    }
  }
  // A sphere wider than the cylinder, centred a hair off the axis: the off-axis direction.
  const CylinderSurface c = CylinderSurface::through(Vec3::Zero(), Vec3::UnitZ(), 1.0);
  const Contact off = collide_cylinder(Sphere(1.05), Pose{Vec3(1e-9, 0.0, 0.0)}, c);
  REQUIRE(off.status == ContactStatus::overlap);
  CHECK(off.depth == Approx(0.05 + 1e-9).margin(1e-15).epsilon(0));
  CHECK(off.normal.x() == Approx(1.0).margin(1e-15).epsilon(0));
  const Contact centred = collide_cylinder(Sphere(1.05), Pose{Vec3::Zero()}, c);
  REQUIRE(centred.status == ContactStatus::overlap);
  CHECK(centred.depth == Approx(0.05).margin(1e-15).epsilon(0));
  CHECK(std::abs(centred.normal.z()) < 1e-15);
}

TEST_CASE("Cylinder wall: a polytope's depth is its farthest vertex (octahedra, Table 2 solids)", "[dem][walls]") {
  Rng rng(12);
  std::vector<ConvexPolyhedron> shapes;
  for (const PolyhedronKind kind : all_polyhedron_kinds) shapes.push_back(make_polyhedron(kind, 0.6));
  for (int k = 0; k < 6; ++k) shapes.push_back(random_octahedron(rng, uniform(rng, 0.5, 1.5)));
  for (const CylinderSurface& c : test_cylinders()) {
    for (const ConvexPolyhedron& shape : shapes) {
      for (int k = 0; k < 4; ++k) {
        const Pose pose = near_wall_pose(rng, c, shape.bounding_radius());
        check_contact(shape, pose, c, polytope_reach(shape, pose, c), 1e-12 * c.radius);
      }
    }
  }
  // A cube with an edge along the wall: the contact point is the edge's middle.
  const CylinderSurface c = CylinderSurface::through(Vec3::Zero(), Vec3::UnitZ(), 2.0);
  std::vector<Vec3> corners;
  const double half = 0.5;
  for (int k = 0; k < 8; ++k) corners.emplace_back(k & 1 ? half : -half, k & 2 ? half : -half, k & 4 ? half : -half);
  const ConvexPolyhedron cube = ConvexPolyhedron::from_points(corners);
  const Contact edge = collide_cylinder(cube, Pose{Vec3(2.0 - half + 0.01, 0.0, 0.3)}, c);
  REQUIRE(edge.status == ContactStatus::overlap);
  CHECK(edge.point.z() == Approx(0.3).margin(1e-12).epsilon(0));
  CHECK(std::abs(edge.point.y()) < 1e-12);
}

TEST_CASE("Cylinder wall: an ellipsoid's depth matches dense surface sampling (needle, disc, on the axis, large R)",
          "[dem][walls]") {
  Rng rng(13);
  std::vector<Vec3> axes{{1.0, 0.7, 0.4}, {1.2, 0.05, 0.05} /* needle */, {0.8, 0.8, 0.01} /* disc */,
                         {0.5, 0.5, 0.5}, {0.9, 0.3, 0.3}};
  for (const CylinderSurface& c : test_cylinders()) {
    for (const Vec3& a : axes) {
      const Ellipsoid shape(a.x(), a.y(), a.z());
      for (int k = 0; k < 3; ++k) {
        const Pose pose = near_wall_pose(rng, c, shape.bounding_radius());
        check_contact(shape, pose, c, ellipsoid_reach(a, pose, c), 1e-9 * c.radius);
      }
    }
  }
  // Centred on the axis of a cylinder a little narrower than the ellipsoid: the degenerate
  // (mirror-symmetric) farthest points, and just off the axis on the projection's minor axis.
  const CylinderSurface narrow = CylinderSurface::through(Vec3::Zero(), Vec3::UnitZ(), 0.9);
  for (const Vec3& offset : {Vec3(0.0, 0.0, 0.0), Vec3(0.0, 1e-3, 0.0), Vec3(0.0, 0.2, 0.0), Vec3(1e-12, 0.05, 0.0)}) {
    for (int k = 0; k < 4; ++k) {
      const Pose pose{offset, k == 0 ? Quat::Identity() : random_rotation(rng)};
      const Ellipsoid shape(1.0, 0.6, 0.3);
      check_contact(shape, pose, narrow, ellipsoid_reach(shape.semi_axes(), pose, narrow), 1e-9);
    }
  }
}

TEST_CASE("Cylinder wall: host shapes through their support function", "[dem][walls]") {
  Rng rng(14);
  for (const CylinderSurface& c : test_cylinders()) {
    for (int k = 0; k < 8; ++k) {
      const grainpack_test::HostEllipsoid ellipsoid{Vec3(uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0), uniform(rng, 0.05, 1.0))};
      const Pose pose = near_wall_pose(rng, c, ellipsoid.bounding_radius());
      check_contact(ellipsoid, pose, c, ellipsoid_reach(ellipsoid.axes, pose, c), 1e-9 * c.radius);
      // Capsule: the farther end of its segment, plus the radius (distance to a line is convex).
      const grainpack_test::Capsule capsule{uniform(rng, 0.1, 1.0), uniform(rng, 0.05, 0.5)};
      const Pose at = near_wall_pose(rng, c, capsule.bounding_radius());
      const Vec3 tip = at.orientation * Vec3(0.0, 0.0, capsule.half_length);
      const Real reach = std::max(reach_of((at.position + tip).cast<Real>(), c), reach_of((at.position - tip).cast<Real>(), c)) +
                         capsule.radius;
      check_contact(capsule, at, c, reach, 1e-9 * c.radius);
    }
  }
}

TEST_CASE("Cylinder wall: bad input names the value", "[dem][walls]") {
  CHECK_THROWS_WITH(CylinderSurface::through(Vec3::Zero(), Vec3::UnitZ(), 0.0),
                    "CylinderSurface::through: radius = 0 is invalid; allowed: finite and > 0");
  CHECK_THROWS_WITH(cylinder_wall(Vec3::Zero(), Vec3::Zero(), 1.0), "CylinderSurface::through: axis must be finite and non-zero");
  World<Sphere> world;
  Wall bad = cylinder_wall(Vec3::Zero(), Vec3::UnitZ(), 1.0);
  bad.cylinder.radius = -1.0;
  CHECK_THROWS_WITH(world.add_wall(bad), "CylinderSurface::through: radius = -1 is invalid; allowed: finite and > 0");
  world.add_wall(cylinder_wall(Vec3::Zero(), Vec3::UnitZ(), 1.0));
  CHECK_THROWS_AS(world.deform(Vec3::Zero(), Vec3(0.9, 0.8, 1.0)), std::invalid_argument);
  world.deform(Vec3::Zero(), Vec3(0.5, 0.5, 0.9));  // same scale across the axis: allowed
  CHECK(world.walls()[0].cylinder.radius == Approx(0.5).epsilon(1e-15));
}

TEST_CASE("Cylinder wall: a sphere bouncing in a cylinder without damping keeps its energy", "[dem][walls]") {
  // Velocity Verlet's energy error per impact falls as dt^2; at 4 us (about 1/40 of a contact)
  // it is ~2e-5 of the energy per impact for Hertz, as against a plane wall (the same law).
  for (const ContactLawKind law : {ContactLawKind::hertz_mindlin, ContactLawKind::linear_spring_dashpot}) {
    INFO("law " << static_cast<int>(law));
    WorldDef def;
    def.gravity = Vec3(0.0, 0.0, -9.81);
    def.contact_law = law;
    def.linear_normal_stiffness = 5000.0;
    def.time_step = 4e-6;
    Material elastic;
    elastic.restitution = 1.0;
    elastic.friction = 0.0;
    World<Sphere> world(def, {elastic});
    world.add_wall(cylinder_wall(Vec3::Zero(), Vec3::UnitZ(), 5e-3));
    world.add_wall(Wall{Plane::through(Vec3::Zero(), Vec3::UnitZ())});
    world.add(Sphere(1e-3), Pose{Vec3(1e-3, 0.5e-3, 3e-3)}, Vec3(0.25, 0.11, 0.05));
    const auto energy = [&] { return world.kinetic_energy() + world.gravitational_energy() + world.elastic_energy(); };
    world.step();
    const double start = energy();
    double worst = 0.0, farthest = 0.0;
    std::size_t side_impacts = 0;
    bool on_side = false;
    for (int s = 0; s < 50000; ++s) {
      world.step();
      if (world.contact_count() == 0) worst = std::max(worst, std::abs(energy() - start));  // free flight
      farthest = std::max(farthest, std::hypot(world.pose(0).position.x(), world.pose(0).position.y()));
      bool side = false;
      for (const ContactRecord& c : world.contacts()) side = side || (c.with_wall && c.second == 0);
      if (side && !on_side) ++side_impacts;
      on_side = side;
    }
    CHECK(side_impacts >= 5);
    INFO("largest energy error in free flight, relative: " << worst / start);
    CHECK(worst < 5e-4 * start);                 // stated bound: 0.05% of the energy over the run
    CHECK(farthest < 5e-3 - 1e-3 + 0.05e-3);     // never more than 5% of r into the wall
  }
}

TEST_CASE("Cylinder wall: grains poured in a cylinder stay inside, the same bits on 1 and 2 threads", "[dem][walls][threads]") {
  auto serial = pour_scene(1);
  auto parallel = pour_scene(2);
  const CylinderSurface wall = serial.walls()[0].cylinder;
  std::size_t side_contacts = 0;
  double worst = 0.0, deepest_relative = 0.0;
  for (int block = 0; block < 30; ++block) {
    serial.step(100);
    parallel.step(100);
    for (const ContactRecord& c : serial.contacts()) side_contacts += (c.with_wall && c.second == 0) ? 1 : 0;
    for (std::size_t id = 0; id < serial.size(); ++id) {
      worst = std::max(worst, wall.radial(serial.pose(id).position).norm());
      CHECK(serial.pose(id).position.z() > 0.0);
    }
    const auto deepest_in = [&](const auto& set) {
      for (std::size_t i = 0; i < set.size(); ++i) {
        const Contact c = collide_cylinder(set.shape[i], Pose{set.position[i], set.orientation[i]}, wall);
        if (c.status == ContactStatus::overlap) deepest_relative = std::max(deepest_relative, c.depth / set.contact_radius[i]);
      }
    };
    deepest_in(serial.particles<Sphere>());
    deepest_in(serial.particles<Ellipsoid>());
    deepest_in(serial.particles<ConvexPolyhedron>());
  }
  INFO("time step " << serial.time_step());
  CHECK(side_contacts > 20);
  CHECK((state_bytes(serial) == state_bytes(parallel)));
  CHECK(worst < 6e-3);            // every centre inside
  CHECK(deepest_relative < 0.1);   // and no grain more than 10% of its size into the wall
}

}  // namespace test_walls
