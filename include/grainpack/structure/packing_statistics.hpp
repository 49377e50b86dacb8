// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Statistics of a packed structure: packing fraction in a window (bulk, and as a profile from a
// wall: the ITZ), plane-section area fractions (Delesse), coordination numbers, and the sizes,
// S-V fits and grading of the packed particles. Every function takes a structure source
// (analysis/structure.hpp): a StructureView of a host code's arrays, a PackedStructure, or a
// World with structure/world_structure.hpp included.
//
// Exactness (see analysis/clipping.hpp): particles cut by a window are counted by their exact
// volume inside it for polytopes (clipping) and to 1e-12 for spheres and ellipsoids (quadrature
// of exact section areas); other shapes by their clipped mesh, scaled to the exact volume.
// Periodic structures count every periodic image that reaches the window.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/analysis/clipping.hpp"
#include "grainpack/analysis/particle_size.hpp"
#include "grainpack/analysis/regression.hpp"
#include "grainpack/analysis/section.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/analysis/sieve_size.hpp"
#include "grainpack/analysis/structure.hpp"
#include "grainpack/contact/cylinder_wall.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/grading/achieved_grading.hpp"
#include "grainpack/grading/size_distribution.hpp"
#include "grainpack/random.hpp"
#include "grainpack/structure/contact_network.hpp"

namespace grainpack {

namespace detail {

inline void require_box(std::string_view where, std::string_view name, const Eigen::AlignedBox3d& box) {
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(box.min()[a]) && std::isfinite(box.max()[a]) && box.max()[a] > box.min()[a])) {
      throw_invalid(where, std::string(name) + " extent along axis " + std::to_string(a),
                    box.max()[a] - box.min()[a], "finite and > 0 (max > min)");
    }
  }
}

/// Meshes at bounding radius / 16 for the shapes clipping cannot treat exactly (the accuracy
/// section() documents); polytopes and ellipsoids never ask for one.
template <class View>
mesh_cache_t<View> analysis_mesh_cache() {
  return mesh_cache_t<View>(MeshOptions{.relative_element_size = 1.0 / 16.0});
}

template <class Cache, class S>
const TriangleMesh* mesh_if_needed(Cache& cache, const S& shape) {
  if constexpr (Polytope<S> || SphereOrEllipsoid<S>) {
    return nullptr;
  } else {
    return &cache.mesh(shape);
  }
}

/// One posed copy (a periodic image, or the particle itself) of a particle.
struct PlacedCopy {
  std::size_t index;
  Pose pose;
  Eigen::AlignedBox3d bounds;
};

/// The copies of every particle whose bounds meet `region`.
template <class View>
std::vector<PlacedCopy> copies_meeting(const View& view, const Eigen::AlignedBox3d& region) {
  std::vector<PlacedCopy> out;
  view.for_each_particle([&](const auto& shape, const ParticleRecord& r) {
    const Eigen::AlignedBox3d bounds = world_bounds(shape, r.pose);
    const double radius = 0.5 * bounds.diagonal().maxCoeff();
    for_each_periodic_image(view.domain(), bounds.center(), radius, region, [&](const Vec3& shift) {
      const Eigen::AlignedBox3d moved(bounds.min() + shift, bounds.max() + shift);
      if (moved.intersection(region).isEmpty()) return;
      out.push_back({r.index, Pose{r.pose.position + shift, r.pose.orientation}, moved});
    });
  });
  return out;
}

}  // namespace detail

/// Solid volume inside `window` (an axis-aligned box, finite with positive extents).
template <StructureSource Source>
double solid_volume_in_box(const Source& source, const Eigen::AlignedBox3d& window) {
  detail::require_box("solid_volume_in_box", "window", window);
  const auto view = structure_of(source);
  auto cache = detail::analysis_mesh_cache<decltype(view)>();
  detail::CompensatedSum sum;
  for (const detail::PlacedCopy& copy : detail::copies_meeting(view, window)) {
    view.visit(copy.index, [&](const auto& shape, const ParticleRecord&) {
      sum.add(volume_in_box(shape, copy.pose, window, detail::mesh_if_needed(cache, shape)));
    });
  }
  return sum.value();
}

/// Packing (solid volume) fraction inside `window`: the exact solid volume in it over its
/// volume (see the top of this file for the method per shape kind).
template <StructureSource Source>
double packing_fraction(const Source& source, const Eigen::AlignedBox3d& window) {
  return solid_volume_in_box(source, window) / window.volume();
}

