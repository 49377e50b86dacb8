// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// The narrowphase benchmark pairs and their accuracy counters, shared by bench_narrowphase and
// bench_narrowphase_peers: both programs must measure the same pairs (same generator, same
// seeds) and score them the same way, or their numbers cannot be set side by side.
//
// Pairs: identical bodies of volume-equivalent diameter 1, random orientations, B placed along a
// random direction so that the true gap is 0.1 ("separated"), or the true depth is 0.01
// ("touch") or 0.1 ("overlap"). Ground truth: collide()'s exact paths (closed form for spheres,
// separating axes for polytopes, Newton for ellipsoids; checked against independent references
// in tests/contact), GJK distance for gaps.
// Counters: err_max / err_med = relative depth error, ang_max = normal error (degrees),
// wrong = fraction with wrong status (overlap vs not) or failed.

#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"

namespace grainpack_bench {

inline constexpr int pair_count = 256;

/// The pair states, indexed by the `state` argument of make_pairs.
inline constexpr int state_count = 3;
inline constexpr const char* state_name[state_count] = {"separated", "touch", "overlap"};

struct PosedPair {
  grainpack::Pose a, b;
  bool overlap;
  double depth;  // true depth (overlap) or 0
  grainpack::Vec3 normal;
};

inline Eigen::Quaterniond random_orientation(grainpack::Rng& rng) {
  const Eigen::Vector4d q = grainpack::random_unit_quaternion_wxyz(rng);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

template <grainpack::Shape A, grainpack::Shape B>
double true_gap(const A& a, const grainpack::Pose& pa, const B& b, const grainpack::Pose& pb) {
  using grainpack::Vec3;
  const grainpack::Mat3 ra = pa.orientation.toRotationMatrix(), rb = pb.orientation.toRotationMatrix();
  const auto support = [&](const Vec3& d) {
    return Vec3(grainpack::detail::world_support(a, ra, pa.position, d) -
                grainpack::detail::world_support(b, rb, pb.position, Vec3(-d)));
  };
  return grainpack::detail::gjk_origin_distance(support, Vec3(pa.position - pb.position), 1e-14, 1e-15, 1e300, 1000)
      .distance;
}

/// pair_count pairs of `a` and `b` in the given state: 0 separated (gap 0.1), 1 touch (depth
/// 0.01), 2 overlap (depth 0.1); seeded by the state alone, so every program gets the same pairs.
/// `truth` selects the path that serves as ground truth (the default: the exact paths).
template <grainpack::Shape A, grainpack::Shape B>
std::vector<PosedPair> make_pairs(const A& a, const B& b_shape, int state,
                                  const grainpack::NarrowphaseSettings& truth = {}) {
  using grainpack::Contact;
  using grainpack::ContactStatus;
  using grainpack::Pose;
  using grainpack::Vec3;
  grainpack::Rng rng(1234 + state);
  std::vector<PosedPair> pairs;
  while (static_cast<int>(pairs.size()) < pair_count) {
    PosedPair p;
    p.a.orientation = random_orientation(rng);
    p.b.orientation = random_orientation(rng);
    const Vec3 u = grainpack::random_unit_vector(rng);
    const auto depth_at = [&](double t) {
      Pose b = p.b;
      b.position = t * u;
      const Contact c = grainpack::collide(a, p.a, b_shape, b, truth);
      return c.status == ContactStatus::overlap ? c.depth : 0.0;
    };
    double lo = 0.0, hi = a.bounding_radius() + b_shape.bounding_radius();
    for (int i = 0; i < 100; ++i) {  // touching distance along u
      const double mid = 0.5 * (lo + hi);
      (depth_at(mid) > 0.0 ? lo : hi) = mid;
    }
    const double touch = hi;
    double target_t;
    if (state == 0) {
      double l = touch, h = touch + 0.2;
      for (int i = 0; i < 80; ++i) {
        const double mid = 0.5 * (l + h);
        Pose b = p.b;
        b.position = mid * u;
        (true_gap(a, p.a, b_shape, b) < 0.1 ? l : h) = mid;
      }
      target_t = 0.5 * (l + h);
    } else {
      const double target = state == 1 ? 0.01 : 0.1;
      double l = 0.0, h = touch;
      if (!(depth_at(0.0) > target)) continue;
      for (int i = 0; i < 100; ++i) {
        const double mid = 0.5 * (l + h);
        (depth_at(mid) > target ? l : h) = mid;
      }
      target_t = 0.5 * (l + h);
    }
    p.b.position = target_t * u;
    const Contact answer = grainpack::collide(a, p.a, b_shape, p.b, truth);
    p.overlap = answer.status == ContactStatus::overlap;
    p.depth = answer.depth;
    p.normal = answer.normal;
    pairs.push_back(p);
  }
  return pairs;
}

/// Pairs of two copies of `s`.
template <grainpack::Shape S>
std::vector<PosedPair> make_pairs(const S& s, int state) {
  return make_pairs(s, s, state);
}

/// `p` scaled to volume-equivalent diameter 1.
inline grainpack::ConvexPolyhedron equivalent(const grainpack::ConvexPolyhedron& p) {
  return p.scaled(std::cbrt(std::numbers::pi / 6.0 / p.volume()));
}

/// Ellipsoid with semi-axes 1 : q : r, scaled to volume-equivalent diameter 1.
inline grainpack::Ellipsoid equivalent_ellipsoid(double q, double r) {
  const double k = 0.5 / std::cbrt(q * r);
  return grainpack::Ellipsoid(k, q * k, r * k);
}

/// One method's accuracy over a set of pairs: add() each answer, then set_counters().
class Accuracy {
 public:
  void add(const grainpack::Contact& c, const PosedPair& truth) {
    ++count_;
    const bool overlap = c.status == grainpack::ContactStatus::overlap;
    if (c.status == grainpack::ContactStatus::failed || overlap != truth.overlap) {
      ++wrong_;
      return;
    }
    if (!overlap) return;
    errors_.push_back(std::abs(c.depth - truth.depth) / truth.depth);
    const double angle = std::atan2(c.normal.cross(truth.normal).norm(), c.normal.dot(truth.normal));
    angle_max_ = std::max(angle_max_, angle * 180.0 / std::numbers::pi);
  }

  /// Sets the counters err_max, err_med, ang_max and wrong of `st`.
  void set_counters(benchmark::State& st) {
    std::sort(errors_.begin(), errors_.end());
    st.counters["err_max"] = errors_.empty() ? 0.0 : errors_.back();
    st.counters["err_med"] = errors_.empty() ? 0.0 : errors_[errors_.size() / 2];
    st.counters["ang_max"] = angle_max_;
    st.counters["wrong"] = count_ == 0 ? 0.0 : static_cast<double>(wrong_) / static_cast<double>(count_);
  }

 private:
  std::vector<double> errors_;
  double angle_max_ = 0.0;
  int wrong_ = 0;
  int count_ = 0;
};

}  // namespace grainpack_bench
