// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Certified penetration depth of two convex sets known only by their support maps (host
// shapes): GJK, then EPA on fixed buffers, then a Newton polish of the normal.
//
// Why this shape of method (measured on superball pairs, benchmarks/bench_narrowphase):
// - libccd's EPA stops near 1e-4 of the size on curved shapes within its support budget and
//   cannot say how far off it is; its cost grows with the square of its iterations.
// - EPA's polytope P (a hull of support points of D = A - B) lies inside D, so the distance from
//   the origin to P's nearest face plane is a lower bound of the depth; h_D(u) for any unit u is
//   an upper bound. EPA shrinks the bracket only linearly on curved surfaces (each split gains
//   about a factor 3 in the gap), but the bracket is a proof: the answer is accepted only when
//   it is below the tolerance, otherwise the status is failed.
// - The upper bound's minimiser (the normal) is only located to about sqrt(gap / curvature) by
//   EPA (1e-5 rad at a 1e-10 gap); Newton on f(u) = h_D(u) over the unit sphere, whose gradient
//   is the tangential part of the support point, places it to rounding.
// Buffers are fixed (Jolt's EPAPenetrationDepth keeps its hull in fixed arrays too): no heap,
// a bounded number of support calls, and "failed" rather than a guess when they run out.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>  // ldlt()
#include <Eigen/Geometry>  // cross()

#include "grainpack/contact/gjk.hpp"
#include "grainpack/shapes/concepts.hpp"

namespace grainpack::detail {

/// Unit normal of triangle (a, b, c), counter-clockwise seen from its front, from the two
/// shorter edges (the cross product of the longest with another loses accuracy on slivers);
/// zero when the triangle is flat to rounding.
inline Vec3 triangle_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, bc = c - b, ca = a - c;
  const double lab = ab.squaredNorm(), lbc = bc.squaredNorm(), lca = ca.squaredNorm();
  Vec3 n;
  if (lab >= lbc && lab >= lca) {
    n = bc.cross(ca);
  } else if (lbc >= lca) {
    n = ca.cross(ab);
  } else {
    n = ab.cross(bc);
  }
  const double length = n.norm();
  if (!(length > 0.0) || !std::isfinite(length)) return Vec3::Zero();
  return n / length;
}

/// A convex hull of points in fixed buffers, grown one point at a time, that tracks the face
/// plane nearest the origin: EPA's polytope.
class EpaHull {
 public:
  static constexpr int max_points = 256;
  static constexpr int max_faces = 2 * max_points;  // a closed triangulation has 2V - 4
  static constexpr int heap_capacity = 4 * max_faces;

  struct Face {
    std::array<int, 3> v;         // counter-clockwise seen from outside
    std::array<int, 3> adj;       // neighbour across edge i = (v[i], v[i+1])
    std::array<int, 3> adj_edge;  // that edge's index in the neighbour
    Vec3 n;                       // unit outward normal
    double d;                     // n . v: distance of the plane from the origin (< 0 beyond it)
    unsigned serial;
    bool live;
    bool visited;
  };

  int point_count() const { return point_count_; }
  const Vec3& point(int i) const { return points_[static_cast<std::size_t>(i)]; }
  const Face& face(int f) const { return faces_[static_cast<std::size_t>(f)]; }
  bool full() const { return point_count_ >= max_points; }

