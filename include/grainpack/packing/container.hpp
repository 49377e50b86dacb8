// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/analysis/section.hpp"
#include "grainpack/contact/analytic.hpp"
#include "grainpack/contact/cylinder_wall.hpp"
#include "grainpack/contact/plane.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/dem/walls.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/periodic_domain.hpp"
#include "grainpack/shapes/pose.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace grainpack {

/// An axis-aligned box container. Along a periodic axis the box is one period of the World's
/// domain (no walls); along the others it has walls, except an open top (upper z) if asked.
struct Container {
  Vec3 lower = Vec3::Zero();
  Vec3 upper = Vec3::Ones();
  std::array<bool, 3> periodic{false, false, false};
  bool open_top = false;  ///< no wall at upper z (a poured bed); not with a periodic z

  Vec3 extent() const { return upper - lower; }
  double volume() const { return extent().prod(); }
  Vec3 centre() const { return 0.5 * (lower + upper); }
  /// Whether x lies in [lower, upper] (the period along a periodic axis).
  bool contains(const Vec3& x) const {
    return (x.array() >= lower.array()).all() && (x.array() <= upper.array()).all();
  }
};

/// A circular cylinder (a mould) with its axis along a coordinate axis: a cylinder side wall, a
/// floor at the lower end and, unless open_top, a lid at the upper end (plane walls). The
/// region is the closed cylinder up to `height` either way (its volume is the packing
/// fraction's denominator).
struct CylinderContainer {
  int axis = 2;                ///< 0, 1 or 2: the coordinate axis the cylinder stands on
  Vec3 base = Vec3::Zero();    ///< centre of the floor, m
  double radius = 0.5;         ///< m
  double height = 1.0;         ///< m, floor to lid
  bool open_top = false;       ///< no lid (a poured bed)

  Vec3 axis_direction() const { return Vec3::Unit(axis); }
  double volume() const { return std::numbers::pi * radius * radius * height; }
  /// Whether x lies in the closed cylinder.
  bool contains(const Vec3& x) const {
    const double along = x[axis] - base[axis];
    Vec3 radial = x - base;
    radial[axis] = 0.0;
    return along >= 0.0 && along <= height && radial.squaredNorm() <= radius * radius;
  }
  /// The smallest axis-aligned box around the cylinder, as a (walled) box Container.
  Container bounding_box() const {
    Vec3 lower = base - Vec3::Constant(radius), upper = base + Vec3::Constant(radius);
    lower[axis] = base[axis];
    upper[axis] = base[axis] + height;
    return Container{lower, upper, {false, false, false}, open_top && axis == 2};
  }
};

/// Throws std::invalid_argument unless the axis is 0, 1 or 2, the base finite, and radius and
/// height finite and > 0.
inline void validate(const CylinderContainer& c, const char* where = "CylinderContainer") {
  if (c.axis < 0 || c.axis > 2) detail::throw_invalid(where, "axis", c.axis, "0, 1 or 2");
  if (!c.base.allFinite()) detail::throw_invalid(where, "base must be finite");
  detail::require_positive(where, "radius", c.radius);
  detail::require_positive(where, "height", c.height);
}

/// The cylinder's walls: the side wall, the floor and (unless open_top) the lid, in that order.
inline std::vector<Wall> container_walls(const CylinderContainer& c, std::uint32_t material = 0) {
  validate(c, "container_walls");
  const Vec3 up = c.axis_direction();
  std::vector<Wall> walls{cylinder_wall(c.base, up, c.radius, material),
                          Wall{Plane::through(c.base, up), Vec3::Zero(), material}};
  if (!c.open_top) walls.push_back(Wall{Plane::through(c.base + c.height * up, -up), Vec3::Zero(), material});
  return walls;
}

/// A convex container: the intersection of the free sides of `planes` (each Plane's normal
/// points into the container), e.g. a prism or a hopper's lower part. Its vertices and volume
/// are computed once, on construction. Throws std::invalid_argument unless there are 4 to 64
/// finite planes with unit normals that bound a finite region of positive volume.
class ConvexContainer {
 public:
  explicit ConvexContainer(std::vector<Plane> planes) : planes_(std::move(planes)) {
    constexpr const char* where = "ConvexContainer";
    if (planes_.size() < 4 || planes_.size() > 64) {
      detail::throw_invalid(where, "plane count", static_cast<double>(planes_.size()), "4 to 64");
    }
    for (const Plane& p : planes_) {
      if (!(p.normal.allFinite() && std::abs(p.normal.norm() - 1.0) < 1e-12 && std::isfinite(p.offset))) {
        detail::throw_invalid(where, "each plane must be finite with a unit normal (build it with Plane::through)");
      }
    }
    require_bounded(where);
    enumerate_vertices();
    volume_ = enclosed_volume();
    if (!(volume_ > 0.0)) detail::throw_invalid(where, "the planes enclose no volume (their free sides do not overlap)");
  }

