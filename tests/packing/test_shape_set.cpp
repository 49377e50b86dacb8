// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/analysis/sieve_size.hpp"
#include "grainpack/packing/shape_set.hpp"

using namespace grainpack;

TEST_CASE("ShapeSet: the ellipsoid sieve size closed form agrees with the search", "[packing][shape_set]") {
  // Independent check: the multi-start search of sieve_size.hpp (1e-6 relative, its tests).
  for (const Vec3& axes : {Vec3(3.0, 2.0, 1.0), Vec3(1.0, 1.0, 1.0), Vec3(0.5, 2.0, 0.7), Vec3(4.0, 1.0, 1.0)}) {
    const Ellipsoid e(axes.x(), axes.y(), axes.z());
    INFO("semi-axes " << axes.transpose());
    CHECK(ellipsoid_sieve_size(e) == Approx(sieve_size(e)).epsilon(1e-5));
  }
}

TEST_CASE("ShapeSet: every particle has the drawn size in the set's measure", "[packing][shape_set]") {
  Rng rng(1);
  const Grading grading = fuller(2.0, 16.0, 0.5);
  SECTION("nine polyhedra, by sieve size") {
    const auto set = nine_polyhedra_set(Table2Column::revised);
    REQUIRE(set.size() == 9);
    for (std::size_t k = 0; k < set.size(); ++k) {
      const ConvexPolyhedron p = set.kind(k).make(rng, 5.0);
      INFO(set.kind(k).name);
      CHECK(sieve_size(p) == Approx(5.0).epsilon(1e-5));
    }
  }
  SECTION("cement octahedra, by longest axis and by equivalent diameter") {
    for (const auto& p : sample_particles(cement_octahedron_set(), grading, 50, rng)) {
      CHECK(longest_dimension(p.shape) == Approx(p.size).epsilon(1e-12));
    }
    const auto by_volume = cement_octahedron_set({}, SizeMeasure::volume_equivalent_diameter);
    for (const auto& p : sample_particles(by_volume, grading, 20, rng)) {
      CHECK(volume_equivalent_diameter(p.shape) == Approx(p.size).epsilon(1e-12));
    }
  }
  SECTION("gravel ellipsoids: sizes, elongation and flatness in range") {
    const GravelEllipsoidSpec spec{0.5, 0.9, 0.4, 0.8};
    for (const auto& p : sample_particles(gravel_ellipsoid_set(spec), grading, 200, rng)) {
      Vec3 axes = p.shape.semi_axes();
      std::sort(axes.data(), axes.data() + 3);
      CHECK(ellipsoid_sieve_size(p.shape) == Approx(p.size).epsilon(1e-12));
      CHECK(axes[1] / axes[2] >= spec.elongation_min - 1e-12);
      CHECK(axes[1] / axes[2] <= spec.elongation_max + 1e-12);
      CHECK(axes[0] / axes[1] >= spec.flatness_min - 1e-12);
      CHECK(axes[0] / axes[1] <= spec.flatness_max + 1e-12);
    }
  }
  SECTION("a user list, by equivalent diameter") {
    const auto set = ShapeSet<Ellipsoid>::from_shapes({Ellipsoid(3, 2, 1), Ellipsoid(1, 1, 1)}, {0.25, 0.75},
                                                      SizeMeasure::volume_equivalent_diameter);
    for (const auto& p : sample_particles(set, grading, 20, rng)) {
      CHECK(volume_equivalent_diameter(p.shape) == Approx(p.size).epsilon(1e-12));
    }
  }
}

TEST_CASE("ShapeSet: the sample follows the grading by volume and the mix proportions",
          "[packing][shape_set]") {
  Rng rng(2);
  const Grading grading = fuller(2.0, 16.0, 0.5);
  const auto set = nine_polyhedra_set(Table2Column::guo);
  const auto particles = sample_particles_to_volume(set, grading, 5e5, rng);
  double total = 0.0, largest = 0.0;
  for (const auto& p : particles) total += p.volume, largest = std::max(largest, p.volume);
  CHECK(total >= 5e5);
  CHECK(total - particles.back().volume < 5e5);  // the last one crossed the target
  const std::vector<double> sieves{2.0, 4.0, 8.0, 11.2, 16.0};
  const GradingComparison c = achieved_grading<ConvexPolyhedron>(grading, particles, sieves);
  INFO("particles " << c.count << ", effective " << c.effective_count << ", KS " << c.kolmogorov_distance);
  // Sampling error of volume fractions ~ 1/sqrt(effective count); 4 sigma with a fixed seed.
  CHECK(c.kolmogorov_distance < 4.0 / std::sqrt(c.effective_count));
  CHECK(c.achieved_percent.back() == Approx(100.0));
  // Volume-deficit selection: each kind within one particle of its Table 2 proportion.
  const std::vector<double> fractions = kind_volume_fractions<ConvexPolyhedron>(particles, set.size());
  for (std::size_t k = 0; k < set.size(); ++k) {
    CHECK(std::abs(fractions[k] - set.kind(k).proportion) <= largest / total);
  }
}

