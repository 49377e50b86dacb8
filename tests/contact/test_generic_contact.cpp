// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// The certified path for host shapes (contact/epa.hpp) against an independent long-double
// reference: a host superball against an ellipsoid, a truncated tetrahedron, a cube and itself.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include "contact/contact_shapes.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "support/sweep.hpp"

using namespace grainpack;
using namespace grainpack::testing;
using grainpack_test::Superball;

namespace generic_contact_tests {

using Long = long double;
using LVec = Eigen::Matrix<Long, 3, 1>;
using LMat = Eigen::Matrix<Long, 3, 3>;

/// Body-frame support function h(u) = max over the body of u . x, in long double.
Long body_support(const Superball& s, const LVec& u) {  // r |u|_{4/3}
  Long sum = 0.0L;
  for (int i = 0; i < 3; ++i) {
    const Long a = std::abs(u[i]);
    sum += a * std::cbrt(a);
  }
  return static_cast<Long>(s.radius) * std::sqrt(sum) * std::sqrt(std::sqrt(sum));
}
Long body_support(const Ellipsoid& e, const LVec& u) {
  Long sum = 0.0L;
  for (int i = 0; i < 3; ++i) {
    const Long c = static_cast<Long>(e.semi_axes()[i]) * u[i];
    sum += c * c;
  }
  return std::sqrt(sum);
}
Long body_support(const ConvexPolyhedron& p, const LVec& u) {
  Long best = -1e300L;
  for (const Vec3& v : p.vertices()) best = std::max(best, v.cast<Long>().dot(u));
  return best;
}

LMat long_rotation(const Eigen::Quaterniond& q) {
  return Eigen::Quaternion<Long>(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
}

/// f(u) = h_A(u) + h_B(-u) - u . (c_B - c_A): the depth along u (from A to B), in long double.
template <class A, class B>
struct LongDepth {
  const A& a;
  const B& b;
  LMat ra, rb;
  LVec offset;  // c_B - c_A, exact from the doubles
  LongDepth(const A& a_, const Pose& pa, const B& b_, const Pose& pb)
      : a(a_), b(b_), ra(long_rotation(pa.orientation)), rb(long_rotation(pb.orientation)) {
    for (int i = 0; i < 3; ++i) offset[i] = static_cast<Long>(pb.position[i]) - static_cast<Long>(pa.position[i]);
  }
  Long operator()(LVec u) const {
    u.normalize();
    return body_support(a, LVec(ra.transpose() * u)) + body_support(b, LVec(-(rb.transpose() * u))) - u.dot(offset);
  }
};

struct Reference {
  double depth;  // min over u of f: > 0 overlap, < 0 a lower bound of minus the gap
  Vec3 normal;
};

/// Independent ground truth: min over unit u of f, derivative-free: a Fibonacci grid of 20,000
/// directions, then nested 21 x 21 grids zoomed down to 1e-13 rad from the best grid point of
/// each of eight basins and from the direction the pose was built along (f is creased on the normals of a
/// polytope's edges and faces; a grid search needs no derivative there).
template <class A, class B>
Reference reference_contact(const A& a, const Pose& pa, const B& b, const Pose& pb, const Vec3& hint) {
  const LongDepth<A, B> f(a, pa, b, pb);
  struct Candidate {
    Long value;
    LVec u;
  };
  std::vector<Candidate> grid;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Long z = 1.0L - (2.0L * i + 1.0L) / n, r = std::sqrt(1.0L - z * z), phi = 2.399963229728653L * i;
    const LVec u(r * std::cos(phi), r * std::sin(phi), z);
    grid.push_back({f(u), u});
  }
  // Starts: the best grid point of each of the eight deepest basins (grid points 0.1 rad
  // apart or more), since deep pairs with a polytope have several local minima.
  std::sort(grid.begin(), grid.end(), [](const Candidate& x, const Candidate& y) { return x.value < y.value; });
  std::vector<LVec> starts;
  for (const Candidate& c : grid) {
    if (starts.size() == 8) break;
    bool near = false;
    for (const LVec& s : starts) near = near || (s - c.u).norm() < 0.1L;
    if (!near) starts.push_back(c.u);
  }
  Candidate best{1e300L, LVec::UnitX()};
  const auto zoom = [&](LVec u) {
    u.normalize();
    Long value = f(u);
    for (Long w = 0.05L; w > 1e-13L; w *= 0.6L) {
      const LVec e1 = (std::abs(u[0]) < 0.57L ? LVec::UnitX() : LVec::UnitY()).cross(u).normalized();
      const LVec e2 = u.cross(e1);
      LVec centre = u;
      for (int i = -10; i <= 10; ++i) {
        for (int j = -10; j <= 10; ++j) {
          const LVec trial = (centre + (w * i / 10) * e1 + (w * j / 10) * e2).normalized();
          const Long v = f(trial);
          if (v < value) value = v, u = trial;
        }
      }
    }
    if (value < best.value) best = {value, u};
  };
  for (const LVec& u : starts) zoom(u);
  zoom(hint.cast<Long>());
  if constexpr (std::is_same_v<B, ConvexPolyhedron>) {
    // A deep minimum often lies on the crease of one of B's edges, where a 2D grid walks only
    // slowly: every edge arc (u = -R_B m, m between the edge's two face normals) is searched in
    // 1D (400 samples, then zoomed to 1e-16 rad), and the best point zoomed in 2D once more.
    const LMat rb = long_rotation(pb.orientation);
    Candidate on_edges{1e300L, LVec::UnitX()};
    for (std::size_t k = 0; k < b.edges().size(); ++k) {
      const LVec m1 = -(rb * b.face_normals()[static_cast<std::size_t>(b.edge_faces()[k][0])].template cast<Long>());
      const LVec m2 = -(rb * b.face_normals()[static_cast<std::size_t>(b.edge_faces()[k][1])].template cast<Long>());
      const Long angle = std::acos(std::clamp(m1.dot(m2), -1.0L, 1.0L));
      const LVec across = (m2 - m1.dot(m2) * m1).normalized();
      const auto at = [&](Long t) { return LVec(std::cos(t) * m1 + std::sin(t) * across); };
      Long bt = 0.0L, bv = f(m1);
      for (int i = 0; i <= 400; ++i) {
        const Long t = angle * i / 400, v = f(at(t));
        if (v < bv) bv = v, bt = t;
      }
      for (Long w = angle / 400; w > 1e-16L; w *= 0.5L) {
        for (const Long t : {bt - w, bt + w}) {
          if (t < 0.0L || t > angle) continue;
          const Long v = f(at(t));
          if (v < bv) bv = v, bt = t;
        }
      }
      if (bv < on_edges.value) on_edges = {bv, at(bt)};
    }
    zoom(on_edges.u);
  }
  return {static_cast<double>(best.value), best.u.template cast<double>()};
}

/// Places B so that it touches A at A's support point along `n` with the common normal n,
/// then pushes it `depth` further along -n: n is then a stationary point of f with value depth
/// (for shallow depths the minimum; the reference decides).
template <class A, class B>
Pose pose_at_depth(const A& a, const Pose& pa, const B& b, const Eigen::Quaterniond& qb, const Vec3& n, double depth) {
  Pose pb;
  pb.orientation = qb;
  const Vec3 on_a = posed_support(a, Pose{Vec3::Zero(), pa.orientation}, n);
  const Vec3 on_b = posed_support(b, Pose{Vec3::Zero(), qb}, Vec3(-n));
  pb.position = pa.position + (on_a - on_b - depth * n);
  return pb;
}

/// Worst errors of one (pair, depth) cell over all its poses and both argument orders.
struct Cell {
  double depth_error = 0.0;   // |depth - reference| / L
  double angle = 0.0;         // degrees from the reference normal
  double asymmetry = 0.0;     // |depth(A,B) - depth(B,A)| / L
  double antiparallel = 0.0;  // degrees between normal(A,B) and -normal(B,A)
  int overlaps = 0, separated_in_tolerance = 0, failed = 0, cases = 0;
};

bool print_tables() { return std::getenv("GRAINPACK_PRINT_TABLES") != nullptr; }

/// Checks the certified answer for one posed pair in both orders against the reference.
/// Tolerances, as fractions of L = r_A + r_B:
/// - depth 1e-9 L: the path certifies its bracket to 1e-10 L (certified_tolerance), the
///   reference is exact to about 1e-15 L (long double, zoomed to 1e-13 rad), and the poses 1e6
///   sizes from the origin are rounded to about 1e-10 L when built (the reference sees the same
///   rounded poses);
/// - symmetry: both orders are within their brackets of the truth, so within 1e-10 L of each
///   other;
/// - normal `angle_tolerance` degrees: where f is smooth at its minimum BFGS places the normal
///   to about 1e-6 degree (measured: up to 1.2e-6 at depth 0.5 of two superballs, 1000:1); where
///   the minimum sits on the crease of a polytope's edge or face, f rises linearly away from it
///   and only the certified bracket pins the normal (measured: up to 9e-4 degree).
template <class A, class B>
void check_pair(const A& a, const Pose& pa, const B& b, const Pose& pb, const Vec3& hint, double angle_tolerance,
                Cell& cell) {
  const double length = a.bounding_radius() + b.bounding_radius();
  const Reference ref = reference_contact(a, pa, b, pb, hint);
  const NarrowphaseSettings certified{.method = NarrowphaseMethod::certified};
  const Contact ab = collide(a, pa, b, pb, certified);
  const Contact ba = collide(b, pb, a, pa, certified);
  ++cell.cases;
  for (const Contact& c : {ab, ba}) {
    REQUIRE(std::isfinite(c.depth));
    REQUIRE(c.normal.allFinite());
    REQUIRE(c.point.allFinite());
    CHECK(c.status != ContactStatus::failed);
    if (c.status == ContactStatus::failed) ++cell.failed;
  }
  INFO("reference depth / L " << ref.depth / length << ", certified " << ab.depth / length << " and "
                              << ba.depth / length);
  const double tolerance = 1e-9 * length;
  if (ref.depth <= -tolerance) {
    CHECK(ab.status == ContactStatus::separated);
    CHECK(ba.status == ContactStatus::separated);
    return;
  }
  for (const Contact& c : {ab, ba}) {
    if (c.status == ContactStatus::separated) {
      // Allowed only within the certified tolerance of touching.
      CHECK(ref.depth <= tolerance);
      ++cell.separated_in_tolerance;
    }
  }
  if (ab.status != ContactStatus::overlap || ba.status != ContactStatus::overlap) return;
  ++cell.overlaps;
  const double error = std::max(std::abs(ab.depth - ref.depth), std::abs(ba.depth - ref.depth)) / length;
  CHECK(error <= 1e-9);
  cell.depth_error = std::max(cell.depth_error, error);
  const double asymmetry = std::abs(ab.depth - ba.depth) / length;
  const double antiparallel = angle_degrees(ab.normal, Vec3(-ba.normal));
  const double angle = std::max(angle_degrees(ab.normal, ref.normal), angle_degrees(Vec3(-ba.normal), ref.normal));
  CHECK(asymmetry <= 1e-10);
  CHECK(angle <= angle_tolerance);
  CHECK(antiparallel <= 2.0 * angle_tolerance);
  cell.asymmetry = std::max(cell.asymmetry, asymmetry);
  cell.antiparallel = std::max(cell.antiparallel, antiparallel);
  cell.angle = std::max(cell.angle, angle);
}

/// One shape pair at every depth, with random, feature-aligned and far-from-origin poses.
template <class A, class B>
void check_depths(const std::string& name, const A& a, const B& b, Rng& rng,
                  const std::vector<Vec3>& a_features, const std::vector<Vec3>& b_features) {
  constexpr bool creased = std::is_same_v<A, ConvexPolyhedron> || std::is_same_v<B, ConvexPolyhedron>;
  const double angle_tolerance = creased ? 2e-3 : 1e-5;
  const double length = a.bounding_radius() + b.bounding_radius();
  const double size = std::min(a.bounding_radius(), b.bounding_radius());  // depths relative to the smaller
  for (const double relative : {1e-9, 1e-6, 1e-2, 0.1, 0.5}) {
    Cell cell;
    for (int i = 0; i < grainpack_test::sweep_samples(12); ++i) {
      Pose pa;
      pa.orientation = random_orientation(rng);
      if (i % 3 == 2) pa.position = random_unit_vector(rng) * (1e6 * length);
      Eigen::Quaterniond qb = random_orientation(rng);
      Vec3 n = random_unit_vector(rng);
      // Feature contacts: a face or edge normal (body frame) of A along n, or of B against it.
      if (i % 4 == 1 && !a_features.empty()) {
        n = pa.orientation * a_features[static_cast<std::size_t>(i / 4) % a_features.size()];
      } else if (i % 4 == 3 && !b_features.empty()) {
        n = -(qb * b_features[static_cast<std::size_t>(i / 4) % b_features.size()]);
      }
      const Pose pb = pose_at_depth(a, pa, b, qb, n, relative * size);
      check_pair(a, pa, b, pb, n, angle_tolerance, cell);
    }
    if (print_tables()) {
      std::printf("%-28s depth %-6g  err/L %.2e  angle %.2e deg  |d(AB)-d(BA)|/L %.2e  anti %.2e deg  "
                  "overlap %d  sep-in-tol %d  failed %d / %d\n",
                  name.c_str(), relative, cell.depth_error, cell.angle, cell.asymmetry, cell.antiparallel,
                  cell.overlaps, cell.separated_in_tolerance, cell.failed, cell.cases);
    }
  }
}

std::vector<Vec3> face_normals(const ConvexPolyhedron& p) {
  std::vector<Vec3> out(p.face_normals().begin(), p.face_normals().end());
  return out;
}

}  // namespace generic_contact_tests

