// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"
#include "support/test_shapes.hpp"

using grainpack::area;
using grainpack::enclosed_volume;
using grainpack::is_watertight;
using grainpack::max_edge_length;
using grainpack::Mat3;
using grainpack::SineTexture;
using grainpack::tessellate;
using grainpack::TriangleMesh;
using grainpack::Vec3;

namespace {

constexpr double pi = std::numbers::pi;

/// A host shape defined outside the library (tests/support/test_shapes.hpp): a capsule.
using grainpack_test::Capsule;
static_assert(grainpack::Shape<Capsule> && !grainpack::Polytope<Capsule>);

/// A host polytope defined here: the box |x| <= hx, |y| <= hy, |z| <= hz as vertices and
/// counter-clockwise quadrilateral faces, so tessellate takes the exact path.
struct PolytopeBox {
  Vec3 h;
  std::vector<Vec3> vertex_list;
  std::vector<std::array<int, 4>> face_list;
  std::vector<Vec3> normal_list;
  explicit PolytopeBox(Vec3 half) : h(half) {
    for (int i = 0; i < 8; ++i) {
      vertex_list.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(),
                               i & 4 ? h.z() : -h.z());
    }
    face_list = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    normal_list = {Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0),
                   Vec3(0, 1, 0),  Vec3(0, 0, -1), Vec3(0, 0, 1)};
  }
  Vec3 support(const Vec3& d) const {
    return {d.x() >= 0 ? h.x() : -h.x(), d.y() >= 0 ? h.y() : -h.y(),
            d.z() >= 0 ? h.z() : -h.z()};
  }
  double volume() const { return 8 * h.x() * h.y() * h.z(); }
  double surface_area() const { return 8 * (h.x() * h.y() + h.y() * h.z() + h.z() * h.x()); }
  Mat3 unit_density_inertia() const { return Mat3::Identity(); }  // not used here
  double bounding_radius() const { return h.norm(); }
  const std::vector<Vec3>& vertices() const { return vertex_list; }
  const std::vector<std::array<int, 4>>& faces() const { return face_list; }
  const std::vector<Vec3>& face_normals() const { return normal_list; }
};
static_assert(grainpack::Polytope<PolytopeBox>);

/// The 12-triangle unit cube [0, 1]^3, outward.
TriangleMesh unit_cube_mesh() {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) mesh.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const std::array<std::array<int, 4>, 6> quads{
      {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}}};
  for (const auto& q : quads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

/// Every triangle of a mesh of a convex shape around the origin faces away from the origin.
bool every_triangle_outward(const TriangleMesh& mesh) {
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    if (!((b - a).cross(c - a).dot(a + b + c) > 0.0)) return false;
  }
  return true;
}

/// Least-squares slope of log(error) against log(size): the observed order of convergence.
double observed_order(const std::vector<double>& sizes, const std::vector<double>& errors) {
  double mx = 0, my = 0;
  const double n = static_cast<double>(sizes.size());
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    mx += std::log(sizes[i]) / n;
    my += std::log(errors[i]) / n;
  }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    sxy += (std::log(sizes[i]) - mx) * (std::log(errors[i]) - my);
    sxx += (std::log(sizes[i]) - mx) * (std::log(sizes[i]) - mx);
  }
  return sxy / sxx;
}

struct Convergence {
  double area_order;
  double volume_order;
};

/// Meshes the shape at size = length / 4 ... length / 32 and checks, at every size, what
/// tessellate promises; returns the observed orders of the area and volume errors.
template <class S>
Convergence check_convergence(const S& shape, double length) {
  std::vector<double> sizes, area_errors, volume_errors;
  for (const double divisor : {4.0, 8.0, 16.0, 32.0}) {
    const double size = length / divisor;
    const TriangleMesh mesh = tessellate(shape, size);
    INFO("size " << size);
    REQUIRE(is_watertight(mesh));
    CHECK(max_edge_length(mesh) <= size);
    CHECK(every_triangle_outward(mesh));
    // An inscribed polyhedron of a convex body lies inside it, so both errors are losses
    // (area is monotone under inclusion for convex bodies).
    const double s = area(mesh), v = enclosed_volume(mesh);
    CHECK(v > 0.0);
    CHECK(s < shape.surface_area());
    CHECK(v < shape.volume());
    sizes.push_back(size);
    area_errors.push_back(1.0 - s / shape.surface_area());
    volume_errors.push_back(1.0 - v / shape.volume());
  }
  return {observed_order(sizes, area_errors), observed_order(sizes, volume_errors)};
}

}  // namespace

