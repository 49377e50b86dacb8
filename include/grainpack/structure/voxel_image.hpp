// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Voxel images of a packed structure, as the digital-image models of cement hydration and
// transport start from them (CEMHYD3D: 100^3 voxels of 1 um): each voxel holds the particle
// whose body contains the voxel's centre, or pore. Inside tests are exact per shape kind
// (sphere and ellipsoid by their quadratic form, polytopes by their face planes, any other
// shape by its radial function through the support map), so the image's only error is the
// sampling at the voxel centres. Periodic structures wrap: every image of a particle that
// reaches the grid is drawn. Then the connectivity of a phase (pore or solid): clusters,
// spanning between opposite faces (percolation) and the fraction of the phase that spans.

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/analysis/structure.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/ray_cast.hpp"

namespace grainpack {

/// The largest voxel count of one image (4 bytes each: 8 GiB; voxel indices fit 32 bits).
inline constexpr std::size_t max_voxel_count = std::size_t{1} << 31;

/// A regular grid of cubic voxels: voxel (i, j, k) spans origin + voxel_size * [i, i + 1) x ...
struct VoxelGrid {
  Vec3 origin = Vec3::Zero();             ///< lower corner of voxel (0, 0, 0)
  double voxel_size = 0.0;                ///< edge length of a voxel
  std::array<std::size_t, 3> count{};     ///< voxels along x, y, z
  std::array<bool, 3> periodic{};         ///< the grid is one period along this axis

  std::size_t size() const { return count[0] * count[1] * count[2]; }
  /// Linear index, x fastest (the order of VTK ImageData and of CEMHYD3D's images).
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const { return i + count[0] * (j + count[1] * k); }
  Vec3 centre(std::size_t i, std::size_t j, std::size_t k) const {
    return origin + voxel_size * Vec3(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5,
                                      static_cast<double>(k) + 0.5);
  }
  Eigen::AlignedBox3d box() const {
    return Eigen::AlignedBox3d(origin, origin + voxel_size * Vec3(static_cast<double>(count[0]),
                                                                  static_cast<double>(count[1]),
                                                                  static_cast<double>(count[2])));
  }
};

/// The grid of cubic voxels of edge `voxel_size` from box.min(), covering `box` (the last voxel
/// along an axis may reach beyond box.max() by less than one voxel). Along each axis in
/// `periodic` the box is one period and must hold a whole number of voxels (within 1e-9).
/// Throws std::invalid_argument for a box without positive finite extents, a voxel size not
/// finite and > 0, a period that is not a whole number of voxels, or more than max_voxel_count
/// voxels.
inline VoxelGrid voxel_grid(const Eigen::AlignedBox3d& box, double voxel_size, std::array<bool, 3> periodic = {}) {
  constexpr const char* where = "voxel_grid";
  detail::require_positive(where, "voxel_size", voxel_size);
  VoxelGrid grid;
  grid.origin = box.min();
  grid.voxel_size = voxel_size;
  grid.periodic = periodic;
  double total = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double extent = box.max()[a] - box.min()[a];
    if (!(std::isfinite(extent) && extent > 0.0 && std::isfinite(box.min()[a]))) {
      detail::throw_invalid(where, "box extent along axis " + std::to_string(a), extent, "finite and > 0");
    }
    const double voxels = extent / voxel_size;
    if (!(voxels <= static_cast<double>(max_voxel_count))) {
      detail::throw_invalid(where, "voxel_size", voxel_size,
                            "at most " + std::to_string(max_voxel_count) + " voxels in all");
    }
    const double whole = std::round(voxels);
    if (periodic[a] && !(std::abs(voxels - whole) <= 1e-9 * std::max(1.0, voxels) && whole >= 1.0)) {
      detail::throw_invalid(where, "voxel_size", voxel_size,
                            "a whole number of voxels per period along axis " + std::to_string(a) + " (the period is " +
                                detail::to_text(extent) + ")");
    }
    const double n = periodic[a] ? whole : std::max(1.0, std::ceil(voxels * (1.0 - 1e-12)));
    grid.count[static_cast<std::size_t>(a)] = static_cast<std::size_t>(n);
    total *= n;
  }
  if (!(total <= static_cast<double>(max_voxel_count))) {
    detail::throw_invalid(where, "voxel_size", voxel_size,
                          "at most " + std::to_string(max_voxel_count) + " voxels in all (this gives " +
                              detail::to_text(total) + ")");
  }
  return grid;
}

