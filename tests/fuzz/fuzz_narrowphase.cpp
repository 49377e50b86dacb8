// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Fuzz target: narrowphase contacts (collide, collide_plane) between spheres, ellipsoids and
// convex polyhedra (small ones take the separating-axis path, large ones libccd), at arbitrary
// sizes and poses, near touching and deep. Contract: collide never throws and never returns a
// non-finite field; an overlap has a unit normal and a depth d >= 0 that is the minimum
// translation distance: moving B by d along the normal separates (checked by the support
// functions and by a re-query), no direction needs less (d <= h_D(u) for sampled u), the
// swapped query gives the same depth along the opposite normal, and pairs that certainly
// overlap (centres closer than the sum of the inradii) or certainly do not (a separating
// direction was sampled) are reported so.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "byte_reader.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace {

using namespace grainpack;
using fuzz::ByteReader;
using fuzz::read_vec3;
using AnyShape = std::variant<Sphere, Ellipsoid, ConvexPolyhedron>;

/// The largest distance from the centroid to the surface that is certainly inside the shape.
double inradius(const Sphere& s) { return s.radius(); }
double inradius(const Ellipsoid& e) { return e.semi_axes().minCoeff(); }
double inradius(const ConvexPolyhedron& p) {
  return *std::min_element(p.face_offsets().begin(), p.face_offsets().end());
}

/// Relative accuracy (of the pair length r_A + r_B) that the pair's path promises.
/// - Closed form (spheres), separating axes (polytopes up to 64 vertices and faces), GJK
///   distance (a sphere and a polytope): exact to rounding; 1e-9 leaves room for conditioning.
/// - Newton on the support function (ellipsoids, and an ellipsoid and a sphere): it stops once
///   a step is below 1e-8 rad, which is exact for smooth support functions; an ellipsoid flat to
///   double precision (c/a below 1e-16) has a kink there, and the depth is then off by up to
///   about 1e-8 L.
/// - An ellipsoid and a polytope up to the separating-axis limits: exact by enumeration of the
///   polytope's features (contact/ellipsoid_polytope.hpp); beyond them the certified GJK/EPA,
///   1e-10 L when it answers overlap (contact/epa.hpp).
/// - libccd EPA (two polytopes, one beyond the separating-axis limits): 1e-3 leaves room.
double path_tolerance(const AnyShape& a, const AnyShape& b) {
  const auto small_polytope = [](const AnyShape& s) {
    const auto* p = std::get_if<ConvexPolyhedron>(&s);
    return p == nullptr || detail::sat_fits(*p);
  };
  const bool ellipsoid =
      std::holds_alternative<Ellipsoid>(a) || std::holds_alternative<Ellipsoid>(b);
  const bool polytope = std::holds_alternative<ConvexPolyhedron>(a) ||
                        std::holds_alternative<ConvexPolyhedron>(b);
  const bool sphere = std::holds_alternative<Sphere>(a) || std::holds_alternative<Sphere>(b);
  if (ellipsoid && polytope) return 1e-9;
  if (ellipsoid) return 1e-7;
  if (sphere) return 1e-9;
  return small_polytope(a) && small_polytope(b) ? 1e-9 : 1e-3;
}

