// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "grainpack/analysis/structure.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"
#include "grainpack/structure/voxel_image.hpp"
#include "grainpack/structure/world_structure.hpp"
#include "support/test_shapes.hpp"

using grainpack::ConvexPolyhedron;
using grainpack::Ellipsoid;
using grainpack::PackedStructure;
using grainpack::Phase;
using grainpack::Pose;
using grainpack::Sphere;
using grainpack::Vec3;
using Box = Eigen::AlignedBox3d;

namespace {

const Eigen::Quaterniond turned = Eigen::Quaterniond(0.8, 0.3, -0.4, 0.34).normalized();

/// The (i, j, k) of voxel v: the inverse of VoxelGrid::index.
std::array<std::size_t, 3> coordinates(const grainpack::VoxelGrid& g, std::size_t v) {
  return {v % g.count[0], (v / g.count[0]) % g.count[1], v / (g.count[0] * g.count[1])};
}

/// Voxel noise: each voxel solid (label 1) with probability p; bit a of `periodic_mask` makes
/// axis a periodic.
grainpack::PhaseImage random_image(std::array<std::size_t, 3> count, int periodic_mask, double voxel_size, double p,
                                   grainpack::Rng& rng) {
  grainpack::PhaseImage image;
  image.grid.voxel_size = voxel_size;
  image.grid.count = count;
  image.grid.periodic = {(periodic_mask & 1) != 0, (periodic_mask & 2) != 0, (periodic_mask & 4) != 0};
  image.label.resize(image.grid.size());
  for (std::uint32_t& l : image.label) l = grainpack::uniform01(rng) < p ? 1u : 0u;
  return image;
}

std::size_t solid_count(const grainpack::PhaseImage& image) {
  return static_cast<std::size_t>(std::count_if(image.label.begin(), image.label.end(), [](std::uint32_t l) { return l != 0; }));
}

}  // namespace

TEST_CASE("voxel_grid: whole voxels per period, a covering grid otherwise, errors name the parameter", "[structure][voxel]") {
  const Box box(Vec3(0, 0, 0), Vec3(1.0, 0.5, 0.25));
  const auto grid = grainpack::voxel_grid(box, 0.1);
  CHECK(grid.count == std::array<std::size_t, 3>{10, 5, 3});  // 2.5 voxels along z round up
  CHECK(grid.box().contains(box));
  CHECK(grainpack::voxel_grid(box, 0.05, {true, true, true}).count == std::array<std::size_t, 3>{20, 10, 5});
  CHECK_THROWS_WITH(grainpack::voxel_grid(box, 0.1, {false, false, true}),
                    Catch::Contains("voxel_size") && Catch::Contains("whole number of voxels per period along axis 2"));
  CHECK_THROWS_WITH(grainpack::voxel_grid(box, 0.0), Catch::Contains("voxel_size") && Catch::Contains("> 0"));
  CHECK_THROWS_WITH(grainpack::voxel_grid(box, 1e-7), Catch::Contains("voxel_size") && Catch::Contains("at most"));
  CHECK_THROWS_WITH(grainpack::voxel_grid(Box(Vec3(0, 0, 0), Vec3(1, 0, 1)), 0.1), Catch::Contains("axis 1"));
}

