// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdint>
#include <iomanip>
#include <sstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/detail/fnv1a.hpp"
#include "grainpack/packing/insertion.hpp"

using namespace grainpack;

namespace {

/// Brute force over all pairs with the exact narrowphase, minimum image along periodic axes.
template <Shape A, Shape B>
std::size_t overlapping_pairs(const ParticleSet<A>& a, const ParticleSet<B>& b, const Container& box,
                              bool same) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = same ? i + 1 : 0; j < b.size(); ++j) {
      Vec3 xb = b.position[j];
      for (int k = 0; k < 3; ++k) {
        if (!box.periodic[k]) continue;
        const double period = box.upper[k] - box.lower[k];
        xb[k] -= period * std::round((xb[k] - a.position[i][k]) / period);
      }
      const Contact c = collide(a.shape[i], Pose{a.position[i], a.orientation[i]}, b.shape[j],
                                Pose{xb, b.orientation[j]});
      if (c.status != ContactStatus::separated && c.depth > 0.0) ++count;
    }
  }
  return count;
}

/// Particles whose exact extent leaves the box along a walled axis.
template <Shape S>
std::size_t outside(const ParticleSet<S>& set, const Container& box) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const auto [lo, hi] = detail::axis_extents(set.shape[i], set.orientation[i].toRotationMatrix());
    for (int a = 0; a < 3; ++a) {
      if (box.periodic[a]) continue;
      if (set.position[i][a] + lo[a] < box.lower[a] - 1e-12 || set.position[i][a] + hi[a] > box.upper[a] + 1e-12) {
        ++count;
        break;
      }
    }
  }
  return count;
}

/// FNV-1a over the raw bytes of each particle's position, orientation (x, y, z, w) and volume,
/// shape type by shape type.
template <Shape... Ws>
std::uint64_t state_hash(const World<Ws...>& world) {
  detail::Fnv1a64 h;
  detail::for_each_particle_set(world, [&](const auto& set) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      const double volume = set.shape[i].volume();
      h.doubles(set.position[i].data(), 3);
      h.doubles(set.orientation[i].coeffs().data(), 4);
      h.doubles(&volume, 1);
    }
  });
  return h.value();
}

std::string hex(std::uint64_t value) {
  std::ostringstream out;
  out << "0x" << std::hex << std::setw(16) << std::setfill('0') << value << "ull";
  return out.str();
}

}  // namespace

TEST_CASE("Insertion: graded spheres in a walled box, no overlaps, inside", "[packing][insertion]") {
  const Container box{Vec3::Zero(), Vec3(20.0, 20.0, 20.0)};
  World<Sphere> world;
  Rng rng(4);
  auto particles = sample_particles_to_volume(sphere_set(), fuller(1.0, 6.0, 0.5), 0.3 * box.volume(), rng);
  const InsertionResult r = insert_random(world, box, particles, rng);
  CHECK(r.complete);
  CHECK(r.placed == particles.size());
  CHECK(world.size() == particles.size());
  CHECK(r.region_packing_fraction == Approx(solid_volume(world) / box.volume()));
  CHECK(r.region_packing_fraction >= 0.3);
  CHECK(overlapping_pairs(world.particles<Sphere>(), world.particles<Sphere>(), box, true) == 0);
  CHECK(outside(world.particles<Sphere>(), box) == 0);
  // Largest first: the first inserted is the largest.
  CHECK(world.particles<Sphere>().shape.front().radius() >= world.particles<Sphere>().shape.back().radius());
}

