// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "contact/contact_shapes.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"

using namespace grainpack;
using namespace grainpack::testing;

namespace {

bool finite(const Contact& c) { return std::isfinite(c.depth) && c.normal.allFinite() && c.point.allFinite(); }

/// Moving B by depth * normal must leave at most a rounding-sized overlap.
template <class A, class B>
double requery_depth(const A& a, const Pose& pa, const B& b, Pose pb, const Contact& c) {
  pb.position += c.depth * c.normal;
  const Contact again = collide(a, pa, b, pb);
  return again.status == ContactStatus::overlap ? again.depth : 0.0;
}

/// Random pose at distance in [0.3, 1.1] x reach from the origin (many overlaps, some gaps).
Pose random_near_pose(Rng& rng, double reach) {
  Pose p;
  p.position = random_unit_vector(rng) * (reach * uniform(rng, 0.3, 1.1));
  p.orientation = random_orientation(rng);
  return p;
}

/// Polytope pair vs the convex-hull reference: status, depth (1e-9 relative), normal (0.01 deg).
template <class A, class B>
void check_polytopes(const A& a, const B& b, Rng& rng, int pairs) {
  const double reach = a.bounding_radius() + b.bounding_radius();
  int overlaps = 0;
  for (int i = 0; i < pairs; ++i) {
    Pose pa;
    pa.orientation = random_orientation(rng);
    const Pose pb = random_near_pose(rng, 0.6 * reach);
    const ReferenceContact ref = hull_reference(a, pa, b, pb);
    const Contact c = collide(a, pa, b, pb);
    REQUIRE(finite(c));
    if (std::abs(ref.depth) < 1e-12) continue;  // touching to rounding: either answer is right
    REQUIRE((c.status == ContactStatus::overlap) == ref.overlap);
    if (!ref.overlap) continue;
    ++overlaps;
    CHECK(c.depth == Approx(ref.depth).epsilon(1e-9));
    CHECK(angle_degrees(c.normal, ref.normal) < 0.01);
    CHECK(requery_depth(a, pa, b, pb, c) < 1e-9 * reach);
  }
  CHECK(overlaps > pairs / 4);
}

}  // namespace

TEST_CASE("collide: sphere pairs match the closed form", "[contact]") {
  Rng rng(1);
  for (int i = 0; i < 200; ++i) {
    const Sphere a(uniform(rng, 0.1, 2.0)), b(uniform(rng, 0.1, 2.0));
    Pose pa, pb;
    pa.position = random_unit_vector(rng) * uniform(rng, 0.0, 3.0);
    pb.position = pa.position + random_unit_vector(rng) * uniform(rng, 0.0, 1.2) * (a.radius() + b.radius());
    const double distance = (pb.position - pa.position).norm();
    const Contact c = collide(a, pa, b, pb);
    if (distance >= a.radius() + b.radius()) {
      CHECK(c.status == ContactStatus::separated);
      continue;
    }
    REQUIRE(c.status == ContactStatus::overlap);
    CHECK(c.depth == Approx(a.radius() + b.radius() - distance).epsilon(1e-14).margin(1e-15));
    CHECK((c.normal - (pb.position - pa.position) / distance).norm() < 1e-14);
  }
}

