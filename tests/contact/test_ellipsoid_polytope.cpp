// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "contact/contact_shapes.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"

using namespace grainpack;
using namespace grainpack::testing;

namespace ellipsoid_polytope_tests {

using Long = long double;

/// f(u) = h_E(u) + h_P(-u) - (p_P - p_E) . u in long double: the depth along u (u from E to P).
struct LongOverlap {
  Long axes[3];
  Long frame[3][3];     // E's body axes as rows: (R_E' u)_i = frame[i] . u
  std::vector<std::array<Long, 3>> vertices;  // P's vertices relative to E's centre

  LongOverlap(const Ellipsoid& e, const Pose& pe, const ConvexPolyhedron& p, const Pose& pp) {
    const Mat3 re = pe.orientation.toRotationMatrix(), rp = pp.orientation.toRotationMatrix();
    for (int i = 0; i < 3; ++i) {
      axes[i] = e.semi_axes()[i];
      for (int j = 0; j < 3; ++j) frame[i][j] = re(j, i);
    }
    for (const Vec3& v : p.vertices()) {
      std::array<Long, 3> w;
      for (int i = 0; i < 3; ++i) {
        w[static_cast<std::size_t>(i)] = static_cast<Long>(pp.position[i]) - static_cast<Long>(pe.position[i]) +
                                         static_cast<Long>(rp(i, 0)) * v[0] + static_cast<Long>(rp(i, 1)) * v[1] +
                                         static_cast<Long>(rp(i, 2)) * v[2];
      }
      vertices.push_back(w);
    }
  }
  Long operator()(Long x, Long y, Long z) const {
    const Long length = std::sqrt(x * x + y * y + z * z);
    x /= length, y /= length, z /= length;
    Long extent = 0.0L;
    for (int i = 0; i < 3; ++i) {
      const Long c = (frame[i][0] * x + frame[i][1] * y + frame[i][2] * z) * axes[i];
      extent += c * c;
    }
    Long lowest = 1e300L;
    for (const auto& w : vertices) lowest = std::min(lowest, w[0] * x + w[1] * y + w[2] * z);
    return std::sqrt(extent) - lowest;
  }
};

/// Independent ground truth, min over unit u of f in long double: f is smooth inside the cones
/// of P's vertices and creased on the arcs of its edges, so the search samples both: a Fibonacci
/// grid of 20,000 directions zoomed in by nested 21 x 21 grids down to 1e-13 rad, plus every
/// edge arc (400 samples, then zoomed in 1D to 1e-16 rad) and every face normal.
Long reference_depth(const Ellipsoid& e, const Pose& pe, const ConvexPolyhedron& p, const Pose& pp) {
  const LongOverlap f(e, pe, p, pp);
  Long best = 1e300L;
  Long bu[3] = {1, 0, 0};
  const auto take = [&](Long x, Long y, Long z) {
    const Long value = f(x, y, z);
    if (value < best) {
      const Long length = std::sqrt(x * x + y * y + z * z);
      best = value, bu[0] = x / length, bu[1] = y / length, bu[2] = z / length;
    }
  };
  const int grid = 20000;
  for (int i = 0; i < grid; ++i) {
    const Long z = 1.0L - (2.0L * i + 1.0L) / grid;
    const Long r = std::sqrt(1.0L - z * z);
    const Long phi = 2.399963229728653L * i;
    take(r * std::cos(phi), r * std::sin(phi), z);
  }
  // Zoomed from the best grid direction and from each +-axis of E (a thin E's support function
  // has a narrow valley around its short axes, which the grid can miss).
  const auto zoom = [&](Long x, Long y, Long z) {
    const Long saved = best;
    const Long saved_u[3] = {bu[0], bu[1], bu[2]};
    best = f(x, y, z);
    const Long length = std::sqrt(x * x + y * y + z * z);
    bu[0] = x / length, bu[1] = y / length, bu[2] = z / length;
    for (Long w = 0.05L; w > 1e-13L; w *= 0.6L) {
      const Long u[3] = {bu[0], bu[1], bu[2]};
      const Long h[3] = {std::abs(u[0]) < 0.57L ? 1.0L : 0.0L, std::abs(u[0]) < 0.57L ? 0.0L : 1.0L, 0.0L};
      Long e1[3] = {u[1] * h[2] - u[2] * h[1], u[2] * h[0] - u[0] * h[2], u[0] * h[1] - u[1] * h[0]};
      const Long n1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
      for (Long& c : e1) c /= n1;
      const Long e2[3] = {u[1] * e1[2] - u[2] * e1[1], u[2] * e1[0] - u[0] * e1[2], u[0] * e1[1] - u[1] * e1[0]};
      for (int i = -10; i <= 10; ++i) {
        for (int j = -10; j <= 10; ++j) {
          const Long s = w * i / 10, t = w * j / 10;
          take(u[0] + s * e1[0] + t * e2[0], u[1] + s * e1[1] + t * e2[1], u[2] + s * e1[2] + t * e2[2]);
        }
      }
    }
    if (!(best < saved)) best = saved, bu[0] = saved_u[0], bu[1] = saved_u[1], bu[2] = saved_u[2];
  };
  zoom(bu[0], bu[1], bu[2]);
  const Mat3 re = pe.orientation.toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    for (const double sign : {1.0, -1.0}) zoom(sign * re(0, i), sign * re(1, i), sign * re(2, i));
  }
  const Mat3 rp = pp.orientation.toRotationMatrix();
  for (const Vec3& m : p.face_normals()) {
    const Vec3 u = -(rp * m);
    take(u.x(), u.y(), u.z());
  }
  for (std::size_t k = 0; k < p.edges().size(); ++k) {
    const Vec3 a = -(rp * p.face_normals()[static_cast<std::size_t>(p.edge_faces()[k][0])]);
    const Vec3 b = -(rp * p.face_normals()[static_cast<std::size_t>(p.edge_faces()[k][1])]);
    Vec3 perpendicular = b - a.dot(b) * a;
    if (perpendicular.norm() < 1e-14) continue;
    perpendicular.normalize();
    const Long arc = std::acos(std::clamp(static_cast<Long>(a.dot(b)), -1.0L, 1.0L));
    const auto at = [&](Long theta) {
      return f(std::cos(theta) * a.x() + std::sin(theta) * perpendicular.x(),
               std::cos(theta) * a.y() + std::sin(theta) * perpendicular.y(),
               std::cos(theta) * a.z() + std::sin(theta) * perpendicular.z());
    };
    Long best_theta = 0.0L, best_value = 1e300L;
    for (int i = 0; i <= 400; ++i) {
      const Long theta = arc * i / 400;
      const Long value = at(theta);
      if (value < best_value) best_value = value, best_theta = theta;
    }
    for (Long w = arc / 400; w > 1e-16L; w *= 0.5L) {
      for (int i = -8; i <= 8; ++i) {
        const Long theta = std::clamp(best_theta + w * i / 8, 0.0L, arc);
        const Long value = at(theta);
        if (value < best_value) best_value = value, best_theta = theta;
      }
    }
    best = std::min(best, best_value);
  }
  return best;
}

