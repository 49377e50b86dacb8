// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/io/checkpoint.hpp"
#include "grainpack/packing/compaction.hpp"
#include "grainpack/packing/deposition.hpp"
#include "grainpack/packing/insertion.hpp"
#include "grainpack/packing/uniaxial.hpp"
#include "support/motion_hash.hpp"

using namespace grainpack;

namespace test_mould {

const Material grain{2650.0, 1e7, 0.3, 0.5, 0.5, 0.0};  // the peers' scene S1 material
const Grading millimetre = uniform_by_volume(0.9e-3, 1.1e-3);

double area(const CylinderContainer& c) { return std::numbers::pi * c.radius * c.radius; }

/// Pairs of the World's grains that overlap by the exact narrowphase (brute force).
template <Shape... Ws>
std::size_t overlapping_pairs(const World<Ws...>& world) {
  std::size_t count = 0;
  detail::for_each_particle_set(world, [&](const auto& a) {
    detail::for_each_particle_set(world, [&](const auto& b) {
      for (std::size_t i = 0; i < a.size(); ++i) {
        for (std::size_t j = 0; j < b.size(); ++j) {
          if (!(a.id[i] < b.id[j])) continue;  // each pair once
          const Contact c = collide(a.shape[i], Pose{a.position[i], a.orientation[i]}, b.shape[j],
                                    Pose{b.position[j], b.orientation[j]});
          if (c.status != ContactStatus::separated && c.depth > 0.0) ++count;
        }
      }
    });
  });
  return count;
}

/// Grains the mould does not hold wholly.
template <Shape... Ws, class M>
std::size_t not_held(const World<Ws...>& world, const M& mould) {
  std::size_t count = 0;
  detail::for_each_particle_set(world, [&](const auto& set) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      if (!holds(mould, set.shape[i], Pose{set.position[i], set.orientation[i]})) ++count;
    }
  });
  return count;
}

/// 60 spheres of about 1 mm poured into a cylinder of radius 2.5 mm and height 4 mm (a bed of
/// about 3 mm).
struct SphereBed {
  CylinderContainer mould{2, Vec3(0.0, 0.0, 0.0), 2.5e-3, 4e-3, true};
  World<Sphere> world{WorldDef{.time_step = 8.9e-6, .local_damping = 0.2}, {grain}};
  DepositionResult poured;
  SphereBed() {
    Rng rng(3);
    DepositionOptions pour;
    pour.kinetic_energy_ratio = 1e-5;
    pour.insertion_fraction = 0.2;  // random sequential addition into a narrow mould stalls near 0.28
    poured = deposit(world, mould, sample_particles(sphere_set(), test_mould::millimetre, 60, rng), rng, pour);
  }
};

/// Whether the isotropic compaction accepts a container of type C (it must not take a mould).
template <class C>
concept compacts_isotropically = requires(World<Sphere>& world, const C& c) { compact(world, c); };
/// Whether deposit accepts a container of type C.
template <class C>
concept pours_into = requires(World<Sphere>& world, const C& c, ParticleMix<Sphere> mix, Rng& rng) {
  deposit(world, c, mix, rng);
};

}  // namespace test_mould

static_assert(test_mould::compacts_isotropically<Container>);
static_assert(!test_mould::compacts_isotropically<CylinderContainer>, "a mould is pressed: compact_uniaxial");
static_assert(!test_mould::compacts_isotropically<ConvexContainer>, "a mould is pressed: compact_uniaxial");
static_assert(test_mould::pours_into<Container> && test_mould::pours_into<CylinderContainer>);
static_assert(!test_mould::pours_into<ConvexContainer>, "deposit into a convex mould is not provided");