  const std::vector<Plane>& planes() const { return planes_; }
  /// The corners of the region (each where three or more planes meet).
  const std::vector<Vec3>& vertices() const { return vertices_; }
  double volume() const { return volume_; }
  /// The smallest axis-aligned box around the region, as a (walled) box Container.
  Container bounding_box() const {
    Vec3 lower = vertices_.front(), upper = vertices_.front();
    for (const Vec3& v : vertices_) {
      lower = lower.cwiseMin(v);
      upper = upper.cwiseMax(v);
    }
    return Container{lower, upper};
  }
  /// Whether x lies on the free side of (or on) every plane.
  bool contains(const Vec3& x) const {
    for (const Plane& p : planes_) {
      if (p.signed_distance(x) < 0.0) return false;
    }
    return true;
  }

 private:
  // Unbounded exactly when a direction d != 0 has n . d >= 0 for every normal: the normals
  // span less than 3D, or an extreme ray of that cone lies along some n_i x n_j.
  void require_bounded(const char* where) const {
    Eigen::Matrix3d gram = Eigen::Matrix3d::Zero();
    for (const Plane& p : planes_) gram += p.normal * p.normal.transpose();
    const bool full_rank = gram.determinant() > 1e-12;
    bool open = !full_rank;
    for (std::size_t i = 0; i < planes_.size() && !open; ++i) {
      for (std::size_t j = i + 1; j < planes_.size() && !open; ++j) {
        const Vec3 d = planes_[i].normal.cross(planes_[j].normal);
        if (!(d.norm() > 1e-9)) continue;
        for (const double sign : {1.0, -1.0}) {
          bool all = true;
          for (const Plane& p : planes_) all = all && sign * p.normal.dot(d) >= -1e-12 * d.norm();
          open = open || all;
        }
      }
    }
    if (open) detail::throw_invalid(where, "the planes do not bound a finite region (add planes that close it)");
  }

  void enumerate_vertices() {
    std::vector<Vec3> candidates;
    double scale = 0.0;
    const std::size_t n = planes_.size();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        for (std::size_t k = j + 1; k < n; ++k) {
          // The three planes' common point by Cramer's rule in cross products (an LU solve would
          // cost every including translation unit its instantiation).
          const Vec3 &a = planes_[i].normal, &b = planes_[j].normal, &c = planes_[k].normal;
          const Vec3 bc = b.cross(c), ca = c.cross(a), ab = a.cross(b);
          const double determinant = a.dot(bc);
          if (!(std::abs(determinant) > 1e-12)) continue;
          const Vec3 x = (planes_[i].offset * bc + planes_[j].offset * ca + planes_[k].offset * ab) / determinant;
          if (!x.allFinite()) continue;
          candidates.push_back(x);
          scale = std::max(scale, x.cwiseAbs().maxCoeff());
        }
      }
    }
    tolerance_ = 1e-10 * std::max(scale, 1e-300);
    for (const Vec3& x : candidates) {
      bool inside = true;
      for (const Plane& p : planes_) inside = inside && p.signed_distance(x) >= -tolerance_;
      if (!inside) continue;
      bool known = false;
      for (const Vec3& v : vertices_) known = known || (v - x).cwiseAbs().maxCoeff() <= tolerance_;
      if (!known) vertices_.push_back(x);
    }
  }

  // Sum over the faces of area x height above the vertices' centre / 3 (a cone per face).
  double enclosed_volume() const {
    if (vertices_.size() < 4) return 0.0;
    Vec3 centre = Vec3::Zero();
    for (const Vec3& v : vertices_) centre += v;
    centre /= static_cast<double>(vertices_.size());
    double volume = 0.0;
    for (const Plane& p : planes_) {
      std::vector<Vec3> face;
      for (const Vec3& v : vertices_) {
        if (std::abs(p.signed_distance(v)) <= tolerance_) face.push_back(v);
      }
      if (face.size() < 3) continue;
      Vec3 middle = Vec3::Zero();
      for (const Vec3& v : face) middle += v;
      middle /= static_cast<double>(face.size());
      const Vec3 u = detail::any_normal_to(p.normal), w = p.normal.cross(u);
      std::sort(face.begin(), face.end(), [&](const Vec3& a, const Vec3& b) {
        return std::atan2((a - middle).dot(w), (a - middle).dot(u)) < std::atan2((b - middle).dot(w), (b - middle).dot(u));
      });
      double area = 0.0;
      for (std::size_t k = 0; k < face.size(); ++k) {
        area += (face[k] - middle).cross(face[(k + 1) % face.size()] - middle).dot(p.normal);
      }
      volume += std::abs(0.5 * area) * p.signed_distance(centre) / 3.0;
    }
    return volume;
  }

  std::vector<Plane> planes_;
  std::vector<Vec3> vertices_;
  double volume_ = 0.0;
  double tolerance_ = 0.0;
};

