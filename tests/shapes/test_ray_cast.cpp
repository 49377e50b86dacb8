// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/ray_cast.hpp"
#include "grainpack/shapes/sphere.hpp"

using grainpack::boundary_distance;
using grainpack::boundary_hit;
using grainpack::Rng;
using grainpack::Vec3;

namespace {

// Host shapes written here, with nothing but a support function: the ray cast must work on any
// SupportMap. Each has a closed-form radial function rho(u) to check against.

/// x^2/a^2 + y^2/b^2 + z^2/c^2 <= 1: rho(u) = 1 / |A^-1 u|, normal along A^-2 x.
struct LocalEllipsoid {
  Vec3 axes;
  Vec3 support(const Vec3& d) const {
    const double scale = d.cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) return Vec3::Zero();
    Vec3 ad = axes.cwiseProduct(d / scale);  // A d, rescaled twice so nothing underflows
    ad /= ad.cwiseAbs().maxCoeff();
    return axes.cwiseProduct(ad) / ad.norm();
  }
  double rho(const Vec3& u) const { return 1.0 / u.cwiseQuotient(axes).norm(); }
  Vec3 normal(const Vec3& x) const {
    return x.cwiseQuotient(axes.cwiseProduct(axes)).normalized();
  }
};

/// |x| <= h_x, |y| <= h_y, |z| <= h_z: rho(u) = min_i h_i / |u_i|.
struct RadialBox {
  Vec3 half;
  Vec3 support(const Vec3& d) const {
    return {d.x() >= 0 ? half.x() : -half.x(), d.y() >= 0 ? half.y() : -half.y(),
            d.z() >= 0 ? half.z() : -half.z()};
  }
  double rho(const Vec3& u) const {
    double r = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      if (u[i] != 0.0) r = std::min(r, half[i] / std::abs(u[i]));
    }
    return r;
  }
};

/// |x| + |y| + |z| <= 1: rho(u) = 1 / (|u_x| + |u_y| + |u_z|).
struct LocalOctahedron {
  Vec3 support(const Vec3& d) const {
    int axis = 0;
    d.cwiseAbs().maxCoeff(&axis);
    Vec3 p = Vec3::Zero();
    p[axis] = d[axis] >= 0.0 ? 1.0 : -1.0;
    return p;
  }
  double rho(const Vec3& u) const { return 1.0 / u.cwiseAbs().sum(); }
};

/// A segment of half-length `half` along z inflated by `radius`: curved and flat (ruled) at
/// once, so h has a kink at every normal of its side. rho solves |t u - clamp(t u_z)| = r.
struct LocalCapsule {
  double half;
  double radius;
  Vec3 support(const Vec3& d) const {
    const double scale = d.cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) return Vec3::Zero();
    return Vec3(0, 0, d.z() >= 0.0 ? half : -half) + radius * (d / scale).normalized();
  }
  double rho(const Vec3& u) const {
    const double across = std::hypot(u.x(), u.y());
    if (across > 0.0 && std::abs(radius / across * u.z()) <= half) return radius / across;
    const double cap = u.z() > 0.0 ? half : -half;  // hits a hemisphere centred at (0, 0, cap)
    const double b = u.z() * cap;
    return b + std::sqrt(b * b - cap * cap + radius * radius);
  }
};

/// A ball whose centre is not the origin, to test the interior precondition.
struct OffsetBall {
  Vec3 centre;
  double radius;
  Vec3 support(const Vec3& d) const {
    const double scale = d.cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) return centre;
    return centre + radius * (d / scale).normalized();
  }
};

/// A broken host support map.
struct NanSupport {
  Vec3 support(const Vec3&) const { return Vec3::Constant(std::nan("")); }
};

/// Random unit directions, plus the hard ones: axes, face diagonals, body diagonals, and
/// directions within 1e-9 of a coordinate plane (grazing rims of flat shapes, box edges).
std::vector<Vec3> test_directions(int random_count) {
  Rng rng(20150692768ULL);
  std::vector<Vec3> directions;
  for (int i = 0; i < random_count; ++i) {
    const Vec3 u = grainpack::random_unit_vector(rng);
    directions.push_back(u);
    directions.push_back(Vec3(u.x(), u.y(), 1e-9 * u.z()).normalized());
    directions.push_back(Vec3(1e-9 * u.x(), u.y(), u.z()).normalized());
  }
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x != 0 || y != 0 || z != 0) directions.push_back(Vec3(x, y, z).normalized());
  return directions;
}

