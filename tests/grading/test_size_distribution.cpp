// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/grading/achieved_grading.hpp"
#include "grainpack/grading/size_distribution.hpp"
#include "grainpack/random.hpp"

using grainpack::Grading;

namespace {

// An EN 933-1 sieve set (mm) with a typical 0/16 concrete aggregate, near the DIN 1045-2
// grading curve B16 (8, 20, 32, 42, 56, 76, 100 % at 0.25 ... 16 mm).
constexpr std::array<double, 9> en933_sizes{0.063, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0};
constexpr std::array<double, 9> en933_passing{1.0, 3.0, 8.0, 20.0, 32.0, 42.0, 56.0, 76.0, 100.0};
// A coarse 4/16 fraction on the R20 sieves.
constexpr std::array<double, 5> coarse_sizes{4.0, 5.6, 8.0, 11.2, 16.0};
constexpr std::array<double, 5> coarse_passing{0.0, 12.0, 35.0, 68.0, 100.0};

struct Named {
  std::string name;
  Grading grading;
};

// Gradings whose coarse end is common enough that 20k particles resolve their volume
// distribution (effective sample size in the hundreds or more).
std::vector<Named> moderate_gradings() {
  return {
      {"uniform 1-2", grainpack::uniform_by_volume(1.0, 2.0)},
      {"Fuller q=0.5 4-16 mm", grainpack::fuller(4.0, 16.0, 0.5)},
      {"Rosin-Rammler d'=15 n=1 5-45 um", grainpack::rosin_rammler(15.0, 1.0, 5.0, 45.0)},
      {"table 4/16 log-linear", grainpack::sieve_table(coarse_sizes, coarse_passing)},
      {"table 4/16 linear", grainpack::sieve_table(coarse_sizes, coarse_passing,
                                                   grainpack::SieveInterpolation::linear)},
  };
}

// Realistic, wide gradings: by volume they are dominated by a few coarse grains among very
// many fines.
std::vector<Named> wide_gradings() {
  return {
      {"Fuller q=0.5 0.1-16 mm", grainpack::fuller(0.1, 16.0, 0.5)},
      {"Fuller q=0.45 0.1-16 mm", grainpack::fuller(0.1, 16.0, 0.45)},
      {"EN 933 table 0.063-16 mm", grainpack::sieve_table(en933_sizes, en933_passing)},
      {"Rosin-Rammler cement d'=15 n=1 1-100 um", grainpack::rosin_rammler(15.0, 1.0, 1.0, 100.0)},
      {"Rosin-Rammler d'=20 n=0.8 0.5-200 um", grainpack::rosin_rammler(20.0, 0.8, 0.5, 200.0)},
      {"Rosin-Rammler d'=10 n=1.2 2-60 um", grainpack::rosin_rammler(10.0, 1.2, 2.0, 60.0)},
  };
}

std::vector<Named> all_gradings() {
  std::vector<Named> all = moderate_gradings();
  for (Named& g : wide_gradings()) all.push_back(std::move(g));
  return all;
}

// Kolmogorov distance of a sample from a continuous cumulative distribution, by number.
double number_ks(std::vector<double> sizes, const std::function<double(double)>& cdf) {
  std::sort(sizes.begin(), sizes.end());
  const double n = static_cast<double>(sizes.size());
  double distance = 0.0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const double f = cdf(sizes[i]);
    distance = std::max({distance, std::abs(f - static_cast<double>(i) / n),
                         std::abs(f - static_cast<double>(i + 1) / n)});
  }
  return distance;
}

}  // namespace

