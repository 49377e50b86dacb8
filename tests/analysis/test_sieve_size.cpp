// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "grainpack/analysis/sieve_size.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"
#include "support/test_shapes.hpp"

using grainpack::Mat3;
using grainpack::Vec3;

namespace {

// A host code's own shape, written outside include/ (tests/support/test_shapes.hpp).
using grainpack_test::Box;

// The convex hull of a few points, known only by its support mapping.
struct PointHull {
  std::vector<Vec3> points;
  Vec3 support(const Vec3& d) const {
    return *std::max_element(points.begin(), points.end(),
                             [&](const Vec3& p, const Vec3& q) { return p.dot(d) < q.dot(d); });
  }
};
static_assert(grainpack::SupportMap<PointHull> && !grainpack::Shape<PointHull>);

using grainpack_test::Rotated;
using grainpack_test::some_rotation;

double aperture(const auto& shape, const Vec3& e1, const Vec3& e2) {
  return std::max(grainpack::caliper_width(shape, e1), grainpack::caliper_width(shape, e2));
}

Mat3 frame_of(const Vec3& n, double theta) {
  Vec3 t1 = n.unitOrthogonal();
  const Vec3 t2 = n.cross(t1);
  Mat3 f;
  f.col(0) = std::cos(theta) * t1 + std::sin(theta) * t2;
  f.col(1) = n.cross(Vec3(f.col(0)));
  f.col(2) = n;
  return f;
}

// Independent of the library's search: an exhaustive grid of frames (Fibonacci hemisphere x
// in-plane angles), then exhaustive 7^3 grids of rotation vectors, zooming in (by 0.6 a round)
// around the best 16 grid frames. An upper bound on the sieve size; with these settings it
// meets a far heavier run of the library's search to 2e-10 on the nine Table 2 solids.
template <class S>
double dense_sieve_size(const S& shape) {
  constexpr int directions = 2000, angles = 36, keep = 16, half_grid = 3;
  struct Candidate {
    Mat3 frame;
    double value;
  };
  std::vector<Candidate> grid;
  for (int i = 0; i < directions; ++i) {
    const double z = (i + 0.5) / directions;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
    const Vec3 n(r * std::cos(phi), r * std::sin(phi), z);
    Candidate best{Mat3::Identity(), INFINITY};
    for (int j = 0; j < angles; ++j) {
      const Mat3 f = frame_of(n, 0.5 * std::numbers::pi * j / angles);
      const double v = aperture(shape, f.col(0), f.col(1));
      if (v < best.value) best = {f, v};
    }
    grid.push_back(best);
  }
  std::partial_sort(grid.begin(), grid.begin() + keep, grid.end(),
                    [](const Candidate& a, const Candidate& b) { return a.value < b.value; });
  double overall = INFINITY;
  for (int k = 0; k < keep; ++k) {
    Candidate c = grid[k];
    for (double h = 0.08; h > 1e-9; h *= 0.6) {
      Candidate next = c;
      for (int a = -half_grid; a <= half_grid; ++a) {
        for (int b = -half_grid; b <= half_grid; ++b) {
          for (int e = -half_grid; e <= half_grid; ++e) {
            const Vec3 w = Vec3(a, b, e) * (h / half_grid);
            const Mat3 f = w.norm() > 0
                               ? Mat3(c.frame * Eigen::AngleAxisd(w.norm(), w.normalized()))
                               : c.frame;
            const double v = aperture(shape, f.col(0), f.col(1));
            if (v < next.value) next = {f, v};
          }
        }
      }
      c = next;
    }
    overall = std::min(overall, c.value);
  }
  return overall;
}

PointHull regular_tetrahedron() {  // edge 2 sqrt(2)
  return {{Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)}};
}
PointHull regular_octahedron() {  // vertices at distance 1, edge sqrt(2)
  return {{Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1),
           Vec3(0, 0, -1)}};
}

}  // namespace

// The search stops within about relative_tolerance (default 1e-6) of a local minimum; the
// analytic optima below are met to 2e-6 relative.
constexpr double accuracy = 2e-6;

TEST_CASE("Sieve size: sphere passes at its diameter", "[analysis][sieve]") {
  CHECK(grainpack::sieve_size(grainpack::Sphere(1.5)) == Approx(3.0).epsilon(1e-12));
}

TEST_CASE("Sieve size: cube of side L passes at L", "[analysis][sieve]") {
  // Lower bound: the projection of a cube along unit n has area L^2 (|n_x| + |n_y| + |n_z|)
  // >= L^2, and must fit in an s x s square, so s >= L; the face-on projection attains it.
  const Box cube{Vec3(0.5, 0.5, 0.5)};
  const auto result = grainpack::sieve_size_search(cube);
  CHECK(result.sieve_size == Approx(1.0).epsilon(accuracy));
  CHECK(result.passing_direction.cwiseAbs().maxCoeff() == Approx(1.0).epsilon(1e-3));
  CHECK(grainpack::sieve_size(Rotated<Box>{cube, some_rotation()}) ==
        Approx(1.0).epsilon(accuracy));
}

