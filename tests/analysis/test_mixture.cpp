// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/analysis/mixture.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"
#include "support/test_shapes.hpp"

using grainpack::Mat3;
using grainpack::Vec3;

namespace {

// A host code's own shape, written outside include/ (tests/support/test_shapes.hpp).
using grainpack_test::Box;

// Boxes a x b x c (a >= b >= c) with their sieve sizes from the derivation in
// test_sieve_size.cpp: min(b, (b + c) / sqrt 2).
struct BoxCase {
  double a, b, c, proportion;
  Box box() const { return Box{0.5 * Vec3(a, b, c)}; }
  double sieve() const { return std::min(b, (b + c) / std::sqrt(2.0)); }
  double a_prime() const { return 2.0 * (a * b + b * c + c * a) / std::cbrt(a * a * b * b * c * c); }
};
const std::vector<BoxCase> box_cases{{1, 1, 1, 0.5}, {4, 1, 1, 0.3}, {3, 2, 0.5, 0.2}};

grainpack::ShapeMix<Box> box_mix() {
  std::vector<Box> boxes;
  std::vector<double> proportions;
  for (const BoxCase& k : box_cases) {
    boxes.push_back(k.box());
    proportions.push_back(k.proportion);
  }
  return {boxes, proportions};
}

// GR and LS of Table 1 (He et al. 2015): a' = 6.13 and 6.12; the target of the mixes.
constexpr double crushed_rock_a_prime = 0.5 * (6.13 + 6.12);

}  // namespace

TEST_CASE("Mixture: validates shapes and proportions, naming them", "[analysis][mixture]") {
  const std::vector<Box> two{Box{Vec3(1, 1, 1)}, Box{Vec3(2, 1, 1)}};
  using Mix = grainpack::ShapeMix<Box>;
  CHECK_THROWS_WITH(Mix({}, {}), Catch::Contains("shapes is empty"));
  CHECK_THROWS_WITH(Mix(two, {1.0}), Catch::Contains("proportions.size()"));
  CHECK_THROWS_WITH(Mix(two, {1.2, -0.2}), Catch::Contains("proportions[1]"));
  CHECK_THROWS_WITH(Mix(two, {0.5, std::nan("")}), Catch::Contains("proportions[1]"));
  CHECK_THROWS_WITH(Mix(two, {0.5, 0.6}), Catch::Contains("sum of proportions"));
  CHECK_NOTHROW(Mix(two, {0.3, 0.7 + 1e-12}));
  CHECK_NOTHROW(Mix(two, {0.0, 1.0}));
}

TEST_CASE("Mixture: sieve sizes and unit-sieve volumes of the shapes", "[analysis][mixture]") {
  const auto mix = box_mix();
  REQUIRE(mix.size() == box_cases.size());
  for (std::size_t i = 0; i < mix.size(); ++i) {
    const BoxCase& k = box_cases[i];
    CHECK(mix.sieve_sizes()[i] == Approx(k.sieve()).epsilon(2e-6));
    CHECK(mix.volume_at_unit_sieve_size(i) ==
          Approx(k.a * k.b * k.c / std::pow(k.sieve(), 3)).epsilon(1e-5));
  }
}

TEST_CASE("Mixture: sampled particles are sized by sieve size", "[analysis][mixture]") {
  const auto mix = box_mix();
  grainpack::Rng rng(7);
  const auto particles = grainpack::sample_mix(mix, 500, 2.0, 8.0, rng);
  REQUIRE(particles.size() == 500);
  for (const auto& p : particles) {
    REQUIRE(p.shape_index < mix.size());
    CHECK(p.sieve_size >= 2.0);
    CHECK(p.sieve_size < 8.0);
    const BoxCase& k = box_cases[p.shape_index];
    const double scale = p.sieve_size / k.sieve();
    CHECK(p.scale == Approx(scale).epsilon(2e-6));
    CHECK(p.volume == Approx(k.a * k.b * k.c * std::pow(scale, 3)).epsilon(1e-5));
    CHECK(p.surface_area == Approx(2.0 * (k.a * k.b + k.b * k.c + k.c * k.a) * scale * scale)
                                .epsilon(1e-5));
  }
}