TEST_CASE("collide: coincident centres give a finite full-depth contact", "[contact]") {
  const Sphere s(0.5);
  const Contact spheres = collide(s, Pose{}, Sphere(0.25), Pose{});
  CHECK(spheres.status == ContactStatus::overlap);
  CHECK(spheres.depth == Approx(0.75));
  CHECK(spheres.normal.norm() == Approx(1.0));

  const TestPolytope cube = make_box(0.5, 0.5, 0.5);
  const Contact cubes = collide(cube, Pose{}, cube, Pose{});
  CHECK(cubes.status == ContactStatus::overlap);
  CHECK(cubes.depth == Approx(1.0).epsilon(1e-12));  // push one cube a full edge length out

  const Contact sphere_cube = collide(s, Pose{}, cube, Pose{});
  CHECK(sphere_cube.status == ContactStatus::overlap);
  CHECK(sphere_cube.depth == Approx(1.0).epsilon(1e-12));  // 0.5 to the face + radius 0.5

  const Ellipsoid e(1.0, 0.5, 0.25);
  Pose rotated;
  rotated.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  const Contact ellipsoids = collide(e, Pose{}, e, rotated);
  CHECK(ellipsoids.status == ContactStatus::overlap);
  CHECK(finite(ellipsoids));
  const ReferenceContact ref = support_reference(e, Pose{}, e, rotated);
  CHECK(ellipsoids.depth == Approx(ref.depth).epsilon(1e-6));

  const Capsule capsule{0.5, 0.25};
  const Contact capsules = collide(capsule, Pose{}, capsule, rotated);
  CHECK(capsules.status != ContactStatus::separated);
  CHECK(finite(capsules));
}

TEST_CASE("collide: test-local polytopes match the convex-hull reference", "[contact]") {
  Rng rng(2);
  const TestPolytope cube = make_box(0.5, 0.5, 0.5).with_equivalent_diameter(1.0);
  const TestPolytope tetra = make_tetrahedron().with_equivalent_diameter(1.0);
  const TestPolytope octa = make_random_octahedron(rng).with_equivalent_diameter(1.0);
  const TestPolytope brick = make_box(0.2, 0.5, 1.0);
  check_polytopes(cube, cube, rng, 40);
  check_polytopes(tetra, tetra, rng, 40);
  check_polytopes(octa, tetra, rng, 40);
  check_polytopes(brick, octa, rng, 40);
}

TEST_CASE("collide: the library's nine polyhedra match the convex-hull reference", "[contact]") {
  Rng rng(3);
  for (PolyhedronKind kind : all_polyhedron_kinds) {
    const ConvexPolyhedron p = make_polyhedron(kind, 1.0);
    check_polytopes(p, p, rng, 10);
    check_polytopes(p, make_random_octahedron(rng), rng, 6);
  }
}

TEST_CASE("collide: ellipsoid pairs match a dense global minimisation", "[contact]") {
  Rng rng(4);
  for (int i = 0; i < 12; ++i) {
    const Ellipsoid a(uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0));
    const Ellipsoid b(uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0));
    Pose pa;
    pa.orientation = random_orientation(rng);
    const Pose pb = random_near_pose(rng, 0.5 * (a.bounding_radius() + b.bounding_radius()));
    const ReferenceContact ref = support_reference(a, pa, b, pb);
    const Contact c = collide(a, pa, b, pb);
    REQUIRE(finite(c));
    if (std::abs(ref.depth) < 1e-9) continue;
    REQUIRE((c.status == ContactStatus::overlap) == ref.overlap);
    if (!ref.overlap) continue;
    // The reference is a derivative-free search: exact to about 1e-12 in the value.
    CHECK(c.depth == Approx(ref.depth).epsilon(1e-6));
    CHECK(angle_degrees(c.normal, ref.normal) < 0.01);
    CHECK(requery_depth(a, pa, b, pb, c) < 1e-9);
  }
}

TEST_CASE("collide: sphere against a box matches the clamped closest point", "[contact]") {
  Rng rng(5);
  const TestPolytope box = make_box(0.3, 0.5, 0.8);
  for (int i = 0; i < 200; ++i) {
    const Sphere s(uniform(rng, 0.05, 0.6));
    Pose ps, pb;
    pb.orientation = random_orientation(rng);
    ps.position = random_unit_vector(rng) * uniform(rng, 0.0, 1.4);
    const Vec3 local = pb.orientation.conjugate() * (ps.position - pb.position);
    const Vec3 half(0.3, 0.5, 0.8);
    const Vec3 clamped = local.cwiseMax(-half).cwiseMin(half);
    double expected;
    if ((clamped - local).norm() > 0.0) {
      expected = s.radius() - (clamped - local).norm();
    } else {
      expected = s.radius() + (half - local.cwiseAbs()).minCoeff();
    }
    const Contact c = collide(s, ps, box, pb);
    const Contact flipped = collide(box, pb, s, ps);
    REQUIRE(finite(c));
    if (std::abs(expected) < 1e-12) continue;
    REQUIRE((c.status == ContactStatus::overlap) == (expected > 0.0));
    REQUIRE(flipped.status == c.status);
    if (expected <= 0.0) continue;
    CHECK(c.depth == Approx(expected).epsilon(1e-9));
    CHECK((flipped.normal + c.normal).norm() < 1e-12);
    CHECK(requery_depth(s, ps, box, pb, c) < 1e-9);
  }
}