TEST_CASE("Mesh: area, volume, longest edge and watertightness of a unit cube", "[shapes]") {
  TriangleMesh cube = unit_cube_mesh();
  CHECK(area(cube) == Approx(6.0).epsilon(1e-15));
  CHECK(enclosed_volume(cube) == Approx(1.0).epsilon(1e-15));
  CHECK(max_edge_length(cube) == Approx(std::sqrt(2.0)).epsilon(1e-15));
  CHECK(is_watertight(cube));

  TriangleMesh flipped = cube;  // one triangle wound the wrong way
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  CHECK_FALSE(is_watertight(flipped));
  TriangleMesh open = cube;  // a hole
  open.triangles.pop_back();
  CHECK_FALSE(is_watertight(open));
  TriangleMesh inward = cube;  // all reversed: still closed, but the volume turns negative
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  CHECK(is_watertight(inward));
  CHECK(enclosed_volume(inward) == Approx(-1.0));
  // The volume does not depend on where the origin is.
  TriangleMesh shifted = cube;
  for (auto& p : shifted.vertices) p += Vec3(10, -3, 7);
  CHECK(enclosed_volume(shifted) == Approx(1.0).epsilon(1e-13));
  TriangleMesh broken = cube;
  broken.triangles[0][0] = 99;
  CHECK_THROWS_WITH(area(broken), Catch::Contains("index"));
  CHECK_FALSE(is_watertight(broken));
}

// Convergence. The mesh is inscribed (vertices on the boundary) and its triangles are
// non-degenerate, so for a C^2 surface the distance from a triangle to the surface is
// O(size^2) and both area and volume errors are O(size^2) (the first-order terms vanish;
// e.g. Morvan, Generalized curvatures, 2008, ch. 22). The frequency of the geodesic grid is
// ceil(1.32 R / size), so the actual edge length is not exactly proportional to the size:
// over size = L/4 ... L/32 this rounding moves the fitted slope by up to ~0.15, and for the
// ellipsoid the edges split for slant change the constant; [1.7, 2.3] allows for both while
// still excluding order 1 and order 3.

TEST_CASE("Mesh: sphere area and volume converge at order 2", "[shapes][convergence]") {
  const grainpack::Sphere sphere(1.7);
  const auto order = check_convergence(sphere, sphere.radius());
  INFO("area order " << order.area_order << ", volume order " << order.volume_order);
  CHECK(order.area_order >= 1.7);
  CHECK(order.area_order <= 2.3);
  CHECK(order.volume_order >= 1.7);
  CHECK(order.volume_order <= 2.3);
}

TEST_CASE("Mesh: ellipsoid 1:0.6:0.3 area and volume converge at order 2",
          "[shapes][convergence]") {
  const grainpack::Ellipsoid ellipsoid(1.0, 0.6, 0.3);
  const auto order = check_convergence(ellipsoid, 1.0);
  INFO("area order " << order.area_order << ", volume order " << order.volume_order);
  CHECK(order.area_order >= 1.7);
  CHECK(order.area_order <= 2.3);
  CHECK(order.volume_order >= 1.7);
  CHECK(order.volume_order <= 2.3);
}

TEST_CASE("Mesh: a host capsule tessellates with no library change", "[shapes]") {
  const Capsule capsule{0.8, 0.5};
  const double size = capsule.radius / 8;
  const TriangleMesh mesh = tessellate(capsule, size);
  REQUIRE(is_watertight(mesh));
  CHECK(max_edge_length(mesh) <= size);
  CHECK(every_triangle_outward(mesh));
  // Every point of a triangle with edges <= size is within size/sqrt(3) (its smallest
  // enclosing circle) of a vertex on the surface, and the surface's curvature radii are >=
  // radius, so the triangle lies within size^2 / (6 radius) of the surface: the volume lost
  // is at most area * size^2 / (6 radius).
  const double deviation = size * size / (6 * capsule.radius);
  const double v = enclosed_volume(mesh);
  CHECK(v < capsule.volume());
  CHECK(capsule.volume() - v <= capsule.surface_area() * deviation);
  CHECK(area(mesh) < capsule.surface_area());
  CHECK(area(mesh) > capsule.surface_area() * (1.0 - 2.0 * deviation / capsule.radius) - 1e-12);
  for (const Vec3& p : mesh.vertices) {  // vertices on the capsule surface
    const Vec3 axis_point(0, 0, std::clamp(p.z(), -capsule.half_length, capsule.half_length));
    CHECK((p - axis_point).norm() == Approx(capsule.radius).epsilon(1e-12));
  }
}