/// A voxel image of a structure: per voxel 0 for pore, else 1 + the dense index of the
/// particle (StructureView order: type by type) whose body holds the voxel's centre. Where
/// particles overlap, the one of lower index holds the voxel.
struct PhaseImage {
  VoxelGrid grid;
  std::vector<std::uint32_t> label;

  bool solid(std::size_t voxel) const { return label[voxel] != 0; }
  /// Fraction of voxels that are solid (the image's packing fraction).
  double solid_fraction() const {
    std::size_t solid_count = 0;
    for (const std::uint32_t l : label) solid_count += l != 0;
    return label.empty() ? 0.0 : static_cast<double>(solid_count) / static_cast<double>(label.size());
  }
};

namespace detail {

/// Whether the body-frame point q lies in the shape (boundary included).
template <Shape S>
bool shape_contains(const S& shape, const Vec3& q) {
  if constexpr (std::same_as<S, Sphere>) {
    return q.squaredNorm() <= shape.radius() * shape.radius();
  } else if constexpr (std::same_as<S, Ellipsoid>) {
    const Vec3 a = shape.semi_axes();
    return (q.array() / a.array()).square().sum() <= 1.0;
  } else if constexpr (Polytope<S>) {
    const auto& faces = shape.faces();
    const auto& normals = shape.face_normals();
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const Vec3 n(normals[f]);
      const Vec3 on_face(shape.vertices()[static_cast<std::size_t>(*faces[f].begin())]);
      if (n.dot(q - on_face) > 0.0) return false;
    }
    return true;
  } else {
    const double r = q.norm();
    return r == 0.0 || r <= boundary_distance(shape, q / r);
  }
}

/// First voxel index along an axis whose centre is at or above x (clamped to [0, n]).
inline std::size_t first_centre_at_or_above(double x, double origin, double size, std::size_t n) {
  const double t = std::ceil((x - origin) / size - 0.5);
  if (!(t > 0.0)) return 0;
  return t >= static_cast<double>(n) ? n : static_cast<std::size_t>(t);
}

}  // namespace detail

