// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// A packed structure described without a stepper: per shape type, spans of shapes, positions,
// orientations (and optionally velocities and ids). The writers of io/ and the structure
// analysis of structure/packing_statistics.hpp take any "structure source": a StructureView, a
// PackedStructure (which owns its particles), or a World once structure/world_structure.hpp is
// included. A host code with its own stepper points a StructureView at its own arrays.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "grainpack/shapes/periodic_domain.hpp"
#include "grainpack/shapes/pose.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace grainpack {

/// The particles of one shape type, as parallel spans (structure of arrays, as the World keeps
/// them). World frame; `orientations` are unit quaternions body -> world, body origin at the
/// centroid. `velocities`, `ids` and `tags` may be empty: velocities and tags are then zero and
/// ids are given in order across the types of the StructureView (first type first).
template <Shape S>
struct ParticleSpan {
  std::span<const S> shapes;
  std::span<const Vec3> positions;
  std::span<const Eigen::Quaterniond> orientations;
  std::span<const Vec3> velocities{};
  std::span<const std::size_t> ids{};
  std::span<const std::uint32_t> tags{};  ///< the host's kind or class id of each particle

  std::size_t size() const { return shapes.size(); }
  Pose pose(std::size_t i) const { return Pose{positions[i], orientations[i]}; }
  Vec3 velocity(std::size_t i) const { return velocities.empty() ? Vec3::Zero() : velocities[i]; }
};

/// One particle as a visitor of a structure sees it, besides its shape.
struct ParticleRecord {
  std::size_t index = 0;     ///< dense position in the structure, 0 .. size() - 1, type by type
  std::size_t id = 0;        ///< the particle's id (the World's id, or the host's)
  std::size_t shape_type = 0;  ///< index of the shape type in the structure's type list
  Pose pose;
  Vec3 velocity = Vec3::Zero();
  std::uint32_t tag = 0;     ///< the particle's kind or class id (World::add's tag)
};

/// A packed structure of particles of the shape types `Shapes...`, viewed (not owned) through
/// one ParticleSpan per type, and the periodic cell, if any (a non-periodic domain by default).
/// Cheap to copy; the arrays it points at must outlive it and stay unchanged while it is used.
template <Shape... Shapes>
class StructureView {
 public:
  static constexpr std::size_t type_count = sizeof...(Shapes);
  static_assert(type_count >= 1, "StructureView needs at least one shape type");

  /// Throws std::invalid_argument if the spans of a type differ in length (velocities and ids
  /// may be empty) or a periodic axis has no positive period.
  explicit StructureView(std::tuple<ParticleSpan<Shapes>...> sets, PeriodicDomain domain = {})
      : sets_(std::move(sets)), domain_(domain) {
    constexpr std::string_view where = "StructureView";
    std::size_t offset = 0;
    for_each_set([&](const auto& set, std::size_t type) {
      const std::size_t n = set.shapes.size();
      const auto check = [&](std::size_t size, const char* what, bool may_be_empty) {
        if (size != n && !(may_be_empty && size == 0)) {
          detail::throw_invalid(where, "shape type " + std::to_string(type) + ": " + what +
                                           " has " + std::to_string(size) + " entries but shapes has " +
                                           std::to_string(n) + "; allowed: equal lengths" +
                                           (may_be_empty ? " or empty" : ""));
        }
      };
      check(set.positions.size(), "positions", false);
      check(set.orientations.size(), "orientations", false);
      check(set.velocities.size(), "velocities", true);
      check(set.ids.size(), "ids", true);
      check(set.tags.size(), "tags", true);
      offsets_[type] = offset;
      offset += n;
    });
    size_ = offset;
    for (int a = 0; a < 3; ++a) {
      if (domain_.periodic[a] && !(domain_.upper[a] - domain_.lower[a] > 0.0 &&
                                   std::isfinite(domain_.upper[a] - domain_.lower[a]))) {
        detail::throw_invalid(where, "periodic length", domain_.upper[a] - domain_.lower[a],
                              "finite and > 0");
      }
    }
  }

  /// Number of particles of all types.
  std::size_t size() const { return size_; }
  const PeriodicDomain& domain() const { return domain_; }
  bool periodic() const { return domain_.any_periodic(); }

  template <std::size_t I>
  const auto& set() const { return std::get<I>(sets_); }
  /// Dense index of the first particle of shape type `type`.
  std::size_t offset(std::size_t type) const { return offsets_[type]; }

