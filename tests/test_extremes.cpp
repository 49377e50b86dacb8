// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// The edges of each numerical method: ellipsoid axis ratios of 1e-6 and 1 +- 1e-12, axes whose
// ratios or products leave double range, polyhedra with nearly coplanar faces and sliver faces,
// contacts touching within 1e-12, penetration of 50% of the size, size ratios of 1000:1. Each
// case asserts a finite, bounded, correct answer (against an independent reference) or a clear
// error. Cases that tests/shapes/test_ellipsoid.cpp, tests/shapes/test_convex_polyhedron.cpp
// and tests/contact/*.cpp already cover (area over the ratio sweep, support at tiny and huge
// |d|, cubes touching within 1e-12, boxes at 1000:1, flat ellipsoids at 1e-4) are not repeated.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "contact/contact_shapes.hpp"
#include "grainpack/analysis/regression.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/analysis/sieve_size.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"
#include "grainpack/shapes/sphere.hpp"

using namespace grainpack;
using grainpack::testing::hull_reference;
using grainpack::testing::posed_support;
using grainpack::testing::random_orientation;
using grainpack::testing::support_reference;

namespace {

using Real = long double;
constexpr Real pi_l = std::numbers::pi_v<long double>;

bool finite(const Contact& c) {
  return std::isfinite(c.depth) && c.normal.allFinite() && c.point.allFinite();
}

/// Distance from an exterior point p to the axis-aligned ellipsoid with semi-axes `axes`, in
/// long double: the closest point is x_i = a_i^2 p_i / (a_i^2 + t) with t > 0 the root of
/// sum (a_i p_i / (a_i^2 + t))^2 = 1, which decreases in t (Eberly, "Distance from a point to
/// an ellipse, an ellipsoid, or a hyperellipsoid", 2013); found by bisection.
Real point_ellipsoid_distance(const Vec3& axes, const Vec3& p) {
  const auto excess = [&](Real t) {
    Real sum = 0;
    for (int i = 0; i < 3; ++i) {
      const Real a = axes[i];
      const Real q = a * p[i] / (a * a + t);
      sum += q * q;
    }
    return sum - 1;
  };
  Real lo = 0, hi = 1;
  while (excess(hi) > 0) hi *= 2;
  for (int k = 0; k < 400; ++k) {
    const Real mid = 0.5L * (lo + hi);
    (excess(mid) > 0 ? lo : hi) = mid;
  }
  Real d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const Real a = axes[i];
    const Real x = a * a * p[i] / (a * a + lo);
    d2 += (x - p[i]) * (x - p[i]);
  }
  return std::sqrt(d2);
}

/// Support point of the axis-aligned ellipsoid, A^2 d / |A d|, in long double.
Vec3 reference_support(const Vec3& axes, const Vec3& d) {
  Real n2 = 0;
  for (int i = 0; i < 3; ++i) n2 += static_cast<Real>(axes[i]) * axes[i] * d[i] * d[i];
  const Real n = std::sqrt(n2);
  Vec3 p;
  for (int i = 0; i < 3; ++i) p[i] = static_cast<double>(static_cast<Real>(axes[i]) * axes[i] * d[i] / n);
  return p;
}

/// Largest distance of a face's vertices from its stored plane, and of any vertex in front of
/// any plane, relative to the bounding radius: both must stay within the 1e-9 tolerance.
double plane_inconsistency(const ConvexPolyhedron& p) {
  double worst = 0.0;
  for (std::size_t f = 0; f < p.faces().size(); ++f) {
    const Vec3& n = p.face_normals()[f];
    const double o = p.face_offsets()[f];
    for (const int i : p.faces()[f]) {
      worst = std::max(worst, std::abs(n.dot(p.vertices()[static_cast<std::size_t>(i)]) - o));
    }
    for (const Vec3& v : p.vertices()) worst = std::max(worst, n.dot(v) - o);
  }
  return worst / p.bounding_radius();
}

