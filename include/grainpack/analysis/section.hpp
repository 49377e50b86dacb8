// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <iterator>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "grainpack/shapes/pose.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace grainpack {

using Vec2 = Eigen::Vector2d;

/// A cutting plane in the world frame: the points x with normal . (x - point) == 0. The normal
/// need not be unit; it must be finite and non-zero, and point finite (checked by plane_frame).
struct SectionPlane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
};

/// Orthonormal coordinates of a section plane: origin = the plane's point, unit normal, and
/// in-plane axes u, v with (u, v, normal) right-handed. Section coordinates (s, t) name the
/// world point origin + s u + t v; the basis depends on the normal only (Duff et al. 2017,
/// "Building an orthonormal basis, revisited", JCGT 6(1)), so all particles cut by one plane
/// share one 2D frame, as in a micrograph.
struct PlaneFrame {
  Vec3 origin;
  Vec3 normal;
  Vec3 u;
  Vec3 v;

  Vec2 to_plane(const Vec3& x) const {
    const Vec3 r = x - origin;
    return {r.dot(u), r.dot(v)};
  }
  Vec3 to_world(const Vec2& y) const { return origin + y.x() * u + y.y() * v; }
  double signed_distance(const Vec3& x) const { return normal.dot(x - origin); }
};

/// The frame of `plane`. Throws std::invalid_argument unless point and normal are finite and
/// the normal is non-zero.
inline PlaneFrame plane_frame(const SectionPlane& plane) {
  constexpr std::string_view where = "plane_frame";
  for (int i = 0; i < 3; ++i) {
    detail::require_finite(where, "plane.point[" + std::to_string(i) + "]", plane.point[i]);
    detail::require_finite(where, "plane.normal[" + std::to_string(i) + "]", plane.normal[i]);
  }
  const double scale = plane.normal.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) detail::throw_invalid(where, "|plane.normal|", 0.0, "> 0");
  const Vec3 n = (plane.normal / scale).normalized();  // rescaled first: no under- or overflow
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double b = n.x() * n.y() * a;
  PlaneFrame frame;
  frame.origin = plane.point;
  frame.normal = n;
  frame.u = Vec3(1.0 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
  frame.v = Vec3(b, sign + n.y() * n.y() * a, -n.y());
  return frame;
}

/// How a section was computed.
enum class SectionMethod {
  exact_polygon,  ///< polytope: the vertices are the exact section, area exact to rounding
  exact_conic,    ///< ellipsoid or sphere: area exact; the vertices are an inscribed polygon of
                  ///< the exact ellipse, for drawing
  tessellated,    ///< any other shape: section of an inscribed triangle mesh (area slightly low)
};

/// The cross-section of one particle by a plane, in the plane's 2D coordinates (PlaneFrame).
struct SectionPolygon {
  /// Convex polygon, counter-clockwise in (u, v), i.e. seen from the side the normal points to;
  /// no repeated or collinear vertices.
  std::vector<Vec2> vertices;
  double area = 0.0;            ///< area of the section (see method for its accuracy)
  Vec2 centroid = Vec2::Zero();  ///< centroid of the section
  SectionMethod method = SectionMethod::exact_polygon;
};

/// An exact elliptic section, in plane coordinates.
struct SectionEllipse {
  Vec2 centre = Vec2::Zero();
  double semi_major = 0.0;
  double semi_minor = 0.0;
  double angle = 0.0;  ///< of the major axis from the u axis, radians, in (-pi/2, pi/2]

  double area() const { return std::numbers::pi * semi_major * semi_minor; }
  /// Major-axis direction in plane coordinates.
  Vec2 major_axis() const { return {std::cos(angle), std::sin(angle)}; }
  /// `count` (>= 3) points on the ellipse, counter-clockwise, starting on the major axis.
  std::vector<Vec2> outline(int count) const {
    if (count < 3) detail::throw_invalid("SectionEllipse::outline", "count", count, ">= 3");
    const Vec2 major = major_axis();
    const Vec2 minor(-major.y(), major.x());
    std::vector<Vec2> points;
    points.reserve(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / count;
      points.push_back(centre + semi_major * std::cos(phi) * major +
                       semi_minor * std::sin(phi) * minor);
    }
    return points;
  }
};

/// Controls of section().
struct SectionOptions {
  /// Vertices of the drawing polygon of an elliptic section. Allowed: >= 3.
  int outline_vertices = 64;
  /// Tessellated path only: the mesh's longest edge, a length; 0 means bounding_radius / 16
  /// (area 0.1% low on average, 0.16% at worst, for a 3 : 2 : 1.5 ellipsoid; see the tests).
  /// Allowed: 0 or finite and > 0.
  double max_element_size = 0.0;
};

