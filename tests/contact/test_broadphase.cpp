// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/contact/broadphase.hpp"
#include "grainpack/random.hpp"

using grainpack::PeriodicDomain;
using grainpack::CandidatePair;
using grainpack::HierarchicalGrid;
using grainpack::Vec3;

namespace {

struct Cloud {
  std::vector<Vec3> centres;
  std::vector<double> radii;
};

/// N spheres with log-uniform radii over [0.1 / ratio, 0.1] at uniform positions in
/// [0, side)^3 (heavily overlapping large spheres: a hard case for the coarse levels).
Cloud random_cloud(grainpack::Rng& rng, std::size_t count, double ratio, double side) {
  Cloud cloud;
  for (std::size_t i = 0; i < count; ++i) {
    cloud.radii.push_back(0.1 / std::pow(ratio, grainpack::uniform01(rng)));
    cloud.centres.emplace_back(grainpack::uniform(rng, 0.0, side), grainpack::uniform(rng, 0.0, side),
                               grainpack::uniform(rng, 0.0, side));
  }
  return cloud;
}

/// N spheres with equal solid volume in every octave of size (number density ~ r^-4, like a
/// Fuller grading) over [r_min, ratio r_min], at uniform positions in a cube holding them at a
/// nominal solid fraction `fraction`: a DEM-like density, where a cell of a size class holds
/// O(1) spheres of that class.
Cloud graded_cloud(grainpack::Rng& rng, std::size_t count, double ratio, double fraction) {
  Cloud cloud;
  const double r_min = 1e-3;
  const double a = std::pow(r_min, -3.0), b = std::pow(ratio * r_min, -3.0);
  double volume = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const double r = std::pow(a - grainpack::uniform01(rng) * (a - b), -1.0 / 3.0);
    cloud.radii.push_back(r);
    volume += 4.0 / 3.0 * 3.14159 * r * r * r;
  }
  const double side = std::cbrt(volume / fraction);
  for (std::size_t i = 0; i < count; ++i) {
    cloud.centres.emplace_back(grainpack::uniform(rng, 0.0, side), grainpack::uniform(rng, 0.0, side),
                               grainpack::uniform(rng, 0.0, side));
  }
  return cloud;
}

std::vector<CandidatePair> brute_force(const Cloud& c, const PeriodicDomain& d) {
  std::vector<CandidatePair> pairs;
  for (std::uint32_t i = 0; i < c.centres.size(); ++i) {
    for (std::uint32_t j = i + 1; j < c.centres.size(); ++j) {
      Vec3 dx = c.centres[j] - c.centres[i];
      for (int a = 0; a < 3; ++a) {
        if (!d.periodic[a]) continue;
        const double period = d.upper[a] - d.lower[a];
        dx[a] -= period * std::round(dx[a] / period);
      }
      const double reach = c.radii[i] + c.radii[j];
      if (dx.squaredNorm() < reach * reach) pairs.push_back({i, j});
    }
  }
  return pairs;  // already sorted by (first, second)
}

}  // namespace

TEST_CASE("Broadphase: pairs equal brute force for a 1:20 polydisperse cloud", "[contact][broadphase]") {
  grainpack::Rng rng(2024);
  HierarchicalGrid grid;
  std::vector<CandidatePair> pairs;
  const std::array<std::array<bool, 3>, 4> periodicities{
      {{false, false, false}, {true, true, false}, {true, true, true}, {false, true, false}}};
  for (const auto& periodic : periodicities) {
    for (const double ratio : {1.0, 20.0, 40.0}) {
      const double side = 1.0;
      Cloud cloud = random_cloud(rng, 3000, ratio, side);
      PeriodicDomain domain{Vec3::Zero(), Vec3::Constant(side), periodic};
      // Shift some centres by whole periods: a periodic broadphase must not care.
      for (std::size_t i = 0; i < cloud.centres.size(); i += 7) {
        for (int a = 0; a < 3; ++a) {
          if (periodic[a]) cloud.centres[i][a] += (i % 2 == 0 ? 2.0 : -1.0) * side;
        }
      }
      grid.find_pairs(cloud.centres, cloud.radii, domain, pairs);
      const auto expected = brute_force(cloud, domain);
      INFO("ratio " << ratio << " periodic " << periodic[0] << periodic[1] << periodic[2]);
      CHECK(expected.size() > 100);  // the test is not vacuous
      CHECK(pairs == expected);
    }
  }
}

