// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Contact and neighbour networks of a packed structure, found from the geometry alone (for a
// structure that has no contact list, or to count touching pairs with a gap tolerance).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/analysis/structure.hpp"
#include "grainpack/contact/broadphase.hpp"
#include "grainpack/contact/contact.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace grainpack {

/// A pair of particles of a structure.
struct ParticlePair {
  std::size_t first = 0;         ///< id of one particle
  std::size_t second = 0;        ///< id of the other
  std::size_t first_index = 0;   ///< dense index of `first` in the structure
  std::size_t second_index = 0;  ///< dense index of `second`
  /// find_contacts: the gap between the surfaces (0 when they overlap); neighbor_pairs: the
  /// distance between the centroids (minimum image).
  double distance = 0.0;
};

namespace detail {

/// Distance between two posed convex shapes, 0 if they overlap: GJK on their Minkowski
/// difference (narrowphase.hpp's gjk_origin_distance); exact for two spheres. Values above
/// `give_up_beyond` are only lower bounds.
template <Shape A, Shape B>
double surface_gap(const A& a, const Pose& pa, const B& b, const Pose& pb, double give_up_beyond) {
  if constexpr (is_sphere_v<A> && is_sphere_v<B>) {
    return std::max(0.0, (pb.position - pa.position).norm() - a.radius() - b.radius());
  } else {
    const Mat3 ra = pa.orientation.normalized().toRotationMatrix();
    const Mat3 rb = pb.orientation.normalized().toRotationMatrix();
    const Mat3 ta = ra.transpose(), tb = rb.transpose();
    // Centred on A so that coordinates stay of the particles' size.
    const Vec3 offset = pb.position - pa.position;
    const auto support = [&](const Vec3& d) {
      return Vec3(ra * Vec3(a.support(ta * d)) - offset - rb * Vec3(b.support(Vec3(-(tb * d)))));
    };
    const double scale = a.bounding_radius() + b.bounding_radius();
    const GjkDistance gjk =
        gjk_origin_distance(support, Vec3(-offset), 1e-12 * scale, 1e-10, give_up_beyond, 500);
    return gjk.inside ? 0.0 : gjk.distance;
  }
}

/// Dense index of each id of a structure (ids need not be 0 .. N-1).
template <class View>
std::unordered_map<std::size_t, std::size_t> index_of_ids(const View& view) {
  std::unordered_map<std::size_t, std::size_t> index;
  index.reserve(view.size());
  view.for_each_particle([&](const auto&, const ParticleRecord& r) { index.emplace(r.id, r.index); });
  return index;
}

/// Candidate pairs whose spheres of radius radius_of(shape) + pad overlap (minimum image).
template <class View, class Radius>
std::vector<CandidatePair> candidate_pairs(const View& view, Radius&& radius_of, double pad) {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  centres.reserve(view.size());
  radii.reserve(view.size());
  view.for_each_particle([&](const auto& shape, const ParticleRecord& r) {
    centres.push_back(r.pose.position);  // the grid wraps periodic coordinates itself
    radii.push_back(radius_of(shape) + pad);
  });
  std::vector<CandidatePair> pairs;
  HierarchicalGrid grid;
  grid.find_pairs(centres, radii, view.domain(), pairs);
  return pairs;
}

}  // namespace detail

/// The pairs of particles whose surfaces are closer than `gap_tolerance` (a length, >= 0),
/// overlapping pairs included (distance 0), by an exact test: closed form for two spheres, GJK
/// distance otherwise. Periodic structures use minimum images. Sorted by dense index.
template <StructureSource Source>
std::vector<ParticlePair> find_contacts(const Source& source, double gap_tolerance) {
  detail::require_non_negative("find_contacts", "gap_tolerance", gap_tolerance);
  const auto view = structure_of(source);
  const std::vector<CandidatePair> candidates = detail::candidate_pairs(
      view, [](const auto& shape) { return double(shape.bounding_radius()); }, 0.5 * gap_tolerance);
  std::vector<ParticlePair> out;
  for (const CandidatePair& c : candidates) {
    view.visit(c.first, [&](const auto& a, const ParticleRecord& ra) {
      view.visit(c.second, [&](const auto& b, const ParticleRecord& rb) {
        Pose pb = rb.pose;
        pb.position = view.nearest_image(ra.pose.position, pb.position);
        const double gap = detail::surface_gap(a, ra.pose, b, pb, gap_tolerance);
        if (gap <= gap_tolerance) out.push_back({ra.id, rb.id, ra.index, rb.index, gap});
      });
    });
  }
  return out;
}

/// The pairs of particles whose centroids are closer than `cutoff` (a length, > 0; minimum
/// image), e.g. the neighbour network of a sphere packing for bond-order parameters (a cutoff
/// at the first minimum of the radial distribution, about 1.2 to 1.4 diameters).
template <StructureSource Source>
std::vector<ParticlePair> neighbor_pairs(const Source& source, double cutoff) {
  detail::require_positive("neighbor_pairs", "cutoff", cutoff);
  const auto view = structure_of(source);
  const std::vector<CandidatePair> candidates =
      detail::candidate_pairs(view, [&](const auto&) { return 0.5 * cutoff; }, 0.0);
  std::vector<ParticlePair> out;
  out.reserve(candidates.size());
  std::vector<Vec3> position(view.size());
  std::vector<std::size_t> id(view.size());
  view.for_each_particle([&](const auto&, const ParticleRecord& r) {
    position[r.index] = r.pose.position;
    id[r.index] = r.id;
  });
  for (const CandidatePair& c : candidates) {
    const Vec3 a = position[c.first];
    const double distance = (view.nearest_image(a, position[c.second]) - a).norm();
    if (distance < cutoff) out.push_back({id[c.first], id[c.second], c.first, c.second, distance});
  }
  return out;
}

}  // namespace grainpack
