// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Test-local shapes and independent ground truth for the narrowphase tests and benchmark.
// Nothing here calls the narrowphase code under test.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/contact/contact.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "support/test_shapes.hpp"

namespace grainpack::testing {

/// A convex polytope from vertices and counter-clockwise faces; centred on its centroid.
/// Meets Polytope with only the required members (no face_offsets, no edges).
class TestPolytope {
 public:
  TestPolytope(std::vector<Vec3> vertices, std::vector<std::vector<int>> faces)
      : vertices_(std::move(vertices)), faces_(std::move(faces)) {
    // Volume and centroid by the divergence theorem over fan triangles.
    double volume = 0.0;
    Vec3 moment = Vec3::Zero();
    for (const auto& f : faces_) {
      for (std::size_t k = 1; k + 1 < f.size(); ++k) {
        const Vec3& a = vertices_[f[0]];
        const Vec3& b = vertices_[f[k]];
        const Vec3& c = vertices_[f[k + 1]];
        const double v6 = a.dot(b.cross(c));
        volume += v6 / 6.0;
        moment += v6 / 24.0 * (a + b + c);
      }
    }
    const Vec3 centroid = moment / volume;
    for (Vec3& v : vertices_) v -= centroid;
    volume_ = volume;
    for (const auto& f : faces_) {
      const Vec3 n = (vertices_[f[1]] - vertices_[f[0]]).cross(vertices_[f[2]] - vertices_[f[0]]);
      normals_.push_back(n.normalized());
    }
    radius_ = 0.0;
    for (const Vec3& v : vertices_) radius_ = std::max(radius_, v.norm());
  }
  Vec3 support(const Vec3& d) const {
    std::size_t best = 0;
    double value = vertices_[0].dot(d);
    for (std::size_t i = 1; i < vertices_.size(); ++i) {
      const double x = vertices_[i].dot(d);
      if (x > value) value = x, best = i;
    }
    return vertices_[best];
  }
  double volume() const { return volume_; }
  double surface_area() const { return 1.0; }  // not used by the narrowphase
  Mat3 unit_density_inertia() const { return Mat3::Identity(); }
  double bounding_radius() const { return radius_; }
  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<std::vector<int>>& faces() const { return faces_; }
  const std::vector<Vec3>& face_normals() const { return normals_; }

  /// The same polytope scaled so that its volume-equivalent diameter is `diameter`.
  TestPolytope with_equivalent_diameter(double diameter) const {
    const double target = std::numbers::pi / 6.0 * diameter * diameter * diameter;
    const double factor = std::cbrt(target / volume_);
    std::vector<Vec3> scaled = vertices_;
    for (Vec3& v : scaled) v *= factor;
    return TestPolytope(scaled, faces_);
  }

