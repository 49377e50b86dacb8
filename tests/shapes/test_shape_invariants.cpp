// SPDX-License-Identifier: GPL-3.0-or-later
// Invariants every shape must meet, checked once over all of them, including a capsule defined
// here (outside the library), which must work with every shape algorithm unchanged.
#include <cmath>
#include <numbers>
#include <tuple>
#include <type_traits>

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "grainpack/analysis/mixture.hpp"
#include "grainpack/analysis/section.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/analysis/sieve_size.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/mass_properties.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"
#include "grainpack/shapes/ray_cast.hpp"
#include "grainpack/shapes/sphere.hpp"

using grainpack::Mat3;
using grainpack::Vec3;

namespace {

// A host code's own shape (tests/support/test_shapes.hpp).
using grainpack_test::Capsule;

template <class S>
S make_shape();
template <>
grainpack::Sphere make_shape() { return grainpack::Sphere(0.7); }
template <>
grainpack::Ellipsoid make_shape() { return grainpack::Ellipsoid(1.0, 0.6, 0.3); }
template <>
grainpack::ConvexPolyhedron make_shape() {
  grainpack::Rng rng(7);
  return grainpack::random_octahedron(rng, 2.0);
}
template <>
Capsule make_shape() { return Capsule{0.8, 0.4}; }

}  // namespace

using AllShapes = std::tuple<grainpack::Sphere, grainpack::Ellipsoid, grainpack::ConvexPolyhedron,
                             Capsule>;

TEMPLATE_LIST_TEST_CASE("Shapes: support is the farthest boundary point", "[shapes][invariants]",
                        AllShapes) {
  STATIC_REQUIRE(grainpack::Shape<TestType>);
  const TestType shape = make_shape<TestType>();
  // Boundary points from the ray cast (an independent use of the support function): none may
  // lie farther along d than support(d).
  grainpack::Rng rng(11);
  std::vector<Vec3> boundary;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 u = grainpack::random_unit_vector(rng);
    boundary.push_back(grainpack::boundary_distance(shape, u) * u);
  }
  for (int i = 0; i < 200; ++i) {
    const Vec3 d = grainpack::random_unit_vector(rng);
    const double h = d.dot(shape.support(d));
    double best = -INFINITY;
    for (const Vec3& p : boundary) best = std::max(best, d.dot(p));
    CHECK(best <= h + 1e-9 * shape.bounding_radius());
    CHECK(best >= h - 0.1 * shape.bounding_radius());  // 2000 samples cover the surface
    CHECK(shape.support(d).norm() <= shape.bounding_radius() * (1.0 + 1e-12));
  }
  CHECK(shape.support(Vec3::Zero()).allFinite());
}

TEMPLATE_LIST_TEST_CASE("Shapes: volume and area agree with a fine surface mesh",
                        "[shapes][invariants]", AllShapes) {
  const TestType shape = make_shape<TestType>();
  const auto mesh = grainpack::tessellate(shape, shape.bounding_radius() / 24.0);
  // Inscribed mesh, second-order error: about 1e-3 at R/24 for these aspect ratios.
  CHECK(grainpack::enclosed_volume(mesh) == Approx(shape.volume()).epsilon(5e-3));
  CHECK(grainpack::area(mesh) == Approx(shape.surface_area()).epsilon(5e-3));
}

TEMPLATE_LIST_TEST_CASE("Shapes: inertia is symmetric positive definite and physical",
                        "[shapes][invariants]", AllShapes) {
  const TestType shape = make_shape<TestType>();
  const Mat3 inertia = shape.unit_density_inertia();
  CHECK((inertia - inertia.transpose()).norm() <= 1e-12 * inertia.norm());
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(inertia);
  const Vec3 moments = solver.eigenvalues();
  CHECK(moments.minCoeff() > 0.0);
  // Principal moments obey the triangle inequality I1 + I2 >= I3 of any real body.
  CHECK(moments(0) + moments(1) >= moments(2) * (1.0 - 1e-12));
  // No body of volume V has a smaller polar moment than the sphere of that volume.
  const double radius = std::cbrt(3.0 * shape.volume() / (4.0 * std::numbers::pi));
  CHECK(moments.sum() >= 3.0 * 0.4 * shape.volume() * radius * radius * (1.0 - 1e-12));
  CHECK(grainpack::mass_properties(shape, 2650.0).mass == Approx(2650.0 * shape.volume()));
}

TEMPLATE_LIST_TEST_CASE("Shapes: every analysis works unchanged, with physical values",
                        "[shapes][invariants]", AllShapes) {
  const TestType shape = make_shape<TestType>();
  // Isoperimetric inequality: sphericity <= 1, equality only for the sphere.
  CHECK(grainpack::sphericity(shape) <= 1.0 + 1e-12);
  const auto dims = grainpack::principal_dimensions(shape);
  CHECK(dims.length >= dims.width);
  CHECK(dims.width >= dims.thickness);
  CHECK(grainpack::elongation(shape) <= 1.0);
  // Passing along the principal length with the square on the other two axes is one candidate
  // orientation, so the sieve size is at most the principal width.
  const double sieve = grainpack::sieve_size(shape);
  CHECK(sieve > 0.0);
  CHECK(sieve <= dims.width * (1.0 + 1e-9));
  const grainpack::SectionPlane plane{Vec3::Zero(), Vec3(0.3, -0.2, 1.0)};
  const auto cut = grainpack::section(shape, grainpack::Pose{}, plane);
  REQUIRE(cut.has_value());
  CHECK(cut->area > 0.0);
  CHECK(cut->area <= std::numbers::pi * shape.bounding_radius() * shape.bounding_radius());
  const grainpack::ShapeMix<TestType> mix({shape}, {1.0});
  grainpack::Rng rng(3);
  const auto particles = grainpack::sample_mix(mix, 50, 1.0, 2.0, rng);
  CHECK(grainpack::composite_fit(particles).a_prime == Approx(grainpack::a_prime(shape)));
}

TEMPLATE_LIST_TEST_CASE("Shapes: two copies in contact give a consistent narrowphase answer",
                        "[shapes][invariants][contact]", AllShapes) {
  const TestType shape = make_shape<TestType>();
  const double reach = shape.support(Vec3::UnitX()).x() - shape.support(-Vec3::UnitX()).x();
  grainpack::Pose a, b;
  b.position = Vec3(0.9 * reach, 0.0, 0.0);  // overlapping along x by about 10% of the width
  const auto contact = grainpack::collide(shape, a, shape, b);
  REQUIRE(contact.status == grainpack::ContactStatus::overlap);
  // These shapes are centrally symmetric, so the exact depth is min_n 2h(n) - t.n, which the
  // x axis bounds by 0.1 w. Exact paths (sphere, ellipsoid, polytope) are tight to 1e-9; the
  // capsule takes libccd's EPA, whose polytope on a curved surface stops near 1e-6 of the size
  // (measured here: 1.2e-6 relative depth, normal 0.09 degrees off).
  const double accuracy = std::is_same_v<TestType, Capsule> ? 1e-5 : 1e-9;
  CHECK(contact.depth > 0.0);
  CHECK(contact.depth <= 0.1 * reach * (1.0 + 1e-9));
  CHECK(contact.normal.norm() == Approx(1.0));
  CHECK(contact.normal.x() > 0.0);  // from A towards B
  b.position += contact.normal * (contact.depth + accuracy * reach);
  CHECK(grainpack::collide(shape, a, shape, b).status == grainpack::ContactStatus::separated);
}
