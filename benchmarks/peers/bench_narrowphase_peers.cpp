// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Measures other libraries' narrowphase next to grainpack's: time per query (ns, averaged over
// 256 pairs) and depth and normal error, per shape pair and state, for
// - "grainpack_exact": collide() with its default settings (the exact paths);
// - "fcl_libccd_<tol>", "fcl_indep_<tol>": FCL 0.7 fcl::collide with enable_contact = true,
//   num_max_contacts = 1, gjk_solver_type GST_LIBCCD or GST_INDEP and gjk_tolerance <tol>
//   (1e-6 is FCL's default), on fcl::Sphere, fcl::Ellipsoid and fcl::Convex (the polyhedron's
//   vertices and faces);
// - "bullet_epa", "bullet_minkowski": Bullet 3.24 in double precision (Debian's -float64
//   libraries), btGjkPairDetector with btGjkEpaPenetrationDepthSolver (what
//   btDefaultCollisionConfiguration uses) or btMinkowskiPenetrationDepthSolver, on
//   btSphereShape and zero-margin btConvexHullShape. Bullet has no ellipsoid (a scaled
//   btMultiSphereShape is not one), so ellipsoids are a btConvexInternalShape whose support
//   function is grainpack's Ellipsoid::support: Bullet's GJK/EPA on the exact surface.
// Built with -DGRAINPACK_BENCH_PEERS=ON only (needs libfcl-dev and libbullet-dev).
//
// Pairs and counters from narrowphase_pairs.hpp, shared with bench_narrowphase so that the two
// programs measure the same pairs: identical bodies of volume-equivalent diameter 1, random
// orientations, B placed along a random direction so that the true depth is 0.01 ("touch"),
// 0.1 ("overlap"), or the true gap is 0.1 ("separated"). Ground truth: grainpack's exact paths
// (closed form for spheres, separating axes for polytopes, Newton for ellipsoids; checked
// against independent references in tests/contact), GJK distance for gaps.
// Counters: err_max / err_med = relative depth error, ang_max = normal error (degrees),
// wrong = fraction with wrong status (overlap vs not) or failed.

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btConvexInternalShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btMinkowskiPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "../narrowphase_pairs.hpp"

static_assert(sizeof(btScalar) == sizeof(double), "link Bullet's double-precision (-float64) build");

using namespace grainpack;
using namespace grainpack_bench;

namespace {

// FCL geometry, built once per shape.

std::shared_ptr<fcl::CollisionGeometryd> fcl_geometry(const Sphere& s) {
  return std::make_shared<fcl::Sphered>(s.radius());
}

std::shared_ptr<fcl::CollisionGeometryd> fcl_geometry(const Ellipsoid& e) {
  return std::make_shared<fcl::Ellipsoidd>(e.semi_axes());
}

std::shared_ptr<fcl::CollisionGeometryd> fcl_geometry(const ConvexPolyhedron& p) {
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(p.vertices().begin(), p.vertices().end());
  auto faces = std::make_shared<std::vector<int>>();  // per face: count, then indices (CCW)
  for (const std::vector<int>& face : p.faces()) {
    faces->push_back(static_cast<int>(face.size()));
    faces->insert(faces->end(), face.begin(), face.end());
  }
  auto convex = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(p.faces().size()), faces, true);
  convex->computeLocalAABB();
  return convex;
}

fcl::Transform3d fcl_transform(const Pose& pose) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = pose.orientation.toRotationMatrix();
  t.translation() = pose.position;
  return t;
}

// Bullet shapes, built once per shape; margins are zero so the shapes are the exact bodies.

/// An ellipsoid for Bullet's GJK/EPA: the exact support function, zero margin.
class BulletEllipsoid final : public btConvexInternalShape {
 public:
  explicit BulletEllipsoid(const Ellipsoid& e) : ellipsoid_(e) {
    m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
    setMargin(0.0);
  }
  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& d) const override {
    const Vec3 p = ellipsoid_.support(Vec3(d.x(), d.y(), d.z()));
    return {p.x(), p.y(), p.z()};
  }
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* d, btVector3* out, int n) const override {
    for (int i = 0; i < n; ++i) out[i] = localGetSupportingVertexWithoutMargin(d[i]);
  }
  void calculateLocalInertia(btScalar, btVector3& inertia) const override { inertia.setZero(); }  // unused
  const char* getName() const override { return "grainpack::Ellipsoid"; }

 private:
  Ellipsoid ellipsoid_;
};

std::shared_ptr<btConvexShape> bullet_shape(const Sphere& s) { return std::make_shared<btSphereShape>(s.radius()); }

std::shared_ptr<btConvexShape> bullet_shape(const Ellipsoid& e) { return std::make_shared<BulletEllipsoid>(e); }

std::shared_ptr<btConvexShape> bullet_shape(const ConvexPolyhedron& p) {
  auto hull = std::make_shared<btConvexHullShape>();
  for (const Vec3& v : p.vertices()) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
  hull->recalcLocalAabb();
  hull->setMargin(0.0);
  return hull;
}

btTransform bullet_transform(const Pose& pose) {
  const Eigen::Quaterniond& q = pose.orientation;
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()),
                     btVector3(pose.position.x(), pose.position.y(), pose.position.z()));
}

// The methods compared.