TEST_CASE("Insertion: nine-polyhedra mix, periodic sides, exact shapes not bounding spheres",
          "[packing][insertion]") {
  const double side = 20.0;
  const Container box{Vec3::Zero(), Vec3(side, side, 10.0), {true, true, false}};
  World<ConvexPolyhedron> world(with_container(WorldDef{}, box));
  Rng rng(8);
  auto particles = sample_particles_to_volume(nine_polyhedra_set(Table2Column::revised),
                                              uniform_by_volume(1.5, 2.5), 0.22 * box.volume(), rng);
  const InsertionResult r = insert_random(world, box, particles, rng);
  REQUIRE(r.complete);
  const auto& set = world.particles<ConvexPolyhedron>();
  CHECK(overlapping_pairs(set, set, box, true) == 0);
  CHECK(outside(set, box) == 0);
  // At 0.22 the bounding spheres of these angular grains (several times their volume) would
  // not fit: many placed neighbours overlap as spheres, never as polyhedra.
  std::size_t sphere_overlaps = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    for (std::size_t j = i + 1; j < set.size(); ++j) {
      Vec3 d = set.position[j] - set.position[i];
      for (int a = 0; a < 2; ++a) d[a] -= side * std::round(d[a] / side);
      if (d.norm() < set.bounding_radius[i] + set.bounding_radius[j]) ++sphere_overlaps;
    }
  }
  CHECK(sphere_overlaps > set.size() / 10);
}

TEST_CASE("Insertion: into a World that holds other shape types", "[packing][insertion]") {
  const Container box{Vec3::Zero(), Vec3(10.0, 10.0, 10.0)};
  World<Sphere, Ellipsoid> world;
  Rng rng(12);
  insert_random(world, box, sample_particles(sphere_set(), uniform_by_volume(1.0, 2.0), 60, rng), rng);
  const InsertionResult r =
      insert_random(world, box, sample_particles(gravel_ellipsoid_set(), uniform_by_volume(1.0, 2.0), 60, rng), rng);
  CHECK(r.complete);
  CHECK(r.ids.front() == 60);  // ids continue across types
  CHECK(overlapping_pairs(world.particles<Sphere>(), world.particles<Ellipsoid>(), box, false) == 0);
  CHECK(overlapping_pairs(world.particles<Ellipsoid>(), world.particles<Ellipsoid>(), box, true) == 0);
  CHECK(outside(world.particles<Ellipsoid>(), box) == 0);
}

TEST_CASE("Insertion: an impossible target fails clearly with the count placed", "[packing][insertion]") {
  const Container box{Vec3::Zero(), Vec3(6.0, 6.0, 6.0)};
  Rng rng(3);
  // 0.55 is far beyond random sequential addition's 0.38 for spheres.
  const auto particles = sample_particles_to_volume(sphere_set(), uniform_by_volume(1.0, 1.0 + 1e-9),
                                                    0.55 * box.volume(), rng);
  InsertionOptions options;
  options.max_attempts_per_particle = 300;
  World<Sphere> world;
  try {
    insert_random(world, box, particles, rng, options);
    FAIL("no exception");
  } catch (const PackingError& e) {
    CHECK(e.requested() == particles.size());
    CHECK(e.placed() < e.requested());
    CHECK(e.placed() == world.size());  // the placed ones stay
    CHECK_THAT(e.what(), Catch::Contains("placed " + std::to_string(e.placed()) + " of " +
                                         std::to_string(e.requested())));
  }
  options.throw_on_failure = false;
  World<Sphere> partial;
  const InsertionResult r = insert_random(partial, box, particles, rng, options);
  CHECK_FALSE(r.complete);
  CHECK(r.placed == partial.size());
  CHECK(r.placed < particles.size());
}

TEST_CASE("Insertion: the same seed gives the same state, another seed another", "[packing][insertion]") {
  const Container box{Vec3::Zero(), Vec3(8.0, 8.0, 8.0)};
  const auto run = [&](unsigned seed) {
    Rng rng(seed);
    World<ConvexPolyhedron> world;
    insert_random(world, box, sample_particles(cement_octahedron_set(), uniform_by_volume(1.0, 2.0), 80, rng), rng);
    return state_hash(world);
  };
  CHECK(run(21) == run(21));
  CHECK(run(21) != run(22));
}