TEST_CASE("voxelize: the voxel volume of a sphere, an ellipsoid, a polytope and a host shape converges to the exact volume", "[structure][voxel]") {
  // Sampling voxel centres: the error is a surface effect that fluctuates in sign and shrinks
  // as the voxel size falls. Measured on these four grains: at most 0.52%, 0.44% and 0.28% at
  // 10, 20 and 40 voxels per bounding radius (a tetrahedron elsewhere: 1.1% at 10); asserted at
  // 2%, 1% and 0.6%.
  const Vec3 centre(0.503, 0.497, 0.511);
  const auto check = [&](const auto& shape, double exact_volume) {
    PackedStructure<std::remove_cvref_t<decltype(shape)>> one;
    one.add(shape, Pose{centre, turned});
    for (const double per_radius : {10.0, 20.0, 40.0}) {
      const double h = shape.bounding_radius() / per_radius;
      const auto image = grainpack::voxelize(one, Box(Vec3::Zero(), Vec3::Ones()), h);
      const double voxel_volume = static_cast<double>(solid_count(image)) * h * h * h;
      const double error = std::abs(voxel_volume / exact_volume - 1.0);
      INFO("voxels per bounding radius " << per_radius << ", relative error " << error);
      CHECK(error <= (per_radius < 15 ? 0.02 : per_radius < 30 ? 0.01 : 0.006));
    }
  };
  const Sphere sphere(0.2);
  check(sphere, sphere.volume());
  const Ellipsoid ellipsoid(0.3, 0.2, 0.1);
  check(ellipsoid, ellipsoid.volume());
  const ConvexPolyhedron rock = grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_2, 0.4);
  check(rock, rock.volume());
  const grainpack_test::HostEllipsoid host{Vec3(0.3, 0.2, 0.1)};
  check(host, host.volume());
}

TEST_CASE("voxelize: a host shape (support map only) draws the library ellipsoid's voxels", "[structure][voxel]") {
  // The radial-function path against the quadratic form: voxel centres on the surface to within
  // the ray cast's 1e-12 could differ; none do here.
  PackedStructure<Ellipsoid> library;
  library.add(Ellipsoid(0.3, 0.2, 0.1), Pose{Vec3(0.5, 0.5, 0.5), turned});
  PackedStructure<grainpack_test::HostEllipsoid> host;
  host.add(grainpack_test::HostEllipsoid{Vec3(0.3, 0.2, 0.1)}, Pose{Vec3(0.5, 0.5, 0.5), turned});
  const Box box(Vec3::Zero(), Vec3::Ones());
  const auto a = grainpack::voxelize(library, box, 1.0 / 64);
  const auto b = grainpack::voxelize(host, box, 1.0 / 64);
  CHECK(solid_count(a) > 1000);
  CHECK(a.label == b.label);
}

TEST_CASE("voxelize: a World draws the voxels of the same particles held by a host", "[structure][voxel]") {
  grainpack::World<Sphere, Ellipsoid> world(grainpack::WorldDef{.gravity = Vec3::Zero()});
  PackedStructure<Sphere, Ellipsoid> host;
  const Pose a{Vec3(0.3, 0.4, 0.5), Eigen::Quaterniond::Identity()}, b{Vec3(0.7, 0.6, 0.5), turned};
  world.add(Sphere(0.2), a);
  world.add(Ellipsoid(0.25, 0.15, 0.1), b);
  host.add(Sphere(0.2), a);
  host.add(Ellipsoid(0.25, 0.15, 0.1), b);
  const Box box(Vec3::Zero(), Vec3::Ones());
  const auto from_world = grainpack::voxelize(world, box, 1.0 / 40);
  CHECK(from_world.label == grainpack::voxelize(host, box, 1.0 / 40).label);
  CHECK(std::count(from_world.label.begin(), from_world.label.end(), 2u) > 100);
}

