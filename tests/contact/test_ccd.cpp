// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

#include <catch2/catch.hpp>

#include <vector>

#include "contact/contact_shapes.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"

using namespace grainpack;
using namespace grainpack::testing;

namespace {
const NarrowphaseSettings epa{.method = NarrowphaseMethod::gjk_epa};
const NarrowphaseSettings mpr{.method = NarrowphaseMethod::mpr};
}  // namespace

TEST_CASE("ccd: one support thunk per shape type, every field set", "[contact]") {
  const ccd_t ab = detail::make_ccd<Sphere, TestPolytope>(NarrowphaseSettings{});
  const ccd_t ba = detail::make_ccd<TestPolytope, Sphere>(NarrowphaseSettings{});
  CHECK(ab.support1 == ba.support2);  // the same thunk serves either side of any pair
  CHECK(ab.support2 == ba.support1);
  CHECK(ab.center1 != nullptr);
  CHECK(ab.first_dir != nullptr);
  CHECK(ab.max_iterations == NarrowphaseSettings{}.gjk_max_iterations);
  CHECK(ab.epa_tolerance == NarrowphaseSettings{}.epa_tolerance);
}

TEST_CASE("ccd: EPA at the scaled tolerance is exact on polytopes", "[contact]") {
  // Findings: epa_tolerance 1e-12 d^2 gave 1e-13 depth error on polytopes.
  Rng rng(31);
  const TestPolytope cube = make_box(0.5, 0.5, 0.5);
  const TestPolytope octa = make_random_octahedron(rng).with_equivalent_diameter(1.0);
  for (const double size : {1e-3, 1.0, 1e3}) {  // tolerances must be relative to the size
    int overlaps = 0;
    for (int i = 0; i < 30; ++i) {
      Pose pa, pb;
      pa.orientation = random_orientation(rng);
      pb.orientation = random_orientation(rng);
      pb.position = random_unit_vector(rng) * uniform(rng, 0.3, 1.0) * size;
      pa.position *= size;
      const std::vector<Vec3> vc = cube.vertices(), vo = octa.vertices();
      std::vector<Vec3> sc, so;
      for (const Vec3& v : vc) sc.push_back(v * size);
      for (const Vec3& v : vo) so.push_back(v * size);
      const TestPolytope a(sc, cube.faces()), b(so, octa.faces());
      const ReferenceContact ref = hull_reference(a, pa, b, pb);
      const Contact c = collide(a, pa, b, pb, epa);
      REQUIRE(std::isfinite(c.depth));
      if (std::abs(ref.depth) < 1e-9 * size) continue;
      REQUIRE((c.status == ContactStatus::overlap) == ref.overlap);
      if (!ref.overlap) continue;
      ++overlaps;
      CHECK(c.depth == Approx(ref.depth).epsilon(1e-6));
      CHECK(angle_degrees(c.normal, ref.normal) < 0.01);
    }
    CHECK(overlaps > 10);
  }
}

TEST_CASE("ccd: MPR detects overlap correctly, also with coincident centres", "[contact]") {
  Rng rng(32);
  const TestPolytope tetra = make_tetrahedron();
  for (int i = 0; i < 60; ++i) {
    Pose pa, pb;
    pa.orientation = random_orientation(rng);
    pb.orientation = random_orientation(rng);
    pb.position = i % 10 == 0 ? Vec3::Zero() : Vec3(random_unit_vector(rng) * uniform(rng, 0.2, 2.0));
    const ReferenceContact ref = hull_reference(tetra, pa, tetra, pb);
    const Contact c = collide(tetra, pa, tetra, pb, mpr);
    REQUIRE(std::isfinite(c.depth));
    if (std::abs(ref.depth) < 1e-9) continue;
    CHECK((c.status == ContactStatus::overlap) == ref.overlap);
    // MPR's depth is along the centre line: never below the minimum translation distance.
    if (ref.overlap && c.status == ContactStatus::overlap) CHECK(c.depth >= ref.depth * (1 - 1e-6));
  }
}

TEST_CASE("ccd: the support budget ends EPA with status failed, never a hang", "[contact]") {
  // Coincident spheres through EPA took 1.2 ms in the findings; a budget of 50 calls stops it.
  const Sphere s(0.5);
  NarrowphaseSettings tight = epa;
  tight.max_support_calls = 50;
  const Contact c = collide(s, Pose{}, s, Pose{}, tight);
  CHECK(c.status == ContactStatus::failed);
  CHECK(std::isfinite(c.depth));
  CHECK(c.normal.allFinite());
  // A GJK iteration cap is no proof of separation: failed, not separated.
  NarrowphaseSettings short_gjk = epa;
  short_gjk.gjk_max_iterations = 1;
  Pose pb;
  pb.position = Vec3(0.999, 0.0, 0.0);
  const Capsule cap{0.3, 0.2};
  pb.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Vec3(1, 1, 0).normalized()));
  const Contact capped = collide(cap, Pose{}, cap, pb, short_gjk);
  CHECK(capped.status != ContactStatus::overlap);
  const Contact full = collide(cap, Pose{}, cap, pb, epa);
  CHECK(full.status != ContactStatus::failed);
}

TEST_CASE("ccd: a needle at a cube's centre overlaps, though GJK's simplex meets the origin", "[contact]") {
  // With both centres at the origin and aligned axes, libccd's first simplex passes through the
  // origin and it reports a touching pair (depth 0) for every needle thinner than 1e-10; the
  // wrapper retries other first directions. The minimum translation frees the needle through
  // the nearest face pair: between the half-width 0.5 and 0.5 plus the needle's half-length.
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const ConvexPolyhedron cube = ConvexPolyhedron::from_points(corners);  // recentred: the unit cube
  for (const double thinness : {1e-10, 1e-30, 1e-100}) {
    const Ellipsoid needle(0.25, thinness, thinness);
    for (const Contact& c : {collide(cube, Pose{}, needle, Pose{}), collide(needle, Pose{}, cube, Pose{})}) {
      CHECK(c.status == ContactStatus::overlap);
      CHECK(c.depth >= 0.5 * (1.0 - 1e-9));
      CHECK(c.depth <= 0.75);
    }
  }
}

TEST_CASE("ccd: sphere centre inside a host shape uses EPA of the point plus the radius", "[contact]") {
  const Capsule cap{0.5, 0.2};
  const Sphere s(0.1);
  Pose ps;
  ps.position = Vec3(0.05, 0.0, 0.2);  // inside, 0.15 from the cylinder wall
  const Contact c = collide(s, ps, cap, Pose{});
  REQUIRE(c.status == ContactStatus::overlap);
  CHECK(c.depth == Approx(0.25).epsilon(1e-4));  // EPA on a rounded shape: ~1e-4 accurate
  CHECK(angle_degrees(c.normal, Vec3(-1, 0, 0)) < 0.5);
}