TEST_CASE("Grading: cumulative volume fraction follows each curve's closed form", "[grading]") {
  const Grading fuller = grainpack::fuller(0.1, 16.0, 0.5);
  const Grading rr = grainpack::rosin_rammler(15.0, 1.1, 1.0, 100.0);
  const Grading uniform = grainpack::uniform_by_volume(2.0, 6.0);
  for (const double d : {0.1, 0.2, 0.5, 1.0, 3.0, 7.0, 12.0, 16.0}) {
    // Modified Fuller (Funk and Dinger): (d^q - d_min^q) / (d_max^q - d_min^q).
    const double expected = (std::sqrt(d) - std::sqrt(0.1)) / (4.0 - std::sqrt(0.1));
    CHECK(fuller.cumulative_volume_fraction(d) == Approx(expected).margin(1e-14).epsilon(0));
  }
  for (const double d : {1.0, 2.0, 5.0, 15.0, 30.0, 70.0, 100.0}) {
    const auto f = [](double x) { return 1.0 - std::exp(-std::pow(x / 15.0, 1.1)); };
    const double expected = (f(d) - f(1.0)) / (f(100.0) - f(1.0));
    CHECK(rr.cumulative_volume_fraction(d) == Approx(expected).margin(1e-13).epsilon(0));
  }
  for (const double d : {2.0, 2.5, 4.0, 6.0}) {
    CHECK(uniform.cumulative_volume_fraction(d) == Approx((d - 2.0) / 4.0).margin(1e-15).epsilon(0));
  }
  CHECK(fuller.cumulative_volume_fraction(0.05) == 0.0);
  CHECK(fuller.cumulative_volume_fraction(20.0) == 1.0);
  CHECK(fuller.d_min() == 0.1);
  CHECK(fuller.d_max() == 16.0);
  CHECK_THROWS_AS(fuller.cumulative_volume_fraction(std::nan("")), std::invalid_argument);
}

TEST_CASE("Grading: excluded fines and oversize are reported", "[grading]") {
  CHECK(grainpack::fuller(0.1, 16.0, 0.5).excluded_fines_fraction() ==
        Approx(std::sqrt(0.1 / 16.0)).epsilon(1e-14));
  const Grading rr = grainpack::rosin_rammler(15.0, 1.0, 1.0, 100.0);
  CHECK(rr.excluded_fines_fraction() == Approx(1.0 - std::exp(-1.0 / 15.0)).epsilon(1e-14));
  CHECK(rr.excluded_oversize_fraction() == Approx(std::exp(-100.0 / 15.0)).epsilon(1e-14));
  const Grading table = grainpack::sieve_table(en933_sizes, en933_passing);
  CHECK(table.excluded_fines_fraction() == Approx(0.01).epsilon(1e-14));
  CHECK(table.excluded_oversize_fraction() == 0.0);
}

TEST_CASE("Grading: sieve tables pass through the table and interpolate as chosen", "[grading]") {
  const Grading log_linear = grainpack::sieve_table(en933_sizes, en933_passing);
  const Grading linear = grainpack::sieve_table(en933_sizes, en933_passing,
                                                grainpack::SieveInterpolation::linear);
  for (std::size_t i = 0; i < en933_sizes.size(); ++i) {
    // The 1% below 0.063 mm is left out and the rest renormalised.
    const double expected = (en933_passing[i] - 1.0) / 99.0;
    CHECK(log_linear.cumulative_volume_fraction(en933_sizes[i]) == Approx(expected).margin(1e-14).epsilon(0));
    CHECK(linear.cumulative_volume_fraction(en933_sizes[i]) == Approx(expected).margin(1e-14).epsilon(0));
  }
  for (std::size_t i = 0; i + 1 < en933_sizes.size(); ++i) {
    const double mean = (en933_passing[i] + en933_passing[i + 1]) / 2.0;
    const double geometric = std::sqrt(en933_sizes[i] * en933_sizes[i + 1]);
    const double arithmetic = (en933_sizes[i] + en933_sizes[i + 1]) / 2.0;
    CHECK(log_linear.cumulative_volume_fraction(geometric) ==
          Approx((mean - 1.0) / 99.0).margin(1e-14).epsilon(0));
    CHECK(linear.cumulative_volume_fraction(arithmetic) ==
          Approx((mean - 1.0) / 99.0).margin(1e-14).epsilon(0));
  }
  // Sieves with nothing between them are trimmed from the ends: the support is [0.5, 4].
  const std::array<double, 6> sizes{0.125, 0.25, 0.5, 1.0, 4.0, 8.0};
  const std::array<double, 6> passing{0.0, 0.0, 0.0, 30.0, 100.0, 100.0};
  const Grading trimmed = grainpack::sieve_table(sizes, passing);
  CHECK(trimmed.d_min() == 0.5);
  CHECK(trimmed.d_max() == 4.0);
  CHECK(trimmed.cumulative_volume_fraction(1.0) == Approx(0.3));
  // A middle interval with no mass never yields a particle.
  const std::array<double, 4> gap_sizes{1.0, 2.0, 4.0, 8.0};
  const std::array<double, 4> gap_passing{0.0, 40.0, 40.0, 100.0};
  const Grading gap = grainpack::sieve_table(gap_sizes, gap_passing);
  grainpack::Rng rng(3);
  for (const double d : gap.sample_sizes(rng, 2000)) CHECK_FALSE((d > 2.0 && d < 4.0));
}