namespace detail {

/// The cutting plane in a body's frame: unit normal, the offset c (the plane is
/// normal . x == c) and the plane frame's origin and axes.
struct BodyPlane {
  Vec3 normal;
  double offset;
  Vec3 origin;
  Vec3 u;
  Vec3 v;

  Vec2 to_plane(const Vec3& x) const {
    const Vec3 r = x - origin;
    return {r.dot(u), r.dot(v)};
  }
};

inline BodyPlane body_plane(const PlaneFrame& frame, const Pose& pose, std::string_view where) {
  if (!pose.position.allFinite()) throw_invalid(where, "pose.position is not finite");
  const double norm = pose.orientation.norm();
  if (!(std::isfinite(norm) && norm > 0.0)) {
    throw_invalid(where, "|pose.orientation|", norm, "finite and > 0 (a rotation)");
  }
  const Mat3 to_body = pose.orientation.normalized().toRotationMatrix().transpose();
  BodyPlane plane;
  plane.normal = to_body * frame.normal;
  plane.origin = to_body * (frame.origin - pose.position);
  plane.u = to_body * frame.u;
  plane.v = to_body * frame.v;
  plane.offset = plane.normal.dot(plane.origin);
  return plane;
}

/// z component of (a - o) x (b - o).
inline double cross2(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// Convex hull of coplanar section points (Andrew's monotone chain), counter-clockwise, with
/// duplicates and collinear points dropped: a turn of less than 1e-12 of the points' extent
/// squared counts as straight. Fills `polygon` (area and centroid by the shoelace formula about
/// the first vertex); returns false if fewer than 3 vertices remain (no area).
inline bool convex_section(std::vector<Vec2> points, SectionPolygon& polygon) {
  if (points.size() < 3) return false;
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  Vec2 low = points.front(), high = points.front();
  for (const Vec2& p : points) low = low.cwiseMin(p), high = high.cwiseMax(p);
  const double extent = (high - low).norm();
  if (!(extent > 0.0)) return false;
  const double straight = 1e-12 * extent * extent;
  std::vector<Vec2> hull(2 * points.size());
  std::size_t k = 0;
  for (const Vec2& p : points) {  // lower chain
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], p) <= straight) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    const Vec2& p = points[i];
    while (k >= lower && cross2(hull[k - 2], hull[k - 1], p) <= straight) --k;
    hull[k++] = p;
  }
  hull.resize(k - 1);  // the last point repeats the first
  if (hull.size() < 3) return false;
  double twice_area = 0.0;
  Vec2 moment = Vec2::Zero();
  const Vec2& o = hull[0];
  for (std::size_t i = 1; i + 1 < hull.size(); ++i) {
    const double w = cross2(o, hull[i], hull[i + 1]);
    twice_area += w;
    moment += w * (o + hull[i] + hull[i + 1]);
  }
  if (!(twice_area > 0.0)) return false;
  polygon.area = 0.5 * twice_area;
  polygon.centroid = moment / (3.0 * twice_area);
  polygon.vertices = std::move(hull);
  return true;
}

/// Section points of a convex body given by vertices and edges (body frame): the vertices on
/// the plane, within `tolerance`, and the crossings of edges whose ends lie strictly on either
/// side. Snapping near-plane vertices onto the plane is what keeps a plane through a vertex
/// from producing near-duplicate points or 0/0 crossings.
template <class EdgeVisitor>
std::vector<Vec2> section_points(std::span<const Vec3> vertices, const BodyPlane& plane,
                                 double tolerance, EdgeVisitor&& for_each_edge) {
  std::vector<double> height(vertices.size());
  std::vector<Vec2> projected(vertices.size());
  std::vector<Vec2> points;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const double h = plane.normal.dot(vertices[i]) - plane.offset;
    height[i] = std::abs(h) <= tolerance ? 0.0 : h;
    projected[i] = plane.to_plane(vertices[i]);
    if (height[i] == 0.0) points.push_back(projected[i]);
  }
  for_each_edge([&](int a, int b) {  // each undirected edge once, a < b
    const double ha = height[static_cast<std::size_t>(a)];
    const double hb = height[static_cast<std::size_t>(b)];
    if ((ha < 0.0 && hb > 0.0) || (ha > 0.0 && hb < 0.0)) {
      const double t = ha / (ha - hb);  // in (0, 1): the signs differ
      const Vec2& pa = projected[static_cast<std::size_t>(a)];
      const Vec2& pb = projected[static_cast<std::size_t>(b)];
      points.push_back(pa + t * (pb - pa));
    }
  });
  return points;
}

