// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "support/test_shapes.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/detail/fnv1a.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"

using grainpack::ContactLawKind;
using grainpack::Material;
using grainpack::Pose;
using grainpack::Sphere;
using grainpack::Vec3;
using grainpack::World;
using grainpack::WorldDef;
using Quat = Eigen::Quaterniond;

namespace {

constexpr double pi = std::numbers::pi;

// A host code's own shape, unknown to grainpack: the test capsule, which only meets the Shape
// concept.
using grainpack_test::Capsule;

Material elastic_frictionless() {
  Material m;
  m.restitution = 1.0;
  m.friction = 0.0;
  return m;
}

/// Head-on collision of two equal spheres in free space; returns e and the steps in contact.
struct HeadOn {
  double restitution;
  double contact_time;
};
HeadOn head_on(const WorldDef& def, const Material& m, double radius, double speed,
               double gap = 1.01) {
  World<Sphere> world(def, {m});
  world.add(Sphere(radius), Pose{Vec3(-gap * radius, 0.0, 0.0)}, Vec3(0.5 * speed, 0.0, 0.0));
  world.add(Sphere(radius), Pose{Vec3(gap * radius, 0.0, 0.0)}, Vec3(-0.5 * speed, 0.0, 0.0));
  std::size_t steps = 0;
  bool touched = false;
  for (int i = 0; i < 1'000'000; ++i) {
    world.step();
    if (world.contact_count() > 0) {
      ++steps;
      touched = true;
    } else if (touched) {
      break;
    }
  }
  return {(world.velocity(1) - world.velocity(0)).x() / speed,
          static_cast<double>(steps) * world.time_step()};
}

/// Steps `world` until its kinetic energy stays below `quiet` J for 100 steps, or `max_steps`.
template <class W>
void settle(W& world, double quiet, std::size_t max_steps) {
  std::size_t calm = 0;
  for (std::size_t i = 0; i < max_steps && calm < 100; ++i) {
    world.step();
    calm = world.kinetic_energy() < quiet ? calm + 1 : 0;
  }
}

}  // namespace

TEST_CASE("World: head-on restitution equals the input for both laws", "[dem][world]") {
  // The acceptance bound: measured e within 1% of the input, here for three phases of
  // first touch between steps. The error is O(dt), from the step at which the contact starts and
  // ends, so the contact is resolved finely: Hertz at 0.05 of the Rayleigh step (~60 steps per
  // contact; 0.2 gives up to 3% at e = 0.5), the linear law at t_c/200 (its force jumps at
  // first touch: c v_n is not 0 there).
  Material m;
  m.friction = 0.5;
  const double radius = 5e-4;
  const double mass = m.density * 4.0 / 3.0 * pi * radius * radius * radius;
  World<Sphere> probe(WorldDef{}, {m});
  probe.add(Sphere(radius), Pose{});
  const double rayleigh = probe.critical_time_step();
  for (const double e : {0.3, 0.5, 0.9}) {
    m.restitution = e;
    for (const double gap : {1.01, 1.0137, 1.0291}) {
      INFO("e = " << e << ", gap " << gap);
      const auto hertz = head_on(WorldDef{.gravity = Vec3::Zero(), .time_step = 0.05 * rayleigh},
                                 m, radius, 0.5, gap);
      CHECK(hertz.restitution == Approx(e).epsilon(0.01));

      const double k_n = 1e3;
      const double t_c = grainpack::linear_contact_duration(0.5 * mass, k_n,
                                                            grainpack::restitution_damping_ratio(e));
      const WorldDef linear{.gravity = Vec3::Zero(), .time_step = t_c / 200.0,
                            .contact_law = ContactLawKind::linear_spring_dashpot,
                            .linear_normal_stiffness = k_n};
      const auto spring = head_on(linear, m, radius, 0.5, gap);
      CHECK(spring.restitution == Approx(e).epsilon(0.01));
      CHECK(spring.contact_time == Approx(t_c).epsilon(0.02));
    }
  }
}

TEST_CASE("World: elastic Hertz impact lasts 2.87 (m*^2/(R* E*^2 v))^(1/5)", "[dem][world]") {
  // Johnson 1985, Contact Mechanics, Sec. 11.4. Tolerance 2%: the contact time is counted in
  // whole steps of t/100, and 2.87 has three digits.
  const Material m = elastic_frictionless();
  const double radius = 5e-4, speed = 0.3;
  const double mass = m.density * 4.0 / 3.0 * pi * radius * radius * radius;
  const double e_star = m.youngs_modulus / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  const double expected = 2.87 * std::pow((0.5 * mass) * (0.5 * mass) /
                                              (0.5 * radius * e_star * e_star * speed), 0.2);
  const auto hit = head_on(WorldDef{.gravity = Vec3::Zero(), .time_step = expected / 100.0}, m,
                           radius, speed);
  CHECK(hit.contact_time == Approx(expected).epsilon(0.02));
  CHECK(hit.restitution == Approx(1.0).epsilon(0.005));
}

