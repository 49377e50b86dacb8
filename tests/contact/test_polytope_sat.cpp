// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

#include <catch2/catch.hpp>

#include "contact/contact_shapes.hpp"
#include "grainpack/contact/polytope_sat.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"

using namespace grainpack;
using namespace grainpack::testing;

namespace {

/// Runs the SAT on world poses (A's frame, as the dispatcher does).
template <class A, class B>
detail::SatResult sat_world(const A& a, const Pose& pa, const B& b, const Pose& pb, Vec3& normal) {
  const Mat3 ra = pa.orientation.toRotationMatrix();
  const Mat3 rb = pb.orientation.toRotationMatrix();
  const detail::SatResult result =
      detail::polytope_sat_local(a, b, ra.transpose() * rb, ra.transpose() * (pb.position - pa.position));
  normal = ra * result.axis;
  return result;
}

}  // namespace

TEST_CASE("polytope SAT: edge table has V + F - 2 edges, each between two faces", "[contact]") {
  Rng rng(11);
  const TestPolytope shapes[] = {make_box(1, 2, 3), make_tetrahedron(), make_random_octahedron(rng)};
  for (const TestPolytope& p : shapes) {
    std::array<detail::SatEdge, detail::sat_max_edges> edges;
    const int count = detail::sat_edges(p, edges);
    // Euler's formula for a convex polyhedron: V - E + F = 2.
    CHECK(count == static_cast<int>(p.vertices().size() + p.faces().size()) - 2);
    for (int e = 0; e < count; ++e) {
      CHECK(edges[e].face0 != edges[e].face1);
      CHECK(edges[e].face1 >= 0);
    }
  }
  // An open surface (a face removed) is rejected, not silently accepted.
  const TestPolytope box = make_box(1, 1, 1);
  std::vector<std::vector<int>> open_faces(box.faces().begin(), box.faces().end() - 1);
  TestPolytope open_box(box.vertices(), open_faces);  // volume is wrong but faces are what matter
  std::array<detail::SatEdge, detail::sat_max_edges> edges;
  CHECK(detail::sat_edges(open_box, edges) == -1);
}

TEST_CASE("polytope SAT: Gauss-map arcs cross only when they do", "[contact]") {
  // Arc x-y (quarter circle in the xy plane) and arc from +z to a point below the plane
  // inside the quadrant cross; an arc in the opposite quadrant does not.
  const Vec3 a = Vec3::UnitX(), b = Vec3::UnitY();
  const Vec3 c = Vec3(1, 1, 1).normalized(), d = Vec3(1, 1, -1).normalized();
  CHECK(detail::is_minkowski_face(a, b, b.cross(a), c, d, d.cross(c)));
  const Vec3 c2 = Vec3(-1, -1, 1).normalized(), d2 = Vec3(-1, -1, -1).normalized();
  CHECK_FALSE(detail::is_minkowski_face(a, b, b.cross(a), c2, d2, d2.cross(c2)));
}

TEST_CASE("polytope SAT: exact against the convex hull of vertex differences", "[contact]") {
  Rng rng(12);
  const TestPolytope tetra = make_tetrahedron().with_equivalent_diameter(1.0);
  const TestPolytope octa = make_random_octahedron(rng).with_equivalent_diameter(1.0);
  const ConvexPolyhedron prism = make_polyhedron(PolyhedronKind::pentahedron_1, 0.8);
  int edge_edge = 0, overlaps = 0;
  for (int i = 0; i < 120; ++i) {
    Pose pa, pb;
    pa.orientation = random_orientation(rng);
    pb.orientation = random_orientation(rng);
    pb.position = random_unit_vector(rng) * uniform(rng, 0.2, 1.2);
    const bool use_prism = i % 3 == 0;
    const ReferenceContact ref = use_prism ? hull_reference(prism, pa, octa, pb) : hull_reference(tetra, pa, octa, pb);
    Vec3 normal;
    const detail::SatResult sat = use_prism ? sat_world(prism, pa, octa, pb, normal) : sat_world(tetra, pa, octa, pb, normal);
    REQUIRE(sat.valid);
    if (std::abs(ref.depth) < 1e-12) continue;
    REQUIRE(sat.separated == !ref.overlap);
    if (!ref.overlap) continue;
    ++overlaps;
    // The hull facets are the exact Minkowski faces: depth to rounding, normal to rounding.
    CHECK(sat.depth == Approx(ref.depth).epsilon(1e-12));
    CHECK(angle_degrees(normal, ref.normal) < 1e-6);
    // Count edge-edge minima: the normal is none of A's or -B's face normals.
    bool face = false;
    const auto& na = use_prism ? prism.face_normals() : tetra.face_normals();
    for (const Vec3& n : na) face = face || angle_degrees(pa.orientation * n, normal) < 1e-6;
    for (const Vec3& n : octa.face_normals()) face = face || angle_degrees(-(pb.orientation * n), normal) < 1e-6;
    if (!face) ++edge_edge;
  }
  CHECK(overlaps > 40);
  CHECK(edge_edge > 3);  // the edge-edge axes are exercised, not only faces
}

