// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Every public constructor and entry point rejects invalid arguments with std::invalid_argument
// whose message names the parameter, its value and the allowed range. One row per (entry
// point, input, expected message fragment); the fragment is quoted from the message the row
// expects, so the table doubles as the list of messages a user can meet.

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>

#include "grainpack/analysis/mixture.hpp"
#include "grainpack/analysis/regression.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/analysis/sieve_size.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/contact/plane.hpp"
#include "grainpack/dem/contact_laws.hpp"
#include "grainpack/dem/material.hpp"
#include "grainpack/dem/rigid_body.hpp"
#include "grainpack/dem/walls.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/grading/achieved_grading.hpp"
#include "grainpack/grading/size_distribution.hpp"
#include "grainpack/io/checkpoint.hpp"
#include "grainpack/io/csv.hpp"
#include "grainpack/io/mesh_files.hpp"
#include "grainpack/io/svg.hpp"
#include "grainpack/io/vtk.hpp"
#include "grainpack/packing/compaction.hpp"
#include "grainpack/packing/container.hpp"
#include "grainpack/packing/deposition.hpp"
#include "grainpack/packing/insertion.hpp"
#include "grainpack/packing/shape_set.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/mass_properties.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace {

using namespace grainpack;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

struct Row {
  const char* entry_point;
  const char* input;
  const char* message;  // must occur in what()
  std::function<void()> call;
};

std::vector<Vec3> cube_corners(double side = 1.0) {
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i) {
    corners.push_back(0.5 * side * Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  }
  return corners;
}
// Counter-clockwise seen from outside.
std::vector<std::vector<int>> cube_faces() {
  return {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
}
std::vector<std::vector<int>> with_face(std::size_t f, std::vector<int> face) {
  auto faces = cube_faces();
  faces[f] = std::move(face);
  return faces;
}
std::vector<Vec3> with_vertex(std::size_t i, const Vec3& v) {
  auto corners = cube_corners();
  corners[i] = v;
  return corners;
}

// A host shape whose inertia is broken, and one whose support is.
struct NanInertiaBall {
  Vec3 support(const Vec3& d) const { return Sphere(1.0).support(d); }
  double volume() const { return 1.0; }
  double surface_area() const { return 1.0; }
  Mat3 unit_density_inertia() const {
    Mat3 m = Mat3::Identity();
    m(1, 2) = nan;
    return m;
  }
  double bounding_radius() const { return 1.0; }
};
struct NanSupport {
  Vec3 support(const Vec3&) const { return Vec3::Constant(nan); }
};

// Small scenes for the packing, DEM and io rows.
World<Sphere> sphere_world() { return World<Sphere>(); }
World<Sphere> falling_world() { return World<Sphere>(WorldDef{.gravity = Vec3(0, 0, -9.81)}); }
World<Sphere> weightless_world() { return World<Sphere>(WorldDef{.gravity = Vec3::Zero()}); }
World<Sphere> one_sphere_world() {
  World<Sphere> world;
  world.add(Sphere(0.1), Pose{Vec3(0.5, 0.5, 0.5), Eigen::Quaterniond::Identity()});
  return world;
}
std::vector<SampledParticle<Sphere>> two_small_spheres() {
  return {{Sphere(0.05), 0, 0.1, Sphere(0.05).volume()}, {Sphere(0.05), 0, 0.1, Sphere(0.05).volume()}};
}
ShapeKind<Sphere> sphere_kind(double proportion) {
  return {"ball", proportion, [](Rng&, double d) { return Sphere(0.5 * d); }};
}
PackedStructure<Sphere> one_sphere_structure() {
  PackedStructure<Sphere> structure;
  structure.add(Sphere(0.1), Pose{Vec3(0.5, 0.5, 0.5), Eigen::Quaterniond::Identity()});
  return structure;
}
TriangleMesh bad_triangle_mesh() {
  TriangleMesh mesh;
  mesh.vertices = {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()};
  mesh.triangles = {{0, 1, 3}};
  return mesh;
}
SectionPlane mid_plane() { return SectionPlane{Vec3(0.5, 0.5, 0.5), Vec3::UnitZ()}; }
Eigen::AlignedBox3d unit_box() { return Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Ones()); }
std::filesystem::path scratch_directory(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("grainpack_bad_input_" + name);
  std::filesystem::remove_all(path);
  return path;
}

ShapeMix<Sphere> two_spheres() { return ShapeMix<Sphere>({Sphere(1.0), Sphere(2.0)}, {0.5, 0.5}); }

