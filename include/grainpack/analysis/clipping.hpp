// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// The parts of particles inside a window: the volume of a posed particle inside an axis-aligned
// box, and the area of its plane section inside a convex polygon. These make packing fractions
// and section area fractions exact where the geometry allows it:
// - polytopes: the polyhedron is clipped by the box's six planes (exact to rounding), the
//   section polygon by the window (exact);
// - spheres and ellipsoids: the section area inside the window is exact (an affine map takes
//   the ellipse to the unit disc, whose intersection with a polygon has a closed form), and the
//   volume inside the box is its integral across the box, by adaptive Gauss-Kronrod (15-point)
//   quadrature to 1e-12 of the particle's volume (one rule, exact, when only one pair of
//   parallel box faces cuts the particle: the section area is then quadratic);
// - any other shape: its tessellated mesh (MeshCache, or bounding radius / 16) is clipped, and
//   the kept fraction of the mesh volume multiplies the shape's exact volume, so the mesh's
//   inscribed-volume deficit cancels to first order.

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <iterator>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/analysis/section.hpp"
#include "grainpack/analysis/structure.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "grainpack/shapes/pose.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace grainpack {

namespace detail {

template <class S>
concept SphereOrEllipsoid = std::same_as<S, Sphere> || std::same_as<S, Ellipsoid>;

template <SphereOrEllipsoid S>
Vec3 semi_axes_of(const S& shape) {
  if constexpr (std::same_as<S, Sphere>) {
    return Vec3::Constant(shape.radius());
  } else {
    return shape.semi_axes();
  }
}

/// Signed area of a polygon (shoelace, about its first vertex); > 0 when counter-clockwise.
inline double signed_area(std::span<const Vec2> polygon) {
  if (polygon.size() < 3) return 0.0;
  double twice = 0.0;
  const Vec2& o = polygon[0];
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) twice += cross2(o, polygon[i], polygon[i + 1]);
  return 0.5 * twice;
}

/// The part of `polygon` on the left of the directed line a -> b (Sutherland-Hodgman step).
inline std::vector<Vec2> clip_left_of(const std::vector<Vec2>& polygon, const Vec2& a, const Vec2& b) {
  std::vector<Vec2> out;
  const std::size_t n = polygon.size();
  if (n == 0) return out;
  out.reserve(n + 1);
  const double scale = (b - a).norm();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& p = polygon[k];
    const Vec2& q = polygon[(k + 1) % n];
    const double dp = cross2(a, b, p) / scale, dq = cross2(a, b, q) / scale;  // > 0: inside
    if (dp >= 0.0) out.push_back(p);
    if ((dp > 0.0 && dq < 0.0) || (dp < 0.0 && dq > 0.0)) out.push_back(p + (dp / (dp - dq)) * (q - p));
  }
  return out;
}

/// Signed area of the unit disc (centred at the origin) inside the triangle (0, a, b): the
/// segment a-b is split where it crosses the circle; pieces inside add their triangle, pieces
/// outside their circular sector (half the signed angle they subtend).
inline double disc_triangle_area(const Vec2& a, const Vec2& b) {
  std::array<Vec2, 4> points;
  int count = 0;
  points[count++] = a;
  const Vec2 d = b - a;
  const double qa = d.squaredNorm(), qb = a.dot(d), qc = a.squaredNorm() - 1.0;
  const double discriminant = qb * qb - qa * qc;
  if (qa > 0.0 && discriminant > 0.0) {
    const double root = std::sqrt(discriminant);
    for (const double s : {(-qb - root) / qa, (-qb + root) / qa}) {
      if (s > 0.0 && s < 1.0) points[count++] = a + s * d;
    }
  }
  points[count++] = b;
  double area = 0.0;
  for (int k = 0; k + 1 < count; ++k) {
    const Vec2& p = points[k];
    const Vec2& q = points[k + 1];
    const double cross = p.x() * q.y() - p.y() * q.x();
    // Strictly inside: a segment tangent to the circle (midpoint on it) is outside.
    if ((0.5 * (p + q)).squaredNorm() < 1.0) {
      area += 0.5 * cross;
    } else {
      area += 0.5 * std::atan2(cross, p.dot(q));
    }
  }
  return area;
}

