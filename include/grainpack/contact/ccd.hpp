// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// The only grainpack header that includes libccd.

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <ccd/ccd.h>
#include <ccd/quat.h>

#include "grainpack/contact/contact.hpp"
#include "grainpack/shapes/concepts.hpp"

static_assert(std::is_same_v<ccd_real_t, double>,
              "grainpack needs libccd built in double precision (CCD_DOUBLE)");

namespace grainpack {

/// Which algorithm answers a narrowphase query. `automatic` takes the exact special path for the
/// pair when one exists, grainpack's certified GJK/EPA (contact/epa.hpp) for a host's own shapes,
/// and libccd GJK/EPA for polytopes beyond the separating-axis limits; `gjk_epa` and `mpr` force
/// libccd, `certified` forces the certified path (for measurement and comparison). MPR's depth
/// is measured along the centre line, so it is not the minimum translation distance (up to 45%
/// off on polytopes: narrowphase_findings.md).
enum class NarrowphaseMethod { automatic, gjk_epa, mpr, certified };

/// Knobs of the narrowphase, as an aggregate with defaults.
///
/// libccd's tolerances are absolute; grainpack works in a frame scaled by the pair size
/// L = r_A + r_B (bounding radii), so these are relative. EPA compares a squared distance with
/// its tolerance, so `epa_tolerance` is relative to L^2 (the findings: 1e-4 gives up to 100%
/// depth error; 1e-12 L^2 is exact on polytopes).
struct NarrowphaseSettings {
  NarrowphaseMethod method = NarrowphaseMethod::automatic;
  double epa_tolerance = 1e-12;   ///< libccd epa_tolerance / L^2
  double mpr_tolerance = 1e-9;    ///< libccd mpr_tolerance / L
  double dist_tolerance = 1e-12;  ///< libccd dist_tolerance / L, and GJK distance stop
  unsigned gjk_max_iterations = 200;  ///< libccd max_iterations (GJK and MPR loops)
  /// Hard cap on support evaluations per libccd attempt: libccd's EPA loop has no iteration cap
  /// and hangs on some 1000:1 cube pairs; past the cap the thunks end it and the status is failed.
  /// EPA's cost grows with the square of its iterations (a linear nearest-face search), so this
  /// also bounds the time: about 0.5 ms at the cap (EPA on spheres reaches it).
  unsigned max_support_calls = 1000;
  /// Certified path: the largest accepted bracket on the depth (upper - lower bound) / L. Below
  /// 1e-12 the bound's own rounding (about 1e-15 L) starts to cost support calls for nothing.
  double certified_tolerance = 1e-10;
  /// Certified path: support calls of the pair (each calls both shapes) before it gives up
  /// with status failed.
  unsigned certified_max_calls = 400;
};

namespace detail {

/// Counts support calls of one libccd query and ends it when the budget is spent.
struct CcdBudget {
  unsigned long calls = 0;
  unsigned long limit = 0;  // in single-body support calls; even, so both bodies stop together
  bool exhausted() const { return calls >= limit; }
};

/// One body as libccd sees it: type-erased shape, its pose in a frame centred at `origin` and
/// scaled by `inv_scale` (so libccd's absolute epsilons, DBL_EPSILON, act on O(1) numbers).
struct CcdBody {
  const void* shape = nullptr;
  Mat3 rotation = Mat3::Identity();  // body -> world
  Vec3 center = Vec3::Zero();        // scaled frame
  double inv_scale = 1.0;
  CcdBudget* budget = nullptr;
  Vec3 first_direction = Vec3::UnitX();  // read from the first body only
};

/// The support thunk of shape type S: one instantiation per type, not per pair.
template <SupportMap S>
void ccd_support(const void* object, const ccd_vec3_t* direction, ccd_vec3_t* out) {
  const auto& body = *static_cast<const CcdBody*>(object);
  CcdBudget& budget = *body.budget;
  if (budget.exhausted()) {
    // Both bodies answer the origin: the Minkowski support is 0, which ends EPA's loop
    // (its progress test fails) and MPR's portal refinement.
    out->v[0] = out->v[1] = out->v[2] = 0.0;
    return;
  }
  ++budget.calls;
  const Vec3 d(direction->v[0], direction->v[1], direction->v[2]);
  const Vec3 local = static_cast<const S*>(body.shape)->support(body.rotation.transpose() * d);
  const Vec3 p = body.center + body.rotation * (local * body.inv_scale);
  out->v[0] = p.x();
  out->v[1] = p.y();
  out->v[2] = p.z();
}

inline void ccd_center(const void* object, ccd_vec3_t* out) {
  const auto& body = *static_cast<const CcdBody*>(object);
  out->v[0] = body.center.x();
  out->v[1] = body.center.y();
  out->v[2] = body.center.z();
}

/// First GJK direction, chosen by the caller (the centre line first: libccd's default +x
/// wastes iterations).
inline void ccd_first_direction(const void* object1, const void*, ccd_vec3_t* out) {
  const Vec3& d = static_cast<const CcdBody*>(object1)->first_direction;
  out->v[0] = d.x();
  out->v[1] = d.y();
  out->v[2] = d.z();
}

/// A ccd_t with every field set, tolerances for the scaled frame (pair size 1).
template <SupportMap A, SupportMap B>
ccd_t make_ccd(const NarrowphaseSettings& settings) {
  ccd_t ccd;
  ccd.first_dir = &ccd_first_direction;
  ccd.support1 = &ccd_support<A>;
  ccd.support2 = &ccd_support<B>;
  ccd.center1 = &ccd_center;
  ccd.center2 = &ccd_center;
  ccd.max_iterations = settings.gjk_max_iterations;
  ccd.epa_tolerance = settings.epa_tolerance;
  ccd.mpr_tolerance = settings.mpr_tolerance;
  ccd.dist_tolerance = settings.dist_tolerance;
  return ccd;
}

/// World support point of a posed shape.
template <SupportMap S>
Vec3 world_support(const S& shape, const Mat3& rotation, const Vec3& position, const Vec3& d) {
  return position + rotation * Vec3(shape.support(rotation.transpose() * d));
}

/// One libccd query in the scaled frame; returns libccd's code, depth and direction.
template <SupportMap A, SupportMap B>
int ccd_query(const CcdBody& body_a, const CcdBody& body_b, const ccd_t& ccd,
              NarrowphaseMethod method, double& depth, Vec3& direction) {
  ccd_real_t d = 0.0;
  ccd_vec3_t dir{{0.0, 0.0, 0.0}};
  ccd_vec3_t pos{{0.0, 0.0, 0.0}};
  int result;
  // MPR goes wrong when the centres coincide (findings): its first portal direction is the
  // centre line. Such a pair overlaps for sure (each centroid lies inside its body): EPA.
  if (method == NarrowphaseMethod::mpr && (body_b.center - body_a.center).squaredNorm() > 1e-20) {
    result = ccdMPRPenetration(&body_a, &body_b, &ccd, &d, &dir, &pos);
  } else {
    result = ccdGJKPenetration(&body_a, &body_b, &ccd, &d, &dir, &pos);
  }
  depth = d;
  direction = Vec3(dir.v[0], dir.v[1], dir.v[2]);
  return result;
}

/// libccd GJK/EPA or MPR penetration of two posed shapes (rotation matrices given), in world
/// frame. `scale` is the pair length L. The contact point is midway between the deepest points
/// of A along the normal and of B against it.
///
/// libccd tests squared distances against DBL_EPSILON, so a GJK simplex passing within ~1e-8 L
/// of the origin is taken for a touching contact and EPA returns depth ~0 for a deep pair
/// (seen on 1 of 40 capsule pairs). Every EPA answer is therefore checked against the support
/// function along its normal, h_D(n) = n . (s_A(n) - s_B(-n)), an upper bound of the true depth
/// that EPA's answer must meet; a mismatch is retried from other first directions, and if all
/// fail the status is failed with h_D(n) as the estimate.
template <SupportMap A, SupportMap B>
Contact ccd_collide(const A& a, const Mat3& ra, const Vec3& pa, const B& b, const Mat3& rb,
                    const Vec3& pb, double scale, NarrowphaseMethod method,
                    const NarrowphaseSettings& settings) {
  Contact contact;
  const Vec3 origin = midpoint(pa, pb);
  const double inv_scale = 1.0 / scale;
  CcdBudget budget;
  budget.limit = 2ul * std::max(2u, settings.max_support_calls / 2u);
  CcdBody body_a{&a, ra, (pa - origin) * inv_scale, inv_scale, &budget, Vec3::UnitX()};
  const CcdBody body_b{&b, rb, (pb - origin) * inv_scale, inv_scale, &budget, Vec3::UnitX()};
  const Vec3 line = body_b.center - body_a.center;
  if (line.squaredNorm() > 1e-24) body_a.first_direction = line;
  const ccd_t ccd = make_ccd<A, B>(settings);

  // Retry directions: fixed, well spread, none along a coordinate axis.
  static constexpr double retry[2][3] = {{0.5773, -0.3162, 0.7531}, {-0.6402, 0.7071, 0.3015}};
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (attempt > 0) {
      body_a.first_direction = Vec3(retry[attempt - 1][0], retry[attempt - 1][1], retry[attempt - 1][2]);
      budget.calls = 0;
    }
    double depth = 0.0;
    Vec3 n;
    const int result = ccd_query<A, B>(body_a, body_b, ccd, method, depth, n);
    const bool gjk_cap_hit = budget.calls >= 2ul * (settings.gjk_max_iterations + 1ul);
    if (result == -1) {
      // libccd also answers -1 when GJK ran out of iterations: no proof of separation.
      contact = Contact{};
      if (gjk_cap_hit && method != NarrowphaseMethod::mpr) contact.status = ContactStatus::failed;
      return contact;
    }
    if (result == 0 && depth == 0.0 && !budget.exhausted()) {
      // Touching (zero witness, whose normalised direction is NaN), or a simplex that passed
      // through the origin of a deep pair: a needle ellipsoid at a cube's centre gave this
      // from the centre line for every thinness below 1e-10. Other first directions tell.
      if (attempt < 2) continue;
      return Contact{};
    }
    const double length = n.norm();
    if (result != 0 || !std::isfinite(depth) || !(length > 0.5) || !std::isfinite(length)) {
      contact = Contact{};
      contact.status = ContactStatus::failed;
      return contact;
    }
    n /= length;
    contact.status = budget.exhausted() ? ContactStatus::failed : ContactStatus::overlap;
    contact.depth = std::max(0.0, depth) * scale;
    contact.normal = n;
    const Vec3 deepest_a = world_support(a, ra, pa, n);
    const Vec3 deepest_b = world_support(b, rb, pb, Vec3(-n));
    contact.point = midpoint(deepest_a, deepest_b);
    // MPR's depth is along the centre line by design (measurement only): not checked.
    if (method == NarrowphaseMethod::mpr && line.squaredNorm() > 1e-20) return contact;
    // EPA's own bound is h_D(n) - depth < epa_tolerance / depth (squared stop test); on smooth
    // shapes the converged mismatch stays below 1e-4 of the depth (median 1e-6). A larger one
    // means EPA stopped early: seen for an ellipsoid and a polytope with near-coincident
    // centres, 15-30% mismatch and 2-7% too shallow (robustness fuzzing); a retry fixes it.
    // EPA's polytope lies inside D, so its depth is a lower bound of the true one and h_D(n)
    // an upper bound: the true depth lies between them, whether or not EPA converged.
    const double upper = n.dot(deepest_a - deepest_b);
    const double bracket = upper - contact.depth;
    if (bracket <= 1e-3 * contact.depth + 1e-5 * scale) {
      contact.status = ContactStatus::overlap;
      return contact;
    }
    // Out of retries or support calls: a bracket within 2% of the depth is still an answer, the
    // accuracy libccd reaches on curved host shapes within its budget (capsules end on: 1.4% at
    // a depth of 2e-3 L). A wider one is failed, whatever its depth (seen: an ellipsoid and an
    // octahedron 43 nm apart came back with a bound of 11.7 mm on grains of 8 mm).
    if (budget.exhausted() || attempt == 2) {
      if (bracket <= 2e-2 * contact.depth + 1e-5 * scale) {
        contact.status = ContactStatus::overlap;
        return contact;
      }
      contact.status = ContactStatus::failed;
      contact.depth = std::max(0.0, upper);
      return contact;
    }
    contact.status = ContactStatus::failed;
    contact.depth = std::max(0.0, upper);
  }
  return contact;
}

}  // namespace detail
}  // namespace grainpack