TEST_CASE("collide: a pair hint changes no result and remembers separating and touching axes", "[contact]") {
  // Pairs drift in small steps through separation and contact, as candidate pairs do in a DEM;
  // every call with the hint must give the bits of the call without it.
  Rng rng(13);
  const ConvexPolyhedron shapes[] = {make_polyhedron(PolyhedronKind::tetrahedron), make_polyhedron(PolyhedronKind::hexahedron_1),
                                     make_polyhedron(PolyhedronKind::octahedron_1), random_octahedron(rng, 1.0)};
  int face_a = 0, face_b = 0, edge_pair = 0, overlaps = 0, touching_edge = 0;
  for (int sequence = 0; sequence < 240; ++sequence) {
    const ConvexPolyhedron& a = shapes[sequence % 4];
    const ConvexPolyhedron& b = shapes[(sequence / 4) % 4];
    const double reach = a.bounding_radius() + b.bounding_radius();
    Pose pa, pb;
    pa.orientation = random_orientation(rng);
    pb.orientation = random_orientation(rng);
    pb.position = random_unit_vector(rng) * uniform(rng, 0.4, 0.95) * reach;
    PairHint hint;
    for (int step = 0; step < 25; ++step) {
      pb.position += random_unit_vector(rng) * (0.01 * reach);
      pb.orientation = (Eigen::Quaterniond(Eigen::AngleAxisd(0.02, random_unit_vector(rng))) * pb.orientation).normalized();
      const Contact plain = collide(a, pa, b, pb);
      const Contact hinted = collide(a, pa, b, pb, {}, &hint);
      REQUIRE(hinted.status == plain.status);
      CHECK(hinted.depth == plain.depth);
      CHECK(hinted.normal == plain.normal);
      CHECK(hinted.point == plain.point);
      const int faces_a = static_cast<int>(a.faces().size()), faces_b = static_cast<int>(b.faces().size());
      if (plain.status == ContactStatus::overlap) {
        ++overlaps;
        // The remembered axis is the one of least overlap: its gap is the depth.
        REQUIRE(hint.memo >= 0);
        if (hint.memo >= faces_a + faces_b) ++touching_edge;
      } else if (hint.memo >= 0) {
        if (hint.memo < faces_a) ++face_a;
        else if (hint.memo < faces_a + faces_b) ++face_b;
        else ++edge_pair;
      }
    }
  }
  CHECK(overlaps > 100);
  // Every kind of remembered axis occurs, so each hint path above was compared.
  CHECK(face_a > 50);
  CHECK(face_b > 50);
  CHECK(edge_pair > 50);
  CHECK(touching_edge > 10);
}