TEST_CASE("voxelize: periodic images wrap into the grid and overlaps go to the lower index", "[structure][voxel]") {
  // A sphere across the periodic corner draws exactly the voxels of the same sphere in the
  // middle, moved by a whole number of voxels (the centres sit at the same offsets).
  const double h = 1.0 / 32;
  PackedStructure<Sphere> middle, corner;
  middle.domain = corner.domain = grainpack::PeriodicDomain{Vec3::Zero(), Vec3::Ones(), {true, true, true}};
  middle.add(Sphere(0.21), Pose{Vec3(0.5 + 0.1 * h, 0.5 + 0.2 * h, 0.5 + 0.3 * h), Eigen::Quaterniond::Identity()});
  corner.add(Sphere(0.21), Pose{Vec3(0.1 * h, 0.2 * h, 1.0 - 16 * h + 0.3 * h + 0.5), Eigen::Quaterniond::Identity()});
  const Box box(Vec3::Zero(), Vec3::Ones());
  const auto a = grainpack::voxelize(middle, box, h);
  const auto b = grainpack::voxelize(corner, box, h);
  REQUIRE(solid_count(a) > 1000);
  CHECK(solid_count(b) == solid_count(a));
  CHECK(b.solid(b.grid.index(0, 0, 0)));
  CHECK(b.solid(b.grid.index(31, 31, 31)));
  CHECK_FALSE(b.solid(b.grid.index(16, 16, 16)));
  CHECK_THROWS_WITH(grainpack::voxelize(middle, Box(Vec3::Zero(), Vec3(1, 1, 0.5)), h), Catch::Contains("period"));

  PackedStructure<Sphere> pair;
  pair.add(Sphere(0.2), Pose{Vec3(0.4, 0.5, 0.5), Eigen::Quaterniond::Identity()});
  pair.add(Sphere(0.2), Pose{Vec3(0.6, 0.5, 0.5), Eigen::Quaterniond::Identity()});
  const auto both = grainpack::voxelize(pair, box, h);
  const std::size_t at_contact = both.grid.index(15, 15, 15);  // centre (0.48, 0.48, 0.48), in both
  CHECK(both.label[at_contact] == 1);
  CHECK(both.label[both.grid.index(22, 16, 16)] == 2);
}

TEST_CASE("phase_connectivity: a slab spans its own plane only, the pore around it spans all", "[structure][voxel]") {
  // A flat box across the periodic x-y cell, 1/4 of the height: the solid spans x and y, not z;
  // the pore spans z only through the periodic x-y (it is one cluster above and below the slab,
  // joined across z's wrap, but z is cut open for its own spanning test).
  PackedStructure<ConvexPolyhedron> slab;
  slab.domain = grainpack::PeriodicDomain{Vec3::Zero(), Vec3::Ones(), {true, true, true}};
  std::vector<Vec3> corners;
  for (const double x : {-0.6, 0.6})
    for (const double y : {-0.6, 0.6})
      for (const double z : {-0.125, 0.125}) corners.push_back(Vec3(x, y, z));
  slab.add(ConvexPolyhedron::from_points(corners), Pose{Vec3(0.5, 0.5, 0.5), Eigen::Quaterniond::Identity()});
  const auto image = grainpack::voxelize(slab, Box(Vec3::Zero(), Vec3::Ones()), 1.0 / 16);
  CHECK(image.solid_fraction() == Approx(0.25).margin(1e-12).epsilon(0));
  const auto solid = grainpack::phase_connectivity(image, Phase::solid);
  CHECK(solid.spans == std::array<bool, 3>{true, true, false});
  CHECK(solid.clusters == 1);
  CHECK(solid.spanning_fraction[0] == 1.0);
  const auto pore = grainpack::phase_connectivity(image, Phase::pore);
  CHECK(pore.phase_fraction == Approx(0.75).margin(1e-12).epsilon(0));
  CHECK(pore.spans == std::array<bool, 3>{true, true, false});
  CHECK(pore.clusters == 1);  // joined across z's periodic faces
  CHECK(pore.largest_cluster_fraction == 1.0);
}