TEST_CASE("Mixture: volume-deficit selection matches the volume fractions",
          "[analysis][mixture]") {
  const auto mix = box_mix();
  grainpack::Rng rng(11);
  const auto particles = grainpack::sample_mix(mix, 3000, 1.0, 10.0, rng);
  const auto fractions = grainpack::volume_fractions(particles, mix.size());
  // A shape gets ahead of its share by at most one particle, so none lags by more than
  // (kinds - 1) particles: the largest is a 4 x 1 x 1 box at sieve size 10 (4000), the total
  // about 3000 particles x 1.06 (mean unit-sieve volume) x 278 (E[d^3]) = 8.8e5, so the bound
  // is 2 x 0.45%.
  double total = 0.0;
  for (const auto& p : particles) total += p.volume;
  REQUIRE(total > 5e5);
  for (std::size_t i = 0; i < mix.size(); ++i) {
    CHECK(fractions[i] == Approx(box_cases[i].proportion).margin(2.0 * 4000.0 / total).epsilon(0));
  }
}

TEST_CASE("Mixture: random selection matches the volume fractions on average",
          "[analysis][mixture]") {
  const auto mix = box_mix();
  grainpack::Rng rng(12);
  const auto particles = grainpack::sample_mix(mix, 20000, 1.0, 10.0, rng,
                                               grainpack::ShapeSelection::random);
  const auto fractions = grainpack::volume_fractions(particles, mix.size());
  // Each fraction is a ratio of sums of 20000 heavy-tailed (d^3) terms; its standard deviation
  // is below 0.005 here, so 0.02 is four of them.
  for (std::size_t i = 0; i < mix.size(); ++i) {
    CHECK(fractions[i] == Approx(box_cases[i].proportion).margin(0.02).epsilon(0));
  }
}

TEST_CASE("Mixture: composite a' tends to the weighted mean sum p v^(1/3) a' / sum p v^(1/3)",
          "[analysis][mixture]") {
  // Hand derivation from the analytic sieve sizes: the fit weights a particle by V^(4/3), and
  // shape i is drawn in proportion p_i / v_i, v_i its volume at unit sieve size.
  double numerator = 0.0, denominator = 0.0;
  for (const BoxCase& k : box_cases) {
    const double weight = k.proportion * std::cbrt(k.a * k.b * k.c) / k.sieve();
    numerator += weight * k.a_prime();
    denominator += weight;
  }
  const double expected = numerator / denominator;
  const auto mix = box_mix();
  CHECK(grainpack::composite_a_prime_limit(mix) == Approx(expected).epsilon(1e-5));
  grainpack::Rng rng(3);
  // Two different sieve-size distributions give the same limit; the sample spread of a' at
  // 4000 particles is about 0.1% with deficit selection, so 0.5%.
  const auto uniform = grainpack::sample_mix(mix, 4000, 1.0, 4.0, rng);
  CHECK(grainpack::composite_fit(uniform).a_prime == Approx(expected).epsilon(0.005));
  const auto skewed = grainpack::sample_mix(
      mix, 4000, [](grainpack::Rng& g) { return 1.0 + 9.0 * std::pow(grainpack::uniform01(g), 3); },
      rng);
  CHECK(grainpack::composite_fit(skewed).a_prime == Approx(expected).epsilon(0.005));
}

TEST_CASE("Mixture: a sphere-only mix has the sphere's a' and no spread", "[analysis][mixture]") {
  const grainpack::ShapeMix<grainpack::Sphere> mix({grainpack::Sphere(0.5)}, {1.0});
  CHECK(mix.sieve_sizes()[0] == Approx(1.0).epsilon(1e-9));
  grainpack::Rng rng(1);
  const auto particles = grainpack::sample_mix(mix, 100, 0.1, 1.0, rng);
  const auto fit = grainpack::composite_fit(particles);
  CHECK(fit.a_prime == Approx(grainpack::sphere_a_prime).epsilon(1e-9));
  CHECK(fit.cv < 1e-9);
}

TEST_CASE("Mixture: rejects bad sampling input, naming it", "[analysis][mixture][input]") {
  const auto mix = box_mix();
  grainpack::Rng rng(1);
  CHECK_THROWS_WITH(grainpack::sample_mix(mix, 0, 1.0, 2.0, rng), Catch::Contains("count"));
  CHECK_THROWS_WITH(grainpack::sample_mix(mix, 10, 0.0, 2.0, rng), Catch::Contains("d_min"));
  CHECK_THROWS_WITH(grainpack::sample_mix(mix, 10, 3.0, 2.0, rng), Catch::Contains("d_max"));
  CHECK_THROWS_WITH(
      grainpack::sample_mix(mix, 10, [](grainpack::Rng&) { return -1.0; }, rng),
      Catch::Contains("drawn sieve size"));
}

