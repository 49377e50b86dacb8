// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Measures the narrowphase: time per collide() query (ns, averaged over 256 pairs) and its depth
// and normal error, per shape pair and state, for the exact paths ("exact"), libccd GJK/EPA at
// three tolerances (epa_tolerance x L^2), libccd MPR, and raw libccd GJK/EPA called directly
// with minimal thunks (to show our wrapper's overhead).
//
// Pairs as in narrowphase_findings.md, from narrowphase_pairs.hpp (shared with
// bench_narrowphase_peers, so both measure the same pairs): identical bodies of
// volume-equivalent diameter 1, random orientations, B placed along a random direction so that
// the true depth is 0.01 ("touch"), 0.1 ("overlap"), or the true gap is 0.1 ("separated").
// Ground truth: closed form for spheres, separating axes for polytopes and Newton for
// ellipsoids (both checked against independent references in tests/contact), GJK distance for
// gaps.
// Mixed pairs (ellipsoid against a polyhedron): the exact enumeration against libccd EPA at
// 1e-12 L^2; their truth is the exact path, checked against a long-double reference in
// tests/contact/test_ellipsoid_polytope.cpp.
// Host pairs (a superball |x|^4 + |y|^4 + |z|^4 <= r^4 known only by its support function,
// against itself, an ellipsoid and a truncated tetrahedron): the certified path
// (contact/epa.hpp) at its default tolerance (1e-10 L) against libccd EPA at 1e-12 L^2; their
// truth is the certified path at 1e-13 L, checked against a long-double reference in
// tests/contact/test_generic_contact.cpp.
// "exact_warm": the exact path with the pair hint a previous query left at a slightly moved
// pose (B shifted by 1e-3 and turned by 1e-3 rad), as a candidate pair in a settling bed carries
// it from step to step; each query starts from that hint (a copy), so every one is a first
// warm query.
// Counters: err_max / err_med = relative depth error, ang_max = normal error (degrees),
// wrong = fraction with wrong status (overlap vs not) or failed.

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <ccd/ccd.h>

#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "narrowphase_pairs.hpp"
#include "support/test_shapes.hpp"

using namespace grainpack;
using namespace grainpack_bench;

