// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Determinism: a seeded packing run (random insertion of spheres and Table 2 polyhedra, then
// concurrent compaction with contacts, friction and walls) gives the same bits every time: the
// full particle state is hashed and compared with a stored hash, as Box2D's test_determinism
// does. The stored hash holds for the Release (-O3) and the sanitizer (-O1) builds of .ci/run
// (GCC, x86-64): floating point without -ffast-math and without FMA gives the same results at
// every optimisation level.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <string>
#include <string_view>

#include <catch2/catch.hpp>

#include "grainpack/dem/world.hpp"
#include "grainpack/detail/fnv1a.hpp"
#include "grainpack/packing/compaction.hpp"
#include "grainpack/packing/container.hpp"
#include "grainpack/packing/insertion.hpp"
#include "grainpack/packing/shape_set.hpp"

namespace {

using namespace grainpack;
using PackingWorld = World<Sphere, ConvexPolyhedron>;

/// The stored hash of state_hash(packed_world(2024)). A change is legitimate only with a change
/// of the physics, its numerics or the random draws (contact law, narrowphase, integrator,
/// insertion, compaction, the generator's use); a refactoring must keep the bits. Last change:
/// sphere-polytope nearest points inside a face are projected onto its plane. To regenerate, run this test
/// (ctest --test-dir build -R Determinism --output-on-failure) and copy the "state hash" it prints.
constexpr std::uint64_t stored_hash = 0xbd1294f78ce615f6ull;

/// Positions, orientations (w, x, y, z), velocities and angular velocities of every particle in
/// id order, as raw bytes, plus the time and step count.
std::uint64_t state_hash(const PackingWorld& world) {
  detail::Fnv1a64 h;
  for (std::size_t id = 0; id < world.size(); ++id) {
    const Pose pose = world.pose(id);
    const Vec3 v = world.velocity(id), w = world.angular_velocity(id);
    const double q[4] = {pose.orientation.w(), pose.orientation.x(), pose.orientation.y(), pose.orientation.z()};
    h.doubles(pose.position.data(), 3);
    h.doubles(q, 4);
    h.doubles(v.data(), 3);
    h.doubles(w.data(), 3);
  }
  const double time = world.time();
  const std::uint64_t steps = world.step_count();
  h.doubles(&time, 1);
  h.bytes(&steps, sizeof steps);
  return h.value();
}

std::string hex(std::uint64_t value) {
  std::ostringstream out;
  out << "0x" << std::hex << std::setw(16) << std::setfill('0') << value << "ull";
  return out.str();
}

struct Packed {
  PackingWorld world;
  std::size_t contacts = 0;
};

/// 40 spheres and 20 polyhedra inserted at random into a walled box, then 1500 steps of
/// concurrent compaction (strain 1e-3 per step, so the particles meet, press and slide), the
/// World stepping on `threads` threads.
Packed packed_world(std::uint64_t seed, unsigned threads = 1) {
  const Container box{Vec3::Zero(), Vec3(8e-3, 8e-3, 8e-3)};
  PackingWorld world(with_container(WorldDef{.threads = threads}, box), {Material{2650.0, 5e7, 0.25, 0.4, 0.5, 0.02}});
  world.add_walls(container_walls(box));
  Rng rng(seed);
  const Grading grading = uniform_by_volume(0.8e-3, 1.2e-3);
  insert_random(world, box, sample_particles(sphere_set(), grading, 40, rng), rng);
  insert_random(world, box, sample_particles(nine_polyhedra_set(Table2Column::revised), grading, 20, rng), rng);
  Compaction<Sphere, ConvexPolyhedron> compaction(world, box, {.strain_per_step = 1e-3, .check_interval = 20, .allow_gravity = true});
  compaction.run(1500);
  Packed out{std::move(world), 0};
  out.contacts = out.world.contact_count();
  return out;
}

}  // namespace

TEST_CASE("Determinism: a seeded packing run gives the stored bits", "[determinism]") {
  const Packed first = packed_world(2024);
  REQUIRE(first.world.size() == 60);
  REQUIRE(first.contacts > 0);  // the run exercises the contact history, not only free flight
  const std::uint64_t hash = state_hash(first.world);
  INFO("state hash " << hex(hash) << " (" << first.contacts << " contacts)");

  // Same seed, same process: the same bits.
  const Packed second = packed_world(2024);
  CHECK(state_hash(second.world) == hash);

  // Two threads: the same bits (the World's sums run in the serial order on any thread count).
  CHECK(state_hash(packed_world(2024, 2).world) == hash);

  // Another seed: another structure (the hash sees the state, not only the seed).
  CHECK(state_hash(packed_world(2025).world) != hash);

  // The stored hash: the same bits as when it was recorded, in every build of .ci/run.
  INFO("The stored hash differs: the packing run no longer gives the bits it gave when the "
       "hash was recorded. That is legitimate only with a deliberate change of the physics or "
       "of the random draws (contact law, integrator, broadphase order, insertion, compaction); "
       "then set stored_hash in tests/test_determinism.cpp to the state hash printed above and "
       "say why in the commit. Otherwise find what changed the bits.");
  CHECK(hash == stored_hash);
}

TEST_CASE("Determinism: the state hash is 64-bit FNV-1a (published test vectors)", "[determinism]") {
  // The offset basis is 14695981039346656037: a digit short (1469598103934665603) still
  // reproduces itself, so only the published values catch it.
  const auto of = [](std::string_view text) {
    detail::Fnv1a64 h;
    h.bytes(text.data(), text.size());
    return h.value();
  };
  CHECK(of("") == 0xcbf29ce484222325ull);
  CHECK(of("a") == 0xaf63dc4c8601ec8cull);
  CHECK(of("foobar") == 0x85944171f73967e8ull);
  // Fed in pieces or at once: the same hash.
  detail::Fnv1a64 pieces;
  pieces.bytes("foo", 3);
  pieces.bytes("bar", 3);
  CHECK(pieces.value() == of("foobar"));
}