  /// Starts from the tetrahedron p[0..3]; false if it is flat.
  bool start(const std::array<Vec3, 4>& p) {
    point_count_ = 0;
    face_count_ = 0;
    free_count_ = 0;
    heap_size_ = 0;
    std::array<Vec3, 4> q = p;
    const double volume6 = (q[1] - q[0]).cross(q[2] - q[0]).dot(q[3] - q[0]);
    const double edge = std::max({(q[1] - q[0]).norm(), (q[2] - q[0]).norm(), (q[3] - q[0]).norm()});
    if (!(std::abs(volume6) > 1e-13 * edge * edge * edge)) return false;
    if (volume6 > 0.0) std::swap(q[1], q[2]);  // then these faces are counter-clockwise outward
    for (const Vec3& x : q) points_[static_cast<std::size_t>(point_count_++)] = x;
    static constexpr int tetra[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
    int ids[4];
    for (int f = 0; f < 4; ++f) {
      ids[f] = new_face(tetra[f][0], tetra[f][1], tetra[f][2]);
      if (ids[f] < 0) return false;
    }
    for (int f = 0; f < 4; ++f) {
      for (int g = 0; g < 4; ++g) {
        if (f == g) continue;
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) {
            Face& a = faces_[static_cast<std::size_t>(ids[f])];
            const Face& b = faces_[static_cast<std::size_t>(ids[g])];
            if (a.v[i] == b.v[(j + 1) % 3] && a.v[(i + 1) % 3] == b.v[j]) {
              a.adj[i] = ids[g];
              a.adj_edge[i] = j;
            }
          }
        }
      }
    }
    for (int f = 0; f < 4; ++f) push(ids[f]);
    return true;
  }

  /// The live face whose plane is nearest the origin (the smallest d); -1 if none.
  int nearest() {
    while (heap_size_ > 0) {
      const Entry& top = heap_[0];
      const Face& f = faces_[static_cast<std::size_t>(top.face)];
      if (f.live && f.serial == top.serial) return top.face;
      std::pop_heap(heap_.begin(), heap_.begin() + heap_size_, later);
      --heap_size_;
    }
    return -1;
  }

  /// Adds point `x`, which face `seen` must see (x beyond its plane): removes every face that
  /// sees x and closes the hole with a fan to x. False, with the hull unchanged, when the hole's
  /// rim is not one simple loop (rounding on near-coplanar faces) or a buffer is full.
  bool add(const Vec3& x, int seen) {
    if (full()) return false;
    constexpr double visible_tolerance = 1e-15;
    std::array<int, max_faces> removed;
    int removed_count = 0;
    struct Rim {
      int face, edge;  // a kept face and its edge on the rim
      int from, to;    // the new face's edge (from, to), opposite to the kept one
    };
    std::array<Rim, max_faces> rim;
    int rim_count = 0;
    const auto undo = [&] {
      for (int k = 0; k < removed_count; ++k) faces_[static_cast<std::size_t>(removed[static_cast<std::size_t>(k)])].visited = false;
      return false;
    };
    faces_[static_cast<std::size_t>(seen)].visited = true;
    removed[static_cast<std::size_t>(removed_count++)] = seen;
    for (int k = 0; k < removed_count; ++k) {
      const Face& f = faces_[static_cast<std::size_t>(removed[static_cast<std::size_t>(k)])];
      for (int i = 0; i < 3; ++i) {
        const int g = f.adj[static_cast<std::size_t>(i)];
        Face& neighbour = faces_[static_cast<std::size_t>(g)];
        if (neighbour.visited) continue;
        if (neighbour.n.dot(x) - neighbour.d > visible_tolerance) {
          neighbour.visited = true;
          removed[static_cast<std::size_t>(removed_count++)] = g;
        } else {
          if (rim_count == max_faces) return undo();
          const int e = f.adj_edge[static_cast<std::size_t>(i)];
          rim[static_cast<std::size_t>(rim_count++)] =
              Rim{g, e, neighbour.v[static_cast<std::size_t>((e + 1) % 3)], neighbour.v[static_cast<std::size_t>(e)]};
        }
      }
    }
    // The rim must be one loop through distinct vertices: next[k] is the rim edge that starts
    // where edge k ends.
    if (rim_count < 3) return undo();
    std::array<int, max_faces> next;
    for (int k = 0; k < rim_count; ++k) {
      int found = -1;
      for (int j = 0; j < rim_count; ++j) {
        if (rim[static_cast<std::size_t>(j)].from == rim[static_cast<std::size_t>(k)].to) {
          if (found >= 0) return undo();
          found = j;
        }
      }
      if (found < 0) return undo();
      next[static_cast<std::size_t>(k)] = found;
    }
    int steps = 1;
    for (int k = next[0]; k != 0 && steps <= rim_count; k = next[static_cast<std::size_t>(k)]) ++steps;
    if (steps != rim_count) return undo();
    // Normals first, so that a flat new face leaves the hull as it was.
    const int index = point_count_;
    points_[static_cast<std::size_t>(index)] = x;
    std::array<Vec3, max_faces> normals;
    for (int k = 0; k < rim_count; ++k) {
      const Rim& r = rim[static_cast<std::size_t>(k)];
      normals[static_cast<std::size_t>(k)] = triangle_normal(point(r.from), point(r.to), x);
      if (normals[static_cast<std::size_t>(k)].squaredNorm() == 0.0) return undo();
    }
    if (free_count_ + (max_faces - face_count_) + removed_count < rim_count) return undo();
    ++point_count_;
    for (int k = 0; k < removed_count; ++k) release(removed[static_cast<std::size_t>(k)]);
    std::array<int, max_faces> ids;
    for (int k = 0; k < rim_count; ++k) {
      const Rim& r = rim[static_cast<std::size_t>(k)];
      ids[static_cast<std::size_t>(k)] = new_face(r.from, r.to, index, &normals[static_cast<std::size_t>(k)]);
    }
    for (int k = 0; k < rim_count; ++k) {
      const Rim& r = rim[static_cast<std::size_t>(k)];
      const int id = ids[static_cast<std::size_t>(k)];
      Face& f = faces_[static_cast<std::size_t>(id)];
      Face& kept = faces_[static_cast<std::size_t>(r.face)];
      f.adj[0] = r.face;
      f.adj_edge[0] = r.edge;
      kept.adj[static_cast<std::size_t>(r.edge)] = id;
      kept.adj_edge[static_cast<std::size_t>(r.edge)] = 0;
      // Edge 1 (to, x) meets edge 2 (x, from) of the face after it on the rim.
      const int after = ids[static_cast<std::size_t>(next[static_cast<std::size_t>(k)])];
      f.adj[1] = after;
      f.adj_edge[1] = 2;
      faces_[static_cast<std::size_t>(after)].adj[2] = id;
      faces_[static_cast<std::size_t>(after)].adj_edge[2] = 1;
    }
    for (int k = 0; k < rim_count; ++k) push(ids[static_cast<std::size_t>(k)]);
    return true;
  }

  /// The live face that x lies farthest beyond (a linear scan, for points not found by EPA's
  /// own choice of face); -1 if x is inside every face plane.
  int face_seeing(const Vec3& x) const {
    int best = -1;
    double most = 0.0;
    for (int f = 0; f < face_count_; ++f) {
      const Face& face = faces_[static_cast<std::size_t>(f)];
      if (!face.live) continue;
      const double beyond = face.n.dot(x) - face.d;
      if (beyond > most) most = beyond, best = f;
    }
    return best;
  }

 private:
  struct Entry {
    double d;
    int face;
    unsigned serial;
  };
  static bool later(const Entry& a, const Entry& b) { return a.d > b.d; }

  int new_face(int a, int b, int c, const Vec3* normal = nullptr) {
    int id;
    if (free_count_ > 0) {
      id = free_[static_cast<std::size_t>(--free_count_)];
    } else {
      if (face_count_ == max_faces) return -1;
      id = face_count_++;
    }
    Face& f = faces_[static_cast<std::size_t>(id)];
    f.v = {a, b, c};
    f.adj = {-1, -1, -1};
    f.adj_edge = {0, 0, 0};
    f.n = normal != nullptr ? *normal : triangle_normal(point(a), point(b), point(c));
    if (normal == nullptr && f.n.squaredNorm() == 0.0) return -1;
    f.d = f.n.dot(point(a) + point(b) + point(c)) / 3.0;
    f.serial = ++serial_;
    f.live = true;
    f.visited = false;
    return id;
  }
  void release(int id) {
    Face& f = faces_[static_cast<std::size_t>(id)];
    f.live = false;
    f.visited = false;
    free_[static_cast<std::size_t>(free_count_++)] = id;
  }
  void push(int id) {
    if (heap_size_ == heap_capacity) {  // drop stale entries
      int kept = 0;
      for (int k = 0; k < heap_size_; ++k) {
        const Entry& e = heap_[static_cast<std::size_t>(k)];
        const Face& f = faces_[static_cast<std::size_t>(e.face)];
        if (f.live && f.serial == e.serial) heap_[static_cast<std::size_t>(kept++)] = e;
      }
      heap_size_ = kept;
      std::make_heap(heap_.begin(), heap_.begin() + heap_size_, later);
    }
    const Face& f = faces_[static_cast<std::size_t>(id)];
    heap_[static_cast<std::size_t>(heap_size_++)] = Entry{f.d, id, f.serial};
    std::push_heap(heap_.begin(), heap_.begin() + heap_size_, later);
  }

  std::array<Vec3, max_points> points_;
  std::array<Face, max_faces> faces_;
  std::array<int, max_faces> free_;
  std::array<Entry, heap_capacity> heap_;
  int point_count_ = 0;
  int face_count_ = 0;
  int free_count_ = 0;
  int heap_size_ = 0;
  unsigned serial_ = 0;
};

