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
///
/// Two uses share the size classes, the cell geometry and the binning: find_pairs (all pairs of
/// a set, rebuilt per call: the World's neighbour lists) and, after start(), add and
/// for_each_near (spheres added one at a time, each query seeing all added so far: random
/// sequential insertion). The first keeps each cell's spheres contiguous (a counting sort per
/// build), the second one linked list per cell (an add costs O(1)).
class HierarchicalGrid {
 public:
  /// Writes every pair i < j with |x_i - x_j| < r_i + r_j (minimum image along periodic axes) to
  /// `pairs`, sorted by (first, second). Radii finite and > 0; along a periodic axis the largest
  /// diameter must be below half the period (so the minimum image is the only overlapping one).
  /// Ends any incremental use begun by start().
  void find_pairs(std::span<const Vec3> centres, std::span<const double> radii,
                  const PeriodicDomain& domain, std::vector<CandidatePair>& pairs) {
    constexpr const char* where = "HierarchicalGrid::find_pairs";
    if (centres.size() != radii.size()) {
      detail::throw_invalid(where, "centres and radii differ in length");
    }
    pairs.clear();
    clear_added();
    const std::size_t count = centres.size();
    if (count < 2) {
      levels_.clear();
      return;
    }
    if (count > 0xFFFFFFFEu) detail::throw_invalid(where, "more than 2^32 - 1 spheres");

    // Bounds, radius range, and input checks in one pass.
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (std::size_t i = 0; i < count; ++i) {
      if (!centres[i].allFinite()) {
        detail::throw_invalid(where, "centre of sphere " + std::to_string(i) + " is not finite");
      }
      lo = lo.cwiseMin(centres[i]);
      hi = hi.cwiseMax(centres[i]);
    }
    size_levels(radii, domain, lo, hi, where);
    bin(centres, radii, domain);
    query(centres, radii, domain, pairs);
    sort_pairs(count, pairs);
  }

  /// Number of levels (size classes) of the last find_pairs or start.
  std::size_t level_count() const { return levels_.size(); }
  /// Number of sphere-sphere distance tests of the last find_pairs (a cost measure: linear in N).
  std::size_t distance_tests() const { return distance_tests_; }

  /// Begins incremental use: empties the grid and sizes its levels for spheres of the given
  /// `radii` (all those that will be added, with repeats: the counts size the cells) whose
  /// centres lie in [lower, upper] along the non-periodic axes (periodic axes tile the domain's
  /// period). Centres outside those bounds, and radii outside the range, are still handled
  /// exactly, only at more cost. Radii finite and > 0, bounds finite, the periodic rule as for
  /// find_pairs.
  void start(std::span<const double> radii, const Vec3& lower, const Vec3& upper, const PeriodicDomain& domain) {
    constexpr const char* where = "HierarchicalGrid::start";
    clear_added();
    if (!(lower.allFinite() && upper.allFinite())) detail::throw_invalid(where, "bounds must be finite");
    if (radii.empty()) {
      levels_.clear();
      domain_ = domain;
      return;
    }
    size_levels(radii, domain, lower.cwiseMin(upper), upper.cwiseMax(lower), where);
    domain_ = domain;
    for (auto& level : levels_) {
      const std::size_t cells = static_cast<std::size_t>(level.cells[0]) * level.cells[1] * level.cells[2];
      level.head.assign(cells, empty_cell);
      level.max_radius = 0.0;
    }
  }