TEST_CASE("Insertion: seeded runs give the stored bits", "[packing][insertion]") {
  // The placements depend on the random draws and the exact narrowphase only, not on how the
  // bounding-sphere hash finds the candidates: a change of the hash must keep these bits. A
  // change is legitimate only with a change of the draws, the narrowphase or the placement rule.
  // To regenerate, run this test and copy the hashes it prints.
  const auto walled = [] {
    Rng rng(21);
    World<ConvexPolyhedron> world;
    const Container box{Vec3::Zero(), Vec3(8.0, 8.0, 8.0)};
    insert_random(world, box, sample_particles(cement_octahedron_set(), uniform_by_volume(1.0, 2.0), 80, rng), rng);
    return state_hash(world);
  };
  // Periodic sides, polyhedra: neighbours found through the images across the cell faces.
  const auto periodic = [] {
    Rng rng(8);
    const Container box{Vec3::Zero(), Vec3(20.0, 20.0, 8.0), {true, true, false}};
    World<ConvexPolyhedron> world(with_container(WorldDef{}, box));
    insert_random(world, box,
                  sample_particles_to_volume(nine_polyhedra_set(Table2Column::revised), uniform_by_volume(1.0, 2.5),
                                             0.15 * box.volume(), rng),
                  rng);
    return state_hash(world);
  };
  // Graded spheres (three size classes) already in the World, then ellipsoids among them, one
  // periodic axis.
  const auto mixed = [] {
    Rng rng(12);
    const Container box{Vec3::Zero(), Vec3(14.0, 10.0, 10.0), {true, false, false}};
    World<Sphere, Ellipsoid> world(with_container(WorldDef{}, box));
    insert_random(world, box, sample_particles(sphere_set(), fuller(0.4, 2.5, 0.5), 150, rng), rng);
    insert_random(world, box, sample_particles(gravel_ellipsoid_set(), uniform_by_volume(0.8, 1.6), 40, rng), rng);
    return state_hash(world);
  };
  const std::uint64_t hashes[3] = {walled(), periodic(), mixed()};
  INFO("hashes " << hex(hashes[0]) << ", " << hex(hashes[1]) << ", " << hex(hashes[2]));
  CHECK(hashes[0] == 0x9687a01b43fe1e34ull);
  CHECK(hashes[1] == 0xded76f3bbfe3ecb2ull);
  CHECK(hashes[2] == 0x178d4a6ec5f7b058ull);
}

TEST_CASE("Insertion: progress reports and a stop request", "[packing][insertion]") {
  const Container box{Vec3::Zero(), Vec3(10.0, 10.0, 10.0)};
  Rng rng(5);
  World<Sphere> world;
  std::vector<double> done;
  InsertionOptions options;
  options.progress.interval_steps = 10;
  options.progress.callback = [&](const Progress& p) {
    done.push_back(p.fraction_done);
    return done.size() < 3;
  };
  const InsertionResult r =
      insert_random(world, box, sample_particles(sphere_set(), uniform_by_volume(1.0, 1.5), 100, rng), rng, options);
  CHECK(r.stopped);
  CHECK(r.placed == 30);
  REQUIRE(done.size() == 3);
  CHECK(done[0] == Approx(0.1));
  CHECK(done[2] == Approx(0.3));
}