/// `container` shrunk by `margin` (a length, >= 0) on each side of every axis that is not
/// periodic in `domain`: the bulk window that leaves out the wall zones. Throws
/// std::invalid_argument if nothing is left.
inline Eigen::AlignedBox3d bulk_window(const Eigen::AlignedBox3d& container, double margin,
                                       const PeriodicDomain& domain = {}) {
  constexpr std::string_view where = "bulk_window";
  detail::require_box(where, "container", container);
  detail::require_non_negative(where, "margin", margin);
  Eigen::AlignedBox3d window = container;
  for (int a = 0; a < 3; ++a) {
    if (domain.periodic[a]) continue;
    window.min()[a] += margin;
    window.max()[a] -= margin;
    if (!(window.max()[a] > window.min()[a])) {
      detail::throw_invalid(where, "margin", margin,
                            "< half the container's extent along axis " + std::to_string(a) + " (" +
                                detail::to_text(0.5 * (container.max()[a] - container.min()[a])) + ")");
    }
  }
  return window;
}

/// Packing fraction of the bulk: inside `container` less `margin` from each wall (every face of
/// a non-periodic axis of the structure's domain).
template <StructureSource Source>
double bulk_packing_fraction(const Source& source, const Eigen::AlignedBox3d& container,
                             double margin) {
  const auto view = structure_of(source);
  return packing_fraction(view, bulk_window(container, margin, view.domain()));
}

/// Which face of a box a profile starts from.
enum class BoxFace { lower, upper };

/// Solid fraction in slabs parallel to a wall (the wall effect, the interfacial transition zone
/// of concrete): slab k holds the points at distance [k, k + 1) * thickness from the wall.
struct PackingProfile {
  int axis = 2;                     ///< the wall's normal axis
  BoxFace face = BoxFace::lower;    ///< the wall is region.min()[axis] (lower) or max (upper)
  double thickness = 0.0;           ///< of each slab, a length
  std::vector<double> distance;     ///< of each slab's mid-plane from the wall
  std::vector<double> fraction;     ///< solid volume fraction of each slab
};

/// The packing profile from face `face` of `region` along `axis` (0, 1, 2), in slabs of
/// `thickness` (a length, > 0) across the whole of `region` laterally (shrink it laterally to
/// leave out side walls), `slab_count` of them (0: as many whole slabs as fit). Each slab value
/// is its exact solid volume over its volume, so it is the mean over the slab of the plane
/// area fraction section_area_fraction() gives at each distance.
template <StructureSource Source>
PackingProfile packing_profile(const Source& source, const Eigen::AlignedBox3d& region, int axis,
                               BoxFace face, double thickness, std::size_t slab_count = 0) {
  constexpr std::string_view where = "packing_profile";
  detail::require_box(where, "region", region);
  if (axis < 0 || axis > 2) detail::throw_invalid(where, "axis", axis, "0, 1 or 2");
  detail::require_positive(where, "thickness", thickness);
  const double extent = region.max()[axis] - region.min()[axis];
  const auto fitting = static_cast<std::size_t>(std::floor(extent / thickness * (1.0 + 1e-12)));
  if (slab_count == 0) slab_count = fitting;
  if (slab_count == 0 || slab_count > fitting) {
    detail::throw_invalid(where, "slab_count * thickness", static_cast<double>(slab_count) * thickness,
                          "> 0 and <= the region's extent " + detail::to_text(extent));
  }
  PackingProfile profile;
  profile.axis = axis;
  profile.face = face;
  profile.thickness = thickness;
  const auto slab = [&](std::size_t k) {
    Eigen::AlignedBox3d box = region;
    if (face == BoxFace::lower) {
      box.min()[axis] = region.min()[axis] + static_cast<double>(k) * thickness;
      box.max()[axis] = region.min()[axis] + static_cast<double>(k + 1) * thickness;
    } else {
      box.max()[axis] = region.max()[axis] - static_cast<double>(k) * thickness;
      box.min()[axis] = region.max()[axis] - static_cast<double>(k + 1) * thickness;
    }
    return box;
  };
  Eigen::AlignedBox3d covered = slab(0);
  covered.extend(slab(slab_count - 1));
  const auto view = structure_of(source);
  auto cache = detail::analysis_mesh_cache<decltype(view)>();
  std::vector<detail::CompensatedSum> solid(slab_count);
  for (const detail::PlacedCopy& copy : detail::copies_meeting(view, covered)) {
    view.visit(copy.index, [&](const auto& shape, const ParticleRecord&) {
      const TriangleMesh* mesh = detail::mesh_if_needed(cache, shape);
      // Only the slabs the particle's bounds reach.
      double near = copy.bounds.min()[axis] - region.min()[axis];
      double far = copy.bounds.max()[axis] - region.min()[axis];
      if (face == BoxFace::upper) {
        near = region.max()[axis] - copy.bounds.max()[axis];
        far = region.max()[axis] - copy.bounds.min()[axis];
      }
      const auto first = static_cast<std::size_t>(std::max(0.0, std::floor(near / thickness)));
      const auto last = std::min(slab_count - 1,
                                 static_cast<std::size_t>(std::max(0.0, std::floor(far / thickness))));
      for (std::size_t k = first; k <= last; ++k) {
        solid[k].add(volume_in_box(shape, copy.pose, slab(k), mesh));
      }
    });
  }
  for (std::size_t k = 0; k < slab_count; ++k) {
    profile.distance.push_back((static_cast<double>(k) + 0.5) * thickness);
    profile.fraction.push_back(solid[k].value() / slab(k).volume());
  }
  return profile;
}