using namespace generic_contact_tests;

TEST_CASE("certified: a host superball matches a long-double reference at every depth, both orders", "[contact]") {
  Rng rng(1301);
  const Superball ball{0.5};
  const std::vector<Vec3> flat_spots{Vec3::UnitX(), -Vec3::UnitY(), Vec3::UnitZ()};
  const ConvexPolyhedron truncated = make_polyhedron(PolyhedronKind::octahedron_2, 0.4);
  const ConvexPolyhedron cube = make_polyhedron(PolyhedronKind::hexahedron_1, 0.8);
  const Ellipsoid ellipsoid(0.6, 0.4, 0.25);
  check_depths("superball-ellipsoid", ball, ellipsoid, rng, flat_spots, {Vec3::UnitZ(), Vec3::UnitX()});
  check_depths("superball-truncated_tetra", ball, truncated, rng, flat_spots, face_normals(truncated));
  check_depths("superball-cube", ball, cube, rng, flat_spots, face_normals(cube));
  check_depths("superball-superball", ball, Superball{0.4}, rng, flat_spots, flat_spots);
}

TEST_CASE("certified: a host superball at size ratio 1000:1 matches the reference", "[contact]") {
  Rng rng(1302);
  const Superball big{500.0};
  const std::vector<Vec3> flat_spots{Vec3::UnitX(), -Vec3::UnitY(), Vec3::UnitZ()};
  const ConvexPolyhedron cube = make_polyhedron(PolyhedronKind::hexahedron_1, 0.8);
  check_depths("big superball-cube", big, cube, rng, flat_spots, face_normals(cube));
  check_depths("big superball-superball", big, Superball{0.5}, rng, flat_spots, flat_spots);
  const Ellipsoid small(0.5, 0.3, 0.2);
  check_depths("small ellipsoid-big superball", small, big, rng, {}, flat_spots);
}

