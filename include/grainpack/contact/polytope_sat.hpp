// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Exact minimum translation distance of two convex polytopes by the separating-axis test.
//
// The minimum translation distance of A and B is min h_D(u) over unit u, h_D the support function
// of D = A - B, and the minimum lies on a face normal of D. D's face normals are A's face
// normals, B's negated face normals, and the cross products of an edge of A and an edge of B
// whose Gauss-map arcs cross (Gregorius, "The Separating Axis Test between Convex Polyhedra",
// GDC 2013). Testing exactly these axes gives the exact depth and normal with no iteration.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "grainpack/contact/contact.hpp"
#include "grainpack/shapes/concepts.hpp"

namespace grainpack::detail {

/// Size limits of the allocation-free separating-axis test; larger polytopes go to GJK/EPA,
/// whose cost grows with log(size) for hill-climbing supports, not with E_A * E_B.
inline constexpr std::size_t sat_max_vertices = 64;
inline constexpr std::size_t sat_max_faces = 64;
inline constexpr std::size_t sat_max_edges = 128;

/// An edge with its two end vertices and the faces on either side.
struct SatEdge {
  int vertex0, vertex1;
  int face0, face1;
};

/// Whether `p` fits the fixed buffers of the separating-axis test.
template <Polytope P>
bool sat_fits(const P& p) {
  const std::size_t v = p.vertices().size();
  const std::size_t f = p.faces().size();
  return v <= sat_max_vertices && f <= sat_max_faces && v + f <= sat_max_edges + 2;
}

/// Edges of `p` with their adjacent faces, from the counter-clockwise face loops. Returns the
/// count, or -1 if the loops do not close into a convex polyhedron (an edge without a twin).
template <Polytope P>
int sat_edges_from_loops(const P& p, std::array<SatEdge, sat_max_edges>& edges) {
  int count = 0;
  const auto& faces = p.faces();
  // First pass: each edge once, from the half-edge whose start index is the smaller.
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& loop = faces[f];
    const std::size_t n = loop.size();
    for (std::size_t k = 0; k < n; ++k) {
      const int u = static_cast<int>(loop[k]);
      const int v = static_cast<int>(loop[(k + 1) % n]);
      if (u < v) {
        if (count == static_cast<int>(sat_max_edges)) return -1;
        edges[count++] = {u, v, static_cast<int>(f), -1};
      }
    }
  }
  // Second pass: the twin half-edges v -> u name the face on the other side.
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& loop = faces[f];
    const std::size_t n = loop.size();
    for (std::size_t k = 0; k < n; ++k) {
      const int u = static_cast<int>(loop[k]);
      const int v = static_cast<int>(loop[(k + 1) % n]);
      if (u > v) {
        for (int e = 0; e < count; ++e) {
          if (edges[e].vertex0 == v && edges[e].vertex1 == u) {
            edges[e].face1 = static_cast<int>(f);
            break;
          }
        }
      }
    }
  }
  for (int e = 0; e < count; ++e) {
    if (edges[e].face1 < 0) return -1;
  }
  return count;
}

/// Edges of `p` with their adjacent faces: the shape's own table when it keeps one
/// (ConvexPolyhedron::edge_faces), else from the counter-clockwise face loops. Returns the count,
/// or -1 if the loops do not close into a convex polyhedron (an edge without a twin).
template <Polytope P>
int sat_edges(const P& p, std::array<SatEdge, sat_max_edges>& edges) {
  if constexpr (requires { p.edges()[0][1]; p.edge_faces()[0][1]; }) {
    const auto& vertex_pairs = p.edges();
    const auto& face_pairs = p.edge_faces();
    if (vertex_pairs.size() > sat_max_edges || face_pairs.size() != vertex_pairs.size()) return -1;
    for (std::size_t e = 0; e < vertex_pairs.size(); ++e) {
      edges[e] = {static_cast<int>(vertex_pairs[e][0]), static_cast<int>(vertex_pairs[e][1]),
                  static_cast<int>(face_pairs[e][0]), static_cast<int>(face_pairs[e][1])};
    }
    return static_cast<int>(vertex_pairs.size());
  } else {
    return sat_edges_from_loops(p, edges);
  }
}