/// Solid fraction in coaxial shells inside a cylinder wall (the wall effect of a mould): shell k
/// holds the points at distance [k, k + 1) * thickness from the cylinder surface, i.e. at
/// radius (R - (k + 1) thickness, R - k thickness] from the axis, with axial coordinate
/// axis . (x - wall.point) in [lower, upper).
struct CylinderPackingProfile {
  CylinderSurface wall;
  double lower = 0.0, upper = 0.0;  ///< axial range, m
  double thickness = 0.0;           ///< of each shell, m
  std::vector<double> distance;     ///< of each shell's middle from the wall
  std::vector<double> fraction;     ///< solid volume fraction of each shell
  std::vector<double> solid;        ///< solid volume in each shell, m^3
};

namespace detail {

/// Signed area of the triangle (0, p, q) inside the disc |x| <= rho: the segment pq split where
/// it crosses the circle, chords inside, arcs outside.
inline double triangle_disc_area(const Vec2& p, const Vec2& q, double rho) {
  const Vec2 d = q - p;
  const double a = d.squaredNorm(), b = p.dot(d), c = p.squaredNorm() - rho * rho;
  double cuts[4] = {0.0, 0.0, 0.0, 1.0};
  int count = 1;
  const double discriminant = b * b - a * c;
  if (a > 0.0 && discriminant > 0.0) {
    const double root = std::sqrt(discriminant);
    for (const double t : {(-b - root) / a, (-b + root) / a}) {
      if (t > 0.0 && t < 1.0) cuts[count++] = t;
    }
  }
  cuts[count++] = 1.0;
  double area = 0.0;
  for (int k = 0; k + 1 < count; ++k) {
    const Vec2 x = p + cuts[k] * d, y = p + cuts[k + 1] * d;
    const double cross = x.x() * y.y() - x.y() * y.x();
    if ((0.5 * (x + y)).squaredNorm() <= rho * rho) {
      area += 0.5 * cross;
    } else {
      area += 0.5 * rho * rho * std::atan2(cross, x.dot(y));
    }
  }
  return area;
}

/// Area of a convex polygon (counter-clockwise, coordinates about the disc's centre) inside
/// the disc of radius rho, exact.
inline double polygon_disc_area(const std::vector<Vec2>& polygon, double rho) {
  if (!(rho > 0.0)) return 0.0;
  double area = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    area += triangle_disc_area(polygon[k], polygon[(k + 1) % polygon.size()], rho);
  }
  return std::abs(area);
}

/// Area of the disc of radius a at distance d from the centre of the disc of radius rho inside
/// it: the lens of two circles, exact.
inline double disc_disc_area(double a, double d, double rho) {
  if (!(a > 0.0) || !(rho > 0.0) || d >= a + rho) return 0.0;
  if (d <= std::abs(rho - a)) return std::numbers::pi * std::min(a, rho) * std::min(a, rho);
  const double alpha = std::acos(std::clamp((d * d + a * a - rho * rho) / (2.0 * d * a), -1.0, 1.0));
  const double beta = std::acos(std::clamp((d * d + rho * rho - a * a) / (2.0 * d * rho), -1.0, 1.0));
  const double kite = (-d + a + rho) * (d + a - rho) * (d - a + rho) * (d + a + rho);
  return a * a * alpha + rho * rho * beta - 0.5 * std::sqrt(std::max(0.0, kite));
}

