// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/packing/deposition.hpp"

using namespace grainpack;

namespace {

const Material grain{2650.0, 1e7, 0.3, 0.5, 0.5, 0.0};  // the peers' scene S1 material

}  // namespace

TEST_CASE("Deposition: poured frictional spheres settle loose, 0.58-0.62", "[packing][deposition][slow][.]") {
  // Scott 1960 (Nature 188:908): poured frictional monodisperse spheres
  // 0.58-0.62. 800 spheres of 1 mm, 8 x 8 mm periodic sides (no wall effect), S1's material,
  // core slab two diameters from the floor and the surface. Hidden: about 20-40 s in Release.
  const Container box{Vec3::Zero(), Vec3(8e-3, 8e-3, 8e-3), {true, true, false}};
  World<Sphere> world(with_container(WorldDef{.time_step = 8.9e-6}, box), {grain});
  Rng rng(2024);
  const auto particles = sample_particles(sphere_set(), uniform_by_volume(1e-3, 1e-3 * (1 + 1e-9)), 800, rng);
  const DepositionResult r = deposit(world, box, particles, rng);
  INFO("core phi " << r.packing_fraction << ", bulk " << r.bulk_packing_fraction << ", bed " << r.bed_height
                   << " m, " << r.steps << " steps, " << r.wall_seconds << " s");
  CHECK(r.status == DepositionStatus::settled);
  CHECK(r.packing_fraction >= 0.58);
  CHECK(r.packing_fraction <= 0.62);
}

TEST_CASE("Deposition: a small bed settles on the floor under gravity", "[packing][deposition]") {
  const Container box{Vec3::Zero(), Vec3(5e-3, 5e-3, 5e-3), {true, true, false}};
  World<Sphere> world(with_container(WorldDef{.time_step = 8.9e-6, .local_damping = 0.2}, box), {grain});
  Rng rng(7);
  const auto particles = sample_particles(sphere_set(), uniform_by_volume(0.9e-3, 1.1e-3), 60, rng);
  DepositionOptions options;
  options.kinetic_energy_ratio = 1e-5;
  const DepositionResult r = deposit(world, box, particles, rng, options);
  INFO("bulk " << r.bulk_packing_fraction << ", bed " << r.bed_height << ", steps " << r.steps);
  CHECK(r.status == DepositionStatus::settled);
  CHECK(r.insertion.complete);
  // Settled: every particle rests above the floor, the bed is a few layers and loose.
  for (std::size_t i = 0; i < world.size(); ++i) CHECK(world.pose(i).position.z() > 0.4e-3);
  CHECK(r.bed_height > 2e-3);
  CHECK(r.bed_height < 6e-3);
  CHECK(r.bulk_packing_fraction > 0.4);
  CHECK(r.bulk_packing_fraction < 0.66);
  CHECK(r.overlaps.max_relative < 0.05);
}

TEST_CASE("Deposition: a second pour lands on the first, the measures count every grain", "[packing][deposition]") {
  const Container box{Vec3::Zero(), Vec3(5e-3, 5e-3, 5e-3), {true, true, false}};
  World<Sphere> world(with_container(WorldDef{.time_step = 8.9e-6, .local_damping = 0.2}, box), {grain});
  Rng rng(7);
  const Grading grading = uniform_by_volume(0.9e-3, 1.1e-3);
  DepositionOptions options;
  options.kinetic_energy_ratio = 1e-4;
  const DepositionResult first = deposit(world, box, sample_particles(sphere_set(), grading, 40, rng), rng, options);
  REQUIRE(first.status == DepositionStatus::settled);
  // Ten grains: a cloud thinner than a grain, raised to one bounding diameter.
  const DepositionResult second = deposit(world, box, sample_particles(sphere_set(), grading, 10, rng), rng, options);
  INFO("beds " << first.bed_height << " and " << second.bed_height << " m");
  CHECK(second.insertion.complete);
  CHECK(second.insertion.placed == 10);
  CHECK(world.size() == 50);
  CHECK(world.walls().size() == 1);  // the floor, not added twice
  CHECK(second.status == DepositionStatus::settled);
  CHECK(second.bed_height > first.bed_height);
  CHECK(second.bulk_packing_fraction == Approx(solid_volume(world) / (25e-6 * second.bed_height)).epsilon(1e-12));
  for (std::size_t i = 0; i < world.size(); ++i) CHECK(world.pose(i).position.z() > 0.4e-3);
  CHECK(second.overlaps.max_relative < 0.05);
}