TEST_CASE("Broadphase: periods of fewer than three cells do not duplicate pairs", "[contact][broadphase]") {
  grainpack::Rng rng(5);
  Cloud cloud = random_cloud(rng, 200, 10.0, 0.45);  // r up to 0.1, period 0.45: 2 cells at the top
  const PeriodicDomain domain{Vec3::Zero(), Vec3::Constant(0.45), {true, true, true}};
  HierarchicalGrid grid;
  std::vector<CandidatePair> pairs;
  grid.find_pairs(cloud.centres, cloud.radii, domain, pairs);
  CHECK(pairs == brute_force(cloud, domain));
}

TEST_CASE("Broadphase: work per sphere stays bounded as the size ratio grows", "[contact][broadphase]") {
  // Cost model, not timing: distance tests per sphere. One grid sized for the largest sphere
  // would test ~ratio^3 x (small-sphere density) neighbours; the hierarchy keeps it flat.
  grainpack::Rng rng(11);
  HierarchicalGrid grid;
  std::vector<CandidatePair> pairs;
  std::vector<double> per_sphere;
  for (const double ratio : {1.0, 10.0, 50.0}) {
    const std::size_t count = 20000;
    Cloud cloud = graded_cloud(rng, count, ratio, 0.3);
    grid.find_pairs(cloud.centres, cloud.radii, PeriodicDomain{}, pairs);
    per_sphere.push_back(static_cast<double>(grid.distance_tests()) / count);
  }
  // Six levels at 1:50 against one at 1:1: at most a few times the monodisperse work.
  CHECK(per_sphere[2] < 6.0 * per_sphere[0]);
  // Linear in N: doubling N at fixed density doubles the work (within sampling noise).
  Cloud small = graded_cloud(rng, 20000, 20.0, 0.3);
  Cloud large = graded_cloud(rng, 40000, 20.0, 0.3);
  grid.find_pairs(small.centres, small.radii, PeriodicDomain{}, pairs);
  const double tests_small = static_cast<double>(grid.distance_tests());
  grid.find_pairs(large.centres, large.radii, PeriodicDomain{}, pairs);
  CHECK(grid.distance_tests() / tests_small == Approx(2.0).epsilon(0.15));
}

TEST_CASE("Broadphase: spheres added one at a time are found as by brute force", "[contact][broadphase]") {
  // Random sequential insertion's use: each query sees every sphere added before it. Some
  // centres lie outside the bounds given to start() and some radii outside its radii (both
  // still exact), and periodic centres sit whole periods away.
  grainpack::Rng rng(31);
  const std::array<std::array<bool, 3>, 3> periodicities{
      {{false, false, false}, {true, true, false}, {true, true, true}}};
  for (const auto& periodic : periodicities) {
    for (const double ratio : {1.0, 20.0}) {
      const double side = 1.0;
      const Cloud cloud = random_cloud(rng, 1500, ratio, side);
      const PeriodicDomain domain{Vec3::Zero(), Vec3::Constant(side), periodic};
      const std::vector<double> declared(cloud.radii.begin(), cloud.radii.begin() + 1000);
      HierarchicalGrid grid;
      grid.start(declared, Vec3::Constant(0.2), Vec3::Constant(0.8), domain);
      Cloud added;
      std::size_t found = 0, mismatches = 0;
      for (std::size_t i = 0; i < cloud.centres.size(); ++i) {
        Vec3 x = cloud.centres[i];
        for (int a = 0; a < 3; ++a) {
          if (periodic[a] && i % 5 == 0) x[a] += (i % 2 == 0 ? 3.0 : -2.0) * side;
        }
        const double r = i % 97 == 0 ? 0.25 : cloud.radii[i];  // beyond the declared radii
        std::vector<std::uint32_t> near;
        grid.for_each_near(x, r, [&](std::uint32_t k, const Vec3& image) {
          near.push_back(k);
          if (!((image - domain.nearest_image(x, added.centres[k])).norm() < 1e-12)) ++mismatches;
          return true;
        });
        std::sort(near.begin(), near.end());
        std::vector<std::uint32_t> expected;
        for (std::uint32_t k = 0; k < added.centres.size(); ++k) {
          const double touch = r + added.radii[k];
          if ((domain.nearest_image(x, added.centres[k]) - x).squaredNorm() < touch * touch) expected.push_back(k);
        }
        if (near != expected) ++mismatches;
        found += near.size();
        CHECK(grid.add(x, r) == added.centres.size());
        added.centres.push_back(x);
        added.radii.push_back(r);
      }
      INFO("ratio " << ratio << " periodic " << periodic[0] << periodic[1] << periodic[2]);
      CHECK(found > 1000);  // not vacuous
      CHECK(mismatches == 0);
    }
  }
}

