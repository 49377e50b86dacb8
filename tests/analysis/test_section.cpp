// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "grainpack/analysis/section.hpp"
#include "grainpack/contact/contact.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"
#include "support/test_shapes.hpp"

using grainpack::Mat3;
using grainpack::Pose;
using grainpack::SectionPlane;
using grainpack::SectionPolygon;
using grainpack::Vec2;
using grainpack::Vec3;

namespace {

using std::numbers::pi;

using grainpack_test::HostEllipsoid;  // a host code's own shape (tests/support/test_shapes.hpp)

Pose random_pose(grainpack::Rng& rng) {
  const Eigen::Vector4d q = grainpack::random_unit_quaternion_wxyz(rng);
  Pose pose;
  pose.position = Vec3(grainpack::uniform(rng, -5, 5), grainpack::uniform(rng, -5, 5),
                       grainpack::uniform(rng, -5, 5));
  pose.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  return pose;
}

// A world plane from a body-frame point and normal of a placed particle.
SectionPlane world_plane(const Pose& pose, const Vec3& body_point, const Vec3& body_normal) {
  return {pose.to_world(body_point), pose.orientation * body_normal};
}

double area_or_zero(const std::optional<SectionPolygon>& s) { return s ? s->area : 0.0; }

// Checks a polygon's invariants: finite, counter-clockwise strictly convex, no repeated points,
// area and centroid agreeing with an independent triangle fan about the vertex mean.
void check_polygon(const SectionPolygon& s, double size) {
  const std::size_t n = s.vertices.size();
  REQUIRE(n >= 3);
  Vec2 mean = Vec2::Zero();
  for (const Vec2& p : s.vertices) {
    REQUIRE(p.allFinite());
    mean += p / static_cast<double>(n);
  }
  double area = 0.0;
  Vec2 moment = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = s.vertices[i];
    const Vec2& b = s.vertices[(i + 1) % n];
    const Vec2& c = s.vertices[(i + 2) % n];
    CHECK((b - a).norm() > 1e-9 * size);
    const Vec2 e1 = b - a, e2 = c - b;
    CHECK(e1.x() * e2.y() - e1.y() * e2.x() > 0.0);  // left turn at every vertex
    const double w = 0.5 * ((a - mean).x() * (b - mean).y() - (a - mean).y() * (b - mean).x());
    area += w;
    moment += w * (mean + a + b) / 3.0;
  }
  CHECK(s.area == Approx(area).epsilon(1e-12));
  CHECK((s.centroid - moment / area).norm() < 1e-12 * size);
}

std::vector<double> sorted_side_lengths(const SectionPolygon& s) {
  std::vector<double> sides;
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    sides.push_back((s.vertices[(i + 1) % s.vertices.size()] - s.vertices[i]).norm());
  }
  std::sort(sides.begin(), sides.end());
  return sides;
}

// Cavalieri: the volume is the integral of the section area over the offset along n. Between
// consecutive vertex heights a polytope's section area is a quadratic in the offset, so
// Simpson's rule on each such interval is exact; the ends are planes through vertices.
double cavalieri_volume(const auto& shape, const Pose& pose, const Vec3& n,
                        const std::vector<Vec3>& body_vertices) {
  std::vector<double> heights;
  for (const Vec3& v : body_vertices) heights.push_back(n.dot(pose.to_world(v)));
  std::sort(heights.begin(), heights.end());
  double volume = 0.0;
  for (std::size_t i = 0; i + 1 < heights.size(); ++i) {
    const double lo = heights[i], hi = heights[i + 1];
    if (!(hi > lo)) continue;
    const auto area_at = [&](double h) { return area_or_zero(grainpack::section(shape, pose, {h * n, n})); };
    volume += (hi - lo) / 6.0 * (area_at(lo) + 4.0 * area_at(0.5 * (lo + hi)) + area_at(hi));
  }
  return volume;
}

}  // namespace

