// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/periodic_domain.hpp"

namespace grainpack {

/// The former name of PeriodicDomain, kept so that code written against it compiles.
using BroadphaseDomain = PeriodicDomain;

/// A pair of indices into the centre and radius arrays, first < second.
struct CandidatePair {
  std::uint32_t first;
  std::uint32_t second;
  friend bool operator==(const CandidatePair&, const CandidatePair&) = default;
};

/// Broadphase by hierarchical uniform grids ("linked cells" per size class; cf. Iwai, Hong &
/// Greil 1999, Int. J. Mod. Phys. C 10:823, and Ogarko & Luding 2012, Comput. Phys. Commun.
/// 183:931). Spheres are binned into levels whose radii differ by factors of 2; level l has
/// cells of twice its largest radius. A sphere is tested against its own level and every coarser
/// one in the 27 cells around it, so the work per sphere is bounded whatever the size ratio and
/// the total cost is linear in N (a single grid sized for the largest sphere costs ~ratio^3 per
/// small sphere). Buffers are kept between calls, so repeated queries do not allocate.
class HierarchicalGrid {
 public:
  /// Writes every pair i < j with |x_i - x_j| < r_i + r_j (minimum image along periodic axes) to
  /// `pairs`, sorted by (first, second). Radii finite and > 0; along a periodic axis the largest
  /// diameter must be below half the period (so the minimum image is the only overlapping one).
  void find_pairs(std::span<const Vec3> centres, std::span<const double> radii,
                  const PeriodicDomain& domain, std::vector<CandidatePair>& pairs) {
    constexpr const char* where = "HierarchicalGrid::find_pairs";
    if (centres.size() != radii.size()) {
      detail::throw_invalid(where, "centres and radii differ in length");
    }
    pairs.clear();
    distance_tests_ = 0;
    const std::size_t count = centres.size();
    if (count < 2) {
      levels_.clear();
      return;
    }
    if (count > 0xFFFFFFFEu) detail::throw_invalid(where, "more than 2^32 - 1 spheres");

    // Bounds, radius range, and input checks in one pass.
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    double r_min = INFINITY, r_max = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
      if (!centres[i].allFinite()) {
        detail::throw_invalid(where, "centre of sphere " + std::to_string(i) + " is not finite");
      }
      if (!(radii[i] > 0.0 && std::isfinite(radii[i]))) {
        detail::throw_invalid(where, "radius[" + std::to_string(i) + "]", radii[i], "finite and > 0");
      }
      lo = lo.cwiseMin(centres[i]);
      hi = hi.cwiseMax(centres[i]);
      r_min = std::min(r_min, radii[i]);
      r_max = std::max(r_max, radii[i]);
    }
    for (int a = 0; a < 3; ++a) {
      if (!domain.periodic[a]) continue;
      const double period = domain.upper[a] - domain.lower[a];
      if (!(period > 0.0 && std::isfinite(period))) {
        detail::throw_invalid(where, "periodic length", period, "finite and > 0");
      }
      if (4.0 * r_max >= period) {
        detail::throw_invalid(where, "largest diameter", 2.0 * r_max,
                              "< half the period " + detail::to_text(period));
      }
      lo[a] = domain.lower[a];
      hi[a] = domain.upper[a];
    }

    build_levels(centres, radii, domain, lo, hi, r_min);
    query(centres, radii, domain, pairs);
    sort_pairs(count, pairs);
  }

  /// Number of levels (size classes) of the last call.
  std::size_t level_count() const { return levels_.size(); }
  /// Number of sphere-sphere distance tests of the last call (a cost measure: linear in N).
  std::size_t distance_tests() const { return distance_tests_; }

 private:
  struct Level {
    Vec3 cell = Vec3::Ones();            // cell length per axis, >= the level's largest diameter
    std::array<int, 3> cells{1, 1, 1};   // cells per axis
    Vec3 origin = Vec3::Zero();
    std::vector<std::uint32_t> start;    // per cell, into members (CSR)
    std::vector<std::uint32_t> fill;     // scratch for the counting sort
    std::vector<std::uint32_t> members;  // sphere indices, grouped by cell
    std::vector<Eigen::Vector4d> packed; // centre and radius of members, same order
  };

  // The difference of logarithms, not the log of the ratio, which overflows for radii 1e300
  // apart; capped so that the conversion to int is defined (2^60 size ratios have no use).
  static int level_of(double radius, double r_min) {
    const double octaves = std::floor(std::log2(radius) - std::log2(r_min));
    if (!(octaves > 0.0)) return 0;
    return octaves < 60.0 ? static_cast<int>(octaves) : 60;
  }