TEST_CASE("World: no damping, no friction: energy drift below 1e-4 over 1e5 steps", "[dem][world]") {
  // Velocity Verlet is symplectic: with a conservative law (Hertz, e = 1, mu = 0) the total
  // energy KE + elastic has a bounded error and no drift. The bound: 1e-4 relative.
  const Material m = elastic_frictionless();
  const double side = 4e-3;
  WorldDef def{.gravity = Vec3::Zero()};
  def.domain = {Vec3::Zero(), Vec3::Constant(side), {true, true, true}};
  World<Sphere> probe(def, {m});
  probe.add(Sphere(5e-4), Pose{});
  def.time_step = 0.02 * probe.critical_time_step();
  World<Sphere> world(def, {m});
  grainpack::Rng rng(99);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      for (int k = 0; k < 2; ++k) {
        const Vec3 at = Vec3(i + 0.5, j + 0.5, k + 0.5) * (side / 2.0);
        const Vec3 v = grainpack::random_unit_vector(rng) * 0.2;
        world.add(Sphere(5e-4), Pose{at}, v);
      }
    }
  }
  world.step(1);
  const double e0 = world.kinetic_energy() + world.elastic_energy();
  double worst = 0.0;
  std::size_t contact_steps = 0;
  for (int block = 0; block < 1000; ++block) {
    for (int i = 0; i < 100; ++i) {
      world.step();
      contact_steps += world.contact_count();
    }
    worst = std::max(worst, std::abs((world.kinetic_energy() + world.elastic_energy()) / e0 - 1.0));
  }
  CHECK(contact_steps > 1000);  // collisions did happen, through the periodic faces too
  CHECK(worst < 1e-4);
}

TEST_CASE("World: a free asymmetric body keeps L and E, and the intermediate axis is unstable", "[dem][world]") {
  // A 3 x 2 x 1 box whose vertices are turned, so its body-frame inertia is not diagonal: the
  // World must find the principal frame. Torque-free: L and E are conserved (rigid_body.hpp);
  // I_x : I_y : I_z = 5 : 10 : 13, so y is the intermediate axis (Landau & Lifshitz Sec. 37).
  const Quat tilt(Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()));
  std::vector<Vec3> corners;
  for (const double x : {-1.5, 1.5}) {
    for (const double y : {-1.0, 1.0}) {
      for (const double z : {-0.5, 0.5}) corners.push_back(tilt * Vec3(x, y, z));
    }
  }
  const auto box = grainpack::ConvexPolyhedron::from_points(corners);
  Material m;
  m.density = 1.0;
  const grainpack::Mat3 inertia = grainpack::Mat3(box.unit_density_inertia());
  REQUIRE(std::abs(inertia(0, 1)) > 1e-3 * inertia.norm());  // really non-diagonal

  for (int axis = 0; axis < 3; ++axis) {
    World<grainpack::ConvexPolyhedron> world(WorldDef{.gravity = Vec3::Zero(), .time_step = 1e-3}, {m});
    const Vec3 spin_axis = tilt * Vec3::Unit(axis);
    const Vec3 omega0 = spin_axis + 1e-3 * (tilt * Vec3(1.0, 1.0, 1.0));
    world.add(box, Pose{}, Vec3::Zero(), omega0);
    const Vec3 l0 = inertia * omega0;
    const double e0 = 0.5 * omega0.dot(l0);
    double worst_l = 0.0, worst_e = 0.0, least_alignment = 1.0;
    for (int i = 0; i < 40000; ++i) {  // t = 40: 1e-3 grows e^(0.48 t) about y
      world.step();
      const Quat q = world.pose(0).orientation;
      const Vec3 w = world.angular_velocity(0);
      const Vec3 l = q * (inertia * (q.conjugate() * w));  // from the body-frame tensor, not the World's L
      worst_l = std::max(worst_l, (l - l0).norm() / l0.norm());
      worst_e = std::max(worst_e, std::abs(0.5 * w.dot(l) / e0 - 1.0));
      least_alignment = std::min(least_alignment, (q * spin_axis).dot(w) / w.norm());
    }
    CHECK(worst_l < 1e-10);
    CHECK(worst_e < 1e-4);
    if (axis == 1) {
      CHECK(least_alignment < -0.9);  // the spin axis has flipped over
    } else {
      CHECK(least_alignment > 0.99);
    }
  }
}