/// The voxel image of `source` on `grid` (see PhaseImage). A structure with a periodic domain
/// draws every periodic image of each particle that reaches the grid. Throws
/// std::invalid_argument for a grid without voxels or with more than max_voxel_count, a voxel
/// size not finite and > 0, or more particles than a label holds.
template <StructureSource Source>
PhaseImage voxelize(const Source& source, const VoxelGrid& grid) {
  constexpr const char* where = "voxelize";
  detail::require_positive(where, "grid.voxel_size", grid.voxel_size);
  if (!grid.origin.allFinite()) detail::throw_invalid(where, "grid.origin must be finite");
  double total = 1.0;
  for (const std::size_t n : grid.count) total *= static_cast<double>(n);
  if (!(total >= 1.0 && total <= static_cast<double>(max_voxel_count))) {
    detail::throw_invalid(where, "grid voxel count", total, "[1, " + std::to_string(max_voxel_count) + "]");
  }
  const auto view = structure_of(source);
  if (view.size() >= std::numeric_limits<std::uint32_t>::max()) {
    detail::throw_invalid(where, "particle count", static_cast<double>(view.size()), "below 2^32 - 1");
  }
  PhaseImage image;
  image.grid = grid;
  image.label.assign(grid.size(), 0);
  const Eigen::AlignedBox3d region = grid.box();
  // Lower index first, and a voxel once taken stays: overlaps go to the lower index.
  view.for_each_particle([&](const auto& shape, const ParticleRecord& r) {
    const Eigen::AlignedBox3d bounds = world_bounds(shape, r.pose);
    const double radius = 0.5 * bounds.diagonal().maxCoeff();
    const Mat3 to_body = r.pose.orientation.normalized().toRotationMatrix().transpose();
    const auto label = static_cast<std::uint32_t>(r.index + 1);
    for_each_periodic_image(view.domain(), bounds.center(), radius, region, [&](const Vec3& shift) {
      std::array<std::size_t, 3> lo{}, hi{};
      for (int a = 0; a < 3; ++a) {
        const auto axis = static_cast<std::size_t>(a);
        lo[axis] = detail::first_centre_at_or_above(bounds.min()[a] + shift[a], grid.origin[a], grid.voxel_size,
                                                    grid.count[axis]);
        hi[axis] = detail::first_centre_at_or_above(bounds.max()[a] + shift[a], grid.origin[a], grid.voxel_size,
                                                    grid.count[axis]);
        // A centre exactly on the upper bound belongs in too.
        if (hi[axis] < grid.count[axis] &&
            grid.origin[a] + grid.voxel_size * (static_cast<double>(hi[axis]) + 0.5) <= bounds.max()[a] + shift[a]) {
          ++hi[axis];
        }
      }
      const Vec3 centre = r.pose.position + shift;
      for (std::size_t k = lo[2]; k < hi[2]; ++k) {
        for (std::size_t j = lo[1]; j < hi[1]; ++j) {
          for (std::size_t i = lo[0]; i < hi[0]; ++i) {
            std::uint32_t& cell = image.label[grid.index(i, j, k)];
            if (cell != 0) continue;
            if (detail::shape_contains(shape, Vec3(to_body * (grid.centre(i, j, k) - centre)))) cell = label;
          }
        }
      }
    });
  });
  return image;
}

/// The voxel image of `source` with voxels of edge `voxel_size` over `box`, periodic where the
/// structure's domain is (the box must then be its period along those axes).
template <StructureSource Source>
PhaseImage voxelize(const Source& source, const Eigen::AlignedBox3d& box, double voxel_size) {
  const auto view = structure_of(source);
  const PeriodicDomain& domain = view.domain();
  for (int a = 0; a < 3; ++a) {
    if (domain.periodic[a] && !(box.min()[a] == domain.lower[a] && box.max()[a] == domain.upper[a])) {
      detail::throw_invalid("voxelize", "box along periodic axis " + std::to_string(a) +
                                            " must be the period [" + detail::to_text(domain.lower[a]) + ", " +
                                            detail::to_text(domain.upper[a]) + "]");
    }
  }
  return voxelize(view, voxel_grid(box, voxel_size, domain.periodic));
}

/// Which phase of a PhaseImage a connectivity analysis follows.
enum class Phase { pore, solid };

/// Connectivity of one phase of a voxel image (voxels sharing a face are connected; along the
/// grid's periodic axes the faces wrap).
struct PhaseConnectivity {
  double phase_fraction = 0.0;            ///< voxels of the phase / all voxels
  std::size_t clusters = 0;               ///< connected clusters of the phase (periodic wrap)
  double largest_cluster_fraction = 0.0;  ///< of the phase's voxels, in the largest cluster
  /// spans[a]: a cluster connects the two faces normal to axis a (the grid's faces, also along
  /// a periodic axis, which is then cut open there: the usual test of percolation).
  std::array<bool, 3> spans{};
  /// Of the phase's voxels, the fraction in clusters that span along axis a.
  std::array<double, 3> spanning_fraction{};
};

