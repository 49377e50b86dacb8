// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// The accuracy matrix: every pair type with an exact path (sphere-sphere, sphere-polytope,
// sphere-ellipsoid, polytope-polytope, ellipsoid-ellipsoid; ellipsoid-polytope and host shapes
// have theirs in test_ellipsoid_polytope.cpp and test_generic_contact.cpp) against an
// independent long-double reference at depths 1e-9, 1e-6, 1e-2, 0.1 and 0.5 of the smaller
// body's size, at size ratio 1000:1, 1e6 sizes from the origin, in both argument orders,
// including needles and discs. GRAINPACK_PRINT_ACCURACY=1 prints the worst errors.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "contact/contact_shapes.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"
#include "support/sweep.hpp"

using namespace grainpack;
using namespace grainpack::testing;

namespace accuracy_matrix_tests {

using Long = long double;
using LVec = std::array<Long, 3>;

Long dot(const LVec& x, const LVec& y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }
LVec cross(const LVec& x, const LVec& y) {
  return {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
}
Long norm(const LVec& x) { return std::sqrt(dot(x, x)); }
LVec unit(const LVec& x) {
  const Long n = norm(x);
  return {x[0] / n, x[1] / n, x[2] / n};
}

/// A posed body in long double, relative to A's centre (so 1e6 offsets cancel exactly): its
/// support function h(u) for unit u.
struct LongBody {
  enum class Kind { sphere, ellipsoid, polytope } kind;
  LVec centre{};
  Long radius = 0;
  LVec axes{};
  std::array<LVec, 3> frame{};          // body axes in the world (ellipsoid)
  std::vector<LVec> vertices;           // posed, relative (polytope)
  std::vector<std::vector<int>> faces;  // counter-clockwise loops
  std::vector<std::array<int, 2>> edges;

  Long support(const LVec& u) const {
    switch (kind) {
      case Kind::sphere: return dot(centre, u) + radius * norm(u);
      case Kind::ellipsoid: {
        Long s = 0;
        for (int i = 0; i < 3; ++i) {
          const Long c = axes[static_cast<std::size_t>(i)] * dot(frame[static_cast<std::size_t>(i)], u);
          s += c * c;
        }
        return dot(centre, u) + std::sqrt(s);
      }
      case Kind::polytope: {
        Long best = -1e300L;
        for (const LVec& v : vertices) best = std::max(best, dot(v, u));
        return best;
      }
    }
    return 0;
  }
};

LVec relative(const Vec3& p, const Vec3& origin) {
  return {static_cast<Long>(p[0]) - origin[0], static_cast<Long>(p[1]) - origin[1],
          static_cast<Long>(p[2]) - origin[2]};
}

LongBody long_body(const Sphere& s, const Pose& p, const Vec3& origin) {
  LongBody b{LongBody::Kind::sphere};
  b.centre = relative(p.position, origin);
  b.radius = s.radius();
  return b;
}
LongBody long_body(const Ellipsoid& e, const Pose& p, const Vec3& origin) {
  LongBody b{LongBody::Kind::ellipsoid};
  b.centre = relative(p.position, origin);
  const Mat3 r = p.orientation.toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    b.axes[static_cast<std::size_t>(i)] = e.semi_axes()[i];
    b.frame[static_cast<std::size_t>(i)] = {r(0, i), r(1, i), r(2, i)};
  }
  return b;
}
LongBody long_body(const ConvexPolyhedron& poly, const Pose& p, const Vec3& origin) {
  LongBody b{LongBody::Kind::polytope};
  b.centre = relative(p.position, origin);
  const Mat3 r = p.orientation.toRotationMatrix();
  for (const Vec3& v : poly.vertices()) {
    LVec w = b.centre;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) w[static_cast<std::size_t>(i)] += static_cast<Long>(r(i, j)) * v[j];
    }
    b.vertices.push_back(w);
  }
  for (const auto& loop : poly.faces()) {
    std::vector<int> f;
    for (const auto i : loop) f.push_back(static_cast<int>(i));
    b.faces.push_back(f);
  }
  for (const auto& e : poly.edges()) b.edges.push_back({static_cast<int>(e[0]), static_cast<int>(e[1])});
  return b;
}

