// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Bond-orientational order (Steinhardt, Nelson & Ronchetti 1983, Phys. Rev. B 28:784): the
// global Q_l of a bond network detects crystallisation of a sphere packing. Q_6 is 0.575 for
// FCC, 0.485 for HCP, 0.354 for simple cubic and 0.663 for icosahedral order, and of order
// N_bonds^(-1/2) for isotropic random bonds (E[Q_l^2] = 1 / N_bonds).

#include <cmath>
#include <complex>
#include <cstddef>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "grainpack/analysis/structure.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/structure/contact_network.hpp"

namespace grainpack {

/// The largest degree l the bond-order functions accept.
inline constexpr int max_bond_order_degree = 64;

namespace detail {

/// Orthonormal associated Legendre functions sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!) P_l^m(x) for
/// m = 0 .. l, by the stable three-term recurrence in l at fixed m (Press et al., Numerical
/// Recipes, 3rd ed., section 6.7), so no factorial overflows. `out` has l + 1 entries.
inline void normalized_legendre(int l, double x, std::vector<double>& out) {
  out.assign(static_cast<std::size_t>(l) + 1, 0.0);
  const double s = std::sqrt(std::max(0.0, (1.0 - x) * (1.0 + x)));
  double pmm = std::sqrt(1.0 / (4.0 * std::numbers::pi));  // m = 0 start, P_0^0
  for (int m = 0; m <= l; ++m) {
    if (m > 0) pmm *= -s * std::sqrt((2.0 * m + 1.0) / (2.0 * m));
    if (m == l) {
      out[static_cast<std::size_t>(m)] = pmm;
      break;
    }
    double previous = pmm;
    double current = x * std::sqrt(2.0 * m + 3.0) * pmm;  // P_{m+1}^m
    double old_factor = std::sqrt(2.0 * m + 3.0);
    for (int k = m + 2; k <= l; ++k) {
      const double factor = std::sqrt((4.0 * k * k - 1.0) / (double(k) * k - double(m) * m));
      const double next = factor * (x * current - previous / old_factor);
      previous = current;
      current = next;
      old_factor = factor;
    }
    out[static_cast<std::size_t>(m)] = current;
  }
}

}  // namespace detail

/// Global bond-orientational order parameter
///   Q_l = sqrt(4 pi / (2l + 1) sum_m |<Y_lm(r_b)>|^2),
/// the average over the bond directions r_b (any length > 0; sign irrelevant for even l).
/// Throws std::invalid_argument for no bonds, a zero or non-finite bond, or l outside
/// [0, max_bond_order_degree].
inline double bond_order_parameter(std::span<const Vec3> bonds, int l) {
  constexpr const char* where = "bond_order_parameter";
  if (l < 0 || l > max_bond_order_degree) {
    detail::throw_invalid(where, "l", l, "[0, " + std::to_string(max_bond_order_degree) + "]");
  }
  if (bonds.empty()) detail::throw_invalid(where, "no bonds; allowed: at least one");
  std::vector<std::complex<double>> sum(static_cast<std::size_t>(l) + 1, 0.0);
  std::vector<double> legendre;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const double scale = bonds[b].cwiseAbs().maxCoeff();
    if (!bonds[b].allFinite() || !(scale > 0.0)) {
      detail::throw_invalid(where, "bond " + std::to_string(b) + " is zero or not finite");
    }
    const Vec3 u = (bonds[b] / scale).normalized();
    detail::normalized_legendre(l, u.z(), legendre);
    const double phi = std::atan2(u.y(), u.x());
    for (int m = 0; m <= l; ++m) {
      sum[static_cast<std::size_t>(m)] += legendre[static_cast<std::size_t>(m)] *
                                           std::polar(1.0, m * phi);
    }
  }
  // |Q_{l,-m}| = |Q_{lm}|: count m > 0 twice.
  const double n = static_cast<double>(bonds.size());
  double total = std::norm(sum[0] / n);
  for (int m = 1; m <= l; ++m) total += 2.0 * std::norm(sum[static_cast<std::size_t>(m)] / n);
  return std::sqrt(4.0 * std::numbers::pi / (2.0 * l + 1.0) * total);
}

/// Q_l of the bonds between the centroids of the pairs of a structure (minimum image): a range
/// of records with `first` and `second` particle ids, as find_contacts(), neighbor_pairs() and
/// World::contacts() give (wall contacts, `with_wall`, are skipped).
template <StructureSource Source, class PairRange>
double bond_order_parameter(const Source& source, const PairRange& pairs, int l) {
  const auto view = structure_of(source);
  const auto index = detail::index_of_ids(view);
  std::vector<Vec3> position(view.size());
  view.for_each_particle([&](const auto&, const ParticleRecord& r) { position[r.index] = r.pose.position; });
  std::vector<Vec3> bonds;
  for (const auto& p : pairs) {
    if constexpr (requires { p.with_wall; }) {
      if (p.with_wall) continue;
    }
    const auto a = index.find(static_cast<std::size_t>(p.first));
    const auto b = index.find(static_cast<std::size_t>(p.second));
    if (a == index.end() || b == index.end()) {
      detail::throw_invalid("bond_order_parameter", "a pair names an id the structure does not have");
    }
    const Vec3& x = position[a->second];
    bonds.push_back(view.nearest_image(x, position[b->second]) - x);
  }
  return bond_order_parameter(bonds, l);
}

}  // namespace grainpack
