// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/mass_properties.hpp"

using grainpack::Ellipsoid;
using grainpack::EllipsoidArea;
using grainpack::Mat3;
using grainpack::Vec3;
using grainpack::ellipsoid_surface_area;

static_assert(grainpack::Shape<Ellipsoid>);

namespace {

using Real = long double;
constexpr Real pi_l = std::numbers::pi_v<long double>;

/// The accuracy the issue asks of the exact area, relative, over the whole domain.
constexpr double required_accuracy = 1e-12;

/// A relative error in units of double's epsilon (2.2e-16), so that test output shows it.
double in_epsilons(Real relative) {
  return double(relative) / std::numeric_limits<double>::epsilon();
}
constexpr double required_epsilons = required_accuracy / std::numeric_limits<double>::epsilon();

Real relative_error(double value, Real reference) {
  return std::abs(static_cast<Real>(value) - reference) / reference;
}

std::array<Real, 3> sorted_descending(double a, double b, double c) {
  std::array<Real, 3> axes{a, b, c};
  std::sort(axes.begin(), axes.end(), [](Real x, Real y) { return x > y; });
  return axes;
}

/// Legendre's form (DLMF 19.33.2) with libstdc++'s std::ellint_1l / std::ellint_2l in long
/// double: no GSL and no Carlson R_G. It is 0/0 at the sphere (handled apart) and
/// ill-conditioned at exactly oblate discs (k = 1 and phi near pi/2, where 1 - k^2 sin^2 phi
/// cancels inside std::ellint: 1.5e-14 wrong at 1:1:1e-6), so discs use the oblate closed form.
/// Near such discs (c/b ~ 1e-3) it is itself about 1e-14 off (checked against mpmath), still
/// 100 times inside the 1e-12 asked for.
Real legendre_area(double a_in, double b_in, double c_in) {
  const auto [a, b, c] = sorted_descending(a_in, b_in, c_in);
  if (a == c) return 4 * pi_l * a * a;
  const Real sin_phi = std::sqrt((a - c) * (a + c)) / a;  // differences first: no cancellation
  const Real cos_phi = c / a;
  const Real phi = std::atan2(sin_phi, cos_phi);
  const Real k2 = a * a * (b - c) * (b + c) / (b * b * (a - c) * (a + c));
  const Real k = std::sqrt(std::min<Real>(k2, 1));
  const Real f = std::ellint_1l(k, phi);
  const Real e = std::ellint_2l(k, phi);
  return 2 * pi_l * c * c +
         2 * pi_l * a * b / sin_phi * (e * sin_phi * sin_phi + f * cos_phi * cos_phi);
}

/// Prolate spheroid a > b = c: S = 2 pi b^2 + 2 pi a b asin(e)/e, e^2 = 1 - b^2/a^2.
/// asin(e)/e by its series below e = 1e-3 (the next term, 63 e^10/2816, is < 1e-31), else
/// asin(e) = atan2(e, b/a), exact also for needles where e -> 1.
Real prolate_area(Real a, Real b) {
  const Real e2 = (a - b) * (a + b) / (a * a);
  const Real e = std::sqrt(e2);
  const Real asin_over_e =
      e < 1e-3L ? 1 + e2 * (1.0L / 6 + e2 * (3.0L / 40 + e2 * (5.0L / 112 + e2 * 35.0L / 1152)))
                : std::atan2(e, b / a) / e;
  return 2 * pi_l * b * b + 2 * pi_l * a * b * asin_over_e;
}

/// Oblate spheroid a = b > c: S = 2 pi a^2 + 2 pi c^2 atanh(e)/e, e^2 = 1 - c^2/a^2.
/// atanh(e)/e by its series below e = 1e-3, else atanh(e) = log((1 + e)/(c/a)), exact also for
/// discs where e -> 1.
Real oblate_area(Real a, Real c) {
  const Real e2 = (a - c) * (a + c) / (a * a);
  const Real e = std::sqrt(e2);
  const Real atanh_over_e =
      e < 1e-3L ? 1 + e2 * (1.0L / 3 + e2 * (1.0L / 5 + e2 * (1.0L / 7 + e2 / 9)))
                : std::log((1 + e) / (c / a)) / e;
  return 2 * pi_l * a * a + 2 * pi_l * c * c * atanh_over_e;
}

/// Gauss-Legendre rule on [0, 1] (nodes by Newton's method on P_n, in long double).
struct GaussRule {
  std::vector<Real> nodes, weights;
};
GaussRule gauss_legendre(int n) {
  GaussRule rule;
  for (int i = 1; i <= n; ++i) {
    Real x = std::cos(pi_l * (i - 0.25L) / (n + 0.5L));
    Real derivative = 0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      Real p_previous = 1, p = x;
      for (int k = 2; k <= n; ++k) {
        const Real p_next = ((2 * k - 1) * x * p - (k - 1) * p_previous) / k;
        p_previous = p;
        p = p_next;
      }
      derivative = n * (x * p - p_previous) / (x * x - 1);
      const Real step = p / derivative;
      x -= step;
      if (std::abs(step) < 1e-19L) break;
    }
    rule.nodes.push_back((1 + x) / 2);
    rule.weights.push_back(1 / ((1 - x * x) * derivative * derivative));
  }
  return rule;
}