/// 8-point Gauss-Legendre nodes and weights on [-1, 1].
inline constexpr double gauss8_node[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                          0.9602898564975363};
inline constexpr double gauss8_weight[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                            0.1012285362903763};

}  // namespace detail

/// The packing profile from a cylinder wall: `shell_count` shells of `thickness` (0: as many as
/// fit in the radius) between the axial coordinates `lower` < `upper`. Each particle's volume in
/// a shell is the integral over the axial coordinate of its section's area inside the annulus:
/// the area exact for a polytope's section (a polygon in a disc, by chords and arcs) and a
/// sphere's (a lens), and for an ellipsoid's section by a 512-gon outline scaled to the exact
/// area; the axial
/// integral by 8-point Gauss-Legendre on 4 panels between the section's vertex heights (about
/// 1e-6 of a particle's volume; the tests check it). Other shapes by their analysis mesh.
template <StructureSource Source>
CylinderPackingProfile cylinder_packing_profile(const Source& source, const CylinderSurface& wall, double lower,
                                                double upper, double thickness, std::size_t shell_count = 0) {
  constexpr std::string_view where = "cylinder_packing_profile";
  const CylinderSurface c = CylinderSurface::through(wall.point, wall.axis, wall.radius);
  detail::require_finite(where, "lower", lower);
  detail::require_finite(where, "upper", upper);
  if (!(upper > lower)) detail::throw_invalid(where, "upper - lower", upper - lower, "> 0");
  detail::require_positive(where, "thickness", thickness);
  const auto fitting = static_cast<std::size_t>(std::floor(c.radius / thickness * (1.0 + 1e-12)));
  if (shell_count == 0) shell_count = fitting;
  if (shell_count == 0 || shell_count > fitting) {
    detail::throw_invalid(where, "shell_count * thickness", static_cast<double>(shell_count) * thickness,
                          "> 0 and <= the radius " + detail::to_text(c.radius));
  }
  CylinderPackingProfile profile;
  profile.wall = c;
  profile.lower = lower;
  profile.upper = upper;
  profile.thickness = thickness;
  // The region's bounding box: the axis segment widened by the radius.
  const Vec3 a0 = c.point + lower * c.axis, a1 = c.point + upper * c.axis;
  Eigen::AlignedBox3d region(a0.cwiseMin(a1) - Vec3::Constant(c.radius), a0.cwiseMax(a1) + Vec3::Constant(c.radius));
  const auto view = structure_of(source);
  auto cache = detail::analysis_mesh_cache<decltype(view)>();
  std::vector<detail::CompensatedSum> solid(shell_count);
  const Vec3 u = detail::any_normal_to(c.axis), v = c.axis.cross(u);
  for (const detail::PlacedCopy& copy : detail::copies_meeting(view, region)) {
    view.visit(copy.index, [&](const auto& shape, const ParticleRecord&) {
      using S = std::remove_cvref_t<decltype(shape)>;
      const TriangleMesh* mesh = detail::mesh_if_needed(cache, shape);
      const Mat3 rotation = copy.pose.orientation.toRotationMatrix();
      const Vec3 body_axis = rotation.transpose() * c.axis;
      const double centre = c.axis.dot(copy.pose.position - c.point);
      const double bottom = centre + body_axis.dot(Vec3(shape.support(Vec3(-body_axis))));
      const double top = centre + body_axis.dot(Vec3(shape.support(body_axis)));
      const double from = std::max(bottom, lower), to = std::min(top, upper);
      if (!(to > from)) return;
      // Shells the particle can reach: radii within its bounding sphere's.
      const double middle_radius = c.radial(copy.pose.position).norm();
      const double reach = shape.bounding_radius();
      const double near = c.radius - (middle_radius + reach), far = c.radius - (middle_radius - reach);
      const auto first = static_cast<std::size_t>(std::max(0.0, std::floor(near / thickness)));
      if (first >= shell_count) return;
      const std::size_t last = std::min(shell_count - 1, static_cast<std::size_t>(std::max(0.0, std::floor(far / thickness))));
      std::vector<double> breaks{from, to};
      if constexpr (Polytope<S>) {
        for (const auto& vertex : shape.vertices()) {
          const double h = centre + body_axis.dot(Vec3(vertex));
          if (h > from && h < to) breaks.push_back(h);
        }
      }
      if constexpr (detail::is_sphere_v<S>) {
        // Where the section's circle touches a shell's circle the lens area has a kink.
        const double r = shape.radius();
        for (std::size_t k = first; k <= last + 1; ++k) {
          const double rho = c.radius - static_cast<double>(k) * thickness;
          for (const double a : {std::abs(rho - middle_radius), rho + middle_radius}) {
            if (!(a < r)) continue;
            const double h = std::sqrt((r - a) * (r + a));
            for (const double at : {centre - h, centre + h}) {
              if (at > from && at < to) breaks.push_back(at);
            }
          }
        }
      }
      std::sort(breaks.begin(), breaks.end());
      // The section at axial coordinate t, as its area inside the disc of radius rho about the
      // axis: a sphere's circle in closed form, else a polygon in coordinates (u, v) about it.
      const double centre_distance = middle_radius;
      std::vector<Vec2> polygon;
      const auto cut_at = [&](double t) {
        polygon.clear();
        if constexpr (detail::is_sphere_v<S>) {
          return;
        } else {
          const SectionPlane plane{c.point + t * c.axis, c.axis};
          const PlaneFrame frame = plane_frame(plane);
          std::optional<SectionPolygon> cut;
          if constexpr (detail::SphereOrEllipsoid<S>) {
            const std::optional<SectionEllipse> ellipse = section_ellipse(shape, copy.pose, plane);
            if (!ellipse) return;
            cut = detail::polygon_of(*ellipse, 512);
            // Scaled about the centre to the exact area: the outline is inscribed.
            double area = 0.0;
            for (std::size_t k = 0; k < cut->vertices.size(); ++k) {
              const Vec2 p = cut->vertices[k] - ellipse->centre;
              const Vec2 q = cut->vertices[(k + 1) % cut->vertices.size()] - ellipse->centre;
              area += 0.5 * (p.x() * q.y() - p.y() * q.x());
            }
            const double grow = std::sqrt(ellipse->area() / std::abs(area));
            for (Vec2& p : cut->vertices) p = ellipse->centre + grow * (p - ellipse->centre);
          } else if constexpr (Polytope<S>) {
            cut = section(shape, copy.pose, plane);
          } else {
            cut = section(*mesh, copy.pose, plane);
          }
          if (!cut) return;
          for (const Vec2& p : cut->vertices) {
            const Vec3 x = frame.to_world(p) - (c.point + t * c.axis);
            polygon.emplace_back(x.dot(u), x.dot(v));
          }
        }
      };
      const auto area_in = [&](double t, double rho) {
        if constexpr (detail::is_sphere_v<S>) {
          const double h = t - centre, r = shape.radius();
          const double a2 = (r - h) * (r + h);
          return a2 > 0.0 ? detail::disc_disc_area(std::sqrt(a2), centre_distance, rho) : 0.0;
        } else {
          return polygon.size() < 3 ? 0.0 : detail::polygon_disc_area(polygon, rho);
        }
      };
      for (std::size_t piece = 0; piece + 1 < breaks.size(); ++piece) {
        constexpr int panels = 4;
        const double span = (breaks[piece + 1] - breaks[piece]) / panels;
        if (!(span > 0.0)) continue;
        for (int panel = 0; panel < panels; ++panel) {
          const double mid = breaks[piece] + (panel + 0.5) * span, half = 0.5 * span;
          for (int node = 0; node < 8; ++node) {
            const double offset = detail::gauss8_node[node % 4] * (node < 4 ? -1.0 : 1.0);
            const double weight = detail::gauss8_weight[node % 4] * half;
            const double t = mid + offset * half;
            cut_at(t);
            double outer = area_in(t, c.radius - static_cast<double>(first) * thickness);
            for (std::size_t k = first; k <= last; ++k) {
              const double inner = area_in(t, c.radius - static_cast<double>(k + 1) * thickness);
              solid[k].add(weight * (outer - inner));
              outer = inner;
            }
          }
        }
      }
    });
  }
  const double length = upper - lower;
  for (std::size_t k = 0; k < shell_count; ++k) {
    const double r_out = c.radius - static_cast<double>(k) * thickness;
    const double r_in = std::max(0.0, r_out - thickness);
    profile.distance.push_back((static_cast<double>(k) + 0.5) * thickness);
    profile.solid.push_back(solid[k].value());
    profile.fraction.push_back(solid[k].value() / (std::numbers::pi * (r_out - r_in) * (r_out + r_in) * length));
  }
  return profile;
}