TEST_CASE("Grading: number and volume distributions agree (f_N proportional to f_V / d^3)",
          "[grading]") {
  // Independent of the sampler: integrate d^3 dF_N on a fine log grid and compare with F_V.
  // With 20000 cells the midpoint rule's relative error is below 1e-7; allow 1e-6.
  for (const Named& g : all_gradings()) {
    INFO(g.name);
    const Grading& grading = g.grading;
    constexpr int cells = 20000;
    const double log_step = std::log(grading.d_max() / grading.d_min()) / cells;
    std::vector<double> volume(cells + 1, 0.0);
    double previous = 0.0;
    for (int k = 1; k <= cells; ++k) {
      const double upper = grading.d_min() * std::exp(k * log_step);
      const double mid = grading.d_min() * std::exp((k - 0.5) * log_step);
      const double number = grading.cumulative_number_fraction(upper);
      volume[k] = volume[k - 1] + mid * mid * mid * (number - previous);
      previous = number;
    }
    // Sum of d^3 over the number distribution is the number-weighted mean of d^3.
    CHECK(volume[cells] == Approx(grading.mean_cube_by_number()).epsilon(1e-6));
    for (int k = 0; k <= cells; k += 1000) {
      const double d = grading.d_min() * std::exp(k * log_step);
      CHECK(volume[k] / volume[cells] ==
            Approx(grading.cumulative_volume_fraction(d)).margin(1e-6).epsilon(0));
    }
  }
}

TEST_CASE("Grading: mean of d^3 by number has the closed form 1 / E_V[d^-3]", "[grading]") {
  // Fuller: E_V[d^-3] = q / (3 - q) (d_min^(q-3) - d_max^(q-3)) / (d_max^q - d_min^q).
  for (const double q : {0.45, 0.5}) {
    const double a = 0.1, b = 16.0;
    const double inverse_mean =
        q / (3.0 - q) * (std::pow(a, q - 3.0) - std::pow(b, q - 3.0)) / (std::pow(b, q) - std::pow(a, q));
    CHECK(grainpack::fuller(a, b, q).mean_cube_by_number() == Approx(1.0 / inverse_mean).epsilon(1e-13));
  }
  // Uniform by volume: E_V[d^-3] = (a^-2 - b^-2) / (2 (b - a)).
  const double a = 1.0, b = 2.0;
  CHECK(grainpack::uniform_by_volume(a, b).mean_cube_by_number() ==
        Approx(2.0 * (b - a) / (1.0 / (a * a) - 1.0 / (b * b))).epsilon(1e-14));
  CHECK(grainpack::uniform_by_volume(a, b).particles_per_unit_volume(0.5) ==
        Approx((1.0 / (a * a) - 1.0 / (b * b)) / (2.0 * (b - a)) / 0.5).epsilon(1e-14));
}

TEST_CASE("Grading: number_quantile inverts cumulative_number_fraction exactly", "[grading]") {
  for (const Named& g : all_gradings()) {
    INFO(g.name);
    const Grading& grading = g.grading;
    CHECK(grading.number_quantile(0.0) == Approx(grading.d_min()).epsilon(1e-14));
    CHECK(grading.number_quantile(1.0) == Approx(grading.d_max()).epsilon(1e-14));
    for (const double u : {1e-9, 1e-4, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999, 1.0 - 1e-6}) {
      CHECK(grading.cumulative_number_fraction(grading.number_quantile(u)) ==
            Approx(u).margin(1e-13).epsilon(0));
    }
    // Sizes back from their fractions, as far into the coarse tail as doubles resolve (the
    // quantile is ill-conditioned where 1 - F is tiny).
    for (int k = 0; k <= 50; ++k) {
      const double d = grading.d_min() * std::pow(grading.d_max() / grading.d_min(), k / 50.0);
      const double f = grading.cumulative_number_fraction(d);
      if (1.0 - f < 1e-7) continue;
      CHECK(grading.number_quantile(f) == Approx(d).epsilon(1e-7));
    }
  }
}