template <class S>
double worst_relative_error(const S& shape, const std::vector<Vec3>& directions) {
  double worst = 0.0;
  for (const Vec3& u : directions) {
    const double t = boundary_distance(shape, u);
    REQUIRE(std::isfinite(t));
    worst = std::max(worst, std::abs(t / shape.rho(u) - 1.0));
  }
  return worst;
}

}  // namespace

// Tolerance 1e-12 relative throughout: the distance is a ratio of dot products of O(1)
// vectors, so rounding alone leaves ~1e-15; 1e-12 is the accuracy boundary_hit promises.

TEST_CASE("Ray cast: a sphere's boundary is at its radius, normal along the ray", "[shapes]") {
  const grainpack::Sphere sphere(2.5);
  for (const Vec3& u : test_directions(200)) {
    const auto hit = boundary_hit(sphere, u);
    CHECK(hit.distance == Approx(2.5).epsilon(1e-13));
    CHECK(hit.normal.dot(u) == Approx(1.0).epsilon(1e-12));
    CHECK((hit.point - hit.distance * u).norm() <= 1e-15 * hit.distance);
  }
}

TEST_CASE("Ray cast: ellipsoids match rho = 1/|A^-1 u| up to axis ratio 1e-3", "[shapes]") {
  const auto directions = test_directions(400);
  for (const Vec3& axes : {Vec3(1, 0.6, 0.3), Vec3(1, 0.1, 0.01), Vec3(1, 1, 1e-3),
                           Vec3(1, 1e-3, 1e-3), Vec3(1e-3, 1, 1e-3), Vec3(3e-6, 2e-6, 1e-6)}) {
    INFO("semi-axes " << axes.transpose());
    const LocalEllipsoid ellipsoid{axes};
    CHECK(worst_relative_error(ellipsoid, directions) <= 1e-12);
  }
}

TEST_CASE("Ray cast: the normal of a smooth shape is the analytic normal", "[shapes]") {
  // The normal comes from the minimising direction, accurate to ~1e-8 (the distance is
  // stationary there, so it is far more accurate than the normal); 1e-6 leaves margin.
  const LocalEllipsoid ellipsoid{Vec3(1, 0.6, 0.3)};
  for (const Vec3& u : test_directions(100)) {
    const auto hit = boundary_hit(ellipsoid, u);
    CHECK((hit.normal - ellipsoid.normal(hit.point)).norm() <= 1e-6);
  }
}

TEST_CASE("Ray cast: boxes, octahedron and capsule are exact on faces, edges and vertices",
          "[shapes]") {
  const auto directions = test_directions(400);
  for (const Vec3& half : {Vec3(1, 1, 1), Vec3(1, 2, 3), Vec3(1, 1, 1e-3)}) {
    INFO("box half-sides " << half.transpose());
    CHECK(worst_relative_error(RadialBox{half}, directions) <= 1e-12);
  }
  CHECK(worst_relative_error(LocalOctahedron{}, directions) <= 1e-12);
  CHECK(worst_relative_error(LocalCapsule{0.8, 0.5}, directions) <= 1e-12);

  // Faces hit at their centres, edges at their midpoints, vertices exactly.
  const RadialBox cube{Vec3(1, 1, 1)};
  CHECK(boundary_distance(cube, Vec3(1, 0, 0)) == Approx(1.0).epsilon(1e-15));
  CHECK(boundary_distance(cube, Vec3(1, 1, 0).normalized()) ==
        Approx(std::sqrt(2.0)).epsilon(1e-14));
  CHECK(boundary_distance(cube, Vec3(-1, 1, -1).normalized()) ==
        Approx(std::sqrt(3.0)).epsilon(1e-14));
  CHECK(boundary_distance(LocalOctahedron{}, Vec3(0, 0, -1)) == Approx(1.0).epsilon(1e-15));
  CHECK(boundary_distance(LocalOctahedron{}, Vec3(1, 1, 1).normalized()) ==
        Approx(1.0 / std::sqrt(3.0)).epsilon(1e-14));

  // A face hit reports the face normal.
  const auto hit = boundary_hit(RadialBox{Vec3(1, 2, 3)}, Vec3(0.1, 0.2, 1).normalized());
  CHECK((hit.normal - Vec3(0, 0, 1)).norm() <= 1e-12);
}