TEST_CASE("Mould: insertion into a cylinder (any axis) or a convex mould puts every grain inside, apart",
          "[packing][mould][insertion]") {
  Rng rng(5);
  SECTION("a cylinder lying along x, two calls, ellipsoids and polyhedra") {
    const CylinderContainer mould{0, Vec3(1e-3, -2e-3, 3e-3), 4e-3, 9e-3, false};
    World<Ellipsoid, ConvexPolyhedron> world;
    ParticleMix mix(sample_particles(gravel_ellipsoid_set(), test_mould::millimetre, 40, rng),
                    sample_particles(cement_octahedron_set(), test_mould::millimetre, 40, rng));
    const InsertionResult first = insert_random(world, mould, std::move(mix), rng);
    REQUIRE(first.complete);
    CHECK(first.existing_volume == 0.0);
    // A second call counts the grains found in the mould.
    const InsertionResult second =
        insert_random(world, mould, sample_particles(gravel_ellipsoid_set(), test_mould::millimetre, 20, rng), rng);
    REQUIRE(second.complete);
    REQUIRE(world.size() == 100);
    INFO("fractions " << first.region_packing_fraction << " then " << second.region_packing_fraction
                      << ", attempts " << first.attempts << " and " << second.attempts);
    CHECK(test_mould::not_held(world, mould) == 0);
    CHECK(test_mould::overlapping_pairs(world) == 0);
    CHECK(second.existing_volume == Approx(first.placed_volume).epsilon(1e-12));
    CHECK(second.region_packing_fraction == Approx(solid_volume(world) / mould.volume()).epsilon(1e-12));
    CHECK(second.region_packing_fraction == Approx(container_packing_fraction(world, mould)).epsilon(1e-12));
    // Some placements landed in the bounding box's corners, outside the round mould.
    CHECK(first.attempts > first.placed);
  }
  SECTION("a triangular prism of planes (a convex mould)") {
    const double side = 12e-3, depth = 8e-3;
    std::vector<Plane> planes{Plane::through(Vec3::Zero(), Vec3::UnitY()),
                              Plane::through(Vec3::Zero(), Vec3(std::sqrt(3.0), -1.0, 0.0)),
                              Plane::through(Vec3(side, 0.0, 0.0), Vec3(-std::sqrt(3.0), -1.0, 0.0)),
                              Plane::through(Vec3::Zero(), Vec3::UnitZ()),
                              Plane::through(Vec3(0.0, 0.0, depth), -Vec3::UnitZ())};
    const ConvexContainer mould(planes);
    World<Sphere, ConvexPolyhedron> world;
    ParticleMix mix(sample_particles(sphere_set(), test_mould::millimetre, 30, rng),
                    sample_particles(cement_octahedron_set(), test_mould::millimetre, 30, rng));
    const InsertionResult r = insert_random(world, mould, std::move(mix), rng);
    REQUIRE(r.complete);
    CHECK(test_mould::not_held(world, mould) == 0);
    CHECK(test_mould::overlapping_pairs(world) == 0);
    CHECK(r.region_packing_fraction == Approx(solid_volume(world) / mould.volume()).epsilon(1e-12));
    CHECK(mould.volume() == Approx(std::sqrt(3.0) / 4.0 * side * side * depth).epsilon(1e-12));
  }
}

TEST_CASE("Mould: a mixed pour into a cylinder settles inside it, a second pour lands on the first",
          "[packing][mould][deposition]") {
  // D / d = 7: a narrow lab mould in grain diameters.
  const CylinderContainer mould{2, Vec3(1e-3, 2e-3, -1e-3), 3.5e-3, 10e-3, true};
  World<Ellipsoid, ConvexPolyhedron> world(WorldDef{.time_step = 8.9e-6, .local_damping = 0.2}, {test_mould::grain});
  Rng rng(13);
  DepositionOptions pour;
  pour.kinetic_energy_ratio = 1e-4;
  pour.insertion_fraction = 0.3;
  pour.core_margin = 1e-3;  // one grain: a bed of a few grains still has a core
  ParticleMix mix(sample_particles(gravel_ellipsoid_set({.elongation_min = 0.6}), test_mould::millimetre, 60, rng),
                  sample_particles(cement_octahedron_set(), test_mould::millimetre, 60, rng));
  const DepositionResult first = deposit(world, mould, std::move(mix), rng, pour);
  INFO("first: bed " << first.bed_height << " m, bulk " << first.bulk_packing_fraction << ", core "
                     << first.packing_fraction << ", " << first.steps << " steps, " << first.wall_seconds << " s");
  REQUIRE(first.status == DepositionStatus::settled);
  REQUIRE(first.insertion.complete);
  CHECK(world.size() == 120);
  CHECK(world.walls().size() == 2);  // the side wall and the floor; the top is open
  for (std::size_t i = 0; i < world.size(); ++i) CHECK(mould.contains(world.pose(i).position));
  // A loose pour of frictional (mu = 0.5) non-spherical grains: between random loose packing of
  // spheres (0.55) and the densest random packings of ellipsoids (about 0.7), lowered by the
  // wall zone of a mould 7 grains wide and, for the bulk, by the rough free surface.
  CHECK(first.packing_fraction > 0.45);
  CHECK(first.packing_fraction < 0.70);
  CHECK(first.bulk_packing_fraction > 0.35);
  CHECK(first.bulk_packing_fraction < first.packing_fraction);
  CHECK(first.bulk_packing_fraction ==
        Approx(solid_volume(world) / (test_mould::area(mould) * first.bed_height)).epsilon(1e-12));
  CHECK(first.overlaps.max_relative < 0.05);

  const DepositionResult second = deposit(
      world, mould, sample_particles(gravel_ellipsoid_set({.elongation_min = 0.6}), test_mould::millimetre, 30, rng),
      rng, pour);
  INFO("second: bed " << second.bed_height << " m, bulk " << second.bulk_packing_fraction << ", "
                      << second.steps << " steps");
  REQUIRE(second.status == DepositionStatus::settled);
  CHECK(second.insertion.placed == 30);
  CHECK(world.size() == 150);
  CHECK(world.walls().size() == 2);  // not added twice
  CHECK(second.bed_height > first.bed_height);
  for (std::size_t i = 0; i < world.size(); ++i) CHECK(mould.contains(world.pose(i).position));
  CHECK(second.bulk_packing_fraction ==
        Approx(solid_volume(world) / (test_mould::area(mould) * second.bed_height)).epsilon(1e-12));
}