/// One plane wall per plane of the convex container, in its order.
inline std::vector<Wall> container_walls(const ConvexContainer& c, std::uint32_t material = 0) {
  std::vector<Wall> walls;
  for (const Plane& p : c.planes()) walls.push_back(Wall{p, Vec3::Zero(), material});
  return walls;
}

/// Whether a posed particle lies entirely inside the container's closed region (an open top
/// counts as closed at the container's height): no overlap with any of its surfaces. For
/// insertion into a mould.
template <SupportMap S>
bool holds(const Container& c, const S& shape, const Pose& pose) {
  for (int a = 0; a < 3; ++a) {
    if (c.periodic[a]) continue;
    const Vec3 axis = Vec3::Unit(a);
    if (collide_plane(shape, pose, Plane::through(c.lower, axis)).status == ContactStatus::overlap) return false;
    if (collide_plane(shape, pose, Plane::through(c.upper, -axis)).status == ContactStatus::overlap) return false;
  }
  return c.contains(pose.position);
}
template <SupportMap S>
bool holds(const CylinderContainer& c, const S& shape, const Pose& pose) {
  const Vec3 up = c.axis_direction();
  return c.contains(pose.position) &&
         collide_cylinder(shape, pose, CylinderSurface::through(c.base, up, c.radius)).status != ContactStatus::overlap &&
         collide_plane(shape, pose, Plane::through(c.base, up)).status != ContactStatus::overlap &&
         collide_plane(shape, pose, Plane::through(c.base + c.height * up, -up)).status != ContactStatus::overlap;
}
template <SupportMap S>
bool holds(const ConvexContainer& c, const S& shape, const Pose& pose) {
  if (!c.contains(pose.position)) return false;
  for (const Plane& p : c.planes()) {
    if (collide_plane(shape, pose, p).status == ContactStatus::overlap) return false;
  }
  return true;
}

/// A mould: a container with a curved or slanted wall, which the protocols fill by rejecting
/// what it does not hold() rather than by the box's exact extents.
template <class C>
concept Mould = std::same_as<C, CylinderContainer> || std::same_as<C, ConvexContainer>;

/// Throws std::invalid_argument unless lower < upper (finite) and open_top is not combined with
/// a periodic z.
inline void validate(const Container& c, const char* where = "Container") {
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(c.lower[a]) && std::isfinite(c.upper[a]) && c.lower[a] < c.upper[a])) {
      detail::throw_invalid(where, "container upper - lower along axis " + std::to_string(a),
                            c.upper[a] - c.lower[a], "finite and > 0");
    }
  }
  if (c.open_top && c.periodic[2]) {
    detail::throw_invalid(where, "open_top with a periodic z axis; allowed: one or the other");
  }
}

/// The broadphase domain a World needs for `container`: set it as WorldDef::domain.
inline PeriodicDomain periodic_domain(const Container& container) {
  validate(container, "periodic_domain");
  return PeriodicDomain{container.lower, container.upper, container.periodic};
}

/// `def` with its domain set to the container's periodic axes.
inline WorldDef with_container(WorldDef def, const Container& container) {
  def.domain = periodic_domain(container);
  return def;
}

/// The container's walls (non-periodic axes; no top if open_top), in box_walls order.
inline std::vector<Wall> container_walls(const Container& container, std::uint32_t material = 0) {
  validate(container, "container_walls");
  BoxOpenings openings;
  for (int a = 0; a < 3; ++a) openings.lower[a] = openings.upper[a] = container.periodic[a];
  openings.upper[2] = openings.upper[2] || container.open_top;
  return box_walls(container.lower, container.upper, openings, material);
}