/// The surface integral itself, from r(u, phi) = (a sqrt(1-u^2) cos phi, b sqrt(1-u^2) sin phi,
/// c u): |r_u x r_phi| = sqrt(b^2c^2 (1-u^2) cos^2 phi + a^2c^2 (1-u^2) sin^2 phi + a^2b^2 u^2),
/// over one octant times 8. Gauss-Legendre in u; in phi the midpoint rule, which is the
/// periodic trapezoid rule here (the integrand is even about 0 and pi/2) and so converges
/// exponentially. No elliptic integral is involved.
Real quadrature_area(double a, double b, double c, const GaussRule& rule) {
  const Real aa = Real(a) * a, bb = Real(b) * b, cc = Real(c) * c;
  const int n_phi = static_cast<int>(rule.nodes.size());
  Real sum = 0;
  for (int j = 0; j < n_phi; ++j) {
    const Real phi = pi_l / 2 * (j + 0.5L) / n_phi;
    const Real cos2 = std::cos(phi) * std::cos(phi), sin2 = std::sin(phi) * std::sin(phi);
    const Real equator = bb * cc * cos2 + aa * cc * sin2;
    for (std::size_t i = 0; i < rule.nodes.size(); ++i) {
      const Real u = rule.nodes[i];
      sum += rule.weights[i] * std::sqrt(equator * (1 - u * u) + aa * bb * u * u);
    }
  }
  return 8 * sum * (pi_l / 2) / n_phi;
}

/// High-precision references: 4 pi R_G(b^2c^2, c^2a^2, a^2b^2) (DLMF 19.33.1) by mpmath 1.3.0
/// elliprg at 40 digits, the double inputs converted exactly (mpf(a)), printed to 25 digits.
struct ReferenceArea {
  double a, b, c;
  Real area;
};
constexpr ReferenceArea mpmath_areas[] = {
    {1.0, 1e-06, 1e-06, 0.000009869604401094292970228014L},              // needle
    {1.0, 1.0, 1e-06, 6.283185307270747062054924L},                      // disc
    {1.0, 0.001, 1e-06, 0.006283209792943224941370434L},                 // flat needle
    {1.0, 1e-06, 1e-12, 0.000006283185307225773274927657L},              // thinner still
    {1.0, 0.999999999999, 0.999999999998, 12.56637061433404076860133L},  // near-sphere
    {1.0, 1.0, 0.999999999999, 12.56637061435079555876749L},             // near-sphere, oblate
    {1.0, 0.999999999999, 0.999999999999, 12.56637061434241816368441L},  // near-sphere, prolate
    {1.0, 0.5, 0.25, 3.967290540778787472156522L},
    {3.0, 2.0, 1.0, 48.88214630258205969571955L},
};

