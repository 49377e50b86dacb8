// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/random_octahedron.hpp"

using grainpack::ConvexPolyhedron;
using grainpack::Rng;
using grainpack::Vec3;

namespace {
constexpr double micrometre = 1e-6;

// Full length along the longest of the three axes: twice the largest vertex norm, as the
// vertices sit on the axes.
double longest_axis(const ConvexPolyhedron& p) {
  double longest = 0.0;
  for (const Vec3& v : p.vertices()) longest = std::max(longest, 2.0 * v.norm());
  return longest;
}
}  // namespace

TEST_CASE("Random octahedron: the axis octahedron has the closed-form volume and area",
          "[shapes][cement]") {
  // Vertices +-a x, +-b y, +-c z: V = 4 a b c / 3, S = 4 sqrt(a^2 b^2 + b^2 c^2 + c^2 a^2).
  const double a = 3.0, b = 2.0, c = 1.5;
  const ConvexPolyhedron p = grainpack::octahedron_from_semi_axes(a, b, c);
  CHECK(p.volume() == Approx(4.0 * a * b * c / 3.0).epsilon(1e-14));
  CHECK(p.surface_area() ==
        Approx(4.0 * std::sqrt(a * a * b * b + b * b * c * c + c * c * a * a)).epsilon(1e-14));
  CHECK(p.centroid_offset().norm() < 1e-15);
  CHECK(p.faces().size() == 8);
  // The same solid through the hull.
  const ConvexPolyhedron hull = ConvexPolyhedron::from_points(p.vertices());
  CHECK(hull.volume() == Approx(p.volume()).epsilon(1e-14));
  CHECK((hull.unit_density_inertia() - p.unit_density_inertia()).norm() <
        1e-13 * p.unit_density_inertia().norm());
}

TEST_CASE("Random octahedron: 1000 grains of 10-50 um match the reference cement's a'",
          "[shapes][cement][paper]") {
  // Reference: NIST CCRL cement 133 by X-ray microtomography, a' = 5.8 with a coefficient of
  // variation under 5% (Garboczi and Bullard; He et al. 2015, section 3: 1000 octahedra with
  // longest axis 10-50 um). The default variation is calibrated to an expected a' of 5.800;
  // the sample mean of 1000 grains scatters about it by sd / sqrt(1000) = 0.0017, so 0.02 is
  // about ten standard errors and also the rounding of the printed 5.8 (+-0.05) is respected.
  Rng rng(133);
  const auto grains = grainpack::random_octahedra(rng, 1000, 10 * micrometre, 50 * micrometre);
  REQUIRE(grains.size() == 1000);
  double sum = 0.0, sum_squares = 0.0;
  double shortest_long_axis = std::numeric_limits<double>::infinity(), longest_long_axis = 0.0;
  for (const ConvexPolyhedron& g : grains) {
    const double a_prime = grainpack::a_prime(g);
    sum += a_prime;
    sum_squares += a_prime * a_prime;
    shortest_long_axis = std::min(shortest_long_axis, longest_axis(g));
    longest_long_axis = std::max(longest_long_axis, longest_axis(g));
  }
  const double mean = sum / 1000.0;
  const double sd = std::sqrt((sum_squares - 1000.0 * mean * mean) / 999.0);
  std::printf("1000 random octahedra: mean a' = %.4f, sd %.4f, CV = %.2f%%, longest axis %.2f-%.2f um\n",
              mean, sd, 100.0 * sd / mean, shortest_long_axis / micrometre,
              longest_long_axis / micrometre);
  CHECK(mean == Approx(5.8).margin(0.02).epsilon(0));
  CHECK(sd / mean < 0.05);
  CHECK(shortest_long_axis >= 10 * micrometre * (1 - 1e-15));
  CHECK(longest_long_axis <= 50 * micrometre * (1 + 1e-15));
  // The sizes spread over the range (uniform: extremes near the ends).
  CHECK(shortest_long_axis < 11 * micrometre);
  CHECK(longest_long_axis > 49 * micrometre);
  // Variation 0 gives the regular octahedron: a' = 4 sqrt3 / (4/3)^(2/3) = 5.719, below 5.8.
  Rng regular_rng(133);
  const auto regular = grainpack::random_octahedron(regular_rng, 20 * micrometre, {.variation = 0.0});
  CHECK(grainpack::a_prime(regular) == Approx(4.0 * std::sqrt(3.0) / std::pow(4.0 / 3.0, 2.0 / 3.0)));
}

