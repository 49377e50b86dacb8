// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/packing/compaction.hpp"
#include "grainpack/packing/deposition.hpp"
#include "grainpack/packing/uniaxial.hpp"
#include "support/motion_hash.hpp"

using namespace grainpack;

namespace test_uniaxial {

const Material grain{2650.0, 1e7, 0.3, 0.5, 0.5, 0.0};

/// Vertical force of the grains on wall `wall` summed from the contact records, N.
template <Shape... Ws>
double wall_load(const World<Ws...>& world, std::size_t wall) {
  double load = 0.0;
  for (const ContactRecord& c : world.contacts()) {
    if (c.with_wall && c.second == wall) load += c.force.z();
  }
  return load;
}

/// A bed of `count` grains of `set` (sizes 0.9-1.1 mm) poured under gravity into `box`.
template <Shape S>
struct PouredBed {
  Container box;
  World<S> world;
  DepositionResult poured;
  PouredBed(const ShapeSet<S>& set, std::size_t count, const Container& mould, unsigned threads = 1,
            double time_step = 8.9e-6)
      : box(mould),
        world(with_container(WorldDef{.time_step = time_step, .local_damping = 0.2, .threads = threads}, box),
              {grain}) {
    Rng rng(7);
    DepositionOptions pour;
    pour.kinetic_energy_ratio = 1e-5;
    poured = deposit(world, box, sample_particles(set, uniform_by_volume(0.9e-3, 1.1e-3), count, rng), rng, pour);
  }
  double area() const { return box.extent().x() * box.extent().y(); }
};

/// 4 x 4 mm, periodic sides (spheres); 5 x 5 mm, walled sides (a mould for polyhedra, whose
/// bounding radius is too large for a 4 mm period).
const Container periodic_sides{Vec3::Zero(), Vec3(4e-3, 4e-3, 6e-3), {true, true, false}};
const Container walled_mould{Vec3::Zero(), Vec3(5e-3, 5e-3, 8e-3)};

}  // namespace test_uniaxial

TEST_CASE("Uniaxial: a poured bed of spheres pressed to a target stress under gravity", "[packing][uniaxial]") {
  test_uniaxial::PouredBed<Sphere> bed(sphere_set(), 50, test_uniaxial::periodic_sides);
  REQUIRE(bed.poured.status == DepositionStatus::settled);
  UniaxialOptions options;
  options.target_stress = 1000.0;  // about 20 times the bed's own weight per area
  options.strain_per_step = 1e-4;
  std::size_t reports = 0;
  options.progress.interval_steps = 500;
  options.progress.callback = [&](const Progress& p) {
    ++reports;
    CHECK(p.fraction_done >= 0.0);
    CHECK(p.fraction_done <= 1.0);
    return true;
  };
  const UniaxialResult r = compact_uniaxial(bed.world, bed.box, options);
  INFO("poured " << bed.poured.bulk_packing_fraction << ", pressed " << r.packing_fraction << ", stress " << r.stress
                 << " Pa after " << r.steps << " steps");
  CHECK(r.status == UniaxialStatus::reached_stress);
  CHECK(reports > 0);
  CHECK(bed.world.gravity().z() < 0.0);  // gravity stayed on
  CHECK(r.packing_fraction > bed.poured.bulk_packing_fraction + 0.02);
  CHECK(r.packing_fraction > r.start_packing_fraction);
  // The stress at the end within the tolerance, from the wall force and from the contact records.
  CHECK(r.stress == Approx(options.target_stress).epsilon(options.stress_tolerance));
  CHECK(test_uniaxial::wall_load(bed.world, r.piston) / bed.area() == Approx(r.stress).epsilon(1e-9));
  CHECK(bed.world.walls()[r.piston].velocity == Vec3::Zero());  // the piston stops at the end
  CHECK(r.packing_fraction == Approx(solid_volume(bed.world) / (bed.area() * r.piston_height)).epsilon(1e-12));
}

TEST_CASE("Uniaxial: a poured bed of polyhedra pressed to a target stress", "[packing][uniaxial]") {
  test_uniaxial::PouredBed<ConvexPolyhedron> bed(nine_polyhedra_set(Table2Column::revised), 30, test_uniaxial::walled_mould);
  REQUIRE(bed.poured.status == DepositionStatus::settled);
  UniaxialOptions options;
  options.target_stress = 1000.0;
  options.strain_per_step = 1e-4;
  const UniaxialResult r = compact_uniaxial(bed.world, bed.box, options);
  INFO("poured " << bed.poured.bulk_packing_fraction << ", pressed " << r.packing_fraction << ", stress " << r.stress
                 << " Pa after " << r.steps << " steps");
  CHECK(r.status == UniaxialStatus::reached_stress);
  CHECK(r.packing_fraction > r.start_packing_fraction);
  CHECK(r.packing_fraction > bed.poured.bulk_packing_fraction);
  CHECK(r.stress == Approx(options.target_stress).epsilon(options.stress_tolerance));
  CHECK(test_uniaxial::wall_load(bed.world, r.piston) / bed.area() == Approx(r.stress).epsilon(1e-9));
}