/// Plane offset of face f: the shape's own table when it has one, else from a vertex of the face.
template <Polytope P>
double sat_face_offset(const P& p, std::size_t f) {
  if constexpr (requires { p.face_offsets()[0]; }) {
    return static_cast<double>(p.face_offsets()[f]);
  } else {
    return Vec3(p.face_normals()[f]).dot(Vec3(p.vertices()[static_cast<std::size_t>(p.faces()[f][0])]));
  }
}

/// Do the Gauss-map arcs a-b and c-d (unit normals) cross? From the triple products
/// cba = c . (b x a), dba = d . (b x a), adc = a . (d x c), bdc = b . (d x c) (Gregorius 2013):
/// the two arcs lie on opposite sides of each other's great circle, in the same hemisphere.
inline bool is_minkowski_face(double cba, double dba, double adc, double bdc) {
  return cba * dba < 0.0 && adc * bdc < 0.0 && cba * bdc > 0.0;
}
/// The same for the arcs themselves; b_x_a = b x a, d_x_c = d x c.
inline bool is_minkowski_face(const Vec3& a, const Vec3& b, const Vec3& b_x_a, const Vec3& c,
                              const Vec3& d, const Vec3& d_x_c) {
  return is_minkowski_face(c.dot(b_x_a), d.dot(b_x_a), a.dot(d_x_c), b.dot(d_x_c));
}

/// Which pair of features gave the minimum: a face of A (B's deepest vertices against it), a
/// face of B, or an edge of each.
enum class SatFeature { face_of_a, face_of_b, edge_pair };

/// Outcome of the separating-axis test in A's body frame.
struct SatResult {
  bool separated = true;
  bool valid = true;            // false: ill-formed face loops (use another method)
  double depth = 0.0;           // min h_D over the axes (> 0 when overlapping)
  Vec3 axis = Vec3::UnitX();    // unit, A's body frame, from A to B
  SatFeature feature = SatFeature::face_of_a;
  int face = -1;                // the face, for face_of_a / face_of_b
  SatEdge edge_a{}, edge_b{};   // the edges, for edge_pair
};

/// The gap of D along the cross product of an edge of A (faces na0, na1; direction_a = na1 x na0;
/// a vertex pa) and an edge of B (direction_b in the negated Gauss map; a vertex pb), when their
/// Gauss-map arcs cross: only then is the axis a face normal of D and pa, pb its support points.
/// cba, dba: the arc ends of B against direction_a. False when the pair is no face of D.
inline bool edge_pair_gap(const Vec3& na0, const Vec3& na1, const Vec3& direction_a, double cba, double dba,
                          const Vec3& direction_b, const Vec3& pa, const Vec3& pb, double& gap, Vec3& axis) {
  if (!(cba * dba < 0.0)) return false;  // most pairs fail here: skip the other two products
  if (!is_minkowski_face(cba, dba, na0.dot(direction_b), na1.dot(direction_b))) return false;
  axis = direction_a.cross(direction_b);
  const double length = axis.norm();
  if (!(length > 1e-12 * direction_a.norm() * direction_b.norm())) return false;
  axis /= length;
  if (axis.dot(pa) < 0.0) axis = -axis;  // outward from A: A's centroid is interior
  gap = axis.dot(pa - pb);
  return true;
}

/// Whether min over unit u on the shorter great arc from n0 to n1 (unit, not opposite) of
/// u . w, plus `offset`, may be at most `limit`: the arc's ends first (the common answer), then
/// the circle's minimum -|w_perp| when it lies on the arc.
inline bool arc_may_reach(const Vec3& n0, const Vec3& n1, const Vec3& w, double offset, double limit) {
  if (!(std::min(n0.dot(w), n1.dot(w)) + offset > limit)) return true;
  const Vec3 c = n0.cross(n1);
  // The circle's minimiser -w_perp lies on the arc when it is past n0 and before n1 around c.
  if (c.dot(n0.cross(w)) <= 0.0 && c.dot(w.cross(n1)) <= 0.0) {
    const double cc = c.squaredNorm();
    const double along = cc > 0.0 ? w.dot(c) * w.dot(c) / cc : 0.0;
    return !(offset - std::sqrt(std::max(0.0, w.squaredNorm() - along)) > limit);
  }
  return false;
}