/// Newell's normal of a face loop (outward for a counter-clockwise loop), unit.
LVec face_normal(const LongBody& b, const std::vector<int>& loop) {
  LVec n{0, 0, 0};
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const LVec& p = b.vertices[static_cast<std::size_t>(loop[k])];
    const LVec& q = b.vertices[static_cast<std::size_t>(loop[(k + 1) % loop.size()])];
    n[0] += (p[1] - q[1]) * (p[2] + q[2]);
    n[1] += (p[2] - q[2]) * (p[0] + q[0]);
    n[2] += (p[0] - q[0]) * (p[1] + q[1]);
  }
  return unit(n);
}

/// Reference depth (> 0 overlap) and normal from A to B: min over unit u of
/// f(u) = h_A(u) + h_B(-u).
struct LongReference {
  Long depth;
  LVec normal;
};

/// Two polytopes: f is least on a face normal of D = A - B, and these are among A's face
/// normals, B's negated ones and the cross products of every edge of A with every edge of B
/// (both signs; no Gauss-map test, no pruning, unlike the code under test).
LongReference polytope_reference(const LongBody& a, const LongBody& b) {
  LongReference r{1e300L, {1, 0, 0}};
  const auto take = [&](const LVec& u) {
    const Long value = a.support(u) + b.support({-u[0], -u[1], -u[2]});
    if (value < r.depth) r = {value, u};
  };
  for (const auto& f : a.faces) take(face_normal(a, f));
  for (const auto& f : b.faces) {
    const LVec n = face_normal(b, f);
    take({-n[0], -n[1], -n[2]});
  }
  for (const auto& ea : a.edges) {
    const LVec da = {a.vertices[ea[1]][0] - a.vertices[ea[0]][0], a.vertices[ea[1]][1] - a.vertices[ea[0]][1],
                     a.vertices[ea[1]][2] - a.vertices[ea[0]][2]};
    for (const auto& eb : b.edges) {
      const LVec db = {b.vertices[eb[1]][0] - b.vertices[eb[0]][0], b.vertices[eb[1]][1] - b.vertices[eb[0]][1],
                       b.vertices[eb[1]][2] - b.vertices[eb[0]][2]};
      const LVec c = cross(da, db);
      if (!(norm(c) > 1e-12L * norm(da) * norm(db))) continue;
      const LVec u = unit(c);
      take(u);
      take({-u[0], -u[1], -u[2]});
    }
  }
  return r;
}

/// A sphere (centre c, radius rho) against a polytope: rho minus the distance from c to the
/// polytope when c is outside, rho plus its distance to the nearest face plane when inside;
/// the distance over faces (projection inside the loop), edges and vertices.
LongReference sphere_polytope_reference(const LongBody& s, const LongBody& p) {
  const LVec& c = s.centre;
  Long least_inside = 1e300L;
  LVec inside_normal{1, 0, 0};
  bool inside = true;
  Long distance = 1e300L;
  LVec nearest{};
  const auto consider = [&](const LVec& q) {
    const LVec d = {q[0] - c[0], q[1] - c[1], q[2] - c[2]};
    const Long length = norm(d);
    if (length < distance) distance = length, nearest = q;
  };
  for (const auto& f : p.faces) {
    const LVec n = face_normal(p, f);
    const LVec& v0 = p.vertices[static_cast<std::size_t>(f[0])];
    const Long height = dot(n, c) - dot(n, v0);  // > 0 outside this face
    if (height > 0) inside = false;
    if (-height < least_inside) least_inside = -height, inside_normal = n;
    const LVec q = {c[0] - height * n[0], c[1] - height * n[1], c[2] - height * n[2]};
    bool within = true;
    for (std::size_t k = 0; k < f.size() && within; ++k) {
      const LVec& x = p.vertices[static_cast<std::size_t>(f[k])];
      const LVec& y = p.vertices[static_cast<std::size_t>(f[(k + 1) % f.size()])];
      const LVec side = cross({y[0] - x[0], y[1] - x[1], y[2] - x[2]}, {q[0] - x[0], q[1] - x[1], q[2] - x[2]});
      within = dot(side, n) >= 0;
    }
    if (within) consider(q);
  }
  for (const auto& e : p.edges) {
    const LVec& x = p.vertices[static_cast<std::size_t>(e[0])];
    const LVec& y = p.vertices[static_cast<std::size_t>(e[1])];
    const LVec d = {y[0] - x[0], y[1] - x[1], y[2] - x[2]};
    Long t = dot({c[0] - x[0], c[1] - x[1], c[2] - x[2]}, d) / dot(d, d);
    t = std::clamp(t, 0.0L, 1.0L);
    consider({x[0] + t * d[0], x[1] + t * d[1], x[2] + t * d[2]});
  }
  for (const LVec& v : p.vertices) consider(v);
  if (inside) return {s.radius + least_inside, {-inside_normal[0], -inside_normal[1], -inside_normal[2]}};
  return {s.radius - distance, unit({nearest[0] - c[0], nearest[1] - c[1], nearest[2] - c[2]})};
}

