// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Threads: the state a World reaches is bit for bit the same on any thread count and with a
// host's own parallel-for, and a run continues bit for bit across a checkpoint whatever the
// thread counts before and after. The state compared is everything save_state writes
// (particles, contact history and records, walls, time and counters).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <future>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/dem/world.hpp"
#include "grainpack/io/checkpoint.hpp"
#include "grainpack/packing/container.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace {

using namespace grainpack;
using ThreadsWorld = World<Sphere, Ellipsoid, ConvexPolyhedron>;

std::vector<unsigned char> threads_state_bytes(const ThreadsWorld& world) {
  CheckpointWriter writer;
  world.save_state(writer);
  return writer.buffer();
}

/// 480 spheres, ellipsoids and Table 2 polyhedra (1-2 mm) rained into a box periodic in x with
/// walls in y and a floor, friction and rolling resistance: every kind of contact a World has,
/// and enough pairs and particles that every loop is split into chunks on two or more threads.
ThreadsWorld threads_scene(unsigned threads, ParallelFor host = {}) {
  const std::size_t across_x = 8, across_y = 5;
  const double spacing = 2.2e-3;  // above every bounding diameter
  const Container box{Vec3::Zero(), Vec3(across_x * spacing, across_y * spacing, 40e-3), {true, false, false}};
  WorldDef def = with_container(WorldDef{}, box);
  def.threads = threads;
  def.parallel_for = std::move(host);
  ThreadsWorld world(def, {Material{2650.0, 5e7, 0.25, 0.4, 0.5, 0.05}});
  world.add_walls(container_walls(box));
  Rng rng(77);
  for (std::size_t n = 0; n < 480; ++n) {
    const Vec3 at((0.5 + n % across_x) * spacing + uniform(rng, -1e-4, 1e-4),
                  (0.5 + (n / across_x) % across_y) * spacing + uniform(rng, -1e-4, 1e-4),
                  (0.5 + static_cast<double>(n / (across_x * across_y))) * spacing);
    const auto q = random_unit_quaternion_wxyz(rng);
    const Pose pose{at, Eigen::Quaterniond(q[0], q[1], q[2], q[3])};
    const double size = uniform(rng, 0.5e-3, 0.8e-3);
    const Vec3 v(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3));
    switch (n % 3) {
      case 0: world.add(Sphere(size), pose, v); break;
      case 1: world.add(Ellipsoid(size, 0.8 * size, 0.6 * size), pose, v); break;
      default:
        world.add(make_polyhedron(all_polyhedron_kinds[n % 9], 0.75 * size), pose, v);
        break;
    }
  }
  return world;
}

/// `steps` steps while the container shrinks by 3e-4 per step (the particles follow
/// homogeneously, as in concurrent compaction): the grains meet, press and slide.
void compress(ThreadsWorld& world, std::size_t steps) {
  for (std::size_t s = 0; s < steps; ++s) {
    world.deform(Vec3(8.8e-3, 5.5e-3, 0.0), Vec3::Constant(1.0 - 3e-4));
    world.step();
  }
}

std::atomic<std::size_t> host_parallel_loops{0};

/// A host's parallel-for that runs the chunks on std::async tasks, last chunk first.
void reversed_async_parallel_for(std::size_t chunks, const std::function<void(std::size_t)>& run) {
  host_parallel_loops.fetch_add(1);
  std::vector<std::future<void>> tasks;
  for (std::size_t c = chunks; c-- > 0;) tasks.push_back(std::async(std::launch::async, [&run, c] { run(c); }));
  for (auto& t : tasks) t.get();
}

}  // namespace

TEST_CASE("Threads: the state is bit for bit the same on 1, 2, 3 and 8 threads", "[dem][threads]") {
  const std::size_t steps = 2000;
  ThreadsWorld serial = threads_scene(1);
  compress(serial, steps);
  REQUIRE(serial.contact_count() > 300);  // the bed has formed: pairs and wall contacts
  REQUIRE(serial.candidate_pair_count() > 1000);
  const auto reference = threads_state_bytes(serial);
  for (const unsigned threads : {2u, 3u, 8u}) {
    INFO(threads << " threads");
    ThreadsWorld world = threads_scene(threads);
    compress(world, steps);
    CHECK(world.contact_count() == serial.contact_count());
    CHECK(world.elastic_energy() == serial.elastic_energy());
    CHECK((threads_state_bytes(world) == reference));
  }
  SECTION("a host's own parallel-for gives the same bits") {
    ThreadsWorld world = threads_scene(4, reversed_async_parallel_for);
    compress(world, steps);
    CHECK(host_parallel_loops.load() > 0);  // the host ran the loops that had more than one chunk
    CHECK((threads_state_bytes(world) == reference));
  }
}

TEST_CASE("Threads: a run checkpointed on 2 threads and continued on 1 is the uninterrupted one",
          "[dem][threads][checkpoint]") {
  const std::size_t half = 500;
  ThreadsWorld uninterrupted = threads_scene(2);
  compress(uninterrupted, 2 * half);

  ThreadsWorld first = threads_scene(2);
  compress(first, half);
  CheckpointWriter writer;
  first.save_state(writer);
  // The same scene on one thread, given the saved state (restore_checkpoint does this from a
  // file; the shapes are the World's own, so they are the same bits).
  ThreadsWorld second = threads_scene(1);
  const ThreadsWorld shapes = threads_scene(1);
  const std::vector<unsigned char> saved = writer.buffer();
  CheckpointReader reader(saved.data(), saved.size(), "in memory");
  reader.keep_shapes(shapes.particles<Sphere>().shape);
  reader.keep_shapes(shapes.particles<Ellipsoid>().shape);
  reader.keep_shapes(shapes.particles<ConvexPolyhedron>().shape);
  second.load_state(reader);
  compress(second, half);
  CHECK((threads_state_bytes(second) == threads_state_bytes(uninterrupted)));

  // And back: the thread count can change on a live World.
  second.set_threads(3);
  compress(uninterrupted, 100);
  compress(second, 100);
  CHECK((threads_state_bytes(second) == threads_state_bytes(uninterrupted)));
}

TEST_CASE("Threads: a blow-up names the pair the serial loop meets first", "[dem][threads]") {
  // Every other pair of spheres overlaps beyond max_overlap: the error must name the first
  // pair in the serial order on every thread count, not whichever thread failed first.
  const auto message = [](unsigned threads) {
    WorldDef def;
    def.gravity = Vec3::Zero();
    def.threads = threads;
    World<Sphere> world(def, {Material{2650.0, 5e7, 0.25, 0.4, 0.5, 0.0}});
    for (int n = 0; n < 2000; ++n) {
      world.add(Sphere(1e-3), Pose{Vec3(3e-3 * n, 0.0, 0.0)});
      if (n % 2 == 1) world.add(Sphere(1e-3), Pose{Vec3(3e-3 * n + 1.2e-3, 0.0, 0.0)});
    }
    try {
      world.step();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string serial = message(1);
  CHECK_THAT(serial, Catch::Contains("particles 1 and 2 overlap"));
  CHECK(message(2) == serial);
  CHECK(message(8) == serial);
}

TEST_CASE("Threads: bad thread counts are refused", "[dem][threads]") {
  WorldDef def;
  def.threads = 5000;
  CHECK_THROWS_WITH(World<Sphere>(def), Catch::Contains("threads"));
  World<Sphere> world;
  CHECK_THROWS_WITH(world.set_threads(5000), Catch::Contains("threads"));
  CHECK(resolve_thread_count(0) >= 1);
  CHECK(resolve_thread_count(3) == 3);
}