/// Radius of a ball about the body origin inside p (its least face offset), or 0 when the origin
/// is not strictly inside or the offsets are not finite (no bound then).
template <Polytope P>
double sat_inner_radius(const P& p) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < p.faces().size(); ++f) least = std::min(least, sat_face_offset(p, f));
  return least > 0.0 && std::isfinite(least) ? least : 0.0;
}

/// Separating-axis test of polytope A (at the origin of its frame, identity rotation) against
/// polytope B given in A's frame by rotation `r` and centroid `t`.
///
/// Axes are numbered: faces of A, then faces of B, then edge pairs i * (edges of B) + j. The
/// result is the least gap, ties to the lower number, so it does not depend on the order in which
/// axes are visited. `hint`, when given, names the axis that last decided the pair (the one that
/// separated it, or the one of least overlap; -1 none) and is tried first: a separating one ends
/// the test at once, a touching one starts the minimum low so that the edge bounds below skip more
/// edges. Either way the result is the same bits as without it; the test stores its deciding axis.
///
/// Pruning (exact): h_B(-u) >= r_B - u . t for a ball of B's inner radius r_B about its centroid
/// t, and h_A(u) >= r_A. So A's face f has a gap of at least o_f - n_f . t + r_B, and on edge i's
/// Gauss arc, where h_A(u) = u . p_i, every axis of edge i has a gap of at least min over the arc
/// of u . (p_i - t) + r_B; likewise for B. A face or edge whose bound is above the least gap found
/// so far (with a rounding margin) cannot give the minimum and is skipped.
// Flattened: at -O2 g++ calls Eigen's 3-vector dot and product out of line here, a third of the
// time of a touching pair. Inlining keeps every operation, so the same bits.
template <Polytope A, Polytope B>
[[gnu::flatten]] SatResult polytope_sat_local(const A& a, const B& b, const Mat3& r, const Vec3& t,
                                              int* hint = nullptr) {
  SatResult result;
  const auto& va = a.vertices();
  const auto& vb_body = b.vertices();
  const auto& na = a.face_normals();
  const auto& nb_body = b.face_normals();
  const std::size_t count_va = va.size();
  const std::size_t count_vb = vb_body.size();
  const std::size_t count_fa = a.faces().size();
  const std::size_t count_fb = b.faces().size();

  std::array<Vec3, sat_max_vertices> vb;
  for (std::size_t i = 0; i < count_vb; ++i) vb[i] = r * Vec3(vb_body[i]) + t;

  // Most broadphase candidates are apart, and the centre line separates many of them: test it
  // first (any axis on which the projections do not meet proves separation).
  {
    double reach_a = -std::numeric_limits<double>::infinity();
    double reach_b = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < count_va; ++i) reach_a = std::max(reach_a, t.dot(Vec3(va[i])));
    for (std::size_t i = 0; i < count_vb; ++i) reach_b = std::min(reach_b, t.dot(vb[i]));
    if (reach_a < reach_b) return result;
  }

  // h_D(n) = o_A - min_vB n . vB for A's face f.
  const auto face_a_gap = [&](std::size_t f) {
    const Vec3 n = na[f];
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < count_vb; ++i) lowest = std::min(lowest, n.dot(vb[i]));
    return sat_face_offset(a, f) - lowest;
  };
  // B's face normal m in A's frame; u = -m, h_D(u) = o_B + m . t - min_vA m . vA.
  const auto face_b_normal = [&](std::size_t f) { return Vec3(r * Vec3(nb_body[f])); };
  const auto face_b_gap = [&](std::size_t f, const Vec3& m) {
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < count_va; ++i) lowest = std::min(lowest, m.dot(Vec3(va[i])));
    return sat_face_offset(b, f) + m.dot(t) - lowest;
  };
  std::array<SatEdge, sat_max_edges> ea;
  std::array<SatEdge, sat_max_edges> eb;
  int count_ea = -2, count_eb = -2;  // -2: not listed yet
  const auto list_edges = [&] {
    if (count_ea == -2) {
      count_ea = sat_edges(a, ea);
      count_eb = sat_edges(b, eb);
    }
    return count_ea >= 0 && count_eb >= 0;
  };
  const std::size_t first_edge_axis = count_fa + count_fb;
  const auto edge_axis = [&](int i, int j) {
    return first_edge_axis + static_cast<std::size_t>(i) * static_cast<std::size_t>(count_eb) + static_cast<std::size_t>(j);
  };
  const auto remember = [&](std::size_t axis) {
    if (hint != nullptr) *hint = static_cast<int>(axis);
  };

  double best = std::numeric_limits<double>::infinity();
  std::size_t best_index = std::numeric_limits<std::size_t>::max();
  Vec3 best_axis = Vec3::UnitX();
  // The least (gap, axis number): the same winner in any visiting order.
  const auto better = [&](double h, std::size_t index) { return h < best || (h == best && index < best_index); };
  const auto take_face_a = [&](double h, std::size_t f) {
    best = h;
    best_index = f;
    best_axis = na[f];
    result.feature = SatFeature::face_of_a;
    result.face = static_cast<int>(f);
  };
  const auto take_face_b = [&](double h, std::size_t f, const Vec3& m) {
    best = h;
    best_index = count_fa + f;
    best_axis = -m;
    result.feature = SatFeature::face_of_b;
    result.face = static_cast<int>(f);
  };
  const auto take_edges = [&](double h, int i, int j, const Vec3& axis) {
    best = h;
    best_index = edge_axis(i, j);
    best_axis = axis;
    result.feature = SatFeature::edge_pair;
    result.edge_a = ea[i];
    result.edge_b = eb[j];
  };

  if (hint != nullptr && *hint >= 0) {
    const auto h_axis = static_cast<std::size_t>(*hint);
    if (h_axis < count_fa) {
      const double h = face_a_gap(h_axis);
      if (h < 0.0) return result;
      take_face_a(h, h_axis);
    } else if (h_axis < first_edge_axis) {
      const std::size_t f = h_axis - count_fa;
      const Vec3 m = face_b_normal(f);
      const double h = face_b_gap(f, m);
      if (h < 0.0) return result;
      take_face_b(h, f, m);
    } else if (list_edges() && count_eb > 0) {
      const std::size_t pair = h_axis - first_edge_axis;
      const auto i = static_cast<int>(pair / static_cast<std::size_t>(count_eb));
      const auto j = static_cast<int>(pair % static_cast<std::size_t>(count_eb));
      if (i < count_ea) {
        // The same expressions as the edge loop below, so the same bits.
        const Vec3 na0 = na[ea[i].face0], na1 = na[ea[i].face1];
        const Vec3 direction_a = na1.cross(na0);
        const Vec3 nb0 = face_b_normal(eb[j].face0), nb1 = face_b_normal(eb[j].face1);
        double h = 0.0;
        Vec3 axis;
        if (edge_pair_gap(na0, na1, direction_a, -nb0.dot(direction_a), -nb1.dot(direction_a), nb1.cross(nb0),
                          va[ea[i].vertex0], vb[eb[j].vertex0], h, axis)) {
          if (h < 0.0) return result;
          take_edges(h, i, j, axis);
        }
      }
    }
  }

  // The margin covers rounding of the bounds and of the gaps (1e-9 of the lengths involved).
  const double inner_a = sat_inner_radius(a), inner_b = sat_inner_radius(b);
  const double margin_a = 1e-9 * (t.norm() + a.bounding_radius() + b.bounding_radius());
  for (std::size_t f = 0; f < count_fa; ++f) {
    if (sat_face_offset(a, f) - Vec3(na[f]).dot(t) + inner_b - margin_a > best) continue;
    const double h = face_a_gap(f);
    if (h < 0.0) {
      remember(f);
      return result;
    }
    if (better(h, f)) take_face_a(h, f);
  }
  std::array<Vec3, sat_max_faces> nb;
  for (std::size_t f = 0; f < count_fb; ++f) {
    const Vec3 m = face_b_normal(f);
    nb[f] = m;
    if (sat_face_offset(b, f) + m.dot(t) + inner_a - margin_a > best) continue;
    const double h = face_b_gap(f, m);
    if (h < 0.0) {
      remember(count_fa + f);
      return result;
    }
    if (better(h, count_fa + f)) take_face_b(h, f, m);
  }

  // Edge pairs whose Gauss-map arcs cross.
  if (!list_edges()) {
    result.valid = false;
    return result;
  }
  // Edges whose bound could still beat `best` (>= 0 here: a negative gap has returned).
  const double limit = best + margin_a;
  std::array<int, sat_max_edges> live_b;
  int count_live_b = 0;
  // B's Gauss map is negated for D = A - B; its arc ends are -c, -d and (-d) x (-c) = d x c.
  std::array<Vec3, sat_max_edges> direction_b;  // contiguous for the loop
  for (int j = 0; j < count_eb; ++j) {
    const Vec3& pb = vb[eb[j].vertex0];
    // h_B(-u) = v . pb for v = -u on B's arc, h_A(u) >= inner_a.
    if (!arc_may_reach(nb[eb[j].face0], nb[eb[j].face1], pb, inner_a, limit)) continue;
    direction_b[count_live_b] = nb[eb[j].face1].cross(nb[eb[j].face0]);
    live_b[count_live_b++] = j;
  }
  for (int i = 0; i < count_ea && count_live_b > 0; ++i) {
    const Vec3 na0 = na[ea[i].face0];
    const Vec3 na1 = na[ea[i].face1];
    const Vec3 pa = va[ea[i].vertex0];
    if (!arc_may_reach(na0, na1, Vec3(pa - t), inner_b, limit)) continue;
    const Vec3 direction_a = na1.cross(na0);
    // c . (b x a) and d . (b x a) with c, d = -nb take one product per face of B, not two per
    // edge: the same bits, as negation is exact.
    std::array<double, sat_max_faces> side;
    for (std::size_t f = 0; f < count_fb; ++f) side[f] = -nb[f].dot(direction_a);
    for (int k = 0; k < count_live_b; ++k) {
      const int j = live_b[k];
      double h = 0.0;
      Vec3 axis;
      if (!edge_pair_gap(na0, na1, direction_a, side[eb[j].face0], side[eb[j].face1], direction_b[k], pa,
                         vb[eb[j].vertex0], h, axis)) {
        continue;
      }
      if (h < 0.0) {
        remember(edge_axis(i, j));
        return result;
      }
      if (better(h, edge_axis(i, j))) take_edges(h, i, j, axis);
    }
  }
  remember(best_index);  // touching: the axis of least overlap starts the next test
  result.separated = !(best > 0.0);
  result.depth = best;
  result.axis = best_axis;
  return result;
}

