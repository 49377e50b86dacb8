// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

#include <catch2/catch.hpp>

#include "contact/contact_shapes.hpp"
#include "grainpack/contact/ellipsoid_pair.hpp"
#include "grainpack/shapes/ellipsoid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using namespace grainpack;
using namespace grainpack::testing;

namespace {

detail::EllipsoidForm form(const Ellipsoid& e, const Pose& p) {
  return detail::ellipsoid_form(e.semi_axes(), p.orientation.toRotationMatrix(), p.position);
}

}  // namespace

TEST_CASE("ellipsoid pair: the minimum matches a dense global search", "[contact]") {
  Rng rng(21);
  int overlaps = 0;
  for (int i = 0; i < 16; ++i) {
    const Ellipsoid a(uniform(rng, 0.1, 1.0), uniform(rng, 0.1, 1.0), uniform(rng, 0.1, 1.0));
    const Ellipsoid b(uniform(rng, 0.1, 1.0), uniform(rng, 0.1, 1.0), uniform(rng, 0.1, 1.0));
    Pose pa, pb;
    pa.orientation = random_orientation(rng);
    pb.orientation = random_orientation(rng);
    pb.position = random_unit_vector(rng) * uniform(rng, 0.0, 0.8) * (a.bounding_radius() + b.bounding_radius());
    const ReferenceContact ref = support_reference(a, pa, b, pb);
    const double scale = a.bounding_radius() + b.bounding_radius();
    const detail::EllipsoidPairResult m = detail::ellipsoid_pair_minimum(form(a, pa), form(b, pb), scale);
    REQUIRE(std::isfinite(m.value));
    if (ref.depth > 0.0) {
      ++overlaps;
      CHECK(m.converged);
      // Tolerance 1e-9 relative: the reference pattern search is exact to ~1e-12 in value.
      CHECK(m.value == Approx(ref.depth).epsilon(1e-9));
      CHECK(angle_degrees(m.normal, ref.normal) < 1e-3);
    } else {
      CHECK(m.value < 1e-12);  // separated: the method finds a separating axis
    }
  }
  CHECK(overlaps > 8);
}

TEST_CASE("ellipsoid pair: coincident centres find the global minimum", "[contact]") {
  // The case where a single Newton start failed (findings: 1 of 100): check 30 pairs.
  Rng rng(22);
  for (int i = 0; i < 30; ++i) {
    const Ellipsoid a(uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0));
    const Ellipsoid b(uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0));
    Pose pa, pb;
    pa.orientation = random_orientation(rng);
    pb.orientation = random_orientation(rng);
    const ReferenceContact ref = support_reference(a, pa, b, pb, 8000);
    const detail::EllipsoidPairResult m = detail::ellipsoid_pair_minimum(form(a, pa), form(b, pb), 2.0);
    CHECK(m.value == Approx(ref.depth).epsilon(1e-9));
  }
}

TEST_CASE("ellipsoid pair: flat ellipsoids and spheres", "[contact]") {
  // Two flat discs (c/a = 1e-4), nearly parallel and stacked with an offset.
  Rng rng(23);
  const Ellipsoid flat(1.0, 0.8, 1e-4);
  for (int i = 0; i < 8; ++i) {
    Pose pa, pb;
    pa.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(uniform(rng, -0.02, 0.02), random_unit_vector(rng)));
    pb.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(uniform(rng, -0.02, 0.02), random_unit_vector(rng)));
    pb.position = Vec3(uniform(rng, -0.6, 0.6), uniform(rng, -0.6, 0.6), uniform(rng, 0.0, 2e-4));
    const ReferenceContact ref = support_reference(flat, pa, flat, pb, 40000);
    const detail::EllipsoidPairResult m = detail::ellipsoid_pair_minimum(form(flat, pa), form(flat, pb), 2.0);
    REQUIRE(std::isfinite(m.value));
    if (ref.depth > 0.0) {
      CHECK(m.value == Approx(ref.depth).epsilon(1e-6));
    } else {
      CHECK(m.value < 1e-12);
    }
  }
  // Equal axes: the sphere-sphere closed form.
  Pose pa, pb;
  pb.position = Vec3(0.3, 0.4, 0.0);
  const detail::EllipsoidForm s1 = detail::ellipsoid_form(Vec3::Constant(0.4), Mat3::Identity(), pa.position);
  const detail::EllipsoidForm s2 = detail::ellipsoid_form(Vec3::Constant(0.2), Mat3::Identity(), pb.position);
  const Contact c = detail::ellipsoid_pair_contact(s1, s2, 0.6);
  REQUIRE(c.status == ContactStatus::overlap);
  CHECK(c.depth == Approx(0.1).epsilon(1e-14));
  CHECK((c.normal - Vec3(0.6, 0.8, 0.0)).norm() < 1e-12);
  CHECK((c.point - Vec3(0.6 * 0.35, 0.8 * 0.35, 0.0)).norm() < 1e-12);
}