/// Ratios from 1e-6 to 1 - 1e-12: log-spaced, then ever closer to 1.
std::vector<double> ratio_sweep() {
  std::vector<double> ratios;
  for (int i = 0; i <= 60; ++i) ratios.push_back(std::pow(10.0, -6.0 + 0.1 * i));
  for (int k = 1; k <= 12; ++k) ratios.push_back(1.0 - std::pow(10.0, -k));
  return ratios;
}

}  // namespace

TEST_CASE("Ellipsoid: area matches high-precision references at the extremes", "[shapes]") {
  Real worst = 0;
  for (const auto& reference : mpmath_areas) {
    // Any order of the axes gives the same area.
    const std::array<std::array<double, 3>, 3> orders{{{reference.a, reference.b, reference.c},
                                                       {reference.c, reference.a, reference.b},
                                                       {reference.b, reference.c, reference.a}}};
    for (const auto& axes : orders) {
      const Real error =
          relative_error(ellipsoid_surface_area(axes[0], axes[1], axes[2]), reference.area);
      CAPTURE(axes[0], axes[1], axes[2], double(error));
      CHECK(error < required_accuracy);
      worst = std::max(worst, error);
    }
  }
  CHECK(in_epsilons(worst) < required_epsilons);
}

TEST_CASE("Ellipsoid: area of a sphere is 4 pi r^2", "[shapes]") {
  for (const double r : {1e-100, 1e-3, 1.0, 2.5, 1e100}) {
    CHECK(ellipsoid_surface_area(r, r, r) == Approx(4.0 * std::numbers::pi * r * r).epsilon(1e-15));
    CHECK(Ellipsoid(r, r, r).surface_area() ==
          Approx(4.0 * std::numbers::pi * r * r).epsilon(1e-15));
  }
}

TEST_CASE("Ellipsoid: area matches the prolate and oblate closed forms", "[shapes]") {
  Real worst_prolate = 0, worst_oblate = 0;
  for (const double scale : {1e-3, 1.0, 40.0}) {
    for (const double ratio : ratio_sweep()) {
      const double a = scale, short_axis = scale * ratio;
      const Real prolate = prolate_area(a, short_axis);
      const Real oblate = oblate_area(a, short_axis);
      const Real e_prolate =
          relative_error(ellipsoid_surface_area(short_axis, a, short_axis), prolate);
      const Real e_oblate = relative_error(ellipsoid_surface_area(a, short_axis, a), oblate);
      CAPTURE(scale, ratio, double(e_prolate), double(e_oblate));
      CHECK(e_prolate < required_accuracy);
      CHECK(e_oblate < required_accuracy);
      worst_prolate = std::max(worst_prolate, e_prolate);
      worst_oblate = std::max(worst_oblate, e_oblate);
    }
  }
  CHECK(in_epsilons(worst_prolate) < required_epsilons);
  CHECK(in_epsilons(worst_oblate) < required_epsilons);
}