TEST_CASE("Sieve size: box a >= b >= c passes at min(b, (b + c) / sqrt 2)", "[analysis][sieve]") {
  // Along a the projection is the b x c rectangle. A square at angle t to it must be at least
  // max(b cos t + c sin t, b sin t + c cos t) wide; on [0, pi/4] the first term is the larger,
  // and it is concave in t, so the minimum is at an end: b (t = 0) or (b + c)/sqrt 2 (t = 45
  // degrees, better when c < (sqrt 2 - 1) b). Tilted passing directions do no better: checked
  // against the dense search below.
  struct Case {
    double a, b, c;
  };
  for (const Case k : {Case{3, 2, 1}, Case{3, 2, 0.5}, Case{4, 1, 0.1}, Case{2, 2, 0.2},
                       Case{5, 1, 1}, Case{1.1, 1, 0.9}}) {
    const Box box{0.5 * Vec3(k.a, k.b, k.c)};
    const double expected = std::min(k.b, (k.b + k.c) / std::sqrt(2.0));
    const auto result = grainpack::sieve_size_search(box);
    INFO("box " << k.a << " x " << k.b << " x " << k.c);
    CHECK(result.sieve_size == Approx(expected).epsilon(accuracy));
    CHECK(std::abs(result.passing_direction.x()) == Approx(1.0).epsilon(1e-4));
  }
  const Box thin{0.5 * Vec3(3, 2, 0.5)};
  CHECK(dense_sieve_size(thin) == Approx(2.5 / std::sqrt(2.0)).epsilon(1e-7));
}

TEST_CASE("Sieve size: ellipsoid a >= b >= c passes at sqrt(2 (b^2 + c^2))", "[analysis][sieve]") {
  // Global optimum, derived: w(e) = 2 sqrt(e' A^2 e) with A = diag(a, b, c), and
  // max(w1, w2)^2 >= (w1^2 + w2^2) / 2 = 2 (tr A^2 - n' A^2 n) >= 2 (b^2 + c^2), with equality
  // for n along a and the square at 45 degrees to the b and c axes of the ellipse.
  struct Case {
    double a, b, c;
  };
  for (const Case k : {Case{3, 2, 1}, Case{3, 1, 0.2}, Case{1.2, 1.1, 1.0}, Case{3, 1, 1},
                       Case{2, 2, 0.5}}) {
    const grainpack::Ellipsoid ellipsoid(k.c, k.a, k.b);  // axes deliberately out of order
    const double expected = std::sqrt(2.0 * (k.b * k.b + k.c * k.c));
    INFO("ellipsoid " << k.a << ", " << k.b << ", " << k.c);
    CHECK(grainpack::sieve_size(ellipsoid) == Approx(expected).epsilon(accuracy));
    CHECK(grainpack::sieve_size(Rotated<grainpack::Ellipsoid>{ellipsoid, some_rotation()}) ==
          Approx(expected).epsilon(accuracy));
  }
  CHECK(dense_sieve_size(grainpack::Ellipsoid(3.0, 2.0, 1.0)) ==
        Approx(std::sqrt(10.0)).epsilon(1e-7));
}

TEST_CASE("Sieve size: regular tetrahedron passes at edge / sqrt 2", "[analysis][sieve]") {
  // Seen along the line joining the midpoints of two opposite edges, a regular tetrahedron of
  // edge l projects onto a square of side l / sqrt 2 (the two edges are its diagonals). The
  // dense search confirms that no orientation does better.
  const PointHull tetrahedron = regular_tetrahedron();
  const double expected = 2.0 * std::sqrt(2.0) / std::sqrt(2.0);
  CHECK(aperture(tetrahedron, Vec3::UnitY(), Vec3::UnitZ()) == Approx(expected).epsilon(1e-15));
  CHECK(grainpack::sieve_size(tetrahedron) == Approx(expected).epsilon(accuracy));
  CHECK(dense_sieve_size(tetrahedron) == Approx(expected).epsilon(1e-7));
  CHECK(grainpack::sieve_size(Rotated<PointHull>{tetrahedron, some_rotation()}) ==
        Approx(expected).epsilon(accuracy));
}

TEST_CASE("Sieve size: regular octahedron passes at 2 sqrt(2) / 3 of its edge",
          "[analysis][sieve]") {
  // With vertices at +-r e_k, w(e) = 2 r max_k |e_k|. Face-on along a vertex axis the square
  // needs side sqrt(2) r (= the edge); the orthonormal pair e1 = (1, 2, -2)/3,
  // e2 = (-2, 2, 1)/3 (passing direction (2, 1, 2)/3) has max |e_k| = 2/3 for both, so the
  // side is 4 r / 3 = 2 sqrt(2) / 3 edge, about 6% smaller. The dense search finds nothing
  // better.
  const PointHull octahedron = regular_octahedron();
  const double expected = 4.0 / 3.0;
  CHECK(aperture(octahedron, Vec3(1, 2, -2) / 3.0, Vec3(-2, 2, 1) / 3.0) ==
        Approx(expected).epsilon(1e-15));
  CHECK(grainpack::sieve_size(octahedron) == Approx(expected).epsilon(accuracy));
  CHECK(dense_sieve_size(octahedron) == Approx(expected).epsilon(1e-7));
}