TEST_CASE("World: a host's own shape is steppable with no library change", "[dem][world]") {
  // A capsule, known to grainpack only through the Shape concept, falls on a floor tilted and
  // comes to rest lying down: centroid at its radius, axis horizontal.
  Material m;
  m.restitution = 0.3;
  World<Capsule, Sphere> world(WorldDef{.local_damping = 0.1}, {m});
  world.add_wall({grainpack::Plane::through(Vec3::Zero(), Vec3::UnitZ())});
  const Capsule capsule{2e-3, 1e-3};
  const Quat tilted(Eigen::AngleAxisd(0.4, Vec3::UnitX()));
  const std::size_t id = world.add(capsule, Pose{Vec3(0.0, 0.0, 4e-3), tilted});
  // And a sphere meets it on the way (sphere-capsule by the narrowphase's general path).
  world.add(Sphere(1e-3), Pose{Vec3(0.0, 0.5e-3, 7.5e-3)});
  settle(world, 1e-12, 40000);
  const Pose p = world.pose(id);
  CHECK(p.position.z() == Approx(1e-3).epsilon(0.02));
  CHECK(std::abs((p.orientation * Vec3::UnitZ()).z()) < 0.02);
  CHECK(world.contact_count() >= 1);

  // Two capsules, end on, elastic: equal masses exchange velocities (capsule-capsule by GJK/EPA).
  World<Capsule> pair(WorldDef{.gravity = Vec3::Zero()}, {elastic_frictionless()});
  pair.add(capsule, Pose{Vec3(0.0, 0.0, -3.05e-3)}, Vec3(0.0, 0.0, 0.2));
  pair.add(capsule, Pose{Vec3(0.0, 0.0, 3.05e-3)}, Vec3(0.0, 0.0, -0.2));
  for (int i = 0; i < 3000; ++i) pair.step();
  CHECK(pair.velocity(0).z() == Approx(-0.2).epsilon(0.01));
  CHECK(pair.velocity(1).z() == Approx(0.2).epsilon(0.01));
}

TEST_CASE("World: the walls carry the weight of a settled bed", "[dem][world]") {
  // Static equilibrium: the total force on the walls equals the total weight (Newton's third law
  // through every contact); tolerance 0.5% for the residual motion.
  Material m;
  World<Sphere> world(WorldDef{.local_damping = 0.3}, {m});
  world.add_walls(grainpack::box_walls(Vec3::Zero(), Vec3(4e-3, 4e-3, 20e-3), {.upper = {false, false, true}}));
  grainpack::Rng rng(3);
  double weight = 0.0;
  for (int i = 0; i < 40; ++i) {
    const Vec3 at(grainpack::uniform(rng, 0.6e-3, 3.4e-3), grainpack::uniform(rng, 0.6e-3, 3.4e-3),
                  0.6e-3 + 1.1e-3 * i);
    weight += world.mass(world.add(Sphere(5e-4), Pose{at}));
  }
  settle(world, 1e-14, 100000);
  Vec3 total = Vec3::Zero();
  for (std::size_t w = 0; w < world.walls().size(); ++w) total += world.wall_force(w);
  CHECK(total.z() == Approx(-9.81 * weight).epsilon(0.005));
  CHECK(std::abs(total.x()) < 0.01 * 9.81 * weight);
  CHECK(world.contact_count() >= 40);
  // The contact list agrees with the counters and the wall totals.
  const auto contacts = world.contacts();
  CHECK(contacts.size() == world.contact_count());
  Vec3 listed = Vec3::Zero();
  for (const auto& c : contacts) {
    if (c.with_wall) listed += c.force;
    CHECK(c.overlap > 0.0);
  }
  CHECK((listed - total).norm() < 1e-12 * total.norm());
}

TEST_CASE("World: rolling resistance decelerates a rolling sphere at 5/7 mu_r g", "[dem][world]") {
  // Constant rolling torque mu_r R N on a sphere rolling without slip (I = 2/5 m R^2):
  // m a = -F, I alpha = F R - mu_r R m g, a = alpha R  =>  a = -(5/7) mu_r g (e.g. Ai et al.
  // 2011, Powder Technol. 206:269). Tolerance 3%: the contact settles and slips briefly.
  Material m;
  m.friction = 0.5;
  m.rolling_friction = 0.05;
  World<Sphere> world(WorldDef{}, {m});
  world.add_wall({grainpack::Plane::through(Vec3::Zero(), Vec3::UnitZ())});
  const double radius = 1e-3, speed = 0.1;
  world.add(Sphere(radius), Pose{Vec3(0.0, 0.0, radius - 2e-6)}, Vec3(speed, 0.0, 0.0),
            Vec3(0.0, speed / radius, 0.0));
  world.step(static_cast<std::size_t>(0.01 / world.time_step()));
  const double v0 = world.velocity(0).x(), t0 = world.time();
  world.step(static_cast<std::size_t>(0.1 / world.time_step()));
  const double a = (world.velocity(0).x() - v0) / (world.time() - t0);
  CHECK(a == Approx(-5.0 / 7.0 * 0.05 * 9.81).epsilon(0.03));
  CHECK(world.angular_velocity(0).y() * radius == Approx(world.velocity(0).x()).epsilon(0.01));
}