std::optional<AnyShape> read_shape(ByteReader& in) {
  const std::uint8_t kind = in.byte() % 6;
  const double size = in.scalar(1.0);
  try {
    switch (kind) {
      case 0: return Sphere(size);
      case 1: {
        const double b = size * in.scalar(1.0);
        const double c = size * in.scalar(1.0);
        return Ellipsoid(size, b, c);
      }
      case 2: {
        const double b = size * in.scalar(1.0);
        const double c = size * in.scalar(1.0);
        return octahedron_from_semi_axes(size, b, c);
      }
      case 3: return make_polyhedron(all_polyhedron_kinds[in.byte() % 9], size);
      case 4: {
        std::vector<Vec3> points;
        const std::size_t count = 4 + in.byte() % 12;
        for (std::size_t i = 0; i < count; ++i) {
          points.push_back(size * read_vec3<Vec3>(in, 1.0));
        }
        return ConvexPolyhedron::from_points(points);
      }
      default: {  // more than 64 vertices: the libccd path
        Rng rng(in.u64());
        std::vector<Vec3> points;
        const std::size_t count = 65 + in.byte() % 100;
        for (std::size_t i = 0; i < count; ++i) points.push_back(size * random_unit_vector(rng));
        return ConvexPolyhedron::from_points(points);
      }
    }
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

Eigen::Quaterniond read_orientation(ByteReader& in) {
  const bool saved = in.allow_non_finite;
  in.allow_non_finite = false;
  const double w = in.scalar(1.0);
  const double x = in.scalar(1.0);
  const double y = in.scalar(1.0);
  const double z = in.scalar(1.0);
  Eigen::Quaterniond q(w, x, y, z);
  in.allow_non_finite = saved;
  // Orientations are unit quaternions by contract; turn the input into one.
  const double scale = q.coeffs().cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return Eigen::Quaterniond::Identity();
  q.coeffs() /= scale;
  q.normalize();
  return q;
}

template <class S>
Vec3 world_support(const S& s, const Pose& pose, const Vec3& d) {
  return pose.position + pose.orientation * Vec3(s.support(pose.orientation.conjugate() * d));
}

/// Overlap of A and B along unit u: how far B must move along u to separate, h_D(u).
template <class A, class B>
double overlap_along(const A& a, const Pose& pa, const B& b, const Pose& pb, const Vec3& u) {
  return u.dot(world_support(a, pa, u) - world_support(b, pb, Vec3(-u)));
}

bool finite(const Contact& c) {
  return std::isfinite(c.depth) && c.normal.allFinite() && c.point.allFinite();
}

/// The smallest length of a shape: an ellipsoid's shortest semi-axis, else its size.
template <class S>
double thinnest_size(const S& s) {
  if constexpr (requires { s.semi_axes(); }) {
    return s.semi_axes().minCoeff();
  } else {
    return s.bounding_radius();
  }
}

template <class A, class B>
void check_pair(const A& a, const Pose& pa, const B& b, const Pose& pb, double accuracy,
                const std::vector<Vec3>& probes) {
  const Contact c = collide(a, pa, b, pb);
  GRAINPACK_FUZZ_REQUIRE(c.status == ContactStatus::separated ||
                         c.status == ContactStatus::overlap || c.status == ContactStatus::failed);
  GRAINPACK_FUZZ_REQUIRE(finite(c));
  // A pair hint, even one naming an axis that never decided this pair (or none at all), gives
  // the same bits: an axis only ends the test when it shows a gap, and the least overlap is
  // taken with ties to the lower axis number, whatever axis is tried first.
  for (const int axis : {0, 3, 7, 11, 17, 30, 77, 150, 100000}) {
    PairHint hint{axis};
    const Contact hinted = collide(a, pa, b, pb, {}, &hint);
    GRAINPACK_FUZZ_REQUIRE(hinted.status == c.status && hinted.depth == c.depth && hinted.normal == c.normal &&
                           hinted.point == c.point);
  }
  if (!pa.position.allFinite() || !pb.position.allFinite()) {
    GRAINPACK_FUZZ_REQUIRE(c.status == ContactStatus::separated);
    return;
  }
  const double reach = a.bounding_radius() + b.bounding_radius();
  // Rescaled: the squares of an offset below 1e-154 are subnormal and its norm inexact.
  const Vec3 delta = pb.position - pa.position;
  const double delta_scale = delta.cwiseAbs().maxCoeff();
  const Vec3 line = delta_scale > 0.0 ? Vec3((delta / delta_scale).normalized()) : Vec3(Vec3::Zero());
  const double offset = delta_scale > 0.0 ? delta_scale * (delta / delta_scale).norm() : 0.0;
  // The path's accuracy, plus rounding of world coordinates. The paths square lengths, so the
  // accuracy is promised for sizes and offsets whose squares are normal doubles, 1e+-150;
  // beyond, only finite results (checked above).
  const double frame = reach + pa.position.norm() + pb.position.norm();
  const double thinnest = std::min(thinnest_size(a), thinnest_size(b));  // an ellipsoid's axes too
  if (!(frame < 1e150 && reach > 1e-150 && thinnest > 1e-150)) return;
  const double tol = accuracy * reach + 1e-12 * frame;

  if (c.status != ContactStatus::separated) {
    GRAINPACK_FUZZ_REQUIRE(std::abs(c.normal.norm() - 1.0) <= 1e-9);
    GRAINPACK_FUZZ_REQUIRE(c.depth >= 0.0);
  }
  // Sampled directions: the centre line, the axes, the caller's probes.
  std::vector<Vec3> directions = probes;
  if (offset > 0.0) directions.push_back(line);
  for (int k = 0; k < 3; ++k) {
    directions.push_back(Vec3::Unit(k));
    directions.push_back(-Vec3::Unit(k));
  }
  double least = std::numeric_limits<double>::infinity();
  for (const Vec3& u : directions) least = std::min(least, overlap_along(a, pa, b, pb, u));

  // Certain overlap: the centroids are interior, so the inscribed balls overlap.
  if (offset < inradius(a) + inradius(b) - tol) {
    GRAINPACK_FUZZ_REQUIRE(c.status != ContactStatus::separated);
  }
  // Certain separation: a sampled direction separates them.
  if (least < -tol) GRAINPACK_FUZZ_REQUIRE(c.status != ContactStatus::overlap);

  if (c.status == ContactStatus::overlap) {
    // Minimal: no sampled direction separates with a shorter move.
    GRAINPACK_FUZZ_REQUIRE(c.depth <= least + tol);
    // Sufficient: moving B by depth along the normal separates.
    GRAINPACK_FUZZ_REQUIRE(overlap_along(a, pa, b, pb, c.normal) <= c.depth + tol);
    Pose moved = pb;
    moved.position += c.depth * c.normal;
    const Contact again = collide(a, pa, b, moved);
    GRAINPACK_FUZZ_REQUIRE(finite(again));
    if (again.status == ContactStatus::overlap) GRAINPACK_FUZZ_REQUIRE(again.depth <= tol);
  }

  // Symmetry: B against A gives the same depth, along a normal that separates as well.
  const Contact swapped = collide(b, pb, a, pa);
  GRAINPACK_FUZZ_REQUIRE(finite(swapped));
  if (c.status == ContactStatus::overlap && swapped.status == ContactStatus::overlap) {
    GRAINPACK_FUZZ_REQUIRE(std::abs(c.depth - swapped.depth) <= tol);
    GRAINPACK_FUZZ_REQUIRE(overlap_along(a, pa, b, pb, Vec3(-swapped.normal)) <= c.depth + 2 * tol);
  } else if (c.status == ContactStatus::overlap && swapped.status == ContactStatus::separated) {
    GRAINPACK_FUZZ_REQUIRE(c.depth <= tol);
  } else if (c.status == ContactStatus::separated && swapped.status == ContactStatus::overlap) {
    GRAINPACK_FUZZ_REQUIRE(swapped.depth <= tol);
  }
}

template <class A>
void check_plane(const A& a, const Pose& pa, const Plane& plane) {
  const Contact c = collide_plane(a, pa, plane);
  GRAINPACK_FUZZ_REQUIRE(finite(c));
  const double lowest = plane.normal.dot(world_support(a, pa, Vec3(-plane.normal)));
  const double depth = plane.offset - lowest;
  const double frame = a.bounding_radius() + pa.position.norm() + std::abs(plane.offset);
  if (!std::isfinite(frame)) return;
  const double tol = 1e-12 * frame;
  if (c.status == ContactStatus::overlap) {
    GRAINPACK_FUZZ_REQUIRE(c.normal == -plane.normal);
    GRAINPACK_FUZZ_REQUIRE(std::abs(c.depth - depth) <= tol);
    GRAINPACK_FUZZ_REQUIRE(c.depth > 0.0);
  } else {
    GRAINPACK_FUZZ_REQUIRE(c.status == ContactStatus::separated);
    GRAINPACK_FUZZ_REQUIRE(depth <= tol);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  const std::uint8_t flags = in.byte();
  in.allow_non_finite = (flags & 1) != 0;
  const int placement = (flags >> 1) % 3;

  const std::optional<AnyShape> shape_a = read_shape(in);
  const std::optional<AnyShape> shape_b = read_shape(in);
  if (!shape_a || !shape_b) return 0;
  const double reach = std::visit([](const auto& s) { return s.bounding_radius(); }, *shape_a) +
                       std::visit([](const auto& s) { return s.bounding_radius(); }, *shape_b);

  Pose pa, pb;
  pa.position = read_vec3<Vec3>(in, 1.0);
  pa.orientation = read_orientation(in);
  pb.orientation = read_orientation(in);
  if (placement == 0) {  // anywhere
    pb.position = read_vec3<Vec3>(in, 1.0);
  } else if (placement == 1) {  // within the pair's reach: deep, shallow and separated
    pb.position = pa.position + reach * read_vec3<Vec3>(in, 1.0);
  } else {  // touching with common normal u, with a gap (or overlap) of order 1e-12 reach
    const bool saved = in.allow_non_finite;
    in.allow_non_finite = false;
    Vec3 u = read_vec3<Vec3>(in, 1.0);
    const double gap = in.scalar(1e-12) * reach;
    in.allow_non_finite = saved;
    const double scale = u.cwiseAbs().maxCoeff();
    u = scale > 0.0 ? Vec3((u / scale).normalized()) : Vec3(Vec3::UnitX());
    // B's support point along -u onto A's along u, then apart by the gap.
    const Vec3 contact_offset = std::visit(
        [&](const auto& a, const auto& b) {
          Pose at_origin = pb;
          at_origin.position = Vec3::Zero();
          return Vec3(world_support(a, pa, u) - world_support(b, at_origin, Vec3(-u)));
        },
        *shape_a, *shape_b);
    pb.position = contact_offset + gap * u;
  }
  std::vector<Vec3> probes;
  for (int k = 0; k < 2; ++k) {
    const double x = in.unit() - 0.5;
    const double y = in.unit() - 0.5;
    const double z = in.unit() - 0.5;
    const Vec3 p(x, y, z);
    if (p.norm() > 1e-3) probes.push_back(p.normalized());
  }

  const double accuracy = path_tolerance(*shape_a, *shape_b);
  std::visit([&](const auto& a, const auto& b) { check_pair(a, pa, b, pb, accuracy, probes); },
             *shape_a, *shape_b);

  // A wall: any point and normal, rejected or exact.
  const Vec3 point = read_vec3<Vec3>(in, 1.0);
  const Vec3 normal = read_vec3<Vec3>(in, 1.0);
  try {
    const Plane plane = Plane::through(pa.position + point, normal);
    GRAINPACK_FUZZ_REQUIRE(plane.normal.allFinite() && std::isfinite(plane.offset));
    GRAINPACK_FUZZ_REQUIRE(std::abs(plane.normal.norm() - 1.0) <= 1e-15);
    if (pa.position.allFinite()) {
      std::visit([&](const auto& a) { check_plane(a, pa, plane); }, *shape_a);
    }
  } catch (const std::invalid_argument&) {
    GRAINPACK_FUZZ_REQUIRE(!(pa.position + point).allFinite() || !normal.allFinite() ||
                           normal.isZero(0.0));
  }
  return 0;
}