TEST_CASE("collide: polytope hints from a settling bed and from other pairs give the same bits", "[contact]") {
  // A touching pair jiggles about a rest pose (a settled bed); its hint is carried from step to
  // step, and a stale hint from another pair, or any number at all, must not change the answer.
  Rng rng(29);
  const ConvexPolyhedron shapes[] = {make_polyhedron(PolyhedronKind::tetrahedron), make_polyhedron(PolyhedronKind::hexahedron_1),
                                     make_polyhedron(PolyhedronKind::octahedron_1), make_polyhedron(PolyhedronKind::heptahedron_2),
                                     random_octahedron(rng, 1.0)};
  int compared = 0, overlaps = 0;
  for (int sequence = 0; sequence < 400; ++sequence) {
    const ConvexPolyhedron& a = shapes[sequence % 5];
    const ConvexPolyhedron& b = shapes[(sequence / 5) % 5];
    Pose pa, pb;
    pa.orientation = random_orientation(rng);
    pb.orientation = random_orientation(rng);
    const Vec3 u = random_unit_vector(rng);
    // Bisect to the touching distance along u, then sit 1e-3 of the reach inside.
    double lo = 0.0, hi = a.bounding_radius() + b.bounding_radius();
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      pb.position = mid * u;
      (collide(a, pa, b, pb).status == ContactStatus::overlap ? lo : hi) = mid;
    }
    const Vec3 rest = (hi - 1e-3 * hi) * u;
    const Eigen::Quaterniond rest_orientation = pb.orientation;
    PairHint hint;
    for (int step = 0; step < 30; ++step) {
      pb.position = rest + random_unit_vector(rng) * (1e-4 * hi);
      pb.orientation = (Eigen::Quaterniond(Eigen::AngleAxisd(1e-3, random_unit_vector(rng))) * rest_orientation).normalized();
      const Contact plain = collide(a, pa, b, pb);
      PairHint stale{static_cast<int>(rng() % 400)};
      const Contact hinted = collide(a, pa, b, pb, {}, &hint);
      const Contact stale_hinted = collide(a, pa, b, pb, {}, &stale);
      for (const Contact* c : {&hinted, &stale_hinted}) {
        REQUIRE(c->status == plain.status);
        CHECK(c->depth == plain.depth);
        CHECK(c->normal == plain.normal);
        CHECK(c->point == plain.point);
      }
      ++compared;
      if (plain.status == ContactStatus::overlap) ++overlaps;
    }
  }
  CHECK(compared == 12000);
  CHECK(overlaps > 8000);
}

TEST_CASE("polytope SAT: size limits send large polytopes elsewhere", "[contact]") {
  Rng rng(13);
  std::vector<Vec3> points;
  for (int i = 0; i < 200; ++i) points.push_back(random_unit_vector(rng));
  const ConvexPolyhedron many = ConvexPolyhedron::from_points(points);
  CHECK_FALSE(detail::sat_fits(many));
  CHECK(detail::sat_fits(make_box(1, 1, 1)));
}

TEST_CASE("polytope SAT: the kept edge table equals the one rebuilt from the face loops", "[contact]") {
  Rng rng(17);
  for (int trial = 0; trial < 5; ++trial) {
    const ConvexPolyhedron p = random_octahedron(rng, 1.0);
    std::array<detail::SatEdge, detail::sat_max_edges> kept, rebuilt;
    const int count = detail::sat_edges(p, kept);
    REQUIRE(count == detail::sat_edges_from_loops(p, rebuilt));
    const auto key = [](const detail::SatEdge& e) { return std::array{e.vertex0, e.vertex1, e.face0, e.face1}; };
    std::vector<std::array<int, 4>> a, b;
    for (int e = 0; e < count; ++e) a.push_back(key(kept[e])), b.push_back(key(rebuilt[e]));
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    CHECK(a == b);
  }
}

namespace {

/// Pose with a rotation of `angle` about `axis`.
Pose posed(const Vec3& position, double angle = 0.0, const Vec3& axis = Vec3::UnitX()) {
  return Pose{position, Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()))};
}

}  // namespace