TEST_CASE("Ellipsoid: area matches Legendre's form over random axis triples", "[shapes]") {
  grainpack::Rng rng(20150692768);
  Real worst = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Longest axis 0.1 to 10; b/a and c/b log-uniform in [1e-3, 1].
    const double a = std::pow(10.0, grainpack::uniform(rng, -1.0, 1.0));
    const double b = a * std::pow(10.0, grainpack::uniform(rng, -3.0, 0.0));
    const double c = b * std::pow(10.0, grainpack::uniform(rng, -3.0, 0.0));
    const Real error = relative_error(ellipsoid_surface_area(c, a, b), legendre_area(a, b, c));
    CAPTURE(a, b, c, double(error));
    CHECK(error < required_accuracy);
    worst = std::max(worst, error);
  }
  // Triaxial extremes where Legendre's form is well conditioned (k < 1).
  for (const auto& axes : {std::array{1.0, 1e-3, 1e-6}, std::array{1.0, 1e-6, 1e-6},
                           std::array{1.0, 1.0 - 1e-12, 1.0 - 2e-12}, std::array{1.0, 0.5, 1e-6}}) {
    const Real error = relative_error(ellipsoid_surface_area(axes[0], axes[1], axes[2]),
                                      legendre_area(axes[0], axes[1], axes[2]));
    CAPTURE(axes[0], axes[1], axes[2], double(error));
    CHECK(error < required_accuracy);
    worst = std::max(worst, error);
  }
  CHECK(in_epsilons(worst) < required_epsilons);
}

TEST_CASE("Ellipsoid: area matches quadrature of the surface integral", "[shapes]") {
  const GaussRule coarse = gauss_legendre(80);
  const GaussRule fine = gauss_legendre(160);
  grainpack::Rng rng(933);
  Real worst = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // Axis ratios down to 0.2, where 160 points converge to long double precision.
    const double a = grainpack::uniform(rng, 0.5, 2.0);
    const double b = a * grainpack::uniform(rng, 0.2, 1.0);
    const double c = a * grainpack::uniform(rng, 0.2, 1.0);
    const Real reference = quadrature_area(a, b, c, fine);
    // The reference has converged: halving the rule changes it by less than 1e-15.
    REQUIRE(std::abs(quadrature_area(a, b, c, coarse) - reference) / reference < 1e-15L);
    const Real error = relative_error(ellipsoid_surface_area(a, b, c), reference);
    CAPTURE(a, b, c, double(error));
    CHECK(error < required_accuracy);
    worst = std::max(worst, error);
  }
  CHECK(in_epsilons(worst) < required_epsilons);
}

TEST_CASE("Ellipsoid: area is continuous at the disc limit and scales as length^2", "[shapes]") {
  // Below c/b = 1e-99 the area is the doubled ellipse, 2 pi a b (relative error < 2 c/b).
  const double below = ellipsoid_surface_area(1.0, 0.5, 0.5 * 0.99e-99);
  const double above = ellipsoid_surface_area(1.0, 0.5, 0.5 * 1.01e-99);
  CHECK(below == Approx(std::numbers::pi).epsilon(1e-15));
  CHECK(above == Approx(below).epsilon(1e-15));
  CHECK(ellipsoid_surface_area(1.0, 1.0, 1e-300) == Approx(2.0 * std::numbers::pi).epsilon(1e-15));
  // A needle far past the squares' underflow: 2 pi b^2 vanishes, pi^2 a b remains.
  CHECK(relative_error(ellipsoid_surface_area(1.0, 1e-200, 1e-200),
                       prolate_area(1.0L, Real(1e-200))) < required_accuracy);
  for (const double scale : {1e-100, 1e100}) {
    CHECK(ellipsoid_surface_area(scale, 0.3 * scale, 0.01 * scale) / (scale * scale) ==
          Approx(ellipsoid_surface_area(1.0, 0.3, 0.01)).epsilon(1e-14));
  }
}

TEST_CASE("Ellipsoid: cached area, overloads and axis order agree", "[shapes]") {
  const Ellipsoid e(0.7, 2.0, 1.3);
  CHECK(e.surface_area() == ellipsoid_surface_area(0.7, 2.0, 1.3));
  CHECK(e.surface_area(EllipsoidArea::exact) == e.surface_area());
  CHECK(e.surface_area(EllipsoidArea::thomsen) ==
        ellipsoid_surface_area(2.0, 1.3, 0.7, EllipsoidArea::thomsen));
  CHECK(Ellipsoid(2.0, 1.3, 0.7).surface_area() == e.surface_area());
  CHECK(e.semi_axes() == Vec3(0.7, 2.0, 1.3));
  CHECK_THROWS_AS(ellipsoid_surface_area(1.0, 1.0, 1.0, static_cast<EllipsoidArea>(7)),
                  std::invalid_argument);
}