TEST_CASE("World: a moving wall compresses and its force is reported", "[dem][world]") {
  // A sphere between a fixed floor and a piston moving down: the piston force grows, and with the
  // sphere quasi-static it balances the floor force.
  Material m;
  World<Sphere> world(WorldDef{.gravity = Vec3::Zero(), .local_damping = 0.5}, {m});
  world.add_wall({grainpack::Plane::through(Vec3::Zero(), Vec3::UnitZ())});
  const std::size_t piston = world.add_wall(
      {grainpack::Plane::through(Vec3(0.0, 0.0, 1.0e-3), -Vec3::UnitZ()), Vec3(0.0, 0.0, -1e-3)});
  world.add(Sphere(5e-4), Pose{Vec3(0.0, 0.0, 5e-4)});
  const std::size_t steps = static_cast<std::size_t>(0.05 / world.time_step());  // 50 um stroke
  world.step(steps);
  const double piston_force = world.wall_force(piston).z();
  CHECK(piston_force > 0.0);
  CHECK(world.wall_force(0).z() == Approx(-piston_force).epsilon(0.02));
  CHECK(world.walls()[piston].plane.offset == Approx(-(1.0e-3 - 1e-3 * world.time())).epsilon(1e-9));
}

TEST_CASE("World: contacts work across periodic faces", "[dem][world]") {
  // Two spheres approach each other through the x faces of a periodic cell (gap 0.4 mm at a
  // closing speed of 0.2 m/s: contact after 2 ms); they bounce back, elastic, before meeting
  // again inside the cell.
  WorldDef def{.gravity = Vec3::Zero()};
  def.domain = {Vec3::Zero(), Vec3::Constant(5e-3), {true, false, false}};
  World<Sphere> world(def, {elastic_frictionless()});
  world.add(Sphere(5e-4), Pose{Vec3(0.7e-3, 0.0, 0.0)}, Vec3(-0.1, 0.0, 0.0));
  world.add(Sphere(5e-4), Pose{Vec3(4.3e-3, 0.0, 0.0)}, Vec3(0.1, 0.0, 0.0));
  world.step(static_cast<std::size_t>(4e-3 / world.time_step()));
  CHECK(world.velocity(0).x() == Approx(0.1).epsilon(0.01));
  CHECK(world.velocity(1).x() == Approx(-0.1).epsilon(0.01));
  CHECK(world.pose(0).position.x() >= 0.0);
  CHECK(world.pose(0).position.x() < 5e-3);
}

TEST_CASE("World: blow-ups are reported with particle and step", "[dem][world][input]") {
  const Material m;
  SECTION("runaway velocity") {
    World<Sphere> world(WorldDef{.gravity = Vec3::Zero(), .time_step = 1e-3}, {m});
    world.add(Sphere(5e-4), Pose{Vec3(1.0, 0.0, 0.0)});
    world.add(Sphere(5e-4), Pose{}, Vec3(1.0, 0.0, 0.0));  // 1 mm per step: 2 radii
    CHECK_THROWS_WITH(world.step(5), Catch::Contains("particle 1") && Catch::Contains("step 1") &&
                                         Catch::Contains("lower WorldDef::time_step"));
  }
  SECTION("overlap beyond the limit") {
    World<Sphere> world(WorldDef{.gravity = Vec3::Zero(), .time_step = 1e-6}, {m});
    world.add(Sphere(5e-4), Pose{Vec3(-6e-4, 0.0, 0.0)}, Vec3(100.0, 0.0, 0.0));
    world.add(Sphere(5e-4), Pose{Vec3(6e-4, 0.0, 0.0)}, Vec3(-100.0, 0.0, 0.0));
    // The message says what to change.
    CHECK_THROWS_WITH(world.step(100), Catch::Contains("particles 0 and 1") && Catch::Contains("overlap") &&
                                           Catch::Contains("raise Material::youngs_modulus"));
  }
  SECTION("non-finite state") {
    World<Sphere> world(WorldDef{.gravity = Vec3(0.0, 0.0, -1e308), .time_step = 1e-3}, {m});
    world.add(Sphere(5e-4), Pose{});
    CHECK_THROWS_AS(world.step(10), std::runtime_error);
  }
  SECTION("bad input") {
    CHECK_THROWS_WITH(World<Sphere>(WorldDef{.local_damping = 1.5}), Catch::Contains("local_damping"));
    World<Sphere> world;
    CHECK_THROWS_WITH(world.add(Sphere(1.0), Pose{}, Vec3::Zero(), Vec3::Zero(), 3),
                      Catch::Contains("material"));
    CHECK_THROWS_AS(world.step(), std::invalid_argument);  // automatic step needs particles
  }
}