TEST_CASE("Random octahedron: the given longest axis is the longest, axes are shuffled",
          "[shapes][cement]") {
  Rng rng(5);
  int longest_on_axis[3] = {0, 0, 0};
  for (int i = 0; i < 300; ++i) {
    const ConvexPolyhedron g = grainpack::random_octahedron(rng, 2.0, {.variation = 0.5});
    CHECK(longest_axis(g) == Approx(2.0).epsilon(1e-15));
    // Vertex 0, 2, 4 are +x, +y, +z; their norms are the semi-axes.
    const double semi[3] = {g.vertices()[0].norm(), g.vertices()[2].norm(), g.vertices()[4].norm()};
    for (const double s : semi) {
      CHECK(s >= 0.5 * (1.0 - 1e-15));
      CHECK(s <= 1.0 + 1e-15);
    }
    ++longest_on_axis[std::max_element(semi, semi + 3) - semi];
  }
  // Each axis carries the longest semi-axis about a third of the time (binomial sd ~8).
  for (const int count : longest_on_axis) {
    CHECK(count > 60);
    CHECK(count < 140);
  }
}

TEST_CASE("Random octahedron: a seed reproduces the grains, another seed does not",
          "[shapes][cement]") {
  Rng first(42), second(42), other(43);
  const auto a = grainpack::random_octahedra(first, 20, 10 * micrometre, 50 * micrometre);
  const auto b = grainpack::random_octahedra(second, 20, 10 * micrometre, 50 * micrometre);
  const auto c = grainpack::random_octahedra(other, 20, 10 * micrometre, 50 * micrometre);
  bool all_equal = true, any_differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    all_equal = all_equal && a[i].vertices() == b[i].vertices();
    any_differs = any_differs || a[i].vertices() != c[i].vertices();
  }
  CHECK(all_equal);
  CHECK(any_differs);
}

TEST_CASE("Random octahedron: bad inputs are rejected", "[shapes][cement][input]") {
  Rng rng(1);
  CHECK_THROWS_WITH(grainpack::random_octahedron(rng, 0.0), Catch::Contains("longest_axis"));
  CHECK_THROWS_WITH(grainpack::random_octahedron(rng, std::nan("")),
                    Catch::Contains("longest_axis"));
  for (const double bad : {-0.1, 1.0, 1.5, std::nan("")}) {
    CHECK_THROWS_WITH(grainpack::random_octahedron(rng, 1.0, {.variation = bad}),
                      Catch::Contains("variation") && Catch::Contains("[0, 1)"));
    CHECK_THROWS_WITH(grainpack::random_octahedra(rng, 3, 1.0, 2.0, {.variation = bad}),
                      Catch::Contains("variation"));
  }
  CHECK_THROWS_WITH(grainpack::random_octahedra(rng, 3, 2.0, 1.0), Catch::Contains("max_longest_axis"));
  CHECK_THROWS_WITH(grainpack::random_octahedra(rng, 3, -1.0, 1.0), Catch::Contains("min_longest_axis"));
  CHECK_THROWS_WITH(grainpack::random_octahedra(rng, 3, 1.0, INFINITY), Catch::Contains("max_longest_axis"));
  CHECK(grainpack::random_octahedra(rng, 0, 1.0, 2.0).empty());
  CHECK_THROWS_WITH(grainpack::octahedron_from_semi_axes(1.0, 0.0, 1.0), Catch::Contains("b"));
}