TEST_CASE("Ellipsoid: Thomsen's approximation is within 1.2% of the exact area", "[shapes]") {
  // Thomsen's p = 1.6075 formula errs by at most 1.061% (K. Thomsen, 2004, as quoted at
  // numericana.com/answer/ellipsoid.htm); the worst case is the needle limit b, c << a, where
  // it tends to 4 (2/3)^(1/p) / pi - 1 = -1.0613%. Grid over b/a and c/b, log-spaced from 1e-6
  // and linear up to 1.
  std::vector<double> ratios = ratio_sweep();
  for (int i = 1; i <= 40; ++i) ratios.push_back(i / 40.0);
  double worst = 0;
  for (const double beta : ratios) {
    for (const double t : ratios) {
      const double exact = ellipsoid_surface_area(1.0, beta, beta * t);
      const double thomsen = ellipsoid_surface_area(1.0, beta, beta * t, EllipsoidArea::thomsen);
      worst = std::max(worst, std::abs(thomsen / exact - 1.0));
    }
  }
  const double needle_limit = 1.0 - 4.0 * std::pow(2.0 / 3.0, 1.0 / 1.6075) / std::numbers::pi;
  CHECK(worst < 0.012);
  CHECK(worst <= needle_limit);
  CHECK(worst == Approx(0.01061).margin(0.00002).epsilon(0));  // the literature's figure is attained
}

TEST_CASE("Ellipsoid: support is the farthest sampled surface point", "[shapes]") {
  grainpack::Rng rng(42);
  for (const auto& axes : {Vec3(1.0, 0.5, 0.25), Vec3(0.3, 2.0, 1.0), Vec3(1e-2, 1.0, 1e-3)}) {
    const Ellipsoid e(axes.x(), axes.y(), axes.z());
    // Parametric samples x = (a sin t cos p, b sin t sin p, c cos t).
    std::vector<Vec3> samples;
    constexpr int n_theta = 180, n_phi = 360;
    for (int i = 0; i <= n_theta; ++i) {
      const double theta = std::numbers::pi * i / n_theta;
      for (int j = 0; j < n_phi; ++j) {
        const double phi = 2.0 * std::numbers::pi * j / n_phi;
        samples.push_back(axes.cwiseProduct(Vec3(std::sin(theta) * std::cos(phi),
                                                 std::sin(theta) * std::sin(phi),
                                                 std::cos(theta))));
      }
    }
    for (int trial = 0; trial < 60; ++trial) {
      const Vec3 d = grainpack::random_unit_vector(rng);
      const Vec3 p = e.support(d);
      double sampled_max = -INFINITY;
      for (const Vec3& q : samples) sampled_max = std::max(sampled_max, q.dot(d));
      CAPTURE(axes.transpose(), d.transpose(), p.dot(d), sampled_max);
      CHECK(p.cwiseQuotient(axes).norm() == Approx(1.0).epsilon(1e-14));  // on the surface
      CHECK(p.dot(d) >= sampled_max - 1e-14);                             // beats every sample
      CHECK(p.dot(d) <= sampled_max * (1.0 + 1e-3));                      // sampling resolution
      // Outward normal A^-2 p is along d.
      const Vec3 normal = p.cwiseQuotient(axes.cwiseProduct(axes)).normalized();
      CHECK(normal.dot(d) == Approx(1.0).epsilon(1e-13));
    }
  }
}

