// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/sphere.hpp"
#include "support/test_shapes.hpp"

using grainpack::Mat3;
using grainpack::Vec3;

namespace {

// A host code's own shape, written outside include/ (tests/support/test_shapes.hpp).
using grainpack_test::Box;
static_assert(grainpack::Shape<Box>);

using grainpack_test::Rotated;
using grainpack_test::some_rotation;

}  // namespace

TEST_CASE("Shape indices: a' and sphericity of a sphere and a cube", "[analysis]") {
  // Paper Eq. (1) and Table 2: sphere a' 4.84 (C = 4.836), cube a' 6.00 = 6 / 1^(2/3).
  CHECK(grainpack::sphere_a_prime == Approx(4.835975862049).epsilon(1e-12));
  CHECK(grainpack::a_prime(grainpack::Sphere(0.3)) == Approx(grainpack::sphere_a_prime));
  CHECK(grainpack::sphericity(grainpack::Sphere(7.0)) == Approx(1.0).epsilon(1e-14));
  CHECK(grainpack::a_prime(Box{Vec3(0.5, 0.5, 0.5)}) == Approx(6.0).epsilon(1e-14));
}

TEST_CASE("Shape indices: equivalent diameters", "[analysis]") {
  const grainpack::Sphere sphere(1.25);
  CHECK(grainpack::volume_equivalent_diameter(sphere) == Approx(2.5).epsilon(1e-14));
  CHECK(grainpack::surface_equivalent_diameter(sphere) == Approx(2.5).epsilon(1e-14));
  // Cube of side L: d_V = (6/pi)^(1/3) L, d_S = (6/pi)^(1/2) L; d_S > d_V for any non-sphere.
  const Box cube{Vec3(1.0, 1.0, 1.0)};
  CHECK(grainpack::volume_equivalent_diameter(cube) ==
        Approx(2.0 * std::cbrt(6.0 / std::numbers::pi)).epsilon(1e-14));
  CHECK(grainpack::surface_equivalent_diameter(cube) ==
        Approx(2.0 * std::sqrt(6.0 / std::numbers::pi)).epsilon(1e-14));
}

TEST_CASE("Shape indices: caliper width, with its input checks", "[analysis]") {
  const Box box{Vec3(3.0, 2.0, 1.0)};
  CHECK(grainpack::caliper_width(box, Vec3(0, 5, 0)) == Approx(4.0).epsilon(1e-15));
  // Along a diagonal u the width of a box is sum_k 2 half_k |u_k|.
  const Vec3 u = Vec3(1, 1, 1).normalized();
  CHECK(grainpack::caliper_width(box, Vec3(1, 1, 1)) == Approx(12.0 / std::sqrt(3.0)));
  CHECK(grainpack::caliper_width(box, 1e-300 * u) == Approx(12.0 / std::sqrt(3.0)));
  CHECK(grainpack::caliper_width(box, 1e300 * u) == Approx(12.0 / std::sqrt(3.0)));
  CHECK_THROWS_WITH(grainpack::caliper_width(box, Vec3::Zero()), Catch::Contains("direction"));
  CHECK_THROWS_AS(grainpack::caliper_width(box, Vec3(NAN, 0, 0)), std::invalid_argument);
}

TEST_CASE("Shape indices: principal dimensions of a box are its sides", "[analysis]") {
  const Box box{Vec3(0.5, 2.0, 1.0)};  // sides 1, 4, 2
  const auto d = grainpack::principal_dimensions(box);
  CHECK(d.length == Approx(4.0).epsilon(1e-14));
  CHECK(d.width == Approx(2.0).epsilon(1e-14));
  CHECK(d.thickness == Approx(1.0).epsilon(1e-14));
  CHECK(std::abs(d.axes.col(0).dot(Vec3::UnitY())) == Approx(1.0));
  CHECK(std::abs(d.axes.col(2).dot(Vec3::UnitX())) == Approx(1.0));
  CHECK(d.axes.determinant() == Approx(1.0));
  CHECK(grainpack::elongation(box) == Approx(0.5));
  CHECK(grainpack::flatness(box) == Approx(0.5));

  // Rotating the body rotates the axes and keeps the dimensions.
  const Mat3 r = some_rotation();
  const Rotated<Box> turned{box, r};
  const auto t = grainpack::principal_dimensions(turned);
  CHECK(t.length == Approx(4.0).epsilon(1e-12));
  CHECK(t.width == Approx(2.0).epsilon(1e-12));
  CHECK(t.thickness == Approx(1.0).epsilon(1e-12));
  CHECK(std::abs(t.axes.col(0).dot(r * Vec3::UnitY())) == Approx(1.0).epsilon(1e-12));
  CHECK(std::abs(t.axes.col(1).dot(r * Vec3::UnitZ())) == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("Shape indices: an ellipsoid's principal dimensions are 2a, 2b, 2c", "[analysis]") {
  // He et al. (2015), section 2: a >= b >= c are the principal semi-axes; elongation b/a,
  // flatness c/b. Semi-axes given out of order and the body rotated: both must not matter.
  const grainpack::Ellipsoid ellipsoid(0.7, 3.0, 1.6);
  const auto d = grainpack::principal_dimensions(ellipsoid);
  CHECK(d.length == Approx(6.0).epsilon(1e-13));
  CHECK(d.width == Approx(3.2).epsilon(1e-13));
  CHECK(d.thickness == Approx(1.4).epsilon(1e-13));
  CHECK(grainpack::elongation(ellipsoid) == Approx(1.6 / 3.0).epsilon(1e-13));
  CHECK(grainpack::flatness(ellipsoid) == Approx(0.7 / 1.6).epsilon(1e-13));

  const Rotated<grainpack::Ellipsoid> turned{ellipsoid, some_rotation()};
  const auto t = grainpack::principal_dimensions(turned);
  CHECK(t.length == Approx(6.0).epsilon(1e-12));
  CHECK(t.width == Approx(3.2).epsilon(1e-12));
  CHECK(t.thickness == Approx(1.4).epsilon(1e-12));

  const auto e = grainpack::Ellipsoid::from_elongation_flatness(2.0, 0.4, 0.6);
  CHECK(grainpack::elongation(e) == Approx(0.4).epsilon(1e-13));
  CHECK(grainpack::flatness(e) == Approx(0.6).epsilon(1e-13));
}

TEST_CASE("Shape indices: a sphere's principal dimensions are its diameter", "[analysis]") {
  const auto d = grainpack::principal_dimensions(grainpack::Sphere(0.25));
  CHECK(d.length == Approx(0.5).epsilon(1e-15));
  CHECK(d.thickness == Approx(0.5).epsilon(1e-15));
  CHECK((d.axes.transpose() * d.axes - Mat3::Identity()).norm() < 1e-12);
}