TEST_CASE("Section: plane frames are orthonormal, right-handed and validated", "[analysis]") {
  grainpack::Rng rng(1);
  std::vector<Vec3> normals{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ(),
                            Vec3(0, 0, -1e-300), Vec3(1e300, 1e300, -1e300), Vec3(1e-8, 0, -1)};
  for (int i = 0; i < 50; ++i) normals.push_back(grainpack::random_unit_vector(rng) * 3.0);
  for (const Vec3& n : normals) {
    const grainpack::PlaneFrame f = grainpack::plane_frame({Vec3(1, 2, 3), n});
    REQUIRE(f.u.allFinite());
    REQUIRE(f.v.allFinite());
    CHECK(f.normal.norm() == Approx(1.0).epsilon(1e-15));
    CHECK(f.u.norm() == Approx(1.0).epsilon(1e-14));
    CHECK(f.v.norm() == Approx(1.0).epsilon(1e-14));
    CHECK(std::abs(f.u.dot(f.v)) < 1e-14);
    CHECK(std::abs(f.u.dot(f.normal)) < 1e-14);
    CHECK((f.u.cross(f.v) - f.normal).norm() < 1e-14);
    const Vec3 unit = (n / n.cwiseAbs().maxCoeff()).normalized();
    CHECK((f.normal - unit).norm() < 1e-15);
    const Vec2 y(0.3, -1.7);
    CHECK((f.to_plane(f.to_world(y)) - y).norm() < 1e-14);
    CHECK(std::abs(f.signed_distance(f.to_world(y))) < 1e-14);
  }
  const double nan = std::nan("");
  CHECK_THROWS_WITH(grainpack::plane_frame({Vec3::Zero(), Vec3::Zero()}), Catch::Contains("|plane.normal| = 0"));
  CHECK_THROWS_WITH(grainpack::plane_frame({Vec3(nan, 0, 0), Vec3::UnitZ()}), Catch::Contains("plane.point[0] = nan"));
  CHECK_THROWS_WITH(grainpack::plane_frame({Vec3::Zero(), Vec3(0, std::numeric_limits<double>::infinity(), 1)}),
                    Catch::Contains("plane.normal[1] = inf"));
  const auto cube = grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_1, 1.0);
  Pose bad;
  bad.position = Vec3(nan, 0, 0);
  CHECK_THROWS_WITH(grainpack::section(cube, bad, SectionPlane{}), Catch::Contains("pose.position"));
  Pose zero;
  zero.orientation = Eigen::Quaterniond(0, 0, 0, 0);
  CHECK_THROWS_WITH(grainpack::section(cube, zero, SectionPlane{}), Catch::Contains("pose.orientation"));
  grainpack::SectionOptions options;
  options.outline_vertices = 2;
  CHECK_THROWS_WITH(grainpack::section(grainpack::Sphere(1.0), Pose{}, SectionPlane{}, options),
                    Catch::Contains("outline_vertices = 2"));
}

TEST_CASE("Section: cube sections through its centre are the square, rectangle and hexagon",
          "[analysis]") {
  const double L = 2.5;
  const auto cube = grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_1, L);
  grainpack::Rng rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose pose = trial == 0 ? Pose{} : random_pose(rng);
    INFO("trial " << trial);
    // Parallel to a face: the square of side L.
    const auto square = grainpack::section(cube, pose, world_plane(pose, Vec3::Zero(), Vec3::UnitZ()));
    REQUIRE(square);
    check_polygon(*square, L);
    CHECK(square->vertices.size() == 4);
    CHECK(square->area == Approx(L * L).epsilon(1e-13));
    for (const double side : sorted_side_lengths(*square)) CHECK(side == Approx(L).epsilon(1e-13));
    // The centroid is the particle centre's projection onto the plane.
    const grainpack::PlaneFrame frame = grainpack::plane_frame(world_plane(pose, Vec3::Zero(), Vec3::UnitZ()));
    CHECK((square->centroid - frame.to_plane(pose.position)).norm() < 1e-12 * L);
    // Diagonal plane x = y, containing two opposite edges: L x L sqrt2.
    const auto rectangle =
        grainpack::section(cube, pose, world_plane(pose, Vec3::Zero(), Vec3(1, -1, 0)));
    REQUIRE(rectangle);
    check_polygon(*rectangle, L);
    CHECK(rectangle->vertices.size() == 4);
    CHECK(rectangle->area == Approx(std::sqrt(2.0) * L * L).epsilon(1e-13));
    const std::vector<double> sides = sorted_side_lengths(*rectangle);
    CHECK(sides[0] == Approx(L).epsilon(1e-13));
    CHECK(sides[3] == Approx(std::sqrt(2.0) * L).epsilon(1e-13));
    // The (1,1,1) mid-plane cuts six edges at their midpoints: a regular hexagon of side
    // L / sqrt2 (midpoints (L/2, -L/2, 0) and (L/2, 0, -L/2) are L / sqrt2 apart), area
    // (3 sqrt3 / 2) (L / sqrt2)^2 = (3 sqrt3 / 4) L^2.
    const auto hexagon = grainpack::section(cube, pose, world_plane(pose, Vec3::Zero(), Vec3(1, 1, 1)));
    REQUIRE(hexagon);
    check_polygon(*hexagon, L);
    CHECK(hexagon->vertices.size() == 6);
    CHECK(hexagon->area == Approx(3.0 * std::sqrt(3.0) / 4.0 * L * L).epsilon(1e-13));
    for (const double side : sorted_side_lengths(*hexagon)) CHECK(side == Approx(L / std::sqrt(2.0)).epsilon(1e-13));
  }
}