TEST_CASE("Ellipsoid: support is finite for zero, tiny and huge directions and axes", "[shapes]") {
  const Ellipsoid e(1.0, 0.5, 0.25);
  CHECK(e.support(Vec3::Zero()).allFinite());
  const Vec3 d(0.3, -0.8, 0.5);
  const Vec3 expected = e.support(d);
  for (const double length : {1e-300, 1e300}) {
    CHECK((e.support(d * length) - expected).norm() < 1e-15);
  }
  // A subnormal d carries only about 40 significant bits, so its direction is that uncertain.
  CHECK((e.support(d * 1e-310) - expected).norm() < 1e-12);
  CHECK((e.support(Vec3(4e-320, 0.0, 0.0)) - Vec3(1.0, 0.0, 0.0)).norm() < 1e-15);
  for (const double scale : {1e-200, 1e200}) {
    const Ellipsoid scaled(scale, 0.5 * scale, 0.25 * scale);
    const Vec3 p = scaled.support(d);
    CHECK(p.allFinite());
    CHECK((p / scale - expected).norm() < 1e-15);
  }
}

TEST_CASE("Ellipsoid: volume and inertia match the closed forms and quadrature", "[shapes]") {
  const double a = 1.2, b = 0.7, c = 0.3;
  const Ellipsoid e(a, b, c);
  const double volume = 4.0 / 3.0 * std::numbers::pi * a * b * c;
  CHECK(e.volume() == Approx(volume).epsilon(1e-15));
  // Solid ellipsoid: I_xx = m (b^2 + c^2) / 5, and cyclically.
  const Mat3 inertia = e.unit_density_inertia();
  CHECK(inertia(0, 0) == Approx(volume * (b * b + c * c) / 5.0).epsilon(1e-15));
  CHECK(inertia(1, 1) == Approx(volume * (a * a + c * c) / 5.0).epsilon(1e-15));
  CHECK(inertia(2, 2) == Approx(volume * (a * a + b * b) / 5.0).epsilon(1e-15));

  // Quadrature over x = (a r s cos p, b r s sin p, c r u), s = sqrt(1 - u^2), dV = abc r^2:
  // the integrands are polynomials in r and u (exact with 6 Gauss points) and trigonometric
  // polynomials of degree 2 in p (exact with 8 midpoints).
  const GaussRule rule = gauss_legendre(6);
  constexpr int n_phi = 8;
  double quadrature_volume = 0.0;
  Mat3 quadrature_inertia = Mat3::Zero();
  for (std::size_t i = 0; i < rule.nodes.size(); ++i) {
    const double r = double(rule.nodes[i]);
    for (std::size_t j = 0; j < rule.nodes.size(); ++j) {
      const double u = 2.0 * double(rule.nodes[j]) - 1.0;  // [0, 1] -> [-1, 1]
      const double s = std::sqrt(1.0 - u * u);
      for (int k = 0; k < n_phi; ++k) {
        const double phi = 2.0 * std::numbers::pi * (k + 0.5) / n_phi;
        const double weight = double(rule.weights[i] * rule.weights[j]) * 2.0 *
                              (2.0 * std::numbers::pi / n_phi) * a * b * c * r * r;
        const Vec3 x(a * r * s * std::cos(phi), b * r * s * std::sin(phi), c * r * u);
        quadrature_volume += weight;
        quadrature_inertia += weight * (x.squaredNorm() * Mat3::Identity() - x * x.transpose());
      }
    }
  }
  CHECK(e.volume() == Approx(quadrature_volume).epsilon(1e-14));
  CHECK((inertia - quadrature_inertia).norm() < 1e-14 * inertia.norm());

  // A needle: the small moment is not lost to cancellation against a^2.
  const Ellipsoid needle(1.0, 1e-9, 2e-9);
  CHECK(needle.unit_density_inertia()(0, 0) ==
        Approx(needle.volume() * (1e-18 + 4e-18) / 5.0).epsilon(1e-15));

  const auto props = grainpack::mass_properties(e, 2650.0);
  CHECK(props.mass == Approx(2650.0 * volume).epsilon(1e-15));
  CHECK(props.inertia(2, 2) == Approx(2650.0 * inertia(2, 2)).epsilon(1e-15));
  CHECK(e.bounding_radius() == a);
  CHECK(Ellipsoid(0.2, 3.0, 1.0).bounding_radius() == 3.0);
}

