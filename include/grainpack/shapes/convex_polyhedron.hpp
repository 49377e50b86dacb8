// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>  // cross()

#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/detail/hull.hpp"

namespace grainpack {

namespace detail {

/// "(x, y, z)" for messages.
inline std::string coordinates_text(const Vec3& p) {
  std::string text = "(";
  text.append(to_text(p.x())).append(", ").append(to_text(p.y())).append(", ");
  return text.append(to_text(p.z())).append(")");
}

/// Rejects point sets without volume, measured against their extent: a set thinner than
/// `relative_thickness` times its size counts as flat. Extreme points are found greedily
/// (farthest from a point, from a line, from a plane), so the thickness is estimated within a
/// small factor, which is all a tolerance needs.
template <class = void>  // a template: compiled only where called
void require_full_dimension(std::span<const Vec3> points, std::string_view where,
                            double relative_thickness) {
  const Vec3 origin = points[0];
  std::size_t far = 0;
  double extent = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double distance = (points[i] - origin).norm();
    if (distance > extent) extent = distance, far = i;
  }
  if (!(extent > 0.0)) {
    throw_invalid(where, "all " + std::to_string(points.size()) +
                             " points are identical (zero volume); a solid needs 4 points not in "
                             "one plane");
  }
  const Vec3 axis = (points[far] - origin) / extent;
  std::size_t off_line = 0;
  double line_distance = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 r = points[i] - origin;
    const double distance = (r - axis * axis.dot(r)).norm();
    if (distance > line_distance) line_distance = distance, off_line = i;
  }
  if (!(line_distance > relative_thickness * extent)) {
    throw_invalid(where, "all " + std::to_string(points.size()) +
                             " points are collinear (zero volume); a solid needs 4 points not in "
                             "one plane");
  }
  const Vec3 normal = axis.cross(points[off_line] - origin).normalized();
  double plane_distance = 0.0;
  for (const Vec3& p : points) plane_distance = std::max(plane_distance, std::abs(normal.dot(p - origin)));
  if (!(plane_distance > relative_thickness * extent)) {
    throw_invalid(where, "all " + std::to_string(points.size()) +
                             " points are coplanar (zero volume; thickness / extent = " +
                             to_text(plane_distance / extent) + ", tolerance " +
                             to_text(relative_thickness) +
                             "); a solid needs 4 points not in one plane");
  }
}

}  // namespace detail

/// A convex polyhedron: vertices in the body frame (origin at the centroid), polygonal faces
/// counter-clockwise seen from outside, and the derived data a DEM code needs.
///
/// Mass properties are exact for the polyhedron (divergence theorem over a fan triangulation of
/// each face; Tonon 2004, J. Math. Stat. 1:8-11; Eberly, "Polyhedral Mass Properties", 2002).
/// Validated on construction; immutable afterwards.
class ConvexPolyhedron {
 public:
  /// Above this vertex count, support() climbs the vertex graph instead of scanning.
  static constexpr std::size_t hill_climbing_threshold = 32;
  /// Tolerance of the validation, relative to the size of the polyhedron (largest distance of a
  /// vertex from the vertex mean): planarity, convexity, and flatness of point sets. Vertices
  /// given far from the origin get the rounding of their coordinates on top (coordinate_slack).
  static constexpr double relative_tolerance = 1e-9;
  /// Added to the validation tolerance, in units of the largest vertex coordinate: a body of
  /// size L placed at distance D cannot be planar to better than the rounding of D, and that
  /// rounding exceeds 1e-9 L once D > 1e6 L or so.
  static constexpr double coordinate_slack = 4.0 * std::numeric_limits<double>::epsilon();