  /// Calls f(set, type) for each shape type's ParticleSpan, in type order.
  template <class F>
  void for_each_set(F&& f) const {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (f(std::get<I>(sets_), I), ...);
    }(std::index_sequence_for<Shapes...>{});
  }

  /// Calls f(shape, record) for every particle, type by type, in index order.
  template <class F>
  void for_each_particle(F&& f) const {
    for_each_set([&](const auto& set, std::size_t type) {
      for (std::size_t i = 0; i < set.size(); ++i) f(set.shapes[i], record(set, type, i));
    });
  }

  /// Calls f(shape, record) for the particle with dense index `index` (< size()).
  template <class F>
  void visit(std::size_t index, F&& f) const {
    if (!(index < size_)) {
      detail::throw_invalid("StructureView::visit", "index", static_cast<double>(index),
                            "< size() = " + std::to_string(size_));
    }
    for_each_set([&](const auto& set, std::size_t type) {
      if (index >= offsets_[type] && index - offsets_[type] < set.size()) {
        const std::size_t i = index - offsets_[type];
        f(set.shapes[i], record(set, type, i));
      }
    });
  }

  /// The id of the particle with dense index `index`.
  std::size_t id(std::size_t index) const {
    std::size_t out = index;
    visit(index, [&](const auto&, const ParticleRecord& r) { out = r.id; });
    return out;
  }

  /// `to` moved by whole periods to the image nearest `from` (unchanged on non-periodic axes).
  Vec3 nearest_image(const Vec3& from, const Vec3& to) const {
    return domain_.nearest_image(from, to);
  }

 private:
  template <class Set>
  ParticleRecord record(const Set& set, std::size_t type, std::size_t i) const {
    ParticleRecord r;
    r.index = offsets_[type] + i;
    r.id = set.ids.empty() ? r.index : set.ids[i];
    r.shape_type = type;
    r.pose = set.pose(i);
    r.velocity = set.velocity(i);
    r.tag = set.tags.empty() ? 0 : set.tags[i];
    return r;
  }

  std::tuple<ParticleSpan<Shapes>...> sets_;
  PeriodicDomain domain_;
  std::array<std::size_t, type_count> offsets_{};
  std::size_t size_ = 0;
};

/// A view of the given spans (deduces the shape types).
template <Shape... Shapes>
StructureView<Shapes...> make_structure(ParticleSpan<Shapes>... sets) {
  return StructureView<Shapes...>(std::tuple<ParticleSpan<Shapes>...>(sets...));
}

/// A packed structure that owns its particles: for tests, for host codes that keep particles as
/// an array of structures, and for structures read back from files. Ids are given in insertion
/// order across all types, as World::add does.
template <Shape... Shapes>
class PackedStructure {
  template <class S>
  static constexpr std::size_t count_of = (std::size_t{std::is_same_v<S, Shapes>} + ...);
  static_assert(((count_of<Shapes> == 1) && ...), "PackedStructure: each shape type once");

 public:
  /// The periodic cell of the structure, if any.
  PeriodicDomain domain{};

  /// Adds a particle of `shape` placed by `pose` (its quaternion is normalised) with the kind or
  /// class id `tag`; returns its id. Throws std::invalid_argument for a non-finite pose or
  /// velocity.
  template <class S>
    requires(count_of<std::remove_cvref_t<S>> == 1)
  std::size_t add(S&& shape, const Pose& pose, const Vec3& velocity = Vec3::Zero(), std::uint32_t tag = 0) {
    using T = std::remove_cvref_t<S>;
    if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite() ||
        !(pose.orientation.norm() > 0.0) || !velocity.allFinite()) {
      detail::throw_invalid("PackedStructure::add",
                            "pose and velocity must be finite, with a non-zero quaternion");
    }
    auto& store = std::get<Store<T>>(stores_);
    store.shapes.push_back(std::forward<S>(shape));
    store.positions.push_back(pose.position);
    store.orientations.push_back(pose.orientation.normalized());
    store.velocities.push_back(velocity);
    store.ids.push_back(next_id_);
    store.tags.push_back(tag);
    return next_id_++;
  }

  std::size_t size() const { return next_id_; }

  /// A view of the particles (invalidated by the next add()).
  StructureView<Shapes...> view() const {
    return StructureView<Shapes...>(
        std::tuple<ParticleSpan<Shapes>...>(std::get<Store<Shapes>>(stores_).span()...), domain);
  }

 private:
  template <class S>
  struct Store {
    std::vector<S> shapes;
    std::vector<Vec3> positions;
    std::vector<Eigen::Quaterniond> orientations;
    std::vector<Vec3> velocities;
    std::vector<std::size_t> ids;
    std::vector<std::uint32_t> tags;
    ParticleSpan<S> span() const { return {shapes, positions, orientations, velocities, ids, tags}; }
  };
  std::tuple<Store<Shapes>...> stores_;
  std::size_t next_id_ = 0;
};