TEST_CASE("collide: sphere against a needle's sliver sides gets the face normal", "[contact]") {
  // A tetrahedron 1 wide and 1e4 long: its three sides are slivers of aspect 1e4. A sphere
  // pressed onto a side at a point inside it touches that face only, so the exact normal is the
  // face normal and the depth the radius minus the centre's height. The normal must be exact to
  // rounding (1e-12 rad): moving B by the depth along a normal off by t rad leaves t L of
  // overlap at the needle's far end. Barycentric weights of the sides were off by up to
  // 5.5e-4 rad and 1e-8 in depth here; projecting onto the face plane, 4e-16 rad and 9e-13.
  const double length = 1e4;
  const std::vector<Vec3> points{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.4, 0.9, 0), Vec3(0.5, 0.3, length)};
  const ConvexPolyhedron needle = ConvexPolyhedron::from_points(points);
  Rng rng(17);
  int sides = 0;
  for (std::size_t f = 0; f < needle.faces().size(); ++f) {
    const auto& face = needle.faces()[f];
    const Vec3& n_body = needle.face_normals()[f];
    if (std::abs(n_body.z()) > 0.5) continue;  // the base
    ++sides;
    for (int i = 0; i < 50; ++i) {
      double w0 = uniform(rng, 0.05, 1.0), w1 = uniform(rng, 0.05, 1.0), w2 = uniform(rng, 0.05, 1.0);
      const double sum = w0 + w1 + w2;
      const Vec3 on_face = (w0 * needle.vertices()[static_cast<std::size_t>(face[0])] +
                            w1 * needle.vertices()[static_cast<std::size_t>(face[1])] +
                            w2 * needle.vertices()[static_cast<std::size_t>(face[2])]) / sum;
      const Sphere s(uniform(rng, 0.1, 0.5));
      const double height = uniform(rng, 0.05, 0.95) * s.radius();
      Pose pn, ps;
      pn.orientation = random_orientation(rng);
      pn.position = random_unit_vector(rng);
      ps.position = pn.position + pn.orientation * Vec3(on_face + height * n_body);
      const Contact c = collide(s, ps, needle, pn);
      REQUIRE(c.status == ContactStatus::overlap);
      // World coordinates of order L round to 1e-16 L, hence the depth's margin.
      CHECK(c.depth == Approx(s.radius() - height).margin(1e-15 * length).epsilon(0));
      const Vec3 expected = -(pn.orientation * n_body);  // from the sphere into the needle
      CHECK(angle_degrees(c.normal, expected) * std::numbers::pi / 180.0 < 1e-12);
    }
  }
  CHECK(sides == 3);
}

TEST_CASE("collide: sphere against ellipsoid uses the exact pair path", "[contact]") {
  Rng rng(6);
  for (int i = 0; i < 8; ++i) {
    const Sphere s(uniform(rng, 0.1, 0.8));
    const Ellipsoid e(uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0), uniform(rng, 0.05, 1.0));
    Pose pe, ps = random_near_pose(rng, 0.5 * (s.radius() + e.bounding_radius()));
    pe.orientation = random_orientation(rng);
    const ReferenceContact ref = support_reference(s, ps, e, pe);
    const Contact c = collide(s, ps, e, pe);
    if (std::abs(ref.depth) < 1e-9) continue;
    REQUIRE((c.status == ContactStatus::overlap) == ref.overlap);
    if (ref.overlap) CHECK(c.depth == Approx(ref.depth).epsilon(1e-6));
  }
}