namespace {

/// Reference connectivity by breadth-first search over explicit (i, j, k) neighbours.
grainpack::PhaseConnectivity reference_connectivity(const grainpack::PhaseImage& image, Phase phase) {
  const auto& g = image.grid;
  const auto in = [&](std::size_t v) { return (image.label[v] != 0) == (phase == Phase::solid); };
  const auto fill = [&](std::array<bool, 3> wrap, std::vector<int>& id) {
    id.assign(g.size(), 0);
    int next = 0;
    for (std::size_t seed = 0; seed < g.size(); ++seed) {
      if (!in(seed) || id[seed] != 0) continue;
      id[seed] = ++next;
      std::vector<std::size_t> queue{seed};
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const std::size_t v = queue[q];
        const std::array<std::size_t, 3> at = coordinates(g, v);
        for (std::size_t a = 0; a < 3; ++a) {
          for (const int step : {-1, 1}) {
            auto c = at;
            const auto n = static_cast<long>(g.count[a]);
            long x = static_cast<long>(c[a]) + step;
            if (x < 0 || x >= n) {
              if (!wrap[a]) continue;
              x = (x + n) % n;
            }
            c[a] = static_cast<std::size_t>(x);
            const std::size_t w = g.index(c[0], c[1], c[2]);
            if (in(w) && id[w] == 0) id[w] = next, queue.push_back(w);
          }
        }
      }
    }
    return next;
  };
  grainpack::PhaseConnectivity out;
  std::vector<int> id;
  const int clusters = fill(g.periodic, id);
  std::vector<std::size_t> size(static_cast<std::size_t>(clusters) + 1, 0);
  for (const int c : id) ++size[static_cast<std::size_t>(c)];
  const std::size_t phase_count = g.size() - size[0];
  out.clusters = static_cast<std::size_t>(clusters);
  out.phase_fraction = static_cast<double>(phase_count) / static_cast<double>(g.size());
  if (clusters > 0) {
    out.largest_cluster_fraction =
        static_cast<double>(*std::max_element(size.begin() + 1, size.end())) / static_cast<double>(phase_count);
  }
  for (std::size_t a = 0; a < 3; ++a) {
    auto wrap = g.periodic;
    wrap[a] = false;
    const int n = fill(wrap, id);
    std::vector<int> touches(static_cast<std::size_t>(n) + 1, 0);
    for (std::size_t v = 0; v < g.size(); ++v) {
      const std::array<std::size_t, 3> at = coordinates(g, v);
      if (at[a] == 0) touches[static_cast<std::size_t>(id[v])] |= 1;
      if (at[a] + 1 == g.count[a]) touches[static_cast<std::size_t>(id[v])] |= 2;
    }
    std::size_t spanning = 0;
    for (std::size_t v = 0; v < g.size(); ++v) spanning += id[v] != 0 && touches[static_cast<std::size_t>(id[v])] == 3;
    out.spans[a] = spanning > 0;
    out.spanning_fraction[a] = phase_count > 0 ? static_cast<double>(spanning) / static_cast<double>(phase_count) : 0.0;
  }
  return out;
}

}  // namespace

TEST_CASE("phase_connectivity: random images agree with a breadth-first search", "[structure][voxel]") {
  // Random voxel noise at occupations around the simple-cubic site threshold (0.3116), on grids
  // with one-voxel and two-voxel axes and every combination of periodic axes.
  grainpack::Rng rng(31);
  for (const auto& count : {std::array<std::size_t, 3>{9, 7, 5}, std::array<std::size_t, 3>{1, 12, 6},
                            std::array<std::size_t, 3>{2, 2, 17}, std::array<std::size_t, 3>{16, 16, 16}}) {
    for (int periodic = 0; periodic < 8; ++periodic) {
      for (const double p : {0.2, 0.31, 0.45, 0.7}) {
        const grainpack::PhaseImage image = random_image(count, periodic, 1.0, p, rng);
        for (const Phase phase : {Phase::solid, Phase::pore}) {
          INFO("grid " << count[0] << " x " << count[1] << " x " << count[2] << ", periodic mask " << periodic
                       << ", occupation " << p << ", phase " << (phase == Phase::solid ? "solid" : "pore"));
          const auto ours = grainpack::phase_connectivity(image, phase);
          const auto reference = reference_connectivity(image, phase);
          CHECK(ours.clusters == reference.clusters);
          CHECK(ours.phase_fraction == reference.phase_fraction);
          CHECK(ours.largest_cluster_fraction == reference.largest_cluster_fraction);
          CHECK(ours.spans == reference.spans);
          CHECK(ours.spanning_fraction == reference.spanning_fraction);
          for (int axis = 0; axis < 3; ++axis) CHECK(grainpack::phase_spans(image, phase, axis) == reference.spans[static_cast<std::size_t>(axis)]);
        }
      }
    }
  }
  grainpack::PhaseImage broken;
  broken.grid.count = {2, 2, 2};
  broken.label.resize(7);
  CHECK_THROWS_WITH(grainpack::phase_connectivity(broken, Phase::pore), Catch::Contains("image.label has 7 voxels"));
  broken.label.resize(8);
  CHECK_THROWS_WITH(grainpack::phase_spans(broken, Phase::pore, 3), Catch::Contains("axis"));
}