namespace detail {

/// Throws unless the image's labels match its grid.
inline void require_labels(const PhaseImage& image, const char* where) {
  const std::size_t n = image.grid.size();
  if (n == 0 || image.label.size() != n) {
    throw_invalid(where, "image.label has " + std::to_string(image.label.size()) + " voxels, the grid " +
                             std::to_string(n) + "; allowed: equal and > 0");
  }
}

/// The voxels of `phase` as flags; throws unless the image's labels match its grid.
inline std::vector<char> phase_mask(const PhaseImage& image, Phase phase, const char* where) {
  require_labels(image, where);
  const std::size_t n = image.grid.size();
  std::vector<char> in_phase(n);
  for (std::size_t v = 0; v < n; ++v) in_phase[v] = (image.label[v] != 0) == (phase == Phase::solid);
  return in_phase;
}

/// Union-find over provisional cluster labels, path halving, the smaller label the root.
class LabelUnion {
 public:
  std::uint32_t make() {
    parent_.push_back(static_cast<std::uint32_t>(parent_.size()));
    return parent_.back();
  }
  std::uint32_t find(std::uint32_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a < b) parent_[b] = a;
    else if (b < a) parent_[a] = b;
  }
  std::size_t size() const { return parent_.size(); }

 private:
  std::vector<std::uint32_t> parent_;
};

/// Clusters of the voxels with in_phase[v] (faces connected, wrapping along the `wrap` axes):
/// cluster[v] = 1, 2, ... in the order of each cluster's first voxel, 0 outside the phase.
/// Returns the cluster count. One raster scan with union-find on runs along x (a voxel joins
/// its -y and -z neighbours only where the voxel before it has not already joined theirs),
/// then the wrapped faces, then a pass to the final numbers: linear, sequential in memory.
inline std::uint32_t label_clusters(const VoxelGrid& grid, const std::vector<char>& in_phase, std::array<bool, 3> wrap,
                                    std::vector<std::uint32_t>& cluster) {
  const std::size_t nx = grid.count[0], ny = grid.count[1], nz = grid.count[2], plane = nx * ny;
  cluster.assign(grid.size(), 0);  // provisional label + 1
  LabelUnion sets;
  std::size_t v = 0;
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t j = 0; j < ny; ++j) {
      for (std::size_t i = 0; i < nx; ++i, ++v) {
        if (!in_phase[v]) continue;
        const bool left = i > 0 && in_phase[v - 1];
        const std::uint32_t label = left ? cluster[v - 1] - 1 : sets.make();
        if (j > 0 && in_phase[v - nx] && !(left && in_phase[v - 1 - nx])) sets.unite(label, cluster[v - nx] - 1);
        if (k > 0 && in_phase[v - plane] && !(left && in_phase[v - 1 - plane])) sets.unite(label, cluster[v - plane] - 1);
        cluster[v] = label + 1;
      }
    }
  }
  const auto join = [&](std::size_t a, std::size_t b) {
    if (in_phase[a] && in_phase[b]) sets.unite(cluster[a] - 1, cluster[b] - 1);
  };
  if (wrap[0] && nx > 1) {
    for (std::size_t row = 0; row < ny * nz; ++row) join(row * nx, row * nx + nx - 1);
  }
  if (wrap[1] && ny > 1) {
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t i = 0; i < nx; ++i) join(k * plane + i, k * plane + (ny - 1) * nx + i);
  }
  if (wrap[2] && nz > 1) {
    for (std::size_t u = 0; u < plane; ++u) join(u, (nz - 1) * plane + u);
  }
  std::vector<std::uint32_t> number(sets.size(), 0);
  std::uint32_t clusters = 0;
  for (std::uint32_t& c : cluster) {
    if (c == 0) continue;
    const std::uint32_t root = sets.find(c - 1);
    if (number[root] == 0) number[root] = ++clusters;
    c = number[root];
  }
  return clusters;
}