enum class Method { grainpack_exact, fcl_libccd_1e6, fcl_libccd_1e12, fcl_indep_1e6, fcl_indep_1e12, bullet_epa, bullet_minkowski };
constexpr int method_count = 7;
const char* method_name[] = {"grainpack_exact", "fcl_libccd_1e-6", "fcl_libccd_1e-12", "fcl_indep_1e-6",
                             "fcl_indep_1e-12", "bullet_epa", "bullet_minkowski"};

/// A pair in every library's own input format, converted before timing.
struct PeerPair {
  PosedPair truth;
  fcl::Transform3d fcl_a, fcl_b;
  btTransform bullet_a, bullet_b;
};

template <Shape S>
struct Bodies {
  S shape;
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  std::shared_ptr<btConvexShape> bullet;
};

Contact run_fcl(const fcl::CollisionGeometryd& g, const PeerPair& p, fcl::GJKSolverType solver, double tolerance) {
  fcl::CollisionRequestd request(1, true);
  request.gjk_solver_type = solver;
  request.gjk_tolerance = tolerance;
  fcl::CollisionResultd result;
  fcl::collide(&g, p.fcl_a, &g, p.fcl_b, request, result);
  Contact c;
  if (result.isCollision()) {
    const fcl::Contactd& k = result.getContact(0);
    c.status = ContactStatus::overlap;
    c.depth = k.penetration_depth;
    c.normal = k.normal;  // from o1 to o2, as ours
  }
  return c;
}

Contact run_bullet(const btConvexShape& s, const PeerPair& p, btConvexPenetrationDepthSolver& depth_solver) {
  btVoronoiSimplexSolver simplex;
  btGjkPairDetector detector(&s, &s, &simplex, &depth_solver);
  btDiscreteCollisionDetectorInterface::ClosestPointInput input;
  input.m_transformA = p.bullet_a;
  input.m_transformB = p.bullet_b;
  btPointCollector out;
  detector.getClosestPoints(input, out, nullptr);
  Contact c;
  if (out.m_hasResult && out.m_distance < 0.0) {
    c.status = ContactStatus::overlap;
    c.depth = -out.m_distance;
    const btVector3& n = out.m_normalOnBInWorld;  // points from B towards A
    c.normal = -Vec3(n.x(), n.y(), n.z());
  }
  return c;
}

template <Shape S>
Contact run(Method m, const Bodies<S>& bodies, const PeerPair& p) {
  static btGjkEpaPenetrationDepthSolver epa;  // stateless
  static btMinkowskiPenetrationDepthSolver minkowski;
  switch (m) {
    case Method::grainpack_exact: return collide(bodies.shape, p.truth.a, bodies.shape, p.truth.b);
    case Method::fcl_libccd_1e6: return run_fcl(*bodies.fcl, p, fcl::GST_LIBCCD, 1e-6);
    case Method::fcl_libccd_1e12: return run_fcl(*bodies.fcl, p, fcl::GST_LIBCCD, 1e-12);
    case Method::fcl_indep_1e6: return run_fcl(*bodies.fcl, p, fcl::GST_INDEP, 1e-6);
    case Method::fcl_indep_1e12: return run_fcl(*bodies.fcl, p, fcl::GST_INDEP, 1e-12);
    case Method::bullet_epa: return run_bullet(*bodies.bullet, p, epa);
    case Method::bullet_minkowski: return run_bullet(*bodies.bullet, p, minkowski);
  }
  return {};
}

template <Shape S>
void register_shape(const std::string& name, const S& shape) {
  const auto bodies = std::make_shared<const Bodies<S>>(Bodies<S>{shape, fcl_geometry(shape), bullet_shape(shape)});
  for (int state = 0; state < state_count; ++state) {
    auto pairs = std::make_shared<std::vector<PeerPair>>();
    for (const PosedPair& p : make_pairs(shape, state)) {
      pairs->push_back({p, fcl_transform(p.a), fcl_transform(p.b), bullet_transform(p.a), bullet_transform(p.b)});
    }
    for (int mi = 0; mi < method_count; ++mi) {
      const Method m = static_cast<Method>(mi);
      const std::string label = name + "/" + state_name[state] + "/" + method_name[mi];
      benchmark::RegisterBenchmark(label.c_str(), [bodies, pairs, m](benchmark::State& st) {
        Accuracy accuracy;
        for (const PeerPair& p : *pairs) accuracy.add(run(m, *bodies, p), p.truth);
        std::size_t i = 0;
        for (auto _ : st) {
          benchmark::DoNotOptimize(run(m, *bodies, (*pairs)[i]));
          i = (i + 1) % pairs->size();
        }
        accuracy.set_counters(st);
      })->Unit(benchmark::kNanosecond)->MinTime(0.05);
    }
  }
}

const int registered = [] {
  register_shape("sphere", Sphere(0.5));
  register_shape("tetrahedron", equivalent(make_polyhedron(PolyhedronKind::tetrahedron)));
  register_shape("cube", equivalent(make_polyhedron(PolyhedronKind::hexahedron_1)));
  register_shape("octahedron", equivalent(make_polyhedron(PolyhedronKind::octahedron_1)));
  register_shape("ellipsoid", equivalent_ellipsoid(0.75, 0.5));  // bench_narrowphase.cpp's
  register_shape("ellipsoid_1_0.6_0.3", equivalent_ellipsoid(0.6, 0.3));
  return 0;
}();

}  // namespace