TEST_CASE("phase_spans: overlapping random spheres percolate at the solid fraction 0.29", "[structure][voxel]") {
  // Overlapping (Poisson) spheres in a periodic cube: the solid phase percolates at the reduced
  // density eta_c = 0.3418, solid fraction 1 - exp(-eta_c) = 0.2895 (Rintoul & Torquato 1997,
  // J. Phys. A 30 L585). Per sample the threshold is the solid fraction at which the first n
  // spheres first span x (bisection on n; with lower indices winning, the image of the first n
  // is the full image's labels <= n). L = 10 r, 8 voxels per radius: measured mean over 32
  // samples 0.287 (standard error 0.006; 6 voxels per radius gave 0.282, 2 gave 0.24, and
  // L = 12 r at 10 voxels 0.290). Tolerance 0.03, five standard errors: finite size and
  // resolution both pull the estimate down by about 0.01.
  const double r = 0.1;
  const double h = r / 8;
  const Box box(Vec3::Zero(), Vec3::Ones());
  const double sphere_volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const auto count_at = [&](double solid_fraction) {
    return static_cast<std::size_t>(-std::log(1.0 - solid_fraction) / sphere_volume);
  };
  const int samples = 32;
  double mean = 0.0;
  for (int s = 0; s < samples; ++s) {
    grainpack::Rng rng(1000 + static_cast<std::uint64_t>(s));
    PackedStructure<Sphere> spheres;
    spheres.domain = grainpack::PeriodicDomain{Vec3::Zero(), Vec3::Ones(), {true, true, true}};
    for (std::size_t i = 0; i < count_at(0.6); ++i) {
      const Vec3 x(grainpack::uniform01(rng), grainpack::uniform01(rng), grainpack::uniform01(rng));
      spheres.add(Sphere(r), Pose{x, Eigen::Quaterniond::Identity()});
    }
    const auto all = grainpack::voxelize(spheres, box, h);
    const auto first = [&](std::size_t n) {
      grainpack::PhaseImage image = all;
      for (std::uint32_t& l : image.label) l = l <= n ? l : 0;
      return image;
    };
    std::size_t lo = count_at(0.05), hi = count_at(0.6);
    REQUIRE_FALSE(grainpack::phase_spans(first(lo), Phase::solid, 0));
    REQUIRE(grainpack::phase_spans(first(hi), Phase::solid, 0));
    while (hi - lo > 1) {
      const std::size_t middle = (lo + hi) / 2;
      (grainpack::phase_spans(first(middle), Phase::solid, 0) ? hi : lo) = middle;
    }
    mean += first(hi).solid_fraction() / samples;
  }
  INFO("mean solid fraction at percolation " << mean);
  CHECK(mean == Approx(0.2895).margin(0.03).epsilon(0));
}

TEST_CASE("squared_distance_to: exact against brute force, periodic or not", "[structure][voxel]") {
  grainpack::Rng rng(77);
  for (const auto& count : {std::array<std::size_t, 3>{9, 7, 5}, std::array<std::size_t, 3>{1, 12, 6},
                            std::array<std::size_t, 3>{13, 2, 11}}) {
    for (int periodic = 0; periodic < 8; ++periodic) {
      for (const double p : {0.02, 0.3}) {
        const grainpack::PhaseImage image = random_image(count, periodic, 1.0, p, rng);
        const auto d = grainpack::squared_distance_to(image, Phase::solid);
        const auto& g = image.grid;
        for (std::size_t v = 0; v < g.size(); ++v) {
          std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
          const std::array<std::size_t, 3> a = coordinates(g, v);
          for (std::size_t w = 0; w < g.size(); ++w) {
            if (image.label[w] == 0) continue;
            const std::array<std::size_t, 3> b = coordinates(g, w);
            std::uint32_t sum = 0;
            for (std::size_t axis = 0; axis < 3; ++axis) {
              auto gap = static_cast<long>(a[axis]) - static_cast<long>(b[axis]);
              gap = gap < 0 ? -gap : gap;
              if (g.periodic[axis]) gap = std::min(gap, static_cast<long>(g.count[axis]) - gap);
              sum += static_cast<std::uint32_t>(gap * gap);
            }
            best = std::min(best, sum);
          }
          INFO("grid " << count[0] << " x " << count[1] << " x " << count[2] << ", periodic mask " << periodic
                       << ", occupation " << p << ", voxel " << v);
          REQUIRE(d[v] == best);
        }
      }
    }
  }
}

