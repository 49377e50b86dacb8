// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <limits>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "grainpack/grading/paste.hpp"

using grainpack::PasteMix;

TEST_CASE("cement_volume_fraction: w/c 0.35 paste (He et al. 2015, Figure 7b) is 0.4756 cement by volume", "[grading]") {
  // Per kg of cement: 1/3150 m^3 of cement and 0.35/1000 m^3 of water, no air; the fraction is
  // a ratio of two exact sums, so it is checked to 1e-15.
  const double expected = (1.0 / 3150.0) / (1.0 / 3150.0 + 0.35 / 1000.0);
  CHECK(grainpack::cement_volume_fraction(PasteMix{}) == Approx(expected).margin(1e-15).epsilon(0));
  CHECK(grainpack::cement_volume_fraction(PasteMix{}) == Approx(0.4756).margin(5e-5).epsilon(0));
  // A lighter cement (a slag blend at 2.9 g/cm^3) takes more of the volume at the same w/c.
  CHECK(grainpack::cement_volume_fraction(PasteMix{.water_cement_ratio = 0.5, .cement_density = 2900.0}) ==
        Approx(1.0 / (1.0 + 0.5 * 2.9)).margin(1e-15).epsilon(0));
}

TEST_CASE("water_cement_ratio is the inverse of cement_volume_fraction", "[grading]") {
  for (const double wc : {0.2, 0.35, 0.5, 0.8, 3.0}) {
    const double fraction = grainpack::cement_volume_fraction(PasteMix{.water_cement_ratio = wc});
    CHECK(grainpack::water_cement_ratio(fraction) == Approx(wc).margin(0).epsilon(1e-14));
  }
  // A w/c 0.35 paste packed to 0.55 would hold water for w/c 0.26 only.
  CHECK(grainpack::water_cement_ratio(0.55) == Approx((1.0 / 0.55 - 1.0) / 3.15).margin(0).epsilon(1e-15));
}

TEST_CASE("paste mix: bad input names the parameter and its range", "[grading]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double wc : {0.0, -0.35, 101.0, nan}) {
    CHECK_THROWS_WITH(grainpack::cement_volume_fraction(PasteMix{.water_cement_ratio = wc}),
                      Catch::Contains("water_cement_ratio") && Catch::Contains("(0, 100]"));
  }
  CHECK_THROWS_WITH(grainpack::cement_volume_fraction(PasteMix{.cement_density = 0.0}),
                    Catch::Contains("cement_density") && Catch::Contains("> 0"));
  CHECK_THROWS_WITH(grainpack::cement_volume_fraction(PasteMix{.water_density = nan}),
                    Catch::Contains("water_density"));
  for (const double fraction : {0.0, 1.0, -0.5, nan}) {
    CHECK_THROWS_WITH(grainpack::water_cement_ratio(fraction), Catch::Contains("cement_fraction") && Catch::Contains("(0, 1)"));
  }
  // Valid as a fraction, but a paste beyond w/c 100.
  CHECK_THROWS_WITH(grainpack::water_cement_ratio(1e-4), Catch::Contains("cement_fraction") && Catch::Contains("w/c"));
  CHECK_THROWS_AS(grainpack::water_cement_ratio(0.5, PasteMix{.cement_density = -1.0}), std::invalid_argument);
}