TEST_CASE("World: a seeded run is bit-for-bit reproducible", "[dem][world]") {
  const auto run = [] {
    World<Sphere, grainpack::Ellipsoid> world(WorldDef{}, {Material{}});
    world.add_walls(grainpack::box_walls(Vec3::Zero(), Vec3(6e-3, 6e-3, 40e-3)));
    grainpack::Rng rng(42);
    for (int i = 0; i < 30; ++i) {
      const Vec3 at(grainpack::uniform(rng, 1e-3, 5e-3), grainpack::uniform(rng, 1e-3, 5e-3), 1e-3 + 1.2e-3 * i);
      const auto q = grainpack::random_unit_quaternion_wxyz(rng);
      if (i % 2 == 0) world.add(Sphere(5e-4), Pose{at});
      else world.add(grainpack::Ellipsoid(6e-4, 4e-4, 3e-4), Pose{at, Quat(q[0], q[1], q[2], q[3])});
    }
    world.step(3000);
    grainpack::detail::Fnv1a64 hash;  // over the raw bytes of the state
    for (std::size_t id = 0; id < world.size(); ++id) {
      const Pose p = world.pose(id);
      const double values[7] = {p.position.x(), p.position.y(), p.position.z(), p.orientation.w(),
                                p.orientation.x(), p.orientation.y(), p.orientation.z()};
      hash.doubles(values, 7);
    }
    return hash.value();
  };
  CHECK(run() == run());
}

TEST_CASE("World: a cube on an incline sticks below arctan(mu) and slides above", "[dem][world]") {
  // Coulomb: a block on a slope of angle theta sticks if tan(theta) < mu, else slides with
  // a = g (sin theta - mu cos theta). The slope is modelled by tilting gravity over a level floor.
  // mu = 0.5: arctan = 26.6 deg; 20 and 35 deg. Tolerance 5% on the sliding acceleration (the
  // single contact point rocks between face centre and leading edge).
  Material m;
  m.friction = 0.5;
  m.restitution = 0.5;
  const double side = 1e-2, g = 9.81, duration = 0.1;
  for (const double degrees : {20.0, 35.0}) {
    const double theta = degrees * pi / 180.0;
    World<grainpack::ConvexPolyhedron> world(
        WorldDef{.gravity = Vec3(g * std::sin(theta), 0.0, -g * std::cos(theta))}, {m});
    world.add_wall({grainpack::Plane::through(Vec3::Zero(), Vec3::UnitZ())});
    const auto cube = grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_1, side);
    world.add(cube, Pose{Vec3(0.0, 0.0, 0.5 * side - 1e-7)});
    // Let the contact load first (a few contact times), then measure the travel.
    world.step(static_cast<std::size_t>(0.01 / world.time_step()));
    const double x0 = world.pose(0).position.x(), t0 = world.time();
    const double v0 = world.velocity(0).x();
    world.step(static_cast<std::size_t>(duration / world.time_step()));
    const double travel = world.pose(0).position.x() - x0;
    const double t = world.time() - t0;
    if (std::tan(theta) < m.friction) {
      // Less than 1% of the frictionless travel (the tangential spring's elastic give remains).
      CHECK(std::abs(travel) < 0.01 * 0.5 * g * std::sin(theta) * t * t);
    } else {
      const double a = g * (std::sin(theta) - m.friction * std::cos(theta));
      CHECK(travel == Approx(v0 * t + 0.5 * a * t * t).epsilon(0.05));
    }
    CHECK(std::abs(world.pose(0).position.z() - 0.5 * side) < 0.02 * side);  // did not tip over
  }
}