 private:
  std::vector<Vec3> vertices_;
  std::vector<std::vector<int>> faces_;
  std::vector<Vec3> normals_;
  double volume_ = 0.0;
  double radius_ = 0.0;
};

inline TestPolytope make_box(double hx, double hy, double hz) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i) {
    v.emplace_back((i & 1) ? hx : -hx, (i & 2) ? hy : -hy, (i & 4) ? hz : -hz);
  }
  // Counter-clockwise seen from outside.
  return TestPolytope(v, {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                          {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
}

inline TestPolytope make_tetrahedron() {
  return TestPolytope({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}},
                      {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
}

/// Octahedron with vertices on the axes at distances (+x, -x, +y, -y, +z, -z): convex for any
/// positive distances; all ones is the regular octahedron.
inline TestPolytope make_axis_octahedron(const std::array<double, 6>& r) {
  return TestPolytope({{r[0], 0, 0}, {-r[1], 0, 0}, {0, r[2], 0}, {0, -r[3], 0}, {0, 0, r[4]},
                       {0, 0, -r[5]}},
                      {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
}

/// A random convex octahedron: axis distances uniform in [0.6, 1.4].
inline TestPolytope make_random_octahedron(Rng& rng) {
  std::array<double, 6> r;
  for (double& x : r) x = uniform(rng, 0.6, 1.4);
  return make_axis_octahedron(r);
}

/// A triaxial ellipsoid that is NOT recognised by the ellipsoid fast path (no semi_axes()).
class OpaqueEllipsoid {
 public:
  OpaqueEllipsoid(double a, double b, double c) : axes_(a, b, c) {}
  Vec3 support(const Vec3& d) const {
    const Vec3 s = axes_.cwiseProduct(axes_).cwiseProduct(d);
    const double norm = std::sqrt(d.dot(s));
    return norm > 0.0 ? Vec3(s / norm) : Vec3::Zero();
  }
  double volume() const { return 4.0 / 3.0 * std::numbers::pi * axes_.prod(); }
  double surface_area() const { return 1.0; }
  Mat3 unit_density_inertia() const { return Mat3::Identity(); }
  double bounding_radius() const { return axes_.maxCoeff(); }
  const Vec3& axes() const { return axes_; }

 private:
  Vec3 axes_;
};

/// A host shape with its own support function only (no Polytope, no ellipsoid axes).
using grainpack_test::Capsule;

inline Eigen::Quaterniond random_orientation(Rng& rng) {
  const Eigen::Vector4d q = random_unit_quaternion_wxyz(rng);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

/// World support of a posed shape.
template <class S>
Vec3 posed_support(const S& s, const Pose& p, const Vec3& d) {
  return p.position + p.orientation * Vec3(s.support(p.orientation.conjugate() * d));
}

/// Ground truth for two posed polytopes, independent of the SAT code: the convex hull of all
/// vertex differences a_i - b_j is D = A - B; its facet nearest the origin gives the depth
/// (origin inside) and the normal. Facets by brute force over point triples.
struct ReferenceContact {
  bool overlap = false;
  double depth = 0.0;  // > 0 when overlapping; otherwise minus the distance of a facet plane
  Vec3 normal = Vec3::UnitX();
};

template <class A, class B>
ReferenceContact hull_reference(const A& a, const Pose& pa, const B& b, const Pose& pb) {
  std::vector<Vec3> d;
  for (const auto& va : a.vertices()) {
    for (const auto& vb : b.vertices()) d.push_back(pa.to_world(va) - pb.to_world(vb));
  }
  double scale = 0.0;
  for (const Vec3& p : d) scale = std::max(scale, p.norm());
  const double tolerance = 1e-10 * scale;
  ReferenceContact out;
  double best = std::numeric_limits<double>::infinity();
  bool any_negative = false;
  const std::size_t n = d.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        Vec3 normal = (d[j] - d[i]).cross(d[k] - d[i]);
        const double length = normal.norm();
        if (!(length > 1e-9 * scale * scale)) continue;
        normal /= length;
        double offset = normal.dot(d[i]);
        bool above = false, below = false;
        for (std::size_t m = 0; m < n && !(above && below); ++m) {
          const double s = normal.dot(d[m]) - offset;
          if (s > tolerance) above = true;
          if (s < -tolerance) below = true;
        }
        if (above && below) continue;
        if (above) {  // all points below the flipped plane
          normal = -normal;
          offset = -offset;
        }
        // Facet plane normal . x = offset with D on the side normal . x <= offset.
        if (offset < 0.0) any_negative = true;
        if (offset < best) {
          best = offset;
          out.normal = normal;
        }
      }
    }
  }
  out.overlap = !any_negative && best > 0.0;
  out.depth = best;
  return out;
}

/// Ground truth for two posed smooth shapes: min over unit u of h_A(u) + h_B(-u) (the depth
/// when > 0) by a dense Fibonacci grid of directions, then a shrinking pattern search around
/// the best few grid points (no derivatives, unlike the Newton method under test).
template <class A, class B>
ReferenceContact support_reference(const A& a, const Pose& pa, const B& b, const Pose& pb,
                                   int grid = 20000) {
  const auto h = [&](const Vec3& u) {
    return u.dot(posed_support(a, pa, u)) - u.dot(posed_support(b, pb, Vec3(-u)));
  };
  const auto direction = [](double theta, double phi) {
    return Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  };
  struct Candidate {
    double value;
    double theta, phi;
  };
  std::vector<Candidate> candidates;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < grid; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / grid;
    const double theta = std::acos(z);
    const double phi = golden * i;
    candidates.push_back({h(direction(theta, phi)), theta, phi});
  }
  std::partial_sort(candidates.begin(), candidates.begin() + 8, candidates.end(),
                    [](const Candidate& x, const Candidate& y) { return x.value < y.value; });
  ReferenceContact out;
  double best = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 8; ++c) {
    // Pattern search in a rotated chart so the poles are no trouble: u = R(t1, t2) u0.
    const Vec3 u0 = direction(candidates[c].theta, candidates[c].phi);
    const Vec3 e1 = u0.unitOrthogonal();
    const Vec3 e2 = u0.cross(e1);
    double x = 0.0, y = 0.0;
    double value = candidates[c].value;
    double step = 0.05;
    const auto at = [&](double s, double t) { return (u0 + s * e1 + t * e2).normalized(); };
    while (step > 1e-13) {
      bool improved = false;
      for (int k = 0; k < 8; ++k) {
        const double angle = k * std::numbers::pi / 4.0;
        const double s = x + step * std::cos(angle), t = y + step * std::sin(angle);
        const double trial = h(at(s, t));
        if (trial < value) {
          value = trial, x = s, y = t;
          improved = true;
        }
      }
      if (!improved) step *= 0.5;
    }
    if (value < best) {
      best = value;
      out.normal = at(x, y);
    }
  }
  out.depth = best;
  out.overlap = best > 0.0;
  return out;
}

/// Angle in degrees between two unit vectors (accurate for small angles).
inline double angle_degrees(const Vec3& u, const Vec3& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / std::numbers::pi;
}

}  // namespace grainpack::testing