TEST_CASE("Section: planes through vertices, along edges and containing faces", "[analysis]") {
  const double L = 1.0;
  const auto cube = grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_1, L);
  grainpack::Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose pose = trial == 0 ? Pose{} : random_pose(rng);
    INFO("trial " << trial);
    // Through three vertices (L/2)(1,1,1), (L/2)(1,-1,-1), (L/2)(-1,1,-1): the equilateral
    // triangle of side L sqrt2, area (sqrt3 / 4) 2 L^2.
    const auto triangle =
        grainpack::section(cube, pose, world_plane(pose, Vec3(0.5, 0.5, 0.5) * L, Vec3(1, 1, -1)));
    REQUIRE(triangle);
    check_polygon(*triangle, L);
    CHECK(triangle->vertices.size() == 3);
    CHECK(triangle->area == Approx(std::sqrt(3.0) / 2.0 * L * L).epsilon(1e-13));
    // Containing a face: the face itself.
    const auto face = grainpack::section(cube, pose, world_plane(pose, Vec3(0, 0, 0.5) * L, Vec3::UnitZ()));
    REQUIRE(face);
    check_polygon(*face, L);
    CHECK(face->vertices.size() == 4);
    CHECK(face->area == Approx(L * L).epsilon(1e-13));
    // Just outside the face: nothing. Touching an edge or a vertex only: no area, nullopt.
    CHECK_FALSE(grainpack::section(cube, pose, world_plane(pose, Vec3(0, 0, 0.5 + 1e-9) * L, Vec3::UnitZ())));
    CHECK_FALSE(grainpack::section(cube, pose, world_plane(pose, Vec3(0.5, 0.5, 0) * L, Vec3(1, 1, 0))));
    CHECK_FALSE(grainpack::section(cube, pose, world_plane(pose, Vec3(0.5, 0.5, 0.5) * L, Vec3(1, 1, 1))));
    // Far away: nothing.
    CHECK_FALSE(grainpack::section(cube, pose, world_plane(pose, Vec3(0, 0, 3) * L, Vec3(0.2, 0.1, 1))));
  }
}