struct Case {
  const char* name;
  Ellipsoid ellipsoid;
  ConvexPolyhedron polytope;
};

/// Places P at pe.position + t u with the depth `target` by bisection on t in [0, reach] (on
/// the path under test; the checks compare with the reference).
void place_at_depth(const Ellipsoid& e, const Pose& pe, const ConvexPolyhedron& p, Pose& pp, const Vec3& u,
                    double target, double reach) {
  double lo = 0.0, hi = reach;
  for (int k = 0; k < 80; ++k) {
    const double middle = 0.5 * (lo + hi);
    pp.position = pe.position + middle * u;
    const Contact probe = collide(e, pe, p, pp);
    (probe.status == ContactStatus::overlap && probe.depth > target ? lo : hi) = middle;
  }
  pp.position = pe.position + lo * u;
}

TEST_CASE("collide: ellipsoid against polytope is exact at every depth, in both orders", "[contact]") {
  // Reference: reference_depth above (long double). Tolerance 1e-9 of the pair size r_E + r_P,
  // the accuracy the exact path promises (measured worst: 5e-16); both argument orders give the
  // same depth and opposite normals (the computation runs in E's frame either way).
  Rng rng(20150692);
  std::vector<Case> cases = {
      {"1 : 0.75 : 0.5 against a cube", Ellipsoid(0.5, 0.375, 0.25), make_polyhedron(PolyhedronKind::hexahedron_1, 0.8)},
      {"needle 1 : 1e-3 : 1e-3 against an octahedron", Ellipsoid(0.5, 5e-4, 5e-4),
       make_polyhedron(PolyhedronKind::octahedron_1, 0.8)},
      {"disc 1 : 0.9 : 1e-4 against a tetrahedron", Ellipsoid(0.5, 0.45, 5e-5),
       make_polyhedron(PolyhedronKind::tetrahedron, 0.9)},
      {"disc 1 : 1 : 1e-9 (a spheroid) against heptahedron II", Ellipsoid(0.5, 0.5, 5e-10),
       make_polyhedron(PolyhedronKind::heptahedron_2, 0.7)},
      {"1 : 0.6 : 0.3 against a random octahedron", Ellipsoid(0.4, 0.24, 0.12), random_octahedron(rng, 1.0)},
      {"size ratio 1000 : 1, small ellipsoid", Ellipsoid(5e-4, 4e-4, 3e-4),
       make_polyhedron(PolyhedronKind::pentahedron_2, 0.8)},
      {"size ratio 1000 : 1, small polytope", Ellipsoid(0.5, 0.4, 0.3),
       make_polyhedron(PolyhedronKind::hexahedron_2, 8e-4)},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const double reach = c.ellipsoid.bounding_radius() + c.polytope.bounding_radius();
    const double smaller = std::min(c.ellipsoid.bounding_radius(), c.polytope.bounding_radius());
    for (const double far_off : {0.0, 1e6}) {
      for (const double relative_depth : {1e-9, 1e-6, 1e-2, 0.1, 0.5}) {
        for (int trial = 0; trial < 3; ++trial) {
          Pose pe, pp;
          pe.position = Vec3(far_off, -0.5 * far_off, 0.25);
          pe.orientation = random_orientation(rng);
          pp.orientation = random_orientation(rng);
          const Vec3 u = random_unit_vector(rng);
          place_at_depth(c.ellipsoid, pe, c.polytope, pp, u, relative_depth * smaller, reach);
          const Contact contact = collide(c.ellipsoid, pe, c.polytope, pp);
          const Contact swapped = collide(c.polytope, pp, c.ellipsoid, pe);
          const double reference = static_cast<double>(reference_depth(c.ellipsoid, pe, c.polytope, pp));
          INFO("relative depth " << relative_depth << ", offset " << far_off << ", trial " << trial << ", reference " << reference << ", ours " << contact.depth);
          // World coordinates of 1e6 round to 1e-10: that much of the pose is lost before any
          // contact code runs.
          const double tolerance = 1e-9 * reach + 4e-16 * far_off;
          REQUIRE(contact.status == ContactStatus::overlap);
          CHECK(std::abs(contact.depth - reference) <= tolerance);
          REQUIRE(swapped.status == ContactStatus::overlap);
          CHECK(swapped.depth == contact.depth);
          CHECK(swapped.normal == -contact.normal);
        }
      }
    }
    // A gap of 1e-9 of the size along a random direction: separated in both orders.
    for (int trial = 0; trial < 4; ++trial) {
      Pose pe, pp;
      pe.orientation = random_orientation(rng);
      pp.orientation = random_orientation(rng);
      const Vec3 u = random_unit_vector(rng);
      double lo = 0.0, hi = reach;
      for (int k = 0; k < 80; ++k) {
        const double middle = 0.5 * (lo + hi);
        pp.position = middle * u;
        (collide(c.ellipsoid, pe, c.polytope, pp).status == ContactStatus::overlap ? lo : hi) = middle;
      }
      pp.position = (hi + 1e-9 * reach) * u;
      CHECK(reference_depth(c.ellipsoid, pe, c.polytope, pp) < 0.0L);
      CHECK(collide(c.ellipsoid, pe, c.polytope, pp).status == ContactStatus::separated);
      CHECK(collide(c.polytope, pp, c.ellipsoid, pe).status == ContactStatus::separated);
    }
  }
}

