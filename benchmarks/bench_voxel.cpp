// SPDX-License-Identifier: GPL-3.0-or-later
//
// What it measures: the time to voxelise 1000 cement grains (random octahedra, one per cell of
// a 10 x 10 x 10 lattice in a periodic unit cube, turned at random, so they never overlap and
// the exact solid fraction is their volume over the cube's) at 50^3 ... 300^3 voxels, next to
// the relative error of the image's solid fraction against the exact one; and the time of
// phase_connectivity (pore phase) on the same images. On exit it prints the numbers as a
// Markdown table.
// Run: build/benchmarks/bench_voxel --benchmark_counters_tabular=true

#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <utility>

#include <benchmark/benchmark.h>

#include "grainpack/analysis/structure.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/random_octahedron.hpp"
#include "grainpack/structure/voxel_image.hpp"

namespace {

using grainpack::ConvexPolyhedron;
using grainpack::Vec3;

struct Row {
  double voxelize_ms = 0.0;
  double connectivity_ms = 0.0;
  double fraction_error = 0.0;
};

struct Table {
  std::map<int, Row> rows;
  ~Table() {
    if (rows.empty()) return;
    std::printf("\n| voxels per edge | voxels per grain size | solid fraction rel. error | voxelize (ms) | "
                "phase_connectivity (ms) |\n|---|---|---|---|---|\n");
    for (const auto& [n, row] : rows) {
      std::printf("| %d | %.1f | %.2e | %.1f | %.1f |\n", n, n * 0.08, row.fraction_error, row.voxelize_ms,
                  row.connectivity_ms);
    }
  }
};
Table table;

/// 1000 random octahedra of size 0.08 (cell 0.1), one per lattice cell, periodic unit cube.
struct Grains {
  grainpack::PackedStructure<ConvexPolyhedron> structure;
  double exact_fraction = 0.0;
  Grains() {
    structure.domain = grainpack::PeriodicDomain{Vec3::Zero(), Vec3::Ones(), {true, true, true}};
    grainpack::Rng rng(7);
    double solid = 0.0;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j)
        for (int k = 0; k < 10; ++k) {
          ConvexPolyhedron grain = grainpack::random_octahedron(rng, 0.08);
          solid += grain.volume();
          const Vec3 centre = 0.1 * Vec3(i + 0.5, j + 0.5, k + 0.5);
          const Eigen::Vector4d q = grainpack::random_unit_quaternion_wxyz(rng);
          structure.add(std::move(grain), grainpack::Pose{centre, Eigen::Quaterniond(q[0], q[1], q[2], q[3])});
        }
    exact_fraction = solid;
  }
};
const Grains& grains() {
  static const Grains g;
  return g;
}

double cpu_ms() { return 1e3 * static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void BM_voxelize(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::AlignedBox3d box(Vec3::Zero(), Vec3::Ones());
  grainpack::PhaseImage image;
  const double start = cpu_ms();
  for (auto _ : state) {
    image = grainpack::voxelize(grains().structure, box, 1.0 / n);
    benchmark::DoNotOptimize(image.label.data());
  }
  Row& row = table.rows[n];
  row.voxelize_ms = (cpu_ms() - start) / static_cast<double>(state.iterations());
  row.fraction_error = image.solid_fraction() / grains().exact_fraction - 1.0;
  state.counters["fraction_error"] = row.fraction_error;
  state.counters["voxels_per_s"] = benchmark::Counter(static_cast<double>(image.label.size()),
                                                      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_voxelize)->Arg(50)->Arg(100)->Arg(200)->Arg(300)->Unit(benchmark::kMillisecond);

void BM_phase_connectivity(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const grainpack::PhaseImage image =
      grainpack::voxelize(grains().structure, Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Ones()), 1.0 / n);
  const double start = cpu_ms();
  grainpack::PhaseConnectivity c;
  for (auto _ : state) {
    c = grainpack::phase_connectivity(image, grainpack::Phase::pore);
    benchmark::DoNotOptimize(c.clusters);
  }
  table.rows[n].connectivity_ms = (cpu_ms() - start) / static_cast<double>(state.iterations());
  state.counters["pore_clusters"] = static_cast<double>(c.clusters);
}
BENCHMARK(BM_phase_connectivity)->Arg(50)->Arg(100)->Arg(200)->Arg(300)->Unit(benchmark::kMillisecond);

}  // namespace