/// Area of the unit disc inside a convex counter-clockwise polygon (exact to rounding).
inline double unit_disc_polygon_area(std::span<const Vec2> polygon) {
  double area = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    area += disc_triangle_area(polygon[k], polygon[(k + 1) % polygon.size()]);
  }
  return std::max(0.0, area);
}

/// Adaptive Gauss-Kronrod (7-15 points; QUADPACK's QK15 nodes and weights) integral of f over
/// [a, b] to an absolute error estimate |K15 - G7| <= tolerance, bisecting with half the
/// tolerance per half; depth at most 50.
template <class F>
double integrate_adaptive(F& f, double a, double b, double tolerance, int depth = 0) {
  static constexpr std::array<double, 8> node{
      0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
      0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
      0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
      0.207784955007898467600689403773245, 0.0};
  static constexpr std::array<double, 8> kronrod{
      0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
      0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
      0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
      0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
  static constexpr std::array<double, 4> gauss{  // at node[1], node[3], node[5], node[7]
      0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
      0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
  const double centre = 0.5 * (a + b), half = 0.5 * (b - a);
  const double fc = f(centre);
  double k15 = kronrod[7] * fc, g7 = gauss[3] * fc;
  for (int i = 0; i < 7; ++i) {
    const double sum = f(centre - half * node[i]) + f(centre + half * node[i]);
    k15 += kronrod[i] * sum;
    if (i % 2 == 1) g7 += gauss[i / 2] * sum;
  }
  k15 *= half;
  g7 *= half;
  if (std::abs(k15 - g7) <= tolerance || depth >= 50) return k15;
  return integrate_adaptive(f, a, centre, 0.5 * tolerance, depth + 1) +
         integrate_adaptive(f, centre, b, 0.5 * tolerance, depth + 1);
}

using Face3 = std::vector<Vec3>;

/// Keeps the part of a closed convex polyhedron (faces counter-clockwise from outside) where
/// normal . x <= offset (unit normal); points within `tolerance` of the plane count as on it.
/// The cut is closed by the convex hull of the points on the plane.
inline std::vector<Face3> clip_faces(const std::vector<Face3>& faces, const Vec3& normal,
                                     double offset, double tolerance) {
  std::vector<Face3> out;
  std::vector<Vec3> cap;
  bool face_in_plane = false;
  const auto height = [&](const Vec3& p) {
    const double h = normal.dot(p) - offset;
    return std::abs(h) <= tolerance ? 0.0 : h;
  };
  for (const Face3& face : faces) {
    Face3 kept;
    const std::size_t n = face.size();
    bool all_on = true;
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3& p = face[k];
      const Vec3& q = face[(k + 1) % n];
      const double hp = height(p), hq = height(q);
      all_on = all_on && hp == 0.0;
      if (hp <= 0.0) kept.push_back(p);
      if (hp == 0.0) cap.push_back(p);
      if ((hp < 0.0 && hq > 0.0) || (hp > 0.0 && hq < 0.0)) {
        const Vec3 x = p + (hp / (hp - hq)) * (q - p);
        kept.push_back(x);
        cap.push_back(x);
      }
    }
    if (kept.size() >= 3) out.push_back(std::move(kept));
    face_in_plane = face_in_plane || all_on;
  }
  // A face lying in the plane already closes the solid there (or is all that is left).
  if (!face_in_plane && cap.size() >= 3) {
    const PlaneFrame frame = plane_frame(SectionPlane{normal * offset, normal});
    std::vector<Vec2> points;
    points.reserve(cap.size());
    for (const Vec3& p : cap) points.push_back(frame.to_plane(p));
    SectionPolygon polygon;
    if (convex_section(std::move(points), polygon)) {  // counter-clockwise about +normal
      Face3 face;
      face.reserve(polygon.vertices.size());
      for (const Vec2& y : polygon.vertices) face.push_back(frame.to_world(y));
      out.push_back(std::move(face));
    }
  }
  if (out.size() < 4) out.clear();  // no closed solid has fewer than four faces
  return out;
}

/// Volume of a closed outward polyhedron given by its faces (divergence theorem, signed
/// tetrahedra from `origin`).
inline double faces_volume(const std::vector<Face3>& faces, const Vec3& origin) {
  CompensatedSum sum;
  for (const Face3& face : faces) {
    const Vec3 a = face[0] - origin;
    for (std::size_t k = 1; k + 1 < face.size(); ++k) {
      sum.add(a.dot((face[k] - origin).cross(face[k + 1] - origin)));
    }
  }
  return sum.value() / 6.0;
}

template <Polytope S>
std::vector<Face3> world_faces(const S& shape, const Pose& pose) {
  const Mat3 rotation = pose.orientation.normalized().toRotationMatrix();
  std::vector<Vec3> vertices;
  for (const auto& p : shape.vertices()) vertices.push_back(pose.position + rotation * Vec3(p));
  std::vector<Face3> faces;
  for (const auto& face : shape.faces()) {
    Face3 f;
    for (const auto index : face) f.push_back(vertices[static_cast<std::size_t>(index)]);
    faces.push_back(std::move(f));
  }
  return faces;
}

inline std::vector<Face3> world_faces(const TriangleMesh& mesh, const Pose& pose) {
  const Mat3 rotation = pose.orientation.normalized().toRotationMatrix();
  std::vector<Face3> faces;
  faces.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    faces.push_back({pose.position + rotation * mesh.vertices[t[0]],
                     pose.position + rotation * mesh.vertices[t[1]],
                     pose.position + rotation * mesh.vertices[t[2]]});
  }
  return faces;
}