  void build_levels(std::span<const Vec3> centres, std::span<const double> radii,
                    const PeriodicDomain& domain, const Vec3& lo, const Vec3& hi, double r_min) {
    const std::size_t count = centres.size();
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(hi[a] - lo[a])) {  // the cell sizing below would never end
        throw std::invalid_argument("HierarchicalGrid: the centres span more than the double range along axis " +
                                    std::to_string(a));
      }
    }
    level_index_.resize(count);
    int top = 0;
    for (std::size_t i = 0; i < count; ++i) {
      level_index_[i] = level_of(radii[i], r_min);
      top = std::max(top, level_index_[i]);
    }
    // Keep only non-empty levels, renumbered in ascending size.
    std::vector<double> level_max(static_cast<std::size_t>(top) + 1, 0.0);
    std::vector<std::size_t> level_size(level_max.size(), 0);
    for (std::size_t i = 0; i < count; ++i) {
      const auto l = static_cast<std::size_t>(level_index_[i]);
      level_max[l] = std::max(level_max[l], radii[i]);
      ++level_size[l];
    }
    std::vector<int> renumber(level_max.size(), -1);
    int used = 0;
    for (std::size_t l = 0; l < level_max.size(); ++l) {
      if (level_size[l] > 0) renumber[l] = used++;
    }
    levels_.resize(static_cast<std::size_t>(used));
    for (std::size_t i = 0; i < count; ++i) {
      level_index_[i] = renumber[static_cast<std::size_t>(level_index_[i])];
    }

    for (std::size_t l = 0; l < level_max.size(); ++l) {
      if (renumber[l] < 0) continue;
      Level& level = levels_[static_cast<std::size_t>(renumber[l])];
      const std::size_t members = level_size[l];
      // Cell >= largest diameter of this level; coarsened if the grid would have far more
      // cells than members (a sparse cloud), which keeps memory and the sweep linear in N.
      double cell = 2.0 * level_max[l];
      const double cap = 8.0 * static_cast<double>(members) + 64.0;
      std::array<double, 3> n{};
      while (true) {
        double total = 1.0;
        for (int a = 0; a < 3; ++a) {
          const double extent = hi[a] - lo[a];
          n[a] = domain.periodic[a] ? std::max(1.0, std::floor(extent / cell))
                                    : std::floor(extent / cell) + 1.0;
          total *= n[a];
        }
        if (total <= cap) break;
        cell *= std::max(1.1, std::cbrt(total / cap));
      }
      for (int a = 0; a < 3; ++a) level.cells[a] = static_cast<int>(n[a]);
      level.origin = lo;
      // Along a periodic axis the cells tile the period exactly, so each is >= `cell`.
      for (int a = 0; a < 3; ++a) {
        level.cell[a] = domain.periodic[a] ? (hi[a] - lo[a]) / level.cells[a] : cell;
      }
    }
    // Bin each sphere into its level by counting sort.
    for (auto& level : levels_) {
      const std::size_t cells = static_cast<std::size_t>(level.cells[0]) * level.cells[1] * level.cells[2];
      level.start.assign(cells + 1, 0);
    }
    cell_index_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      Level& level = levels_[static_cast<std::size_t>(level_index_[i])];
      const auto c = cell_of(level, centres[i], domain);
      cell_index_[i] = flat(level, c);
      ++level.start[cell_index_[i] + 1];
    }
    for (auto& level : levels_) {
      for (std::size_t c = 1; c < level.start.size(); ++c) level.start[c] += level.start[c - 1];
      level.members.resize(level.start.back());
      level.packed.resize(level.start.back());
      level.fill.assign(level.start.begin(), level.start.end() - 1);
    }
    for (std::size_t i = 0; i < count; ++i) {
      Level& level = levels_[static_cast<std::size_t>(level_index_[i])];
      const std::uint32_t slot = level.fill[cell_index_[i]]++;
      level.members[slot] = static_cast<std::uint32_t>(i);
      level.packed[slot] = Eigen::Vector4d(centres[i].x(), centres[i].y(), centres[i].z(), radii[i]);
    }
  }

  void query(std::span<const Vec3> centres, std::span<const double> radii,
             const PeriodicDomain& domain, std::vector<CandidatePair>& pairs) {
    Vec3 period = Vec3::Zero();
    for (int a = 0; a < 3; ++a) {
      if (domain.periodic[a]) period[a] = domain.upper[a] - domain.lower[a];
    }
    const bool any_periodic = domain.periodic[0] || domain.periodic[1] || domain.periodic[2];
    std::size_t tests = 0;
    for (std::size_t i = 0; i < centres.size(); ++i) {
      const Vec3 xi = centres[i];
      const double ri = radii[i];
      const auto own = static_cast<std::size_t>(level_index_[i]);
      for (std::size_t l = own; l < levels_.size(); ++l) {
        const Level& level = levels_[l];
        const auto c = cell_of(level, xi, domain);
        std::array<std::array<int, 3>, 3> range{};  // per axis: the cells to visit
        std::array<int, 3> span_count{};
        for (int a = 0; a < 3; ++a) {
          const int n = level.cells[a];
          int k = 0;
          if (domain.periodic[a] && n < 3) {
            for (int v = 0; v < n; ++v) range[a][k++] = v;
          } else {
            for (int v = c[a] - 1; v <= c[a] + 1; ++v) {
              if (domain.periodic[a]) range[a][k++] = (v + n) % n;
              else if (v >= 0 && v < n) range[a][k++] = v;
            }
          }
          span_count[a] = k;
        }
        const bool same_level = (l == own);
        for (int ix = 0; ix < span_count[0]; ++ix) {
          for (int iy = 0; iy < span_count[1]; ++iy) {
            for (int iz = 0; iz < span_count[2]; ++iz) {
              const std::size_t cell = flat(level, {range[0][ix], range[1][iy], range[2][iz]});
              for (std::uint32_t s = level.start[cell]; s < level.start[cell + 1]; ++s) {
                const std::uint32_t j = level.members[s];
                if (same_level && j <= i) continue;
                ++tests;
                const Eigen::Vector4d& pj = level.packed[s];
                Vec3 dx(pj[0] - xi.x(), pj[1] - xi.y(), pj[2] - xi.z());
                if (any_periodic) {
                  for (int a = 0; a < 3; ++a) {
                    if (domain.periodic[a]) dx[a] -= period[a] * std::round(dx[a] / period[a]);
                  }
                }
                const double reach = ri + pj[3];
                if (dx.squaredNorm() < reach * reach) {
                  const auto ii = static_cast<std::uint32_t>(i);
                  pairs.push_back(ii < j ? CandidatePair{ii, j} : CandidatePair{j, ii});
                }
              }
            }
          }
        }
      }
    }
    distance_tests_ = tests;
  }

  /// Counting sort by first, then by second within each bucket (buckets are short).
  void sort_pairs(std::size_t count, std::vector<CandidatePair>& pairs) {
    bucket_.assign(count + 1, 0);
    for (const auto& p : pairs) ++bucket_[p.first + 1];
    for (std::size_t i = 1; i <= count; ++i) bucket_[i] += bucket_[i - 1];
    sorted_.resize(pairs.size());
    fill_.assign(bucket_.begin(), bucket_.end() - 1);
    for (const auto& p : pairs) sorted_[fill_[p.first]++] = p;
    for (std::size_t i = 0; i < count; ++i) {
      std::sort(sorted_.begin() + bucket_[i], sorted_.begin() + bucket_[i + 1],
                [](const CandidatePair& a, const CandidatePair& b) { return a.second < b.second; });
    }
    pairs.swap(sorted_);
  }

  std::array<int, 3> cell_of(const Level& level, const Vec3& x, const PeriodicDomain& d) const {
    std::array<int, 3> c{};
    const Vec3 w = d.wrap(x);  // on a periodic axis the cells tile [lower, upper)
    for (int a = 0; a < 3; ++a) {
      const double t = (w[a] - level.origin[a]) / level.cell[a];
      c[a] = std::clamp(static_cast<int>(t), 0, level.cells[a] - 1);
    }
    return c;
  }

  static std::size_t flat(const Level& level, const std::array<int, 3>& c) {
    return (static_cast<std::size_t>(c[2]) * level.cells[1] + c[1]) * level.cells[0] + c[0];
  }

  std::vector<Level> levels_;
  std::vector<int> level_index_;
  std::vector<std::size_t> cell_index_;
  std::vector<std::uint32_t> fill_;
  std::vector<std::uint32_t> bucket_;
  std::vector<CandidatePair> sorted_;
  std::size_t distance_tests_ = 0;
};

}  // namespace grainpack