/// structure_of: the StructureView of a structure source. Overloads for World are in
/// structure/world_structure.hpp; a host code may add one for its own type (found by ADL).
template <Shape... Shapes>
StructureView<Shapes...> structure_of(const StructureView<Shapes...>& view) {
  return view;
}
template <Shape... Shapes>
StructureView<Shapes...> structure_of(const PackedStructure<Shapes...>& structure) {
  return structure.view();
}

namespace detail {
template <class T>
struct is_structure_view : std::false_type {};
template <Shape... Shapes>
struct is_structure_view<StructureView<Shapes...>> : std::true_type {};
}  // namespace detail

/// Anything `structure_of(source)` (found by ADL) turns into a StructureView.
template <class T>
concept StructureSource = requires(const T& source) {
  { structure_of(source) };
  requires detail::is_structure_view<std::remove_cvref_t<decltype(structure_of(source))>>::value;
};

/// A short name for a shape type, for file headers and legends: S::shape_name if the type has
/// one (a host type may declare `static constexpr std::string_view shape_name = "..."`), else
/// "sphere", "ellipsoid", "polyhedron" (any Polytope) or "shape".
template <Shape S>
constexpr std::string_view shape_type_name() {
  if constexpr (requires { std::string_view(S::shape_name); }) {
    return std::string_view(S::shape_name);
  } else if constexpr (std::same_as<S, Sphere>) {
    return "sphere";
  } else if constexpr (std::same_as<S, Ellipsoid>) {
    return "ellipsoid";
  } else if constexpr (Polytope<S>) {
    return "polyhedron";
  } else {
    return "shape";
  }
}

namespace detail {

inline void append_bits(std::string& key, double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value == 0.0 ? 0.0 : value);  // -0 == +0
  key.append(reinterpret_cast<const char*>(&bits), sizeof bits);
}

/// A byte string that identifies a shape value, so that meshes and sizes are computed once per
/// distinct shape. Exact for Sphere (radius), Ellipsoid (semi-axes) and polytopes (vertices and
/// face sizes); for any other type the bits of volume, area, bounding radius and the support
/// points in the 26 directions of a cube's corners, edges and faces, which two different convex
/// shapes share only by construction.
template <Shape S>
std::string shape_fingerprint(const S& shape) {
  std::string key;
  if constexpr (std::same_as<S, Sphere>) {
    append_bits(key, shape.radius());
  } else if constexpr (std::same_as<S, Ellipsoid>) {
    for (int k = 0; k < 3; ++k) append_bits(key, shape.semi_axes()[k]);
  } else if constexpr (Polytope<S>) {
    for (const auto& p : shape.vertices()) {
      const Vec3 v(p);
      for (int k = 0; k < 3; ++k) append_bits(key, v[k]);
    }
    for (const auto& face : shape.faces()) {
      append_bits(key, static_cast<double>(std::size(face)));
      for (const auto index : face) append_bits(key, static_cast<double>(index));
    }
  } else {
    append_bits(key, shape.volume());
    append_bits(key, shape.surface_area());
    append_bits(key, shape.bounding_radius());
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z) {
          if (x == 0 && y == 0 && z == 0) continue;
          const Vec3 p(shape.support(Vec3(x, y, z)));
          for (int k = 0; k < 3; ++k) append_bits(key, p[k]);
        }
  }
  return key;
}

}  // namespace detail

/// How particle surfaces are meshed for output and for the clipping of shapes that are neither
/// polytopes nor ellipsoids.
struct MeshOptions {
  /// Longest triangle edge as a fraction of each particle's bounding radius, for curved shapes
  /// (a sphere at 0.25 gets 720 triangles, its area 1.4% low). Allowed: finite and > 0.
  double relative_element_size = 0.25;
  /// false: polytopes keep their faces (fanned, no extra vertices; exact and smallest); true:
  /// their edges are refined to the same relative element size too.
  bool refine_polytopes = false;
};