namespace {

/// Raw libccd: minimal thunks, CCD_INIT defaults except the tolerance (no scaling, no checks).
template <class S>
struct RawBody {
  const S* shape;
  Mat3 rotation;
  Vec3 position;
};
template <class S>
void raw_support(const void* object, const ccd_vec3_t* d, ccd_vec3_t* out) {
  const auto& b = *static_cast<const RawBody<S>*>(object);
  const Vec3 p = b.position + b.rotation * Vec3(b.shape->support(b.rotation.transpose() * Vec3(d->v[0], d->v[1], d->v[2])));
  out->v[0] = p.x(), out->v[1] = p.y(), out->v[2] = p.z();
}
template <class S>
Contact raw_ccd(const S& s, const Pose& pa, const Pose& pb) {
  const RawBody<S> a{&s, pa.orientation.toRotationMatrix(), pa.position};
  const RawBody<S> b{&s, pb.orientation.toRotationMatrix(), pb.position};
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = &raw_support<S>;
  ccd.support2 = &raw_support<S>;
  ccd.max_iterations = 200;
  ccd.epa_tolerance = 1e-12;
  ccd_real_t depth;
  ccd_vec3_t dir, pos;
  Contact c;
  if (ccdGJKPenetration(&a, &b, &ccd, &depth, &dir, &pos) == 0) {
    c.status = ContactStatus::overlap;
    c.depth = depth;
    c.normal = Vec3(dir.v[0], dir.v[1], dir.v[2]);
  }
  return c;
}

enum class Variant { exact, epa_1e4, epa_1e9, epa_1e12, mpr, raw_epa_1e12 };
const char* variant_name[] = {"exact", "epa_1e-4", "epa_1e-9", "epa_1e-12", "mpr", "raw_libccd_epa_1e-12"};

template <Shape S>
Contact run(Variant v, const S& s, const Pose& pa, const Pose& pb) {
  NarrowphaseSettings settings;
  switch (v) {
    case Variant::exact: break;
    case Variant::epa_1e4: settings.method = NarrowphaseMethod::gjk_epa; settings.epa_tolerance = 1e-4; break;
    case Variant::epa_1e9: settings.method = NarrowphaseMethod::gjk_epa; settings.epa_tolerance = 1e-9; break;
    case Variant::epa_1e12: settings.method = NarrowphaseMethod::gjk_epa; settings.epa_tolerance = 1e-12; break;
    case Variant::mpr: settings.method = NarrowphaseMethod::mpr; break;
    case Variant::raw_epa_1e12: return raw_ccd(s, pa, pb);
  }
  return collide(s, pa, s, pb, settings);
}

/// For each pair, the hint left by a query at a slightly moved pose of B.
template <Shape A, Shape B>
std::vector<PairHint> warm_hints(const A& a, const B& b, const std::vector<PosedPair>& pairs) {
  Rng rng(77);
  std::vector<PairHint> hints(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    Pose moved = pairs[i].b;
    moved.position += 1e-3 * random_unit_vector(rng);
    moved.orientation = (Eigen::Quaterniond(Eigen::AngleAxisd(1e-3, random_unit_vector(rng))) * moved.orientation).normalized();
    collide(a, pairs[i].a, b, moved, {}, &hints[i]);
  }
  return hints;
}

/// The exact path started from warm_hints.
template <Shape A, Shape B>
void register_warm(const std::string& label, const A& a, const B& b, std::shared_ptr<std::vector<PosedPair>> pairs) {
  auto hints = std::make_shared<std::vector<PairHint>>(warm_hints(a, b, *pairs));
  benchmark::RegisterBenchmark(label.c_str(), [a, b, pairs, hints](benchmark::State& st) {
    Accuracy accuracy;
    for (std::size_t i = 0; i < pairs->size(); ++i) {
      PairHint hint = (*hints)[i];
      accuracy.add(collide(a, (*pairs)[i].a, b, (*pairs)[i].b, {}, &hint), (*pairs)[i]);
    }
    std::size_t i = 0;
    for (auto _ : st) {
      const PosedPair& p = (*pairs)[i];
      PairHint hint = (*hints)[i];
      benchmark::DoNotOptimize(collide(a, p.a, b, p.b, {}, &hint));
      i = (i + 1) % pairs->size();
    }
    accuracy.set_counters(st);
  })->Unit(benchmark::kNanosecond)->MinTime(0.05);
}

template <Shape S>
void register_shape(const std::string& name, const S& shape) {
  for (int state = 0; state < state_count; ++state) {
    auto pairs = std::make_shared<std::vector<PosedPair>>(make_pairs(shape, state));
    for (int vi = 0; vi < 6; ++vi) {
      const Variant v = static_cast<Variant>(vi);
      const std::string label = name + "/" + state_name[state] + "/" + variant_name[vi];
      benchmark::RegisterBenchmark(label.c_str(), [shape, pairs, v](benchmark::State& st) {
        Accuracy accuracy;
        for (const PosedPair& p : *pairs) accuracy.add(run(v, shape, p.a, p.b), p);
        std::size_t i = 0;
        for (auto _ : st) {
          const PosedPair& p = (*pairs)[i];
          benchmark::DoNotOptimize(run(v, shape, p.a, p.b));
          i = (i + 1) % pairs->size();
        }
        accuracy.set_counters(st);
      })->Unit(benchmark::kNanosecond)->MinTime(0.05);
      if (v == Variant::exact) register_warm(name + "/" + state_name[state] + "/exact_warm", shape, shape, pairs);
    }
  }
}

/// A pair of two shape types: the exact path against libccd EPA at 1e-12 L^2 (through the
/// wrapper), e.g. gravel (an ellipsoid) among crushed rock (a polyhedron).
template <Shape A, Shape B>
void register_pair(const std::string& name, const A& a, const B& b) {
  for (int state = 0; state < state_count; ++state) {
    auto pairs = std::make_shared<std::vector<PosedPair>>(make_pairs(a, b, state));
    for (const Variant v : {Variant::exact, Variant::epa_1e12}) {
      const std::string label = name + "/" + state_name[state] + "/" + variant_name[static_cast<int>(v)];
      benchmark::RegisterBenchmark(label.c_str(), [a, b, pairs, v](benchmark::State& st) {
        NarrowphaseSettings settings;
        if (v == Variant::epa_1e12) settings.method = NarrowphaseMethod::gjk_epa;
        Accuracy accuracy;
        for (const PosedPair& p : *pairs) accuracy.add(collide(a, p.a, b, p.b, settings), p);
        std::size_t i = 0;
        for (auto _ : st) {
          const PosedPair& p = (*pairs)[i];
          benchmark::DoNotOptimize(collide(a, p.a, b, p.b, settings));
          i = (i + 1) % pairs->size();
        }
        accuracy.set_counters(st);
      })->Unit(benchmark::kNanosecond)->MinTime(0.05);
      if (v == Variant::exact) register_warm(name + "/" + state_name[state] + "/exact_warm", a, b, pairs);
    }
  }
}

/// A host pair: the certified path against libccd EPA at 1e-12 L^2 (both through collide()),
/// on pairs whose truth is the certified path at 1e-13 L.
template <Shape A, Shape B>
void register_host(const std::string& name, const A& a, const B& b) {
  const NarrowphaseSettings truth{.method = NarrowphaseMethod::certified, .certified_tolerance = 1e-13,
                                  .certified_max_calls = 4000};
  for (int state = 0; state < state_count; ++state) {
    auto pairs = std::make_shared<std::vector<PosedPair>>(make_pairs(a, b, state, truth));
    for (const NarrowphaseMethod method : {NarrowphaseMethod::certified, NarrowphaseMethod::gjk_epa}) {
      const std::string label = name + "/" + state_name[state] + "/" +
                                (method == NarrowphaseMethod::certified ? "certified_1e-10" : "epa_1e-12");
      benchmark::RegisterBenchmark(label.c_str(), [a, b, pairs, method](benchmark::State& st) {
        const NarrowphaseSettings settings{.method = method};
        Accuracy accuracy;
        for (const PosedPair& p : *pairs) accuracy.add(collide(a, p.a, b, p.b, settings), p);
        std::size_t i = 0;
        for (auto _ : st) {
          const PosedPair& p = (*pairs)[i];
          benchmark::DoNotOptimize(collide(a, p.a, b, p.b, settings));
          i = (i + 1) % pairs->size();
        }
        accuracy.set_counters(st);
      })->Unit(benchmark::kNanosecond)->MinTime(0.05);
    }
  }
}

/// Superball (exponent 4) of volume-equivalent diameter 1: V = 8 Gamma(5/4)^3 / Gamma(7/4) r^3.
grainpack_test::Superball equivalent_superball() {
  const double unit_volume = 8.0 * std::pow(std::tgamma(1.25), 3) / std::tgamma(1.75);
  return {std::cbrt(std::numbers::pi / 6.0 / unit_volume)};
}

const int registered = [] {
  register_shape("sphere", Sphere(0.5));
  register_shape("tetrahedron", equivalent(make_polyhedron(PolyhedronKind::tetrahedron)));
  register_shape("cube", equivalent(make_polyhedron(PolyhedronKind::hexahedron_1)));
  register_shape("octahedron", equivalent(make_polyhedron(PolyhedronKind::octahedron_1)));
  Rng rng(99);
  std::vector<Vec3> points;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      Vec3 p = Vec3::Zero();
      p[axis] = sign * uniform(rng, 0.6, 1.4);
      points.push_back(p);
    }
  }
  register_shape("random_octahedron", equivalent(ConvexPolyhedron::from_points(points)));
  register_shape("ellipsoid", equivalent_ellipsoid(0.75, 0.5));
  const Ellipsoid gravel = equivalent_ellipsoid(0.75, 0.5);
  register_pair("ellipsoid_octahedron", gravel, equivalent(make_polyhedron(PolyhedronKind::octahedron_1)));
  register_pair("ellipsoid_cube", gravel, equivalent(make_polyhedron(PolyhedronKind::hexahedron_1)));
  register_pair("ellipsoid_heptahedron_2", gravel, equivalent(make_polyhedron(PolyhedronKind::heptahedron_2)));
  register_pair("needle_cube", equivalent_ellipsoid(1e-3, 1e-3), equivalent(make_polyhedron(PolyhedronKind::hexahedron_1)));
  register_pair("disc_tetrahedron", equivalent_ellipsoid(0.9, 1e-4), equivalent(make_polyhedron(PolyhedronKind::tetrahedron)));
  const grainpack_test::Superball superball = equivalent_superball();
  register_host("superball", superball, superball);
  register_host("superball_ellipsoid", superball, gravel);
  register_host("superball_truncated_tetrahedron", superball, equivalent(make_polyhedron(PolyhedronKind::octahedron_2)));
  return 0;
}();

}  // namespace