TEST_CASE("Uniaxial: a mixed pour, then the servo holds a stress, same bits on 1 and 2 threads",
          "[packing][uniaxial][deposition]") {
  const Container box{Vec3::Zero(), Vec3(5e-3, 5e-3, 8e-3), {true, true, false}};
  const Grading grading = uniform_by_volume(0.9e-3, 1.1e-3);
  struct Outcome {
    std::uint64_t hash;
    UniaxialResult pressed;
  };
  const auto run = [&](unsigned threads) {
    World<Sphere, Ellipsoid> world(
        with_container(WorldDef{.time_step = 8.9e-6, .local_damping = 0.2, .threads = threads}, box), {test_uniaxial::grain});
    Rng rng(11);
    DepositionOptions pour;
    pour.kinetic_energy_ratio = 1e-3;
    pour.insertion_fraction = 0.3;
    ParticleMix mix(sample_particles(sphere_set(), grading, 14, rng),
                    sample_particles(gravel_ellipsoid_set({.elongation_min = 0.6}), grading, 10, rng));
    const DepositionResult poured = deposit(world, box, std::move(mix), rng, pour);
    REQUIRE(poured.status == DepositionStatus::settled);
    REQUIRE(poured.insertion.complete);
    CHECK(poured.insertion.requested == 24);
    CHECK(world.particles<Ellipsoid>().size() == 10);
    UniaxialOptions options;
    options.control = PistonControl::stress;
    options.target_stress = 500.0;
    options.strain_per_step = 1e-4;
    const UniaxialResult pressed = compact_uniaxial(world, box, options);
    INFO("poured " << poured.steps << " steps, pressed " << pressed.steps << " steps to " << pressed.stress << " Pa");
    CHECK(pressed.status == UniaxialStatus::reached_stress);
    CHECK(pressed.stress == Approx(options.target_stress).epsilon(options.stress_tolerance));
    CHECK(pressed.packing_fraction > pressed.start_packing_fraction);
    return Outcome{grainpack_test::motion_hash(world), pressed};
  };
  const Outcome one = run(1), two = run(2);
  CHECK(one.hash == two.hash);
  CHECK(one.pressed.steps == two.pressed.steps);
  CHECK(one.pressed.stress == two.pressed.stress);
}

TEST_CASE("Uniaxial: pressed at a strain rate to a packing fraction target", "[packing][uniaxial]") {
  test_uniaxial::PouredBed<Sphere> bed(sphere_set(), 50, test_uniaxial::periodic_sides);
  UniaxialCompaction<Sphere> probe(bed.world, bed.box, {.target_stress = 1.0});
  const double start = probe.fraction();
  UniaxialOptions options;
  options.target_packing_fraction = start + 0.03;  // the piston presses on the grains there
  options.strain_per_step = 1e-4;
  const UniaxialResult r = UniaxialCompaction<Sphere>(bed.world, bed.box, options).run();
  INFO("start " << start << ", end " << r.packing_fraction << " after " << r.steps << " steps, stress " << r.stress);
  CHECK(r.status == UniaxialStatus::reached_packing_fraction);
  CHECK(r.packing_fraction == Approx(options.target_packing_fraction).epsilon(1e-9));
  CHECK(r.stress > 0.0);
  CHECK(r.piston == probe.state().piston);  // the piston added by the first is found again
  CHECK(bed.world.walls().size() == 2);     // floor and piston
}

TEST_CASE("Uniaxial: a target the grains cannot take stops at the overlap limit", "[packing][uniaxial]") {
  test_uniaxial::PouredBed<Sphere> bed(sphere_set(), 50, test_uniaxial::periodic_sides);
  UniaxialOptions options;
  options.target_stress = 1e6;  // overlaps of several percent at E = 10 MPa
  options.strain_per_step = 1e-3;
  options.overlap_limit = 0.03;
  const UniaxialResult r = compact_uniaxial(bed.world, bed.box, options);
  CHECK(r.status == UniaxialStatus::overlap_limit);
  CHECK(r.stress < options.target_stress);
  CHECK(r.overlaps.max_relative > options.overlap_limit);
  CHECK(r.overlaps.max_relative < bed.world.def().max_overlap);
}