namespace detail {

/// Calls f(particle_set) for each shape type of the world.
template <Shape... Ws, class F>
void for_each_particle_set(const World<Ws...>& world, F&& f) {
  (f(world.template particles<Ws>()), ...);
}

/// Highest point of the World's particles (exact support along z); -infinity with none.
template <Shape... Ws>
double highest_top(const World<Ws...>& world) {
  double top = -std::numeric_limits<double>::infinity();
  for_each_particle_set(world, [&](const auto& set) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      const Vec3 up = set.orientation[i].conjugate() * Vec3::UnitZ();
      top = std::max(top, set.position[i].z() + up.dot(Vec3(set.shape[i].support(up))));
    }
  });
  return top;
}

/// Throws unless the World's periodic axes and periods are the container's.
template <Shape... Ws>
void require_matching_domain(const World<Ws...>& world, const Container& c, const char* where) {
  const PeriodicDomain& d = world.def().domain;
  for (int a = 0; a < 3; ++a) {
    if (d.periodic[a] != c.periodic[a]) {
      throw_invalid(where, "the World's periodic axes differ from the container's (axis " +
                               std::to_string(a) + "); build the World with with_container()");
    }
    if (c.periodic[a] && !(d.lower[a] == c.lower[a] && d.upper[a] == c.upper[a])) {
      throw_invalid(where, "the World's periodic domain differs from the container along axis " +
                               std::to_string(a));
    }
  }
}

/// Whether two walls are the same surface of the same material (a cylinder wall's plane is
/// unused, so the kinds must match first).
inline bool same_wall(const Wall& a, const Wall& b) {
  if (a.kind != b.kind || a.material != b.material) return false;
  if (a.kind == WallKind::cylinder) {
    return a.cylinder.point == b.cylinder.point && a.cylinder.axis == b.cylinder.axis &&
           a.cylinder.radius == b.cylinder.radius;
  }
  return a.plane.normal == b.plane.normal && a.plane.offset == b.plane.offset;
}

/// Adds the walls the World does not have yet (same_wall), so that a second pour into the same
/// container does not double its walls.
template <Shape... Ws>
void add_missing_walls(World<Ws...>& world, const std::vector<Wall>& walls) {
  for (const Wall& wall : walls) {
    bool present = false;
    for (const Wall& w : world.walls()) present = present || same_wall(w, wall);
    if (!present) world.add_wall(wall);
  }
}

/// Throws unless the World has no periodic axis: a mould has walls on every side.
template <Shape... Ws>
void require_no_periodic_axis(const World<Ws...>& world, const char* where) {
  const PeriodicDomain& d = world.def().domain;
  for (int a = 0; a < 3; ++a) {
    if (d.periodic[a]) {
      throw_invalid(where, "the World is periodic along axis " + std::to_string(a) +
                               "; a mould has walls on every side (build the World without periodic axes)");
    }
  }
}

/// Volume of a ball of radius r between the planes z = lo and z = hi (centre at 0): exact, from
/// the cap volume pi h^2 (3 r - h) / 3.
inline double ball_slab_volume(double r, double lo, double hi) {
  const auto below = [r](double z) {  // volume of the ball under z
    const double h = std::clamp(z + r, 0.0, 2.0 * r);
    return std::numbers::pi * h * h * (3.0 * r - h) / 3.0;
  };
  return std::max(0.0, below(hi) - below(lo));
}

/// Section area of a particle by the plane normal . x = t (world frame).
template <Shape S>
double section_area_at(const S& shape, const Pose& pose, const Vec3& normal, double t) {
  const SectionPlane plane{normal * t, normal};
  if constexpr (std::same_as<S, Ellipsoid> || std::same_as<S, Sphere>) {
    const std::optional<SectionEllipse> ellipse = section_ellipse(shape, pose, plane);
    return ellipse ? ellipse->area() : 0.0;
  } else {
    const std::optional<SectionPolygon> cut = section(shape, pose, plane);
    return cut ? cut->area : 0.0;
  }
}