/// Volume of the polyhedron `faces` (world frame, of size `size`) inside `box`.
inline double faces_volume_in_box(std::vector<Face3> faces, const Eigen::AlignedBox3d& box,
                                  double size) {
  const double tolerance = section_relative_tolerance * size;
  for (int a = 0; a < 3 && !faces.empty(); ++a) {
    faces = clip_faces(faces, Vec3::Unit(a), box.max()[a], tolerance);
    if (!faces.empty()) faces = clip_faces(faces, -Vec3::Unit(a), -box.min()[a], tolerance);
  }
  if (faces.empty()) return 0.0;
  return std::max(0.0, faces_volume(faces, box.center()));
}

/// Volume of an ellipsoid x^T M x <= 1 about `pose.position` (M = R diag(axes)^-2 R^T) inside
/// `box`: the integral across the box of the area of its section inside the box's rectangle.
inline double ellipsoid_volume_in_box(const Vec3& semi_axes, const Pose& pose,
                                      const Eigen::AlignedBox3d& box, const Eigen::AlignedBox3d& bounds,
                                      double volume) {
  const Mat3 rotation = pose.orientation.normalized().toRotationMatrix();
  const Vec3 axes2 = semi_axes.cwiseProduct(semi_axes);
  const Mat3 p = rotation * axes2.asDiagonal() * rotation.transpose();                 // M^-1
  const Mat3 m = rotation * axes2.cwiseInverse().asDiagonal() * rotation.transpose();  // M
  const Vec3& c = pose.position;
  // Integrate along an axis whose box faces cut the particle: if it is the only one, the
  // section area is a quadratic in the offset and one rule is exact.
  std::array<bool, 3> cut{};
  int k = 0, cuts = 0;
  for (int a = 0; a < 3; ++a) {
    cut[a] = bounds.min()[a] < box.min()[a] || bounds.max()[a] > box.max()[a];
    if (cut[a] && cuts++ == 0) k = a;
  }
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const double pkk = p(k, k);
  const double lo = std::max(box.min()[k], bounds.min()[k]) - c[k];
  const double hi = std::min(box.max()[k], bounds.max()[k]) - c[k];
  if (!(hi > lo)) return 0.0;
  const double gi = p(i, k) / pkk, gj = p(j, k) / pkk;  // the conjugate diameter's direction
  const double l11 = std::sqrt(m(i, i));
  const double l21 = m(i, j) / l11;
  const double l22 = std::sqrt(std::max(0.0, m(j, j) - l21 * l21));
  // The rectangle, trimmed to the particle's bounds (same intersection, better conditioned).
  const double i0 = std::max(box.min()[i], bounds.min()[i]), i1 = std::min(box.max()[i], bounds.max()[i]);
  const double j0 = std::max(box.min()[j], bounds.min()[j]), j1 = std::min(box.max()[j], bounds.max()[j]);
  if (!(i1 > i0 && j1 > j0)) return 0.0;
  const std::array<Vec2, 4> corners{Vec2(i0, j0), Vec2(i1, j0), Vec2(i1, j1), Vec2(i0, j1)};
  auto area = [&](double t) {
    const double r2 = 1.0 - t * t / pkk;
    if (!(r2 > 0.0)) return 0.0;
    const double r = std::sqrt(r2);
    const Vec2 centre(c[i] + t * gi, c[j] + t * gj);
    std::array<Vec2, 4> u;
    for (int n = 0; n < 4; ++n) {
      const Vec2 d = corners[n] - centre;
      u[n] = Vec2(l11 * d.x() + l21 * d.y(), l22 * d.y()) / r;  // L^T d / r: the unit disc
    }
    return r2 / (l11 * l22) * unit_disc_polygon_area(u);
  };
  return integrate_adaptive(area, lo, hi, 1e-12 * volume);
}

}  // namespace detail