/// Voxels of the phase in clusters that connect the two faces normal to `axis` (that axis cut
/// open, the grid's other periodic axes wrapped).
inline std::size_t spanning_voxels(const VoxelGrid& grid, const std::vector<char>& in_phase, std::size_t axis,
                                   std::vector<std::uint32_t>& cluster) {
  std::array<bool, 3> wrap = grid.periodic;
  wrap[axis] = false;
  const std::uint32_t clusters = label_clusters(grid, in_phase, wrap, cluster);
  // Per cluster, bit 1: it touches the lower face, bit 2: the upper face.
  std::vector<unsigned char> touches(std::size_t{clusters} + 1, 0);
  const auto& n = grid.count;
  for (std::size_t v = 0; v < grid.size(); ++v) {
    if (cluster[v] == 0) continue;
    const std::size_t along = axis == 0 ? v % n[0] : axis == 1 ? (v / n[0]) % n[1] : v / (n[0] * n[1]);
    if (along == 0) touches[cluster[v]] |= 1;
    if (along + 1 == n[axis]) touches[cluster[v]] |= 2;
  }
  std::size_t spanning = 0;
  for (std::size_t v = 0; v < grid.size(); ++v) spanning += touches[cluster[v]] == 3;
  return spanning;
}

}  // namespace detail

/// Whether `phase` of `image` connects the two faces normal to `axis` (0, 1, 2): percolation,
/// with one labelling (a quarter of phase_connectivity's work, for threshold searches).
inline bool phase_spans(const PhaseImage& image, Phase phase, int axis) {
  constexpr const char* where = "phase_spans";
  if (!(axis >= 0 && axis <= 2)) detail::throw_invalid(where, "axis", axis, "0, 1 or 2");
  std::vector<std::uint32_t> cluster;
  return detail::spanning_voxels(image.grid, detail::phase_mask(image, phase, where), static_cast<std::size_t>(axis),
                                 cluster) > 0;
}

/// Clusters, largest cluster and percolation of `phase` in `image`: four labellings (one fully
/// wrapped, one per axis with that axis cut open), linear in the voxels; memory besides the
/// image: 5 bytes per voxel, up to 21 for a phase of isolated voxels.
inline PhaseConnectivity phase_connectivity(const PhaseImage& image, Phase phase) {
  const std::vector<char> in_phase = detail::phase_mask(image, phase, "phase_connectivity");
  const VoxelGrid& grid = image.grid;
  const std::size_t n = grid.size();
  PhaseConnectivity out;
  const auto phase_count = static_cast<std::size_t>(std::count(in_phase.begin(), in_phase.end(), char{1}));
  out.phase_fraction = static_cast<double>(phase_count) / static_cast<double>(n);
  if (phase_count == 0) return out;
  std::vector<std::uint32_t> cluster;
  const std::uint32_t clusters = detail::label_clusters(grid, in_phase, grid.periodic, cluster);
  std::vector<std::size_t> size(std::size_t{clusters} + 1, 0);
  for (const std::uint32_t c : cluster) ++size[c];
  out.clusters = clusters;
  const std::size_t largest = *std::max_element(size.begin() + 1, size.end());
  out.largest_cluster_fraction = static_cast<double>(largest) / static_cast<double>(phase_count);
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const std::size_t spanning = detail::spanning_voxels(grid, in_phase, axis, cluster);
    out.spans[axis] = spanning > 0;
    out.spanning_fraction[axis] = static_cast<double>(spanning) / static_cast<double>(phase_count);
  }
  return out;
}