TEST_CASE("Grading: sampled sizes follow the number distribution", "[grading]") {
  // Kolmogorov-Smirnov by number: sqrt(N) D < 1.95 is the 99.9% level of Kolmogorov's
  // distribution (Smirnov 1948), so a correct sampler fails this with probability 1e-3 per
  // grading; seeds are fixed, so the outcome is reproducible.
  constexpr std::size_t count = 20000;
  std::uint64_t seed = 11;
  for (const Named& g : all_gradings()) {
    INFO(g.name);
    grainpack::Rng rng(seed++);
    const std::vector<double> sizes = g.grading.sample_sizes(rng, count);
    for (const double d : sizes) {
      REQUIRE(d >= g.grading.d_min());
      REQUIRE(d <= g.grading.d_max());
    }
    const double d = number_ks(sizes, [&](double x) { return g.grading.cumulative_number_fraction(x); });
    CHECK(std::sqrt(static_cast<double>(count)) * d < 1.95);
  }
}

TEST_CASE("Grading: the sampled volume distribution matches the target", "[grading]") {
  // The volume-weighted empirical distribution is a ratio estimator; its pointwise standard
  // deviation is sqrt(E[w^2 (1{d<=x} - F)^2]) / (sqrt(N) E[w]) <= 1 / sqrt(N_eff), with Kish's
  // N_eff = N E[w]^2 / E[w^2] for weights w = d^3. For equal weights the 99.9% level of the
  // supremum is 1.95 / sqrt(N) (pointwise sd <= 1 / (2 sqrt(N))); we allow 4 / sqrt(N_eff),
  // the same multiple of the pointwise bound. N_eff is estimated from the sample.
  constexpr std::size_t count = 20000;
  std::uint64_t seed = 101;
  for (const Named& g : moderate_gradings()) {
    INFO(g.name);
    grainpack::Rng rng(seed++);
    const std::vector<double> sizes = g.grading.sample_sizes(rng, count);
    const std::vector<double> sieves{g.grading.d_min() * 1.2, std::sqrt(g.grading.d_min() * g.grading.d_max()),
                                     g.grading.d_max() / 1.2};
    const grainpack::GradingComparison report = grainpack::compare_grading(g.grading, sizes, sieves);
    INFO("effective count " << report.effective_count << ", D sqrt(N_eff) "
                            << report.kolmogorov_distance * std::sqrt(report.effective_count));
    CHECK(report.effective_count > 1000.0);
    CHECK(report.kolmogorov_distance < 4.0 / std::sqrt(report.effective_count));
    CHECK(report.max_sieve_deviation_percent < 100.0 * 4.0 / std::sqrt(report.effective_count));
  }
  // The check has power: sizes drawn by the volume curve itself (the common mistake, no 1/d^3)
  // or uniformly by number are far outside the tolerance.
  const Grading target = grainpack::fuller(4.0, 16.0, 0.5);
  grainpack::Rng rng(7);
  std::vector<double> by_volume, uniform_number;
  for (std::size_t i = 0; i < count; ++i) {
    const double u = grainpack::uniform01(rng);
    by_volume.push_back(std::pow(2.0 + u * (4.0 - 2.0), 2.0));  // inverse of the volume curve
    uniform_number.push_back(grainpack::uniform(rng, 4.0, 16.0));
  }
  for (const auto* sample : {&by_volume, &uniform_number}) {
    const auto report = grainpack::compare_grading(target, *sample, std::vector<double>{8.0});
    CHECK(report.kolmogorov_distance > 4.0 * 4.0 / std::sqrt(report.effective_count));
  }
}

TEST_CASE("Grading: the sample's mean of d^3 matches mean_cube_by_number", "[grading]") {
  // Central limit theorem: the sample mean is within 5 standard errors (sample estimate).
  // Only the moderate gradings: for the wide ones d^3 is so heavy-tailed (a 0.1-16 mm Fuller
  // sample of 20k holds a few tens of grains above 1 mm) that the sample variance is not a
  // usable estimate; their mean is checked deterministically above.
  constexpr std::size_t count = 20000;
  std::uint64_t seed = 501;
  for (const Named& g : moderate_gradings()) {
    INFO(g.name);
    grainpack::Rng rng(seed++);
    double sum = 0.0, sum_squares = 0.0;
    for (const double d : g.grading.sample_sizes(rng, count)) {
      sum += d * d * d;
      sum_squares += d * d * d * d * d * d;
    }
    const double n = static_cast<double>(count);
    const double mean = sum / n;
    const double standard_error = std::sqrt((sum_squares / n - mean * mean) / n);
    CHECK(std::abs(mean - g.grading.mean_cube_by_number()) < 5.0 * standard_error);
  }
}