/// Exact elliptic section of the ellipsoid x^T diag(a, b, c)^-2 x <= 1 (body frame) by a plane
/// normal . x == offset (unit normal). The section's centre is p0 = offset A^2 n / h^2, where
/// h^2 = n^T A^2 n (h is the support in direction n), and it is the ellipse
/// (y - y0)^T K (y - y0) <= 1 - (offset / h)^2 with K = B^T A^-2 B for the in-plane axes B.
inline std::optional<SectionEllipse> ellipsoid_section(const Vec3& semi_axes,
                                                       const BodyPlane& plane) {
  // Work in units of the longest semi-axis: no square under- or overflows.
  const double scale = semi_axes.maxCoeff();
  const Vec3 axes = semi_axes / scale;
  const Vec3 axes2 = axes.cwiseProduct(axes);
  const double offset = plane.offset / scale;
  const Vec3 stretched = axes.cwiseProduct(plane.normal);
  const double h = stretched.norm();
  const double ratio = offset / h;
  const double r2 = (1.0 - ratio) * (1.0 + ratio);
  if (!(r2 > 0.0)) return std::nullopt;
  const Vec3 centre = offset / (h * h) * axes2.cwiseProduct(plane.normal);  // scaled units
  const Vec3 inverse2 = axes2.cwiseInverse();
  const double p = plane.u.dot(inverse2.cwiseProduct(plane.u));
  const double q = plane.u.dot(inverse2.cwiseProduct(plane.v));
  const double r = plane.v.dot(inverse2.cwiseProduct(plane.v));
  const double mean = 0.5 * (p + r);
  const double half_gap = std::hypot(0.5 * (p - r), q);
  const double largest = mean + half_gap;
  const double smallest = (p * r - q * q) / largest;  // det / largest: no cancellation
  SectionEllipse ellipse;
  ellipse.centre = plane.to_plane(centre * scale);
  ellipse.semi_major = scale * std::sqrt(r2 / smallest);
  ellipse.semi_minor = scale * std::sqrt(r2 / largest);
  // The largest eigenvalue's axis is at 0.5 atan2(2q, p - r); the major axis is normal to it.
  double angle = 0.5 * std::atan2(2.0 * q, p - r) + 0.5 * std::numbers::pi;
  if (angle > 0.5 * std::numbers::pi) angle -= std::numbers::pi;
  ellipse.angle = angle;
  return ellipse;
}

inline SectionPolygon polygon_of(const SectionEllipse& ellipse, int outline_vertices) {
  SectionPolygon polygon;
  polygon.vertices = ellipse.outline(outline_vertices);
  polygon.area = ellipse.area();
  polygon.centroid = ellipse.centre;
  polygon.method = SectionMethod::exact_conic;
  return polygon;
}

inline void check_options(const SectionOptions& options, std::string_view where) {
  if (options.outline_vertices < 3) {
    throw_invalid(where, "options.outline_vertices", options.outline_vertices, ">= 3");
  }
  if (!(options.max_element_size == 0.0 ||
        (std::isfinite(options.max_element_size) && options.max_element_size > 0.0))) {
    throw_invalid(where, "options.max_element_size", options.max_element_size,
                  "0 (default) or finite and > 0");
  }
}

/// Relative snapping tolerance of section_points: a vertex within 1e-12 of the body's size of
/// the plane is on it (the area changes by about that fraction; rounding is ~1e-16).
inline constexpr double section_relative_tolerance = 1e-12;

}  // namespace detail

/// Exact elliptic section of an Ellipsoid placed by `pose`, or nullopt if the plane misses it
/// or only touches it.
inline std::optional<SectionEllipse> section_ellipse(const Ellipsoid& ellipsoid, const Pose& pose,
                                                     const SectionPlane& plane) {
  const PlaneFrame frame = plane_frame(plane);
  return detail::ellipsoid_section(ellipsoid.semi_axes(),
                                   detail::body_plane(frame, pose, "section_ellipse"));
}

/// Exact circular section of a Sphere (as a SectionEllipse with equal semi-axes, angle 0).
inline std::optional<SectionEllipse> section_ellipse(const Sphere& sphere, const Pose& pose,
                                                     const SectionPlane& plane) {
  const PlaneFrame frame = plane_frame(plane);
  detail::body_plane(frame, pose, "section_ellipse");  // checks the pose
  const double distance = frame.signed_distance(pose.position);
  const double ratio = distance / sphere.radius();
  const double r2 = (1.0 - ratio) * (1.0 + ratio);
  if (!(r2 > 0.0)) return std::nullopt;
  SectionEllipse circle;
  circle.centre = frame.to_plane(pose.position - distance * frame.normal);
  circle.semi_major = circle.semi_minor = sphere.radius() * std::sqrt(r2);
  return circle;
}