/// Volume of `shape` placed by `pose` inside the axis-aligned `box` (see the top of this file for
/// the method per shape kind). `mesh`, for shapes that are neither polytopes nor ellipsoids, is
/// the shape's body-frame mesh (e.g. from a MeshCache); null tessellates at bounding radius / 16.
template <Shape S>
double volume_in_box(const S& shape, const Pose& pose, const Eigen::AlignedBox3d& box,
                     const TriangleMesh* mesh = nullptr) {
  const double volume = shape.volume();
  const Eigen::AlignedBox3d bounds = world_bounds(shape, pose);
  if (box.contains(bounds)) return volume;
  if (bounds.intersection(box).isEmpty()) return 0.0;
  const double size = shape.bounding_radius();
  if constexpr (Polytope<S>) {
    return std::min(volume, detail::faces_volume_in_box(detail::world_faces(shape, pose), box, size));
  } else if constexpr (detail::SphereOrEllipsoid<S>) {
    return std::min(volume, detail::ellipsoid_volume_in_box(detail::semi_axes_of(shape), pose, box,
                                                            bounds, volume));
  } else {
    TriangleMesh own;
    if (mesh == nullptr) {
      own = tessellate(shape, std::max(size / 16.0, min_element_size(shape)));
      mesh = &own;
    }
    const double mesh_volume = enclosed_volume(*mesh);
    if (!(mesh_volume > 0.0)) return 0.0;
    const double kept = detail::faces_volume_in_box(detail::world_faces(*mesh, pose), box, size);
    return std::min(volume, volume * (kept / mesh_volume));
  }
}