TEST_CASE("World: an ellipsoid, a cube and an octahedron come to rest at their lowest height", "[dem][world]") {
  // Dropped in a random orientation onto a floor, a convex body ends on a stable face (polytope)
  // or with its shortest axis vertical (ellipsoid): the centroid at its lowest possible height,
  // the inradius-like distance from centroid to the supporting face. Tolerance 2% (contact
  // overlap and residual rocking).
  Material m;
  m.restitution = 0.3;
  m.friction = 0.5;
  grainpack::Rng rng(17);
  const auto random_orientation = [&] {
    const auto q = grainpack::random_unit_quaternion_wxyz(rng);
    return Quat(q[0], q[1], q[2], q[3]);
  };
  const grainpack::Plane floor = grainpack::Plane::through(Vec3::Zero(), Vec3::UnitZ());
  {
    World<grainpack::Ellipsoid> world(WorldDef{.local_damping = 0.05}, {m});
    world.add_wall({floor});
    world.add(grainpack::Ellipsoid(3e-3, 2e-3, 1e-3), Pose{Vec3(0.0, 0.0, 5e-3), random_orientation()});
    settle(world, 1e-13, 200000);
    CHECK(world.pose(0).position.z() == Approx(1e-3).epsilon(0.02));
    CHECK(std::abs((world.pose(0).orientation * Vec3::UnitZ()).z()) > 0.99);
  }
  {
    const double edge = 4e-3;
    World<grainpack::ConvexPolyhedron> world(WorldDef{.local_damping = 0.05}, {m});
    world.add_wall({floor});
    world.add(grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_1, edge),
              Pose{Vec3(0.0, 0.0, 6e-3), random_orientation()});
    world.add(grainpack::make_polyhedron(grainpack::PolyhedronKind::octahedron_1, edge),
              Pose{Vec3(2e-2, 0.0, 6e-3), random_orientation()});
    settle(world, 1e-13, 200000);
    CHECK(world.pose(0).position.z() == Approx(0.5 * edge).epsilon(0.02));
    CHECK(world.pose(1).position.z() == Approx(edge / std::sqrt(6.0)).epsilon(0.02));  // inradius
  }
}

namespace {

/// Solid fraction of spheres in the box [lo, hi], by point sampling on a regular grid of
/// spacing `step` (error ~ (step/d)^2, under 1e-3 here), with a cell list of side `cell`.
double sampled_solid_fraction(const std::vector<Vec3>& centres, double radius, const Vec3& lo,
                              const Vec3& hi, double step) {
  const double cell = 2.0 * radius;
  const Vec3 origin = lo - Vec3::Constant(cell);
  const Vec3 extent = hi - origin + Vec3::Constant(cell);
  const int nx = static_cast<int>(extent.x() / cell) + 1, ny = static_cast<int>(extent.y() / cell) + 1,
            nz = static_cast<int>(extent.z() / cell) + 1;
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(nx) * ny * nz);
  const auto index = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * ny + y) * nx + x; };
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Vec3 c = (centres[i] - origin) / cell;
    const int x = static_cast<int>(c.x()), y = static_cast<int>(c.y()), z = static_cast<int>(c.z());
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) continue;
    cells[index(x, y, z)].push_back(static_cast<int>(i));
  }
  std::size_t inside = 0, total = 0;
  for (double z = lo.z() + 0.5 * step; z < hi.z(); z += step) {
    for (double y = lo.y() + 0.5 * step; y < hi.y(); y += step) {
      for (double x = lo.x() + 0.5 * step; x < hi.x(); x += step) {
        ++total;
        const Vec3 p(x, y, z);
        const Vec3 c = (p - origin) / cell;
        const int cx = static_cast<int>(c.x()), cy = static_cast<int>(c.y()), cz = static_cast<int>(c.z());
        bool hit = false;
        for (int dz = -1; dz <= 1 && !hit; ++dz) {
          for (int dy = -1; dy <= 1 && !hit; ++dy) {
            for (int dx = -1; dx <= 1 && !hit; ++dx) {
              for (const int i : cells[index(cx + dx, cy + dy, cz + dz)]) {
                if ((centres[static_cast<std::size_t>(i)] - p).squaredNorm() < radius * radius) {
                  hit = true;
                  break;
                }
              }
            }
          }
        }
        inside += hit ? 1 : 0;
      }
    }
  }
  return static_cast<double>(inside) / static_cast<double>(total);
}

}  // namespace