/// Closest points of segments p0-p1 and q0-q1 (Ericson, Real-Time Collision Detection, 5.1.9).
inline std::pair<Vec3, Vec3> closest_points_of_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                                        const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double c = d1.dot(r), b = d1.dot(d2);
  const double denominator = a * e - b * b;  // >= 0; 0 for parallel edges
  double s = denominator > 1e-14 * a * e ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
  double u = (b * s + f) / e;
  if (u < 0.0) {
    u = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (u > 1.0) {
    u = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return {p0 + s * d1, q0 + u * d2};
}

/// Contact point, in A's body frame, of an overlap found by polytope_sat_local with the same
/// arguments: the centre of the contact patch. For a face axis the other body's most opposed
/// face is clipped to the reference face's prism (Sutherland-Hodgman) and its points below
/// the reference plane are averaged, weighted by contact_patch_weight of their depth and lifted
/// to mid-depth; for an edge pair, the midpoint of the edges' closest points.
///
/// Why not the deepest vertex: in face-to-face contact which vertex is deepest flips with tiny
/// rotations, so the force point, and the torque, would jump across the face and pump energy
/// into the packing (an overlap grew from 0.5% to 30% of the radius within a few steps in the
/// compaction of octahedra). The weights make the point move continuously: a point that starts
/// to penetrate enters with weight zero.
template <Polytope A, Polytope B>
[[gnu::flatten]] Vec3 polytope_contact_point_local(const A& a, const B& b, const Mat3& r, const Vec3& t,
                                  const SatResult& sat) {
  const auto vertex_a = [&](int i) { return Vec3(a.vertices()[static_cast<std::size_t>(i)]); };
  const auto vertex_b = [&](int i) { return Vec3(r * Vec3(b.vertices()[static_cast<std::size_t>(i)]) + t); };
  const Vec3& n = sat.axis;
  if (sat.feature == SatFeature::edge_pair) {
    const auto [on_a, on_b] = closest_points_of_segments(vertex_a(sat.edge_a.vertex0), vertex_a(sat.edge_a.vertex1),
                                                         vertex_b(sat.edge_b.vertex0), vertex_b(sat.edge_b.vertex1));
    return 0.5 * (on_a + on_b);
  }
  const bool reference_is_a = sat.feature == SatFeature::face_of_a;
  // Reference face: outward normal, plane offset and loop; incident face: the other body's face
  // whose normal is most opposed to the reference normal.
  const Vec3 reference_normal = reference_is_a ? n : Vec3(-n);
  std::array<Vec3, sat_max_vertices> reference;
  std::size_t reference_count = 0;
  const auto& reference_loop = reference_is_a ? a.faces()[static_cast<std::size_t>(sat.face)]
                                              : b.faces()[static_cast<std::size_t>(sat.face)];
  for (const auto i : reference_loop) {
    reference[reference_count++] = reference_is_a ? vertex_a(static_cast<int>(i)) : vertex_b(static_cast<int>(i));
  }
  const double reference_offset =
      reference_is_a ? sat_face_offset(a, static_cast<std::size_t>(sat.face))
                     : sat_face_offset(b, static_cast<std::size_t>(sat.face)) + reference_normal.dot(t);

  std::array<Vec3, 2 * sat_max_vertices> polygon;
  std::array<Vec3, 2 * sat_max_vertices> clipped;
  std::size_t count = 0;
  {
    const auto& faces = reference_is_a ? b.faces() : a.faces();
    const auto& normals = reference_is_a ? b.face_normals() : a.face_normals();
    std::size_t incident = 0;
    double most_opposed = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const Vec3 m = reference_is_a ? Vec3(r * Vec3(normals[f])) : Vec3(normals[f]);
      const double alignment = m.dot(reference_normal);
      if (alignment < most_opposed) {
        most_opposed = alignment;
        incident = f;
      }
    }
    for (const auto i : faces[incident]) {
      polygon[count++] = reference_is_a ? vertex_b(static_cast<int>(i)) : vertex_a(static_cast<int>(i));
    }
  }
  // Clip to the side planes (edge x normal points out of a counter-clockwise loop).
  for (std::size_t k = 0; k < reference_count && count > 0; ++k) {
    const Vec3& q = reference[k];
    const Vec3 side = (reference[(k + 1) % reference_count] - q).cross(reference_normal);
    std::size_t kept = 0;
    for (std::size_t j = 0; j < count; ++j) {
      const Vec3& p0 = polygon[j];
      const Vec3& p1 = polygon[(j + 1) % count];
      const double s0 = side.dot(p0 - q);
      const double s1 = side.dot(p1 - q);
      if (s0 <= 0.0) clipped[kept++] = p0;
      if ((s0 < 0.0 && s1 > 0.0) || (s0 > 0.0 && s1 < 0.0)) {
        clipped[kept++] = p0 + (s0 / (s0 - s1)) * (p1 - p0);
      }
    }
    std::copy_n(clipped.begin(), kept, polygon.begin());
    count = kept;
  }
  double deepest = 0.0;
  for (std::size_t j = 0; j < count; ++j) {
    deepest = std::max(deepest, reference_offset - reference_normal.dot(polygon[j]));
  }
  Vec3 weighted = Vec3::Zero();
  double weight = 0.0;
  for (std::size_t j = 0; j < count; ++j) {
    const double below = reference_offset - reference_normal.dot(polygon[j]);
    if (below > 0.0) {
      const double w = contact_patch_weight(below, deepest);
      weighted += w * (polygon[j] + 0.5 * below * reference_normal);
      weight += w;
    }
  }
  if (weight > 0.0 && weighted.allFinite()) return weighted / weight;
  // No incident point inside the reference prism (a vertex or an edge grazing the face's rim):
  // midway between the deepest vertices.
  Vec3 deepest_a = vertex_a(0), deepest_b = vertex_b(0);
  for (std::size_t i = 1; i < a.vertices().size(); ++i) {
    if (n.dot(vertex_a(static_cast<int>(i))) > n.dot(deepest_a)) deepest_a = vertex_a(static_cast<int>(i));
  }
  for (std::size_t i = 1; i < b.vertices().size(); ++i) {
    if (n.dot(vertex_b(static_cast<int>(i))) < n.dot(deepest_b)) deepest_b = vertex_b(static_cast<int>(i));
  }
  return 0.5 * (deepest_a + deepest_b);
}

}  // namespace grainpack::detail
