// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Fuzz target: convex polyhedra from point sets (qhull), from vertex and face lists, from the
// Table 2 solids and from random cement octahedra. Contract: bad input throws
// std::invalid_argument; a polyhedron that is built is finite and consistent: positive volume
// that a second formula reproduces, Euler's formula, planar convex faces with unit normals and
// the centroid inside, every input point inside, inertia positive definite and physical, a' at
// least the sphere's, supports that are the argmax over the vertices. Its vertex and face lists,
// fed back (intact or damaged), are rejected or give a polyhedron equal to their hull.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "byte_reader.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"

namespace {

using grainpack::ConvexPolyhedron;
using grainpack::Mat3;
using grainpack::Vec3;
using grainpack::fuzz::ByteReader;
using grainpack::fuzz::read_vec3;

/// Relative tolerance of the checks: ConvexPolyhedron validates to 1e-9 of its size.
constexpr double tolerance = 1e-9;

/// Everything a built polyhedron promises. `points` (input frame) must lie inside it, and for
/// from_points each vertex must be one of them.
void check_polyhedron(const ConvexPolyhedron& p, const std::vector<Vec3>& points,
                      bool vertices_are_points, ByteReader& in) {
  const auto& vertices = p.vertices();
  const auto& faces = p.faces();
  const std::size_t n = vertices.size();
  GRAINPACK_FUZZ_REQUIRE(n >= 4 && faces.size() >= 4);
  GRAINPACK_FUZZ_REQUIRE(p.face_normals().size() == faces.size());
  GRAINPACK_FUZZ_REQUIRE(p.face_offsets().size() == faces.size());

  // Topology: a closed genus-0 surface.
  std::size_t half_edges = 0;
  for (const auto& face : faces) {
    GRAINPACK_FUZZ_REQUIRE(face.size() >= 3);
    for (const int i : face) GRAINPACK_FUZZ_REQUIRE(i >= 0 && static_cast<std::size_t>(i) < n);
    half_edges += face.size();
  }
  GRAINPACK_FUZZ_REQUIRE(half_edges == 2 * p.edges().size());
  GRAINPACK_FUZZ_REQUIRE(static_cast<long>(n) - static_cast<long>(p.edges().size()) +
                             static_cast<long>(faces.size()) ==
                         2);

  // Scalars.
  const double volume = p.volume(), area = p.surface_area(), radius = p.bounding_radius();
  GRAINPACK_FUZZ_REQUIRE(std::isfinite(volume) && volume > 0.0);
  GRAINPACK_FUZZ_REQUIRE(std::isfinite(area) && area > 0.0);
  GRAINPACK_FUZZ_REQUIRE(std::isfinite(radius) && radius > 0.0);
  GRAINPACK_FUZZ_REQUIRE(p.centroid_offset().allFinite());
  double farthest = 0.0;
  for (const Vec3& v : vertices) {
    GRAINPACK_FUZZ_REQUIRE(v.allFinite());
    farthest = std::max(farthest, v.norm());
  }
  GRAINPACK_FUZZ_REQUIRE(std::abs(farthest - radius) <= 1e-15 * radius);
  // Isoperimetric inequality: a' = S / V^(2/3) >= (36 pi)^(1/3).
  const double cube_root = std::cbrt(volume);  // not cbrt(V^2): V^2 overflows beyond 1e154
  const double a_prime = area / (cube_root * cube_root);
  GRAINPACK_FUZZ_REQUIRE(a_prime >= std::cbrt(36.0 * std::numbers::pi) * (1.0 - tolerance));

  // Faces: unit normals, planar, convex (every vertex behind every face), centroid inside; to
  // the validation tolerance, which adds the rounding of far-off input coordinates (a sliver
  // face's normal carries it: a 0.26-size body at 2e6 was off by 7e-10).
  double largest_coordinate = 0.0;
  for (const Vec3& v : vertices) {
    largest_coordinate = std::max(largest_coordinate, (v + p.centroid_offset()).cwiseAbs().maxCoeff());
  }
  const double slack = tolerance * radius + ConvexPolyhedron::coordinate_slack * largest_coordinate;
  double pyramid_volume = 0.0;  // sum of (1/3) area_f offset_f: apex at the centroid
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Vec3& normal = p.face_normals()[f];
    const double offset = p.face_offsets()[f];
    GRAINPACK_FUZZ_REQUIRE(std::abs(normal.norm() - 1.0) <= 1e-12);
    GRAINPACK_FUZZ_REQUIRE(offset > 0.0 && offset <= radius * (1.0 + 1e-12));
    for (const int i : faces[f]) {
      GRAINPACK_FUZZ_REQUIRE(std::abs(normal.dot(vertices[static_cast<std::size_t>(i)]) - offset) <=
                             slack);
    }
    for (const Vec3& v : vertices) GRAINPACK_FUZZ_REQUIRE(normal.dot(v) - offset <= slack);
    Vec3 newell = Vec3::Zero();
    const auto& face = faces[f];
    for (std::size_t k = 0; k < face.size(); ++k) {
      newell += vertices[static_cast<std::size_t>(face[k])].cross(
          vertices[static_cast<std::size_t>(face[(k + 1) % face.size()])]);
    }
    GRAINPACK_FUZZ_REQUIRE(newell.dot(normal) > 0.0);  // counter-clockwise seen from outside
    pyramid_volume += newell.norm() / 6.0 * offset;
  }
  // Both formulas carry rounding of order 1e-16 of their terms: face offsets are exact to
  // about 1e-16 R (pyramids: 1e-16 S R in all) and the signed tetrahedra to 1e-16 R^3 each,
  // which dominates V for a thin body.
  const double rounding = 1e-14 * (area * radius + static_cast<double>(faces.size()) * radius * radius * radius);
  GRAINPACK_FUZZ_REQUIRE(std::abs(pyramid_volume - volume) <= 1e-9 * volume + rounding);