TEST_CASE("Mesh: polytopes are meshed exactly, watertight, edges within size", "[shapes]") {
  // Exact to rounding: every vertex is a polytope vertex or an edge midpoint of a planar
  // triangle, so the sums differ from the closed forms only by rounding, ~1e-15 per triangle.
  for (const auto kind : grainpack::all_polyhedron_kinds) {
    const auto solid = grainpack::make_polyhedron(kind, 2.0);
    for (const double size : {10.0, 0.3, 0.07}) {
      INFO("polyhedron " << static_cast<int>(kind) << ", size " << size);
      const TriangleMesh mesh = tessellate(solid, size);
      REQUIRE(is_watertight(mesh));
      CHECK(max_edge_length(mesh) <= size);
      CHECK(every_triangle_outward(mesh));
      CHECK(area(mesh) == Approx(solid.surface_area()).epsilon(1e-12));
      CHECK(enclosed_volume(mesh) == Approx(solid.volume()).epsilon(1e-12));
      for (const Vec3& p : mesh.vertices) {  // on the surface: on some face plane, inside all
        double outside = -INFINITY;
        for (std::size_t f = 0; f < solid.faces().size(); ++f) {
          const Vec3 n = solid.face_normals()[f];
          outside = std::max(outside, n.dot(p - solid.vertices()[solid.faces()[f][0]]));
        }
        CHECK(std::abs(outside) <= 1e-12);
      }
    }
  }
  const PolytopeBox box(Vec3(0.5, 1.0, 0.02));  // a host polytope, and a thin one
  const TriangleMesh mesh = tessellate(box, 0.1);
  REQUIRE(is_watertight(mesh));
  CHECK(max_edge_length(mesh) <= 0.1);
  CHECK(area(mesh) == Approx(box.surface_area()).epsilon(1e-12));
  CHECK(enclosed_volume(mesh) == Approx(box.volume()).epsilon(1e-12));
}

/// Distance along the unit ray u from the origin to the mesh (the mesh is star-shaped about
/// the origin, so the ray crosses it once); Moller-Trumbore over every triangle.
double mesh_radial_distance(const TriangleMesh& mesh, const Vec3& u) {
  double nearest = INFINITY;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]], e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
    const Vec3 p = u.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) continue;
    const Vec3 s = -a;
    const double bu = s.dot(p) / det;
    const Vec3 q = s.cross(e1);
    const double bv = u.dot(q) / det;
    const double t_hit = e2.dot(q) / det;
    if (bu >= -1e-12 && bv >= -1e-12 && bu + bv <= 1 + 1e-12 && t_hit > 0) {
      nearest = std::min(nearest, t_hit);
    }
  }
  return nearest;
}

TEST_CASE("Mesh: the rim of a flat ellipsoid is followed, not cut off", "[shapes]") {
  // Edges across the rim of a 1:1:0.02 ellipsoid are far shorter than the size yet span the
  // rim; the midpoint-deviation rule refines them. Without it the rim is cut back to where
  // the first rays above and below the equator land (radius ~0.1 here).
  const grainpack::Ellipsoid flat(1.0, 1.0, 0.02);
  const double size = 0.25;
  const TriangleMesh mesh = tessellate(flat, size);
  REQUIRE(is_watertight(mesh));
  CHECK(max_edge_length(mesh) <= size);
  CHECK(every_triangle_outward(mesh));
  double reach = 0.0;
  for (const Vec3& p : mesh.vertices) reach = std::max(reach, std::hypot(p.x(), p.y()));
  CHECK(reach >= 0.99);
  // The rule keeps the boundary within size/4 of each edge's midpoint; along an edge the gap
  // between a convex curve and its chord is concave, so at most twice that, size/2. Rays
  // through the rim, where the mesh is hardest to fit, must meet the mesh within that gap.
  grainpack::Rng rng(7);
  for (int i = 0; i < 40; ++i) {
    const double azimuth = grainpack::uniform(rng, 0.0, 2 * pi);
    const double elevation = grainpack::uniform(rng, -0.05, 0.05);
    const Vec3 u(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                 std::sin(elevation));
    const double gap = grainpack::boundary_distance(flat, u) - mesh_radial_distance(mesh, u);
    CHECK(gap >= -1e-12);
    CHECK(gap <= size / 2);
  }
}

TEST_CASE("Mesh: bad element sizes are rejected with the allowed range", "[shapes][input]") {
  const grainpack::Sphere sphere(1.0);
  for (const double bad : {0.0, -0.1, std::nan(""), double(INFINITY)}) {
    CHECK_THROWS_WITH(tessellate(sphere, bad), Catch::Contains("max_element_size"));
  }
  const double smallest = grainpack::min_element_size(sphere);
  CHECK(smallest > 0.0);
  CHECK(smallest < 1e-2);  // 10 million triangles allow far finer meshes than tests need
  CHECK_THROWS_WITH(tessellate(sphere, 0.5 * smallest),
                    Catch::Contains("max_element_size") &&
                        Catch::Contains(grainpack::detail::to_text(smallest)));
  const auto cube = grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_1, 1.0);
  CHECK_THROWS_WITH(tessellate(cube, 1e-5), Catch::Contains("max_element_size"));
}

