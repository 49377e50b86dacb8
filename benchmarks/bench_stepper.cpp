// SPDX-License-Identifier: GPL-3.0-or-later
// What it measures:
// - BM_Step<Shape>/N/T: wall time per particle-step (counter time_per_particle_step) of
//   World::step() on T threads (WorldDef::threads) for a bed of N particles in four layers (spheres d = 1 mm; ellipsoids
//   1.2 : 1 : 0.8 mm; regular octahedra of 1 mm volume-equivalent diameter) landing under gravity
//   on a floor, x and y periodic, Hertz-Mindlin (E = 1e7 Pa, e = 0.5, mu = 0.5), at 0.2 of the
//   Rayleigh step. Timed after 2000 steps, once the layers have landed (counter
//   contacts_per_particle). N = 1e3 and 1e4; 1e5 with GRAINPACK_BENCH_LARGE=1 in the environment.
//   T = 1, 2, 3, 4: the speed-up of T threads is the ratio of the T = 1 row to the T row; on a
//   machine with fewer cores than T the row shows the cost of oversubscription.
// - BM_EnergyError/percent: the accuracy-cost trade of the step: a periodic gas of 27 elastic,
//   frictionless spheres (a conservative system) run for 0.02 s at time_step = percent% of the
//   Rayleigh step; counter max_relative_energy_error next to the time.
// - BM_PeerSceneS1: the DEM code comparison scene S1 (1000 spheres poured into
//   a 12 x 12 x 40 mm box, 56,180 steps of 8.9 us), run once if GRAINPACK_PEER_S1 names its
//   init_S1.xyz; writes the final x y z r to GRAINPACK_PEER_OUT when set (for analyze.py).
//   Counters: time_per_particle_step (wall time of the 56,180 steps / (N x steps)), the final
//   contacts and candidate pairs, and the number of neighbour-list rebuilds.
// - BM_PeerScenePolyhedraP1: scene P1 of the same comparison (500 regular octahedra of 1 mm
//   volume-equivalent diameter poured into a 10 x 10 mm box, walls at x, y = 0 and L and a floor,
//   time step 8.9 us), run once if GRAINPACK_PEER_P1 names its states (x y z qw qx qy qz per
//   line, m; from peers/yade_polyhedra_p1.py --generate, or a final state of either code for a
//   settled bed); GRAINPACK_PEER_P1_STEPS sets the steps (default 20,000); writes the final states
//   to GRAINPACK_PEER_OUT when set. Counters: time_per_particle_step (wall time of the steps /
//   (N x steps)), final contacts and overlaps (relative to the volume-equivalent radius).
// - Both peer scenes step on GRAINPACK_BENCH_THREADS threads (default 1).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "grainpack/dem/world.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace {

using grainpack::Pose;
using grainpack::Vec3;

const grainpack::Material grain{2650.0, 1.0e7, 0.3, 0.5, 0.5, 0.0};

template <class S>
S make_shape();
template <>
grainpack::Sphere make_shape<grainpack::Sphere>() {
  return grainpack::Sphere(0.5e-3);
}
template <>
grainpack::Ellipsoid make_shape<grainpack::Ellipsoid>() {
  return grainpack::Ellipsoid(0.6e-3, 0.5e-3, 0.4e-3);
}
template <>
grainpack::ConvexPolyhedron make_shape<grainpack::ConvexPolyhedron>() {
  // Regular octahedron of volume pi/6 mm^3 (d_eq = 1 mm): V = sqrt(2)/3 a^3.
  const double edge = std::cbrt(std::numbers::pi / 6.0 * 3.0 / std::sqrt(2.0)) * 1e-3;
  return grainpack::make_polyhedron(grainpack::PolyhedronKind::octahedron_1, edge);
}

/// A bed of `count` particles, four layers on a jittered lattice (spacing one bounding diameter)
/// over a floor, periodic in x and y, randomly oriented; run 2000 steps so that the layers have
/// landed and formed a contact network.
template <class S>
grainpack::World<S> settled_bed(std::size_t count) {
  const S shape = make_shape<S>();
  const double spacing = 2.0 * shape.bounding_radius();
  const auto across = static_cast<std::size_t>(std::ceil(std::sqrt(count / 4.0)));
  const double side = across * spacing;
  grainpack::WorldDef def;
  def.domain = {Vec3::Zero(), Vec3(side, side, 1.0), {true, true, false}};
  grainpack::World<S> world(def, {grain});
  world.add_wall({grainpack::Plane::through(Vec3::Zero(), Vec3::UnitZ())});
  grainpack::Rng rng(2015);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t x = i % across, y = (i / across) % across, z = i / (across * across);
    const Vec3 jitter(grainpack::uniform(rng, -0.02, 0.02), grainpack::uniform(rng, -0.02, 0.02), 0.0);
    const Vec3 at = (Vec3(x + 0.5, y + 0.5, z + 0.5) + jitter) * spacing;
    const auto q = grainpack::random_unit_quaternion_wxyz(rng);
    world.add(shape, Pose{at, Eigen::Quaterniond(q[0], q[1], q[2], q[3])});
  }
  world.step(2000);
  return world;
}

