// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <array>
#include <cstddef>
#include <numbers>
#include <span>
#include <string_view>
#include <vector>

#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"

namespace grainpack {

/// The nine polyhedra with 4 to 8 faces that He et al. (2015, Table 2, after Guo) mix to model
/// crushed-rock aggregate.
enum class PolyhedronKind {
  tetrahedron,
  pentahedron_1,
  pentahedron_2,
  hexahedron_1,
  hexahedron_2,
  heptahedron_1,
  heptahedron_2,
  octahedron_1,
  octahedron_2,
};

inline constexpr std::array<PolyhedronKind, 9> all_polyhedron_kinds{
    PolyhedronKind::tetrahedron,   PolyhedronKind::pentahedron_1, PolyhedronKind::pentahedron_2,
    PolyhedronKind::hexahedron_1,  PolyhedronKind::hexahedron_2,  PolyhedronKind::heptahedron_1,
    PolyhedronKind::heptahedron_2, PolyhedronKind::octahedron_1,  PolyhedronKind::octahedron_2};

/// The name printed in the paper's Table 2 ("Tetrahedron", "Pentahedron I", ...).
constexpr std::string_view name(PolyhedronKind kind) {
  switch (kind) {
    case PolyhedronKind::tetrahedron: return "Tetrahedron";
    case PolyhedronKind::pentahedron_1: return "Pentahedron I";
    case PolyhedronKind::pentahedron_2: return "Pentahedron II";
    case PolyhedronKind::hexahedron_1: return "Hexahedron I";
    case PolyhedronKind::hexahedron_2: return "Hexahedron II";
    case PolyhedronKind::heptahedron_1: return "Heptahedron I";
    case PolyhedronKind::heptahedron_2: return "Heptahedron II";
    case PolyhedronKind::octahedron_1: return "Octahedron I";
    case PolyhedronKind::octahedron_2: return "Octahedron II";
  }
  return "unknown";
}

/// Number of faces (the paper's "facet number").
constexpr int facet_count(PolyhedronKind kind) {
  switch (kind) {
    case PolyhedronKind::tetrahedron: return 4;
    case PolyhedronKind::pentahedron_1:
    case PolyhedronKind::pentahedron_2: return 5;
    case PolyhedronKind::hexahedron_1:
    case PolyhedronKind::hexahedron_2: return 6;
    case PolyhedronKind::heptahedron_1:
    case PolyhedronKind::heptahedron_2: return 7;
    case PolyhedronKind::octahedron_1:
    case PolyhedronKind::octahedron_2: return 8;
  }
  return 0;
}

/// One row of the paper's Table 2 as printed (He, Stroeven, Pirard, Courard, Adv. Mater. Sci.
/// Eng. 2015, 692768): sphericity and a' rounded to 2 decimals, proportions as volume fractions.
struct Table2Row {
  PolyhedronKind kind;
  int facets;
  double sphericity;
  double a_prime;
  double guo_proportion;      ///< "Proportion by Guo [11]"
  double revised_proportion;  ///< "Revised proportion" (fits crushed rock GR/LS better)
};

inline constexpr std::array<Table2Row, 9> table2{{
    {PolyhedronKind::tetrahedron, 4, 0.67, 7.21, 0.100, 0.050},
    {PolyhedronKind::pentahedron_1, 5, 0.70, 6.95, 0.125, 0.050},
    {PolyhedronKind::pentahedron_2, 5, 0.72, 6.71, 0.125, 0.050},
    {PolyhedronKind::hexahedron_1, 6, 0.81, 6.00, 0.175, 0.100},
    {PolyhedronKind::hexahedron_2, 6, 0.76, 6.39, 0.175, 0.100},
    {PolyhedronKind::heptahedron_1, 7, 0.83, 5.83, 0.100, 0.155},
    {PolyhedronKind::heptahedron_2, 7, 0.80, 6.06, 0.100, 0.155},
    {PolyhedronKind::octahedron_1, 8, 0.85, 5.72, 0.050, 0.170},
    {PolyhedronKind::octahedron_2, 8, 0.78, 6.24, 0.050, 0.170},
}};

namespace detail {

/// Square root usable in constant expressions (Newton from above; stops when it stops falling,
/// which is within one ulp of the root). x must be finite and >= 0.
constexpr double constexpr_sqrt(double x) {
  if (x <= 0.0) return 0.0;
  double root = x > 1.0 ? x : 1.0;  // >= sqrt(x), so the iterates fall monotonically
  for (int i = 0; i < 2000; ++i) {
    const double next = 0.5 * (root + x / root);
    if (!(next < root)) break;
    root = next;
  }
  return root;
}

using VertexTable = std::span<const std::array<double, 3>>;

namespace polyhedron_tables {

// Vertex tables at unit defining length (see make_polyhedron for what the length is). The
// paper does not give the geometry; these are natural convex solids with the right
// facet counts, each matching the printed a' and sphericity.
inline constexpr double sqrt2 = std::numbers::sqrt2;
inline constexpr double sqrt3 = std::numbers::sqrt3;
inline constexpr double sqrt5 = constexpr_sqrt(5.0);
inline constexpr double phi = std::numbers::phi;

// Regular tetrahedron, edge 1: alternate corners of a cube of side 1/sqrt2.
inline constexpr double tetra = 1.0 / (2.0 * sqrt2);
inline constexpr std::array<std::array<double, 3>, 4> tetrahedron_vertices{{
    {tetra, tetra, tetra}, {tetra, -tetra, -tetra}, {-tetra, tetra, -tetra}, {-tetra, -tetra, tetra}}};

// Right prism on an equilateral triangle of side 1, length 5/4.
inline constexpr double prism_length = 1.25;
inline constexpr std::array<std::array<double, 3>, 6> pentahedron_1_vertices{{
    {0.0, 1.0 / sqrt3, 0.0}, {-0.5, -0.5 / sqrt3, 0.0}, {0.5, -0.5 / sqrt3, 0.0},
    {0.0, 1.0 / sqrt3, prism_length}, {-0.5, -0.5 / sqrt3, prism_length},
    {0.5, -0.5 / sqrt3, prism_length}}};

// Right square pyramid, base side 1, height 2.
inline constexpr double pyramid_height = 2.0;
inline constexpr std::array<std::array<double, 3>, 5> pentahedron_2_vertices{{
    {0.5, 0.5, 0.0}, {-0.5, 0.5, 0.0}, {-0.5, -0.5, 0.0}, {0.5, -0.5, 0.0},
    {0.0, 0.0, pyramid_height}}};

// Cube, edge 1.
inline constexpr std::array<std::array<double, 3>, 8> hexahedron_1_vertices{{
    {0.5, 0.5, 0.5}, {-0.5, 0.5, 0.5}, {-0.5, -0.5, 0.5}, {0.5, -0.5, 0.5},
    {0.5, 0.5, -0.5}, {-0.5, 0.5, -0.5}, {-0.5, -0.5, -0.5}, {0.5, -0.5, -0.5}}};

// Triangular bipyramid inscribed in the unit sphere: apexes at +-1 on z, equator an equilateral
// triangle of circumradius 1.
inline constexpr std::array<std::array<double, 3>, 5> hexahedron_2_vertices{{
    {1.0, 0.0, 0.0}, {-0.5, 0.5 * sqrt3, 0.0}, {-0.5, -0.5 * sqrt3, 0.0},
    {0.0, 0.0, 1.0}, {0.0, 0.0, -1.0}}};

// Right regular pentagonal prism, side 1, height phi. Pentagon of circumradius
// R = 1 / (2 sin 36 deg); cos 72 = (sqrt5 - 1) / 4, cos 144 = -(sqrt5 + 1) / 4.
inline constexpr double pentagon_radius = 2.0 / constexpr_sqrt(10.0 - 2.0 * sqrt5);
inline constexpr double cos72 = (sqrt5 - 1.0) / 4.0;
inline constexpr double sin72 = constexpr_sqrt(10.0 + 2.0 * sqrt5) / 4.0;
inline constexpr double cos144 = -(sqrt5 + 1.0) / 4.0;
inline constexpr double sin144 = constexpr_sqrt(10.0 - 2.0 * sqrt5) / 4.0;
inline constexpr double pr = pentagon_radius;
inline constexpr std::array<std::array<double, 3>, 10> heptahedron_1_vertices{{
    {pr, 0.0, 0.0}, {pr * cos72, pr * sin72, 0.0}, {pr * cos144, pr * sin144, 0.0},
    {pr * cos144, -pr * sin144, 0.0}, {pr * cos72, -pr * sin72, 0.0},
    {pr, 0.0, phi}, {pr * cos72, pr * sin72, phi}, {pr * cos144, pr * sin144, phi},
    {pr * cos144, -pr * sin144, phi}, {pr * cos72, -pr * sin72, phi}}};

// Unit cube with the corner (1, 1, 1) cut off by the plane through its three neighbours: the
// remaining seven corners.
inline constexpr std::array<std::array<double, 3>, 7> heptahedron_2_vertices{{
    {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0},
    {1.0, 1.0, 0.0}, {1.0, 0.0, 1.0}, {0.0, 1.0, 1.0}}};

// Regular octahedron, edge 1.
inline constexpr double octa = 1.0 / sqrt2;
inline constexpr std::array<std::array<double, 3>, 6> octahedron_1_vertices{{
    {octa, 0.0, 0.0}, {-octa, 0.0, 0.0}, {0.0, octa, 0.0},
    {0.0, -octa, 0.0}, {0.0, 0.0, octa}, {0.0, 0.0, -octa}}};

// Truncated tetrahedron, edge 1: the permutations of (+-1, +-1, +-3) with an even number of
// minus signs have edge sqrt8.
inline constexpr double tt = 1.0 / (2.0 * sqrt2);
inline constexpr std::array<std::array<double, 3>, 12> octahedron_2_vertices{{
    {3 * tt, tt, tt},   {tt, 3 * tt, tt},   {tt, tt, 3 * tt},
    {3 * tt, -tt, -tt}, {tt, -3 * tt, -tt}, {tt, -tt, -3 * tt},
    {-3 * tt, tt, -tt}, {-tt, 3 * tt, -tt}, {-tt, tt, -3 * tt},
    {-3 * tt, -tt, tt}, {-tt, -3 * tt, tt}, {-tt, -tt, 3 * tt}}};

}  // namespace polyhedron_tables

constexpr VertexTable polyhedron_vertex_table(PolyhedronKind kind) {
  using namespace polyhedron_tables;
  switch (kind) {
    case PolyhedronKind::tetrahedron: return tetrahedron_vertices;
    case PolyhedronKind::pentahedron_1: return pentahedron_1_vertices;
    case PolyhedronKind::pentahedron_2: return pentahedron_2_vertices;
    case PolyhedronKind::hexahedron_1: return hexahedron_1_vertices;
    case PolyhedronKind::hexahedron_2: return hexahedron_2_vertices;
    case PolyhedronKind::heptahedron_1: return heptahedron_1_vertices;
    case PolyhedronKind::heptahedron_2: return heptahedron_2_vertices;
    case PolyhedronKind::octahedron_1: return octahedron_1_vertices;
    case PolyhedronKind::octahedron_2: return octahedron_2_vertices;
  }
  return {};
}

}  // namespace detail

/// One of the nine solids, centred on its centroid, built as the convex hull of its vertex table.
/// `scale` (finite, > 0, a length) is the solid's defining length:
/// - Tetrahedron, Hexahedron I (cube), Octahedron I (regular octahedron), Octahedron II
///   (truncated tetrahedron): the edge length;
/// - Pentahedron I (triangular prism, length 5/4 of the side): the side of the triangle;
/// - Pentahedron II (square pyramid, height 2 x base side): the side of the base;
/// - Hexahedron II (triangular bipyramid): the radius of its circumscribed sphere;
/// - Heptahedron I (pentagonal prism, height = golden ratio x side): the side of the pentagon;
/// - Heptahedron II (cube less one corner): the edge of the original cube.
template <class = void>  // a template: compiled only where called
ConvexPolyhedron make_polyhedron(PolyhedronKind kind, double scale = 1.0) {
  detail::require_positive("make_polyhedron", "scale", scale);
  const detail::VertexTable table = detail::polyhedron_vertex_table(kind);
  if (table.empty()) {
    detail::throw_invalid("make_polyhedron", "kind", static_cast<double>(kind),
                          "one of all_polyhedron_kinds");
  }
  std::vector<Vec3> points;
  points.reserve(table.size());
  for (const auto& p : table) points.emplace_back(scale * p[0], scale * p[1], scale * p[2]);
  return ConvexPolyhedron::from_points(points);
}

}  // namespace grainpack