/// Outcome of certified_penetration: the depth is bracketed by [lower, upper].
struct CertifiedDepth {
  enum class Verdict { separated, overlap, failed } verdict = Verdict::failed;
  double upper = std::numeric_limits<double>::infinity();  ///< h_D(normal): depth along normal
  double lower = -std::numeric_limits<double>::infinity(); ///< nearest face plane of EPA's hull
  Vec3 normal = Vec3::UnitX();  ///< unit minimiser of h_D found
  int support_calls = 0;
};

/// Minimises f(u) = h_D(u) = u . s(u) over the unit sphere from `u` by BFGS in the chart
/// u(x) = (u0 + x1 e1 + x2 e2) / |...|, whose gradient E'(s - f u) / |v| costs one support call:
/// the support point is the gradient of the support function. The first Hessian is taken by
/// finite differences (two calls), later ones by secant updates, which also follow the growing
/// curvature at a superball's flat spots where a fixed Newton model overshoots. Steps that do
/// not lower f are halved, so f never rises. Updates u and f when it improves them.
template <class Support>
void polish_normal(const Support& support, Vec3& u, double& f, int& calls, int max_iterations = 24) {
  using Vec2 = Eigen::Vector2d;
  using Mat2 = Eigen::Matrix2d;
  const Vec3 u0 = u;
  const Vec3 e1 = u0.unitOrthogonal();
  const Vec3 e2 = u0.cross(e1);
  struct Point {
    Vec2 x;
    Vec3 u;
    double f;
    Vec2 g;
  };
  const auto evaluate = [&](const Vec2& x) {
    const Vec3 v = u0 + x.x() * e1 + x.y() * e2;
    const double length = v.norm();
    Point p{x, v / length, 0.0, Vec2::Zero()};
    const Vec3 s = support(p.u);
    ++calls;
    p.f = p.u.dot(s);
    const Vec3 tangential = (s - p.f * p.u) / length;
    p.g = Vec2(e1.dot(tangential), e2.dot(tangential));
    return p;
  };
  Point at = evaluate(Vec2::Zero());
  const double scale = std::abs(at.f) + (at.g.norm() > 0.0 ? 1.0 : 0.0);
  if (!(at.g.norm() > 1e-15 * scale)) {
    f = std::min(f, at.f);
    return;
  }
  constexpr double eta = 1e-6;
  const Point p1 = evaluate(Vec2(eta, 0.0)), p2 = evaluate(Vec2(0.0, eta));
  Mat2 hessian;
  hessian.col(0) = (p1.g - at.g) / eta;
  hessian.col(1) = (p2.g - at.g) / eta;
  hessian = 0.5 * (hessian + hessian.transpose()).eval();
  const auto positive = [](const Mat2& m) { return m(0, 0) > 0.0 && m.determinant() > 0.0; };
  if (!positive(hessian)) hessian = Mat2::Identity() * std::max(hessian.cwiseAbs().maxCoeff(), 1.0);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    Vec2 step = -hessian.ldlt().solve(at.g);
    if (!step.allFinite()) break;
    if (step.norm() > 0.25) step *= 0.25 / step.norm();
    bool improved = false;
    Point next;
    for (int halving = 0; halving < 8; ++halving) {
      next = evaluate(at.x + step);
      if (next.f < at.f) {
        improved = true;
        break;
      }
      step *= 0.5;
    }
    // At a crease of f (the normal of a polytope's face or edge) the model is wrong and
    // halving does not help for long: EPA's own bracket closes there instead.
    if (!improved) break;
    const Vec2 dx = next.x - at.x, dg = next.g - at.g;
    const double curvature = dx.dot(dg);
    if (curvature > 0.0) {
      const Vec2 hx = hessian * dx;
      hessian += dg * dg.transpose() / curvature - hx * hx.transpose() / dx.dot(hx);
    }
    at = next;
    if (dx.norm() < 1e-11 || !(at.g.norm() > 1e-15 * scale)) break;
  }
  if (at.f < f) f = at.f, u = at.u;
}