TEST_CASE("collide: a host capsule works through the general path", "[contact]") {
  // Capsule-capsule reference: segment-segment distance minus both radii.
  Rng rng(7);
  const Capsule cap{0.4, 0.2};
  const auto segment_distance = [](Vec3 p1, Vec3 q1, Vec3 p2, Vec3 q2) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 400; ++i) {  // dense enough with a golden-section refine
      const Vec3 x = p1 + (q1 - p1) * (i / 400.0);
      const Vec3 d2 = q2 - p2;
      const double t = std::clamp((x - p2).dot(d2) / d2.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (x - p2 - t * d2).norm());
    }
    return best;
  };
  int overlaps = 0;
  for (int i = 0; i < 40; ++i) {
    Pose pa, pb = random_near_pose(rng, 0.6);
    pa.orientation = random_orientation(rng);
    const Vec3 a0 = pa.to_world(Vec3(0, 0, -0.4)), a1 = pa.to_world(Vec3(0, 0, 0.4));
    const Vec3 b0 = pb.to_world(Vec3(0, 0, -0.4)), b1 = pb.to_world(Vec3(0, 0, 0.4));
    const double expected = 0.4 - segment_distance(a0, a1, b0, b1);
    const Contact c = collide(cap, pa, cap, pb);
    REQUIRE(finite(c));
    if (std::abs(expected) < 1e-3) continue;
    REQUIRE((c.status != ContactStatus::separated) == (expected > 0.0));
    if (expected <= 0.0 || expected > 0.35) continue;  // deep: the segments may cross
    ++overlaps;
    // EPA on smooth shapes is approximate (findings: ~1e-4 relative on ellipsoids).
    CHECK(c.depth == Approx(expected).epsilon(2e-3).margin(1e-4));
  }
  CHECK(overlaps > 5);
  // Capsule against a sphere: GJK distance to the segment, exact.
  const Sphere s(0.3);
  Pose ps;
  ps.position = Vec3(0.45, 0.0, 0.1);
  const Contact c = collide(s, ps, cap, Pose{});
  REQUIRE(c.status == ContactStatus::overlap);
  CHECK(c.depth == Approx(0.5 - 0.45).epsilon(1e-9));
  CHECK((c.normal - Vec3(-1, 0, 0)).norm() < 1e-9);
}

TEST_CASE("collide: two cubes touching within 1e-12 and with parallel faces", "[contact]") {
  const TestPolytope cube = make_box(0.5, 0.5, 0.5);
  Pose pb;
  pb.position = Vec3(1.0 - 1e-12, 0.3, -0.2);
  const Contact touching = collide(cube, Pose{}, cube, pb);
  REQUIRE(finite(touching));
  CHECK(touching.status == ContactStatus::overlap);
  CHECK(touching.depth == Approx(1e-12).epsilon(1e-3));
  CHECK((touching.normal - Vec3::UnitX()).norm() < 1e-12);
  pb.position.x() = 1.0 + 1e-12;
  CHECK(collide(cube, Pose{}, cube, pb).status == ContactStatus::separated);
  pb.position.x() = 0.9;
  const Contact parallel = collide(cube, Pose{}, cube, pb);
  CHECK(parallel.depth == Approx(0.1).epsilon(1e-12));
  CHECK((parallel.normal - Vec3::UnitX()).norm() < 1e-12);
  // The re-query along the normal lands at touching.
  pb.position += parallel.depth * parallel.normal;
  CHECK(collide(cube, Pose{}, cube, pb).status == ContactStatus::separated);
}