/// The solid area in one plane section of a structure, inside a window.
struct SectionAreaFraction {
  double solid_area = 0.0;       ///< sum of the particles' section areas inside the window
  double window_area = 0.0;      ///< area of the window (the plane's section of the box)
  double fraction = 0.0;         ///< solid_area / window_area (0 if the plane misses the box)
  std::size_t particles_cut = 0; ///< sections with an area inside the window (periodic images count)
};

namespace detail {

/// Particles with the interval of their extent along a unit normal, for repeated planes.
struct SpannedCopy {
  PlacedCopy copy;
  double low;
  double high;
};

template <class View>
std::vector<SpannedCopy> spanned_copies(const View& view, const Eigen::AlignedBox3d& window,
                                        const Vec3& unit_normal) {
  std::vector<SpannedCopy> out;
  for (const PlacedCopy& copy : copies_meeting(view, window)) {
    view.visit(copy.index, [&](const auto& shape, const ParticleRecord&) {
      const Vec3 d = copy.pose.orientation.normalized().conjugate() * unit_normal;
      const double centre = unit_normal.dot(copy.pose.position);
      out.push_back({copy, centre + d.dot(Vec3(shape.support(Vec3(-d)))),
                     centre + d.dot(Vec3(shape.support(d)))});
    });
  }
  return out;
}

template <class View, class Cache>
SectionAreaFraction section_fraction_of(const View& view, Cache& cache,
                                        const std::vector<SpannedCopy>& copies,
                                        const Eigen::AlignedBox3d& window, const Vec3& unit_normal,
                                        double offset) {
  const SectionPlane plane{unit_normal * offset, unit_normal};
  SectionAreaFraction out;
  const std::vector<Vec2> polygon = box_section(window, plane);
  if (polygon.empty()) return out;
  out.window_area = signed_area(polygon);
  CompensatedSum solid;
  for (const SpannedCopy& c : copies) {
    if (!(offset > c.low && offset < c.high)) continue;
    view.visit(c.copy.index, [&](const auto& shape, const ParticleRecord&) {
      const auto cut = clipped_section(shape, c.copy.pose, plane, polygon, mesh_if_needed(cache, shape));
      if (cut) {
        solid.add(cut->area);
        ++out.particles_cut;
      }
    });
  }
  out.solid_area = solid.value();
  out.fraction = out.solid_area / out.window_area;
  return out;
}

inline Vec3 unit_normal_of(std::string_view where, const Vec3& normal) {
  const double scale = normal.cwiseAbs().maxCoeff();
  if (!normal.allFinite() || !(scale > 0.0)) throw_invalid(where, "normal must be finite and non-zero");
  return (normal / scale).normalized();
}

}  // namespace detail