TEST_CASE("collide: ellipsoid against polytope, random poses from deep to apart", "[contact]") {
  // 270 random placements within the pair's reach over flat, needle and ordinary ellipsoids and
  // the nine Table 2 solids; reference and tolerance as above.
  Rng rng(7);
  for (int trial = 0; trial < 270; ++trial) {
    const double b = uniform(rng, 0.1, 1.0), c = b * uniform(rng, 0.1, 1.0);
    const Ellipsoid e = trial % 5 == 3 ? Ellipsoid(0.5, 5e-4, 5e-4)
                        : trial % 5 == 4 ? Ellipsoid(0.5, 0.45, 5e-5)
                                         : Ellipsoid(0.5, 0.5 * b, 0.5 * c);
    const ConvexPolyhedron p = make_polyhedron(all_polyhedron_kinds[static_cast<std::size_t>(trial % 9)], 0.6);
    Pose pe, pp;
    pe.orientation = random_orientation(rng);
    pp.orientation = random_orientation(rng);
    const double reach = e.bounding_radius() + p.bounding_radius();
    pp.position = random_unit_vector(rng) * (reach * uniform01(rng));
    const Contact contact = collide(e, pe, p, pp);
    const Long reference = reference_depth(e, pe, p, pp);
    INFO("trial " << trial << ", reference " << static_cast<double>(reference) << ", ours " << contact.depth);
    if (reference > 1e-12L * reach) {
      REQUIRE(contact.status == ContactStatus::overlap);
      CHECK(std::abs(contact.depth - static_cast<double>(reference)) <= 1e-9 * reach);
    } else if (reference < -1e-12L * reach) {
      CHECK(contact.status == ContactStatus::separated);
    }
  }
}