  // Inertia: symmetric, positive definite, principal moments obey I1 + I2 >= I3, and the trace
  // 2 int r^2 dV is at most 2 V R^2.
  const Mat3 inertia = p.unit_density_inertia();
  GRAINPACK_FUZZ_REQUIRE(inertia.allFinite());
  GRAINPACK_FUZZ_REQUIRE((inertia - inertia.transpose()).cwiseAbs().maxCoeff() <=
                         1e-15 * inertia.cwiseAbs().maxCoeff());
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(inertia, Eigen::EigenvaluesOnly);
  const Vec3 moments = solver.eigenvalues();  // ascending
  GRAINPACK_FUZZ_REQUIRE(moments[0] > 0.0);
  GRAINPACK_FUZZ_REQUIRE(moments[0] + moments[1] >= moments[2] * (1.0 - 1e-9));
  GRAINPACK_FUZZ_REQUIRE(inertia.trace() <= 2.0 * volume * radius * radius * (1.0 + 1e-9));

  // Supports: the argmax over the vertices, by either method; finite for any direction.
  std::vector<Vec3> directions{Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY(),
                               Vec3::UnitZ(), -Vec3::UnitZ()};
  {
    const bool saved = in.allow_non_finite;
    in.allow_non_finite = false;
    for (int k = 0; k < 2; ++k) directions.push_back(read_vec3<Vec3>(in, 1));
    in.allow_non_finite = saved;
  }
  for (const Vec3& d : directions) {
    const double scale = d.cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) continue;
    const Vec3 u = d / scale;
    double best = -std::numeric_limits<double>::infinity();
    for (const Vec3& v : vertices) best = std::max(best, v.dot(u));
    const Vec3 s = p.support(d);
    const Vec3 scan = p.support_by_scan(d);
    const Vec3 climb = p.support_by_hill_climbing(d);
    // Equal-valued vertices may differ: compare the support values.
    const double ulps = 1e-14 * radius;
    GRAINPACK_FUZZ_REQUIRE(s.allFinite() && s.dot(u) >= best - ulps);
    GRAINPACK_FUZZ_REQUIRE(scan.dot(u) >= best - ulps);
    GRAINPACK_FUZZ_REQUIRE(climb.dot(u) >= best - ulps);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vec3& d : {Vec3(Vec3::Zero()), Vec3(nan, 0, 0), Vec3(inf, -inf, 1)}) {
    GRAINPACK_FUZZ_REQUIRE(p.support(d).allFinite());
    GRAINPACK_FUZZ_REQUIRE(p.support_by_hill_climbing(d).allFinite());
  }

  // Input points inside; vertices are input points.
  if (points.empty()) return;
  const Vec3 offset = p.centroid_offset();
  const double frame = radius + offset.norm();  // rounding scale of input-frame coordinates
  for (const Vec3& x : points) {
    const Vec3 body = x - offset;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      GRAINPACK_FUZZ_REQUIRE(p.face_normals()[f].dot(body) - p.face_offsets()[f] <=
                             tolerance * frame);
    }
  }
  if (vertices_are_points) {
    for (const Vec3& v : vertices) {
      const Vec3 input = v + offset;
      const bool found = std::any_of(points.begin(), points.end(), [&](const Vec3& x) {
        return (x - input).norm() <= 1e-14 * (frame + x.norm());
      });
      GRAINPACK_FUZZ_REQUIRE(found);
    }
  }
}