TEST_CASE("pore_depercolation: a square pore channel closes when the solids grow by its half-width", "[structure][voxel]") {
  // Solid everywhere but a channel of 5 x 5 voxels along x: its centre line lies 3 voxel edges
  // from the nearest solid voxel centre, so the pores span x for growths below 3 h and close at
  // 3 h, the last open pores being the centre line (one voxel per slice). Along y they never span.
  grainpack::PhaseImage image;
  const double h = 0.5;
  image.grid.voxel_size = h;
  image.grid.count = {12, 11, 9};
  image.label.assign(image.grid.size(), 7);
  for (std::size_t k = 2; k < 7; ++k)
    for (std::size_t j = 3; j < 8; ++j)
      for (std::size_t i = 0; i < 12; ++i) image.label[image.grid.index(i, j, k)] = 0;
  const auto x = grainpack::pore_depercolation(image, 0);
  CHECK(x.spans);
  CHECK(x.dilation == 3 * h);
  CHECK(x.porosity == Approx(12.0 / (12 * 11 * 9)).margin(1e-15).epsilon(0));
  const auto y = grainpack::pore_depercolation(image, 1);
  CHECK_FALSE(y.spans);
  CHECK(y.dilation == 0.0);
  CHECK_THROWS_WITH(grainpack::pore_depercolation(image, 3), Catch::Contains("axis"));
}

TEST_CASE("porosity_by_distance and solid_fraction_along: the ITZ of a layered paste on an aggregate face", "[structure][voxel]") {
  // An aggregate slab (particle 0) fills z < 4 of a 10 x 8 x 12 grid, periodic in x and y; above
  // it the paste's layers alternate: z = 4 pore, z = 5 solid (particle 1), z = 6 half solid
  // (every other x), z >= 7 pore. A voxel at z >= 4 lies z - 3 voxel edges from the aggregate.
  grainpack::PhaseImage image;
  const double h = 2.0;
  image.grid.voxel_size = h;
  image.grid.count = {10, 8, 12};
  image.grid.periodic = {true, true, false};
  image.label.assign(image.grid.size(), 0);
  for (std::size_t k = 0; k < 12; ++k)
    for (std::size_t j = 0; j < 8; ++j)
      for (std::size_t i = 0; i < 10; ++i) {
        std::uint32_t& l = image.label[image.grid.index(i, j, k)];
        if (k < 4) l = 1;
        if (k == 5 || (k == 6 && i % 2 == 0)) l = 2;
      }
  const auto profile = grainpack::porosity_by_distance(image, [](std::size_t particle) { return particle == 0; }, h, 10);
  REQUIRE(profile.porosity.size() == 10);
  CHECK(profile.voxels[0] == 0);  // no paste voxel closer than one edge
  CHECK(profile.porosity[1] == 1.0);
  CHECK(profile.porosity[2] == 0.0);
  CHECK(profile.porosity[3] == 0.5);
  for (std::size_t k = 4; k < 9; ++k) CHECK(profile.porosity[k] == 1.0);
  CHECK(profile.voxels[9] == 0);  // beyond the grid's top
  CHECK(profile.voxels[1] == 80);
  CHECK(profile.distance[3] == 3.5 * h);
  const auto along = grainpack::solid_fraction_along(image, 2);
  CHECK(along == std::vector<double>{1, 1, 1, 1, 0, 1, 0.5, 0, 0, 0, 0, 0});
  CHECK(grainpack::solid_fraction_along(image, 0).size() == 10);
  CHECK_THROWS_WITH(grainpack::porosity_by_distance(image, [](std::size_t) { return false; }, h, 10),
                    Catch::Contains("no voxel of a reference particle"));
  CHECK_THROWS_WITH(grainpack::porosity_by_distance(image, [](std::size_t) { return true; }, 0.0, 10),
                    Catch::Contains("bin_width"));
  CHECK_THROWS_WITH(grainpack::solid_fraction_along(image, -1), Catch::Contains("axis"));
}