TEST_CASE("Mixture: the nine polyhedra mixes take Table 2's proportions",
          "[analysis][mixture][polyhedra]") {
  const auto guo = grainpack::nine_polyhedra_mix(grainpack::Table2Column::guo);
  const auto revised = grainpack::nine_polyhedra_mix(grainpack::Table2Column::revised);
  REQUIRE(guo.size() == 9);
  // Table 2, as printed: tetrahedron 10.0% / 5%, octahedron II 5.0% / 17%.
  CHECK(guo.proportion(0) == Approx(0.10));
  CHECK(revised.proportion(0) == Approx(0.05));
  CHECK(guo.proportion(8) == Approx(0.05));
  CHECK(revised.proportion(8) == Approx(0.17));
  for (std::size_t i = 0; i < 9; ++i) {
    INFO(grainpack::name(grainpack::table2[i].kind));
    // Same solids in both; a' of each rounds to the printed one.
    CHECK(guo.sieve_sizes()[i] == revised.sieve_sizes()[i]);
    CHECK(std::round(grainpack::a_prime(guo.shape(i)) * 100.0) / 100.0 ==
          Approx(grainpack::table2[i].a_prime));
  }
  // Analytic sieve sizes at unit defining length (derived in test_sieve_size.cpp):
  // tetrahedron edge / sqrt 2, cube 1, regular octahedron 2 sqrt(2) / 3.
  CHECK(guo.sieve_sizes()[0] == Approx(1.0 / std::sqrt(2.0)).epsilon(2e-6));
  CHECK(guo.sieve_sizes()[3] == Approx(1.0).epsilon(2e-6));
  CHECK(guo.sieve_sizes()[7] == Approx(2.0 * std::sqrt(2.0) / 3.0).epsilon(2e-6));
}

TEST_CASE("Mixture: revised proportions fit crushed rock GR/LS better than Guo's",
          "[analysis][mixture][polyhedra]") {
  // He et al. (2015), section 2 and Figure 3: Guo's proportions deviate from GR and LS
  // (a' 6.13 and 6.12, Table 1) at large sizes; the revised ones comply better. Read as in
  // mixture.hpp: volume fractions, shapes sized by sieve size, one sieve-size
  // distribution (here uniform in 4-20 mm), composite a' fitted over the particles.
  const auto guo = grainpack::nine_polyhedra_mix(grainpack::Table2Column::guo);
  const auto revised = grainpack::nine_polyhedra_mix(grainpack::Table2Column::revised);
  grainpack::Rng rng(2015);
  const auto guo_particles = grainpack::sample_mix(guo, 4000, 4.0, 20.0, rng);
  const auto revised_particles = grainpack::sample_mix(revised, 4000, 4.0, 20.0, rng);
  const auto guo_fit = grainpack::composite_fit(guo_particles);
  const auto revised_fit = grainpack::composite_fit(revised_particles);
  CAPTURE(guo_fit.a_prime, grainpack::composite_a_prime_limit(guo), revised_fit.a_prime,
          grainpack::composite_a_prime_limit(revised));
  CHECK(std::abs(revised_fit.a_prime - crushed_rock_a_prime) <
        std::abs(guo_fit.a_prime - crushed_rock_a_prime));
  CHECK(std::abs(grainpack::composite_a_prime_limit(revised) - crushed_rock_a_prime) <
        std::abs(grainpack::composite_a_prime_limit(guo) - crushed_rock_a_prime));
  // The sample agrees with the large-sample limit (spread about 0.1% at 4000 particles).
  CHECK(guo_fit.a_prime == Approx(grainpack::composite_a_prime_limit(guo)).epsilon(0.005));
  CHECK(revised_fit.a_prime ==
        Approx(grainpack::composite_a_prime_limit(revised)).epsilon(0.005));
  // The paper reports a' with a variation below 5% for the aggregates; a mix of nine distinct
  // solids spreads more, but stays within the a' range of the solids (5.72 to 7.21).
  CHECK(revised_fit.a_prime > 5.72);
  CHECK(guo_fit.a_prime < 7.21);
}

TEST_CASE("Mixture: a sampled polyhedron, built, has the drawn sieve size and volume",
          "[analysis][mixture][polyhedra]") {
  const auto mix = grainpack::nine_polyhedra_mix(grainpack::Table2Column::revised);
  grainpack::Rng rng(5);
  const auto particles = grainpack::sample_mix(mix, 9, 4.0, 20.0, rng);
  for (const auto& p : particles) {
    const grainpack::ConvexPolyhedron shape = grainpack::particle_shape(mix, p);
    CHECK(shape.volume() == Approx(p.volume).epsilon(1e-12));
    CHECK(shape.surface_area() == Approx(p.surface_area).epsilon(1e-12));
    CHECK(grainpack::sieve_size(shape) == Approx(p.sieve_size).epsilon(2e-6));
  }
}