TEST_CASE("Grading: sampling is deterministic per seed", "[grading]") {
  for (const Named& g : all_gradings()) {
    INFO(g.name);
    grainpack::Rng a(42), b(42), c(43);
    const std::vector<double> first = g.grading.sample_sizes(a, 200);
    CHECK(first == g.grading.sample_sizes(b, 200));
    CHECK(first != g.grading.sample_sizes(c, 200));
  }
}

TEST_CASE("Grading: sample_sizes_to_volume stops once the volume is reached", "[grading]") {
  const Grading grading = grainpack::fuller(4.0, 16.0, 0.5);
  const double k = 0.5236;  // sphere: pi / 6
  const double target = 1e6;  // mm^3
  grainpack::Rng rng(9);
  const std::vector<double> sizes = grading.sample_sizes_to_volume(rng, target, k);
  double total = 0.0;
  for (const double d : sizes) total += k * d * d * d;
  const double last = k * sizes.back() * sizes.back() * sizes.back();
  CHECK(total >= target);
  CHECK(total - last < target);
  // Renewal count: about target / (k E_N[d^3]), within 5 sqrt(N) CV(d^3).
  const double expected = target * grading.particles_per_unit_volume(k);
  double sum = 0.0, sum_squares = 0.0;
  for (const double d : sizes) sum += d * d * d, sum_squares += std::pow(d, 6);
  const double n = static_cast<double>(sizes.size());
  const double cv = std::sqrt(sum_squares / n - (sum / n) * (sum / n)) / (sum / n);
  CHECK(std::abs(n - expected) < 5.0 * std::sqrt(expected) * cv);
  // Far too many particles is refused, naming the limit.
  CHECK_THROWS_WITH(grainpack::fuller(0.001, 16.0, 0.5).sample_sizes_to_volume(rng, 1e9, k),
                    Catch::Contains("total_volume") && Catch::Contains("particles"));
  CHECK_THROWS_WITH(grading.sample_sizes_to_volume(rng, -1.0, k), Catch::Contains("total_volume"));
  CHECK_THROWS_WITH(grading.sample_sizes_to_volume(rng, 1.0, 0.0), Catch::Contains("volume_per_d3"));
}

TEST_CASE("Grading: achieved_cumulative and kolmogorov_distance on a hand example", "[grading]") {
  // Particles 1, 2, 3 with volumes d^3 = 1, 8, 27 (total 36).
  const std::vector<double> sizes{3.0, 1.0, 2.0};
  const std::vector<double> sieves{0.5, 1.5, 2.0, 2.5, 3.0};
  const std::vector<double> percent = grainpack::achieved_cumulative(sizes, sieves);
  REQUIRE(percent.size() == 5);
  CHECK(percent[0] == 0.0);
  CHECK(percent[1] == Approx(100.0 / 36.0));
  CHECK(percent[2] == Approx(900.0 / 36.0));  // a particle of size 2 passes the 2 sieve
  CHECK(percent[3] == Approx(900.0 / 36.0));
  CHECK(percent[4] == Approx(100.0));
  const std::vector<double> volumes{1.0, 1.0, 2.0};
  CHECK(grainpack::achieved_cumulative(sizes, volumes, sieves)[1] == Approx(25.0));
  // Against uniform-by-volume on [1, 3] (F = (d - 1) / 2): the gaps are at d = 1 (0 vs 1/36),
  // d = 2 (0.5 vs 1/36 and 9/36), d = 3 (1 vs 9/36 and 1): the largest is 0.75.
  const Grading uniform = grainpack::uniform_by_volume(1.0, 3.0);
  CHECK(grainpack::kolmogorov_distance(uniform, sizes) == Approx(0.75));
  const auto report = grainpack::compare_grading(uniform, sizes, std::vector<double>{2.0});
  CHECK(report.target_percent[0] == Approx(50.0));
  CHECK(report.max_sieve_deviation_percent == Approx(25.0));
  CHECK(report.effective_count == Approx(36.0 * 36.0 / (1.0 + 64.0 + 729.0)));
  CHECK(report.count == 3);
}