TEST_CASE("Mould: a piston presses a cylinder's bed to a packing fraction, stress = force / (pi r^2)",
          "[packing][mould][uniaxial]") {
  test_mould::SphereBed bed;
  REQUIRE(bed.poured.status == DepositionStatus::settled);
  UniaxialOptions options;
  // The piston ends 4% below the bed's median surface: it must press the grains.
  options.target_packing_fraction = 1.04 * bed.poured.bulk_packing_fraction;
  options.strain_per_step = 1e-4;
  UniaxialCompaction<Sphere> compaction(bed.world, bed.mould, options);
  const std::size_t piston = compaction.state().piston;
  // An open mould's piston starts on the highest grain.
  const double start_height = compaction.height();
  CHECK(start_height == Approx(detail::highest_top(bed.world) - bed.mould.base.z()).epsilon(1e-15));
  CHECK(compaction.state().area == Approx(test_mould::area(bed.mould)).epsilon(1e-15));
  const UniaxialResult r = compaction.run();
  INFO("start " << r.start_packing_fraction << ", end " << r.packing_fraction << " after " << r.steps
                << " steps, stress " << r.stress << " Pa, " << r.wall_seconds << " s");
  CHECK(r.status == UniaxialStatus::reached_packing_fraction);
  CHECK(r.packing_fraction == Approx(options.target_packing_fraction).epsilon(1e-9));
  CHECK(r.packing_fraction == Approx(solid_volume(bed.world) / (test_mould::area(bed.mould) * r.piston_height))
                                  .epsilon(1e-12));
  CHECK(r.start_packing_fraction ==
        Approx(solid_volume(bed.world) / (test_mould::area(bed.mould) * start_height)).epsilon(1e-12));
  CHECK(r.piston == piston);
  CHECK(r.stress > 0.0);
  CHECK(r.stress == Approx(bed.world.wall_force(piston).z() / test_mould::area(bed.mould)).epsilon(1e-12));
  REQUIRE(bed.world.walls().size() == 3);  // side wall, floor, piston
  CHECK(bed.world.walls()[piston].kind == WallKind::plane);
  CHECK(bed.world.walls()[piston].plane.normal == Vec3(0.0, 0.0, -1.0));
  for (std::size_t i = 0; i < bed.world.size(); ++i) CHECK(bed.mould.contains(bed.world.pose(i).position));
}