TEST_CASE("collide: ellipsoid against a polytope beyond the separating-axis limits", "[contact]") {
  // A scanned grain's hull (150 points on a rough sphere, far more than 64 vertices and faces)
  // goes to the certified GJK/EPA. Reference as above; tolerance 1e-9 of the pair size (the
  // certified path promises 1e-10 when it answers overlap). Both orders compute with the
  // ellipsoid first, so they agree bit for bit. libccd's EPA, the path before, was 1.8e-3 off on
  // a fuzzed pair at size ratio 1e93 : 1 (tests/fuzz/corpus/narrowphase/).
  Rng rng(150);
  std::vector<Vec3> points;
  for (int k = 0; k < 150; ++k) points.push_back(random_unit_vector(rng) * uniform(rng, 0.35, 0.45));
  const ConvexPolyhedron grain = ConvexPolyhedron::from_points(points);
  REQUIRE_FALSE(detail::sat_fits(grain));
  for (const Ellipsoid& e : {Ellipsoid(0.5, 0.3, 0.2), Ellipsoid(0.5, 5e-3, 5e-3), Ellipsoid(0.05, 0.04, 0.03)}) {
    const double reach = e.bounding_radius() + grain.bounding_radius();
    const double smaller = std::min(e.bounding_radius(), grain.bounding_radius());
    for (const double relative_depth : {1e-6, 1e-2, 0.1, 0.5}) {
      Pose pe, pg;
      pe.orientation = random_orientation(rng);
      pg.orientation = random_orientation(rng);
      const Vec3 u = random_unit_vector(rng);
      place_at_depth(e, pe, grain, pg, u, relative_depth * smaller, reach);
      const Contact contact = collide(e, pe, grain, pg);
      const Contact swapped = collide(grain, pg, e, pe);
      const double reference = static_cast<double>(reference_depth(e, pe, grain, pg));
      INFO("semi-axes " << e.semi_axes().transpose() << ", relative depth " << relative_depth << ", reference "
                        << reference << ", ours " << contact.depth);
      REQUIRE(contact.status == ContactStatus::overlap);
      CHECK(std::abs(contact.depth - reference) <= 1e-9 * reach);
      CHECK(swapped.status == contact.status);
      CHECK(swapped.depth == contact.depth);
      CHECK(swapped.normal == -contact.normal);
    }
  }
}