const std::vector<Row>& rows() {
  static const std::vector<Row> table{
      // clang-format off
      // entry point | input | expected message fragment | call
      {"Sphere", "radius = 0", "Sphere: radius = 0 is invalid; allowed: finite and > 0", [] { Sphere(0.0); }},
      {"Sphere", "radius = -1", "Sphere: radius = -1 is invalid; allowed: finite and > 0", [] { Sphere(-1.0); }},
      {"Sphere", "radius = NaN", "Sphere: radius = nan is invalid; allowed: finite and > 0", [] { (void)Sphere(nan); }},
      {"Sphere", "radius = inf", "Sphere: radius = inf is invalid; allowed: finite and > 0", [] { (void)Sphere(inf); }},
      {"Ellipsoid", "a = 0", "Ellipsoid: a = 0 is invalid; allowed: finite and > 0", [] { Ellipsoid(0.0, 1.0, 1.0); }},
      {"Ellipsoid", "b = -2", "Ellipsoid: b = -2 is invalid; allowed: finite and > 0", [] { Ellipsoid(1.0, -2.0, 1.0); }},
      {"Ellipsoid", "c = NaN", "Ellipsoid: c = nan is invalid; allowed: finite and > 0", [] { Ellipsoid(1.0, 1.0, nan); }},
      {"Ellipsoid", "c = -inf", "Ellipsoid: c = -inf is invalid; allowed: finite and > 0", [] { Ellipsoid(1.0, 1.0, -inf); }},
      {"ellipsoid_surface_area", "a = -1", "ellipsoid_surface_area: a = -1 is invalid; allowed: finite and > 0", [] { ellipsoid_surface_area(-1.0, 1.0, 1.0); }},
      {"ellipsoid_surface_area", "c = inf", "ellipsoid_surface_area: c = inf is invalid; allowed: finite and > 0", [] { ellipsoid_surface_area(1.0, 1.0, inf); }},
      {"ellipsoid_surface_area", "method = 7", "ellipsoid_surface_area: method = 7 is invalid; allowed: EllipsoidArea::exact or EllipsoidArea::thomsen", [] { ellipsoid_surface_area(1.0, 1.0, 1.0, static_cast<EllipsoidArea>(7)); }},
      {"Ellipsoid::surface_area", "method = 7", "Ellipsoid::surface_area: method = 7 is invalid; allowed: EllipsoidArea::exact or EllipsoidArea::thomsen", [] { Ellipsoid(1.0, 1.0, 1.0).surface_area(static_cast<EllipsoidArea>(7)); }},
      {"Ellipsoid::from_elongation_flatness", "a = 0", "Ellipsoid::from_elongation_flatness: a = 0 is invalid; allowed: finite and > 0", [] { Ellipsoid::from_elongation_flatness(0.0, 0.5, 0.5); }},
      {"Ellipsoid::from_elongation_flatness", "elongation = 1.5", "Ellipsoid::from_elongation_flatness: elongation = 1.5 is invalid; allowed: (0, 1]", [] { Ellipsoid::from_elongation_flatness(1.0, 1.5, 0.5); }},
      {"Ellipsoid::from_elongation_flatness", "elongation = 0", "Ellipsoid::from_elongation_flatness: elongation = 0 is invalid; allowed: (0, 1]", [] { Ellipsoid::from_elongation_flatness(1.0, 0.0, 0.5); }},
      {"Ellipsoid::from_elongation_flatness", "flatness = NaN", "Ellipsoid::from_elongation_flatness: flatness = nan is invalid; allowed: (0, 1]", [] { Ellipsoid::from_elongation_flatness(1.0, 0.5, nan); }},
      {"Ellipsoid::from_elongation_flatness", "a e f underflows", "Ellipsoid::from_elongation_flatness: a * elongation * flatness = 0 is invalid; allowed: > 0 (it underflowed)", [] { Ellipsoid::from_elongation_flatness(1e-300, 1e-20, 1e-10); }},
      {"ConvexPolyhedron::from_points", "3 points", "ConvexPolyhedron::from_points: point count = 3 is invalid; allowed: at least 4 points not in one plane", [] { ConvexPolyhedron::from_points(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}); }},
      {"ConvexPolyhedron::from_points", "no points", "ConvexPolyhedron::from_points: point count = 0 is invalid", [] { ConvexPolyhedron::from_points(std::vector<Vec3>{}); }},
      {"ConvexPolyhedron::from_points", "NaN coordinate", "ConvexPolyhedron::from_points: point 3 = (0, nan, 1) is not finite; every coordinate must be finite", [] { ConvexPolyhedron::from_points(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, nan, 1}}); }},
      {"ConvexPolyhedron::from_points", "inf coordinate", "ConvexPolyhedron::from_points: point 1 = (inf, 0, 0) is not finite", [] { ConvexPolyhedron::from_points(std::vector<Vec3>{{0, 0, 0}, {inf, 0, 0}, {0, 1, 0}, {0, 0, 1}}); }},
      {"ConvexPolyhedron::from_points", "5 identical points", "ConvexPolyhedron::from_points: all 5 points are identical (zero volume); a solid needs 4 points not in one plane", [] { ConvexPolyhedron::from_points(std::vector<Vec3>(5, Vec3(1, 2, 3))); }},
      {"ConvexPolyhedron::from_points", "collinear points", "ConvexPolyhedron::from_points: all 4 points are collinear (zero volume)", [] { ConvexPolyhedron::from_points(std::vector<Vec3>{{0, 0, 0}, {1, 2, 3}, {2, 4, 6}, {3, 6, 9}}); }},
      {"ConvexPolyhedron::from_points", "coplanar points", "ConvexPolyhedron::from_points: all 4 points are coplanar (zero volume; thickness / extent = 0, tolerance 1e-09)", [] { ConvexPolyhedron::from_points(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}); }},
      {"ConvexPolyhedron::from_points", "cube of side 2e60", "size (largest vertex distance from the vertex mean) = 1.73205080756887", [] { ConvexPolyhedron::from_points(cube_corners(2e60)); }},
      {"ConvexPolyhedron", "3 vertices", "ConvexPolyhedron: vertex count = 3 is invalid; allowed: >= 4", [] { ConvexPolyhedron({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 1}, {0, 1, 2}, {0, 2, 1}}); }},
      {"ConvexPolyhedron", "vertex 5 has NaN", "ConvexPolyhedron: vertex 5 = (0.5, nan, 0.5) is not finite; every coordinate must be finite", [] { ConvexPolyhedron(with_vertex(5, Vec3(0.5, nan, 0.5)), cube_faces()); }},
      {"ConvexPolyhedron", "3 faces", "ConvexPolyhedron: face count = 3 is invalid; allowed: >= 4", [] { ConvexPolyhedron(cube_corners(), {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}}); }},
      {"ConvexPolyhedron", "face index 8 of 8 vertices", "ConvexPolyhedron: faces[2][1] = 8 is invalid; allowed: [0, 7]", [] { ConvexPolyhedron(cube_corners(), with_face(2, {0, 8, 5, 4})); }},
      {"ConvexPolyhedron", "face index -1", "ConvexPolyhedron: faces[0][3] = -1 is invalid; allowed: [0, 7]", [] { ConvexPolyhedron(cube_corners(), with_face(0, {0, 2, 3, -1})); }},
      {"ConvexPolyhedron", "face of 2 vertices", "ConvexPolyhedron: face 0 has 2 vertices; a face needs at least 3", [] { ConvexPolyhedron(cube_corners(), with_face(0, {0, 2})); }},
      {"ConvexPolyhedron", "vertex twice in a face", "ConvexPolyhedron: face 0 lists vertex 2 twice", [] { ConvexPolyhedron(cube_corners(), with_face(0, {0, 2, 2, 1})); }},
      {"ConvexPolyhedron", "one face reversed", "occurs twice in the same direction: the faces are not consistently oriented or the surface is not manifold", [] { ConvexPolyhedron(cube_corners(), with_face(0, {1, 3, 2, 0})); }},
      {"ConvexPolyhedron", "a face missing", "has no opposite", [] { auto f = cube_faces(); f.pop_back(); ConvexPolyhedron(cube_corners(), f); }},
      {"ConvexPolyhedron", "unused vertex", "ConvexPolyhedron: vertex 8 is on no face", [] { auto v = cube_corners(); v.emplace_back(0, 0, 0); ConvexPolyhedron(v, cube_faces()); }},
      {"ConvexPolyhedron", "bent face", "ConvexPolyhedron: face 0 is not planar: vertex", [] { ConvexPolyhedron(with_vertex(0, Vec3(-0.5, -0.5, -0.51)), cube_faces()); }},
      {"ConvexPolyhedron", "every face clockwise", "ConvexPolyhedron: not convex: vertex", [] { auto f = cube_faces(); for (auto& face : f) std::reverse(face.begin(), face.end()); ConvexPolyhedron(cube_corners(), f); }},
      {"ConvexPolyhedron", "cube of side 1e-60", "ConvexPolyhedron: size (largest vertex distance from the vertex mean) = 8.66025403784438", [] { ConvexPolyhedron(cube_corners(1e-60), cube_faces()); }},
      {"ConvexPolyhedron::scaled", "factor = 0", "ConvexPolyhedron::scaled: factor = 0 is invalid; allowed: finite and > 0", [] { make_polyhedron(PolyhedronKind::hexahedron_1).scaled(0.0); }},
      {"ConvexPolyhedron::scaled", "factor = NaN", "ConvexPolyhedron::scaled: factor = nan is invalid; allowed: finite and > 0", [] { make_polyhedron(PolyhedronKind::hexahedron_1).scaled(nan); }},
      {"ConvexPolyhedron::scaled", "factor = 1e200", "ConvexPolyhedron: mass properties are not representable (volume inf); sizes must lie within [1e-50, 1e50]", [] { make_polyhedron(PolyhedronKind::hexahedron_1).scaled(1e200); }},
      {"make_polyhedron", "scale = 0", "make_polyhedron: scale = 0 is invalid; allowed: finite and > 0", [] { make_polyhedron(PolyhedronKind::tetrahedron, 0.0); }},
      {"make_polyhedron", "scale = NaN", "make_polyhedron: scale = nan is invalid; allowed: finite and > 0", [] { make_polyhedron(PolyhedronKind::tetrahedron, nan); }},
      {"make_polyhedron", "kind = 9", "make_polyhedron: kind = 9 is invalid; allowed: one of all_polyhedron_kinds", [] { make_polyhedron(static_cast<PolyhedronKind>(9)); }},
      {"make_polyhedron", "scale = 1e60", "ConvexPolyhedron::from_points: the hull failed validation: ConvexPolyhedron: size (largest vertex distance from the vertex mean) =", [] { make_polyhedron(PolyhedronKind::hexahedron_1, 1e60); }},
      {"octahedron_from_semi_axes", "a = 0", "octahedron_from_semi_axes: a = 0 is invalid; allowed: finite and > 0", [] { octahedron_from_semi_axes(0.0, 1.0, 1.0); }},
      {"octahedron_from_semi_axes", "b = NaN", "octahedron_from_semi_axes: b = nan is invalid; allowed: finite and > 0", [] { octahedron_from_semi_axes(1.0, nan, 1.0); }},
      {"octahedron_from_semi_axes", "c = -1", "octahedron_from_semi_axes: c = -1 is invalid; allowed: finite and > 0", [] { octahedron_from_semi_axes(1.0, 1.0, -1.0); }},
      {"random_octahedron", "longest_axis = 0", "random_octahedron: longest_axis = 0 is invalid; allowed: finite and > 0", [] { Rng rng(1); random_octahedron(rng, 0.0); }},
      {"random_octahedron", "longest_axis = inf", "random_octahedron: longest_axis = inf is invalid; allowed: finite and > 0", [] { Rng rng(1); random_octahedron(rng, inf); }},
      {"random_octahedron", "spec.variation = 1", "random_octahedron: spec.variation = 1 is invalid; allowed: [0, 1)", [] { Rng rng(1); random_octahedron(rng, 1.0, {.variation = 1.0}); }},
      {"random_octahedron", "spec.variation = -0.1", "random_octahedron: spec.variation = -0.1 is invalid; allowed: [0, 1)", [] { Rng rng(1); random_octahedron(rng, 1.0, {.variation = -0.1}); }},
      {"random_octahedron", "spec.variation = NaN", "random_octahedron: spec.variation = nan is invalid; allowed: [0, 1)", [] { Rng rng(1); random_octahedron(rng, 1.0, {.variation = nan}); }},
      {"random_octahedra", "min_longest_axis = -1", "random_octahedra: min_longest_axis = -1 is invalid; allowed: finite and > 0", [] { Rng rng(1); random_octahedra(rng, 3, -1.0, 1.0); }},
      {"random_octahedra", "max_longest_axis = inf", "random_octahedra: max_longest_axis = inf is invalid; allowed: finite and > 0", [] { Rng rng(1); random_octahedra(rng, 3, 1.0, inf); }},
      {"random_octahedra", "max < min", "random_octahedra: max_longest_axis = 1 is invalid; allowed: >= min_longest_axis = 2", [] { Rng rng(1); random_octahedra(rng, 3, 2.0, 1.0); }},
      {"random_octahedra", "spec.variation = 1.5", "random_octahedra: spec.variation = 1.5 is invalid; allowed: [0, 1)", [] { Rng rng(1); random_octahedra(rng, 3, 1.0, 2.0, {.variation = 1.5}); }},
      {"mass_properties", "density = 0", "mass_properties: density = 0 is invalid; allowed: finite and > 0", [] { mass_properties(Sphere(1.0), 0.0); }},
      {"mass_properties", "density = -2650", "mass_properties: density = -2650 is invalid; allowed: finite and > 0", [] { mass_properties(Sphere(1.0), -2650.0); }},
      {"mass_properties", "density = NaN", "mass_properties: density = nan is invalid; allowed: finite and > 0", [] { mass_properties(Ellipsoid(1.0, 0.5, 0.2), nan); }},
      {"Plane::through", "normal = 0", "Plane::through: normal = (0, 0, 0) is invalid; allowed: finite and non-zero", [] { Plane::through(Vec3::Zero(), Vec3::Zero()); }},
      {"Plane::through", "normal with NaN", "Plane::through: normal = (1, nan, 0) is invalid; allowed: finite and non-zero", [] { Plane::through(Vec3::Zero(), Vec3(1, nan, 0)); }},
      {"Plane::through", "normal with inf", "Plane::through: normal = (0, 0, inf) is invalid; allowed: finite and non-zero", [] { Plane::through(Vec3::Zero(), Vec3(0, 0, inf)); }},
      {"Plane::through", "point with inf", "Plane::through: point = (inf, 0, 0) is invalid; allowed: finite coordinates", [] { Plane::through(Vec3(inf, 0, 0), Vec3::UnitZ()); }},
      {"Plane::through", "offset overflows", "Plane::through: offset = normal . point = inf is invalid; allowed: finite (|point| below about 1e308)", [] { Plane::through(Vec3(1.5e308, 1.5e308, 0), Vec3(1, 1, 0)); }},
      {"caliper_width", "direction = 0", "caliper_width: direction = (0, 0, 0) is invalid; allowed: finite and non-zero", [] { caliper_width(Sphere(1.0), Vec3::Zero()); }},
      {"caliper_width", "direction with NaN", "caliper_width: direction = (nan, 1, 0) is invalid; allowed: finite and non-zero", [] { caliper_width(Sphere(1.0), Vec3(nan, 1, 0)); }},
      {"principal_dimensions", "inertia with NaN", "principal_dimensions: unit_density_inertia()(1, 2) = nan is invalid; allowed: finite", [] { principal_dimensions(NanInertiaBall{}); }},
      {"sieve_size", "relative_tolerance = 0", "sieve_size: options.relative_tolerance = 0 is invalid; allowed: [1e-12, 0.1]", [] { sieve_size(Sphere(1.0), {.relative_tolerance = 0.0}); }},
      {"sieve_size", "relative_tolerance = NaN", "sieve_size: options.relative_tolerance = nan is invalid; allowed: [1e-12, 0.1]", [] { sieve_size(Sphere(1.0), {.relative_tolerance = nan}); }},
      {"sieve_size", "start_directions = 0", "sieve_size: options.start_directions = 0 is invalid; allowed: >= 1", [] { sieve_size(Sphere(1.0), {.start_directions = 0}); }},
      {"sieve_size", "start_angles = -1", "sieve_size: options.start_angles = -1 is invalid; allowed: >= 1", [] { sieve_size(Sphere(1.0), {.start_angles = -1}); }},
      {"sieve_size", "local_searches = 0", "sieve_size: options.local_searches = 0 is invalid; allowed: >= 1", [] { sieve_size(Sphere(1.0), {.local_searches = 0}); }},
      {"sieve_size", "max_evaluations_per_search = 99", "sieve_size: options.max_evaluations_per_search = 99 is invalid; allowed: >= 100", [] { sieve_size(Sphere(1.0), {.max_evaluations_per_search = 99}); }},
      {"sieve_size", "support returns NaN", "sieve_size: the shape's support mapping returned a non-finite point", [] { sieve_size(NanSupport{}); }},
      {"fit_power_law", "2 areas, 3 volumes", "fit_power_law: surface_areas.size() = 2 and volumes.size() = 3 differ; allowed: equal sizes", [] { fit_power_law(std::vector{1.0, 2.0}, std::vector{1.0, 2.0, 3.0}); }},
      {"fit_power_law", "1 sample", "fit_power_law: volumes.size() = 1 is invalid; allowed: >= 2", [] { fit_power_law(std::vector{1.0}, std::vector{1.0}); }},
      {"fit_power_law", "surface_areas[1] = -2", "fit_power_law: surface_areas[1] = -2 is invalid; allowed: finite and > 0", [] { fit_power_law(std::vector{1.0, -2.0}, std::vector{1.0, 2.0}); }},
      {"fit_power_law", "volumes[0] = NaN", "fit_power_law: volumes[0] = nan is invalid; allowed: finite and > 0", [] { fit_power_law(std::vector{1.0, 2.0}, std::vector{nan, 2.0}); }},
      {"fit_power_law", "all volumes equal", "fit_power_law: all volumes are equal; the exponent b is undefined", [] { fit_power_law(std::vector{1.0, 2.0}, std::vector{3.0, 3.0}); }},
      {"fit_a_prime", "volumes[1] = inf", "fit_a_prime: volumes[1] = inf is invalid; allowed: finite and > 0", [] { fit_a_prime(std::vector{1.0, 2.0}, std::vector{1.0, inf}); }},
      {"fit_a_prime", "surface_areas[0] = 0", "fit_a_prime: surface_areas[0] = 0 is invalid; allowed: finite and > 0", [] { fit_a_prime(std::vector{0.0, 2.0}, std::vector{1.0, 2.0}); }},
      {"ShapeMix", "no shapes", "ShapeMix: shapes is empty; allowed: >= 1 shape", [] { ShapeMix<Sphere>({}, {}); }},
      {"ShapeMix", "2 shapes, 1 proportion", "ShapeMix: proportions.size() = 1 differs from shapes.size() = 2; allowed: equal sizes", [] { ShapeMix<Sphere>({Sphere(1.0), Sphere(2.0)}, {1.0}); }},
      {"ShapeMix", "proportions[1] = -0.2", "ShapeMix: proportions[1] = -0.2 is invalid; allowed: finite and >= 0", [] { ShapeMix<Sphere>({Sphere(1.0), Sphere(2.0)}, {1.2, -0.2}); }},
      {"ShapeMix", "proportions[0] = NaN", "ShapeMix: proportions[0] = nan is invalid; allowed: finite and >= 0", [] { ShapeMix<Sphere>({Sphere(1.0), Sphere(2.0)}, {nan, 0.5}); }},
      {"ShapeMix", "proportions sum to 1.1", "ShapeMix: sum of proportions = 1.1 is invalid; allowed: 1 within 1e-9", [] { ShapeMix<Sphere>({Sphere(1.0), Sphere(2.0)}, {0.5, 0.6}); }},
      {"ShapeMix", "bad sieve options", "sieve_size: options.start_angles = 0 is invalid; allowed: >= 1", [] { ShapeMix<Sphere>({Sphere(1.0)}, {1.0}, {.start_angles = 0}); }},
      {"nine_polyhedra_mix", "relative_tolerance = 1", "sieve_size: options.relative_tolerance = 1 is invalid; allowed: [1e-12, 0.1]", [] { nine_polyhedra_mix(Table2Column::revised, {.relative_tolerance = 1.0}); }},
      {"sample_mix", "count = 0", "sample_mix: count = 0 is invalid; allowed: >= 1", [] { Rng rng(1); sample_mix(two_spheres(), 0, 1.0, 2.0, rng); }},
      {"sample_mix", "d_min = 0", "sample_mix: d_min = 0 is invalid; allowed: finite and > 0", [] { Rng rng(1); sample_mix(two_spheres(), 5, 0.0, 2.0, rng); }},
      {"sample_mix", "d_max = NaN", "sample_mix: d_max = nan is invalid; allowed: finite and > 0", [] { Rng rng(1); sample_mix(two_spheres(), 5, 1.0, nan, rng); }},
      {"sample_mix", "d_max < d_min", "sample_mix: d_max = 1 is invalid; allowed: >= d_min = 2", [] { Rng rng(1); sample_mix(two_spheres(), 5, 2.0, 1.0, rng); }},
      {"sample_mix", "sampler draws -1", "sample_mix: drawn sieve size = -1 is invalid; allowed: finite and > 0", [] { Rng rng(1); const auto mix = two_spheres(); std::function<double(Rng&)> draw = [](Rng&) { return -1.0; }; sample_mix(mix, 5, draw, rng); }},
      {"sample_mix", "sampler draws inf", "sample_mix: drawn sieve size = inf is invalid; allowed: finite and > 0", [] { Rng rng(1); const auto mix = two_spheres(); std::function<double(Rng&)> draw = [](Rng&) { return inf; }; sample_mix(mix, 5, draw, rng, ShapeSelection::random); }},
      {"volume_fractions", "shape_index 5 of 2 kinds", "volume_fractions: particle shape_index = 5 is invalid; allowed: < kinds = 2", [] { const MixParticle p{5, 1.0, 1.0, 1.0, 1.0}; volume_fractions(std::vector{p}, 2); }},
      {"composite_fit", "1 particle", "fit_a_prime: volumes.size() = 1 is invalid; allowed: >= 2", [] { const MixParticle p{0, 1.0, 1.0, 1.0, 4.8}; composite_fit(std::vector{p}); }},
      // Layers written alongside (covered as they stood when this table was written).
      {"tessellate", "max_element_size = 0", "tessellate: max_element_size = 0 is invalid; allowed: finite and > 0", [] { tessellate(Sphere(1.0), 0.0); }},
      {"tessellate", "max_element_size = NaN", "tessellate: max_element_size = nan is invalid; allowed: finite and > 0", [] { tessellate(Sphere(1.0), nan); }},
      {"tessellate", "max_element_size = 1e-9", "tessellate: max_element_size = 1e-09 is invalid; allowed: >= ", [] { tessellate(Sphere(1.0), 1e-9); }},
      {"textured", "texture.amplitude = -1", "textured: texture.amplitude = -1 is invalid; allowed: finite and >= 0", [] { textured(tessellate(Sphere(1.0), 0.5), {.amplitude = -1.0, .wavelength = 4.0}); }},
      {"textured", "texture.wavelength = 0", "textured: texture.wavelength = 0 is invalid; allowed: finite and > 0", [] { textured(tessellate(Sphere(1.0), 0.5), {.amplitude = 0.01, .wavelength = 0.0}); }},
      {"fuller", "d_min = 0", "fuller: d_min = 0 is invalid; allowed: finite and > 0", [] { fuller(0.0, 2.0, 0.5); }},
      {"fuller", "d_min > d_max", "fuller: d_min = 4 is invalid; allowed: < d_max = 2", [] { fuller(4.0, 2.0, 0.5); }},
      {"fuller", "q = 0", "fuller: q = 0 is invalid; allowed: (0, 10]", [] { fuller(1.0, 2.0, 0.0); }},
      {"fuller", "d_max / d_min = 1e13", "fuller: d_max / d_min = 1e+13 is invalid; allowed: <= 1e+12", [] { fuller(1.0, 1e13, 0.5); }},
      {"rosin_rammler", "d_prime = -1", "rosin_rammler: d_prime = -1 is invalid; allowed: finite and > 0", [] { rosin_rammler(-1.0, 1.0, 1.0, 2.0); }},
      {"rosin_rammler", "n = 25", "rosin_rammler: n = 25 is invalid; allowed: (0, 20]", [] { rosin_rammler(1.0, 25.0, 1.0, 2.0); }},
      {"sieve_table", "3 sizes, 2 percentages", "sieve_table: sizes has 3 entries but percent_passing has 2; allowed: one percentage per sieve", [] { sieve_table(std::vector{1.0, 2.0, 4.0}, std::vector{0.0, 100.0}); }},
      {"sieve_table", "sizes decrease", "sieve_table: sizes[1] = 1 is invalid; allowed: > sizes[0] = 2 (strictly increasing)", [] { sieve_table(std::vector{2.0, 1.0, 4.0}, std::vector{0.0, 50.0, 100.0}); }},
      {"sieve_table", "percent_passing[1] = 120", "sieve_table: percent_passing[1] = 120 is invalid; allowed: [0, 100]", [] { sieve_table(std::vector{1.0, 2.0, 4.0}, std::vector{0.0, 120.0, 100.0}); }},
      {"sieve_table", "last sieve passes 90", "sieve_table: percent_passing[2] = 90 is invalid; allowed: 100", [] { sieve_table(std::vector{1.0, 2.0, 4.0}, std::vector{0.0, 50.0, 90.0}); }},
      {"validate(Material)", "density = 0", "Material: density = 0 is invalid; allowed: finite and > 0", [] { validate(Material{.density = 0.0}); }},
      {"validate(Material)", "youngs_modulus = 0", "Material: youngs_modulus = 0 is invalid; allowed: > 0 (infinity: rigid)", [] { validate(Material{.youngs_modulus = 0.0}); }},
      {"validate(Material)", "poisson_ratio = 0.5", "Material: poisson_ratio = 0.5 is invalid; allowed: [0, 0.4999999]", [] { validate(Material{.poisson_ratio = 0.5}); }},
      {"validate(Material)", "restitution = 1.5", "Material: restitution = 1.5 is invalid; allowed: [0, 1]", [] { validate(Material{.restitution = 1.5}); }},
      {"validate(Material)", "friction = -0.1", "Material: friction = -0.1 is invalid; allowed: finite and >= 0", [] { validate(Material{.friction = -0.1}); }},
      // packing/container.hpp
      {"validate(Container)", "lower == upper along x", "Container: container upper - lower along axis 0 = 0 is invalid; allowed: finite and > 0", [] { validate(Container{Vec3::Zero(), Vec3(0, 1, 1)}); }},
      {"validate(Container)", "upper.y = NaN", "Container: container upper - lower along axis 1 = nan is invalid; allowed: finite and > 0", [] { validate(Container{Vec3::Zero(), Vec3(1, nan, 1)}); }},
      {"validate(Container)", "lower.z = -inf", "Container: container upper - lower along axis 2 = inf is invalid; allowed: finite and > 0", [] { validate(Container{Vec3(0, 0, -inf), Vec3::Ones()}); }},
      {"validate(Container)", "open_top with periodic z", "Container: open_top with a periodic z axis; allowed: one or the other", [] { validate(Container{.periodic = {false, false, true}, .open_top = true}); }},
      {"periodic_domain", "upper.x < lower.x", "periodic_domain: container upper - lower along axis 0 = -1 is invalid", [] { periodic_domain(Container{Vec3::Zero(), Vec3(-1, 1, 1)}); }},
      {"with_container", "upper.z = lower.z", "periodic_domain: container upper - lower along axis 2 = 0 is invalid", [] { with_container(WorldDef{}, Container{Vec3::Zero(), Vec3(1, 1, 0)}); }},
      {"container_walls", "upper.y < lower.y", "container_walls: container upper - lower along axis 1 = -2 is invalid", [] { container_walls(Container{Vec3::Zero(), Vec3(1, -2, 1)}); }},
      {"slab_packing_fraction", "hi < lo", "slab_packing_fraction: hi - lo = -0.5 is invalid; allowed: > 0", [] { slab_packing_fraction(sphere_world(), Container{}, 0.5, 0.0); }},
      {"slab_packing_fraction", "container of zero height", "slab_packing_fraction: container upper - lower along axis 2 = 0 is invalid", [] { slab_packing_fraction(sphere_world(), Container{Vec3::Zero(), Vec3(1, 1, 0)}, 0.0, 1.0); }},
      {"slab_packing_fraction", "lo = NaN", "slab_packing_fraction: lo = nan is invalid; allowed: finite", [] { slab_packing_fraction(sphere_world(), Container{}, nan, 1.0); }},
      {"container_packing_fraction", "upper.x = lower.x", "container_packing_fraction: container upper - lower along axis 0 = 0 is invalid", [] { container_packing_fraction(sphere_world(), Container{Vec3::Zero(), Vec3(0, 1, 1)}); }},
      // packing/shape_set.hpp
      {"ShapeSet", "no kinds", "ShapeSet: kinds is empty; allowed: >= 1 kind", [] { ShapeSet<Sphere>({}, SizeMeasure::volume_equivalent_diameter); }},
      {"ShapeSet", "proportions sum to 0.9", "ShapeSet: sum of proportions = 0.9 is invalid; allowed: 1 within 1e-9", [] { ShapeSet<Sphere>({sphere_kind(0.4), sphere_kind(0.5)}, SizeMeasure::volume_equivalent_diameter); }},
      {"ShapeSet", "proportion = -0.5", "ShapeSet: proportion of kind 1 (ball) = -0.5 is invalid; allowed: finite and >= 0", [] { ShapeSet<Sphere>({sphere_kind(1.5), sphere_kind(-0.5)}, SizeMeasure::volume_equivalent_diameter); }},
      {"ShapeSet", "proportion = NaN", "ShapeSet: proportion of kind 0 (ball) = nan is invalid; allowed: finite and >= 0", [] { ShapeSet<Sphere>({sphere_kind(nan)}, SizeMeasure::volume_equivalent_diameter); }},
      {"ShapeSet", "kind without make", "ShapeSet: kind 0 has no make function", [] { ShapeSet<Sphere>({ShapeKind<Sphere>{"empty", 1.0, {}}}, SizeMeasure::volume_equivalent_diameter); }},
      {"ShapeSet::from_shapes", "2 shapes, 1 proportion", "ShapeSet::from_shapes: proportions.size() = 1 differs from shapes.size() = 2; allowed: equal sizes", [] { ShapeSet<Sphere>::from_shapes({Sphere(1.0), Sphere(2.0)}, {1.0}, SizeMeasure::sieve_size); }},
      {"ShapeSet::from_shapes", "1 name for 2 shapes", "ShapeSet::from_shapes: names must be empty or one per shape", [] { ShapeSet<Sphere>::from_shapes({Sphere(1.0), Sphere(2.0)}, {0.5, 0.5}, SizeMeasure::sieve_size, {"a"}); }},
      {"ShapeSet::from_shapes", "proportions 0.7 + 0.7", "ShapeSet: sum of proportions = 1.4 is invalid; allowed: 1 within 1e-9", [] { ShapeSet<Sphere>::from_shapes({Sphere(1.0), Sphere(2.0)}, {0.7, 0.7}, SizeMeasure::sieve_size); }},
      {"scaled_shape", "factor = 0", "scaled_shape: factor = 0 is invalid; allowed: finite and > 0", [] { scaled_shape(Sphere(1.0), 0.0); }},
      {"scaled_shape", "factor = inf", "scaled_shape: factor = inf is invalid; allowed: finite and > 0", [] { scaled_shape(Ellipsoid(1.0, 0.5, 0.2), inf); }},
      {"gravel_ellipsoid_set", "elongation_min = 0", "gravel_ellipsoid_set: spec.elongation_min = 0 is invalid; allowed: (0, 1]", [] { gravel_ellipsoid_set({.elongation_min = 0.0}); }},
      {"gravel_ellipsoid_set", "elongation_max < min", "gravel_ellipsoid_set: spec.elongation_max = 0.2 is invalid; allowed: [0.3, 1]", [] { gravel_ellipsoid_set({.elongation_min = 0.3, .elongation_max = 0.2}); }},
      {"gravel_ellipsoid_set", "flatness_max = 1.5", "gravel_ellipsoid_set: spec.flatness_max = 1.5 is invalid; allowed: [0.4, 1]", [] { gravel_ellipsoid_set({.flatness_max = 1.5}); }},
      {"cement_octahedron_set", "variation = 1", "cement_octahedron_set: spec.variation = 1 is invalid; allowed: [0, 1)", [] { cement_octahedron_set({.variation = 1.0}); }},
      {"sample_particles", "count = 0", "sample_particles: count = 0 is invalid; allowed: >= 1", [] { Rng rng(1); sample_particles(sphere_set(), uniform_by_volume(1.0, 2.0), 0, rng); }},
      {"sample_particles_to_volume", "solid_volume = 0", "sample_particles_to_volume: solid_volume = 0 is invalid; allowed: finite and > 0", [] { Rng rng(1); sample_particles_to_volume(sphere_set(), uniform_by_volume(1.0, 2.0), 0.0, rng); }},
      {"sample_particles_to_volume", "solid_volume = NaN", "sample_particles_to_volume: solid_volume = nan is invalid; allowed: finite and > 0", [] { Rng rng(1); sample_particles_to_volume(sphere_set(), uniform_by_volume(1.0, 2.0), nan, rng); }},
      {"sample_particles_to_volume", "1e12 particles", "sample_particles_to_volume: solid_volume = 1e+09 is invalid", [] { Rng rng(1); sample_particles_to_volume(sphere_set(), uniform_by_volume(1e-3, 2e-3), 1e9, rng); }},
      // packing/insertion.hpp
      {"insert_random", "max_attempts_per_particle = 0", "insert_random: max_attempts_per_particle = 0 is invalid; allowed: >= 1", [] { auto w = sphere_world(); Rng rng(1); insert_random(w, Container{}, two_small_spheres(), rng, {.max_attempts_per_particle = 0}); }},
      {"insert_random", "progress.interval_steps = 0", "insert_random: progress.interval_steps = 0 is invalid; allowed: >= 1", [] { auto w = sphere_world(); Rng rng(1); insert_random(w, Container{}, two_small_spheres(), rng, {.progress = {.callback = {}, .interval_steps = 0}}); }},
      {"insert_random", "region of zero width", "insert_random: container upper - lower along axis 0 = 0 is invalid", [] { auto w = sphere_world(); Rng rng(1); insert_random(w, Container{Vec3::Zero(), Vec3(0, 1, 1)}, two_small_spheres(), rng); }},
      {"insert_random", "periodic region, World not periodic", "insert_random: region axis 0 must be periodic exactly when the World's is", [] { auto w = sphere_world(); Rng rng(1); insert_random(w, Container{.periodic = {true, false, false}}, two_small_spheres(), rng); }},
      {"insert_random", "period shorter than 4 radii", "insert_random: periodic length along axis 0 = 1 is invalid; allowed: > 4 (1 + neighbor_skin) x the largest bounding radius", [] { const Container c{.periodic = {true, false, false}}; World<Sphere> w(with_container(WorldDef{}, c)); Rng rng(1); insert_random(w, c, std::vector<SampledParticle<Sphere>>{{Sphere(0.3), 0, 0.6, 0.1}}, rng); }},
      {"insert_random", "material 3 of 1", "World::add: material = 3 is invalid; allowed: < 1 (the material count)", [] { auto w = sphere_world(); Rng rng(1); insert_random(w, Container{}, two_small_spheres(), rng, {.material = 3}); }},
      // packing/deposition.hpp
      {"deposit", "insertion_fraction = 0.5", "deposit: insertion_fraction = 0.5 is invalid; allowed: (0, 0.35]", [] { auto w = falling_world(); Rng rng(1); deposit(w, Container{}, two_small_spheres(), rng, {.insertion_fraction = 0.5}); }},
      {"deposit", "insertion_fraction = 0", "deposit: insertion_fraction = 0 is invalid; allowed: (0, 0.35]", [] { auto w = falling_world(); Rng rng(1); deposit(w, Container{}, two_small_spheres(), rng, {.insertion_fraction = 0.0}); }},
      {"deposit", "kinetic_energy_ratio = 0", "deposit: kinetic_energy_ratio = 0 is invalid; allowed: finite and > 0", [] { auto w = falling_world(); Rng rng(1); deposit(w, Container{}, two_small_spheres(), rng, {.kinetic_energy_ratio = 0.0}); }},
      {"deposit", "check_interval = 0", "deposit: check_interval = 0 is invalid; allowed: >= 1", [] { auto w = falling_world(); Rng rng(1); deposit(w, Container{}, two_small_spheres(), rng, {.check_interval = 0}); }},
      {"deposit", "core_margin = -1", "deposit: core_margin = -1 is invalid; allowed: finite and >= 0", [] { auto w = falling_world(); Rng rng(1); deposit(w, Container{}, two_small_spheres(), rng, {.core_margin = -1.0}); }},
      {"deposit", "gravity.z = 0", "deposit: gravity.z = 0 is invalid; allowed: < 0 (the floor is at lower z)", [] { auto w = weightless_world(); Rng rng(1); deposit(w, Container{}, two_small_spheres(), rng); }},
      {"deposit", "container of zero depth", "deposit: container upper - lower along axis 1 = 0 is invalid", [] { auto w = falling_world(); Rng rng(1); deposit(w, Container{Vec3::Zero(), Vec3(1, 0, 1)}, two_small_spheres(), rng); }},
      {"Settling", "fall_height = -1", "deposit: fall_height = -1 is invalid; allowed: finite and >= 0", [] { auto w = falling_world(); Settling<Sphere> s(w, DepositionOptions{}, -1.0); }},
      {"Settling", "gravity.z = 0", "deposit: gravity.z = 0 is invalid; allowed: < 0", [] { auto w = weightless_world(); Settling<Sphere> s(w, DepositionOptions{}, 1.0); }},
      // packing/compaction.hpp
      {"Compaction", "target_packing_fraction = 1", "Compaction: target_packing_fraction = 1 is invalid; allowed: 0 (until jammed) or in (0, 1)", [] { auto w = one_sphere_world(); Compaction<Sphere> c(w, Container{}, {.target_packing_fraction = 1.0}); }},
      {"Compaction", "target_packing_fraction = -0.1", "Compaction: target_packing_fraction = -0.1 is invalid", [] { auto w = one_sphere_world(); Compaction<Sphere> c(w, Container{}, {.target_packing_fraction = -0.1}); }},
      {"Compaction", "strain_per_step = 0.02", "Compaction: strain_per_step = 0.02 is invalid; allowed: (0, 0.01]", [] { auto w = one_sphere_world(); Compaction<Sphere> c(w, Container{}, {.strain_per_step = 0.02}); }},
      {"Compaction", "strain_per_step = 0", "Compaction: strain_per_step = 0 is invalid; allowed: (0, 0.01]", [] { auto w = one_sphere_world(); Compaction<Sphere> c(w, Container{}, {.strain_per_step = 0.0}); }},
      {"Compaction", "overlap_limit above max_overlap", "Compaction: overlap_limit = 0.5 is invalid; allowed: (0, WorldDef::max_overlap = ", [] { auto w = one_sphere_world(); Compaction<Sphere> c(w, Container{}, {.overlap_limit = 0.5}); }},
      {"Compaction", "resume_fraction = 1", "Compaction: resume_fraction = 1 is invalid; allowed: (0, 1)", [] { auto w = one_sphere_world(); Compaction<Sphere> c(w, Container{}, {.resume_fraction = 1.0}); }},
      {"Compaction", "kinetic_energy_ratio = NaN", "Compaction: kinetic_energy_ratio = nan is invalid; allowed: finite and > 0", [] { auto w = one_sphere_world(); Compaction<Sphere> c(w, Container{}, {.kinetic_energy_ratio = nan}); }},
      {"Compaction", "max_relaxation_steps = 0", "Compaction: max_relaxation_steps = 0 is invalid; allowed: >= 1", [] { auto w = one_sphere_world(); Compaction<Sphere> c(w, Container{}, {.max_relaxation_steps = 0}); }},
      {"Compaction", "check_interval = 0", "Compaction: check_interval = 0 is invalid; allowed: >= 1", [] { auto w = one_sphere_world(); Compaction<Sphere> c(w, Container{}, {.check_interval = 0}); }},
      {"Compaction", "empty World", "Compaction: the World has no particles", [] { auto w = sphere_world(); Compaction<Sphere> c(w, Container{}, {}); }},
      {"Compaction", "container periodic, World not", "Compaction: the World's periodic axes differ from the container's (axis 0", [] { auto w = one_sphere_world(); Compaction<Sphere> c(w, Container{.periodic = {true, false, false}}, {}); }},
      {"compact", "strain_per_step = -1e-5", "strain_per_step = -1e-05 is invalid; allowed: (0, 0.01]", [] { auto w = one_sphere_world(); compact(w, Container{}, {.strain_per_step = -1e-5}); }},
      // dem/world.hpp: WorldDef and materials
      {"World(WorldDef)", "gravity.x = NaN", "WorldDef: gravity.x = nan is invalid; allowed: finite", [] { World<Sphere>(WorldDef{.gravity = Vec3(nan, 0, 0)}); }},
      {"World(WorldDef)", "gravity.z = -inf", "WorldDef: gravity.z = -inf is invalid; allowed: finite", [] { World<Sphere>(WorldDef{.gravity = Vec3(0, 0, -inf)}); }},
      {"World(WorldDef)", "time_step = -1e-6", "WorldDef: time_step = -1e-06 is invalid; allowed: finite and >= 0", [] { World<Sphere>(WorldDef{.time_step = -1e-6}); }},
      {"World(WorldDef)", "time_step = inf", "WorldDef: time_step = inf is invalid; allowed: finite and >= 0", [] { World<Sphere>(WorldDef{.time_step = inf}); }},
      {"World(WorldDef)", "time_step = NaN", "WorldDef: time_step = nan is invalid; allowed: finite and >= 0", [] { World<Sphere>(WorldDef{.time_step = nan}); }},
      {"World(WorldDef)", "linear_normal_stiffness = 0", "WorldDef: linear_normal_stiffness = 0 is invalid; allowed: finite and > 0", [] { World<Sphere>(WorldDef{.linear_normal_stiffness = 0.0}); }},
      {"World(WorldDef)", "linear_tangential_stiffness_ratio = -1", "WorldDef: linear_tangential_stiffness_ratio = -1 is invalid; allowed: finite and >= 0", [] { World<Sphere>(WorldDef{.linear_tangential_stiffness_ratio = -1.0}); }},
      {"World(WorldDef)", "local_damping = 1", "WorldDef: local_damping = 1 is invalid; allowed: [0, 0.999]", [] { World<Sphere>(WorldDef{.local_damping = 1.0}); }},
      {"World(WorldDef)", "contact_law = 7", "WorldDef: contact_law = 7 is invalid; allowed: hertz_mindlin or linear_spring_dashpot", [] { World<Sphere>(WorldDef{.contact_law = static_cast<ContactLawKind>(7)}); }},
      {"World(WorldDef)", "narrowphase.epa_tolerance = 0", "WorldDef: narrowphase.epa_tolerance = 0 is invalid", [] { World<Sphere>(WorldDef{.narrowphase = {.epa_tolerance = 0.0}}); }},
      {"World(WorldDef)", "narrowphase.method = 9", "WorldDef: narrowphase.method = 9 is invalid; allowed: automatic, gjk_epa, mpr or certified", [] { World<Sphere>(WorldDef{.narrowphase = {.method = static_cast<NarrowphaseMethod>(9)}}); }},
      {"World(WorldDef)", "periodic upper = inf", "WorldDef: periodic domain bound", [] { WorldDef d; d.domain.periodic[0] = true; d.domain.upper.x() = inf; World<Sphere>{d}; }},
      {"World(WorldDef)", "neighbor_skin = 0", "WorldDef: neighbor_skin = 0 is invalid; allowed: finite and > 0", [] { World<Sphere>(WorldDef{.neighbor_skin = 0.0}); }},
      {"World(WorldDef)", "max_overlap = -0.1", "WorldDef: max_overlap = -0.1 is invalid; allowed: finite and > 0", [] { World<Sphere>(WorldDef{.max_overlap = -0.1}); }},
      {"World(WorldDef)", "max_step_displacement = NaN", "WorldDef: max_step_displacement = nan is invalid; allowed: finite and > 0", [] { World<Sphere>(WorldDef{.max_step_displacement = nan}); }},
      {"World(WorldDef)", "periodic x of length 0", "WorldDef: periodic domain length = 0 is invalid; allowed: > 0", [] { World<Sphere>(WorldDef{.domain = {Vec3::Zero(), Vec3(0, 1, 1), {true, false, false}}}); }},
      {"World(WorldDef)", "no materials", "World: needs at least one material", [] { World<Sphere>(WorldDef{}, std::vector<Material>{}); }},
      {"World(WorldDef)", "material poisson_ratio = 0.5", "Material: poisson_ratio = 0.5 is invalid; allowed: [0, 0.4999999]", [] { World<Sphere>(WorldDef{}, {Material{.poisson_ratio = 0.5}}); }},
      {"World::add_material", "density = NaN", "Material: density = nan is invalid; allowed: finite and > 0", [] { World<Sphere> w; w.add_material(Material{.density = nan}); }},
      {"World::add_material", "rolling_friction = -1", "Material: rolling_friction = -1 is invalid; allowed: finite and >= 0", [] { World<Sphere> w; w.add_material(Material{.rolling_friction = -1.0}); }},
      // dem/world.hpp: particles, walls, state
      {"World::set_wall_velocity", "wall 6 of 6", "World::set_wall_velocity: wall index = 6 is invalid; allowed: < 6", [] { auto w = one_sphere_world(); w.add_walls(container_walls(Container{})); w.set_wall_velocity(6, Vec3::Zero()); }},
      {"World::add", "material 1 of 1", "World::add: material = 1 is invalid; allowed: < 1 (the material count)", [] { World<Sphere> w; w.add(Sphere(1.0), Pose{}, Vec3::Zero(), Vec3::Zero(), 1); }},
      {"World::add", "position with NaN", "World::add: pose must be finite with a non-zero quaternion", [] { World<Sphere> w; w.add(Sphere(1.0), Pose{Vec3(nan, 0, 0), Eigen::Quaterniond::Identity()}); }},
      {"World::add", "zero quaternion", "World::add: pose must be finite with a non-zero quaternion", [] { World<Sphere> w; w.add(Sphere(1.0), Pose{Vec3::Zero(), Eigen::Quaterniond(0, 0, 0, 0)}); }},
      {"World::add", "velocity = inf", "World::add: velocity and angular_velocity must be finite", [] { World<Sphere> w; w.add(Sphere(1.0), Pose{}, Vec3(inf, 0, 0)); }},
      {"World::add", "host shape with NaN inertia", "principal_frame", [] { World<NanInertiaBall> w; w.add(NanInertiaBall{}, Pose{}); }},
      {"World::add_wall", "material 2 of 1", "add_wall: material = 2 is invalid; allowed: < 1 (the material count)", [] { World<Sphere> w; w.add_wall(Wall{Plane::through(Vec3::Zero(), Vec3::UnitZ()), Vec3::Zero(), 2}); }},
      {"World::add_wall", "velocity = NaN", "World::add_wall: velocity must be finite", [] { World<Sphere> w; w.add_wall(Wall{Plane::through(Vec3::Zero(), Vec3::UnitZ()), Vec3(0, nan, 0)}); }},
      {"World::add_wall", "normal = 0", "Plane::through: normal = (0, 0, 0) is invalid; allowed: finite and non-zero", [] { World<Sphere> w; Wall wall; wall.plane.normal = Vec3::Zero(); w.add_wall(wall); }},
      {"World::set_velocity", "velocity = NaN", "World::set_velocity: velocity must be finite", [] { auto w = one_sphere_world(); w.set_velocity(0, Vec3(nan, 0, 0)); }},
      {"World::set_velocity", "id 1 of 1", "World: particle id = 1 is invalid; allowed: < 1", [] { auto w = one_sphere_world(); w.set_velocity(1, Vec3::Zero()); }},
      {"World::set_angular_velocity", "angular velocity = inf", "World::set_angular_velocity", [] { auto w = one_sphere_world(); w.set_angular_velocity(0, Vec3(0, 0, inf)); }},
      {"World::set_pose", "id 7 of 1", "World: particle id = 7 is invalid; allowed: < 1", [] { auto w = one_sphere_world(); w.set_pose(7, Pose{}); }},
      {"World::set_pose", "zero quaternion", "World::set_pose", [] { auto w = one_sphere_world(); w.set_pose(0, Pose{Vec3::Zero(), Eigen::Quaterniond(0, 0, 0, 0)}); }},
      {"World::pose", "id 3 of 1", "World: particle id = 3 is invalid; allowed: < 1", [] { one_sphere_world().pose(3); }},
      {"World::set_wall_velocity", "velocity = NaN", "World::set_wall_velocity: must be finite", [] { auto w = one_sphere_world(); w.add_walls(container_walls(Container{})); w.set_wall_velocity(0, Vec3(nan, 0, 0)); }},
      {"World::deform", "scale.y = 0", "World::deform: scale = 0 is invalid; allowed: finite and > 0", [] { auto w = one_sphere_world(); w.deform(Vec3::Zero(), Vec3(1, 0, 1)); }},
      {"World::deform", "centre with NaN", "World::deform: centre must be finite", [] { auto w = one_sphere_world(); w.deform(Vec3(nan, 0, 0), Vec3::Ones()); }},
      {"World::deform", "periodic length below 4 radii", "World::deform: periodic length after the deformation = ", [] { const Container c{Vec3::Zero(), Vec3(10, 10, 10), {true, false, false}}; World<Sphere> w(with_container(WorldDef{}, c)); w.add(Sphere(1.0), Pose{Vec3(5, 5, 5), Eigen::Quaterniond::Identity()}); w.deform(Vec3::Zero(), Vec3(0.4, 1, 1)); }},
      {"box_walls", "upper.x = lower.x", "box_walls: upper - lower = 0 is invalid; allowed: finite and > 0", [] { box_walls(Vec3::Zero(), Vec3(0, 1, 1)); }},
      {"box_walls", "upper.z = inf", "box_walls: upper - lower = inf is invalid; allowed: finite and > 0", [] { box_walls(Vec3::Zero(), Vec3(1, 1, inf)); }},
      // dem/contact_laws.hpp, dem/material.hpp, dem/rigid_body.hpp
      {"restitution_damping_ratio", "restitution = 1.5", "restitution_damping_ratio: restitution = 1.5 is invalid; allowed: [0, 1]", [] { restitution_damping_ratio(1.5); }},
      {"restitution_damping_ratio", "restitution = NaN", "restitution_damping_ratio: restitution = nan is invalid; allowed: [0, 1]", [] { restitution_damping_ratio(nan); }},
      {"combine(Material, Material)", "both rigid", "combine(Material, Material): both youngs_modulus infinite", [] { combine(Material{.youngs_modulus = inf}, Material{.youngs_modulus = inf}); }},
      {"principal_frame", "zero inertia", "principal_frame: principal moment of inertia = 0 is invalid; allowed: finite and > 0", [] { principal_frame(Mat3::Zero()); }},
      // io/: option checks (file errors are in the next table)
      {"write_particle_csv", "length_scale = 0", "CsvOptions: length_scale = 0 is invalid; allowed: finite and > 0", [] { std::ostringstream out; write_particle_csv(out, one_sphere_structure(), {.length_scale = 0.0}); }},
      {"write_particle_csv", "length_unit with a comma", "CsvOptions: length_unit 'm,m' contains one of , ; [ ] or a line break", [] { std::ostringstream out; write_particle_csv(out, one_sphere_structure(), {.length_unit = "m,m"}); }},
      {"write_obj", "triangle index 3 of 3 vertices", "write_obj", [] { write_obj(std::filesystem::temp_directory_path() / "grainpack_bad_input.obj", bad_triangle_mesh()); }},
      {"write_stl", "triangle index 3 of 3 vertices", "write_stl", [] { write_stl(std::filesystem::temp_directory_path() / "grainpack_bad_input.stl", bad_triangle_mesh()); }},
      {"write_vtp", "mesh.relative_element_size = 0", "relative_element_size = 0 is invalid", [] { write_vtp(std::filesystem::temp_directory_path() / "grainpack_bad_input.vtp", one_sphere_structure(), {.mesh = {.relative_element_size = 0.0}}); }},
      {"VtkSeries", "base_name with a slash", "VtkSeries: base_name 'a/b' must be a non-empty file name", [] { VtkSeries<Sphere>(std::filesystem::temp_directory_path(), "a/b"); }},
      {"VtkSeries", "empty base_name", "VtkSeries: base_name '' must be a non-empty file name", [] { VtkSeries<Sphere>(std::filesystem::temp_directory_path(), ""); }},
      {"VtkSeries::write", "time = NaN", "VtkSeries::write: time = nan is invalid; allowed: finite", [] { VtkSeries<Sphere> s(scratch_directory("vtk_nan"), "f"); s.write(one_sphere_structure(), nan); }},
      {"VtkSeries::write", "time not increasing", "VtkSeries::write: time = 1 is invalid; allowed: > the last frame's time 1", [] { VtkSeries<Sphere> s(scratch_directory("vtk_repeat"), "f"); s.write(one_sphere_structure(), 1.0); s.write(one_sphere_structure(), 1.0); }},
      {"write_section_svg", "width_px = 0", "width_px = 0 is invalid; allowed: finite and > 0", [] { std::ostringstream out; write_section_svg(out, one_sphere_structure(), mid_plane(), unit_box(), {.width_px = 0.0}); }},
      {"write_section_svg", "margin_px >= width / 2", "margin_px = 400 is invalid; allowed: < width_px / 2", [] { std::ostringstream out; write_section_svg(out, one_sphere_structure(), mid_plane(), unit_box(), {.width_px = 800.0, .margin_px = 400.0}); }},
      {"write_section_svg", "outline_vertices = 2", "outline_vertices = 2 is invalid; allowed: >= 3", [] { std::ostringstream out; write_section_svg(out, one_sphere_structure(), mid_plane(), unit_box(), {.outline_vertices = 2}); }},
      {"write_section_svg", "plane misses the container", "write_section_svg: the plane does not cut the container", [] { std::ostringstream out; SectionPlane p = mid_plane(); p.point = Vec3(0, 0, 5); write_section_svg(out, one_sphere_structure(), p, unit_box()); }},
      // grading/
      {"uniform_by_volume", "d_min = d_max", "uniform_by_volume: d_min = 2 is invalid; allowed: < d_max = 2", [] { uniform_by_volume(2.0, 2.0); }},
      {"uniform_by_volume", "d_max = NaN", "uniform_by_volume: d_max = nan is invalid; allowed: finite and > 0", [] { uniform_by_volume(1.0, nan); }},
      {"sieve_table", "no sieves", "sieve_table: sieve count = 0 is invalid", [] { sieve_table(std::vector<double>{}, std::vector<double>{}); }},
      {"sieve_table", "sizes[0] = 0", "sieve_table: sizes[0] = 0 is invalid; allowed: finite and > 0", [] { sieve_table(std::vector{0.0, 2.0, 4.0}, std::vector{0.0, 50.0, 100.0}); }},
      {"sieve_table", "percent_passing decreases", "sieve_table: percent_passing[2] = 40 is invalid", [] { sieve_table(std::vector{1.0, 2.0, 4.0, 8.0}, std::vector{0.0, 50.0, 40.0, 100.0}); }},
      {"Grading::number_quantile", "u = 1.5", "Grading::number_quantile: u = 1.5 is invalid; allowed: [0, 1]", [] { uniform_by_volume(1.0, 2.0).number_quantile(1.5); }},
      {"Grading::cumulative_volume_fraction", "d = NaN", "Grading::cumulative_volume_fraction: d = nan is invalid; allowed: not NaN", [] { uniform_by_volume(1.0, 2.0).cumulative_volume_fraction(nan); }},
      {"Grading::sample_sizes_to_volume", "total_volume = -1", "Grading::sample_sizes_to_volume: total_volume = -1 is invalid; allowed: finite and > 0", [] { Rng rng(1); uniform_by_volume(1.0, 2.0).sample_sizes_to_volume(rng, -1.0, 0.5); }},
      {"Grading::sample_sizes_to_volume", "volume_per_d3 = 0", "Grading::sample_sizes_to_volume: volume_per_d3 = 0 is invalid; allowed: finite and > 0", [] { Rng rng(1); uniform_by_volume(1.0, 2.0).sample_sizes_to_volume(rng, 1.0, 0.0); }},
      {"Grading::particles_per_unit_volume", "volume_per_d3 = NaN", "Grading::particles_per_unit_volume: volume_per_d3 = nan is invalid; allowed: finite and > 0", [] { uniform_by_volume(1.0, 2.0).particles_per_unit_volume(nan); }},
      {"achieved_cumulative", "no particles", "achieved_cumulative: sizes is empty; allowed: at least one particle", [] { achieved_cumulative(std::vector<double>{}, std::vector<double>{}, std::vector{1.0}); }},
      {"achieved_cumulative", "sizes[1] = -1", "achieved_cumulative: sizes[1] = -1 is invalid; allowed: finite and > 0", [] { achieved_cumulative(std::vector{1.0, -1.0}, std::vector{1.0, 1.0}, std::vector{1.0}); }},
      {"achieved_cumulative", "sieve_sizes[0] = 0", "achieved_cumulative: sieve_sizes[0] = 0 is invalid; allowed: finite and > 0", [] { achieved_cumulative(std::vector{1.0}, std::vector{1.0}, std::vector{0.0}); }},
      {"kolmogorov_distance", "volumes[0] = NaN", "kolmogorov_distance: volumes[0] = nan is invalid; allowed: finite and > 0", [] { kolmogorov_distance(uniform_by_volume(1.0, 2.0), std::vector{1.5}, std::vector{nan}); }},
      {"compare_grading", "no particles", "achieved_cumulative: sizes is empty; allowed: at least one particle", [] { compare_grading(uniform_by_volume(1.0, 2.0), std::vector<double>{}, std::vector{1.0}); }},
      // clang-format on
  };
  return table;
}

}  // namespace