TEST_CASE("Texture: amplitude 0 reproduces the plain mesh", "[shapes][texture]") {
  const TriangleMesh plain = tessellate(grainpack::Ellipsoid(1.0, 0.6, 0.3), 0.1);
  const TriangleMesh same = grainpack::textured(plain, SineTexture{0.0, 0.5});
  REQUIRE(same.vertices.size() == plain.vertices.size());
  CHECK(same.triangles == plain.triangles);
  for (std::size_t i = 0; i < plain.vertices.size(); ++i) {
    CHECK(same.vertices[i] == plain.vertices[i]);
  }
}

TEST_CASE("Texture: area grows with amplitude, volume stays, a' rises", "[shapes][texture]") {
  const grainpack::Sphere sphere(1.0);
  const double size = 1.0 / 32;
  const double wavelength = 0.25;
  const TriangleMesh plain = tessellate(sphere, size);
  const double s0 = area(plain), v0 = enclosed_volume(plain);
  double previous_area = s0;
  double previous_a_prime = grainpack::a_prime(s0, v0);
  std::vector<double> gains;
  for (const double amplitude : {0.005, 0.01, 0.02}) {
    INFO("amplitude " << amplitude);
    const TriangleMesh rough = tessellate(sphere, size, SineTexture{amplitude, wavelength});
    REQUIRE(is_watertight(rough));
    const double s = area(rough), v = enclosed_volume(rough);
    CHECK(s > previous_area);
    // The volume moves by at most the integral of |displacement| over the surface, <= A S
    // times the mean of |sin sin sin| over independent phases, (2/pi)^3 = 0.258.
    CHECK(std::abs(v - v0) <= 0.26 * amplitude * s0);
    const double a = grainpack::a_prime(s, v);
    CHECK(a > previous_a_prime);
    gains.push_back(s - s0);
    previous_area = s;
    previous_a_prime = a;
  }
  // A small-slope relief adds area |grad height|^2 / 2 per unit area: second order in the
  // amplitude, so doubling it about quadruples the gain ([3, 5] allows the curvature terms).
  CHECK(gains[1] / gains[0] >= 3.0);
  CHECK(gains[1] / gains[0] <= 5.0);
  CHECK(gains[2] / gains[1] >= 3.0);
  CHECK(gains[2] / gains[1] <= 5.0);
}

TEST_CASE("Texture: a textured polytope keeps its triangles and gains area", "[shapes][texture]") {
  const auto cube = grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_1, 1.0);
  const TriangleMesh plain = tessellate(cube, 0.05);
  // Side 1 = 4 wavelengths: with zero phase every face lies on a node plane of the relief.
  CHECK(area(grainpack::textured(plain, SineTexture{0.01, 0.25})) ==
        Approx(area(plain)).epsilon(1e-14));
  const TriangleMesh rough = grainpack::textured(plain, SineTexture{0.01, 0.25, Vec3(1, 2, 3)});
  CHECK(is_watertight(rough));
  CHECK(rough.triangles == plain.triangles);
  CHECK(area(rough) > area(plain));
}

TEST_CASE("Texture: bad amplitude and wavelength are rejected", "[shapes][texture][input]") {
  const TriangleMesh plain = tessellate(grainpack::Sphere(1.0), 0.1);
  CHECK_THROWS_WITH(grainpack::textured(plain, SineTexture{-0.01, 0.5}),
                    Catch::Contains("amplitude"));
  CHECK_THROWS_WITH(grainpack::textured(plain, SineTexture{0.5, 0.5}),
                    Catch::Contains("amplitude") && Catch::Contains("bounding radius"));
  CHECK_THROWS_WITH(grainpack::textured(plain, SineTexture{0.01, 0.0}),
                    Catch::Contains("wavelength"));
  CHECK_THROWS_WITH(grainpack::textured(plain, SineTexture{0.01, 0.2}),
                    Catch::Contains("wavelength") && Catch::Contains("longest edge"));
  CHECK_THROWS_WITH(grainpack::textured(plain, SineTexture{std::nan(""), 0.5}),
                    Catch::Contains("amplitude"));
  CHECK_THROWS_WITH(grainpack::textured(plain, SineTexture{0.01, 0.5, Vec3(0, INFINITY, 0)}),
                    Catch::Contains("phase"));
  CHECK_THROWS_AS(grainpack::textured(TriangleMesh{}, SineTexture{0.0, 0.5}),
                  std::invalid_argument);
}