TEST_CASE("Section: regular tetrahedron sections have their closed-form areas", "[analysis]") {
  const double a = 1.7;  // edge
  const auto tetrahedron = grainpack::make_polyhedron(grainpack::PolyhedronKind::tetrahedron, a);
  REQUIRE(tetrahedron.centroid_offset().norm() < 1e-15);  // body frame = the table's frame
  // Alternate corners of a cube of side a / sqrt2 (polyhedra.hpp).
  const double t = a / (2.0 * std::sqrt(2.0));
  const Vec3 A(t, t, t), B(t, -t, -t), C(-t, t, -t), D(-t, -t, t);
  const double face_area = std::sqrt(3.0) / 4.0 * a * a;
  struct Cut {
    const char* what;
    Vec3 point, normal;
    double area;
    std::size_t vertices;
  };
  const std::vector<Cut> cuts{
      // Through the centroid parallel to BCD: 3/4 of the way from A, so (3/4)^2 of the face.
      {"centroid, parallel to a face", Vec3::Zero(), A, 9.0 / 16.0 * face_area, 3},
      // Midway between the opposite edges AB and CD, parallel to both: a square of side a / 2.
      {"between opposite edges", Vec3::Zero(), Vec3::UnitX(), a * a / 4.0, 4},
      // Through edge AB and the midpoint M of CD: triangle ABM with height a / sqrt2 (the
      // distance between opposite edges), area a^2 / (2 sqrt2).
      {"through an edge", A, (B - A).cross(0.5 * (C + D) - A), a * a / (2.0 * std::sqrt(2.0)), 3},
      // Through vertex A and the midpoints of BC and BD: sides (sqrt3 / 2) a, (sqrt3 / 2) a and
      // a / 2, area (a / 4) sqrt(3 a^2 / 4 - a^2 / 16) = (sqrt11 / 16) a^2.
      {"through one vertex", A, (0.5 * (B + C) - A).cross(0.5 * (B + D) - A),
       std::sqrt(11.0) / 16.0 * a * a, 3},
      {"containing a face", B, (C - B).cross(D - B), face_area, 3},
  };
  grainpack::Rng rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose pose = trial == 0 ? Pose{} : random_pose(rng);
    for (const Cut& cut : cuts) {
      INFO(cut.what << ", trial " << trial);
      const auto s = grainpack::section(tetrahedron, pose, world_plane(pose, cut.point, cut.normal));
      REQUIRE(s);
      check_polygon(*s, a);
      CHECK(s->method == grainpack::SectionMethod::exact_polygon);
      CHECK(s->vertices.size() == cut.vertices);
      CHECK(s->area == Approx(cut.area).epsilon(1e-13));
    }
    // Tangent at a vertex: nothing.
    CHECK_FALSE(grainpack::section(tetrahedron, pose, world_plane(pose, A, A)));
  }
}

TEST_CASE("Section: section vertices lie on the plane and on the polytope's boundary",
          "[analysis]") {
  grainpack::Rng rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<Vec3> points;
    for (int i = 0; i < 12; ++i) points.push_back(grainpack::random_unit_vector(rng) * grainpack::uniform(rng, 0.5, 2.0));
    const auto body = grainpack::ConvexPolyhedron::from_points(points);
    const Pose pose = random_pose(rng);
    const Vec3 n = grainpack::random_unit_vector(rng);
    const double offset = grainpack::uniform(rng, -0.5, 0.5);
    const SectionPlane plane{pose.position + offset * n, n};
    const auto s = grainpack::section(body, pose, plane);
    REQUIRE(s);
    const double size = body.bounding_radius();
    check_polygon(*s, size);
    const grainpack::PlaneFrame frame = grainpack::plane_frame(plane);
    for (const Vec2& y : s->vertices) {
      const Vec3 x = pose.orientation.conjugate() * (frame.to_world(y) - pose.position);
      double outside = -std::numeric_limits<double>::infinity();
      for (std::size_t f = 0; f < body.faces().size(); ++f) {
        outside = std::max(outside, body.face_normals()[f].dot(x) - body.face_offsets()[f]);
      }
      CHECK(std::abs(outside) < 1e-12 * size);  // on a face, inside all others
    }
  }
}

TEST_CASE("Section: Cavalieri, the integral of the section area is the volume", "[analysis]") {
  // Exact piecewise integration (see cavalieri_volume): only rounding remains, so 1e-11.
  grainpack::Rng rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vec3> points;
    const int count = 5 + trial;
    for (int i = 0; i < count; ++i) {
      points.emplace_back(grainpack::uniform(rng, -1, 1), grainpack::uniform(rng, -0.6, 0.6),
                          grainpack::uniform(rng, -0.3, 0.3));
    }
    const auto body = grainpack::ConvexPolyhedron::from_points(points);
    const Pose pose = random_pose(rng);
    const Vec3 n = grainpack::random_unit_vector(rng);
    INFO("trial " << trial);
    CHECK(cavalieri_volume(body, pose, n, body.vertices()) == Approx(body.volume()).epsilon(1e-11));
  }
  // The nine solids of Table 2, with planes parallel to a face as well: then a face is in the
  // first and the last plane, and many vertices share a height.
  for (const auto kind : grainpack::all_polyhedron_kinds) {
    INFO(grainpack::name(kind));
    const auto body = grainpack::make_polyhedron(kind, 1.3);
    for (int trial = 0; trial < 3; ++trial) {
      const Pose pose = random_pose(rng);
      const Vec3 n = trial == 0 ? Vec3(pose.orientation * body.face_normals()[0])
                                : grainpack::random_unit_vector(rng);
      CHECK(cavalieri_volume(body, pose, n, body.vertices()) == Approx(body.volume()).epsilon(1e-11));
    }
  }
}