TEST_CASE("Insertion: bad input is rejected", "[packing][insertion]") {
  const Container box{Vec3::Zero(), Vec3(10.0, 10.0, 10.0)};
  Rng rng(1);
  const auto particles = sample_particles(sphere_set(), uniform_by_volume(1.0, 1.5), 5, rng);
  struct Case {
    std::string what;
    std::function<void()> run;
    std::string message;
  };
  const std::vector<Case> cases{
      {"empty box", [&] { World<Sphere> w; insert_random(w, Container{Vec3::Zero(), Vec3(1, 0, 1)}, particles, rng); },
       "container upper - lower along axis 1"},
      {"attempts", [&] { World<Sphere> w; insert_random(w, box, particles, rng, {.max_attempts_per_particle = 0}); },
       "max_attempts_per_particle"},
      {"periodic region, walled World",
       [&] { World<Sphere> w; insert_random(w, Container{box.lower, box.upper, {true, false, false}}, particles, rng); },
       "must be periodic exactly when the World's is"},
      {"period too short",
       [&] {
         const Container tiny{Vec3::Zero(), Vec3(2.0, 10.0, 10.0), {true, false, false}};
         World<Sphere> w(with_container(WorldDef{}, tiny));
         insert_random(w, tiny, particles, rng);
       },
       "periodic length along axis 0"},
      {"open top with periodic z",
       [&] { World<Sphere> w; insert_random(w, Container{box.lower, box.upper, {false, false, true}, true}, particles, rng); },
       "open_top"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    CHECK_THROWS_AS(c.run(), std::invalid_argument);
    CHECK_THROWS_WITH(c.run(), Catch::Contains(c.message));
  }
}

namespace test_insertion {

/// Ids of the particles of type S, in World id order.
template <Shape S, Shape... Ws>
std::vector<std::size_t> ids_of(const World<Ws...>& world) {
  return world.template particles<S>().id;
}

}  // namespace test_insertion

TEST_CASE("Insertion: ellipsoids and polyhedra in one call, largest first across types, no overlaps",
          "[packing][insertion]") {
  const Container box{Vec3::Zero(), Vec3(12.0, 12.0, 12.0)};
  World<Ellipsoid, ConvexPolyhedron> world;
  Rng rng(17);
  const Grading grading = uniform_by_volume(1.0, 2.5);
  auto gravel = sample_particles(gravel_ellipsoid_set(), grading, 50, rng);
  auto rock = sample_particles(nine_polyhedra_set(Table2Column::revised), grading, 50, rng);
  // Tags tell gravel (1) from rock (10 + its Table 2 kind); the World keeps them.
  for (auto& g : gravel) g.tag = 1;
  for (auto& grain : rock) grain.tag = 10 + static_cast<std::uint32_t>(grain.kind);
  ParticleMix mix(std::move(gravel), std::move(rock));
  const InsertionResult r = insert_random(world, box, std::move(mix), rng);
  REQUIRE(r.complete);
  REQUIRE(world.size() == 100);
  for (const std::size_t id : test_insertion::ids_of<Ellipsoid>(world)) CHECK(world.tag(id) == 1);
  for (std::size_t k = 0; k < world.particles<ConvexPolyhedron>().size(); ++k) {
    const std::size_t id = world.particles<ConvexPolyhedron>().id[k];
    CHECK(world.tag(id) >= 10);
    CHECK(world.tag(id) < 19);
  }
  // One density: mass follows volume, and ids follow the insertion order.
  for (std::size_t id = 1; id < world.size(); ++id) CHECK(world.mass(id) <= world.mass(id - 1));
  // Interleaved, not type by type: neither type's ids form one run.
  const auto ellipsoids = test_insertion::ids_of<Ellipsoid>(world);
  REQUIRE(ellipsoids.size() == 50);
  CHECK(ellipsoids.back() - ellipsoids.front() + 1 > ellipsoids.size());
  const auto& e = world.particles<Ellipsoid>();
  const auto& p = world.particles<ConvexPolyhedron>();
  CHECK(overlapping_pairs(e, e, box, true) == 0);
  CHECK(overlapping_pairs(p, p, box, true) == 0);
  CHECK(overlapping_pairs(e, p, box, false) == 0);
  CHECK(outside(e, box) == 0);
  CHECK(outside(p, box) == 0);
  CHECK(r.region_packing_fraction == Approx(solid_volume(world) / box.volume()).epsilon(1e-12));
}

TEST_CASE("Insertion: a second call into an occupied region places grains, the fraction counts all",
          "[packing][insertion]") {
  const Container box{Vec3::Zero(), Vec3(10.0, 10.0, 10.0)};
  World<Sphere, Ellipsoid> world;
  Rng rng(5);
  const InsertionResult first =
      insert_random(world, box, sample_particles(sphere_set(), uniform_by_volume(1.0, 2.0), 120, rng), rng);
  REQUIRE(first.complete);
  const double before = solid_volume(world);
  const InsertionResult second = insert_random(
      world, box, sample_particles(gravel_ellipsoid_set({.elongation_min = 0.6}), uniform_by_volume(1.0, 1.5), 60, rng),
      rng);
  CHECK(second.complete);
  CHECK(second.placed == 60);
  CHECK(second.existing_volume == Approx(before).epsilon(1e-12));
  CHECK(second.region_packing_fraction == Approx(solid_volume(world) / box.volume()).epsilon(1e-12));
  CHECK(second.region_packing_fraction > first.region_packing_fraction);
  CHECK(overlapping_pairs(world.particles<Sphere>(), world.particles<Ellipsoid>(), box, false) == 0);
  CHECK(overlapping_pairs(world.particles<Ellipsoid>(), world.particles<Ellipsoid>(), box, true) == 0);
  // Grains outside the region (here above it) do not count.
  const Container lower_half{Vec3::Zero(), Vec3(10.0, 10.0, 5.0)};
  const InsertionResult none = insert_random(world, lower_half, ParticleMix<Sphere>(), rng);
  CHECK(none.complete);
  CHECK(none.existing_volume > 0.0);
  CHECK(none.existing_volume < solid_volume(world));
}

TEST_CASE("Insertion: a full region fails naming the count placed and the fraction of all grains",
          "[packing][insertion]") {
  const Container box{Vec3::Zero(), Vec3(6.0, 6.0, 6.0)};
  World<Sphere, ConvexPolyhedron> world;
  Rng rng(9);
  const Grading one_size = uniform_by_volume(1.0, 1.0 + 1e-9);
  InsertionOptions options;
  options.max_attempts_per_particle = 300;
  options.throw_on_failure = false;
  // Fill near saturation with spheres, then ask for more spheres and polyhedra in one call.
  insert_random(world, box, sample_particles_to_volume(sphere_set(), one_size, 0.5 * box.volume(), rng), rng,
                options);
  const double existing = solid_volume(world) / box.volume();
  REQUIRE(existing > 0.2);
  ParticleMix mix(sample_particles(sphere_set(), one_size, 40, rng),
                  sample_particles(nine_polyhedra_set(Table2Column::revised), one_size, 40, rng));
  options.throw_on_failure = true;
  const std::size_t size_before = world.size();
  try {
    insert_random(world, box, std::move(mix), rng, options);
    FAIL("no exception");
  } catch (const PackingError& e) {
    CHECK(e.requested() == 80);
    CHECK(e.placed() < 80);
    CHECK(world.size() == size_before + e.placed());
    const std::string message = e.what();
    INFO(message);
    CHECK_THAT(message, Catch::Contains("placed " + std::to_string(e.placed()) + " of 80"));
    // The fraction reached counts the earlier grains: it is at least theirs.
    const auto at = message.find("at region packing fraction ");
    REQUIRE(at != std::string::npos);
    const double reached = std::stod(message.substr(at + 27));
    CHECK(reached >= existing);
    CHECK(reached == Approx(solid_volume(world) / box.volume()).epsilon(1e-12));
    CHECK_THAT(message, Catch::Contains("of it there before this call"));
  }
}

TEST_CASE("Insertion: a one-type call and the same particles as a one-type mix give the same bits",
          "[packing][insertion]") {
  const Container box{Vec3::Zero(), Vec3(8.0, 8.0, 8.0)};
  const auto run = [&](bool as_mix) {
    Rng rng(21);
    World<Sphere, ConvexPolyhedron> world;
    auto particles = sample_particles(cement_octahedron_set(), uniform_by_volume(1.0, 2.0), 60, rng);
    if (as_mix) insert_random(world, box, ParticleMix<ConvexPolyhedron>(std::move(particles)), rng);
    else insert_random(world, box, std::move(particles), rng);
    return state_hash(world);
  };
  CHECK(run(true) == run(false));
}