TEST_CASE("Ray cast: the library's Ellipsoid and polyhedra match independent values",
          "[shapes]") {
  const auto directions = test_directions(200);
  const grainpack::Ellipsoid ellipsoid(1.0, 0.6, 0.3);
  const LocalEllipsoid reference{Vec3(1.0, 0.6, 0.3)};
  for (const Vec3& u : directions) {
    CHECK(boundary_distance(ellipsoid, u) == Approx(reference.rho(u)).epsilon(1e-12));
  }
  // A polytope's radial function from its planes: min over faces with n.u > 0 of
  // (n . v_face) / (n . u).
  for (const auto kind : grainpack::all_polyhedron_kinds) {
    const auto solid = grainpack::make_polyhedron(kind, 1.3);
    double worst = 0.0;
    for (const Vec3& u : directions) {
      double rho = std::numeric_limits<double>::infinity();
      for (std::size_t f = 0; f < solid.faces().size(); ++f) {
        const Vec3 n = solid.face_normals()[f];
        if (n.dot(u) > 0.0) {
          rho = std::min(rho, n.dot(solid.vertices()[solid.faces()[f][0]]) / n.dot(u));
        }
      }
      worst = std::max(worst, std::abs(boundary_distance(solid, u) / rho - 1.0));
    }
    INFO("polyhedron " << static_cast<int>(kind));
    CHECK(worst <= 1e-12);
  }
}

TEST_CASE("Ray cast: the direction is normalised whatever its length", "[shapes]") {
  const LocalEllipsoid ellipsoid{Vec3(1, 0.6, 0.3)};
  const Vec3 u = Vec3(0.3, -0.5, 0.8).normalized();
  const double t = boundary_distance(ellipsoid, u);
  CHECK(boundary_distance(ellipsoid, 1e-200 * u) == Approx(t).epsilon(1e-14));
  CHECK(boundary_distance(ellipsoid, 1e200 * u) == Approx(t).epsilon(1e-14));
}

TEST_CASE("Ray cast: rejects bad directions, exterior origins and broken supports",
          "[shapes][input]") {
  const grainpack::Sphere sphere(1.0);
  CHECK_THROWS_WITH(boundary_distance(sphere, Vec3::Zero()), Catch::Contains("direction"));
  CHECK_THROWS_AS(boundary_distance(sphere, Vec3(std::nan(""), 0, 1)), std::invalid_argument);
  CHECK_THROWS_AS(boundary_distance(sphere, Vec3(INFINITY, 0, 1)), std::invalid_argument);
  // Origin outside the ball: some rays miss it, all must be refused rather than answered.
  const OffsetBall outside{Vec3(3, 0, 0), 1.0};
  CHECK_THROWS_WITH(boundary_distance(outside, Vec3(-1, 0, 0)), Catch::Contains("interior"));
  CHECK_THROWS_WITH(boundary_distance(outside, Vec3(1, 0, 0)), Catch::Contains("interior"));
  // Origin on the boundary.
  const OffsetBall touching{Vec3(1, 0, 0), 1.0};
  CHECK_THROWS_AS(boundary_distance(touching, Vec3(-1, 0, 0)), std::invalid_argument);
  CHECK_THROWS_WITH(boundary_distance(NanSupport{}, Vec3(1, 0, 0)), Catch::Contains("finite"));
  // An off-centre ball that still holds the origin is fine: rho solves |t u - c| = r.
  const OffsetBall inside{Vec3(0.5, 0.2, 0), 1.0};
  const Vec3 u = Vec3(1, 1, 1).normalized();
  const double b = u.dot(inside.centre);
  const double exact = b + std::sqrt(b * b - inside.centre.squaredNorm() + 1.0);
  CHECK(boundary_distance(inside, u) == Approx(exact).epsilon(1e-12));
}