/// Area fraction of the plane section of the structure inside `window`: the sum of the
/// particles' section areas inside the polygon where `plane` cuts the box, over its area.
/// Exact for polytopes, spheres and ellipsoids (see clipping.hpp). Integrated over the planes
/// parallel to a box face it gives the window's packing fraction (Cavalieri).
template <StructureSource Source>
SectionAreaFraction section_area_fraction(const Source& source, const SectionPlane& plane,
                                          const Eigen::AlignedBox3d& window) {
  constexpr std::string_view where = "section_area_fraction";
  detail::require_box(where, "window", window);
  const Vec3 n = detail::unit_normal_of(where, plane.normal);
  if (!plane.point.allFinite()) detail::throw_invalid(where, "plane.point must be finite");
  const auto view = structure_of(source);
  auto cache = detail::analysis_mesh_cache<decltype(view)>();
  return detail::section_fraction_of(view, cache, detail::spanned_copies(view, window, n), window, n,
                                     n.dot(plane.point));
}

/// Area fractions of random parallel plane sections, as an estimate of the volume fraction
/// (the principle of Delesse 1847: the expected area fraction of a random section equals the
/// volume fraction).
struct SectionFractionEstimate {
  /// sum of solid areas / sum of window areas over the planes: the window's volume fraction
  /// estimate (for a normal along a box axis every window has the same area, and this is the
  /// mean of the planes' fractions).
  double mean = 0.0;
  /// Its standard error, from the spread of the planes (delta method for a ratio of means:
  /// sqrt(sum (S_i - mean W_i)^2 / (n (n - 1))) / mean(W)).
  double standard_error = 0.0;
  std::vector<double> offsets;    ///< of each plane, normal . x along the unit normal
  std::vector<SectionAreaFraction> planes;
};