TEST_CASE("collide: gravel against crushed rock that libccd failed on is resolved exactly", "[contact]") {
  // The pair of a mixed pour (Table 2 polyhedra with gravel ellipsoids, step 1834) that libccd
  // answered "failed" with its 11.7 mm bound as the depth; the World applied it and blew up.
  const double h = 0x1.f3a1b52b62ea2p-9, tiny = 0x1.f3a1b52b62ea6p-66;
  const std::vector<Vec3> corners = {Vec3(0, -h, 0), Vec3(0, h, 0),     Vec3(0, tiny, -h),
                                     Vec3(h, tiny, 0), Vec3(-h, tiny, 0), Vec3(0, tiny, h)};
  const ConvexPolyhedron rock = ConvexPolyhedron::from_points(corners);
  const Ellipsoid gravel(0x1.00dc4f8a5b095p-8, 0x1.beb5299566dafp-9, 0x1.76d2415df5cc4p-9);
  Pose pr, pg;
  pr.position = Vec3(0x1.c9d7c78cb5a2cp-6, 0x1.dd405dd87f84fp-5, 0x1.d8719044b79ap-8);
  pr.orientation = Eigen::Quaterniond(0x1.7b0bd9fce985fp-1, 0x1.546cb7210b7afp-1, -0x1.72700ba499362p-5,
                                      0x1.6996dd3698a49p-4);
  pg.position = Vec3(0x1.fdb09e4f1bc5ep-6, 0x1.f5f9b52ccf96bp-5, 0x1.963dc831073bbp-9);
  pg.orientation = Eigen::Quaterniond(0x1.d280d0665c709p-3, 0x1.314afae53355p-1, -0x1.7a0ba64aae37bp-1,
                                      -0x1.bdc8f9b8dad89p-3);
  const Contact contact = collide(rock, pr, gravel, pg);
  const Long reference = reference_depth(gravel, pg, rock, pr);
  const double reach = rock.bounding_radius() + gravel.bounding_radius();
  CHECK(contact.status != ContactStatus::failed);
  if (reference > 0.0L) {
    REQUIRE(contact.status == ContactStatus::overlap);
    CHECK(std::abs(contact.depth - static_cast<double>(reference)) <= 1e-9 * reach);
  } else {
    CHECK(contact.status == ContactStatus::separated);
  }
  // libccd on the same pair (the path it replaces): the old answer, kept as the record of why.
  NarrowphaseSettings forced;
  forced.method = NarrowphaseMethod::gjk_epa;
  CHECK(collide(rock, pr, gravel, pg, forced).status == ContactStatus::failed);
}

TEST_CASE("collide: concentric, aligned ellipsoid and polytope find the minimum on an axis", "[contact]") {
  // P's vertices on E's axes and principal planes make terms of the point-ellipsoid equation
  // vanish; the minimum may then sit on E's shortest axis (a fuzzed disc in an octahedron: the
  // depth was 0.0625586 against 0.0625305 along that axis). Reference and tolerance as above.
  const std::vector<Ellipsoid> ellipsoids = {Ellipsoid(0.0625, 3.0517578125e-05, 0.038116455078125),
                                             Ellipsoid(0.5, 0.45, 5e-5), Ellipsoid(0.5, 5e-4, 5e-4),
                                             Ellipsoid(0.5, 0.375, 0.25)};
  const std::vector<ConvexPolyhedron> polytopes = {
      octahedron_from_semi_axes(0.0625, 0.0625, 0.0625), octahedron_from_semi_axes(0.6, 0.4, 0.3),
      ConvexPolyhedron::from_points(std::vector<Vec3>{Vec3(-0.3, -0.3, -0.3), Vec3(0.3, -0.3, -0.3),
                                                      Vec3(-0.3, 0.3, -0.3), Vec3(0.3, 0.3, -0.3),
                                                      Vec3(-0.3, -0.3, 0.3), Vec3(0.3, -0.3, 0.3),
                                                      Vec3(-0.3, 0.3, 0.3), Vec3(0.3, 0.3, 0.3)})};
  // Identity, the cyclic turn x -> y -> z, and a quarter turn about z.
  const std::vector<Eigen::Quaterniond> turns = {Eigen::Quaterniond::Identity(),
                                                 Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5),
                                                 Eigen::Quaterniond(std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5))};
  for (std::size_t i = 0; i < ellipsoids.size(); ++i) {
    for (std::size_t j = 0; j < polytopes.size(); ++j) {
      for (std::size_t k = 0; k < turns.size(); ++k) {
        const Ellipsoid& e = ellipsoids[i];
        const ConvexPolyhedron& p = polytopes[j];
        Pose pe, pp;
        pe.position = Vec3(1, 1, 1);
        pe.orientation = turns[1];
        pp.position = pe.position;
        pp.orientation = turns[k];
        const double reach = e.bounding_radius() + p.bounding_radius();
        const Contact contact = collide(e, pe, p, pp);
        const double reference = static_cast<double>(reference_depth(e, pe, p, pp));
        INFO("ellipsoid " << i << ", polytope " << j << ", turn " << k << ", reference " << reference
                          << ", ours " << contact.depth);
        REQUIRE(contact.status == ContactStatus::overlap);
        CHECK(std::abs(contact.depth - reference) <= 1e-9 * reach);
      }
    }
  }
}

}  // namespace ellipsoid_polytope_tests