TEST_CASE("Section: ellipsoid sections are the exact ellipses", "[analysis]") {
  const grainpack::Ellipsoid ellipsoid(3.0, 2.0, 1.2);
  const Vec3 axes = ellipsoid.semi_axes();
  grainpack::Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose pose = random_pose(rng);
    const Vec3 n = grainpack::random_unit_vector(rng);
    const Vec3 nb = pose.orientation.conjugate() * n;
    // Through the centre: pi a b c / sqrt(a^2 n_x^2 + b^2 n_y^2 + c^2 n_z^2) (body-frame unit
    // normal); at distance d along n: times 1 - (d / h)^2, h = that square root (the support
    // of the ellipsoid in direction n). E.g. Kendall and Moran, Geometrical Probability (1963).
    const double h = axes.cwiseProduct(nb).norm();
    const double central = pi * axes.prod() / h;
    const double d = grainpack::uniform(rng, -0.99, 0.99) * h;
    const SectionPlane plane{pose.position + d * n, n};
    const auto ellipse = grainpack::section_ellipse(ellipsoid, pose, plane);
    REQUIRE(ellipse);
    INFO("trial " << trial << ", d / h = " << d / h);
    CHECK(ellipse->area() == Approx(central * (1.0 - (d / h) * (d / h))).epsilon(1e-12));
    CHECK(ellipse->semi_major >= ellipse->semi_minor);
    CHECK(std::abs(ellipse->angle) <= pi / 2);
    const auto polygon = grainpack::section(ellipsoid, pose, plane);
    REQUIRE(polygon);
    CHECK(polygon->method == grainpack::SectionMethod::exact_conic);
    CHECK(polygon->area == Approx(ellipse->area()).epsilon(1e-15));
    CHECK(polygon->vertices.size() == 64);
    // Every outline point is on the ellipsoid's surface (the plane's points by construction):
    // five points fix a conic, so with the area this checks centre, axes and angle.
    const grainpack::PlaneFrame frame = grainpack::plane_frame(plane);
    for (const Vec2& y : ellipse->outline(16)) {
      const Vec3 x = pose.orientation.conjugate() * (frame.to_world(y) - pose.position);
      CHECK(x.cwiseQuotient(axes).squaredNorm() == Approx(1.0).epsilon(1e-12));
    }
    // The centre is on the plane.
    const Vec3 c = pose.orientation.conjugate() * (frame.to_world(ellipse->centre) - pose.position);
    CHECK(std::abs(nb.dot(c) - d) < 1e-12);
    // Planes beyond the support miss.
    CHECK_FALSE(grainpack::section_ellipse(ellipsoid, pose, {pose.position + h * (1 + 1e-12) * n, n}));
    CHECK_FALSE(grainpack::section(ellipsoid, pose, {pose.position - h * (1 + 1e-12) * n, n}));
  }
  // Cavalieri: the area is quadratic in the offset, so Simpson on [-h, h] is exact.
  const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized();
  const double h = axes.cwiseProduct(n).norm();
  const double mid = grainpack::section_ellipse(ellipsoid, Pose{}, {Vec3::Zero(), n})->area();
  CHECK(2.0 * h / 6.0 * 4.0 * mid == Approx(ellipsoid.volume()).epsilon(1e-13));
}