/// Section of a convex body given as a closed triangle mesh (body frame, e.g. from
/// tessellate), placed by `pose`: the convex hull of the mesh's crossings with the plane. For a
/// mesh inscribed in a convex shape the result lies inside the shape's true section.
inline std::optional<SectionPolygon> section(const TriangleMesh& mesh, const Pose& pose,
                                             const SectionPlane& plane) {
  constexpr std::string_view where = "section";
  const PlaneFrame frame = plane_frame(plane);
  const detail::BodyPlane body = detail::body_plane(frame, pose, where);
  detail::check_mesh_indices(mesh, "section");
  double size = 0.0;
  for (const Vec3& p : mesh.vertices) size = std::max(size, p.norm());
  if (!(std::abs(body.offset) <= size)) return std::nullopt;
  std::vector<Vec2> points = detail::section_points(
      mesh.vertices, body, detail::section_relative_tolerance * size, [&](auto&& visit) {
        for (const auto& t : mesh.triangles) {
          for (int k = 0; k < 3; ++k) {
            if (t[k] < t[(k + 1) % 3]) visit(t[k], t[(k + 1) % 3]);  // each edge once
          }
        }
      });
  SectionPolygon polygon;
  polygon.method = SectionMethod::tessellated;
  if (!detail::convex_section(std::move(points), polygon)) return std::nullopt;
  return polygon;
}

/// The cross-section of a particle `shape` placed by `pose` (body -> world) with `plane`, in
/// the plane's coordinates (plane_frame(plane)), or nullopt if the plane misses the particle or
/// meets it in less than an area (a point or a segment). A plane containing a face gives that
/// face. Chosen at compile time:
/// - Polytope: exact; the plane is intersected with every edge, vertices within
///   1e-12 of the size of the plane are taken as on it (no duplicates, no 0/0).
/// - Ellipsoid, Sphere: exact area and centre (section_ellipse); the vertices are an inscribed
///   outline of options.outline_vertices points.
/// - any other Shape: tessellate(shape, options.max_element_size) and cut the mesh; the mesh is
///   inscribed, so the area is low, by an error that falls as the element size squared (0.1%
///   on average, 0.16% at worst, at the default bounding_radius / 16 for a 3 : 2 : 1.5
///   ellipsoid; 0.4% / 0.7% at R / 8). Tessellating costs far more than cutting (about 0.1 s
///   against 0.2 ms at R / 16): for many sections of one shape, tessellate once and call
///   section(mesh, ...).
/// Throws std::invalid_argument for a bad plane, pose or options.
template <Shape S>
std::optional<SectionPolygon> section(const S& shape, const Pose& pose, const SectionPlane& plane,
                                      const SectionOptions& options = {}) {
  constexpr std::string_view where = "section";
  detail::check_options(options, where);
  if constexpr (Polytope<S>) {
    const PlaneFrame frame = plane_frame(plane);
    const detail::BodyPlane body = detail::body_plane(frame, pose, where);
    std::vector<Vec3> vertices;
    vertices.reserve(std::size(shape.vertices()));
    double size = 0.0;
    for (const auto& p : shape.vertices()) {
      vertices.push_back(Vec3(p));
      size = std::max(size, vertices.back().norm());
    }
    const double tolerance = detail::section_relative_tolerance * size;
    if (!(std::abs(body.offset) <= size + tolerance)) return std::nullopt;  // misses (or NaN)
    std::vector<Vec2> points =
        detail::section_points(vertices, body, tolerance, [&](auto&& visit) {
          for (const auto& face : shape.faces()) {
            const std::size_t n = std::size(face);
            for (std::size_t k = 0; k < n; ++k) {
              const int a = static_cast<int>(face[k]);
              const int b = static_cast<int>(face[(k + 1) % n]);
              if (a < b) visit(a, b);  // a closed surface lists each edge once each way
            }
          }
        });
    SectionPolygon polygon;
    polygon.method = SectionMethod::exact_polygon;
    if (!detail::convex_section(std::move(points), polygon)) return std::nullopt;
    return polygon;
  } else if constexpr (std::same_as<S, Ellipsoid> || std::same_as<S, Sphere>) {
    const std::optional<SectionEllipse> ellipse = section_ellipse(shape, pose, plane);
    if (!ellipse) return std::nullopt;
    return detail::polygon_of(*ellipse, options.outline_vertices);
  } else {
    // Reject by the bounding sphere before paying for the mesh.
    const PlaneFrame frame = plane_frame(plane);
    const detail::BodyPlane body = detail::body_plane(frame, pose, where);
    const double radius = shape.bounding_radius();
    if (!(std::abs(body.offset) <= radius)) return std::nullopt;
    const double element = options.max_element_size > 0.0 ? options.max_element_size
                                                          : radius / 16.0;
    return section(tessellate(shape, element), pose, plane);
  }
}

}  // namespace grainpack