TEST_CASE("Grading: bad inputs throw naming the parameter and the allowed range", "[grading]") {
  using grainpack::fuller;
  using grainpack::rosin_rammler;
  using grainpack::sieve_table;
  using grainpack::uniform_by_volume;
  static const double inf = std::numeric_limits<double>::infinity();
  static const double nan = std::nan("");
  using V = std::vector<double>;
  struct Case {
    const char* what;
    std::function<void()> call;
    const char* message;
  };
  const std::vector<Case> cases{
      {"empty table", [] { sieve_table(V{}, V{}); }, "sieve count"},
      {"one sieve", [] { sieve_table(V{1.0}, V{100.0}); }, "at least two sieves"},
      {"length mismatch", [] { sieve_table(V{1.0, 2.0}, V{100.0}); }, "one percentage per sieve"},
      {"sizes not increasing", [] { sieve_table(V{1.0, 2.0, 2.0}, V{0, 50, 100}); }, "sizes[2] = 2"},
      {"sizes decreasing", [] { sieve_table(V{2.0, 1.0}, V{0, 100}); }, "strictly increasing"},
      {"passing decreasing", [] { sieve_table(V{1, 2, 4}, V{0, 60, 50}); }, "percent_passing[2] = 50"},
      {"passing above 100", [] { sieve_table(V{1, 2}, V{0, 101}); }, "[0, 100]"},
      {"passing negative", [] { sieve_table(V{1, 2}, V{-1, 100}); }, "percent_passing[0] = -1"},
      {"passing NaN", [] { sieve_table(V{1, 2}, V{nan, 100}); }, "percent_passing[0]"},
      {"last not 100", [] { sieve_table(V{1, 2}, V{0, 98}); }, "add a larger sieve"},
      {"all at 100", [] { sieve_table(V{1, 2}, V{100, 100}); }, "coarser than the first sieve"},
      {"zero size", [] { sieve_table(V{0, 2}, V{0, 100}); }, "sizes[0] = 0"},
      {"infinite size", [] { sieve_table(V{1, inf}, V{0, 100}); }, "sizes[1] = inf"},
      {"Fuller q = 0", [] { fuller(0.1, 16, 0); }, "q = 0"},
      {"Fuller q < 0", [] { fuller(0.1, 16, -0.5); }, "q = -0.5"},
      {"Fuller q NaN", [] { fuller(0.1, 16, nan); }, "q = nan"},
      {"Fuller d_min = d_max", [] { fuller(16, 16, 0.5); }, "< d_max = 16"},
      {"Fuller d_min > d_max", [] { fuller(20, 16, 0.5); }, "d_min = 20"},
      {"Fuller d_min = 0", [] { fuller(0, 16, 0.5); }, "d_min = 0"},
      {"Fuller range too wide", [] { fuller(1e-13, 16, 0.5); }, "d_max / d_min"},
      {"RR n = 0", [] { rosin_rammler(15, 0, 1, 100); }, "n = 0"},
      {"RR n < 0", [] { rosin_rammler(15, -1, 1, 100); }, "n = -1"},
      {"RR d' = 0", [] { rosin_rammler(0, 1, 1, 100); }, "d_prime = 0"},
      {"RR d_min = 0", [] { rosin_rammler(15, 1, 0, 100); }, "d_min = 0"},
      {"RR d_max infinite", [] { rosin_rammler(15, 1, 1, inf); }, "d_max = inf"},
      {"RR d_min >= d_max", [] { rosin_rammler(15, 1, 100, 100); }, "d_min = 100"},
      {"uniform reversed", [] { uniform_by_volume(2, 1); }, "d_min = 2"},
      {"uniform NaN", [] { uniform_by_volume(nan, 1); }, "d_min = nan"},
      {"quantile out of range", [] { uniform_by_volume(1, 2).number_quantile(1.5); }, "u = 1.5"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    CHECK_THROWS_AS(c.call(), std::invalid_argument);
    CHECK_THROWS_WITH(c.call(), Catch::Contains(c.message));
  }
}