TEST_CASE("Mould: a piston in a cylinder continues from a checkpoint bit for bit", "[packing][mould][uniaxial]") {
  test_mould::SphereBed bed;
  REQUIRE(bed.poured.status == DepositionStatus::settled);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("grainpack_mould_" + std::to_string(grainpack_test::motion_hash(bed.world)));
  std::filesystem::create_directories(dir);
  save_checkpoint(dir / "poured.gpck", bed.world);
  UniaxialOptions options;
  options.control = PistonControl::strain_rate;  // down to the stress, then the servo holds it
  options.target_stress = 200.0;                 // about 5 times the bed's weight per area
  // A wide band: the few grains of this bed, held by the wall's friction, are stiff enough for
  // the default band's full speed to overshoot the stress at every step.
  options.servo_band = 1.0;
  options.strain_per_step = 1e-4;

  auto whole_world = load_checkpoint<World<Sphere>>(dir / "poured.gpck");
  const UniaxialResult whole = compact_uniaxial(whole_world, bed.mould, options);

  auto first = load_checkpoint<World<Sphere>>(dir / "poured.gpck");
  UniaxialCompaction<Sphere> part(first, bed.mould, options);
  REQUIRE(part.run(1500).status == UniaxialStatus::running);
  save_checkpoint(dir / "pressing.gpck", first, part.state());
  UniaxialState state;
  auto second = load_checkpoint<World<Sphere>>(dir / "pressing.gpck", state);
  const UniaxialResult rest = UniaxialCompaction<Sphere>(second, state, options).run();
  std::filesystem::remove_all(dir);
  INFO("whole: " << whole.steps << " steps to " << whole.packing_fraction << ", " << whole.stress << " Pa");
  CHECK(whole.status == UniaxialStatus::reached_stress);
  CHECK(whole.stress == Approx(options.target_stress).epsilon(options.stress_tolerance));
  CHECK(state.area == Approx(test_mould::area(bed.mould)).epsilon(1e-15));
  CHECK(second.walls()[1].kind == WallKind::plane);
  CHECK(second.walls()[0].kind == WallKind::cylinder);
  CHECK(rest.status == whole.status);
  CHECK(rest.steps == whole.steps);
  CHECK(rest.stress == whole.stress);
  CHECK(rest.packing_fraction == whole.packing_fraction);
  CHECK(grainpack_test::motion_hash(second) == grainpack_test::motion_hash(whole_world));
}

TEST_CASE("Mould: bad moulds are rejected naming the parameter and the allowed values", "[packing][mould]") {
  using Catch::Contains;
  World<Sphere> world(WorldDef{}, {test_mould::grain});
  Rng rng(1);
  const auto spheres = [&] { return sample_particles(sphere_set(), test_mould::millimetre, 3, rng); };
  const CylinderContainer good{2, Vec3::Zero(), 3e-3, 6e-3, true};
  CylinderContainer bad_axis = good, bad_radius = good, lying = good;
  bad_axis.axis = 3;
  bad_radius.radius = -1e-3;
  lying.axis = 0;
  REQUIRE_THROWS_AS(insert_random(world, bad_axis, spheres(), rng), std::invalid_argument);
  REQUIRE_THROWS_WITH(insert_random(world, bad_axis, spheres(), rng),
                      Contains("axis = 3") && Contains("0, 1 or 2"));
  REQUIRE_THROWS_WITH(insert_random(world, bad_radius, spheres(), rng),
                      Contains("radius = -0.001") && Contains("> 0"));
  REQUIRE_THROWS_AS(deposit(world, lying, spheres(), rng), std::invalid_argument);
  REQUIRE_THROWS_WITH(deposit(world, lying, spheres(), rng), Contains("axis = 0") && Contains("allowed: 2"));
  REQUIRE_THROWS_WITH(deposit(world, bad_radius, spheres(), rng), Contains("radius = -0.001"));
  CHECK(world.size() == 0);  // nothing inserted by a refused call

  world.add(Sphere(0.5e-3), Pose{Vec3(0.0, 0.0, 0.5e-3)});
  UniaxialOptions press;
  press.target_stress = 100.0;
  REQUIRE_THROWS_AS(compact_uniaxial(world, lying, press), std::invalid_argument);
  REQUIRE_THROWS_WITH(compact_uniaxial(world, lying, press), Contains("axis = 0") && Contains("allowed: 2"));
  REQUIRE_THROWS_WITH(compact_uniaxial(world, bad_radius, press), Contains("radius = -0.001"));
  CylinderContainer flat = good;
  flat.height = 0.0;
  REQUIRE_THROWS_WITH(compact_uniaxial(world, flat, press), Contains("height = 0"));
  CHECK(world.walls().empty());  // a refused call adds no wall

  // A periodic World has no room for a mould, which has walls all round.
  const Container periodic{Vec3::Constant(-5e-3), Vec3::Constant(5e-3), {true, true, false}};
  World<Sphere> wrapped(with_container(WorldDef{}, periodic), {test_mould::grain});
  REQUIRE_THROWS_WITH(insert_random(wrapped, good, spheres(), rng), Contains("periodic along axis 0"));
}