TEST_CASE("Ellipsoid: from_elongation_flatness builds a, a e, a e f", "[shapes]") {
  const Ellipsoid e = Ellipsoid::from_elongation_flatness(2.0, 0.6, 0.5);
  CHECK(e.semi_axes().x() == 2.0);
  CHECK(e.semi_axes().y() == Approx(1.2).epsilon(1e-15));
  CHECK(e.semi_axes().z() == Approx(0.6).epsilon(1e-15));
  CHECK(e.surface_area() == ellipsoid_surface_area(2.0, 2.0 * 0.6, 2.0 * 0.6 * 0.5));
  const Ellipsoid sphere = Ellipsoid::from_elongation_flatness(1.0, 1.0, 1.0);
  CHECK(sphere.surface_area() == Approx(4.0 * std::numbers::pi).epsilon(1e-15));
}

TEST_CASE("Ellipsoid: rejects bad semi-axes, elongation and flatness", "[shapes][input]") {
  const double bad_values[] = {0.0, -1.0, std::nan(""), INFINITY, -INFINITY};
  for (const double bad : bad_values) {
    CAPTURE(bad);
    CHECK_THROWS_WITH(Ellipsoid(bad, 1.0, 1.0),
                      Catch::Contains("Ellipsoid: a =") && Catch::Contains("> 0"));
    CHECK_THROWS_WITH(Ellipsoid(1.0, bad, 1.0),
                      Catch::Contains("Ellipsoid: b =") && Catch::Contains("> 0"));
    CHECK_THROWS_WITH(Ellipsoid(1.0, 1.0, bad),
                      Catch::Contains("Ellipsoid: c =") && Catch::Contains("> 0"));
    CHECK_THROWS_WITH(ellipsoid_surface_area(bad, 1.0, 1.0), Catch::Contains("a ="));
    CHECK_THROWS_WITH(ellipsoid_surface_area(1.0, bad, 1.0), Catch::Contains("b ="));
    CHECK_THROWS_WITH(ellipsoid_surface_area(1.0, 1.0, bad), Catch::Contains("c ="));
    CHECK_THROWS_WITH(Ellipsoid::from_elongation_flatness(bad, 0.5, 0.5), Catch::Contains("a ="));
  }
  for (const double bad : {0.0, -0.5, 1.0000001, 2.0, std::nan(""), double(INFINITY)}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH(Ellipsoid::from_elongation_flatness(1.0, bad, 0.5),
                      Catch::Contains("elongation =") && Catch::Contains("(0, 1]"));
    CHECK_THROWS_WITH(Ellipsoid::from_elongation_flatness(1.0, 0.5, bad),
                      Catch::Contains("flatness =") && Catch::Contains("(0, 1]"));
  }
  CHECK_THROWS_WITH(Ellipsoid::from_elongation_flatness(1e-300, 1e-20, 1e-10),
                    Catch::Contains("underflowed"));
}