TEST_CASE("collide: size ratio 1000:1 stays exact and finite", "[contact]") {
  Rng rng(8);
  const TestPolytope big = make_box(500, 500, 500);
  const TestPolytope small = make_box(0.5, 0.5, 0.5);
  for (int i = 0; i < 20; ++i) {
    Pose pb, ps;
    pb.orientation = random_orientation(rng);
    ps.orientation = random_orientation(rng);
    const Vec3 face = pb.orientation * Vec3::UnitZ();
    ps.position = face * (500.0 + uniform(rng, 0.0, 0.5));
    const ReferenceContact ref = hull_reference(big, pb, small, ps);
    const Contact c = collide(big, pb, small, ps);
    REQUIRE(finite(c));
    if (!ref.overlap) {
      CHECK(c.status == ContactStatus::separated);
      continue;
    }
    CHECK(c.depth == Approx(ref.depth).epsilon(1e-9).margin(1e-10));
    // Forced libccd must come back (capped), finite, never separated for an overlap.
    const Contact forced = collide(big, pb, small, ps, {.method = NarrowphaseMethod::gjk_epa});
    CHECK(finite(forced));
    CHECK(forced.status != ContactStatus::separated);
  }
}

TEST_CASE("collide: very flat ellipsoids (c/a = 1e-4)", "[contact]") {
  const Ellipsoid flat(1.0, 1.0, 1e-4);
  Pose below, above;
  above.position = Vec3(0.0, 0.0, 1.5e-4);
  const Contact stacked = collide(flat, below, flat, above);
  REQUIRE(stacked.status == ContactStatus::overlap);
  // Coaxial and stacked, the minimum translation is vertical: h_D(z) = 2e-4 - 1.5e-4. (With a
  // sideways offset a slightly tilted push is shorter, so that case goes to the reference.)
  CHECK(stacked.depth == Approx(0.5e-4).epsilon(1e-9));
  CHECK(angle_degrees(stacked.normal, Vec3::UnitZ()) < 1e-6);
  Rng rng(9);
  for (int i = 0; i < 6; ++i) {
    Pose pa, pb;
    pa.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(uniform(rng, -0.01, 0.01), random_unit_vector(rng)));
    pb.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(uniform(rng, -0.01, 0.01), random_unit_vector(rng)));
    pb.position = Vec3(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -1e-4, 3e-4));
    const ReferenceContact ref = support_reference(flat, pa, flat, pb, 40000);
    const Contact c = collide(flat, pa, flat, pb);
    REQUIRE(finite(c));
    if (std::abs(ref.depth) < 1e-10) continue;
    REQUIRE((c.status == ContactStatus::overlap) == ref.overlap);
    if (ref.overlap) CHECK(c.depth == Approx(ref.depth).epsilon(1e-6));
  }
}

TEST_CASE("collide_plane: exact by the support function", "[contact]") {
  const Plane floor = Plane::through(Vec3(0, 0, 0.1), Vec3(0, 0, 2));
  CHECK(floor.normal.norm() == Approx(1.0));
  CHECK(floor.offset == Approx(0.1));
  CHECK_THROWS_AS(Plane::through(Vec3::Zero(), Vec3::Zero()), std::invalid_argument);

  Pose p;
  p.position = Vec3(1, 2, 0.5);
  const Contact sphere = collide_plane(Sphere(0.5), p, floor);
  REQUIRE(sphere.status == ContactStatus::overlap);
  CHECK(sphere.depth == Approx(0.1));
  CHECK((sphere.normal - Vec3(0, 0, -1)).norm() < 1e-15);
  CHECK((sphere.point - Vec3(1, 2, 0.05)).norm() < 1e-12);

  // A resting cube's contact point is the centre of its bottom face, not a corner.
  const TestPolytope cube = make_box(0.5, 0.5, 0.5);
  p.position = Vec3(1, 2, 0.55);
  const Contact resting = collide_plane(cube, p, floor);
  REQUIRE(resting.status == ContactStatus::overlap);
  CHECK(resting.depth == Approx(0.05));
  CHECK((resting.point - Vec3(1, 2, 0.075)).norm() < 1e-12);

  // Rotated ellipsoid: lowest point at n . p - sqrt(n' Q n).
  const Ellipsoid e(0.3, 0.2, 0.1);
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Vec3(1, 1, 0).normalized()));
  p.position = Vec3(0, 0, 0.2);
  const Mat3 r = p.orientation.toRotationMatrix();
  const Mat3 q = r * Vec3(0.09, 0.04, 0.01).asDiagonal() * r.transpose();
  const double expected = 0.1 - (0.2 - std::sqrt(floor.normal.dot(q * floor.normal)));
  const Contact ell = collide_plane(e, p, floor);
  REQUIRE(ell.status == ContactStatus::overlap);
  CHECK(ell.depth == Approx(expected).epsilon(1e-13));
  p.position.z() = 0.5;
  CHECK(collide_plane(e, p, floor).status == ContactStatus::separated);
}