namespace detail {

/// The squared distance transform along one line of `n` values f (0 on the set, "far" off it),
/// in place, by the lower envelope of parabolas (Felzenszwalb & Huttenlocher 2012). `stride`
/// steps through the line; a periodic line is transformed as three copies end to end and the
/// middle kept (a periodic nearest point is at most n / 2 away).
inline void distance_transform_line(std::uint32_t* f, std::size_t n, std::size_t stride, bool periodic,
                                    std::vector<double>& value, std::vector<std::size_t>& vertex,
                                    std::vector<double>& boundary, std::vector<double>& out) {
  const std::size_t copies = periodic && n > 1 ? 3 : 1;
  const std::size_t m = copies * n;
  value.resize(m), vertex.resize(m), boundary.resize(m + 1), out.resize(m);
  for (std::size_t q = 0; q < m; ++q) value[q] = static_cast<double>(f[(q % n) * stride]);
  constexpr double far = std::numeric_limits<double>::infinity();
  std::size_t k = 0;
  bool any = false;
  for (std::size_t q = 0; q < m; ++q) {
    if (!(value[q] < far)) continue;
    const auto x = static_cast<double>(q);
    if (!any) {
      vertex[0] = q, boundary[0] = -far, boundary[1] = far, any = true;
      continue;
    }
    while (true) {
      const auto v = static_cast<double>(vertex[k]);
      const double meet = ((value[q] + x * x) - (value[vertex[k]] + v * v)) / (2.0 * (x - v));
      if (meet <= boundary[k]) {
        if (k == 0) {
          vertex[0] = q, boundary[0] = -far, boundary[1] = far;
          break;
        }
        --k;
        continue;
      }
      ++k;
      vertex[k] = q, boundary[k] = meet, boundary[k + 1] = far;
      break;
    }
  }
  if (!any) return;  // nothing of the set on this line: it stays "far"
  k = 0;
  for (std::size_t q = 0; q < m; ++q) {
    while (boundary[k + 1] < static_cast<double>(q)) ++k;
    const double d = static_cast<double>(q) - static_cast<double>(vertex[k]);
    out[q] = d * d + value[vertex[k]];
  }
  const std::size_t first = copies == 3 ? n : 0;
  for (std::size_t q = 0; q < n; ++q) {
    const double d = out[first + q];
    f[q * stride] = d < 4294967295.0 ? static_cast<std::uint32_t>(d) : std::numeric_limits<std::uint32_t>::max();
  }
}

}  // namespace detail

namespace detail {

/// The squared distance transform of the voxels flagged in `in_set` (see squared_distance_to).
inline std::vector<std::uint32_t> squared_distance_to_set(const VoxelGrid& g, const std::vector<char>& in_set,
                                                          const char* where) {
  const double largest = static_cast<double>(std::max({g.count[0], g.count[1], g.count[2]}));
  if (!(3.0 * largest * largest < 4294967295.0)) {
    throw_invalid(where, "voxels along an axis", largest, "below 37838 (squared distances in 32 bits)");
  }
  constexpr std::uint32_t far = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> d(g.size());
  for (std::size_t v = 0; v < g.size(); ++v) d[v] = in_set[v] ? 0u : far;
  std::vector<double> value, boundary, out;
  std::vector<std::size_t> vertex;
  const std::size_t nx = g.count[0], ny = g.count[1], nz = g.count[2];
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      distance_transform_line(&d[g.index(0, j, k)], nx, 1, g.periodic[0], value, vertex, boundary, out);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t i = 0; i < nx; ++i)
      distance_transform_line(&d[g.index(i, 0, k)], ny, nx, g.periodic[1], value, vertex, boundary, out);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      distance_transform_line(&d[g.index(i, j, 0)], nz, nx * ny, g.periodic[2], value, vertex, boundary, out);
  return d;
}

}  // namespace detail

/// The exact squared Euclidean distance, in voxel edges squared, from each voxel's centre to the
/// nearest centre of a voxel of `phase` (0 on the phase), periodic along the grid's periodic
/// axes; std::numeric_limits<std::uint32_t>::max() where the image holds none of the phase.
/// Separable: one pass along each axis, linear in the voxels. Throws std::invalid_argument unless
/// the labels match the grid and the squares fit 32 bits (3 (n - 1)^2 < 2^32).
inline std::vector<std::uint32_t> squared_distance_to(const PhaseImage& image, Phase phase) {
  constexpr const char* where = "squared_distance_to";
  return detail::squared_distance_to_set(image.grid, detail::phase_mask(image, phase, where), where);
}

/// Porosity against the distance from a set of particles (e.g. the aggregate grains of a
/// mortar: the interfacial transition zone, ITZ, whose porosity falls from the aggregate surface
/// over some 20-50 um, Scrivener, Crumbie & Laugesen 2004).
struct DistanceProfile {
  double bin_width = 0.0;              ///< grid length unit
  std::vector<double> distance;        ///< bin centre
  std::vector<double> porosity;        ///< pore voxels / voxels in the bin (0 for an empty bin)
  std::vector<std::size_t> voxels;     ///< voxels in the bin
};