TEST_CASE("Broadphase: a query stops at the first sphere its callback rejects", "[contact][broadphase]") {
  HierarchicalGrid grid;
  const std::vector<double> radii(10, 1.0);
  grid.start(radii, Vec3::Zero(), Vec3::Constant(10.0), PeriodicDomain{});
  for (int i = 0; i < 10; ++i) grid.add(Vec3(5.0 + 0.1 * i, 5.0, 5.0), 1.0);
  int calls = 0;
  CHECK_FALSE(grid.for_each_near(Vec3(5.0, 5.0, 5.0), 1.0, [&](std::uint32_t, const Vec3&) { return ++calls < 3; }));
  CHECK(calls == 3);
  CHECK(grid.for_each_near(Vec3(0.0, 0.0, 0.0), 1.0, [](std::uint32_t, const Vec3&) { return false; }));
  // find_pairs ends the incremental use: nothing added is found after it.
  std::vector<CandidatePair> pairs;
  grid.find_pairs(std::vector<Vec3>{Vec3::Zero(), Vec3::Ones()}, std::vector<double>{1.0, 1.0}, PeriodicDomain{}, pairs);
  CHECK(grid.for_each_near(Vec3(5.0, 5.0, 5.0), 1.0, [](std::uint32_t, const Vec3&) { return false; }));
  CHECK_THROWS_WITH(HierarchicalGrid().add(Vec3::Zero(), 1.0), Catch::Contains("start()"));
  CHECK_THROWS_WITH(grid.for_each_near(Vec3(std::nan(""), 0.0, 0.0), 1.0, [](std::uint32_t, const Vec3&) { return true; }),
                    Catch::Contains("finite"));
  CHECK_THROWS_WITH(grid.start(std::vector<double>{1.0, 0.0}, Vec3::Zero(), Vec3::Ones(), PeriodicDomain{}),
                    Catch::Contains("radius[1]"));
}

TEST_CASE("Broadphase: bad input is rejected with the offending value", "[contact][broadphase][input]") {
  HierarchicalGrid grid;
  std::vector<CandidatePair> pairs;
  std::vector<Vec3> centres{Vec3::Zero(), Vec3::Ones()};
  CHECK_THROWS_WITH(grid.find_pairs(centres, std::vector<double>{1.0, -1.0}, PeriodicDomain{}, pairs),
                    Catch::Contains("radius[1]"));
  centres[0].x() = std::nan("");
  CHECK_THROWS_WITH(grid.find_pairs(centres, std::vector<double>{1.0, 1.0}, PeriodicDomain{}, pairs),
                    Catch::Contains("sphere 0"));
  centres[0].x() = 0.0;
  const PeriodicDomain tiny{Vec3::Zero(), Vec3::Constant(3.0), {true, false, false}};
  CHECK_THROWS_WITH(grid.find_pairs(centres, std::vector<double>{1.0, 1.0}, tiny, pairs),
                    Catch::Contains("half the period"));
  CHECK_NOTHROW(grid.find_pairs(std::span<const Vec3>{}, std::span<const double>{}, tiny, pairs));
  CHECK(pairs.empty());
}