TEST_CASE("collide: path selection follows the shape types", "[contact]") {
  static_assert(detail::EllipsoidLike<Ellipsoid>);
  static_assert(!detail::EllipsoidLike<OpaqueEllipsoid>);
  static_assert(!detail::EllipsoidLike<Sphere>);
  static_assert(Polytope<TestPolytope> && Polytope<ConvexPolyhedron>);
  static_assert(!Polytope<Capsule> && Shape<Capsule>);
  // The ellipsoid path is exact where EPA is not: the same ellipsoid pair without semi_axes()
  // goes through libccd, and both agree to EPA's accuracy.
  const Ellipsoid e(0.5, 0.3, 0.2);
  const OpaqueEllipsoid o(0.5, 0.3, 0.2);
  Pose pa, pb;
  pb.position = Vec3(0.4, 0.5, 0.1);
  pb.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Vec3::UnitZ()));
  const Contact exact = collide(e, pa, e, pb);
  const Contact general = collide(o, pa, o, pb);
  REQUIRE(exact.status == ContactStatus::overlap);
  REQUIRE(general.status == ContactStatus::overlap);
  CHECK(general.depth == Approx(exact.depth).epsilon(1e-2));
}

TEST_CASE("collide: a pair hint, stale or random, changes no result for any pair type", "[contact]") {
  // The World keeps one hint per candidate pair and does not checkpoint it, so a restarted run
  // is bit for bit the same only if no hint changes an answer.
  Rng rng(1313);
  const Sphere sphere(0.4);
  const Ellipsoid ellipsoid(0.5, 0.375, 0.25), needle(0.5, 5e-4, 5e-4);
  const ConvexPolyhedron cube = make_polyhedron(PolyhedronKind::hexahedron_1);
  const ConvexPolyhedron heptahedron = make_polyhedron(PolyhedronKind::heptahedron_2);
  const auto check = [&](const auto& a, const auto& b) {
    const double reach = a.bounding_radius() + b.bounding_radius();
    for (int trial = 0; trial < 200; ++trial) {
      Pose pa, pb;
      pa.orientation = random_orientation(rng);
      pb.orientation = random_orientation(rng);
      pb.position = random_unit_vector(rng) * (uniform(rng, 0.2, 1.0) * reach);
      const Contact plain = collide(a, pa, b, pb);
      for (const int memo : {-1, 0, 5, 41, static_cast<int>(rng() % 1000), 1 << 30}) {
        PairHint hint{memo};
        const Contact hinted = collide(a, pa, b, pb, {}, &hint);
        REQUIRE(hinted.status == plain.status);
        CHECK(hinted.depth == plain.depth);
        CHECK(hinted.normal == plain.normal);
        CHECK(hinted.point == plain.point);
      }
    }
  };
  check(sphere, sphere);
  check(sphere, cube);
  check(sphere, ellipsoid);
  check(ellipsoid, needle);
  check(ellipsoid, cube);
  check(cube, needle);
  check(cube, heptahedron);
  check(heptahedron, heptahedron);
}