TEST_CASE("certified: a host pair pushed apart along a common normal is separated", "[contact]") {
  // h_D(n) = -gap < 0 proves the gap: no reference needed.
  Rng rng(1303);
  const Superball ball{0.5};
  const ConvexPolyhedron cube = make_polyhedron(PolyhedronKind::hexahedron_1, 0.8);
  const NarrowphaseSettings certified{.method = NarrowphaseMethod::certified};
  for (const double gap : {1e-9, 1e-6, 1e-2, 0.3}) {
    for (int i = 0; i < 20; ++i) {
      Pose pa;
      pa.orientation = random_orientation(rng);
      const Vec3 n = random_unit_vector(rng);
      const Pose pb = pose_at_depth(ball, pa, cube, random_orientation(rng), n, -gap);
      CHECK(collide(ball, pa, cube, pb, certified).status == ContactStatus::separated);
      CHECK(collide(cube, pb, ball, pa, certified).status == ContactStatus::separated);
      const Pose pc = pose_at_depth(ball, pa, ball, random_orientation(rng), n, -gap);
      CHECK(collide(ball, pa, ball, pc, certified).status == ContactStatus::separated);
    }
  }
}

TEST_CASE("certified: a support budget too small ends in failed, finite, never a wrong overlap", "[contact]") {
  const Superball ball{0.5};
  const Ellipsoid ellipsoid(0.6, 0.4, 0.25);
  Pose pa, pb;
  pb.position = Vec3(0.3, 0.2, -0.1);
  pb.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.9, Vec3(1, 2, 3).normalized()));
  const Contact full = collide(ball, pa, ellipsoid, pb, {.method = NarrowphaseMethod::certified});
  REQUIRE(full.status == ContactStatus::overlap);
  const Contact starved = collide(ball, pa, ellipsoid, pb,
                                  {.method = NarrowphaseMethod::certified, .certified_max_calls = 12});
  CHECK(starved.status == ContactStatus::failed);
  CHECK(std::isfinite(starved.depth));
  CHECK(starved.normal.allFinite());
  CHECK(starved.point.allFinite());
  CHECK(starved.depth >= full.depth * (1.0 - 1e-12));  // its estimate is an upper bound
}