TEST_CASE("pore_size_distribution: the definition by brute force, and a slit pore", "[structure][voxel]") {
  // Brute force of the definition: a ball of radius r fits at a pore voxel c when every solid
  // voxel centre is at least r from c; it covers the voxel centres closer than r to c.
  grainpack::Rng rng(5);
  const auto squared_gap = [](const grainpack::VoxelGrid& g, std::size_t v, std::size_t w) {
    double sum = 0.0;
    const std::array<std::size_t, 3> a = coordinates(g, v);
    const std::array<std::size_t, 3> b = coordinates(g, w);
    for (std::size_t axis = 0; axis < 3; ++axis) {
      double gap = std::abs(static_cast<double>(a[axis]) - static_cast<double>(b[axis]));
      if (g.periodic[axis]) gap = std::min(gap, static_cast<double>(g.count[axis]) - gap);
      sum += gap * gap;
    }
    return sum;
  };
  for (const int periodic : {0, 5, 7}) {
    const grainpack::PhaseImage image = random_image({11, 9, 7}, periodic, 0.5, 0.08, rng);
    const std::vector<double> radii{0.25, 0.5, 0.75, 1.0, 1.3, 2.0};
    const auto psd = grainpack::pore_size_distribution(image, radii);
    const auto& g = image.grid;
    for (std::size_t k = 0; k < radii.size(); ++k) {
      const double r = radii[k] / g.voxel_size;
      std::size_t pores = 0, covered = 0;
      for (std::size_t y = 0; y < g.size(); ++y) {
        if (image.label[y] != 0) continue;
        ++pores;
        bool hit = false;
        for (std::size_t c = 0; c < g.size() && !hit; ++c) {
          if (image.label[c] != 0 || !(squared_gap(g, c, y) < r * r)) continue;
          bool fits = true;
          for (std::size_t w = 0; w < g.size() && fits; ++w) fits = image.label[w] == 0 || squared_gap(g, c, w) >= r * r;
          hit = fits;
        }
        covered += hit;
      }
      INFO("periodic mask " << periodic << ", radius " << radii[k]);
      CHECK(psd.covered[k] == static_cast<double>(covered) / static_cast<double>(pores));
    }
    for (std::size_t k = 1; k < radii.size(); ++k) CHECK(psd.covered[k] <= psd.covered[k - 1]);
  }
  // A slit pore 6 voxels wide between solid slabs (periodic in x and y): balls of radius up to 3
  // voxel edges, half the width, fit at its two middle layers (3 edges from the nearest solid
  // voxel centre) and cover all of it; beyond 3 none fits.
  grainpack::PhaseImage slit;
  slit.grid.voxel_size = 1.0;
  slit.grid.count = {8, 8, 10};
  slit.grid.periodic = {true, true, false};
  slit.label.assign(slit.grid.size(), 1);
  for (std::size_t k = 2; k < 8; ++k)
    for (std::size_t j = 0; j < 8; ++j)
      for (std::size_t i = 0; i < 8; ++i) slit.label[slit.grid.index(i, j, k)] = 0;
  const auto psd = grainpack::pore_size_distribution(slit, {1.0, 3.0, 3.1, 4.0});
  CHECK(psd.covered == std::vector<double>{1.0, 1.0, 0.0, 0.0});
  CHECK_THROWS_WITH(grainpack::pore_size_distribution(slit, {-1.0}), Catch::Contains("radius"));
}