TEST_CASE("Deposition: slab packing fraction is exact for spheres, ellipsoids and polyhedra",
          "[packing][deposition]") {
  // A slab through whole particles and through cut ones: exact volumes summed over two slabs
  // that share a face give the whole, and a slab holding everything gives solid_volume.
  const Container box{Vec3::Zero(), Vec3(10.0, 10.0, 10.0)};
  World<Sphere, Ellipsoid, ConvexPolyhedron> world;
  Rng rng(3);
  insert_random(world, box, sample_particles(sphere_set(), uniform_by_volume(1.0, 2.0), 15, rng), rng);
  insert_random(world, box, sample_particles(gravel_ellipsoid_set(), uniform_by_volume(1.0, 2.0), 15, rng), rng);
  insert_random(world, box, sample_particles(nine_polyhedra_set(Table2Column::guo), uniform_by_volume(1.0, 2.0), 15, rng),
                rng);
  const double area_height = 100.0;
  const double lower = slab_packing_fraction(world, box, 0.0, 4.3) * area_height * 4.3;
  const double upper = slab_packing_fraction(world, box, 4.3, 10.0) * area_height * 5.7;
  CHECK(lower + upper == Approx(solid_volume(world)).epsilon(1e-12));
  CHECK(slab_packing_fraction(world, box, -1.0, 11.0) * area_height * 12.0 == Approx(solid_volume(world)).epsilon(1e-14));
  // One sphere cut in half by the plane through its centre.
  World<Sphere> one;
  one.add(Sphere(1.0), Pose{Vec3(5.0, 5.0, 5.0)});
  CHECK(slab_packing_fraction(one, box, 0.0, 5.0) * area_height * 5.0 == Approx(2.0 / 3.0 * std::numbers::pi));
  // A cube tilted by 45 degrees about x, cut through its centre: half its volume.
  World<ConvexPolyhedron> cube;
  cube.add(make_polyhedron(PolyhedronKind::hexahedron_1, 2.0),
           Pose{Vec3(5.0, 5.0, 5.0), Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1.0, 0.3, 0.0).normalized()))});
  CHECK(slab_packing_fraction(cube, box, 0.0, 5.0) * area_height * 5.0 == Approx(4.0).epsilon(1e-12));
}

TEST_CASE("Deposition: bad input is rejected", "[packing][deposition]") {
  const Container box{Vec3::Zero(), Vec3(5e-3, 5e-3, 5e-3), {true, true, false}};
  Rng rng(1);
  const auto particles = sample_particles(sphere_set(), uniform_by_volume(1e-3, 1.2e-3), 5, rng);
  struct Case {
    std::string what;
    std::function<void()> run;
    std::string message;
  };
  const std::vector<Case> cases{
      {"no gravity",
       [&] {
         World<Sphere> w(with_container(WorldDef{.gravity = Vec3::Zero()}, box), {grain});
         deposit(w, box, particles, rng);
       },
       "gravity.z"},
      {"insertion fraction",
       [&] {
         World<Sphere> w(with_container(WorldDef{}, box), {grain});
         deposit(w, box, particles, rng, {.insertion_fraction = 0.5});
       },
       "insertion_fraction"},
      {"ratio",
       [&] {
         World<Sphere> w(with_container(WorldDef{}, box), {grain});
         deposit(w, box, particles, rng, {.kinetic_energy_ratio = -1.0});
       },
       "kinetic_energy_ratio"},
      {"domain",
       [&] {
         World<Sphere> w(WorldDef{}, {grain});
         deposit(w, box, particles, rng);
       },
       "periodic axes differ"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    CHECK_THROWS_AS(c.run(), std::invalid_argument);
    CHECK_THROWS_WITH(c.run(), Catch::Contains(c.message));
  }
}

TEST_CASE("Deposition: a pour too soft for its fall is refused before the first step, naming the remedy",
          "[packing][deposition]") {
  // 40 spheres of 1 mm into a 5 mm box: a cloud of 4.2 mm (insertion fraction 0.2), fall speed
  // up to 0.29 m/s. At E = 1e3 Pa two grains would overlap by 0.92 of their radius there, past
  // the blow-up limit 0.25; the message gives the modulus for 0.05 (youngs_modulus_for_overlap).
  const Container box{Vec3::Zero(), Vec3(5e-3, 5e-3, 5e-3), {true, true, false}};
  Rng rng(5);
  const auto particles = sample_particles(sphere_set(), uniform_by_volume(1e-3, 1e-3 * (1 + 1e-9)), 40, rng);
  const double cloud = detail::volume_of(particles) / (25e-6 * 0.2), speed = std::sqrt(2.0 * 9.81 * cloud);
  Material soft = grain;
  soft.youngs_modulus = 1e3;
  REQUIRE(relative_hertz_impact_overlap(soft, speed) > 0.25);
  World<Sphere> world(with_container(WorldDef{.time_step = 1e-5}, box), {soft});
  const std::string stiff = detail::to_text(youngs_modulus_for_overlap(1.0, soft.density, speed, 0.05, soft.poisson_ratio));
  CHECK_THROWS_AS(deposit(world, box, particles, rng), std::invalid_argument);
  CHECK_THROWS_WITH(deposit(world, box, particles, rng),
                    Catch::Contains("Material::youngs_modulus of material 0 (1000 Pa) to at least " + stiff) &&
                        Catch::Contains("WorldDef::max_overlap = 0.25") &&
                        Catch::Contains("insertion_fraction"));
  CHECK(world.size() == 0);  // refused before anything was added
  CHECK(world.walls().empty());
  // The linear law: the overlap v sqrt(m* / k_n) of the largest grain.
  World<Sphere> linear(with_container(WorldDef{.time_step = 1e-5, .contact_law = ContactLawKind::linear_spring_dashpot,
                                               .linear_normal_stiffness = 1e-3},
                                      box),
                       {grain});
  CHECK_THROWS_WITH(deposit(linear, box, particles, rng), Catch::Contains("WorldDef::linear_normal_stiffness"));
  // Stiff enough: the same pour is accepted and settles.
  World<Sphere> ok(with_container(WorldDef{.time_step = 8.9e-6, .local_damping = 0.2}, box), {grain});
  CHECK(deposit(ok, box, particles, rng).status == DepositionStatus::settled);
}