namespace ellipsoid_pair_tests {

using LV = Eigen::Matrix<long double, 3, 1>;
using LM = Eigen::Matrix<long double, 3, 3>;

/// Reference minimum of f(u) = (p_A - p_B) . u + |S_A R_A' u| + |S_B R_B' u| over unit u, in
/// long double and independent of the library: 20,000 Fibonacci directions, then a shrinking
/// 8-direction pattern search (derivative free, so the kinks of thin bodies are no trouble)
/// from the best 12 of them and from the +-principal axes of both bodies (a thin body's valleys
/// are narrower than the grid there), down to steps of 1e-15 rad.
struct Reference {
  long double depth;
  Vec3 normal;
};

inline Reference reference_minimum(const Vec3& sa, const Mat3& ra, const Vec3& pa, const Vec3& sb,
                                   const Mat3& rb, const Vec3& pb, int grid = 20000) {
  const LM rta = ra.transpose().cast<long double>(), rtb = rb.transpose().cast<long double>();
  const LV la = sa.cast<long double>(), lb = sb.cast<long double>();
  const LV d = pa.cast<long double>() - pb.cast<long double>();
  const auto f = [&](const LV& u) {
    return d.dot(u) + la.cwiseProduct(rta * u).norm() + lb.cwiseProduct(rtb * u).norm();
  };
  struct Candidate {
    long double value;
    LV u;
  };
  std::vector<Candidate> grid_points;
  grid_points.reserve(static_cast<std::size_t>(grid));
  const long double golden = 3.14159265358979323846264338327950288L * (3.0L - std::sqrt(5.0L));
  for (int i = 0; i < grid; ++i) {
    const long double z = 1.0L - (2.0L * i + 1.0L) / grid;
    const long double r = std::sqrt(1.0L - z * z), phi = golden * i;
    const LV u(r * std::cos(phi), r * std::sin(phi), z);
    grid_points.push_back({f(u), u});
  }
  const std::size_t keep = 12;
  std::partial_sort(grid_points.begin(), grid_points.begin() + keep, grid_points.end(),
                    [](const Candidate& x, const Candidate& y) { return x.value < y.value; });
  std::vector<LV> starts;
  for (std::size_t c = 0; c < keep; ++c) starts.push_back(grid_points[c].u);
  for (int i = 0; i < 3; ++i) {
    for (const long double sign : {1.0L, -1.0L}) {
      starts.push_back(sign * rta.row(i).transpose());
      starts.push_back(sign * rtb.row(i).transpose());
    }
  }
  Reference out{std::numeric_limits<long double>::infinity(), Vec3::UnitX()};
  std::array<long double, 8> cosines, sines;
  for (int k = 0; k < 8; ++k) {
    cosines[static_cast<std::size_t>(k)] = std::cos(k * 0.78539816339744830961566084581987572L);
    sines[static_cast<std::size_t>(k)] = std::sin(k * 0.78539816339744830961566084581987572L);
  }
  for (LV u : starts) {
    long double value = f(u);
    long double step = 0.03L;
    // A success is extended along its direction with doubling steps (a line search), so a narrow
    // valley is followed in few moves; the move cap bounds a creep along a kink.
    for (int moves = 0; step > 1e-15L && moves < 4000; ++moves) {
      const LV e1 = (std::abs(u.x()) < 0.6L ? LV::UnitX() : LV::UnitY()).cross(u).normalized();
      const LV e2 = u.cross(e1);
      bool improved = false;
      for (int k = 0; k < 8 && !improved; ++k) {
        const LV direction = cosines[static_cast<std::size_t>(k)] * e1 + sines[static_cast<std::size_t>(k)] * e2;
        for (long double s = step; s < 1.0L; s *= 2.0L) {
          const LV trial = (u + s * direction).normalized();
          const long double v = f(trial);
          if (!(v < value)) break;
          value = v;
          u = trial;
          improved = true;
        }
      }
      if (!improved) step *= 0.5L;
    }
    if (value < out.depth) out = {value, u.cast<double>()};
  }
  return out;
}

/// Both argument orders against the reference: depth within tol of it, the same depth bits in
/// both orders and exactly negated normals. Returns the larger depth error of the two orders.
inline double check_both_orders(const Vec3& sa, const Mat3& ra, const Vec3& pa, const Vec3& sb,
                                const Mat3& rb, const Vec3& pb, double tol, int grid = 20000) {
  const double scale = sa.maxCoeff() + sb.maxCoeff();
  const Reference ref = reference_minimum(sa, ra, pa, sb, rb, pb, grid);
  const detail::EllipsoidForm fa = detail::ellipsoid_form(sa, ra, pa);
  const detail::EllipsoidForm fb = detail::ellipsoid_form(sb, rb, pb);
  const detail::EllipsoidPairResult ab = detail::ellipsoid_pair_minimum(fa, fb, scale);
  const detail::EllipsoidPairResult ba = detail::ellipsoid_pair_minimum(fb, fa, scale);
  const double reference = static_cast<double>(ref.depth);
  CHECK(ab.value == ba.value);
  CHECK(ab.normal == Vec3(-ba.normal));
  if (!(reference > tol)) {  // separated (or touching to tolerance): a separating axis will do
    CHECK(ab.value <= tol);
    return 0.0;
  }
  CHECK(ab.converged);
  CHECK(ba.converged);
  CHECK(std::abs(ab.value - reference) <= tol);
  CHECK(std::abs(ba.value - reference) <= tol);
  return std::max(std::abs(ab.value - reference), std::abs(ba.value - reference));
}

// Regressions against the long double reference, in both argument orders. The reference's own
// error is ~1e-15 of the size (long double, pattern steps down to 1e-15 rad), so the 1e-9
// (r_A + r_B) tolerance is the method's, with margin.

TEST_CASE("ellipsoid pair: concentric flat ellipsoid and unit sphere, both orders", "[contact]") {
  // The fuzz input: the axis start of a concentric pair is a saddle (the 9.46e-4 axis; the
  // gradient vanishes there by symmetry); accepting it gave 1.000946 in one order and 1.000000
  // in the other. The minimum is along the 4.67e-62 axis: depth 1 + 4.67e-62. Rotated copies
  // also check that the thin axis survives (R S^2 R' rounds it to ~1e-8).
  Rng rng(33);
  const Vec3 sa(1.0, 4.67e-62, 9.46e-4), sb = Vec3::Constant(1.0);
  for (int i = 0; i < 6; ++i) {
    const Mat3 ra = i == 0 ? Mat3::Identity() : random_orientation(rng).toRotationMatrix();
    const Mat3 rb = i < 2 ? Mat3::Identity() : random_orientation(rng).toRotationMatrix();
    const detail::EllipsoidForm fa = detail::ellipsoid_form(sa, ra, Vec3::Zero());
    const detail::EllipsoidForm fb = detail::ellipsoid_form(sb, rb, Vec3::Zero());
    const detail::EllipsoidPairResult ab = detail::ellipsoid_pair_minimum(fa, fb, 2.0);
    const detail::EllipsoidPairResult ba = detail::ellipsoid_pair_minimum(fb, fa, 2.0);
    CHECK(std::abs(ab.value - 1.0) <= 1e-12);
    CHECK(std::abs(ba.value - 1.0) <= 1e-12);
    CHECK(ab.value == ba.value);
    CHECK(std::abs(std::abs(ab.normal.dot(ra.col(1))) - 1.0) <= 1e-12);
    const Contact c1 = detail::ellipsoid_pair_contact(fa, fb, 2.0);
    const Contact c2 = detail::ellipsoid_pair_contact(fb, fa, 2.0);
    CHECK(c1.depth == c2.depth);
    CHECK(c1.normal == Vec3(-c2.normal));
    CHECK(c1.point == c2.point);
  }
}

TEST_CASE("ellipsoid pair: deep 1 x 0.5 x 0.3 pairs find the global minimum", "[contact]") {
  // Deep overlaps have several local minima; the two-start method missed by up to 0.019 in 5 of
  // 1,150 random pairs. Pairs from a fixed seed (the reference costs ~2 ms each).
  Rng rng(34);
  const Vec3 s(1.0, 0.5, 0.3);
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    const Mat3 ra = random_orientation(rng).toRotationMatrix();
    const Mat3 rb = random_orientation(rng).toRotationMatrix();
    const Vec3 pb = random_unit_vector(rng) * uniform(rng, 0.0, 0.6);
    // A 5,000-point grid: these bodies are not thin, their valleys are wide.
    worst = std::max(worst, check_both_orders(s, ra, Vec3::Zero(), s, rb, pb, 1e-9 * 2.0, 5000));
  }
  CHECK(worst <= 2e-9);
}