TEST_CASE("ShapeSet: the same seed gives the same particles, another seed others", "[packing][shape_set]") {
  const Grading grading = rosin_rammler(15.0, 1.0, 2.0, 60.0);
  const auto draw = [&](unsigned seed) {
    Rng rng(seed);
    std::vector<double> out;
    for (const auto& p : sample_particles(cement_octahedron_set(), grading, 30, rng)) {
      out.push_back(p.size);
      out.push_back(p.volume);
    }
    return out;
  };
  CHECK(draw(9) == draw(9));
  CHECK(draw(9) != draw(10));
}

TEST_CASE("ShapeSet: bad input is rejected with the parameter named", "[packing][shape_set]") {
  const Grading grading = uniform_by_volume(1.0, 2.0);
  Rng rng(0);
  struct Case {
    std::string what;
    std::function<void()> run;
    std::string message;
  };
  const auto sphere_kind = [](double p) {
    return ShapeKind<Sphere>{"s", p, [](Rng&, double d) { return Sphere(0.5 * d); }};
  };
  const std::vector<Case> cases{
      {"no kinds", [] { ShapeSet<Sphere>({}, SizeMeasure::sieve_size); }, "kinds is empty"},
      {"sum below 1", [&] { ShapeSet<Sphere>({sphere_kind(0.5), sphere_kind(0.4)}, SizeMeasure::sieve_size); },
       "sum of proportions"},
      {"negative", [&] { ShapeSet<Sphere>({sphere_kind(1.5), sphere_kind(-0.5)}, SizeMeasure::sieve_size); },
       "proportion of kind 1"},
      {"no make", [] { ShapeSet<Sphere>({{"s", 1.0, {}}}, SizeMeasure::sieve_size); }, "no make function"},
      {"list sizes",
       [] { ShapeSet<Sphere>::from_shapes({Sphere(1.0)}, {0.5, 0.5}, SizeMeasure::sieve_size); },
       "proportions.size() = 2"},
      {"elongation", [] { gravel_ellipsoid_set({.elongation_min = 0.0}); }, "spec.elongation_min"},
      {"flatness order", [] { gravel_ellipsoid_set({.flatness_min = 0.8, .flatness_max = 0.5}); },
       "spec.flatness_max"},
      {"variation", [] { cement_octahedron_set({.variation = 1.0}); }, "spec.variation"},
      {"count", [&] { sample_particles(sphere_set(), grading, 0, rng); }, "count"},
      {"volume", [&] { sample_particles_to_volume(sphere_set(), grading, -1.0, rng); }, "solid_volume"},
      {"volume NaN", [&] { sample_particles_to_volume(sphere_set(), grading, std::nan(""), rng); },
       "solid_volume"},
      {"too many", [&] { sample_particles_to_volume(sphere_set(), grading, 1e12, rng); }, "solid_volume"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    CHECK_THROWS_AS(c.run(), std::invalid_argument);
    CHECK_THROWS_WITH(c.run(), Catch::Contains(c.message));
  }
}

TEST_CASE("MixedShapeSet: types and kinds follow their volume shares, sizes the grading", "[packing][shape_set]") {
  const MixedShapeSet<ConvexPolyhedron, Ellipsoid> set({nine_polyhedra_set(Table2Column::revised), gravel_ellipsoid_set()},
                                                       {0.6, 0.4});
  Rng rng(3);
  const ParticleMix<ConvexPolyhedron, Ellipsoid> mix = sample_particles(set, uniform_by_volume(1.0, 2.0), 400, rng);
  REQUIRE(mix.size() == 400);
  const double rock = detail::volume_of(mix.of<ConvexPolyhedron>()), gravel = detail::volume_of(mix.of<Ellipsoid>());
  CHECK(rock + gravel == Approx(mix.volume()).epsilon(1e-12));
  // Most lagging first: each share within one particle's volume of its target.
  double largest = 0.0;
  for (const auto& p : mix.of<ConvexPolyhedron>()) largest = std::max(largest, p.volume);
  for (const auto& p : mix.of<Ellipsoid>()) largest = std::max(largest, p.volume);
  CHECK(std::abs(rock - 0.6 * mix.volume()) <= largest);
  CHECK(std::abs(gravel - 0.4 * mix.volume()) <= largest);
  for (const auto& p : mix.of<Ellipsoid>()) {
    CHECK(p.size >= 1.0);
    CHECK(p.size <= 2.0);
    CHECK(p.volume == Approx(p.shape.volume()).epsilon(1e-12));
  }
  CHECK_THROWS_WITH((MixedShapeSet<ConvexPolyhedron, Ellipsoid>({nine_polyhedra_set(Table2Column::revised), gravel_ellipsoid_set()},
                                                                {0.5, 0.25})),
                    Catch::Contains("MixedShapeSet: sum of proportions = 0.75 is invalid"));
  CHECK_THROWS_WITH((MixedShapeSet<ConvexPolyhedron, Sphere>({cement_octahedron_set(), sphere_set()}, {0.5, 0.5})),
                    Catch::Contains("SizeMeasure"));
}