TEST_CASE("Sieve size: the reported frame is orthonormal and attains the size",
          "[analysis][sieve]") {
  const Rotated<PointHull> shape{regular_octahedron(), some_rotation()};
  const auto r = grainpack::sieve_size_search(shape);
  Mat3 frame;
  frame << r.aperture_side_1, r.aperture_side_2, r.passing_direction;
  CHECK((frame.transpose() * frame - Mat3::Identity()).norm() < 1e-12);
  CHECK(frame.determinant() == Approx(1.0));
  CHECK(aperture(shape, r.aperture_side_1, r.aperture_side_2) ==
        Approx(r.sieve_size).epsilon(1e-14));
  CHECK(r.evaluations > 0);
  // Deterministic: no random numbers.
  CHECK(grainpack::sieve_size_search(shape).sieve_size == r.sieve_size);
}

TEST_CASE("Sieve size: a coarser tolerance is cheaper and still close", "[analysis][sieve]") {
  const grainpack::Ellipsoid ellipsoid(3.0, 2.0, 1.0);
  const double exact = std::sqrt(10.0);
  const auto fine = grainpack::sieve_size_search(ellipsoid);
  const auto coarse = grainpack::sieve_size_search(
      ellipsoid, grainpack::SieveSizeOptions{.relative_tolerance = 1e-3});
  CHECK(coarse.sieve_size == Approx(exact).epsilon(2e-3));
  CHECK(coarse.evaluations < fine.evaluations);
}

TEST_CASE("Sieve size: rejects bad options, naming them", "[analysis][sieve][input]") {
  const grainpack::Sphere sphere(1.0);
  using grainpack::SieveSizeOptions;
  CHECK_THROWS_WITH(grainpack::sieve_size(sphere, SieveSizeOptions{.relative_tolerance = 0.0}),
                    Catch::Contains("relative_tolerance"));
  CHECK_THROWS_WITH(grainpack::sieve_size(sphere, SieveSizeOptions{.start_directions = 0}),
                    Catch::Contains("start_directions"));
  CHECK_THROWS_WITH(grainpack::sieve_size(sphere, SieveSizeOptions{.start_angles = 0}),
                    Catch::Contains("start_angles"));
  CHECK_THROWS_WITH(grainpack::sieve_size(sphere, SieveSizeOptions{.local_searches = 0}),
                    Catch::Contains("local_searches"));
  CHECK_THROWS_WITH(
      grainpack::sieve_size(sphere, SieveSizeOptions{.max_evaluations_per_search = 10}),
      Catch::Contains("max_evaluations_per_search"));
  struct Broken {
    Vec3 support(const Vec3&) const { return Vec3::Constant(NAN); }
  };
  CHECK_THROWS_WITH(grainpack::sieve_size(Broken{}), Catch::Contains("non-finite"));
}

TEST_CASE("Sieve size: the nine Table 2 polyhedra agree with the dense search",
          "[analysis][sieve][polyhedra]") {
  // No closed form for most of them; the dense search is an independent upper bound that
  // converges to the global minimum. Analytic checks where we have them: tetrahedron edge /
  // sqrt 2, cube edge, regular octahedron 2 sqrt(2) / 3 edge, and the triangular prism
  // (Pentahedron I) cos 15 degrees of its side, the smallest square round an equilateral
  // triangle, passing along the prism axis.
  for (const auto kind : grainpack::all_polyhedron_kinds) {
    const auto solid = grainpack::make_polyhedron(kind, 1.0);
    INFO(grainpack::name(kind));
    const double found = grainpack::sieve_size(solid);
    CHECK(found == Approx(dense_sieve_size(solid)).epsilon(accuracy));
    // Invariant under rotation and proportional to size.
    CHECK(grainpack::sieve_size(Rotated<grainpack::ConvexPolyhedron>{solid, some_rotation()}) ==
          Approx(found).epsilon(accuracy));
    CHECK(grainpack::sieve_size(solid.scaled(25.0)) == Approx(25.0 * found).epsilon(accuracy));
  }
  using grainpack::PolyhedronKind;
  const auto unit = [](PolyhedronKind k) {
    return grainpack::sieve_size(grainpack::make_polyhedron(k, 1.0));
  };
  CHECK(unit(PolyhedronKind::tetrahedron) == Approx(1.0 / std::sqrt(2.0)).epsilon(accuracy));
  CHECK(unit(PolyhedronKind::hexahedron_1) == Approx(1.0).epsilon(accuracy));
  CHECK(unit(PolyhedronKind::octahedron_1) ==
        Approx(2.0 * std::sqrt(2.0) / 3.0).epsilon(accuracy));
  CHECK(unit(PolyhedronKind::pentahedron_1) ==
        Approx(std::cos(std::numbers::pi / 12.0)).epsilon(accuracy));
}
