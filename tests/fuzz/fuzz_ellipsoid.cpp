// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Fuzz target: ellipsoid surface area (exact and Thomsen) and support over arbitrary semi-axes
// and directions. Contract: bad input throws std::invalid_argument; anything else is finite and
// consistent with bounds that do not use the library's formulas (projection, enclosing ball and
// cylinder, isoperimetric inequality, Thomsen's 1.061%), with symmetry, scaling and
// monotonicity, and with the support point A^2 d / |A d| computed in long double.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "byte_reader.hpp"
#include "grainpack/shapes/ellipsoid.hpp"

namespace {

using grainpack::Ellipsoid;
using grainpack::EllipsoidArea;
using grainpack::Vec3;
using grainpack::ellipsoid_surface_area;
using Real = long double;

constexpr Real pi_l = std::numbers::pi_v<long double>;
constexpr Real double_max = std::numeric_limits<double>::max();
constexpr Real double_min = std::numeric_limits<double>::min();  // smallest normal

/// `value` agrees with the exact `reference` (long double) to `relative`, where the reference is
/// a normal double; overflow must give inf and underflow a value at most DBL_MIN.
bool agrees(double value, Real reference, Real relative) {
  if (reference > double_max * (1 + relative)) return value == std::numeric_limits<double>::infinity();
  if (reference > double_max) return true;  // at the rounding boundary: either answer
  if (reference < double_min) return value >= 0.0 && value <= 2 * double_min;
  return std::abs(static_cast<Real>(value) - reference) <= relative * reference;
}

/// Checks the area of semi-axes (a, b, c), all finite and > 0, against independent bounds.
void check_area(double a_in, double b_in, double c_in, double area, EllipsoidArea method) {
  GRAINPACK_FUZZ_REQUIRE(!std::isnan(area) && area >= 0.0);
  std::array<Real, 3> s{a_in, b_in, c_in};
  std::sort(s.begin(), s.end(), [](Real x, Real y) { return x > y; });
  const Real a = s[0], b = s[1], c = s[2];
  // Lower: the projection on the a-b plane is covered twice; the inscribed ball of radius c;
  // the isoperimetric inequality S >= (36 pi V^2)^(1/3) = 4 pi (a b c)^(2/3).
  const Real lower = std::max({2 * pi_l * a * b, 4 * pi_l * c * c,
                               4 * pi_l * std::cbrt(a * b * c * a * b * c)});
  // Upper: a convex body has less area than any convex body containing it: the ball of
  // radius a, the elliptic cylinder of height 2c (perimeter <= 2 pi a), the box 2a x 2b x 2c.
  const Real upper = std::min({4 * pi_l * a * a, 2 * pi_l * a * b + 4 * pi_l * a * c,
                               8 * (a * b + b * c + c * a)});
  // Thomsen's formula is within 1.061% (numericana.com/answer/ellipsoid.htm); the bounds are
  // rigorous for the exact area.
  const Real slack = method == EllipsoidArea::thomsen ? 0.0107L : 1e-13L;
  GRAINPACK_FUZZ_REQUIRE(agrees(area, std::clamp(static_cast<Real>(area), lower, upper), slack));
}

/// Support of an ellipsoid with semi-axes `axes` in finite direction d, against the long-double
/// reference A^2 d / |A d| (A d does not under- or overflow in long double).
void check_support(const Ellipsoid& e, const Vec3& d) {
  const Vec3 p = e.support(d);
  GRAINPACK_FUZZ_REQUIRE(p.allFinite());
  const Vec3& axes = e.semi_axes();
  std::array<Real, 3> stretched{};
  Real norm2 = 0;
  for (int i = 0; i < 3; ++i) {
    stretched[static_cast<std::size_t>(i)] = static_cast<Real>(axes[i]) * d[i];
    norm2 += stretched[static_cast<std::size_t>(i)] * stretched[static_cast<std::size_t>(i)];
  }
  if (!(norm2 > 0)) {
    // d == 0: any finite point of the set; the library returns the centre.
    Real inside = 0;
    for (int i = 0; i < 3; ++i) inside += (p[i] / static_cast<Real>(axes[i])) * (p[i] / static_cast<Real>(axes[i]));
    GRAINPACK_FUZZ_REQUIRE(inside <= 1 + 1e-12L);
    return;
  }
  const Real norm = std::sqrt(norm2);
  // A few ulps of the unit vector A d / |A d|, times each axis; components of that unit vector
  // below 2^-1074 may vanish; the result has the subnormal spacing near zero.
  const Real denorm = std::numeric_limits<double>::denorm_min();
  for (int i = 0; i < 3; ++i) {
    const Real axis = axes[i];
    const Real expected = axis * stretched[static_cast<std::size_t>(i)] / norm;
    const Real tolerance = 1e-14L * axis + 4 * axis * denorm + 4 * denorm;
    GRAINPACK_FUZZ_REQUIRE(std::abs(static_cast<Real>(p[i]) - expected) <= tolerance);
  }
}

void check_ellipsoid(const Ellipsoid& e) {
  const Vec3 axes = e.semi_axes();
  const Real a = axes.x(), b = axes.y(), c = axes.z();
  GRAINPACK_FUZZ_REQUIRE(e.surface_area() == ellipsoid_surface_area(axes.x(), axes.y(), axes.z()));
  GRAINPACK_FUZZ_REQUIRE(agrees(e.volume(), 4 * pi_l / 3 * a * b * c, 1e-15L));
  GRAINPACK_FUZZ_REQUIRE(e.bounding_radius() == axes.maxCoeff());
  const Real v = 4 * pi_l / 3 * a * b * c;
  const Real inertia[3] = {v / 5 * (b * b + c * c), v / 5 * (a * a + c * c), v / 5 * (a * a + b * b)};
  const auto inertia_tensor = e.unit_density_inertia();
  for (int i = 0; i < 3; ++i) {
    GRAINPACK_FUZZ_REQUIRE(agrees(inertia_tensor(i, i), inertia[i], 1e-14L));
    for (int j = 0; j < 3; ++j) {
      if (i != j) GRAINPACK_FUZZ_REQUIRE(inertia_tensor(i, j) == 0.0);
    }
  }
  const Real thomsen = e.surface_area(EllipsoidArea::thomsen);
  if (thomsen > double_min && thomsen < double_max && e.surface_area() > double_min &&
      e.surface_area() < double_max) {
    GRAINPACK_FUZZ_REQUIRE(std::abs(thomsen / e.surface_area() - 1) <= 0.0107L);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  grainpack::fuzz::ByteReader in(data, size);
  const std::uint8_t flags = in.byte();
  in.allow_non_finite = (flags & 1) != 0;
  const std::uint8_t method_code = (flags >> 1) & 3;
  const auto method = method_code == 0   ? EllipsoidArea::exact
                      : method_code == 1 ? EllipsoidArea::thomsen
                                         : static_cast<EllipsoidArea>(2 + in.byte());
  const bool valid_method = method == EllipsoidArea::exact || method == EllipsoidArea::thomsen;
  const double a = in.scalar(1.0), b = in.scalar(1.0), c = in.scalar(1.0);
  const bool valid_axes = [&] {
    for (const double x : {a, b, c}) {
      if (!(std::isfinite(x) && x > 0.0)) return false;
    }
    return true;
  }();

  // The free function: rejects exactly the bad axes and methods.
  try {
    const double area = ellipsoid_surface_area(a, b, c, method);
    GRAINPACK_FUZZ_REQUIRE(valid_axes && valid_method);
    check_area(a, b, c, area, method);
    // Any order of the axes gives the same value.
    GRAINPACK_FUZZ_REQUIRE(ellipsoid_surface_area(c, a, b, method) == area);
    GRAINPACK_FUZZ_REQUIRE(ellipsoid_surface_area(b, a, c, method) == area);
    // Doubling every axis multiplies the area by 4 (exactly, away from over- and underflow).
    if (std::isfinite(2 * std::max({a, b, c})) && area > 1e-290 && area < 1e300) {
      const double doubled = ellipsoid_surface_area(2 * a, 2 * b, 2 * c, method);
      GRAINPACK_FUZZ_REQUIRE(std::abs(doubled - 4 * area) <= 1e-15 * 4 * area);
    }
    // Growing one axis never shrinks the exact area (the bodies are nested).
    if (method == EllipsoidArea::exact && area > 1e-290 && area < 1e300) {
      const double grown = c * (1.0 + 0x1p-20);
      if (std::isfinite(grown)) {
        GRAINPACK_FUZZ_REQUIRE(ellipsoid_surface_area(a, b, grown) >= area * (1 - 1e-15));
      }
    }
  } catch (const std::invalid_argument&) {
    GRAINPACK_FUZZ_REQUIRE(!(valid_axes && valid_method));
  }

  // The class: rejects exactly the bad axes; support over arbitrary directions.
  try {
    const Ellipsoid e(a, b, c);
    GRAINPACK_FUZZ_REQUIRE(valid_axes);
    check_ellipsoid(e);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (const Vec3& d : {Vec3(Vec3::Zero()), Vec3(1.0, nan, 0.0), Vec3(inf, 1.0, -inf)}) {
      GRAINPACK_FUZZ_REQUIRE(e.support(d).allFinite());
    }
    for (int k = 0; k < 4 && !in.exhausted(); ++k) {
      const bool saved = in.allow_non_finite;
      in.allow_non_finite = false;  // the support contract covers finite directions of any length
      const Vec3 d = grainpack::fuzz::read_vec3<Vec3>(in, 1.0);
      in.allow_non_finite = saved;
      check_support(e, d);
    }
  } catch (const std::invalid_argument&) {
    GRAINPACK_FUZZ_REQUIRE(!valid_axes);
  }

  // from_elongation_flatness: a, a e, a e f, or a clear rejection.
  const double elongation = in.scalar(1.0), flatness = in.scalar(1.0);
  try {
    const Ellipsoid e = Ellipsoid::from_elongation_flatness(a, elongation, flatness);
    GRAINPACK_FUZZ_REQUIRE(std::isfinite(a) && a > 0.0);
    GRAINPACK_FUZZ_REQUIRE(elongation > 0.0 && elongation <= 1.0);
    GRAINPACK_FUZZ_REQUIRE(flatness > 0.0 && flatness <= 1.0);
    GRAINPACK_FUZZ_REQUIRE(e.semi_axes() == Vec3(a, a * elongation, a * elongation * flatness));
    check_area(a, a * elongation, a * elongation * flatness, e.surface_area(), EllipsoidArea::exact);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