TEST_CASE("certified: coincident centres give a finite certified overlap", "[contact]") {
  const Superball ball{0.5};
  const NarrowphaseSettings certified{.method = NarrowphaseMethod::certified};
  const Contact same = collide(ball, Pose{}, ball, Pose{}, certified);
  REQUIRE(same.status == ContactStatus::overlap);
  CHECK(same.depth == Approx(1.0).epsilon(0).margin(1e-10 * 2.0 * ball.bounding_radius()));  // face to face
  Pose turned;
  turned.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  const Contact rotated = collide(ball, Pose{}, ball, turned, certified);
  CHECK(rotated.status == ContactStatus::overlap);
  CHECK(std::isfinite(rotated.depth));
  CHECK(rotated.normal.allFinite());
}

TEST_CASE("collide: a host shape takes the certified path by default", "[contact]") {
  const Superball ball{0.5};
  const Ellipsoid ellipsoid(0.6, 0.4, 0.25);
  Pose pb;
  pb.position = Vec3(0.6, 0.3, -0.2);
  const Contact automatic = collide(ball, Pose{}, ellipsoid, pb);
  const Contact certified = collide(ball, Pose{}, ellipsoid, pb, {.method = NarrowphaseMethod::certified});
  REQUIRE(automatic.status == ContactStatus::overlap);
  CHECK(automatic.depth == certified.depth);
  CHECK(automatic.normal == certified.normal);
}