TEST_CASE("ellipsoid pair: ordinary touching pairs, both orders", "[contact]") {
  // 1 x 0.75 x 0.5 pairs at depth ~1% of the size: the rolling-ball certificate's common case.
  Rng rng(35);
  const Vec3 s(1.0, 0.75, 0.5);
  for (int i = 0; i < 24; ++i) {
    const Mat3 ra = random_orientation(rng).toRotationMatrix();
    const Mat3 rb = random_orientation(rng).toRotationMatrix();
    const Vec3 direction = random_unit_vector(rng);
    // Placement only (the check is against the reference): bisect the distance for depth 0.02.
    double lo = 0.0, hi = 2.0;
    for (int k = 0; k < 40; ++k) {
      const double mid = 0.5 * (lo + hi);
      const detail::EllipsoidPairResult m = detail::ellipsoid_pair_minimum(
          detail::ellipsoid_form(s, ra, Vec3::Zero()), detail::ellipsoid_form(s, rb, mid * direction), 2.0);
      (m.value > 0.02 ? lo : hi) = mid;
    }
    check_both_orders(s, ra, Vec3::Zero(), s, rb, lo * direction, 1e-9 * 2.0);
  }
}


TEST_CASE("ellipsoid pair: ellipsoid against thin discs, both orders", "[contact]") {
  // Ellipsoid 1 x 0.5 x 0.3 against a disc 0.8 x 0.72 x t: order-dependent depths for t <= 1e-9
  // (the disc's thin axis rounded away in R S^2 R'). What holds now: both orders give the same
  // bits, within 1e-9 of the size of the reference. The limit: for t <= 1e-9 the minimum often
  // sits on the disc's rim kink (curvature ~ 1/t), where Newton stops up to ~3e-10 of the size
  // above the reference (exact to rounding for t >= 1e-6); no tighter bound is asserted.
  const Vec3 sa(1.0, 0.5, 0.3);
  for (const double t : {1e-6, 1e-9, 1e-30, 1e-60}) {
    Rng rng(32);
    for (int i = 0; i < 30; ++i) {
      const Mat3 ra = random_orientation(rng).toRotationMatrix();
      const Mat3 rb = random_orientation(rng).toRotationMatrix();
      const Vec3 pb = random_unit_vector(rng) * uniform(rng, 0.0, 1.2);
      const double error = check_both_orders(sa, ra, Vec3::Zero(), Vec3(0.8, 0.72, t), rb, pb, 1e-9 * 1.8);
      if (t >= 1e-6) CHECK(error <= 1e-14);
    }
  }
}

}  // namespace ellipsoid_pair_tests