/// `plane_count` (>= 2) sections of `window` by planes with normal `normal` at offsets uniform
/// over the box's extent along it (independent uniform random, so the estimate is unbiased:
/// the mean solid area of such planes is the solid volume over that extent).
template <StructureSource Source>
SectionFractionEstimate random_section_fractions(const Source& source,
                                                 const Eigen::AlignedBox3d& window,
                                                 const Vec3& normal, std::size_t plane_count,
                                                 Rng& rng) {
  constexpr std::string_view where = "random_section_fractions";
  detail::require_box(where, "window", window);
  const Vec3 n = detail::unit_normal_of(where, normal);
  if (plane_count < 2) detail::throw_invalid(where, "plane_count", static_cast<double>(plane_count), ">= 2");
  const auto view = structure_of(source);
  auto cache = detail::analysis_mesh_cache<decltype(view)>();
  const std::vector<detail::SpannedCopy> copies = detail::spanned_copies(view, window, n);
  const Vec3 centre = window.center(), half = 0.5 * window.diagonal();
  const double reach = half.dot(n.cwiseAbs());
  const double low = n.dot(centre) - reach, high = n.dot(centre) + reach;
  SectionFractionEstimate out;
  double solid = 0.0, area = 0.0;
  for (std::size_t k = 0; k < plane_count; ++k) {
    const double offset = uniform(rng, low, high);
    out.offsets.push_back(offset);
    out.planes.push_back(detail::section_fraction_of(view, cache, copies, window, n, offset));
    solid += out.planes.back().solid_area;
    area += out.planes.back().window_area;
  }
  if (!(area > 0.0)) detail::throw_invalid(where, "no plane cut the window with an area");
  out.mean = solid / area;
  const double count = static_cast<double>(plane_count);
  double residual2 = 0.0;
  for (const SectionAreaFraction& p : out.planes) {
    const double r = p.solid_area - out.mean * p.window_area;
    residual2 += r * r;
  }
  out.standard_error = std::sqrt(residual2 / (count * (count - 1.0))) / (area / count);
  return out;
}

/// Coordination of the particles of a structure.
struct CoordinationStatistics {
  std::size_t particles = 0;
  std::size_t particle_contacts = 0;  ///< distinct touching particle pairs
  std::size_t wall_contacts = 0;      ///< particle-wall contacts
  double mean = 0.0;                  ///< 2 particle_contacts / particles
  double mean_with_walls = 0.0;       ///< (2 particle_contacts + wall_contacts) / particles
  /// Particles with no contact at all (walls count) carry no load: rattlers.
  std::size_t rattlers = 0;
  /// 2 particle_contacts / (particles - rattlers): the mean over the particles in the network.
  double mean_excluding_rattlers = 0.0;
  std::vector<std::size_t> contacts_per_particle;  ///< particle-particle, by dense index
  std::vector<std::size_t> histogram;              ///< histogram[z]: particles with z of them
};

/// Coordination from a contact list: a range of records with `first` and `second` (particle
/// ids) and, optionally, `with_wall` (then `second` is a wall and the record counts as a wall
/// contact). World::contacts(), find_contacts() and std::pair<std::size_t, std::size_t> all
/// qualify. A pair listed more than once counts once. Throws std::invalid_argument for an id
/// the structure does not have.
template <StructureSource Source, class ContactRange>
CoordinationStatistics coordination_statistics(const Source& source, const ContactRange& contacts) {
  constexpr std::string_view where = "coordination_statistics";
  const auto view = structure_of(source);
  const auto index = detail::index_of_ids(view);
  CoordinationStatistics out;
  out.particles = view.size();
  out.contacts_per_particle.assign(view.size(), 0);
  std::vector<std::size_t> walls(view.size(), 0);
  const auto lookup = [&](std::size_t id) {
    const auto it = index.find(id);
    if (it == index.end()) detail::throw_invalid(where, "contact particle id", static_cast<double>(id), "an id of the structure");
    return it->second;
  };
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const auto& c : contacts) {
    bool with_wall = false;
    if constexpr (requires { c.with_wall; }) with_wall = c.with_wall;
    const std::size_t a = lookup(static_cast<std::size_t>(c.first));
    if (with_wall) {
      ++walls[a];
      ++out.wall_contacts;
      continue;
    }
    const std::size_t b = lookup(static_cast<std::size_t>(c.second));
    if (a == b) detail::throw_invalid(where, "a contact of particle id " + std::to_string(c.first) + " with itself");
    pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [a, b] : pairs) {
    ++out.contacts_per_particle[a];
    ++out.contacts_per_particle[b];
  }
  out.particle_contacts = pairs.size();
  for (std::size_t i = 0; i < view.size(); ++i) {
    const std::size_t z = out.contacts_per_particle[i];
    if (out.histogram.size() <= z) out.histogram.resize(z + 1, 0);
    ++out.histogram[z];
    if (z == 0 && walls[i] == 0) ++out.rattlers;
  }
  if (out.particles > 0) {
    const double n = static_cast<double>(out.particles);
    out.mean = 2.0 * static_cast<double>(out.particle_contacts) / n;
    out.mean_with_walls = (2.0 * static_cast<double>(out.particle_contacts) + static_cast<double>(out.wall_contacts)) / n;
  }
  if (out.particles > out.rattlers) {
    out.mean_excluding_rattlers = 2.0 * static_cast<double>(out.particle_contacts) /
                                  static_cast<double>(out.particles - out.rattlers);
  }
  return out;
}