/// Volume of the particle between the planes n . x = lo and n . x = hi (n unit). Exact for a
/// Sphere (caps) and, by 2-point Gauss-Legendre on each piece where the section area is a
/// quadratic in the height, for an Ellipsoid (one piece) and a Polytope (pieces between vertex
/// heights). Another shape counts whole if its centroid lies in the slab.
template <Shape S>
double slab_volume(const S& shape, const Pose& pose, const Vec3& n, double lo, double hi) {
  const Eigen::Matrix3d rotation = pose.orientation.toRotationMatrix();
  const Vec3 body_n = rotation.transpose() * n;
  const double centre = n.dot(pose.position);
  const double top = centre + body_n.dot(Vec3(shape.support(body_n)));
  const double bottom = centre + body_n.dot(Vec3(shape.support(-body_n)));
  if (!(hi > bottom && lo < top)) return 0.0;
  if (lo <= bottom && hi >= top) return shape.volume();
  if constexpr (std::same_as<S, Sphere>) {
    return ball_slab_volume(shape.radius(), lo - centre, hi - centre);
  } else if constexpr (std::same_as<S, Ellipsoid> || Polytope<S>) {
    std::vector<double> breaks{std::max(lo, bottom), std::min(hi, top)};
    if constexpr (Polytope<S>) {
      for (const auto& v : shape.vertices()) {
        const double h = centre + body_n.dot(Vec3(v));
        if (h > breaks[0] && h < breaks[1]) breaks.push_back(h);
      }
      std::sort(breaks.begin(), breaks.end());
    }
    const double node = 1.0 / (2.0 * std::numbers::sqrt3);  // (1 / sqrt 3) / 2 on [0, 1]
    double volume = 0.0;
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
      const double a = breaks[k], b = breaks[k + 1], mid = 0.5 * (a + b), half = b - a;
      if (!(half > 0.0)) continue;
      volume += 0.5 * half * (section_area_at(shape, pose, n, mid - node * half) +
                              section_area_at(shape, pose, n, mid + node * half));
    }
    return std::min(volume, shape.volume());
  } else {
    return (centre >= lo && centre < hi) ? shape.volume() : 0.0;
  }
}

}  // namespace detail

/// Total exact volume of the World's particles.
template <Shape... Ws>
double solid_volume(const World<Ws...>& world) {
  double total = 0.0;
  detail::for_each_particle_set(world, [&](const auto& set) {
    for (const auto& s : set.shape) total += s.volume();
  });
  return total;
}

/// Solid volume / container volume, from the exact particle volumes (every particle inside the
/// container, as the protocols keep them; the small contact overlaps with walls count inside).
template <Shape... Ws>
double container_packing_fraction(const World<Ws...>& world, const Container& container) {
  validate(container, "container_packing_fraction");  // a flat box would give inf or NaN
  return solid_volume(world) / container.volume();
}
template <Shape... Ws>
double container_packing_fraction(const World<Ws...>& world, const CylinderContainer& container) {
  validate(container, "container_packing_fraction");
  return solid_volume(world) / container.volume();
}
template <Shape... Ws>
double container_packing_fraction(const World<Ws...>& world, const ConvexContainer& container) {
  return solid_volume(world) / container.volume();  // validated when constructed
}

namespace detail {

/// Solid volume of the World's particles between lo <= x.axis < hi (slab_volume of each);
/// throws std::invalid_argument unless lo < hi, both finite.
template <Shape... Ws>
double slab_solid_volume(const World<Ws...>& world, const Vec3& axis, double lo, double hi, const char* where) {
  require_finite(where, "lo", lo);
  require_finite(where, "hi", hi);
  if (!(hi > lo)) throw_invalid(where, "hi - lo", hi - lo, "> 0");
  double inside = 0.0;
  for_each_particle_set(world, [&](const auto& set) {
    for (std::size_t i = 0; i < set.size(); ++i) {
      inside += slab_volume(set.shape[i], Pose{set.position[i], set.orientation[i]}, axis, lo, hi);
    }
  });
  return inside;
}

}  // namespace detail

/// Packing fraction in the horizontal slab lo <= z < hi of the container's cross-section:
/// particle volume inside the slab (detail::slab_volume: exact for spheres, ellipsoids and
/// polytopes) over the slab volume. Along periodic axes the slab spans the period, so there is
/// no wall effect; along walled ones it includes the wall zone.
template <Shape... Ws>
double slab_packing_fraction(const World<Ws...>& world, const Container& container, double lo,
                             double hi) {
  constexpr const char* where = "slab_packing_fraction";
  validate(container, where);
  const double inside = detail::slab_solid_volume(world, Vec3::UnitZ(), lo, hi, where);
  const Vec3 e = container.extent();
  return inside / (e.x() * e.y() * (hi - lo));
}

/// Packing fraction in the slab lo <= x[axis] < hi of the cylinder (world coordinates along its
/// axis): particle volume inside the slab (as for a box) over pi r^2 (hi - lo). The slab
/// includes the wall zone at the side wall.
template <Shape... Ws>
double slab_packing_fraction(const World<Ws...>& world, const CylinderContainer& container, double lo,
                             double hi) {
  constexpr const char* where = "slab_packing_fraction";
  validate(container, where);
  const double inside = detail::slab_solid_volume(world, container.axis_direction(), lo, hi, where);
  return inside / (std::numbers::pi * container.radius * container.radius * (hi - lo));
}

}  // namespace grainpack