/// Runs `build`; returns true and fills `out` if it built, false if it threw invalid_argument
/// (whose message goes to `error`).
template <class Build>
bool try_build(Build&& build, std::vector<ConvexPolyhedron>& out, std::string* error = nullptr) {
  try {
    out.push_back(build());
    return true;
  } catch (const std::invalid_argument& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
}

std::vector<Vec3> read_points(ByteReader& in, int mode) {
  std::vector<Vec3> points;
  if (mode == 3) {
    // Many points near a sphere: hill-climbing supports and many small, nearly coplanar faces.
    grainpack::Rng rng(in.u64());
    const std::size_t count = 4 + in.u16() % 300;
    const double jitter = in.scalar(1e-9);
    const double scale = in.scalar(1.0);
    for (std::size_t i = 0; i < count; ++i) {
      // Two draws from rng: sequenced like input reads (byte_reader.hpp), direction first.
      const Vec3 direction = grainpack::random_unit_vector(rng);
      const double radius = 1.0 + jitter * grainpack::uniform(rng, -1.0, 1.0);
      points.push_back(scale * (direction * radius));
    }
    return points;
  }
  const std::size_t count = in.byte() % 64;
  if (mode == 0) {  // raw coordinates
    for (std::size_t i = 0; i < count; ++i) points.push_back(read_vec3<Vec3>(in, 1));
  } else if (mode == 1) {  // an ordinary cloud moved and scaled to awkward places
    const Vec3 centre = read_vec3<Vec3>(in, 1);
    const double scale = in.scalar(1);
    for (std::size_t i = 0; i < count; ++i) {
      const double x = in.unit() - 0.5;
      const double y = in.unit() - 0.5;
      const double z = in.unit() - 0.5;
      const Vec3 q(x, y, z);
      points.push_back(centre + scale * q);
    }
  } else {  // a coarse lattice nudged off its planes: coplanar, collinear and repeated points
    const double scale = in.scalar(1);
    const double nudge = in.scalar(1e-10);
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint8_t cell = in.byte();
      Vec3 q(cell % 3, (cell / 3) % 3, (cell / 9) % 3);
      if (cell >= 27 * 8) q[cell % 3] += nudge * in.unit();
      points.push_back(scale * q);
    }
  }
  return points;
}