/// The polygon where `plane` cuts `box`, counter-clockwise in the plane's coordinates
/// (plane_frame), or empty if the plane misses it or only touches it.
inline std::vector<Vec2> box_section(const Eigen::AlignedBox3d& box, const SectionPlane& plane) {
  const PlaneFrame frame = plane_frame(plane);
  std::array<Vec3, 8> corner;
  for (int n = 0; n < 8; ++n) {
    corner[n] = Vec3((n & 1) ? box.max().x() : box.min().x(), (n & 2) ? box.max().y() : box.min().y(),
                     (n & 4) ? box.max().z() : box.min().z());
  }
  const double tolerance = detail::section_relative_tolerance * box.diagonal().norm();
  std::array<double, 8> height;
  std::vector<Vec2> points;
  for (int n = 0; n < 8; ++n) {
    const double h = frame.signed_distance(corner[n]);
    height[n] = std::abs(h) <= tolerance ? 0.0 : h;
    if (height[n] == 0.0) points.push_back(frame.to_plane(corner[n]));
  }
  for (int a = 0; a < 8; ++a) {
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (a & bit) continue;
      const int b = a | bit;  // the 12 edges: corners differing in one coordinate
      if ((height[a] < 0.0 && height[b] > 0.0) || (height[a] > 0.0 && height[b] < 0.0)) {
        const double t = height[a] / (height[a] - height[b]);
        points.push_back(frame.to_plane(corner[a] + t * (corner[b] - corner[a])));
      }
    }
  }
  SectionPolygon polygon;
  if (!detail::convex_section(std::move(points), polygon)) return {};
  return polygon.vertices;
}

/// The part of `polygon` inside the convex counter-clockwise `window` (any polygon; an empty
/// window clips nothing).
inline std::vector<Vec2> clip_polygon(std::vector<Vec2> polygon, std::span<const Vec2> window) {
  for (std::size_t k = 0; k < window.size() && polygon.size() >= 3; ++k) {
    polygon = detail::clip_left_of(polygon, window[k], window[(k + 1) % window.size()]);
  }
  if (polygon.size() < 3) polygon.clear();
  return polygon;
}

/// A particle's section inside a window of its plane.
struct ClippedSection {
  std::vector<Vec2> outline;  ///< counter-clockwise, plane coordinates; inscribed for ellipses
  double area = 0.0;          ///< exact for polytopes, spheres and ellipsoids
  SectionMethod method = SectionMethod::exact_polygon;
};

/// The section of `shape` placed by `pose` with `plane`, inside the convex counter-clockwise
/// `window` (plane coordinates; empty: no window), or nullopt if nothing with an area is left.
/// `mesh` serves shapes that are neither polytopes nor ellipsoids (null: tessellated at
/// bounding radius / 16, which costs far more than the cut).
template <Shape S>
std::optional<ClippedSection> clipped_section(const S& shape, const Pose& pose,
                                              const SectionPlane& plane,
                                              std::span<const Vec2> window,
                                              const TriangleMesh* mesh = nullptr,
                                              int outline_vertices = 64) {
  ClippedSection out;
  if constexpr (detail::SphereOrEllipsoid<S>) {
    const std::optional<SectionEllipse> ellipse = section_ellipse(shape, pose, plane);
    if (!ellipse) return std::nullopt;
    out.method = SectionMethod::exact_conic;
    out.outline = clip_polygon(ellipse->outline(outline_vertices), window);
    if (window.empty()) {
      out.area = ellipse->area();
    } else {
      // To the unit disc: rotate by -angle about the centre, divide by the semi-axes.
      const Vec2 major = ellipse->major_axis();
      std::vector<Vec2> mapped;
      mapped.reserve(window.size());
      for (const Vec2& w : window) {
        const Vec2 d = w - ellipse->centre;
        mapped.emplace_back(d.dot(major) / ellipse->semi_major,
                            (major.x() * d.y() - major.y() * d.x()) / ellipse->semi_minor);
      }
      out.area = ellipse->semi_major * ellipse->semi_minor * detail::unit_disc_polygon_area(mapped);
    }
  } else {
    std::optional<SectionPolygon> polygon;
    if constexpr (Polytope<S>) {
      polygon = section(shape, pose, plane);
    } else {
      if (mesh != nullptr) {
        polygon = section(*mesh, pose, plane);
      } else {
        polygon = section(shape, pose, plane);
      }
    }
    if (!polygon) return std::nullopt;
    out.method = polygon->method;
    if (window.empty()) {
      out.outline = std::move(polygon->vertices);
      out.area = polygon->area;
    } else {
      out.outline = clip_polygon(std::move(polygon->vertices), window);
      out.area = detail::signed_area(out.outline);
    }
  }
  if (!(out.area > 0.0)) return std::nullopt;
  return out;
}

}  // namespace grainpack