TEST_CASE("World: 1000 poured frictional spheres settle to phi = 0.58-0.62", "[dem][world][slow][.]") {
  // Scott 1960 (Nature 188:908): poured frictional monodisperse spheres pack
  // at about 0.58-0.62. The scene is the DEM code comparison scene S1: d = 1 mm,
  // rho = 2650, E = 1e7, nu = 0.3, e = 0.5, mu = 0.5, 12 x 12 mm box, gravity, dt = 8.9 us,
  // with our own random sequential insertion (2% gaps, at rest) instead of its file. Settled by
  // 0.3 s (kinetic energy ~1e-11 J). phi measured as analyze.py's phi_core: d <= x, y <= L - d,
  // d <= z <= z_top - 2d, z_top the median over 2d x 2d columns of the highest sphere top.
  // Hidden: about 15-30 s in Release; run with `dem_test_world "[slow]"`.
  const double d = 1e-3, r = 0.5e-3, side = 12e-3, height = 40e-3;
  const Material grain{2650.0, 1e7, 0.3, 0.5, 0.5, 0.0};
  World<Sphere> world(WorldDef{.time_step = 8.9e-6}, {grain});
  world.add_walls(grainpack::box_walls(Vec3::Zero(), Vec3(side, side, height), {.upper = {false, false, true}}));
  grainpack::Rng rng(12345);
  std::vector<Vec3> placed;
  while (placed.size() < 1000) {
    const Vec3 p(grainpack::uniform(rng, r, side - r), grainpack::uniform(rng, r, side - r),
                 grainpack::uniform(rng, r, height - r));
    const bool free = std::none_of(placed.begin(), placed.end(), [&](const Vec3& q) {
      return (p - q).squaredNorm() < (1.02 * d) * (1.02 * d);
    });
    if (free) {
      placed.push_back(p);
      world.add(Sphere(r), Pose{p});
    }
  }
  world.step(static_cast<std::size_t>(0.3 / 8.9e-6));
  CHECK(world.kinetic_energy() < 1e-9);

  std::vector<Vec3> centres;
  for (std::size_t i = 0; i < world.size(); ++i) centres.push_back(world.pose(i).position);
  std::vector<double> tops;
  const int columns = static_cast<int>(std::round(side / (2.0 * d)));
  for (int cx = 0; cx < columns; ++cx) {
    for (int cy = 0; cy < columns; ++cy) {
      double top = -1.0;
      for (const Vec3& c : centres) {
        const int ix = std::clamp(static_cast<int>(c.x() / side * columns), 0, columns - 1);
        const int iy = std::clamp(static_cast<int>(c.y() / side * columns), 0, columns - 1);
        if (ix == cx && iy == cy) top = std::max(top, c.z() + r);
      }
      if (top > 0.0) tops.push_back(top);
    }
  }
  std::nth_element(tops.begin(), tops.begin() + tops.size() / 2, tops.end());
  const double z_top = tops[tops.size() / 2];
  const double phi = sampled_solid_fraction(centres, r, Vec3(d, d, d), Vec3(side - d, side - d, z_top - 2.0 * d),
                                            d / 20.0);
  INFO("phi_core = " << phi << ", z_top = " << z_top / d << " d");
  CHECK(phi >= 0.58);
  CHECK(phi <= 0.62);
}

TEST_CASE("Rigid body: an isotropic body turns by |L| dt / I about L", "[dem][world]") {
  // The closed-form rotation (Eigen's angle-axis) against rotate_free's series branch (turns
  // below 1e-2 rad) and its cos/sin branch, from 1e-9 rad to 0.5 rad per step.
  grainpack::Rng rng(5);
  for (int n = 0; n < 1000; ++n) {
    const auto c = grainpack::random_unit_quaternion_wxyz(rng);
    const Quat start(c[0], c[1], c[2], c[3]);
    const Vec3 momentum = grainpack::random_unit_vector(rng) * std::pow(10.0, grainpack::uniform(rng, -9.0, -0.3));
    Quat turned = start;
    grainpack::rotate_free(turned, momentum, Vec3::Constant(0.5), 2.0);
    const Quat expected = Quat(Eigen::AngleAxisd(momentum.norm(), momentum.normalized())) * start;
    CHECK((turned.coeffs() - expected.coeffs()).cwiseAbs().maxCoeff() < 1e-15);
  }
}