/// Meshes of particle shapes, tessellated once per distinct shape value (shape_fingerprint) and
/// kept, so a structure of thousands of equal or few distinct shapes is meshed a few times
/// only, and a time series is meshed once.
template <Shape S>
class MeshCache {
 public:
  explicit MeshCache(MeshOptions options = {}) : options_(options) {
    detail::require_positive("MeshOptions", "relative_element_size", options_.relative_element_size);
  }

  /// The body-frame mesh of `shape` (a reference valid while the cache lives).
  const TriangleMesh& mesh(const S& shape) {
    std::string key = detail::shape_fingerprint(shape);
    const auto it = meshes_.find(key);
    if (it != meshes_.end()) return it->second;
    const double radius = shape.bounding_radius();
    double size = options_.relative_element_size * radius;
    if (Polytope<S> && !options_.refine_polytopes) size = 4.0 * radius;  // edges <= 2 R
    size = std::max(size, min_element_size(shape));
    return meshes_.emplace(std::move(key), tessellate(shape, size)).first->second;
  }

  /// Number of distinct shapes meshed so far.
  std::size_t size() const { return meshes_.size(); }
  const MeshOptions& options() const { return options_; }

 private:
  MeshOptions options_;
  std::unordered_map<std::string, TriangleMesh> meshes_;
};

/// One MeshCache per shape type of a structure.
template <Shape... Shapes>
class StructureMeshCache {
 public:
  explicit StructureMeshCache(MeshOptions options = {}) : caches_(MeshCache<Shapes>(options)...) {}
  template <class S>
  const TriangleMesh& mesh(const S& shape) {
    return std::get<MeshCache<S>>(caches_).mesh(shape);
  }
  /// Distinct shapes meshed so far, over all types.
  std::size_t size() const {
    return std::apply([](const auto&... c) { return (c.size() + ...); }, caches_);
  }

 private:
  std::tuple<MeshCache<Shapes>...> caches_;
};

/// The cache type for a structure source's shape types.
template <class View>
struct mesh_cache_for;
template <Shape... Shapes>
struct mesh_cache_for<StructureView<Shapes...>> {
  using type = StructureMeshCache<Shapes...>;
};
template <class View>
using mesh_cache_t = typename mesh_cache_for<std::remove_cvref_t<View>>::type;

/// The world-frame axis-aligned bounding box of a posed shape, exact: from the support points
/// along +-x, +-y, +-z.
template <SupportMap S>
Eigen::AlignedBox3d world_bounds(const S& shape, const Pose& pose) {
  const Eigen::Quaterniond q = pose.orientation.normalized();
  const Mat3 to_body = q.toRotationMatrix().transpose();
  Vec3 lower, upper;
  for (int a = 0; a < 3; ++a) {
    const Vec3 d = to_body.col(a);  // world axis a in the body frame
    upper[a] = pose.position[a] + d.dot(Vec3(shape.support(d)));
    lower[a] = pose.position[a] + d.dot(Vec3(shape.support(Vec3(-d))));
  }
  return Eigen::AlignedBox3d(lower, upper);
}

/// Calls f(shift) for every periodic image shift (a combination of 0 and +-1 period along the
/// periodic axes) under which a body at `position` with bounding `radius` can reach `region`.
/// Non-periodic domains give the single shift 0.
template <class F>
void for_each_periodic_image(const PeriodicDomain& domain, const Vec3& position, double radius,
                             const Eigen::AlignedBox3d& region, F&& f) {
  std::array<std::array<double, 3>, 3> shifts{};
  std::array<int, 3> counts{1, 1, 1};
  for (int a = 0; a < 3; ++a) {
    shifts[a][0] = 0.0;
    if (!domain.periodic[a]) continue;
    const double period = domain.upper[a] - domain.lower[a];
    for (const double s : {-period, period}) {
      const double x = position[a] + s;
      if (x + radius > region.min()[a] && x - radius < region.max()[a]) shifts[a][counts[a]++] = s;
    }
  }
  for (int i = 0; i < counts[0]; ++i)
    for (int j = 0; j < counts[1]; ++j)
      for (int k = 0; k < counts[2]; ++k) f(Vec3(shifts[0][i], shifts[1][j], shifts[2][k]));
}

}  // namespace grainpack