/// Depth of D (support map `support`, a callable Vec3 -> Vec3 of order 1: the pair's frame
/// scaled by its length) at the origin, started from GJK's last simplex. `tolerance` is the
/// largest accepted bracket; the verdict is separated when the depth is proven below it
/// (touching to within the tolerance counts as separated), overlap when upper - lower is below
/// it, failed when neither could be shown within `max_calls` support calls or the buffers.
template <class Support>
CertifiedDepth certified_penetration(const Support& support, const GjkDistance& gjk, double tolerance,
                                     int max_calls = 400) {
  CertifiedDepth out;
  const auto query = [&](const Vec3& u) {
    const Vec3 w = support(u);
    ++out.support_calls;
    const double h = u.dot(w);
    if (h < out.upper) out.upper = h, out.normal = u;
    return w;
  };
  // Initial tetrahedron: GJK's, when it holds the origin; else from the simplex and the six
  // axis supports, the largest tetrahedron among them (the origin is within GJK's tolerance
  // of D, and EPA's first steps pull it inside the hull, or show that it lies outside D).
  thread_local EpaHull hull;
  std::array<Vec3, 10> candidates;
  int count = 0;
  if (gjk.simplex_size == 4) {
    for (int i = 0; i < 4; ++i) candidates[static_cast<std::size_t>(count++)] = gjk.simplex[static_cast<std::size_t>(i)];
  }
  bool started = count == 4 && hull.start({candidates[0], candidates[1], candidates[2], candidates[3]});
  if (!started) {
    count = 0;
    for (int i = 0; i < gjk.simplex_size; ++i) candidates[static_cast<std::size_t>(count++)] = gjk.simplex[static_cast<std::size_t>(i)];
    for (int axis = 0; axis < 3; ++axis) {
      for (const double sign : {1.0, -1.0}) {
        Vec3 u = Vec3::Zero();
        u[axis] = sign;
        candidates[static_cast<std::size_t>(count++)] = query(u);
      }
    }
    if (out.upper < 0.0) {
      out.verdict = CertifiedDepth::Verdict::separated;
      return out;
    }
    // Greedy: the two farthest apart, then farthest from their line, then from their plane.
    std::array<int, 4> pick{0, 0, 0, 0};
    double best = -1.0;
    for (int i = 0; i < count; ++i) {
      for (int j = i + 1; j < count; ++j) {
        const double d = (candidates[static_cast<std::size_t>(i)] - candidates[static_cast<std::size_t>(j)]).squaredNorm();
        if (d > best) best = d, pick[0] = i, pick[1] = j;
      }
    }
    const Vec3 a = candidates[static_cast<std::size_t>(pick[0])], b = candidates[static_cast<std::size_t>(pick[1])];
    best = -1.0;
    for (int i = 0; i < count; ++i) {
      const double d = (candidates[static_cast<std::size_t>(i)] - a).cross(b - a).squaredNorm();
      if (d > best) best = d, pick[2] = i;
    }
    const Vec3 c = candidates[static_cast<std::size_t>(pick[2])];
    const Vec3 plane = (b - a).cross(c - a);
    best = -1.0;
    for (int i = 0; i < count; ++i) {
      const double d = std::abs((candidates[static_cast<std::size_t>(i)] - a).dot(plane));
      if (d > best) best = d, pick[3] = i;
    }
    if (!hull.start({a, b, c, candidates[static_cast<std::size_t>(pick[3])]})) return out;  // D is flat
    for (int i = 0; i < count; ++i) {
      if (i == pick[0] || i == pick[1] || i == pick[2] || i == pick[3]) continue;
      // A point that cannot be added (coplanar with a face: coaxial capsules give four such)
      // is skipped; add() leaves the hull as it was, and EPA's own steps enclose the origin.
      const int f = hull.face_seeing(candidates[static_cast<std::size_t>(i)]);
      if (f >= 0) hull.add(candidates[static_cast<std::size_t>(i)], f);
    }
  }

  // EPA: split the face nearest the origin until the bracket closes. A coarse bracket first,
  // then Newton places the normal, then EPA proves the lower bound.
  const double coarse = std::max(tolerance, 1e-4);
  bool polished = false;
  double polished_at = std::numeric_limits<double>::infinity();
  int polishes = 0;
  for (;;) {
    const int f = hull.nearest();
    if (f < 0) return out;
    const EpaHull::Face& face = hull.face(f);
    out.lower = face.d;
    if (out.upper <= tolerance) {  // depth at most the tolerance: touching counts as separated
      out.verdict = CertifiedDepth::Verdict::separated;
      return out;
    }
    const double bracket = out.upper - out.lower;
    if (bracket <= tolerance) {
      if (polished) {
        out.verdict = CertifiedDepth::Verdict::overlap;
        return out;
      }
    }
    // Polish once EPA's normal is in the right basin, and again if EPA finds a lower value
    // than the polished one (another basin).
    if ((!polished && bracket <= coarse) || (polished && out.upper < polished_at - tolerance && polishes < 3)) {
      polish_normal(support, out.normal, out.upper, out.support_calls);
      polished = true;
      polished_at = out.upper;
      ++polishes;
      continue;
    }
    if (out.support_calls >= max_calls || hull.full()) return out;
    const Vec3 n = face.n;
    const Vec3 w = query(n);
    const double h = n.dot(w);
    if (h < 0.0) {  // a separating plane
      out.verdict = CertifiedDepth::Verdict::separated;
      return out;
    }
    if (!(h - face.d > 0.25 * tolerance)) {
      // This face is final: its bracket is below the tolerance already (upper <= h).
      if (!polished) {
        polish_normal(support, out.normal, out.upper, out.support_calls);
        polished = true;
        polished_at = out.upper;
        ++polishes;
        continue;
      }
      out.lower = face.d;
      out.verdict = out.upper - out.lower <= tolerance ? CertifiedDepth::Verdict::overlap
                                                      : CertifiedDepth::Verdict::failed;
      return out;
    }
    if (!hull.add(w, f)) return out;
  }
}

}  // namespace grainpack::detail
