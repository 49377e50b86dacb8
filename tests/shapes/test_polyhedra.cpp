// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <string>

#include <catch2/catch.hpp>

#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/shapes/polyhedra.hpp"

using grainpack::PolyhedronKind;

namespace {
double round2(double x) { return std::round(100.0 * x) / 100.0; }
}  // namespace

TEST_CASE("Polyhedra: nine kinds with distinct names and the paper's facet counts",
          "[shapes][polyhedra]") {
  std::set<std::string> names;
  for (const PolyhedronKind kind : grainpack::all_polyhedron_kinds) {
    names.emplace(grainpack::name(kind));
    const grainpack::ConvexPolyhedron p = grainpack::make_polyhedron(kind);
    INFO(grainpack::name(kind));
    CHECK(static_cast<int>(p.faces().size()) == grainpack::facet_count(kind));
    CHECK(p.centroid_offset().allFinite());
  }
  CHECK(names.size() == 9);
  CHECK(grainpack::name(PolyhedronKind::pentahedron_1) == "Pentahedron I");
  CHECK(grainpack::name(PolyhedronKind::octahedron_2) == "Octahedron II");
  for (std::size_t i = 0; i < grainpack::table2.size(); ++i) {
    CHECK(grainpack::table2[i].kind == grainpack::all_polyhedron_kinds[i]);
    CHECK(grainpack::table2[i].facets == grainpack::facet_count(grainpack::table2[i].kind));
  }
}

TEST_CASE("Polyhedra: a' and sphericity reproduce Table 2 at the printed 2 decimals",
          "[shapes][polyhedra][paper]") {
  // He et al. 2015, Table 2, printed to 2 decimals; the geometry is our reconstruction
  // (polyhedra.hpp), so the test is that rounding gives the printed value.
  for (const grainpack::Table2Row& row : grainpack::table2) {
    const grainpack::ConvexPolyhedron p = grainpack::make_polyhedron(row.kind, 3.0);
    const double a_prime = grainpack::a_prime(p);
    const double sphericity = grainpack::sphericity(p);
    std::printf("%-15s facets %d  a' %.4f (printed %.2f)  sphericity %.4f (printed %.2f)\n",
                std::string(grainpack::name(row.kind)).c_str(), row.facets, a_prime, row.a_prime,
                sphericity, row.sphericity);
    INFO(grainpack::name(row.kind) << ": a' = " << a_prime << ", sphericity = " << sphericity);
    CHECK(round2(a_prime) == Approx(row.a_prime).margin(1e-9).epsilon(0));
    CHECK(round2(sphericity) == Approx(row.sphericity).margin(1e-9).epsilon(0));
    CHECK(sphericity < 1.0);
  }
  // Octahedron II sits on a rounding edge: C / 6.24 = 0.774997 rounds to 0.77, so the printed
  // 0.78 needs an unrounded a' below 6.23997. The truncated tetrahedron's 6.2366 satisfies both.
  const double a_truncated = grainpack::a_prime(grainpack::make_polyhedron(PolyhedronKind::octahedron_2));
  CHECK(grainpack::sphericity_from_a_prime(6.24) < 0.775);
  CHECK(a_truncated < grainpack::sphere_a_prime / 0.775);
  CHECK(a_truncated >= 6.235);
}