/// Two smooth bodies (spheres, ellipsoids): min of f by a 20,000-direction Fibonacci grid and
/// nested 21 x 21 grids zoomed to 1e-14 rad, from the best grid points, from +-each body axis
/// and from +-the cross products of the two bodies' longest and shortest axes (the narrow
/// valleys of needles and discs), each zoom repeated until it no longer moves.
LongReference smooth_reference(const LongBody& a, const LongBody& b) {
  const auto f = [&](const LVec& v) {
    const LVec u = unit(v);
    return a.support(u) + b.support({-u[0], -u[1], -u[2]});
  };
  LongReference best{1e300L, {1, 0, 0}};
  std::vector<std::pair<Long, LVec>> grid;
  const int count = 20000;
  for (int i = 0; i < count; ++i) {
    const Long z = 1.0L - (2.0L * i + 1.0L) / count;
    const Long r = std::sqrt(1.0L - z * z);
    const Long phi = 2.399963229728653L * i;
    const LVec u = {r * std::cos(phi), r * std::sin(phi), z};
    grid.push_back({f(u), u});
  }
  std::partial_sort(grid.begin(), grid.begin() + 6, grid.end(),
                    [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<LVec> starts;
  for (int i = 0; i < 6; ++i) starts.push_back(grid[static_cast<std::size_t>(i)].second);
  const auto axes_of = [](const LongBody& body, std::vector<LVec>& out, LVec& longest, LVec& shortest) {
    if (body.kind != LongBody::Kind::ellipsoid) return false;
    int lo = 0, hi = 0;
    for (int i = 0; i < 3; ++i) {
      out.push_back(body.frame[static_cast<std::size_t>(i)]);
      const LVec& e = body.frame[static_cast<std::size_t>(i)];
      out.push_back({-e[0], -e[1], -e[2]});
      if (body.axes[static_cast<std::size_t>(i)] < body.axes[static_cast<std::size_t>(lo)]) lo = i;
      if (body.axes[static_cast<std::size_t>(i)] > body.axes[static_cast<std::size_t>(hi)]) hi = i;
    }
    longest = body.frame[static_cast<std::size_t>(hi)];
    shortest = body.frame[static_cast<std::size_t>(lo)];
    return true;
  };
  LVec la, sa, lb, sb;
  const bool ea = axes_of(a, starts, la, sa);
  const bool eb = axes_of(b, starts, lb, sb);
  if (ea && eb) {
    for (const LVec& c : {cross(la, lb), cross(sa, sb), cross(la, sb), cross(sa, lb)}) {
      if (norm(c) > 1e-9L) {
        const LVec u = unit(c);
        starts.push_back(u);
        starts.push_back({-u[0], -u[1], -u[2]});
      }
    }
  }
  for (const LVec& start : starts) {
    LVec u = unit(start);
    Long value = f(u);
    for (int round = 0; round < 6; ++round) {
      const Long before = value;
      for (Long w = 0.05L; w > 1e-14L; w *= 0.6L) {
        const LVec helper = std::abs(u[0]) < 0.57L ? LVec{1, 0, 0} : LVec{0, 1, 0};
        const LVec e1 = unit(cross(u, helper));
        const LVec e2 = cross(u, e1);
        LVec centre = u;
        for (int i = -10; i <= 10; ++i) {
          for (int j = -10; j <= 10; ++j) {
            const Long s = w * i / 10, t = w * j / 10;
            const LVec v = unit({centre[0] + s * e1[0] + t * e2[0], centre[1] + s * e1[1] + t * e2[1],
                                 centre[2] + s * e1[2] + t * e2[2]});
            const Long fv = f(v);
            if (fv < value) value = fv, u = v;
          }
        }
      }
      if (!(value < before)) break;
    }
    if (value < best.depth) best = {value, u};
  }
  return best;
}

template <class S>
constexpr bool is_polytope = std::is_same_v<S, ConvexPolyhedron>;

template <class A, class B>
LongReference reference(const A& a, const Pose& pa, const B& b, const Pose& pb) {
  const Vec3 origin = pa.position;
  const LongBody la = long_body(a, pa, origin), lb = long_body(b, pb, origin);
  if constexpr (is_polytope<A> && is_polytope<B>) {
    return polytope_reference(la, lb);
  } else if constexpr (std::is_same_v<A, Sphere> && is_polytope<B>) {
    return sphere_polytope_reference(la, lb);
  } else if constexpr (is_polytope<A> && std::is_same_v<B, Sphere>) {
    LongReference r = sphere_polytope_reference(lb, la);
    r.normal = {-r.normal[0], -r.normal[1], -r.normal[2]};
    return r;
  } else {
    return smooth_reference(la, lb);
  }
}

/// f at unit n in long double: equal to the reference depth when n is another minimiser (two
/// needles crossing at their centres have minima at n and -n of the same depth).
template <class A, class B>
Long value_at(const A& a, const Pose& pa, const B& b, const Pose& pb, const Vec3& n) {
  const Vec3 origin = pa.position;
  const LongBody la = long_body(a, pa, origin), lb = long_body(b, pb, origin);
  const LVec u = unit({n[0], n[1], n[2]});
  return la.support(u) + lb.support({-u[0], -u[1], -u[2]});
}

double size_of(const Sphere& s) { return s.radius(); }
double size_of(const Ellipsoid& e) { return e.semi_axes().maxCoeff(); }
double size_of(const ConvexPolyhedron& p) { return p.bounding_radius(); }

/// Worst errors of one pair type at one depth.
struct Cell {
  double depth_error = 0.0;     // |ours - reference| / pair size
  double normal_degrees = 0.0;  // angle to the reference normal
  double order_depth = 0.0;     // |depth(A, B) - depth(B, A)| / pair size
  double order_degrees = 0.0;   // angle between n(A, B) and -n(B, A)
  int ties = 0;                 // placements with a second minimiser of equal depth
};

constexpr std::array<double, 5> depths = {1e-9, 1e-6, 1e-2, 0.1, 0.5};

struct Tolerance {
  double depth;   // of the pair size r_A + r_B, at the origin
  double normal;  // degrees, at depths >= 1e-6 of the size
  bool exact_order;  // both orders give the same depth bits and the negated normal
};

/// Runs the matrix for one pair: `trials` random placements per depth and per offset from the
/// origin (0 and 1e6 sizes), B placed along a random direction by bisection on the path under
/// test, then checked against the reference. Depths are of `size` (default: the smaller body's
/// bounding radius or longest semi-axis). Returns the worst errors per depth.
template <class A, class B>
std::array<Cell, depths.size()> run_matrix(const char* name, const A& a, const B& b, const Tolerance& tolerance,
                                           Rng& rng, double size = 0.0, int trials = grainpack_test::sweep_samples(3)) {
  std::array<Cell, depths.size()> cells{};
  const double reach = a.bounding_radius() + b.bounding_radius();
  const double smaller = size > 0.0 ? size : std::min(size_of(a), size_of(b));
  for (const double far_off : {0.0, 1e6}) {
    for (std::size_t d = 0; d < depths.size(); ++d) {
      for (int trial = 0; trial < trials; ++trial) {
        Pose pa, pb;
        pa.position = Vec3(far_off, -0.5 * far_off, 0.25) * reach;
        const double target = depths[d] * smaller;
        Vec3 u;
        // Orientations and a direction along which the depth is reached (deep targets are not
        // reached by every pair of orientations: a disc edge-on to another).
        for (int attempt = 0; attempt < 200; ++attempt) {
          pa.orientation = random_orientation(rng);
          pb.orientation = random_orientation(rng);
          u = random_unit_vector(rng);
          pb.position = pa.position + 1e-3 * target * u;
          const Contact deepest = collide(a, pa, b, pb);
          if (deepest.status == ContactStatus::overlap && deepest.depth > 1.01 * target) break;
        }
        double lo = 0.0, hi = reach;
        for (int k = 0; k < 90; ++k) {
          const double middle = 0.5 * (lo + hi);
          pb.position = pa.position + middle * u;
          const Contact probe = collide(a, pa, b, pb);
          (probe.status == ContactStatus::overlap && probe.depth > target ? lo : hi) = middle;
        }
        pb.position = pa.position + lo * u;
        const Contact ours = collide(a, pa, b, pb);
        const Contact swapped = collide(b, pb, a, pa);
        const LongReference ref = reference(a, pa, b, pb);
        const double ref_depth = static_cast<double>(ref.depth);
        const Vec3 ref_normal(static_cast<double>(ref.normal[0]), static_cast<double>(ref.normal[1]),
                              static_cast<double>(ref.normal[2]));
        INFO(name << ": depth " << depths[d] << " of the size, offset " << far_off << ", trial " << trial
                  << ", reference " << ref_depth << ", ours " << ours.depth << ", swapped " << swapped.depth);
        REQUIRE(ours.status == ContactStatus::overlap);
        REQUIRE(swapped.status == ContactStatus::overlap);
        // The placement reached the depth it is meant to test.
        REQUIRE(std::abs(ours.depth - target) <= 1e-3 * target + 1e-15 * (1.0 + far_off) * reach);
        Cell& cell = cells[d];
        const double error = std::abs(ours.depth - ref_depth) / reach;
        cell.depth_error = std::max(cell.depth_error, error);
        const double angle = angle_degrees(ours.normal, ref_normal);
        cell.normal_degrees = std::max(cell.normal_degrees, angle);
        cell.order_depth = std::max(cell.order_depth, std::abs(ours.depth - swapped.depth) / reach);
        cell.order_degrees = std::max(cell.order_degrees, angle_degrees(ours.normal, Vec3(-swapped.normal)));
        // World coordinates 1e6 sizes out round to 1.1e-16 of their magnitude, so the pose the
        // paths see differs from the one the reference reads by up to 4e-16 of the offset.
        const double allowed = tolerance.depth + 4e-16 * far_off;
        CHECK(error <= allowed);
        CHECK(std::abs(swapped.depth - ours.depth) / reach <= allowed);
        if (tolerance.exact_order) {
          CHECK(swapped.depth == ours.depth);
          CHECK(swapped.normal == -ours.normal);
        }
        // A normal is defined to about (depth error / depth) rad: checked from 1e-6 of the size.
        // Where the angle is off, our normal must be another minimiser (same depth in long double).
        if (depths[d] >= 1e-6) {
          const double slack = far_off > 0.0 ? 4e-16 * far_off * reach / target * 57.3 : 0.0;
          if (!(angle <= tolerance.normal + slack)) {
            const double excess = static_cast<double>(value_at(a, pa, b, pb, ours.normal) - ref.depth) / reach;
            INFO("angle " << angle << " degrees, depth excess at our normal " << excess);
            CHECK(std::abs(excess) <= allowed);
            ++cell.ties;
          }
        }
      }
    }
  }
  if (std::getenv("GRAINPACK_PRINT_ACCURACY") != nullptr) {
    for (std::size_t d = 0; d < depths.size(); ++d) {
      std::printf("%-44s depth %-6g err %.1e  normal %.1e deg  order: depth %.1e, normal %.1e deg  ties %d\n",
                  name, depths[d], cells[d].depth_error, cells[d].normal_degrees, cells[d].order_depth,
                  cells[d].order_degrees, cells[d].ties);
    }
  }
  return cells;
}

ConvexPolyhedron box(double x, double y, double z) {
  std::vector<Vec3> corners;
  for (const double sx : {-x, x}) {
    for (const double sy : {-y, y}) {
      for (const double sz : {-z, z}) corners.emplace_back(sx, sy, sz);
    }
  }
  return ConvexPolyhedron::from_points(corners);
}

}  // namespace accuracy_matrix_tests

using namespace accuracy_matrix_tests;

TEST_CASE("accuracy matrix: sphere pairs against a long-double closed form", "[contact][accuracy]") {
  // Closed form in double: |d| rounds to 1.1e-16 of itself; 1e-15 of the size is that with room.
  Rng rng(1301);
  const Tolerance tolerance{1e-15, 1e-6, true};
  run_matrix("sphere-sphere", Sphere(0.5), Sphere(0.4), tolerance, rng);
  run_matrix("sphere-sphere 1000:1", Sphere(0.5), Sphere(5e-4), tolerance, rng);
}

TEST_CASE("accuracy matrix: sphere against polytopes, needles and discs", "[contact][accuracy]") {
  // GJK distance stops at 1e-12 of the pair size (narrowphase.hpp: sphere_convex): the depth
  // is the radius minus that distance. Swapped orders call the same code, so the same bits.
  Rng rng(1302);
  const Tolerance tolerance{1e-11, 1e-4, true};
  run_matrix("sphere-cube", Sphere(0.4), make_polyhedron(PolyhedronKind::hexahedron_1), tolerance, rng);
  run_matrix("sphere-octahedron", Sphere(0.3), make_polyhedron(PolyhedronKind::octahedron_1), tolerance, rng);
  run_matrix("sphere-needle box 1 : 1e-3 : 1e-3", Sphere(0.3), box(0.5, 5e-4, 5e-4), tolerance, rng);
  run_matrix("sphere-disc box 1 : 1 : 1e-4", Sphere(0.3), box(0.5, 0.5, 5e-5), tolerance, rng);
  run_matrix("sphere-cube 1000:1, small sphere", Sphere(5e-4), make_polyhedron(PolyhedronKind::hexahedron_1), tolerance,
             rng);
  run_matrix("sphere-tetrahedron 1000:1, small polytope", Sphere(0.5),
             make_polyhedron(PolyhedronKind::tetrahedron, 1e-3), tolerance, rng);
}

TEST_CASE("accuracy matrix: polytope pairs, needles and discs", "[contact][accuracy]") {
  // Separating axes: exact up to rounding of the posed vertices (1e-16 of the size per
  // operation). The two orders run in different body frames, so they agree to rounding, not
  // to the bit.
  Rng rng(1303);
  const Tolerance tolerance{1e-13, 1e-6, false};
  run_matrix("cube-octahedron", make_polyhedron(PolyhedronKind::hexahedron_1),
             make_polyhedron(PolyhedronKind::octahedron_1), tolerance, rng);
  run_matrix("tetrahedron-heptahedron II", make_polyhedron(PolyhedronKind::tetrahedron),
             make_polyhedron(PolyhedronKind::heptahedron_2), tolerance, rng);
  run_matrix("needle box-cube", box(0.5, 5e-4, 5e-4), make_polyhedron(PolyhedronKind::hexahedron_1), tolerance, rng);
  run_matrix("disc box-tetrahedron", box(0.5, 0.5, 5e-5), make_polyhedron(PolyhedronKind::tetrahedron), tolerance,
             rng);
  run_matrix("cube-octahedron 1000:1", make_polyhedron(PolyhedronKind::hexahedron_1),
             make_polyhedron(PolyhedronKind::octahedron_1, 1e-3), tolerance, rng);
}

TEST_CASE("accuracy matrix: sphere-ellipsoid and ellipsoid pairs, needles and discs", "[contact][accuracy]") {
  // Newton on the support function, certified or multi-start (ellipsoid_pair.hpp), against a
  // derivative-free long-double search. Both orders evaluate the pair in one canonical order,
  // so the same bits.
  Rng rng(1304);
  const Tolerance tolerance{1e-12, 1e-5, true};
  run_matrix("sphere-ellipsoid 1 : 0.75 : 0.5", Sphere(0.4), Ellipsoid(0.5, 0.375, 0.25), tolerance, rng);
  run_matrix("sphere-needle 1 : 1e-3 : 1e-3", Sphere(0.4), Ellipsoid(0.5, 5e-4, 5e-4), tolerance, rng);
  run_matrix("sphere-disc 1 : 0.9 : 1e-4", Sphere(0.4), Ellipsoid(0.5, 0.45, 5e-5), tolerance, rng);
  run_matrix("sphere-ellipsoid 1000:1, small sphere", Sphere(5e-4), Ellipsoid(0.5, 0.375, 0.25), tolerance, rng);
  run_matrix("ellipsoid pair 1 : 0.5 : 0.3", Ellipsoid(0.5, 0.25, 0.15), Ellipsoid(0.4, 0.3, 0.2), tolerance, rng);
  // Crossed needles overlap no deeper than their thickness, a needle in a disc no deeper than
  // the disc's: their depths are of that size.
  run_matrix("needle pair 1 : 1e-3 : 1e-3", Ellipsoid(0.5, 5e-4, 5e-4), Ellipsoid(0.5, 5e-4, 5e-4), tolerance, rng,
             1e-3);
  run_matrix("disc pair 1 : 0.9 : 1e-4", Ellipsoid(0.5, 0.45, 5e-5), Ellipsoid(0.4, 0.36, 4e-5), tolerance, rng);
  run_matrix("needle-disc", Ellipsoid(0.5, 5e-4, 5e-4), Ellipsoid(0.5, 0.45, 5e-5), tolerance, rng, 1e-4);
  run_matrix("ellipsoid pair 1000:1", Ellipsoid(0.5, 0.25, 0.15), Ellipsoid(5e-4, 4e-4, 3e-4), tolerance, rng);
}