/// Coordination from the geometry: find_contacts(source, gap_tolerance) (no wall contacts).
template <StructureSource Source>
CoordinationStatistics coordination_statistics(const Source& source, double gap_tolerance) {
  return coordination_statistics(source, find_contacts(source, gap_tolerance));
}

/// Per-particle size, volume and surface area of a structure, by dense index.
struct ParticleSizes {
  SizeMeasure measure = SizeMeasure::volume_equivalent_diameter;
  std::vector<double> size;
  std::vector<double> volume;
  std::vector<double> surface_area;
};

/// Sizes of every particle; each distinct shape is measured once (shape_fingerprint), which
/// matters for sieve sizes (about 10^4 support evaluations each).
template <StructureSource Source>
ParticleSizes particle_sizes(const Source& source,
                             SizeMeasure measure = SizeMeasure::volume_equivalent_diameter,
                             const SieveSizeOptions& options = {}) {
  const auto view = structure_of(source);
  ParticleSizes out;
  out.measure = measure;
  out.size.resize(view.size());
  out.volume.resize(view.size());
  out.surface_area.resize(view.size());
  std::unordered_map<std::string, double> known;
  view.for_each_particle([&](const auto& shape, const ParticleRecord& r) {
    double size;
    if (measure == SizeMeasure::sieve_size) {
      std::string key = detail::shape_fingerprint(shape);
      const auto it = known.find(key);
      size = it != known.end() ? it->second : known.emplace(std::move(key), particle_size(shape, measure, options)).first->second;
    } else {
      size = particle_size(shape, measure, options);
    }
    out.size[r.index] = size;
    out.volume[r.index] = shape.volume();
    out.surface_area[r.index] = shape.surface_area();
  });
  return out;
}

/// The surface-volume relation the packed particles achieve (He et al. 2015, Eq. 1 and Table 1).
struct SurfaceVolumeStatistics {
  APrimeFit a_prime;                     ///< S = a' V^(2/3)
  std::optional<PowerLawFit> power_law;  ///< S = a V^b; none when all volumes are equal
  double mean_sphericity = 0.0;          ///< mean of 4.836 / a'_i over the particles
};

/// fit_a_prime and fit_power_law over the particles (>= 2).
inline SurfaceVolumeStatistics surface_volume_statistics(const ParticleSizes& sizes) {
  SurfaceVolumeStatistics out;
  out.a_prime = fit_a_prime(sizes.surface_area, sizes.volume);
  const auto [low, high] = std::minmax_element(sizes.volume.begin(), sizes.volume.end());
  if (*low != *high) out.power_law = fit_power_law(sizes.surface_area, sizes.volume);
  double sum = 0.0;
  for (std::size_t i = 0; i < sizes.volume.size(); ++i) {
    sum += sphericity_from_a_prime(a_prime(sizes.surface_area[i], sizes.volume[i]));
  }
  out.mean_sphericity = sum / static_cast<double>(sizes.volume.size());
  return out;
}

/// The packed particles' grading against a target (compare_grading of
/// grading/achieved_grading.hpp, by volume, with the sizes' measure; use sieve sizes to compare
/// with a sieve table).
inline GradingComparison compare_grading(const Grading& target, const ParticleSizes& sizes,
                                         std::span<const double> sieve_sizes) {
  return compare_grading(target, std::span<const double>(sizes.size),
                         std::span<const double>(sizes.volume), sieve_sizes);
}

}  // namespace grainpack
