// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// The contact state of a World: per candidate pair a hot record (ids, hint, tangential spring)
// and its cold outputs, per particle-wall slot its state, and per particle the list of its pairs
// in the order it sums their forces. The history is carried across neighbour rebuilds.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/dem/contact_laws.hpp"
#include "grainpack/shapes/concepts.hpp"

namespace grainpack {

/// One contact of the last force evaluation.
struct ContactRecord {
  std::size_t first = 0;    ///< particle id (body A)
  std::size_t second = 0;   ///< particle id (body B), or the wall index when `with_wall`
  bool with_wall = false;
  double overlap = 0.0;     ///< m
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();  ///< from A to B
  Vec3 force = Vec3::Zero();    ///< on B (the wall), N; A receives -force
};

/// Overlaps relative to particle size at one force evaluation (World::overlap_statistics).
struct OverlapStatistics {
  double max_relative = 0.0;   ///< largest overlap / smaller volume-equivalent radius
  double mean_relative = 0.0;  ///< mean of the same over the contacts
  std::size_t contacts = 0;    ///< touching pairs and particle-wall contacts
};

namespace detail {

/// A candidate pair's hot record, read every step: ids, hint and the tangential spring.
struct PairState {
  std::uint32_t a = 0, b = 0;  // local indices in the two types
  bool touching = false;
  PairHint hint{};  // narrowphase speed only, not in checkpoints
  Vec3 history = Vec3::Zero();
  // Not touching means a zero history (every path that clears `touching` zeroes it), so the
  // many slots that were apart already (most candidates, most particle-wall slots) are only read.
  void separate() {
    if (touching) {
      touching = false;
      history.setZero();
    }
  }
};
/// A touching pair's outputs (parallel to pairs_), valid while `touching`: written by the
/// pair, then read by each of its two particles, which sum them in a fixed order.
struct PairOutput {
  double overlap = 0.0;
  Vec3 point = Vec3::Zero(), normal = Vec3::UnitX(), force = Vec3::Zero();  // force on B
  Vec3 torque_a = Vec3::Zero(), torque_b = Vec3::Zero();  // A receives -torque_a
  double elastic_energy = 0.0;
};
/// Where particle i of a type meets a pair: its list, B's side or A's, and the index in it.
struct Incidence {
  std::uint32_t list_and_side;  // list * 2 + (1 if the particle is B)
  std::uint32_t index;
};
/// Per candidate pair, what the law needs that does not change while the pair exists (the
/// same expressions the law would evaluate per step). Scratch: rebuilt from the state.
struct PairConstants {
  double effective_mass = 0.0;     // m* = 1 / (1/mA + 1/mB)
  double effective_radius = 0.0;   // R* from the volume-equivalent radii
  double effective_inertia = 0.0;  // I* from the smallest principal moments
  detail::HertzPairTerms hertz{};
  std::uint32_t law = 0;           // index into hertz_ / linear_
};
struct WallState {
  bool touching = false;
  double overlap = 0.0;
  double elastic_energy = 0.0;
  Vec3 history = Vec3::Zero();
  Vec3 point = Vec3::Zero(), normal = Vec3::UnitX(), force = Vec3::Zero();
  // Not touching means a zero history (every path that clears `touching` zeroes it), so the
  // many slots that were apart already (most candidates, most particle-wall slots) are only read.
  void separate() {
    if (touching) {
      touching = false;
      history.setZero();
    }
  }
};
/// The contact state of a World of `types` shape types. Pair lists are per type pair (A's type
/// <= B's), each sorted by (a, b); `outputs` and `constants` run parallel to them.
template <std::size_t types>
struct ContactCache {
  static constexpr std::size_t lists = types * types;
  std::array<std::vector<PairState>, lists> pairs;
  std::array<std::vector<PairOutput>, lists> outputs;
  std::array<std::vector<PairConstants>, lists> constants;  // scratch: rebuilt from the state
  std::array<std::vector<WallState>, types> walls;          // per type: particle * walls + wall
  std::array<std::vector<std::uint32_t>, types> incidence_offsets;  // per particle, into incidence
  std::array<std::vector<Incidence>, types> incidence;