  /// Convex hull of `points` (qhull, coplanar facets merged into polygons; interior and
  /// duplicated points are ignored). Throws std::invalid_argument for fewer than 4 points, a
  /// non-finite coordinate (naming the point), points without volume (identical, collinear,
  /// coplanar) and any qhull failure.
  template <class = void>  // a template: qhull's hull is compiled only where called
  static ConvexPolyhedron from_points(std::span<const Vec3> points) {
    constexpr std::string_view where = "ConvexPolyhedron::from_points";
    if (points.size() < 4) {
      detail::throw_invalid(where, "point count", static_cast<double>(points.size()),
                            "at least 4 points not in one plane");
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!points[i].allFinite()) {
        detail::throw_invalid(where, "point " + std::to_string(i) + " = " +
                                         detail::coordinates_text(points[i]) +
                                         " is not finite; every coordinate must be finite");
      }
    }
    // Work on coordinates of order 1 (translated to the bounding-box centre, scaled by a power
    // of two), so that neither qhull nor the flatness test overflows or underflows. The
    // polyhedron keeps exact copies of the input points.
    Vec3 low = points[0], high = points[0];
    for (const Vec3& p : points) low = low.cwiseMin(p), high = high.cwiseMax(p);
    const Vec3 centre = 0.5 * low + 0.5 * high;
    const double half_extent = (0.5 * high - 0.5 * low).maxCoeff();
    const double scale = half_extent > 0.0 ? std::ldexp(1.0, -std::ilogb(half_extent)) : 1.0;
    std::vector<Vec3> normalised;
    normalised.reserve(points.size());
    for (const Vec3& p : points) normalised.push_back((p - centre) * scale);
    detail::require_full_dimension(normalised, where, relative_tolerance);
    const detail::ConvexHull hull = detail::convex_hull(normalised, where);
    std::vector<Vec3> vertices;
    vertices.reserve(hull.vertex_indices.size());
    for (const int i : hull.vertex_indices) vertices.push_back(points[static_cast<std::size_t>(i)]);
    try {
      return ConvexPolyhedron(std::move(vertices), hull.faces);
    } catch (const std::invalid_argument& error) {
      detail::throw_invalid(where, std::string("the hull failed validation: ") + error.what());
    }
  }

  /// From vertices (input frame) and faces listed counter-clockwise seen from outside. Throws
  /// std::invalid_argument unless the faces are in range, planar, form a closed oriented
  /// manifold of genus 0 using every vertex, and bound a convex solid of positive volume.
  /// The vertices are translated so that the centroid is the origin; see centroid_offset().
  ConvexPolyhedron(std::vector<Vec3> vertices, std::vector<std::vector<int>> faces)
      : vertices_(std::move(vertices)), faces_(std::move(faces)) {
    const double tolerance = validate();
    build(Vec3::Zero());
    validate_face_planes(tolerance);
  }

  /// Farthest vertex in direction d; finite for every d (a vertex for d == 0 or non-finite d).
  Vec3 support(const Vec3& d) const {
    return vertices_.size() > hill_climbing_threshold ? support_by_hill_climbing(d)
                                                       : support_by_scan(d);
  }
  /// support() by a linear scan over all vertices.
  Vec3 support_by_scan(const Vec3& d) const {
    // Rescale first: products with tiny or huge |d| would underflow or overflow.
    const double scale = d.cwiseAbs().maxCoeff();
    if (!(scale > 0.0 && scale < std::numeric_limits<double>::infinity())) return vertices_[0];
    return vertices_[argmax_by_scan(d / scale)];
  }
  /// support() by steepest ascent over vertices sharing a face, from the best of the six
  /// axis-extreme vertices. A vertex no face-neighbour improves on is a global maximum, because
  /// the directions to those neighbours span its tangent cone.
  Vec3 support_by_hill_climbing(const Vec3& d) const {
    const double scale = d.cwiseAbs().maxCoeff();
    if (!(scale > 0.0 && scale < std::numeric_limits<double>::infinity())) return vertices_[0];
    const Vec3 u = d / scale;
    int current = start_vertices_[0];
    double best = vertices_[static_cast<std::size_t>(current)].dot(u);
    for (const int start : start_vertices_) {
      const double value = vertices_[static_cast<std::size_t>(start)].dot(u);
      if (value > best) best = value, current = start;
    }
    for (;;) {
      int next = current;
      const auto c = static_cast<std::size_t>(current);
      for (int k = climb_begin_[c]; k < climb_begin_[c + 1]; ++k) {
        const int candidate = climb_list_[static_cast<std::size_t>(k)];
        const double value = vertices_[static_cast<std::size_t>(candidate)].dot(u);
        if (value > best) best = value, next = candidate;
      }
      if (next == current) return vertices_[c];
      current = next;
    }
  }

  double volume() const { return volume_; }
  double surface_area() const { return surface_area_; }
  /// Inertia tensor about the centroid for density 1 (length^5), body frame.
  Mat3 unit_density_inertia() const { return inertia_; }
  /// Largest vertex distance from the centroid (tight).
  double bounding_radius() const { return bounding_radius_; }

  /// Vertices in the body frame (centroid at the origin).
  const std::vector<Vec3>& vertices() const { return vertices_; }
  /// Faces as vertex indices, counter-clockwise seen from outside.
  const std::vector<std::vector<int>>& faces() const { return faces_; }
  /// Unit outward normal of each face.
  const std::vector<Vec3>& face_normals() const { return face_normals_; }
  /// Plane offset of each face: the face lies in n . x = offset (> 0: the centroid is inside).
  const std::vector<double>& face_offsets() const { return face_offsets_; }
  /// Each edge once, as vertex indices {a, b} with a < b, sorted.
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }
  /// The faces on either side of each edge of edges(): {the face whose loop runs a -> b, the
  /// face whose loop runs b -> a}. Kept so that contact queries need not rebuild it.
  const std::vector<std::array<int, 2>>& edge_faces() const { return edge_faces_; }
  /// Vertices joined to each vertex by an edge, sorted.
  const std::vector<std::vector<int>>& vertex_neighbors() const { return vertex_neighbors_; }
  /// Centroid in the frame of the input vertices or points: input = body + centroid_offset().
  Vec3 centroid_offset() const { return centroid_offset_; }

  /// Everything construction rounds, for a bit-for-bit copy elsewhere (a checkpoint read in
  /// another process): rebuilding from the vertices alone recentres them and recomputes the face
  /// planes, which can come out an ulp off, and a scaled() copy keeps its prototype's planes.
  struct ExactData {
    std::vector<Vec3> vertices;  ///< body frame
    std::vector<std::vector<int>> faces;
    std::vector<Vec3> face_normals;
    std::vector<double> face_offsets;
    Vec3 centroid_offset = Vec3::Zero();
    Mat3 unit_density_inertia = Mat3::Zero();
    double volume = 0.0;
    double surface_area = 0.0;
    double bounding_radius = 0.0;
  };
  ExactData exact_data() const {
    return {vertices_, faces_, face_normals_, face_offsets_, centroid_offset_,
            inertia_, volume_, surface_area_, bounding_radius_};
  }
  /// The polyhedron whose exact_data() this is, bit for bit. Validated as the constructor
  /// validates; the vertices must be centred on their centroid and the stored planes and mass
  /// properties agree with those the vertices give (relative 1e-9): std::invalid_argument
  /// otherwise.
  static ConvexPolyhedron from_exact_data(ExactData data) {
    constexpr std::string_view where = "ConvexPolyhedron::from_exact_data";
    if (data.face_normals.size() != data.faces.size() || data.face_offsets.size() != data.faces.size()) {
      detail::throw_invalid(where, "face_normals and face_offsets need one entry per face (" +
                                       std::to_string(data.faces.size()) + ")");
    }
    ConvexPolyhedron p(data.vertices, std::move(data.faces));
    const double length = p.bounding_radius_;
    const auto agree = [&](double stored, double rebuilt, double tolerance, const char* what) {
      if (!(std::abs(stored - rebuilt) <= tolerance)) {
        detail::throw_invalid(where, std::string(what) + " " + detail::to_text(stored) +
                                         " disagrees with the vertices' " + detail::to_text(rebuilt));
      }
    };
    if (!data.centroid_offset.allFinite()) detail::throw_invalid(where, "the centroid offset is not finite");
    for (int k = 0; k < 3; ++k) agree(0.0, p.centroid_offset_[k], 1e-9 * length, "body-frame centroid");
    agree(data.volume, p.volume_, 1e-9 * p.volume_, "volume");
    agree(data.surface_area, p.surface_area_, 1e-9 * p.surface_area_, "surface area");
    agree(data.bounding_radius, p.bounding_radius_, 1e-9 * length, "bounding radius");
    const double inertia_scale = p.inertia_.cwiseAbs().maxCoeff();
    for (int k = 0; k < 9; ++k) {
      agree(data.unit_density_inertia(k), p.inertia_(k), 1e-9 * inertia_scale, "inertia");
    }
    // Planes more loosely: a scaled() copy's come from its prototype, and a narrow face's normal
    // is ill-conditioned.
    for (std::size_t f = 0; f < p.faces_.size(); ++f) {
      for (int k = 0; k < 3; ++k) agree(data.face_normals[f][k], p.face_normals_[f][k], 1e-6, "face normal");
      agree(data.face_offsets[f], p.face_offsets_[f], 1e-6 * length, "face offset");
    }
    p.vertices_ = std::move(data.vertices);
    p.face_normals_ = std::move(data.face_normals);
    p.face_offsets_ = std::move(data.face_offsets);
    p.centroid_offset_ = data.centroid_offset;
    p.inertia_ = data.unit_density_inertia;
    p.volume_ = data.volume;
    p.surface_area_ = data.surface_area;
    p.bounding_radius_ = data.bounding_radius;
    p.validate_face_planes(p.validate());  // the stored planes hold the stored vertices
    p.find_start_vertices();
    return p;
  }

  /// The polyhedron scaled by `factor` (finite, > 0) about the origin of the input frame, so
  /// the centroid offset scales too.
  ConvexPolyhedron scaled(double factor) const {
    detail::require_positive("ConvexPolyhedron::scaled", "factor", factor);
    // Scale the validated tables rather than rebuild them: a rebuild recomputes every face
    // normal, and the normal of a sliver face is ill-conditioned, so its plane could come out
    // inconsistent with its vertices. Products in sequence: no spurious over- or underflow.
    ConvexPolyhedron result = *this;
    for (Vec3& v : result.vertices_) v *= factor;
    for (double& offset : result.face_offsets_) offset *= factor;
    result.centroid_offset_ = centroid_offset_ * factor;
    result.bounding_radius_ = bounding_radius_ * factor;
    result.surface_area_ = surface_area_ * factor * factor;
    result.volume_ = volume_ * factor * factor * factor;
    result.inertia_ = inertia_ * factor * factor * factor * factor * factor;
    result.require_representable_mass_properties();
    return result;
  }

 private:
  static std::string edge_text(int a, int b) {
    std::string text = "edge (";
    return text.append(std::to_string(a)).append(", ").append(std::to_string(b)).append(")");
  }

  // Length scale of the validation: largest distance of a vertex from the vertex mean.
  double size_scale() const {
    Vec3 mean = Vec3::Zero();
    for (const Vec3& v : vertices_) mean += v;
    mean /= static_cast<double>(vertices_.size());
    double scale = 0.0;
    for (const Vec3& v : vertices_) scale = std::max(scale, (v - mean).stableNorm());
    return scale;
  }

  // Twice the vector area of a polygon (Newell's method; exact for planar polygons).
  Vec3 newell_vector(const std::vector<int>& face) const {
    Vec3 sum = Vec3::Zero();
    const Vec3& origin = vertices_[static_cast<std::size_t>(face[0])];
    for (std::size_t i = 1; i + 1 < face.size(); ++i) {
      sum += (vertices_[static_cast<std::size_t>(face[i])] - origin)
                 .cross(vertices_[static_cast<std::size_t>(face[i + 1])] - origin);
    }
    return sum;
  }

  // Returns the length tolerance it validated to.
  double validate() const {
    constexpr std::string_view where = "ConvexPolyhedron";
    const std::size_t n = vertices_.size();
    if (n < 4) {
      detail::throw_invalid(where, "vertex count", static_cast<double>(n), ">= 4");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!vertices_[i].allFinite()) {
        detail::throw_invalid(where, "vertex " + std::to_string(i) + " = " +
                                         detail::coordinates_text(vertices_[i]) +
                                         " is not finite; every coordinate must be finite");
      }
    }
    if (faces_.size() < 4) {
      detail::throw_invalid(where, "face count", static_cast<double>(faces_.size()), ">= 4");
    }
    const double scale = size_scale();
    if (!(scale > 0.0)) detail::throw_invalid(where, "all vertices are identical (zero volume)");
    // Inertia is length^5 and the tolerances are squared: keep them all normal doubles.
    if (!(scale >= 1e-50 && scale <= 1e50)) {
      detail::throw_invalid(where, "size (largest vertex distance from the vertex mean)", scale,
                            "[1e-50, 1e50]");
    }
    double largest_coordinate = 0.0;
    for (const Vec3& v : vertices_) largest_coordinate = std::max(largest_coordinate, v.cwiseAbs().maxCoeff());
    const double tolerance = relative_tolerance * scale + coordinate_slack * largest_coordinate;

    std::vector<std::pair<int, int>> directed_edges;
    std::vector<bool> used(n, false);
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const std::vector<int>& face = faces_[f];
      const auto face_name = [f] { return "face " + std::to_string(f); };
      if (face.size() < 3) {
        detail::throw_invalid(where, face_name() + " has " + std::to_string(face.size()) +
                                         " vertices; a face needs at least 3");
      }
      for (std::size_t k = 0; k < face.size(); ++k) {
        if (face[k] < 0 || static_cast<std::size_t>(face[k]) >= n) {
          detail::throw_invalid(where, "faces[" + std::to_string(f) + "][" + std::to_string(k) + "]",
                                face[k], "[0, " + std::to_string(n - 1) + "]");
        }
      }
      for (std::size_t k = 0; k < face.size(); ++k) {
        const int a = face[k];
        const int b = face[(k + 1) % face.size()];
        if (std::count(face.begin(), face.end(), a) != 1) {
          detail::throw_invalid(where, face_name() + " lists vertex " + std::to_string(a) + " twice");
        }
        if (!((vertices_[static_cast<std::size_t>(a)] - vertices_[static_cast<std::size_t>(b)]).norm() >
              tolerance)) {
          detail::throw_invalid(where, edge_text(a, b) + " of " + face_name() + " has zero length");
        }
        directed_edges.emplace_back(a, b);
        used[static_cast<std::size_t>(a)] = true;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!used[i]) {
        detail::throw_invalid(where, "vertex " + std::to_string(i) + " is on no face");
      }
    }
    std::sort(directed_edges.begin(), directed_edges.end());
    for (std::size_t e = 0; e < directed_edges.size(); ++e) {
      const auto [a, b] = directed_edges[e];
      if (e + 1 < directed_edges.size() && directed_edges[e + 1] == directed_edges[e]) {
        detail::throw_invalid(where, edge_text(a, b) +
                                         " occurs twice in the same direction: the faces are not "
                                         "consistently oriented or the surface is not manifold");
      }
      if (!std::binary_search(directed_edges.begin(), directed_edges.end(), std::pair{b, a})) {
        detail::throw_invalid(where, edge_text(a, b) + " has no opposite " + edge_text(b, a) +
                                         ": the surface is not closed");
      }
    }
    const std::size_t edge_count = directed_edges.size() / 2;
    const long euler = static_cast<long>(n) - static_cast<long>(edge_count) +
                       static_cast<long>(faces_.size());
    if (euler != 2) {
      detail::throw_invalid(where, "V - E + F = " + std::to_string(euler) +
                                       "; a convex polyhedron has 2 (one closed shell, genus 0)");
    }

    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const std::vector<int>& face = faces_[f];
      const auto face_name = [f] { return "face " + std::to_string(f); };
      const Vec3 area_vector = newell_vector(face);
      if (!(area_vector.norm() > tolerance * tolerance)) {
        detail::throw_invalid(where, face_name() + " has zero area");
      }
      const Vec3 normal = area_vector.normalized();
      // Heights from the face's first vertex: dot products with far-off coordinates would add
      // their own rounding.
      const Vec3& origin = vertices_[static_cast<std::size_t>(face[0])];
      double offset = 0.0;
      for (const int i : face) offset += normal.dot(vertices_[static_cast<std::size_t>(i)] - origin);
      offset /= static_cast<double>(face.size());
      for (const int i : face) {
        const double distance = normal.dot(vertices_[static_cast<std::size_t>(i)] - origin) - offset;
        if (!(std::abs(distance) <= tolerance)) {
          detail::throw_invalid(where, face_name() + " is not planar: vertex " + std::to_string(i) +
                                           " is " + detail::to_text(distance) +
                                           " from its plane (tolerance " +
                                           detail::to_text(tolerance) + ")");
        }
      }
      for (std::size_t k = 0; k < face.size(); ++k) {
        const Vec3& a = vertices_[static_cast<std::size_t>(face[k])];
        const Vec3& b = vertices_[static_cast<std::size_t>(face[(k + 1) % face.size()])];
        const Vec3& c = vertices_[static_cast<std::size_t>(face[(k + 2) % face.size()])];
        const double turn = (b - a).cross(c - b).dot(normal);
        if (!(turn >= -relative_tolerance * (b - a).norm() * (c - b).norm())) {
          detail::throw_invalid(where, face_name() + " is not a convex polygon (reflex at vertex " +
                                           std::to_string(face[(k + 1) % face.size()]) + ")");
        }
      }
      for (std::size_t j = 0; j < n; ++j) {
        const double height = normal.dot(vertices_[j] - origin) - offset;
        if (!(height <= tolerance)) {
          detail::throw_invalid(where, "not convex: vertex " + std::to_string(j) + " lies " +
                                           detail::to_text(height) + " outside the plane of " +
                                           face_name() + " (tolerance " + detail::to_text(tolerance) +
                                           "; faces must be counter-clockwise seen from outside)");
        }
      }
    }
    // Volume, from the same formula build() uses, about the vertex mean.
    Vec3 mean = Vec3::Zero();
    for (const Vec3& v : vertices_) mean += v;
    mean /= static_cast<double>(n);
    double six_volume = 0.0;
    for (const std::vector<int>& face : faces_) {
      const Vec3 a = vertices_[static_cast<std::size_t>(face[0])] - mean;
      for (std::size_t i = 1; i + 1 < face.size(); ++i) {
        six_volume += a.dot((vertices_[static_cast<std::size_t>(face[i])] - mean)
                                .cross(vertices_[static_cast<std::size_t>(face[i + 1])] - mean));
      }
    }
    if (!(six_volume / 6.0 > relative_tolerance * scale * scale * scale)) {
      detail::throw_invalid(where, "volume", six_volume / 6.0,
                            "> " + detail::to_text(relative_tolerance) +
                                " x size^3 (faces counter-clockwise seen from outside)");
    }
    return tolerance;
  }

  // The stored planes (recomputed in the body frame by build()) must hold the faces and the
  // solid to the same tolerance as validate()'s. They can differ only for a sliver face, whose
  // vertices are nearly collinear: its normal is then ill-conditioned (an error of about
  // 1e-16 L^2 / area radians), and no plane through it is reliable.
  void validate_face_planes(double tolerance) const {
    constexpr std::string_view where = "ConvexPolyhedron";
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const Vec3& normal = face_normals_[f];
      const double offset = face_offsets_[f];
      for (std::size_t j = 0; j < vertices_.size(); ++j) {
        const double height = normal.dot(vertices_[j]) - offset;
        const bool on_face =
            std::find(faces_[f].begin(), faces_[f].end(), static_cast<int>(j)) != faces_[f].end();
        if (!(on_face ? std::abs(height) <= tolerance : height <= tolerance)) {
          detail::throw_invalid(where, "face " + std::to_string(f) + " has no reliable plane: vertex " +
                                           std::to_string(j) + " is " + detail::to_text(height) +
                                           " from it (tolerance " + detail::to_text(tolerance) +
                                           "); its vertices are nearly collinear (a sliver)");
        }
      }
    }
  }

  // Volume is length^3 and inertia length^5: scaled() can push them out of range.
  void require_representable_mass_properties() const {
    if (!(std::isfinite(volume_) && volume_ > 0.0 && inertia_.allFinite() &&
          inertia_.diagonal().minCoeff() > 0.0)) {
      detail::throw_invalid("ConvexPolyhedron", "mass properties are not representable (volume " +
                                                    detail::to_text(volume_) +
                                                    "); sizes must lie within [1e-50, 1e50]");
    }
  }

  // Mass properties (recentring the vertices on the centroid) and the derived tables, for
  // vertices and faces already known valid. `offset_before` is the input-frame position of the
  // current vertex frame's origin.
  void build(const Vec3& offset_before) {
    // Centroid in a frame near the body (vertex mean) to limit cancellation.
    Vec3 mean = Vec3::Zero();
    for (const Vec3& v : vertices_) mean += v;
    mean /= static_cast<double>(vertices_.size());
    double six_volume = 0.0;
    Vec3 first_moment_times_24 = Vec3::Zero();
    for_each_fan_triangle([&](const Vec3& p, const Vec3& q, const Vec3& r) {
      const Vec3 a = p - mean, b = q - mean, c = r - mean;
      const double det = a.dot(b.cross(c));  // six times the signed volume of tetrahedron 0abc
      six_volume += det;
      first_moment_times_24 += det * (a + b + c);
    });
    const Vec3 centroid = mean + first_moment_times_24 / (4.0 * six_volume);
    for (Vec3& v : vertices_) v -= centroid;
    centroid_offset_ = offset_before + centroid;

    // Second moments about the centroid: Tonon (2004), Eqs. for a tetrahedron with one vertex at
    // the origin, summed over the fan tetrahedra (signed, so the sum is the solid's integral).
    double volume = 0.0, xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, yz = 0.0, zx = 0.0;
    for_each_fan_triangle([&](const Vec3& a, const Vec3& b, const Vec3& c) {
      const double det = a.dot(b.cross(c));
      volume += det / 6.0;
      const auto square = [&](int i) {
        return a[i] * a[i] + b[i] * b[i] + c[i] * c[i] + a[i] * b[i] + a[i] * c[i] + b[i] * c[i];
      };
      const auto product = [&](int i, int j) {
        return 2.0 * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j]) + a[i] * b[j] + a[j] * b[i] +
               a[i] * c[j] + a[j] * c[i] + b[i] * c[j] + b[j] * c[i];
      };
      xx += det / 60.0 * square(0);
      yy += det / 60.0 * square(1);
      zz += det / 60.0 * square(2);
      xy += det / 120.0 * product(0, 1);
      yz += det / 120.0 * product(1, 2);
      zx += det / 120.0 * product(2, 0);
    });
    volume_ = volume;
    inertia_ << yy + zz, -xy, -zx,  //
        -xy, zz + xx, -yz,          //
        -zx, -yz, xx + yy;
    require_representable_mass_properties();

    const std::size_t n = vertices_.size();
    surface_area_ = 0.0;
    face_normals_.clear();
    face_offsets_.clear();
    for (const std::vector<int>& face : faces_) {
      const Vec3 area_vector = newell_vector(face);
      surface_area_ += 0.5 * area_vector.norm();
      const Vec3 normal = area_vector.normalized();
      double offset = 0.0;
      for (const int i : face) offset += normal.dot(vertices_[static_cast<std::size_t>(i)]);
      face_normals_.push_back(normal);
      face_offsets_.push_back(offset / static_cast<double>(face.size()));
    }
    bounding_radius_ = 0.0;
    for (const Vec3& v : vertices_) bounding_radius_ = std::max(bounding_radius_, v.norm());

    edges_.clear();
    std::vector<std::vector<int>> face_sharing(n);
    for (const std::vector<int>& face : faces_) {
      for (std::size_t k = 0; k < face.size(); ++k) {
        const int a = face[k];
        const int b = face[(k + 1) % face.size()];
        if (a < b) edges_.push_back({a, b});  // each edge occurs once as (a, b) with a < b
        for (const int other : face) {
          if (other != a) face_sharing[static_cast<std::size_t>(a)].push_back(other);
        }
      }
    }
    std::sort(edges_.begin(), edges_.end());
    std::vector<std::array<int, 3>> half_edges;  // {from, to, face}, sorted for lookup
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const std::vector<int>& face = faces_[f];
      for (std::size_t k = 0; k < face.size(); ++k) {
        half_edges.push_back({face[k], face[(k + 1) % face.size()], static_cast<int>(f)});
      }
    }
    std::sort(half_edges.begin(), half_edges.end());
    const auto face_of = [&](int from, int to) {  // validated above: every half-edge has a twin
      return (*std::lower_bound(half_edges.begin(), half_edges.end(), std::array<int, 3>{from, to, -1}))[2];
    };
    edge_faces_.clear();
    for (const auto& [a, b] : edges_) edge_faces_.push_back({face_of(a, b), face_of(b, a)});
    vertex_neighbors_.assign(n, {});
    for (const auto& [a, b] : edges_) {
      vertex_neighbors_[static_cast<std::size_t>(a)].push_back(b);
      vertex_neighbors_[static_cast<std::size_t>(b)].push_back(a);
    }
    for (std::vector<int>& list : vertex_neighbors_) std::sort(list.begin(), list.end());

    climb_begin_.assign(1, 0);
    climb_list_.clear();
    for (std::vector<int>& list : face_sharing) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
      climb_list_.insert(climb_list_.end(), list.begin(), list.end());
      climb_begin_.push_back(static_cast<int>(climb_list_.size()));
    }
    find_start_vertices();
  }

  // The axis-extreme vertices, where hill climbing starts.
  void find_start_vertices() {
    start_vertices_.clear();
    for (int axis = 0; axis < 3; ++axis) {
      for (const double sign : {1.0, -1.0}) {
        start_vertices_.push_back(
            static_cast<int>(argmax_by_scan(sign * Vec3::Unit(axis))));
      }
    }
    std::sort(start_vertices_.begin(), start_vertices_.end());
    start_vertices_.erase(std::unique(start_vertices_.begin(), start_vertices_.end()),
                          start_vertices_.end());
  }

  template <class F>
  void for_each_fan_triangle(F&& visit) const {
    for (const std::vector<int>& face : faces_) {
      const Vec3& a = vertices_[static_cast<std::size_t>(face[0])];
      for (std::size_t i = 1; i + 1 < face.size(); ++i) {
        visit(a, vertices_[static_cast<std::size_t>(face[i])],
              vertices_[static_cast<std::size_t>(face[i + 1])]);
      }
    }
  }

  std::size_t argmax_by_scan(const Vec3& u) const {
    std::size_t best_index = 0;
    double best = vertices_[0].dot(u);
    for (std::size_t i = 1; i < vertices_.size(); ++i) {
      const double value = vertices_[i].dot(u);
      if (value > best) best = value, best_index = i;
    }
    return best_index;
  }

  std::vector<Vec3> vertices_;
  std::vector<std::vector<int>> faces_;
  std::vector<Vec3> face_normals_;
  std::vector<double> face_offsets_;
  std::vector<std::array<int, 2>> edges_;
  std::vector<std::array<int, 2>> edge_faces_;
  std::vector<std::vector<int>> vertex_neighbors_;
  std::vector<int> climb_begin_;  // vertices sharing a face with vertex i:
  std::vector<int> climb_list_;   // climb_list_[climb_begin_[i] .. climb_begin_[i + 1])
  std::vector<int> start_vertices_;
  Vec3 centroid_offset_ = Vec3::Zero();
  Mat3 inertia_ = Mat3::Zero();
  double volume_ = 0.0;
  double surface_area_ = 0.0;
  double bounding_radius_ = 0.0;
};

static_assert(Shape<ConvexPolyhedron>);
static_assert(Polytope<ConvexPolyhedron>);

}  // namespace grainpack