TEST_CASE("Uniaxial: bad options are rejected naming the parameter", "[packing][uniaxial]") {
  World<Sphere> world(WorldDef{}, {test_uniaxial::grain});
  world.add(Sphere(0.5e-3), Pose{Vec3(2e-3, 2e-3, 0.5e-3)});
  const Container box{Vec3::Zero(), Vec3(4e-3, 4e-3, 4e-3)};
  struct Case {
    std::string what;
    UniaxialOptions options;
    std::string message;
  };
  const std::vector<Case> cases{
      {"no target", {}, "target_stress and target_packing_fraction are both 0"},
      {"stress control without a stress", {.control = PistonControl::stress}, "target_stress = 0 is invalid; allowed: > 0"},
      {"negative stress", {.target_stress = -1.0}, "target_stress = -1 is invalid"},
      {"fraction 1", {.target_packing_fraction = 1.0}, "target_packing_fraction = 1 is invalid"},
      {"fraction with stress control", {.control = PistonControl::stress, .target_stress = 10.0, .target_packing_fraction = 0.6},
       "target_packing_fraction = 0.6 is invalid; allowed: 0 with PistonControl::stress"},
      {"strain", {.target_stress = 10.0, .strain_per_step = 0.1}, "strain_per_step = 0.1 is invalid; allowed: (0, 0.01]"},
      {"band", {.target_stress = 10.0, .servo_band = 0.0}, "servo_band = 0 is invalid"},
      {"tolerance", {.target_stress = 10.0, .stress_tolerance = 1.0}, "stress_tolerance = 1 is invalid"},
      {"ratio", {.target_stress = 10.0, .kinetic_energy_ratio = std::nan("")}, "kinetic_energy_ratio = nan is invalid"},
      {"overlap", {.target_stress = 10.0, .overlap_limit = 0.5}, "overlap_limit = 0.5 is invalid"},
      {"interval", {.target_stress = 10.0, .check_interval = 0}, "check_interval = 0 is invalid"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    CHECK_THROWS_AS(UniaxialCompaction<Sphere>(world, box, c.options), std::invalid_argument);
    CHECK_THROWS_WITH(UniaxialCompaction<Sphere>(world, box, c.options),
                      Catch::StartsWith("UniaxialCompaction: ") && Catch::Contains(c.message));
  }
  const Container periodic_z{Vec3::Zero(), Vec3(4e-3, 4e-3, 4e-3), {false, false, true}};
  World<Sphere> periodic(with_container(WorldDef{}, periodic_z), {test_uniaxial::grain});
  periodic.add(Sphere(0.5e-3), Pose{Vec3(2e-3, 2e-3, 2e-3)});
  CHECK_THROWS_WITH(compact_uniaxial(periodic, periodic_z, {.target_stress = 10.0}), Catch::Contains("no floor"));
  World<Sphere> empty(WorldDef{}, {test_uniaxial::grain});
  CHECK_THROWS_WITH(compact_uniaxial(empty, box, {.target_stress = 10.0}), Catch::Contains("no particles"));
}

TEST_CASE("Gravity: one World pours, then gravity goes off for an isotropic compaction", "[packing][uniaxial][compaction]") {
  test_uniaxial::PouredBed<Sphere> bed(sphere_set(), 30, test_uniaxial::periodic_sides);
  // With gravity on, the isotropic compaction refuses and says what to do.
  CHECK_THROWS_AS(Compaction<Sphere>(bed.world, bed.box, {}), std::invalid_argument);
  CHECK_THROWS_WITH(Compaction<Sphere>(bed.world, bed.box, {}),
                    Catch::Contains("gravity is on") && Catch::Contains("World::set_gravity") &&
                        Catch::Contains("compact_uniaxial"));
  CHECK_THROWS_WITH(bed.world.set_gravity(Vec3(0.0, std::nan(""), 0.0)),
                    Catch::Contains("World::set_gravity: gravity.y = nan is invalid"));
  CHECK(bed.world.gravity() == Vec3(0.0, 0.0, -9.81));  // unchanged by the refused call
  bed.world.set_gravity(Vec3::Zero());
  CHECK(bed.world.def().gravity == Vec3::Zero());  // where a checkpoint reads it
  Compaction<Sphere> compaction(bed.world, bed.box, {.strain_per_step = 1e-4});
  CHECK(compaction.run(50).status == CompactionStatus::running);
  // The weight is gone from the next force evaluation: a free grain feels nothing.
  World<Sphere> free(WorldDef{.time_step = 1e-5}, {test_uniaxial::grain});
  free.add(Sphere(0.5e-3), Pose{Vec3::Zero()});
  free.step(1);
  CHECK(free.force(0).z() == Approx(-9.81 * free.mass(0)).epsilon(1e-12));
  free.set_gravity(Vec3(1.0, 0.0, 0.0));
  free.step(1);
  CHECK(free.force(0).x() == Approx(free.mass(0)).epsilon(1e-12));
  CHECK(free.force(0).z() == 0.0);
}