TEST_CASE("Section: sphere sections are circles of radius sqrt(R^2 - d^2)", "[analysis]") {
  const grainpack::Sphere sphere(2.0);
  grainpack::Rng rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose pose = random_pose(rng);
    const Vec3 n = grainpack::random_unit_vector(rng);
    const double d = grainpack::uniform(rng, -1.99, 1.99);
    const SectionPlane plane{pose.position + d * n + 0.7 * n.unitOrthogonal(), n};
    const auto circle = grainpack::section_ellipse(sphere, pose, plane);
    REQUIRE(circle);
    CHECK(circle->semi_major == Approx(std::sqrt(4.0 - d * d)).epsilon(1e-14));
    CHECK(circle->semi_minor == circle->semi_major);
    const grainpack::PlaneFrame frame = grainpack::plane_frame(plane);
    CHECK((frame.to_world(circle->centre) - (pose.position + d * n)).norm() < 1e-13);
    CHECK(grainpack::section(sphere, pose, plane)->area == Approx(pi * (4.0 - d * d)).epsilon(1e-14));
    CHECK_FALSE(grainpack::section(sphere, pose, {pose.position + 2.0000001 * n, n}));
  }
}

TEST_CASE("Section: any other shape is cut through its tessellation", "[analysis]") {
  const HostEllipsoid host{Vec3(3.0, 2.0, 1.5)};
  const grainpack::Ellipsoid exact(3.0, 2.0, 1.5);
  grainpack::Rng rng(9);
  const Pose pose = random_pose(rng);
  // Tessellating dominates the cost (about 0.1 s at R / 16), so the generic overload, which
  // tessellates per call, runs twice; the other cuts reuse the same meshes.
  const grainpack::TriangleMesh fine = grainpack::tessellate(host, host.bounding_radius() / 16.0);
  const grainpack::TriangleMesh coarse = grainpack::tessellate(host, host.bounding_radius() / 8.0);
  double worst_coarse = 0.0, worst_fine = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 n = grainpack::random_unit_vector(rng);
    const SectionPlane plane{pose.position + grainpack::uniform(rng, -0.8, 0.8) * n, n};
    const double truth = grainpack::section_ellipse(exact, pose, plane)->area();
    const auto from_mesh = grainpack::section(fine, pose, plane);
    REQUIRE(from_mesh);
    CHECK(from_mesh->method == grainpack::SectionMethod::tessellated);
    check_polygon(*from_mesh, 3.0);
    if (trial < 2) {
      const auto generic = grainpack::section(host, pose, plane);  // tessellates at R / 16
      REQUIRE(generic);
      CHECK(generic->method == grainpack::SectionMethod::tessellated);
      CHECK(generic->area == from_mesh->area);
    }
    const double coarse_area = grainpack::section(coarse, pose, plane)->area;
    // The mesh is inscribed in the convex shape, so its sections are inside the true ones.
    CHECK(from_mesh->area <= truth * (1.0 + 1e-12));
    CHECK(coarse_area <= truth * (1.0 + 1e-12));
    worst_fine = std::max(worst_fine, 1.0 - from_mesh->area / truth);
    worst_coarse = std::max(worst_coarse, 1.0 - coarse_area / truth);
  }
  // The documented accuracy: about 0.2% low at the default bounding_radius / 16 (allow 0.5%),
  // converging as the element size squared (doubling it should raise the error about 4-fold;
  // require 2).
  INFO("worst relative error: " << worst_fine << " at R/16, " << worst_coarse << " at R/8");
  CHECK(worst_fine < 0.005);
  CHECK(worst_coarse > 2.0 * worst_fine);
  CHECK_FALSE(grainpack::section(host, pose, {pose.position + 3.01 * Vec3::UnitX(), Vec3::UnitX()}));
  // A polytope's mesh is exact: its section is the exact polygon, and the split edges' extra
  // collinear points are dropped.
  const auto cube = grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_1, 1.0);
  const auto cube_mesh = grainpack::tessellate(cube, 0.2);
  const SectionPlane mid{pose.position, pose.orientation * Vec3(1, 1, 1)};
  const auto hexagon = grainpack::section(cube_mesh, pose, mid);
  REQUIRE(hexagon);
  CHECK(hexagon->vertices.size() == 6);
  CHECK(hexagon->area == Approx(3.0 * std::sqrt(3.0) / 4.0).epsilon(1e-12));
}