TEST_CASE("Polyhedra: volumes and areas match the closed forms", "[shapes][polyhedra]") {
  const double a = 1.7;  // the defining length of each solid
  const double s2 = std::numbers::sqrt2, s3 = std::numbers::sqrt3;
  struct Expected {
    PolyhedronKind kind;
    double volume;  // for defining length 1
    double area;
  };
  // Regular tetrahedron, cube, regular octahedron, truncated tetrahedron (edge 1): standard
  // formulas; the prism, pyramid, bipyramid and cut cube from their definitions.
  const double pentagon_area = 0.25 * std::sqrt(25.0 + 10.0 * std::sqrt(5.0));
  const double phi = std::numbers::phi;
  const Expected expected[] = {
      {PolyhedronKind::tetrahedron, 1.0 / (6.0 * s2), s3},
      {PolyhedronKind::pentahedron_1, s3 / 4.0 * 1.25, 2.0 * s3 / 4.0 + 3.0 * 1.25},
      // Square pyramid, base 1, height 2: slant height sqrt(4 + 1/4).
      {PolyhedronKind::pentahedron_2, 2.0 / 3.0, 1.0 + 2.0 * std::sqrt(4.25)},
      {PolyhedronKind::hexahedron_1, 1.0, 6.0},
      // Bipyramid, circumradius 1: equator side sqrt3, 6 faces with edges sqrt3, sqrt2, sqrt2.
      {PolyhedronKind::hexahedron_2, 2.0 / 3.0 * (3.0 * s3 / 4.0), 6.0 * 0.5 * s3 * std::sqrt(2.0 - 0.75)},
      {PolyhedronKind::heptahedron_1, pentagon_area * phi, 2.0 * pentagon_area + 5.0 * phi},
      // Unit cube less the corner tetrahedron (volume 1/6): 3 squares, 3 half squares and an
      // equilateral triangle of side sqrt2.
      {PolyhedronKind::heptahedron_2, 5.0 / 6.0, 3.0 + 1.5 + s3 / 4.0 * 2.0},
      {PolyhedronKind::octahedron_1, s2 / 3.0, 2.0 * s3},
      {PolyhedronKind::octahedron_2, 23.0 * s2 / 12.0, 7.0 * s3},
  };
  for (const Expected& e : expected) {
    const grainpack::ConvexPolyhedron p = grainpack::make_polyhedron(e.kind, a);
    INFO(grainpack::name(e.kind));
    CHECK(p.volume() == Approx(e.volume * a * a * a).epsilon(1e-13));
    CHECK(p.surface_area() == Approx(e.area * a * a).epsilon(1e-13));
  }
  // Regular solids have isotropic inertia (cubic symmetry or tetrahedral symmetry).
  for (const PolyhedronKind kind : {PolyhedronKind::tetrahedron, PolyhedronKind::hexahedron_1,
                                    PolyhedronKind::octahedron_1, PolyhedronKind::octahedron_2}) {
    const grainpack::Mat3 inertia = grainpack::make_polyhedron(kind).unit_density_inertia();
    CHECK((inertia - grainpack::Mat3::Identity() * inertia(0, 0)).norm() < 1e-14 * inertia.norm());
  }
}

TEST_CASE("Polyhedra: every column of proportions sums to 1", "[shapes][polyhedra][paper]") {
  double guo = 0.0, revised = 0.0;
  for (const grainpack::Table2Row& row : grainpack::table2) {
    guo += row.guo_proportion;
    revised += row.revised_proportion;
    CHECK(row.guo_proportion > 0.0);
    CHECK(row.revised_proportion > 0.0);
  }
  CHECK(guo == Approx(1.0).margin(1e-12).epsilon(0));
  CHECK(revised == Approx(1.0).margin(1e-12).epsilon(0));
}

TEST_CASE("Polyhedra: the constant-expression square root is correctly rounded",
          "[shapes][polyhedra]") {
  for (const double x : {2.0, 3.0, 5.0, 0.5, 1e-6, 10.0 - 2.0 * std::sqrt(5.0), 1e20}) {
    const double root = grainpack::detail::constexpr_sqrt(x);
    CHECK(std::abs(root - std::sqrt(x)) <= std::nextafter(std::sqrt(x), 1e300) - std::sqrt(x));
  }
  STATIC_REQUIRE(grainpack::detail::constexpr_sqrt(4.0) == 2.0);
}

TEST_CASE("Polyhedra: scale is the defining length and is validated", "[shapes][polyhedra]") {
  const auto cube = grainpack::make_polyhedron(PolyhedronKind::hexahedron_1, 2.5);
  for (const auto& e : cube.edges()) {
    CHECK((cube.vertices()[static_cast<std::size_t>(e[0])] - cube.vertices()[static_cast<std::size_t>(e[1])])
              .norm() == Approx(2.5).epsilon(1e-15));
  }
  const auto bipyramid = grainpack::make_polyhedron(PolyhedronKind::hexahedron_2, 2.0);
  CHECK(bipyramid.bounding_radius() == Approx(2.0).epsilon(1e-15));  // centroid = sphere centre
  CHECK_THROWS_WITH(grainpack::make_polyhedron(PolyhedronKind::tetrahedron, 0.0),
                    Catch::Contains("scale"));
  CHECK_THROWS_WITH(grainpack::make_polyhedron(PolyhedronKind::tetrahedron, -1.0),
                    Catch::Contains("scale"));
  CHECK_THROWS_AS(grainpack::make_polyhedron(static_cast<PolyhedronKind>(42)), std::invalid_argument);
}