  /// Adds a sphere (after start()); returns its index, counting adds from 0.
  std::uint32_t add(const Vec3& centre, double radius) {
    constexpr const char* where = "HierarchicalGrid::add";
    if (!centre.allFinite()) detail::throw_invalid(where, "centre is not finite");
    if (!(radius > 0.0 && std::isfinite(radius))) detail::throw_invalid(where, "radius", radius, "finite and > 0");
    if (levels_.empty()) detail::throw_invalid(where, "call start() first, with the radii to come");
    if (added_.size() >= 0xFFFFFFFEu) detail::throw_invalid(where, "more than 2^32 - 1 spheres");
    const auto octave = static_cast<std::size_t>(level_of(radius, r_min_));
    Level& level = levels_[static_cast<std::size_t>(octave_level_[std::min(octave, octave_level_.size() - 1)])];
    const std::size_t cell = flat(level, cell_of(level, centre, domain_));
    const auto index = static_cast<std::uint32_t>(added_.size());
    added_.emplace_back(centre.x(), centre.y(), centre.z(), radius);
    next_.push_back(level.head[cell]);
    level.head[cell] = index;
    level.max_radius = std::max(level.max_radius, radius);
    return index;
  }

  /// Calls f(index, image) for every added sphere that meets the sphere (centre, radius):
  /// |image - centre| < radius + its radius, `image` its centre's image nearest `centre`. Stops
  /// early, returning false, when f returns false. The order of the calls is unspecified.
  /// Centre finite, radius finite and >= 0.
  template <class F>
  bool for_each_near(const Vec3& centre, double radius, F&& f) const {
    if (!(centre.allFinite() && radius >= 0.0 && std::isfinite(radius))) {
      // A NaN would reach the cell coordinates' conversion to int, which is undefined for it.
      detail::throw_invalid("HierarchicalGrid::for_each_near", "centre and radius must be finite, radius >= 0");
    }
    const Vec3 x = domain_.wrap(centre);
    for (const Level& level : levels_) {
      if (!(level.max_radius > 0.0)) continue;  // nothing added at this level
      const double reach = radius + level.max_radius;
      std::array<AxisSpan, 3> spans{};
      for (int a = 0; a < 3; ++a) {
        spans[a] = axis_span(level, a, cell_coordinate(level, a, x[a] - reach),
                             cell_coordinate(level, a, x[a] + reach), domain_);
      }
      for (int ix = 0; ix < spans[0].count; ++ix) {
        for (int iy = 0; iy < spans[1].count; ++iy) {
          for (int iz = 0; iz < spans[2].count; ++iz) {
            const std::size_t cell = flat(level, {spans[0].at(ix), spans[1].at(iy), spans[2].at(iz)});
            for (std::uint32_t k = level.head[cell]; k != empty_cell; k = next_[k]) {
              const Eigen::Vector4d& s = added_[k];
              const Vec3 image = domain_.nearest_image(centre, Vec3(s[0], s[1], s[2]));
              const double touch = radius + s[3];
              if ((image - centre).squaredNorm() < touch * touch && !f(k, image)) return false;
            }
          }
        }
      }
    }
    return true;
  }

 private:
  static constexpr std::uint32_t empty_cell = 0xFFFFFFFFu;

  struct Level {
    Vec3 cell = Vec3::Ones();            // cell length per axis, >= the level's largest diameter
    std::array<int, 3> cells{1, 1, 1};   // cells per axis
    Vec3 origin = Vec3::Zero();
    // find_pairs: the spheres of each cell contiguous (CSR).
    std::vector<std::uint32_t> start;    // per cell, into members
    std::vector<std::uint32_t> fill;     // scratch for the counting sort
    std::vector<std::uint32_t> members;  // sphere indices, grouped by cell
    std::vector<Eigen::Vector4d> packed; // centre and radius of members, same order
    // start/add: per cell the last sphere added, linked to the earlier ones by next_.
    std::vector<std::uint32_t> head;
    double max_radius = 0.0;             // largest radius added
  };

  /// The cells visited along one axis: `count` cells from `first`, modulo `n` where periodic.
  struct AxisSpan {
    int first = 0;
    int count = 0;
    int n = 1;
    bool periodic = false;
    int at(int k) const {
      const int v = first + k;
      return periodic ? ((v % n) + n) % n : v;
    }
  };

  // The difference of logarithms, not the log of the ratio, which overflows for radii 1e300
  // apart; capped so that the conversion to int is defined (2^60 size ratios have no use).
  static int level_of(double radius, double r_min) {
    const double octaves = std::floor(std::log2(radius) - std::log2(r_min));
    if (!(octaves > 0.0)) return 0;
    return octaves < 60.0 ? static_cast<int>(octaves) : 60;
  }