std::vector<Vec3> box_corners(double a, double b, double c) {
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back(i & 1 ? 0.5 * a : -0.5 * a, i & 2 ? 0.5 * b : -0.5 * b,
                         i & 4 ? 0.5 * c : -0.5 * c);
  }
  return corners;
}
std::vector<std::vector<int>> box_faces() {
  return {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
}

/// B (orientation kept) placed so that its support point along -u sits on A's support point
/// along u, then moved by gap along u: the bodies touch there with common normal u, and the
/// gap (negative: an overlap) is their separation to second order in it.
template <class A, class B>
Pose touching_pose(const A& a, const Pose& pa, const B& b, Pose pb, const Vec3& u, double gap) {
  pb.position = Vec3::Zero();
  pb.position = posed_support(a, pa, u) - posed_support(b, pb, Vec3(-u)) + gap * u;
  return pb;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Ellipsoids: axes whose ratios or products leave double range, ratios 1e-6 and 1 +- 1e-12.

TEST_CASE("Extremes: a needle whose b/a underflows keeps its area pi^2 a b", "[extremes][shapes]") {
  // Prolate spheroid S = 2 pi b^2 + 2 pi a b arcsin(e) / e -> pi^2 a b as b/a -> 0; at
  // b/a = 1e-600 the correction is far below rounding. (The ratio b/a underflowed to 0 and
  // made the area 0 before the exact and Thomsen formulas were written with the factor b.)
  CHECK(ellipsoid_surface_area(1e300, 1e-300, 1e-300) ==
        Approx(std::numbers::pi * std::numbers::pi).epsilon(1e-14));
  CHECK(ellipsoid_surface_area(1e200, 1e-200, 1e-200) ==
        Approx(std::numbers::pi * std::numbers::pi).epsilon(1e-14));
  // A disc (c/b below 1e-99: area 2 pi a b) whose 2 pi a alone overflows, though 2 pi a b
  // = 1.46e308 does not (found by fuzz_ellipsoid, corpus regression_disc_area_overflow).
  const double a_max = 1.7976931348599584e308, b_disc = 0.128875732421875;
  const double disc_area = ellipsoid_surface_area(a_max, b_disc, 7.1436711955142186e-102);
  CHECK(std::isfinite(disc_area));
  CHECK(disc_area == Approx(2.0 * std::numbers::pi * (a_max * b_disc)).epsilon(1e-15));
  // Thomsen's needle limit: 4 pi a b (2/3)^(1/p), p = 1.6075.
  CHECK(ellipsoid_surface_area(1e300, 1e-300, 1e-300, EllipsoidArea::thomsen) ==
        Approx(4.0 * std::numbers::pi * std::pow(2.0 / 3.0, 1.0 / 1.6075)).epsilon(1e-14));
  // Thomsen stays within its 1.061% of the exact value there (numericana.com/answer/ellipsoid.htm).
  CHECK(ellipsoid_surface_area(1e300, 1e-300, 1e-300, EllipsoidArea::thomsen) /
            ellipsoid_surface_area(1e300, 1e-300, 1e-300) >
        1.0 - 0.01065);
}

TEST_CASE("Extremes: ellipsoid volume and inertia do not overflow in partial products",
          "[extremes][shapes]") {
  // a b = 5e399 overflows, a b c = 5e295 does not; a^2 = 1e320 overflows, V a^2 / 5 does not.
  const Ellipsoid wide(1e200, 5e199, 1e-104);
  CHECK(wide.volume() == Approx(4.0 / 3.0 * std::numbers::pi * 5e295).epsilon(1e-14));
  const Ellipsoid needle(1e160, 1e-200, 1e-200);
  const Real volume = 4 * pi_l / 3 * 1e160L * 1e-200L * 1e-200L;
  CHECK(needle.volume() == Approx(static_cast<double>(volume)).epsilon(1e-14));
  const Mat3 inertia = needle.unit_density_inertia();
  CHECK(inertia(1, 1) == Approx(static_cast<double>(volume / 5 * 1e320L)).epsilon(1e-14));
  CHECK(inertia(0, 0) == Approx(static_cast<double>(volume / 5 * 2e-400L)).epsilon(1e-14));
  // Beyond range the values are the IEEE limits, never NaN.
  const Ellipsoid huge(1e200, 1e200, 1e200);
  CHECK(huge.volume() == std::numeric_limits<double>::infinity());
  CHECK_FALSE(std::isnan(huge.unit_density_inertia()(0, 0)));
}

TEST_CASE("Extremes: ellipsoid support across axis ratios beyond double range",
          "[extremes][shapes]") {
  // Axes 1e200 : 4e-289 : 1e300 and d = (0, 1e300, 1.3e-231): the z term c d_z = 1.3e69 beats
  // b d_y = 4e11, but d / max|d| underflows d_z; the support must still be (0, ~0, c).
  const Ellipsoid e(1e200, 4.2e-289, 1e300);
  const Vec3 d(0.0, 1e300, 1.3e-231);
  const Vec3 p = e.support(d);
  CHECK(p.allFinite());
  CHECK(p.z() == Approx(1e300).epsilon(1e-15));
  CHECK(std::abs(p.y()) < 1e-300);
  // Subnormal axes are exact inputs: the support stays exact to a few ulps.
  const Ellipsoid subnormal(4.4760848518047455e-316, 8.8272902837533136e-311, 1.0);
  const Vec3 q(-0.39794921875, 0.4671630859375, 4.0729056712839695e-312);
  CHECK((subnormal.support(q) - reference_support(subnormal.semi_axes(), q)).norm() < 1e-15);
  // A non-finite direction has no direction: a finite point of the set (the centre).
  CHECK(e.support(Vec3(1.0, std::nan(""), 0.0)).allFinite());
  CHECK(Ellipsoid(1, 2, 3).support(Vec3(INFINITY, 0, 0)).allFinite());
}

TEST_CASE("Extremes: ellipsoids with axis ratio 1e-6", "[extremes][shapes]") {
  Rng rng(61);
  for (const Vec3& axes : {Vec3(1.0, 1e-6, 1e-6), Vec3(1.0, 1.0, 1e-6), Vec3(1e-6, 1.0, 0.5)}) {
    const Ellipsoid e(axes.x(), axes.y(), axes.z());
    CAPTURE(axes.transpose());
    // Support: on the surface and exact, also for directions within 1e-9 of the thin plane.
    for (int k = 0; k < 200; ++k) {
      Vec3 d = random_unit_vector(rng);
      if (k % 2 == 0) d[2] *= 1e-9;
      const Vec3 p = e.support(d);
      CHECK(p.cwiseQuotient(axes).norm() == Approx(1.0).epsilon(1e-14));
      CHECK((p - reference_support(axes, d)).cwiseQuotient(axes).norm() < 1e-14);
    }
    // Inertia as V/5 (sums of the two other squares): no cancellation for the thin axes.
    const Real v = 4 * pi_l / 3 * axes.x() * axes.y() * axes.z();
    const Mat3 inertia = e.unit_density_inertia();
    for (int i = 0; i < 3; ++i) {
      const Real s = static_cast<Real>(axes[(i + 1) % 3]) * axes[(i + 1) % 3] +
                     static_cast<Real>(axes[(i + 2) % 3]) * axes[(i + 2) % 3];
      CHECK(inertia(i, i) == Approx(static_cast<double>(v / 5 * s)).epsilon(1e-14));
    }
    // Principal dimensions are the full axes.
    const PrincipalDimensions dims = principal_dimensions(e);
    std::vector<double> sorted{2 * axes.x(), 2 * axes.y(), 2 * axes.z()};
    std::sort(sorted.rbegin(), sorted.rend());
    CHECK(dims.length == Approx(sorted[0]).epsilon(1e-12));
    CHECK(dims.width == Approx(sorted[1]).epsilon(1e-12));
    CHECK(dims.thickness == Approx(sorted[2]).epsilon(1e-9));
    CHECK(sphericity(e) > 0.0);
    CHECK(sphericity(e) < 1.0);
  }
}

TEST_CASE("Extremes: ellipsoids within 1e-12 of a sphere", "[extremes][shapes][analysis]") {
  const Ellipsoid e(1.0, 1.0 + 1e-12, 1.0 - 1e-12);
  // Sphericity <= 1 (isoperimetric) and within rounding of 1; a sphere is 1 to rounding.
  CHECK(sphericity(e) <= 1.0 + 4 * std::numeric_limits<double>::epsilon());
  CHECK(sphericity(e) > 1.0 - 1e-13);
  CHECK(sphericity(Sphere(0.37)) <= 1.0 + 4 * std::numeric_limits<double>::epsilon());
  // Nearly repeated inertia eigenvalues: the principal frame is ill-defined, but the widths
  // along any frame of the near-degenerate space differ by at most 2e-12, so they stay exact.
  const PrincipalDimensions dims = principal_dimensions(e);
  CHECK(dims.length >= dims.width);
  CHECK(dims.width >= dims.thickness);
  CHECK(std::abs(dims.length - 2.0) <= 3e-12);
  CHECK(std::abs(dims.thickness - 2.0) <= 3e-12);
  CHECK(std::abs(dims.axes.determinant() - 1.0) < 1e-12);
  // The sieve size of a near-sphere is its diameter (to the search's 1e-6 tolerance).
  CHECK(sieve_size(e) == Approx(2.0).epsilon(2e-6));
  // Against a sphere: the sphere-sphere closed form, to rounding.
  Pose pb;
  pb.position = Vec3(0.6, 0.8, 0.5).normalized() * 1.3;
  const Contact c = collide(e, Pose{}, Sphere(0.5), pb);
  REQUIRE(c.status == ContactStatus::overlap);
  CHECK(c.depth == Approx(0.2).margin(3e-12).epsilon(0));
  CHECK((c.normal - pb.position / 1.3).norm() < 1e-9);
}

TEST_CASE("Extremes: sieve size of ellipsoids with axis ratio 1e-6", "[extremes][analysis]") {
  // Analytic optimum sqrt(2 (b^2 + c^2)) (see test_sieve_size.cpp); the search's tolerance is
  // 1e-6 relative.
  const Ellipsoid needle(1.0, 1e-6, 1e-6);
  CHECK(sieve_size(needle) == Approx(std::sqrt(2.0 * 2e-12)).epsilon(1e-5));
  const Ellipsoid disc(1.0, 1.0, 1e-6);
  CHECK(sieve_size(disc) == Approx(std::sqrt(2.0 * (1.0 + 1e-12))).epsilon(1e-5));
}

// ---------------------------------------------------------------------------------------------
// Polyhedra: nearly coplanar faces, faces at the validation tolerance, slivers, size limits.

TEST_CASE("Extremes: a face bent just inside and just outside the planarity tolerance",
          "[extremes][shapes]") {
  // Tolerance 1e-9 x size, size = largest vertex distance from the vertex mean (sqrt 3 / 2 for
  // the unit cube). Moving one corner of the top face up by t moves it off the plane of the
  // other three by t (the top face's plane fit is their mean; the corner is then ~3t/4 off).
  const double size = std::sqrt(3.0) / 2.0;
  const auto bent = [&](double t) {
    std::vector<Vec3> corners = box_corners(1, 1, 1);
    corners[7].z() += t * size;  // (+, +, +) corner
    return corners;
  };
  const ConvexPolyhedron inside(bent(1e-10), box_faces());
  CHECK(inside.volume() == Approx(1.0).epsilon(1e-9));
  CHECK(plane_inconsistency(inside) < 2e-9);
  CHECK_THROWS_WITH(ConvexPolyhedron(bent(1e-8), box_faces()),
                    Catch::Contains("not planar") && Catch::Contains("tolerance"));
}

TEST_CASE("Extremes: a box under a nearly flat roof keeps both roof faces", "[extremes][shapes]") {
  // Ridge height h over a unit square box of height 1: volume 1 + h / 2 exactly (roof prism).
  for (const double h : {1e-3, 1e-6, 1e-8}) {
    std::vector<Vec3> points = box_corners(1, 1, 1);
    points.emplace_back(-0.5, 0.0, 0.5 + h);
    points.emplace_back(0.5, 0.0, 0.5 + h);
    const ConvexPolyhedron p = ConvexPolyhedron::from_points(points);
    CAPTURE(h);
    CHECK(p.volume() == Approx(1.0 + 0.5 * h).epsilon(1e-12));
    CHECK(p.faces().size() == 7);  // top face split into two roof faces (and end pentagons)
    CHECK(plane_inconsistency(p) < 1e-12);
    // A cube resting on the ridge, sunk by 1e-4: the separating-axis depth equals the hull
    // reference, and moving the cube by it along the normal separates the pair.
    const ConvexPolyhedron cube = make_polyhedron(PolyhedronKind::hexahedron_1, 0.5);
    Pose pa, pb;
    pa.position = p.centroid_offset();
    pb.position = Vec3(0.0, 0.1, 0.5 + h + 0.25 - 1e-4);
    const Contact c = collide(p, pa, cube, pb);
    const auto reference = hull_reference(p, pa, cube, pb);
    REQUIRE(c.status == ContactStatus::overlap);
    CHECK(c.depth == Approx(reference.depth).epsilon(1e-9));
    pb.position += c.depth * c.normal;
    const Contact again = collide(p, pa, cube, pb);
    CHECK((again.status == ContactStatus::separated || again.depth < 1e-12));
  }
  // Below qhull's roundoff the ridge merges into one top face: volume and containment hold.
  std::vector<Vec3> points = box_corners(1, 1, 1);
  points.emplace_back(-0.5, 0.0, 0.5 + 1e-15);
  points.emplace_back(0.5, 0.0, 0.5 + 1e-15);
  const ConvexPolyhedron merged = ConvexPolyhedron::from_points(points);
  CHECK(merged.volume() == Approx(1.0).epsilon(1e-12));
  CHECK(plane_inconsistency(merged) < 1e-12);
}

TEST_CASE("Extremes: a sliver face (nearly collinear vertices) never leaves bad planes",
          "[extremes][shapes]") {
  // Found by fuzz_polyhedron (corpus regression_sliver_face_scaled): a lattice with points
  // nudged by 1e-11 gives a hull triangle of width 1e-12 whose normal is ill-conditioned
  // (1e-4 rad). Every polyhedron built, and every scaled copy, must hold its planes to the
  // tolerance; the construction may instead refuse the sliver clearly.
  std::vector<Vec3> points{{1, 1, 1}, {0, 1, 1}, {0, 0, 0}, {2, 2, 2.0000000000023941},
                           {1.3260090028227437e-11, 2, 2}, {0, 2, 0},
                           {2.6855878538182151e-13, 2, 2}};
  for (int copies = 0; copies < 40; ++copies) points.emplace_back(0, 0, 0);
  try {
    const ConvexPolyhedron p = ConvexPolyhedron::from_points(points);
    CHECK(plane_inconsistency(p) <= 1e-9);
    for (const double factor : {1.0, 1e-3, 7.0}) {
      CHECK(plane_inconsistency(p.scaled(factor)) <= 1e-9);
    }
  } catch (const std::invalid_argument& error) {
    CHECK_THAT(error.what(), Catch::Contains("no reliable plane"));
  }
}

TEST_CASE("Extremes: hill climbing over a dome of nearly coplanar faces", "[extremes][shapes]") {
  // 300 points on a spherical cap of height 1e-6 over a unit disc, plus the disc's centre
  // below: hundreds of faces within 2e-6 rad of each other, above the hill-climbing threshold.
  Rng rng(62);
  std::vector<Vec3> points{Vec3(0, 0, -0.5)};
  for (int i = 0; i < 300; ++i) {
    const double r = std::sqrt(uniform01(rng)), phi = uniform(rng, 0.0, 2 * std::numbers::pi);
    points.emplace_back(r * std::cos(phi), r * std::sin(phi), 1e-6 * (1.0 - r * r));
  }
  const ConvexPolyhedron p = ConvexPolyhedron::from_points(points);
  REQUIRE(p.vertices().size() > ConvexPolyhedron::hill_climbing_threshold);
  CHECK(plane_inconsistency(p) < 1e-9);
  for (int k = 0; k < 2000; ++k) {
    Vec3 d = random_unit_vector(rng);
    if (k % 2 == 0) d = Vec3(1e-7 * d.x(), 1e-7 * d.y(), 1.0);  // nearly along the dome's axis
    CHECK(p.support_by_hill_climbing(d).dot(d) >= p.support_by_scan(d).dot(d) - 1e-15);
  }
}

TEST_CASE("Extremes: polyhedra at the 1e-50 and 1e50 size limits", "[extremes][shapes]") {
  const ConvexPolyhedron unit = make_polyhedron(PolyhedronKind::octahedron_2);
  for (const double scale : {1e-45, 1e45}) {
    const ConvexPolyhedron p = make_polyhedron(PolyhedronKind::octahedron_2, scale);
    CHECK(p.volume() / (scale * scale * scale) == Approx(unit.volume()).epsilon(1e-13));
    CHECK(a_prime(p) == Approx(a_prime(unit)).epsilon(1e-13));
    CHECK(p.unit_density_inertia().allFinite());
  }
  // Random cement octahedra with variation near 1: axis ratios down to 1e-6, still valid.
  Rng rng(63);
  for (int i = 0; i < 50; ++i) {
    const ConvexPolyhedron p = random_octahedron(rng, 1.0, {.variation = 1.0 - 1e-6});
    CHECK(std::isfinite(a_prime(p)));
    CHECK(a_prime(p) >= sphere_a_prime);
  }
}

// ---------------------------------------------------------------------------------------------
// Contacts: touching within 1e-12, 50% penetration, 1000:1 sizes, for the paths the contact
// tests cover only at moderate sizes.

TEST_CASE("Extremes: touching within 1e-12 on every exact path", "[extremes][contact]") {
  Rng rng(64);
  const Ellipsoid ellipsoid(1.0, 0.5, 0.3);
  const Sphere sphere(0.4);
  const ConvexPolyhedron octahedron = octahedron_from_semi_axes(0.5, 0.8, 0.6);
  for (int i = 0; i < 20; ++i) {
    Pose pa, pb;
    pa.orientation = random_orientation(rng);
    pb.orientation = random_orientation(rng);
    const Vec3 u = random_unit_vector(rng);
    for (const double gap : {-1e-12, 1e-12}) {
      CAPTURE(i, gap);
      // Near touching the separation is -gap to second order (the support points share the
      // normal u), far below the 1e-12 probed.
      const auto expect = [&](const Contact& c) {
        REQUIRE(finite(c));
        if (gap > 0) {
          CHECK(c.status == ContactStatus::separated);
        } else {
          REQUIRE(c.status == ContactStatus::overlap);
          CHECK(c.depth == Approx(1e-12).margin(2e-14).epsilon(0));
        }
      };
      expect(collide(ellipsoid, pa, ellipsoid, touching_pose(ellipsoid, pa, ellipsoid, pb, u, gap)));
      expect(collide(sphere, pa, ellipsoid, touching_pose(sphere, pa, ellipsoid, pb, u, gap)));
      expect(collide(sphere, pa, octahedron, touching_pose(sphere, pa, octahedron, pb, u, gap)));
      expect(collide(octahedron, pa, sphere, touching_pose(octahedron, pa, sphere, pb, u, gap)));
    }
  }
  // The general (libccd) path at touching: finite, and never a deep or separated-yet-deep answer.
  for (int i = 0; i < 10; ++i) {
    Pose pa, pb;
    pa.orientation = random_orientation(rng);
    pb.orientation = random_orientation(rng);
    const Pose touching = touching_pose(ellipsoid, pa, octahedron, pb, random_unit_vector(rng), -1e-12);
    const Contact c = collide(ellipsoid, pa, octahedron, touching);
    REQUIRE(finite(c));
    CHECK(c.depth < 1e-6);
  }
  // A wall touched within 1e-12 by a rotated polyhedron.
  const Plane floor = Plane::through(Vec3::Zero(), Vec3::UnitZ());
  Pose p;
  p.orientation = random_orientation(rng);
  const double lowest = posed_support(octahedron, p, -Vec3::UnitZ()).z();
  p.position.z() = -lowest - 1e-12;
  const Contact wall = collide_plane(octahedron, p, floor);
  REQUIRE(wall.status == ContactStatus::overlap);
  CHECK(wall.depth == Approx(1e-12).margin(1e-15).epsilon(0));
  p.position.z() += 2e-12;
  CHECK(collide_plane(octahedron, p, floor).status == ContactStatus::separated);
}

TEST_CASE("Extremes: penetration of 50% of the size", "[extremes][contact]") {
  Rng rng(65);
  // Sphere centre inside a cube at depth s below a face: exact depth r + s (faces path).
  const ConvexPolyhedron cube = make_polyhedron(PolyhedronKind::hexahedron_1, 1.0);
  for (int i = 0; i < 20; ++i) {
    Pose pc;
    pc.orientation = random_orientation(rng);
    const Vec3 face = pc.orientation * Vec3::UnitX();
    const Vec3 along = pc.orientation * Vec3(0.0, uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2));
    Pose ps;
    ps.position = face * 0.3 + along;  // 0.2 inside the +x face, nearer it than any other face
    const Contact c = collide(Sphere(0.5), ps, cube, pc);
    REQUIRE(c.status == ContactStatus::overlap);
    CHECK(c.depth == Approx(0.5 + 0.2).epsilon(1e-12));
    CHECK((c.normal + face).norm() < 1e-12);  // B (the cube) moves against its face normal
  }
  // Ellipsoid pairs overlapping by about half their size: Newton vs the dense reference.
  for (int i = 0; i < 8; ++i) {
    const Ellipsoid a(uniform(rng, 0.3, 1.0), uniform(rng, 0.3, 1.0), uniform(rng, 0.1, 1.0));
    const Ellipsoid b(uniform(rng, 0.3, 1.0), uniform(rng, 0.3, 1.0), uniform(rng, 0.1, 1.0));
    Pose pa, pb;
    pa.orientation = random_orientation(rng);
    pb.orientation = random_orientation(rng);
    const Vec3 u = random_unit_vector(rng);
    const double half = 0.5 * (a.semi_axes().minCoeff() + b.semi_axes().minCoeff());
    pb = touching_pose(a, pa, b, pb, u, -half);
    const auto reference = support_reference(a, pa, b, pb, 20000);
    const Contact c = collide(a, pa, b, pb);
    REQUIRE(c.status == ContactStatus::overlap);
    CHECK(c.depth == Approx(reference.depth).epsilon(1e-6));
  }
  // An ellipsoid and a polytope (libccd EPA) with coincident centres, the deepest case: a unit
  // ball in a unit cube needs 0.5 + 1 along a face normal, at any orientation. (EPA stopped
  // early here, 6% too shallow, until the acceptance test in ccd.hpp was tightened.)
  const Ellipsoid ball(1.0, 1.0, 1.0);
  for (int i = 0; i < 10; ++i) {
    Pose pa, pb;
    pa.position = pb.position = Vec3(1, 1, 1);
    pa.orientation = random_orientation(rng);
    pb.orientation = random_orientation(rng);
    const Contact c = collide(cube, pa, ball, pb);
    REQUIRE(finite(c));
    REQUIRE(c.status != ContactStatus::separated);
    if (c.status == ContactStatus::overlap) CHECK(c.depth == Approx(1.5).epsilon(1e-3));
    if (c.status == ContactStatus::failed) CHECK(c.depth >= 1.5 * (1.0 - 1e-3));
  }
}

TEST_CASE("Extremes: size ratio 1000:1 on the sphere, ellipsoid and EPA paths",
          "[extremes][contact]") {
  Rng rng(66);
  // A sphere of radius 1e-3 against a unit ellipsoid and a 1000:1 needle: depth = r minus the
  // distance of its (exterior) centre from the ellipsoid, found independently in long double.
  for (const Vec3& axes : {Vec3(1.0, 0.6, 0.4), Vec3(1.0, 1e-3, 1e-3)}) {
    const Ellipsoid big(axes.x(), axes.y(), axes.z());
    const double r = 1e-3;
    for (int i = 0; i < 30; ++i) {
      const Vec3 u = random_unit_vector(rng);
      const Vec3 surface = big.support(u);
      Pose ps;
      ps.position = surface + u.normalized() * uniform(rng, 0.1, 0.9) * r;  // exterior, overlapping
      const Real distance = point_ellipsoid_distance(axes, ps.position);
      const Contact c = collide(Sphere(r), ps, big, Pose{});
      CAPTURE(axes.transpose(), i);
      REQUIRE(c.status == ContactStatus::overlap);
      CHECK(c.depth == Approx(static_cast<double>(r - distance)).epsilon(1e-6).margin(1e-12));
    }
  }
  // A small ellipsoid on a large one, 1000:1, sunk by half its size: Newton vs the reference.
  const Ellipsoid large(1000.0, 800.0, 600.0), small(1.0, 0.7, 0.5);
  for (int i = 0; i < 5; ++i) {
    Pose pl, ps;
    pl.orientation = random_orientation(rng);
    ps.orientation = random_orientation(rng);
    ps = touching_pose(large, pl, small, ps, random_unit_vector(rng), -0.25);
    const auto reference = support_reference(large, pl, small, ps, 20000);
    const Contact c = collide(large, pl, small, ps);
    REQUIRE(c.status == ContactStatus::overlap);
    CHECK(c.depth == Approx(reference.depth).epsilon(1e-6));
  }
  // A small polyhedron against a large ellipsoid, 1000:1 (libccd EPA): finite, detected, and
  // within EPA's accuracy on smooth shapes (1e-3 of the pair size is 1 here, so compare with
  // the small body's size instead: the depth must be right to a quarter of it).
  const ConvexPolyhedron pebble = make_polyhedron(PolyhedronKind::octahedron_1, 1.0);
  for (int i = 0; i < 5; ++i) {
    Pose pl, pp;
    pl.orientation = random_orientation(rng);
    pp.orientation = random_orientation(rng);
    pp = touching_pose(large, pl, pebble, pp, random_unit_vector(rng), -0.2);
    const Contact c = collide(large, pl, pebble, pp);
    REQUIRE(finite(c));
    REQUIRE(c.status != ContactStatus::separated);
    CHECK(c.depth == Approx(0.2).margin(0.05).epsilon(0));
  }
}

// ---------------------------------------------------------------------------------------------
// Fits over many orders of magnitude.

TEST_CASE("Extremes: S-V fits over 60 orders of magnitude of volume", "[extremes][analysis]") {
  // Similar cubes from 1e-10 to 1e10 in edge: S = 6 V^(2/3) exactly (a' = 6, b = 2/3).
  std::vector<double> areas, volumes;
  for (int k = -10; k <= 10; ++k) {
    const double edge = std::pow(10.0, k);
    volumes.push_back(edge * edge * edge);
    areas.push_back(6.0 * edge * edge);
  }
  const APrimeFit fit = fit_a_prime(areas, volumes);
  CHECK(fit.a_prime == Approx(6.0).epsilon(1e-12));
  CHECK(fit.cv < 1e-12);
  const PowerLawFit law = fit_power_law(areas, volumes);
  CHECK(law.b == Approx(2.0 / 3.0).epsilon(1e-12));
  CHECK(law.a == Approx(6.0).epsilon(1e-10));
  CHECK(law.r_squared == Approx(1.0).epsilon(1e-12));
}