  /// Replaces the pair lists by `located` candidates (list index, a, b), in list order and each
  /// list sorted by (a, b), carrying over the state of the pairs that stay.
  template <class Located>
  void replace_pairs(const Located& located) {
    for (std::size_t k = 0; k < lists; ++k) {
      old_pairs_[k].swap(pairs[k]);
      old_outputs_[k].swap(outputs[k]);
      pairs[k].clear();
    }
    for (const auto& [list, a, b] : located) {
      PairState e;
      e.a = a;
      e.b = b;
      pairs[list].push_back(e);
    }
    for (std::size_t k = 0; k < lists; ++k) {
      const auto& old = old_pairs_[k];
      auto& now = pairs[k];
      outputs[k].assign(now.size(), PairOutput{});
      std::size_t o = 0;
      for (std::size_t p = 0; p < now.size(); ++p) {
        PairState& e = now[p];
        while (o < old.size() && (old[o].a < e.a || (old[o].a == e.a && old[o].b < e.b))) ++o;
        if (o < old.size() && old[o].a == e.a && old[o].b == e.b) {
          e = old[o];
          outputs[k][p] = old_outputs_[k][o];
        }
      }
    }
  }

  /// For each particle, its candidate pairs in the order of the pair lists (list by list, then
  /// by index): the order in which it sums their forces, the same on any thread count.
  void build_incidence(const std::array<std::size_t, types>& particles) {
    for (std::size_t t = 0; t < types; ++t) incidence_offsets[t].assign(particles[t] + 1, 0);
    const auto for_each_end = [&](auto&& f) {
      for (std::size_t k = 0; k < lists; ++k) {
        const std::size_t ta = k / types, tb = k % types;
        const auto& list = pairs[k];
        for (std::size_t p = 0; p < list.size(); ++p) {
          f(ta, list[p].a, Incidence{static_cast<std::uint32_t>(2 * k), static_cast<std::uint32_t>(p)});
          f(tb, list[p].b, Incidence{static_cast<std::uint32_t>(2 * k + 1), static_cast<std::uint32_t>(p)});
        }
      }
    };
    for_each_end([&](std::size_t t, std::uint32_t i, Incidence) { ++incidence_offsets[t][i + 1]; });
    for (std::size_t t = 0; t < types; ++t) {
      auto& offsets = incidence_offsets[t];
      for (std::size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
      incidence[t].resize(offsets.back());
      cursor_[t].assign(offsets.begin(), offsets.end() - 1);
    }
    for_each_end([&](std::size_t t, std::uint32_t i, Incidence at) { incidence[t][cursor_[t][i]++] = at; });
  }

  /// The elastic energy and the number of contacts (pairs, then particle-wall slots), summed in
  /// list order, as the serial loop added them.
  void sums(double& energy, std::size_t& touching) const {
    energy = 0.0;
    touching = 0;
    for (std::size_t k = 0; k < lists; ++k) {
      for (std::size_t p = 0; p < pairs[k].size(); ++p) {
        if (!pairs[k][p].touching) continue;
        energy += outputs[k][p].elastic_energy;
        ++touching;
      }
    }
    for (const auto& states : walls) {
      for (const WallState& state : states) {
        if (!state.touching) continue;
        energy += state.elastic_energy;
        ++touching;
      }
    }
  }

  std::size_t pair_count() const {
    std::size_t count = 0;
    for (const auto& list : pairs) count += list.size();
    return count;
  }

 private:
  std::array<std::vector<PairState>, lists> old_pairs_;
  std::array<std::vector<PairOutput>, lists> old_outputs_;
  std::array<std::vector<std::uint32_t>, types> cursor_;
};

}  // namespace detail

}  // namespace grainpack