/// The porosity of the voxels outside the particles chosen by `is_reference(particle index)`
/// (their own voxels left out), binned by the distance from their voxel centres to the nearest
/// reference voxel's centre: bins [k w, (k + 1) w), k < `bins`. Throws std::invalid_argument
/// for a bin width not finite and > 0, no bins, or an image without reference voxels.
template <class Reference>
DistanceProfile porosity_by_distance(const PhaseImage& image, Reference&& is_reference, double bin_width,
                                     std::size_t bins) {
  constexpr const char* where = "porosity_by_distance";
  detail::require_positive(where, "bin_width", bin_width);
  if (bins == 0) detail::throw_invalid(where, "bins", 0.0, ">= 1");
  detail::require_labels(image, where);
  std::vector<char> reference(image.label.size());
  bool any = false;
  for (std::size_t v = 0; v < reference.size(); ++v) {
    reference[v] = image.label[v] != 0 && is_reference(static_cast<std::size_t>(image.label[v] - 1));
    any = any || reference[v];
  }
  if (!any) detail::throw_invalid(where, "the image holds no voxel of a reference particle");
  const std::vector<std::uint32_t> d = detail::squared_distance_to_set(image.grid, reference, where);
  DistanceProfile out;
  out.bin_width = bin_width;
  out.voxels.assign(bins, 0);
  std::vector<std::size_t> pore(bins, 0);
  const double per_bin = image.grid.voxel_size / bin_width;
  for (std::size_t v = 0; v < d.size(); ++v) {
    if (reference[v]) continue;
    const double bin = std::floor(std::sqrt(static_cast<double>(d[v])) * per_bin);
    if (!(bin < static_cast<double>(bins))) continue;
    const auto k = static_cast<std::size_t>(bin);
    ++out.voxels[k];
    pore[k] += image.label[v] == 0;
  }
  for (std::size_t k = 0; k < bins; ++k) {
    out.distance.push_back((static_cast<double>(k) + 0.5) * bin_width);
    out.porosity.push_back(out.voxels[k] > 0 ? static_cast<double>(pore[k]) / static_cast<double>(out.voxels[k]) : 0.0);
  }
  return out;
}

/// Solid fraction of each slice of `image` normal to `axis` (0, 1, 2), in voxel order.
inline std::vector<double> solid_fraction_along(const PhaseImage& image, int axis) {
  constexpr const char* where = "solid_fraction_along";
  if (!(axis >= 0 && axis <= 2)) detail::throw_invalid(where, "axis", axis, "0, 1 or 2");
  detail::require_labels(image, where);
  const VoxelGrid& g = image.grid;
  const auto a = static_cast<std::size_t>(axis);
  std::vector<std::size_t> solid(g.count[a], 0);
  for (std::size_t k = 0; k < g.count[2]; ++k)
    for (std::size_t j = 0; j < g.count[1]; ++j)
      for (std::size_t i = 0; i < g.count[0]; ++i) {
        const std::array<std::size_t, 3> at{i, j, k};
        solid[at[a]] += image.label[g.index(i, j, k)] != 0;
      }
  const double per_slice = static_cast<double>(g.size() / g.count[a]);
  std::vector<double> out;
  for (const std::size_t s : solid) out.push_back(static_cast<double>(s) / per_slice);
  return out;
}

/// When growing solids close the pores (a stand-in for hydration products filling the
/// capillary pores): every pore voxel within `dilation` of a solid voxel's centre turns solid.
struct PoreDepercolation {
  bool spans = false;      ///< the pore space spans the axis before any growth
  double dilation = 0.0;   ///< the growth (length unit of the grid) at which it stops spanning
  double porosity = 0.0;   ///< the porosity just before: the critical (depercolation) porosity
};