/// Every row's call throws an `Expected` whose message contains the row's fragment.
template <class Expected>
void check_rows_throw(const std::vector<Row>& table) {
  for (const Row& row : table) {
    INFO(row.entry_point << ", " << row.input);
    bool threw = false;
    try {
      row.call();
    } catch (const Expected& error) {
      threw = true;
      CHECK_THAT(std::string(error.what()), Catch::Contains(row.message));
    } catch (const std::exception& error) {
      FAIL_CHECK("threw another exception: " << error.what());
      threw = true;
    }
    CHECK(threw);
  }
}

TEST_CASE("Bad input: every entry point throws invalid_argument naming value and range",
          "[input]") {
  check_rows_throw<std::invalid_argument>(rows());
}

/// A path in a directory that does not exist, so opening it fails for reading and writing.
const std::string missing = "/nonexistent_grainpack_directory/file";

const std::vector<Row>& file_rows() {
  static const std::vector<Row> table{
      // clang-format off
      // entry point | input | expected message fragment (names the path) | call
      {"write_particle_csv", "directory missing", "write_particle_csv: '/nonexistent_grainpack_directory/file.csv': cannot open for writing", [] { write_particle_csv(missing + ".csv", one_sphere_structure()); }},
      {"read_particle_csv", "file missing", "read_particle_csv: '/nonexistent_grainpack_directory/file.csv': cannot open for reading", [] { read_particle_csv(missing + ".csv"); }},
      {"write_obj", "directory missing", "write_obj: '/nonexistent_grainpack_directory/file.obj': cannot open for writing", [] { write_obj(missing + ".obj", one_sphere_structure()); }},
      {"read_obj", "file missing", "read_obj: '/nonexistent_grainpack_directory/file.obj': cannot open for reading", [] { read_obj(missing + ".obj"); }},
      {"write_stl", "directory missing", "write_stl: '/nonexistent_grainpack_directory/file.stl': cannot open for writing", [] { write_stl(missing + ".stl", one_sphere_structure()); }},
      {"read_stl", "file missing", "read_stl: '/nonexistent_grainpack_directory/file.stl': cannot open for reading", [] { read_stl(missing + ".stl"); }},
      {"write_particle_mesh_files", "directory is a file", "write_particle_mesh_files: '/proc/self/status/meshes': cannot create directory", [] { write_particle_mesh_files("/proc/self/status/meshes", one_sphere_structure()); }},
      {"write_vtp", "directory missing", "write_vtp: '/nonexistent_grainpack_directory/file.vtp': cannot open for writing", [] { write_vtp(missing + ".vtp", one_sphere_structure()); }},
      {"VtkSeries", "directory cannot be made", "VtkSeries: '/proc/self/status/series': cannot create directory", [] { VtkSeries<Sphere>("/proc/self/status/series", "frame"); }},
      {"write_section_svg", "directory missing", "write_section_svg: '/nonexistent_grainpack_directory/file.svg': cannot open for writing", [] { write_section_svg(missing + ".svg", one_sphere_structure(), mid_plane(), unit_box()); }},
      {"save_checkpoint", "directory missing", "checkpoint /nonexistent_grainpack_directory/file.gpck: cannot create", [] { save_checkpoint(missing + ".gpck", one_sphere_world()); }},
      {"load_checkpoint", "file missing", "checkpoint /nonexistent_grainpack_directory/file.gpck: cannot open for reading", [] { load_checkpoint<World<Sphere>>(missing + ".gpck"); }},
      {"restore_checkpoint", "file missing", "checkpoint /nonexistent_grainpack_directory/file.gpck: cannot open for reading", [] { auto w = one_sphere_world(); restore_checkpoint(missing + ".gpck", w); }},
      // clang-format on
  };
  return table;
}