template <class S>
void BM_Step(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  auto world = settled_bed<S>(count);
  world.set_threads(static_cast<unsigned>(state.range(1)));
  constexpr std::size_t steps = 100;
  for (auto _ : state) world.step(steps);
  state.counters["time_per_particle_step"] = benchmark::Counter(
      static_cast<double>(count * steps),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["contacts_per_particle"] =
      static_cast<double>(world.contact_count()) / static_cast<double>(count);
  state.counters["narrowphase_failures"] = static_cast<double>(world.narrowphase_failures());
}

void sizes(benchmark::internal::Benchmark* b) {
  std::vector<std::int64_t> counts{1000, 10000};
  const char* large = std::getenv("GRAINPACK_BENCH_LARGE");
  if (large != nullptr && std::string(large) == "1") counts.push_back(100000);
  b->ArgsProduct({counts, {1, 2, 3, 4}})->ArgNames({"N", "threads"})->UseRealTime()->Unit(benchmark::kMillisecond);
}

BENCHMARK_TEMPLATE(BM_Step, grainpack::Sphere)->Apply(sizes);
BENCHMARK_TEMPLATE(BM_Step, grainpack::Ellipsoid)->Apply(sizes);
BENCHMARK_TEMPLATE(BM_Step, grainpack::ConvexPolyhedron)->Apply(sizes);

void BM_EnergyError(benchmark::State& state) {
  const double fraction = static_cast<double>(state.range(0)) / 100.0;
  grainpack::Material elastic = grain;
  elastic.restitution = 1.0;
  elastic.friction = 0.0;
  const double side = 4.5e-3;
  double worst = 0.0;
  for (auto _ : state) {
    grainpack::WorldDef def{.gravity = Vec3::Zero()};
    def.domain = {Vec3::Zero(), Vec3::Constant(side), {true, true, true}};
    grainpack::World<grainpack::Sphere> probe(def, {elastic});
    probe.add(grainpack::Sphere(0.5e-3), Pose{});
    def.time_step = fraction * probe.critical_time_step();
    grainpack::World<grainpack::Sphere> world(def, {elastic});
    grainpack::Rng rng(7);
    for (int i = 0; i < 27; ++i) {
      const Vec3 at = Vec3(i % 3 + 0.5, (i / 3) % 3 + 0.5, i / 9 + 0.5) * (side / 3.0);
      world.add(grainpack::Sphere(0.5e-3), Pose{at}, grainpack::random_unit_vector(rng) * 0.3);
    }
    world.step();
    const double e0 = world.kinetic_energy() + world.elastic_energy();
    const auto steps = static_cast<std::size_t>(0.02 / world.time_step());
    worst = 0.0;
    for (std::size_t i = 0; i < steps; ++i) {
      world.step();
      worst = std::max(worst, std::abs((world.kinetic_energy() + world.elastic_energy()) / e0 - 1.0));
    }
  }
  state.counters["max_relative_energy_error"] = worst;
  state.counters["fraction_of_rayleigh_step"] = fraction;
}
BENCHMARK(BM_EnergyError)->Arg(40)->Arg(20)->Arg(10)->Arg(5)->Arg(2)->Unit(benchmark::kMillisecond);

/// Threads of the peer scenes: GRAINPACK_BENCH_THREADS, default 1 (the peers run on one core).
unsigned peer_threads() {
  const char* text = std::getenv("GRAINPACK_BENCH_THREADS");
  return text == nullptr ? 1u : static_cast<unsigned>(std::strtoul(text, nullptr, 10));
}

void BM_PeerSceneS1(benchmark::State& state) {
  const char* path = std::getenv("GRAINPACK_PEER_S1");
  if (path == nullptr) {
    state.SkipWithError("set GRAINPACK_PEER_S1 to the scene's init_S1.xyz (x y z r per line, m)");
    for (auto _ : state) {
    }
    return;
  }
  constexpr double side = 12.0e-3, height = 40.0e-3;
  constexpr std::size_t steps = 56180;
  std::size_t count = 0;
  for (auto _ : state) {
    state.PauseTiming();
    grainpack::World<grainpack::Sphere> world(grainpack::WorldDef{.time_step = 8.9e-6, .threads = peer_threads()}, {grain});
    world.add_walls(grainpack::box_walls(Vec3::Zero(), Vec3(side, side, height),
                                         {.upper = {false, false, true}}));
    std::FILE* in = std::fopen(path, "r");
    if (in == nullptr) {
      state.SkipWithError("cannot open GRAINPACK_PEER_S1");
      break;
    }
    char line[512];
    while (std::fgets(line, sizeof line, in) != nullptr) {
      double x, y, z, r;
      if (line[0] != '#' && std::sscanf(line, "%lf %lf %lf %lf", &x, &y, &z, &r) == 4) {
        world.add(grainpack::Sphere(r), Pose{Vec3(x, y, z)});
      }
    }
    std::fclose(in);
    count = world.size();
    state.ResumeTiming();
    world.step(steps);
    state.PauseTiming();
    state.counters["final_kinetic_energy_J"] = world.kinetic_energy();
    state.counters["contacts"] = static_cast<double>(world.contact_count());
    state.counters["candidate_pairs"] = static_cast<double>(world.candidate_pair_count());
    state.counters["neighbor_rebuilds"] = static_cast<double>(world.neighbor_rebuilds());
    if (const char* out_path = std::getenv("GRAINPACK_PEER_OUT")) {
      if (std::FILE* out = std::fopen(out_path, "w")) {
        std::fprintf(out, "# x y z r (grainpack, scene S1 after %zu steps)\n", steps);
        const auto& spheres = world.particles<grainpack::Sphere>();
        for (std::size_t i = 0; i < spheres.size(); ++i) {
          std::fprintf(out, "%.9e %.9e %.9e %.9e\n", spheres.position[i].x(), spheres.position[i].y(),
                       spheres.position[i].z(), spheres.shape[i].radius());
        }
        std::fclose(out);
      }
    }
    state.ResumeTiming();
  }
  state.counters["time_per_particle_step"] = benchmark::Counter(
      static_cast<double>(count * steps),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PeerSceneS1)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

void BM_PeerScenePolyhedraP1(benchmark::State& state) {
  const char* path = std::getenv("GRAINPACK_PEER_P1");
  if (path == nullptr) {
    state.SkipWithError("set GRAINPACK_PEER_P1 to the scene's initial states (x y z qw qx qy qz, m)");
    for (auto _ : state) {
    }
    return;
  }
  constexpr double side = 10.0e-3, height = 40.0e-3;
  const char* steps_text = std::getenv("GRAINPACK_PEER_P1_STEPS");
  const std::size_t steps = steps_text != nullptr ? std::strtoul(steps_text, nullptr, 10) : 20000;
  const auto octahedron = make_shape<grainpack::ConvexPolyhedron>();
  std::size_t count = 0;
  for (auto _ : state) {
    state.PauseTiming();
    grainpack::World<grainpack::ConvexPolyhedron> world(grainpack::WorldDef{.time_step = 8.9e-6, .threads = peer_threads()},
                                                        {grain});
    world.add_walls(grainpack::box_walls(Vec3::Zero(), Vec3(side, side, height),
                                         {.upper = {false, false, true}}));
    std::FILE* in = std::fopen(path, "r");
    if (in == nullptr) {
      state.SkipWithError("cannot open GRAINPACK_PEER_P1");
      break;
    }
    char line[512];
    while (std::fgets(line, sizeof line, in) != nullptr) {
      double x, y, z, qw, qx, qy, qz;
      if (line[0] != '#' &&
          std::sscanf(line, "%lf %lf %lf %lf %lf %lf %lf", &x, &y, &z, &qw, &qx, &qy, &qz) == 7) {
        world.add(octahedron, Pose{Vec3(x, y, z), Eigen::Quaterniond(qw, qx, qy, qz).normalized()});
      }
    }
    std::fclose(in);
    count = world.size();
    state.ResumeTiming();
    world.step(steps);
    state.PauseTiming();
    const auto overlaps = world.overlap_statistics();
    state.counters["final_kinetic_energy_J"] = world.kinetic_energy();
    state.counters["contacts"] = static_cast<double>(world.contact_count());
    state.counters["mean_overlap_rel"] = overlaps.mean_relative;
    state.counters["max_overlap_rel"] = overlaps.max_relative;
    state.counters["narrowphase_failures"] = static_cast<double>(world.narrowphase_failures());
    if (const char* out_path = std::getenv("GRAINPACK_PEER_OUT")) {
      if (std::FILE* out = std::fopen(out_path, "w")) {
        std::fprintf(out, "# x y z qw qx qy qz (grainpack, scene P1 after %zu steps)\n", steps);
        const auto& set = world.particles<grainpack::ConvexPolyhedron>();
        for (std::size_t i = 0; i < set.size(); ++i) {
          const Vec3& p = set.position[i];
          const Eigen::Quaterniond& q = set.orientation[i];
          std::fprintf(out, "%.9e %.9e %.9e %.9e %.9e %.9e %.9e\n", p.x(), p.y(), p.z(), q.w(), q.x(),
                       q.y(), q.z());
        }
        std::fclose(out);
      }
    }
    state.ResumeTiming();
  }
  state.counters["time_per_particle_step"] = benchmark::Counter(
      static_cast<double>(count * steps),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PeerScenePolyhedraP1)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