/// The depercolation of the pore space of `image` along `axis` (0, 1, 2) as the solids grow:
/// the pores span for growths below `dilation` and not from it on (the bottleneck of the widest
/// spanning pore path, exact on the voxel grid). One distance transform and a bisection over its
/// values with one labelling each. Throws std::invalid_argument for an axis outside 0-2.
inline PoreDepercolation pore_depercolation(const PhaseImage& image, int axis) {
  constexpr const char* where = "pore_depercolation";
  if (!(axis >= 0 && axis <= 2)) detail::throw_invalid(where, "axis", axis, "0, 1 or 2");
  const std::vector<std::uint32_t> d = squared_distance_to(image, Phase::solid);
  std::vector<std::uint32_t> levels;
  for (const std::uint32_t v : d) {
    if (v > 0) levels.push_back(v);
  }
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  std::vector<char> open(d.size());
  std::vector<std::uint32_t> cluster;
  const auto spans_from = [&](std::uint32_t level) {  // the pores at squared distance >= level
    for (std::size_t v = 0; v < d.size(); ++v) open[v] = d[v] >= level;
    return detail::spanning_voxels(image.grid, open, static_cast<std::size_t>(axis), cluster) > 0;
  };
  PoreDepercolation out;
  if (levels.empty() || !spans_from(levels.front())) return out;
  out.spans = true;
  // Largest level whose pores still span: levels[lo] spans, levels[hi] does not (or is past the end).
  std::size_t lo = 0, hi = levels.size();
  while (hi - lo > 1) {
    const std::size_t middle = lo + (hi - lo) / 2;
    (spans_from(levels[middle]) ? lo : hi) = middle;
  }
  const std::uint32_t critical = levels[lo];
  out.dilation = std::sqrt(static_cast<double>(critical)) * image.grid.voxel_size;
  std::size_t remaining = 0;
  for (const std::uint32_t v : d) remaining += v >= critical;
  out.porosity = static_cast<double>(remaining) / static_cast<double>(d.size());
  return out;
}

/// The continuous pore size distribution of an image (Muench & Holzer 2008): for each radius,
/// the fraction of the pore volume covered by balls of at least that radius that fit in the
/// pores. A ball of radius r (voxel edges) centred at a pore voxel fits when no solid voxel
/// centre lies closer than r to its centre; it covers the voxels whose centres lie closer than r
/// to its centre. Decreasing in r; a pore of width w is covered up to r about w / 2.
struct PoreSizeDistribution {
  std::vector<double> radius;   ///< grid length unit, as given
  std::vector<double> covered;  ///< fraction of the pore voxels covered at that radius
};

/// pore_size_distribution at each of `radii` (grid length unit, finite and > 0): one distance
/// transform of the pores and one of the fitting centres per radius. Throws
/// std::invalid_argument for a bad radius or an image without pores.
inline PoreSizeDistribution pore_size_distribution(const PhaseImage& image, const std::vector<double>& radii) {
  constexpr const char* where = "pore_size_distribution";
  for (const double r : radii) detail::require_positive(where, "radius", r);
  const std::vector<char> pore = detail::phase_mask(image, Phase::pore, where);
  const auto pore_count = static_cast<std::size_t>(std::count(pore.begin(), pore.end(), char{1}));
  if (pore_count == 0) detail::throw_invalid(where, "the image has no pore voxel");
  const std::vector<std::uint32_t> to_solid = squared_distance_to(image, Phase::solid);
  PoreSizeDistribution out;
  out.radius = radii;
  std::vector<char> centres(pore.size());
  for (const double radius : radii) {
    const double r = radius / image.grid.voxel_size;
    const double r2 = r * r;
    bool any = false;
    for (std::size_t v = 0; v < pore.size(); ++v) {
      centres[v] = pore[v] && static_cast<double>(to_solid[v]) >= r2;
      any = any || centres[v];
    }
    std::size_t covered = 0;
    if (any) {
      const std::vector<std::uint32_t> to_centre = detail::squared_distance_to_set(image.grid, centres, where);
      for (std::size_t v = 0; v < pore.size(); ++v) covered += pore[v] && static_cast<double>(to_centre[v]) < r2;
    }
    out.covered.push_back(static_cast<double>(covered) / static_cast<double>(pore_count));
  }
  return out;
}

}  // namespace grainpack