TEST_CASE("collide: a face resting on a face gets the centre of the contact patch", "[contact]") {
  // A unit cube (half side 0.5) pressed 0.01 into the top face (z = 2) of a cube of half side 2,
  // off centre: the patch is the small cube's whole bottom face, so the point is its centre at
  // mid-depth, whichever of the two solids is A.
  const ConvexPolyhedron big = ConvexPolyhedron::from_points(make_box(2, 2, 2).vertices());
  const TestPolytope small = make_box(0.5, 0.5, 0.5);
  const Vec3 expected(0.7, -0.4, 2.0 - 0.005);
  const Pose pa = posed(Vec3::Zero());
  const Pose pb = posed(Vec3(0.7, -0.4, 2.5 - 0.01));
  const Contact ab = collide(big, pa, small, pb);
  REQUIRE(ab.status == ContactStatus::overlap);
  CHECK(ab.depth == Approx(0.01).epsilon(1e-12));
  CHECK((ab.point - expected).norm() < 1e-12);
  const Contact ba = collide(small, pb, big, pa);
  REQUIRE(ba.status == ContactStatus::overlap);
  CHECK((ba.point - expected).norm() < 1e-12);

  // Two equal cubes, one turned 45 degrees about the common normal: the patch is a regular
  // octagon, centred on the axis.
  const TestPolytope cube = make_box(0.5, 0.5, 0.5);
  const Contact crossed = collide(cube, posed(Vec3::Zero()), cube, posed(Vec3(0, 0, 0.99), std::numbers::pi / 4, Vec3::UnitZ()));
  REQUIRE(crossed.status == ContactStatus::overlap);
  CHECK((crossed.point - Vec3(0, 0, 0.495)).norm() < 1e-12);
}

TEST_CASE("collide: the polytope contact point moves continuously as a face rocks", "[contact]") {
  // Deepest-vertex contact points jump from one corner to the opposite one when a resting face
  // tilts through level; the patch centre must move by O(tilt) instead. Tilts of +-1e-6 rad
  // about a diagonal of a unit cube resting on a large one, and on a wall.
  const TestPolytope big = make_box(3, 3, 1);
  const TestPolytope cube = make_box(0.5, 0.5, 0.5);
  const Vec3 axis = Vec3(1, 1, 0).normalized();
  const Plane floor = Plane::through(Vec3(0, 0, 1), Vec3::UnitZ());
  std::vector<Vec3> pair_points, wall_points;
  for (const double tilt : {-1e-6, 0.0, 1e-6}) {
    const Pose pb = posed(Vec3(0.2, 0.1, 1.49), tilt, axis);
    const Contact c = collide(big, posed(Vec3::Zero()), cube, pb);
    REQUIRE(c.status == ContactStatus::overlap);
    pair_points.push_back(c.point);
    const Contact w = collide_plane(cube, pb, floor);
    REQUIRE(w.status == ContactStatus::overlap);
    wall_points.push_back(w.point);
  }
  for (std::size_t k = 0; k + 1 < pair_points.size(); ++k) {
    CHECK((pair_points[k + 1] - pair_points[k]).norm() < 1e-3);
    CHECK((wall_points[k + 1] - wall_points[k]).norm() < 1e-3);
  }
  // And the level case is the face centre at mid-depth.
  CHECK((pair_points[1] - Vec3(0.2, 0.1, 0.995)).norm() < 1e-12);
  CHECK((wall_points[1] - Vec3(0.2, 0.1, 0.995)).norm() < 1e-12);
}

TEST_CASE("collide: crossed edges meet at the midpoint of their closest points", "[contact]") {
  // Cube A turned 45 degrees about x: its top is the edge (x, 0, h), h = sqrt(1/2). Cube B
  // turned 45 degrees about y: its bottom is an edge along y. Lowered 0.02 onto A, off centre,
  // the two edges cross and their axis (z) is the minimum one.
  const TestPolytope cube = make_box(0.5, 0.5, 0.5);
  const double h = std::sqrt(0.5);
  const Pose pa = posed(Vec3::Zero(), std::numbers::pi / 4, Vec3::UnitX());
  const Pose pb = posed(Vec3(0.1, -0.2, 2 * h - 0.02), std::numbers::pi / 4, Vec3::UnitY());
  const Contact c = collide(cube, pa, cube, pb);
  REQUIRE(c.status == ContactStatus::overlap);
  CHECK(c.depth == Approx(0.02).epsilon(1e-9));
  // B's bottom edge is the line (0.1, y, h - 0.02): the closest points are (0.1, 0, h) and
  // (0.1, 0, h - 0.02).
  CHECK((c.point - Vec3(0.1, 0.0, h - 0.01)).norm() < 1e-12);
}