TEST_CASE("Ellipsoid: sphericity with elongation and flatness above 0.5 (paper, Fig. 4a)",
          "[shapes][paper]") {
  // He et al. (2015) read Figure 4(a) as: sphericity is "close to 1" when elongation and
  // flatness both exceed 0.5. Measured: the minimum over that region is at the corner
  // (elongation = flatness = 0.5, axes 1 : 0.5 : 0.25) and is 0.7919, the sphericity the paper
  // gives the crushed rocks GR and LS (0.79); along the region's edges it is >= 0.91. So the
  // claim holds only loosely. The bounds below bracket the measured value by +-0.002.
  double minimum = 2.0, at_elongation = 0.0, at_flatness = 0.0;
  for (int i = 0; i <= 25; ++i) {
    for (int j = 0; j <= 25; ++j) {
      const double elongation = 0.5 + 0.02 * i, flatness = 0.5 + 0.02 * j;
      const double value =
          grainpack::sphericity(Ellipsoid::from_elongation_flatness(1.0, elongation, flatness));
      CHECK(value <= 1.0 + 1e-15);
      if (value < minimum) {
        minimum = value;
        at_elongation = elongation;
        at_flatness = flatness;
      }
    }
  }
  CHECK(at_elongation == 0.5);
  CHECK(at_flatness == 0.5);
  CHECK(minimum > 0.790);
  CHECK(minimum < 0.794);
  // Cross-check the corner with the independent Legendre reference: (36 pi)^(1/3) V^(2/3) / S.
  const Real corner_volume = 4 * pi_l / 3 * 0.5L * 0.25L;
  const Real corner = std::cbrt(36 * pi_l) * std::pow(corner_volume, 2.0L / 3) /
                      legendre_area(1.0, 0.5, 0.25);
  CHECK(minimum == Approx(double(corner)).epsilon(1e-12));
  // The edges: a prolate 1 : 0.5 : 0.5 and an oblate 1 : 1 : 0.5 stay above 0.9.
  CHECK(grainpack::sphericity(Ellipsoid(1.0, 0.5, 0.5)) > 0.9);
  CHECK(grainpack::sphericity(Ellipsoid(1.0, 1.0, 0.5)) > 0.9);
}

TEST_CASE("Carlson integrals: GSL values and domain guard", "[shapes][gsl]") {
  using grainpack::detail::carlson_rd;
  using grainpack::detail::carlson_rf;
  // Test values of Carlson (1995), Numer. Algorithms 10:13-26, printed to 14 digits.
  CHECK(carlson_rf(1.0, 2.0, 0.0) == Approx(1.3110287771461).epsilon(1e-13));
  CHECK(carlson_rf(2.0, 3.0, 4.0) == Approx(0.58408284167715).epsilon(1e-13));
  CHECK(carlson_rd(0.0, 2.0, 1.0) == Approx(1.7972103521034).epsilon(1e-13));
  CHECK(carlson_rd(2.0, 3.0, 4.0) == Approx(0.16510527294261).epsilon(1e-13));
  // Outside GSL's domain the default GSL error handler would abort() the process, so the
  // wrappers must throw first; reaching the next line at all is part of the test.
  CHECK_THROWS_AS(carlson_rf(0.0, 0.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(carlson_rf(-1.0, 1.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(carlson_rf(std::nan(""), 1.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(carlson_rf(INFINITY, 1.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(carlson_rd(0.0, 0.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(carlson_rd(1.0, 1.0, 1e-210), std::invalid_argument);
  CHECK_THROWS_AS(carlson_rd(1.0, 1e201, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(carlson_rd(std::nan(""), 1.0, 1.0), std::invalid_argument);
  // The edges of the guarded domain are accepted and finite (R_D(0, 1, z) is about 3 / z).
  CHECK(std::isfinite(carlson_rd(0.0, 1.0, 1e-200)));
  CHECK(std::isfinite(carlson_rf(0.0, 1e-300, 1.0)));
  // A bad status (only returned when the host has switched GSL's handler off) throws.
  CHECK_NOTHROW(grainpack::detail::require_gsl_success(GSL_SUCCESS, "gsl_sf_ellint_RD_e"));
  CHECK_THROWS_WITH(grainpack::detail::require_gsl_success(GSL_EDOM, "gsl_sf_ellint_RD_e"),
                    Catch::Contains("gsl_sf_ellint_RD_e") && Catch::Contains("status 1"));
  CHECK_THROWS_AS(grainpack::detail::require_gsl_success(GSL_EMAXITER, "gsl_sf_ellint_RF_e"),
                  std::runtime_error);
}