TEST_CASE("World: the sphere path gives the contacts of collide() and the contact law", "[dem][world]") {
  // Random spheres of two materials and two sizes, moving and spinning, in a box: every contact
  // the World reports is recomputed from the narrowphase (collide) and contact_force.
  Material soft, stiff;
  stiff.youngs_modulus = 4.0e7;
  stiff.restitution = 0.8;
  stiff.friction = 0.3;
  stiff.density = 5000.0;
  WorldDef def;
  def.gravity = Vec3::Zero();
  World<Sphere> world(def, {soft, stiff});
  grainpack::Rng rng(3);
  for (int i = 0; i < 64; ++i) {  // a jittered 4 x 4 x 4 lattice, pitch 1.1 mm: small overlaps
    const Vec3 jitter = grainpack::random_unit_vector(rng) * 3e-5;
    const Vec3 at = Vec3(i % 4, (i / 4) % 4, i / 16) * 1.1e-3 + jitter;
    world.add(Sphere(i % 2 ? 4e-4 : 6e-4), Pose{at}, grainpack::random_unit_vector(rng) * 0.05,
              grainpack::random_unit_vector(rng) * 100.0, static_cast<std::uint32_t>(i % 3 == 0));
  }
  world.step();  // the equal large spheres start 0.1 mm into each other
  const double dt = world.time_step();
  // The velocities the force evaluation saw were the half-step ones; step once and rebuild
  // them from the recorded forces (v_half = v_end - F h / m).
  const std::vector<grainpack::ContactRecord> before = world.contacts();
  REQUIRE(!before.empty());
  World<Sphere> copy = world;
  copy.step();
  const auto& set = copy.particles<Sphere>();
  std::vector<Vec3> half_v(set.size()), half_w(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) {
    half_v[i] = set.velocity[i] - set.force[i] * (set.inverse_mass[i] * 0.5 * dt);
    half_w[i] = (set.angular_momentum[i] - set.torque[i] * 0.5 * dt) * set.inverse_moments[i][0];
  }
  const std::vector<Material> materials{soft, stiff};
  std::size_t checked = 0;
  for (const auto& c : copy.contacts()) {
    if (c.with_wall) continue;
    const std::size_t i = c.first, j = c.second;  // one type: local index == id
    const Pose pa{set.position[i]}, pb{set.position[j]};
    const grainpack::Contact exact = grainpack::collide(set.shape[i], pa, set.shape[j], pb, def.narrowphase);
    REQUIRE(exact.status == grainpack::ContactStatus::overlap);
    // The World's normal is |delta|-normalised without rescaling: equal to rounding.
    CHECK(c.overlap == Approx(exact.depth).epsilon(1e-12));
    CHECK((c.normal - exact.normal).norm() < 1e-14);
    CHECK((c.point - exact.point).norm() < 1e-15);
    // The normal force does not depend on the tangential history: recompute it from the law.
    const Vec3 arm_a = exact.point - pa.position, arm_b = exact.point - pb.position;
    grainpack::ContactKinematics k;
    k.overlap = exact.depth;
    k.normal = exact.normal;
    k.relative_velocity = half_v[j] + half_w[j].cross(arm_b) - half_v[i] - half_w[i].cross(arm_a);
    k.relative_angular_velocity = half_w[j] - half_w[i];
    k.effective_mass = 1.0 / (set.inverse_mass[i] + set.inverse_mass[j]);
    const double ra = set.contact_radius[i], rb = set.contact_radius[j];
    k.effective_radius = ra * rb / (ra + rb);
    k.velocity_lag = 0.5 * dt;
    const auto law = grainpack::HertzMindlin::from(
        grainpack::combine(materials[set.material[i]], materials[set.material[j]]));
    const double expected = grainpack::contact_force(k, law, Vec3::Zero(), dt).normal_force;
    // Rounding of the rebuilt half-step velocities and of |F_t| leaking into n . F.
    CHECK(c.normal.dot(c.force) == Approx(expected).epsilon(1e-9));
    ++checked;
  }
  CHECK(checked > 10);
}

TEST_CASE("World: a material added mid-run leaves the trajectory unchanged", "[dem][world]") {
  // The World caches per-pair law factors indexed by the material pair; adding a material
  // renumbers that index, so the cache must follow.
  const auto make = [](bool extra_first) {
    Material grain, other;
    other.youngs_modulus = 2.0e7;
    other.friction = 0.2;
    std::vector<Material> materials{grain, other};
    if (extra_first) materials.push_back(Material{});
    World<Sphere> world(WorldDef{}, materials);
    world.add_walls(grainpack::box_walls(Vec3::Zero(), Vec3(5e-3, 5e-3, 20e-3)));
    grainpack::Rng rng(9);
    for (int i = 0; i < 45; ++i) {  // 5 layers of 3 x 3, pitch 1.2 mm, jittered sideways
      const Vec3 jitter(grainpack::uniform(rng, -1e-4, 1e-4), grainpack::uniform(rng, -1e-4, 1e-4), 0.0);
      const Vec3 at = Vec3(1.0 + i % 3, 1.0 + (i / 3) % 3, 0.5 + i / 9) * 1.2e-3 + jitter;
      world.add(Sphere(5e-4), Pose{at}, Vec3::Zero(), Vec3::Zero(), static_cast<std::uint32_t>(i % 2));
    }
    return world;
  };
  auto late = make(false);
  auto early = make(true);
  late.step(1500);
  early.step(1500);
  late.add_material(Material{});
  late.step(1500);
  early.step(1500);
  REQUIRE(late.contact_count() > 4);  // the bed has contacts, so the cached law factors are used
  for (std::size_t id = 0; id < late.size(); ++id) {
    CHECK(late.pose(id).position == early.pose(id).position);
    CHECK(late.velocity(id) == early.velocity(id));
  }
}