/// Damages a vertex and face list in one of several ways chosen by the input.
void damage(std::vector<Vec3>& vertices, std::vector<std::vector<int>>& faces, double size,
            ByteReader& in) {
  const std::uint8_t kind = in.byte() % 8;
  const std::size_t f = in.byte() % faces.size();
  auto& face = faces[f];
  switch (kind) {
    case 0: break;
    case 1: {  // move a vertex
      const std::size_t v = in.byte() % vertices.size();
      vertices[v] += size * read_vec3<Vec3>(in, 1e-9);
      break;
    }
    case 2: std::reverse(face.begin(), face.end()); break;
    case 3: std::swap(face[0], face[1 + in.byte() % (face.size() - 1)]); break;
    case 4: faces.erase(faces.begin() + static_cast<std::ptrdiff_t>(f)); break;
    case 5: {
      // The value before the slot: C++17 sequences an assignment's right operand first, and the
      // corpus was made with face[in.byte() % n] = in.u16() ... in one statement.
      const int index = static_cast<int>(in.u16()) - 32768 + static_cast<int>(vertices.size());
      const std::size_t slot = in.byte() % face.size();
      face[slot] = index;
      break;
    }
    case 6: faces.push_back(face); break;
    default: vertices.push_back(size * read_vec3<Vec3>(in, 1)); break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  const std::uint8_t flags = in.byte();
  in.allow_non_finite = (flags & 1) != 0;
  const int mode = (flags >> 1) % 7;

  std::vector<Vec3> points;
  std::vector<ConvexPolyhedron> built;
  if (mode <= 3) {
    points = read_points(in, mode);
    const bool ok = try_build([&] { return ConvexPolyhedron::from_points(points); }, built);
    // Fewer than 4 points or a non-finite coordinate must be rejected.
    bool finite = true;
    for (const Vec3& x : points) finite = finite && x.allFinite();
    if (points.size() < 4 || !finite) GRAINPACK_FUZZ_REQUIRE(!ok);
    if (ok) check_polyhedron(built.back(), points, true, in);
  } else if (mode == 4) {
    const int kind = in.byte() % 10;  // 9 is not a kind
    const double scale = in.scalar(1.0);
    const bool ok = try_build(
        [&] { return grainpack::make_polyhedron(static_cast<grainpack::PolyhedronKind>(kind), scale); },
        built);
    if (kind == 9 || !(std::isfinite(scale) && scale > 0.0)) GRAINPACK_FUZZ_REQUIRE(!ok);
    if (ok) check_polyhedron(built.back(), {}, false, in);
  } else if (mode == 5) {
    const double a = in.scalar(1.0), b = in.scalar(1.0), c = in.scalar(1.0);
    const bool ok = try_build([&] { return grainpack::octahedron_from_semi_axes(a, b, c); }, built);
    if (ok) {
      check_polyhedron(built.back(), {Vec3(a, 0, 0), Vec3(0, -b, 0), Vec3(0, 0, c)}, false, in);
      GRAINPACK_FUZZ_REQUIRE(std::abs(built.back().volume() - 4.0 / 3.0 * a * b * c) <=
                             1e-12 * built.back().volume());
    }
  } else {
    grainpack::Rng rng(in.u64());
    const double longest = in.scalar(1.0);
    const double variation = in.scalar(0.5);
    const bool ok = try_build(
        [&] { return grainpack::random_octahedron(rng, longest, {.variation = variation}); }, built);
    if (!(variation >= 0.0 && variation < 1.0)) GRAINPACK_FUZZ_REQUIRE(!ok);
    if (ok) {
      check_polyhedron(built.back(), {}, false, in);
      GRAINPACK_FUZZ_REQUIRE(std::abs(2.0 * built.back().bounding_radius() - longest) <=
                             1e-15 * longest);
    }
  }
  if (built.empty()) return 0;
  const ConvexPolyhedron& p = built.front();

  // Round trip through the vertex and face constructor, intact or damaged.
  std::vector<Vec3> vertices;
  for (const Vec3& v : p.vertices()) vertices.push_back(v + p.centroid_offset());
  std::vector<std::vector<int>> faces = p.faces();
  const bool intact_expected = in.byte() % 4 != 3;  // exhausted input: intact
  if (!intact_expected) damage(vertices, faces, p.bounding_radius(), in);
  std::vector<ConvexPolyhedron> again;
  std::string error;
  const bool ok = try_build([&] { return ConvexPolyhedron(vertices, faces); }, again, &error);
  if (intact_expected) {
    // Known limit: a sliver face (nearly collinear vertices) has an ill-conditioned normal, so
    // the rounding of a different frame may make its plane unreliable; that is refused clearly.
    GRAINPACK_FUZZ_REQUIRE(ok || error.find("has no reliable plane") != std::string::npos);
  }
  if (intact_expected && ok) {
    // The volume sums signed tetrahedra of size R^3, so a thin body (V << R^3) carries their
    // rounding, about 1e-16 R^3 per face: that, not V, sets the scale of the agreement. Moving
    // the vertices back to a far-off input frame rounds each by up to an ulp of that frame,
    // which changes the volume by up to S times as much.
    const double r = p.bounding_radius();
    const double frame_rounding = 4e-16 * (r + p.centroid_offset().norm());
    GRAINPACK_FUZZ_REQUIRE(std::abs(again.back().volume() - p.volume()) <=
                           1e-12 * p.volume() + 1e-14 * static_cast<double>(p.faces().size()) * r * r * r +
                               p.surface_area() * frame_rounding);
  }
  if (ok) {
    const ConvexPolyhedron& q = again.back();
    check_polyhedron(q, {}, false, in);
    // A validated convex polyhedron is the hull of its vertices.
    std::vector<ConvexPolyhedron> hull;
    if (try_build([&] { return ConvexPolyhedron::from_points(vertices); }, hull)) {
      GRAINPACK_FUZZ_REQUIRE(std::abs(hull.back().volume() - q.volume()) <= 1e-6 * q.volume());
    }
  }

  // Scaling: by any factor, a clear error or the same shape scaled.
  const double factor = in.scalar(1.0);
  std::vector<ConvexPolyhedron> scaled;
  if (try_build([&] { return p.scaled(factor); }, scaled)) {
    GRAINPACK_FUZZ_REQUIRE(std::isfinite(factor) && factor > 0.0);
    const ConvexPolyhedron& s = scaled.back();
    check_polyhedron(s, {}, false, in);
    const double expected = p.volume() * factor * factor * factor;
    if (std::isfinite(expected) && expected > 1e-290) {
      GRAINPACK_FUZZ_REQUIRE(std::abs(s.volume() - expected) <= 1e-12 * expected);
    }
  } else {
    // Only a bad factor, or one that pushes the mass properties out of range, is refused.
    const double moment = p.unit_density_inertia().norm() * std::pow(factor, 5.0);
    GRAINPACK_FUZZ_REQUIRE(!(std::isfinite(factor) && factor > 0.0) ||
                           !(std::isfinite(moment) && moment > 1e-290 &&
                             std::isfinite(p.volume() * factor * factor * factor)));
  }
  return 0;
}