  void clear_added() {
    added_.clear();
    next_.clear();
    distance_tests_ = 0;
  }

  /// Size classes of `radii` and the cells of each, over [lo, hi] (the domain's box along
  /// periodic axes). Checks the radii and the periodic rule; leaves level_index_ per radius.
  void size_levels(std::span<const double> radii, const PeriodicDomain& domain, Vec3 lo, Vec3 hi,
                   const char* where) {
    const std::size_t count = radii.size();
    double r_min = INFINITY, r_max = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
      if (!(radii[i] > 0.0 && std::isfinite(radii[i]))) {
        detail::throw_invalid(where, "radius[" + std::to_string(i) + "]", radii[i], "finite and > 0");
      }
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
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(hi[a] - lo[a])) {  // the cell sizing below would never end
        throw std::invalid_argument("HierarchicalGrid: the centres span more than the double range along axis " +
                                    std::to_string(a));
      }
    }
    r_min_ = r_min;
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
    // add() puts a radius of an octave without a level (not among start()'s radii) in the
    // level of the next smaller octave: its cells may be too small for it, but the spans of
    // for_each_near follow each level's largest radius added, so queries stay exact.
    octave_level_.assign(renumber.size(), 0);
    for (std::size_t l = 0, last = 0; l < renumber.size(); ++l) {
      if (renumber[l] >= 0) last = static_cast<std::size_t>(renumber[l]);
      octave_level_[l] = static_cast<int>(last);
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
  }

  /// Bins each sphere into its level by counting sort (find_pairs).
  void bin(std::span<const Vec3> centres, std::span<const double> radii, const PeriodicDomain& domain) {
    const std::size_t count = centres.size();
    for (auto& level : levels_) {
      const std::size_t cells = static_cast<std::size_t>(level.cells[0]) * level.cells[1] * level.cells[2];
      level.start.assign(cells + 1, 0);
      level.head.clear();
      level.max_radius = 0.0;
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
    const bool any_periodic = domain.any_periodic();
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
          const AxisSpan span = axis_span(level, a, c[a] - 1, c[a] + 1, domain);
          for (int k = 0; k < span.count; ++k) range[a][k] = span.at(k);
          span_count[a] = span.count;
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

  /// The cells from `first` to `last` (first <= last) along axis a: clamped to the grid on a
  /// walled axis, as the binning clamps centres beyond it, wrapped on a periodic one, where a
  /// span of n or more is every cell once (a pair is never visited twice through two images).
  static AxisSpan axis_span(const Level& level, int a, int first, int last, const PeriodicDomain& d) {
    const int n = level.cells[a];
    AxisSpan span;
    span.n = n;
    if (d.periodic[a]) {
      span.periodic = true;
      if (last - first + 1 >= n) {
        span.first = 0;
        span.count = n;
      } else {
        span.first = first;
        span.count = last - first + 1;
      }
    } else {
      span.first = std::clamp(first, 0, n - 1);
      span.count = std::clamp(last, 0, n - 1) - span.first + 1;
    }
    return span;
  }

  /// The (unwrapped) cell coordinate of `x` along axis a, limited to one cell beyond the grid
  /// on a walled axis so that far coordinates convert to int.
  static int cell_coordinate(const Level& level, int a, double x) {
    const double t = std::floor((x - level.origin[a]) / level.cell[a]);
    const double n = level.cells[a];
    return static_cast<int>(std::clamp(t, -n - 1.0, 2.0 * n + 1.0));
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
  // Incremental use (start/add/for_each_near).
  PeriodicDomain domain_{};
  double r_min_ = 1.0;
  std::vector<int> octave_level_;  // per octave above r_min_, the level add() uses
  std::vector<Eigen::Vector4d> added_;
  std::vector<std::uint32_t> next_;
};

}  // namespace grainpack