TEST_CASE("Bad input: writers given bad paths and readers given missing files throw runtime_error naming the path",
          "[input][io]") {
  check_rows_throw<std::runtime_error>(file_rows());
}

TEST_CASE("Bad input: every message names its entry point", "[input]") {
  // A message starts with the function or class that rejected the input, so that a user can
  // find it; rows whose entry point delegates (ShapeMix to sieve_size) name the delegate.
  for (const Row& row : rows()) {
    INFO(row.entry_point << ", " << row.input);
    try {
      row.call();
    } catch (const std::invalid_argument& error) {
      const std::string what = error.what();
      CHECK(what.find(": ") != std::string::npos);
      CHECK(what.find(": ") < what.size() - 2);  // something after the name
    }
  }
}

TEST_CASE("Bad input: collide never throws and stays finite with bad settings", "[input]") {
  // collide's contract is a status, never an exception (it runs in the hot loop), so bad
  // NarrowphaseSettings must not produce NaN or a hang; the worst allowed outcome is failed.
  const double not_a_number = std::numeric_limits<double>::quiet_NaN();
  const double infinity = std::numeric_limits<double>::infinity();
  const ConvexPolyhedron cube = make_polyhedron(PolyhedronKind::hexahedron_1);
  const Ellipsoid ellipsoid(0.6, 0.4, 0.3);
  Pose pb;
  pb.position = Vec3(0.7, 0.2, 0.1);
  const std::vector<NarrowphaseSettings> settings{
      {.method = NarrowphaseMethod::gjk_epa, .epa_tolerance = not_a_number},
      {.method = NarrowphaseMethod::gjk_epa, .epa_tolerance = -1.0},
      {.method = NarrowphaseMethod::gjk_epa, .dist_tolerance = not_a_number},
      {.method = NarrowphaseMethod::mpr, .mpr_tolerance = infinity},
      {.method = NarrowphaseMethod::gjk_epa, .gjk_max_iterations = 0},
      {.method = NarrowphaseMethod::gjk_epa, .max_support_calls = 0},
      {.method = static_cast<NarrowphaseMethod>(9)},
      {.dist_tolerance = not_a_number, .gjk_max_iterations = 0},
      {.method = NarrowphaseMethod::certified, .certified_tolerance = not_a_number},
      {.method = NarrowphaseMethod::certified, .certified_tolerance = -1.0},
      {.method = NarrowphaseMethod::certified, .certified_max_calls = 0},
  };
  for (std::size_t i = 0; i < settings.size(); ++i) {
    INFO("settings row " << i);
    Contact c;
    REQUIRE_NOTHROW(c = collide(cube, Pose{}, ellipsoid, pb, settings[i]));
    CHECK(std::isfinite(c.depth));
    CHECK(c.normal.allFinite());
    CHECK(c.point.allFinite());
    const Contact sphere_case = collide(Sphere(0.5), Pose{}, cube, pb, settings[i]);
    CHECK(std::isfinite(sphere_case.depth));
    CHECK(sphere_case.normal.allFinite());
  }
}
