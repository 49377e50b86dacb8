// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// The only file of grainpack that includes qhull (reentrant API, qhull 2020.2).

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>  // cross()
#include <libqhull_r/libqhull_r.h>

#include "grainpack/detail/validate.hpp"
#include "grainpack/shapes/concepts.hpp"

namespace grainpack::detail {

/// Convex hull as the indices of the input points that are its vertices, and faces (indices into
/// `vertex_indices`) listed counter-clockwise seen from outside; coplanar facets are merged into
/// polygons.
struct ConvexHull {
  std::vector<int> vertex_indices;
  std::vector<std::vector<int>> faces;
};

/// One qhull run: owns the qhull state and the in-memory stream its messages go to, and frees
/// both on every path (qh_freeqhull + qh_memfreeshort, as qhull's user_eg_r.c does).
class QhullSession {
 public:
  QhullSession() : qh_(std::make_unique<qhT>()) {
    messages_ = open_memstream(&message_buffer_, &message_size_);
    if (messages_ == nullptr) throw std::bad_alloc();
    qh_zero(qh_.get(), messages_);
  }
  QhullSession(const QhullSession&) = delete;
  QhullSession& operator=(const QhullSession&) = delete;
  ~QhullSession() {
    qh_freeqhull(qh_.get(), !qh_ALL);
    int remaining_long = 0;
    int total_long = 0;
    qh_memfreeshort(qh_.get(), &remaining_long, &total_long);
    std::fclose(messages_);
    std::free(message_buffer_);
  }

  /// Runs qhull on `count` 3-d points (x0 y0 z0 x1 ...); returns qhull's exit code (0 = success).
  /// qhull longjmps to its own setjmp inside qh_new_qhull, so no C++ frame is ever skipped.
  int run(double* coordinates, int count) {
    // Default options: pre-merge (C-0) of coplanar and concave facets, so a cube has 6 faces.
    char command[] = "qhull";
    return qh_new_qhull(qh_.get(), 3, count, coordinates, False, command, nullptr, messages_);
  }
  qhT* get() { return qh_.get(); }
  std::string messages() {
    std::fflush(messages_);
    return message_buffer_ == nullptr ? std::string() : std::string(message_buffer_, message_size_);
  }

 private:
  std::unique_ptr<qhT> qh_;
  std::FILE* messages_ = nullptr;
  char* message_buffer_ = nullptr;
  std::size_t message_size_ = 0;
};

/// First lines of a qhull message, for an exception text.
template <class = void>  // a template: compiled only where called
std::string qhull_message_excerpt(const std::string& message) {
  constexpr std::size_t max_length = 600;
  std::string excerpt = message.substr(0, max_length);
  while (!excerpt.empty() && (excerpt.back() == '\n' || excerpt.back() == ' ')) excerpt.pop_back();
  for (char& c : excerpt) {
    if (c == '\n') c = ' ';
  }
  return excerpt.empty() ? std::string("(no message)") : excerpt;
}

/// Orders the boundary edges of one facet into a cycle of vertex indices; empty if they do not
/// form a single simple cycle.
template <class = void>  // a template: compiled only where called
std::vector<int> chain_ridges(const std::vector<std::pair<int, int>>& ridges) {
  std::vector<int> cycle;
  if (ridges.size() < 3) return cycle;
  std::vector<bool> used(ridges.size(), false);
  cycle.push_back(ridges[0].first);
  int current = ridges[0].second;
  used[0] = true;
  for (std::size_t step = 1; step < ridges.size(); ++step) {
    cycle.push_back(current);
    bool found = false;
    for (std::size_t r = 0; r < ridges.size(); ++r) {
      if (used[r]) continue;
      if (ridges[r].first == current || ridges[r].second == current) {
        current = ridges[r].first == current ? ridges[r].second : ridges[r].first;
        used[r] = true;
        found = true;
        break;
      }
    }
    if (!found) return {};
  }
  if (current != cycle.front()) return {};
  return cycle;
}

/// Convex hull of `points` by qhull. Every qhull failure becomes std::invalid_argument naming
/// `where` and quoting qhull's message. Callers check finiteness and degeneracy first, for
/// clearer messages, and pass coordinates of order 1 (qhull's determinants overflow for
/// coordinates near 1e100).
template <class = void>  // a template: compiled only where called
ConvexHull convex_hull(std::span<const Vec3> points, std::string_view where) {
  if (points.size() > static_cast<std::size_t>(1 << 30)) {
    throw_invalid(where, "point count", static_cast<double>(points.size()), "at most 2^30");
  }
  const int count = static_cast<int>(points.size());
  std::vector<double> coordinates;
  coordinates.reserve(3 * points.size());
  for (const Vec3& p : points) coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});

  QhullSession session;
  const int exit_code = session.run(coordinates.data(), count);
  if (exit_code != 0) {
    throw_invalid(where, "qhull failed (exit code " + std::to_string(exit_code) +
                             "): " + qhull_message_excerpt(session.messages()));
  }
  qhT* qh = session.get();

  // Pointer walks only from here on: qhull routines could call qh_errexit, which exits the
  // process once qh_new_qhull has returned.
  ConvexHull hull;
  std::vector<int> index_of_vertex_id(qh->vertex_id + 1, -1);
  vertexT* vertex = nullptr;
  FORALLvertices {
    const std::ptrdiff_t offset = vertex->point - qh->first_point;
    const std::ptrdiff_t point_index = offset / 3;
    if (offset < 0 || offset % 3 != 0 || point_index >= count || vertex->id > qh->vertex_id) {
      throw_invalid(where, "qhull returned a vertex that is not an input point");
    }
    index_of_vertex_id[vertex->id] = static_cast<int>(hull.vertex_indices.size());
    hull.vertex_indices.push_back(static_cast<int>(point_index));
  }
  const auto index_of = [&](const vertexT* v) {
    const int index = v->id <= qh->vertex_id ? index_of_vertex_id[v->id] : -1;
    if (index < 0) throw_invalid(where, "qhull returned a facet with an unknown vertex");
    return index;
  };

  facetT* facet = nullptr;
  FORALLfacets {
    std::vector<int> polygon;
    if (facet->simplicial) {
      vertex = nullptr;
      vertexT** vertexp = nullptr;
      FOREACHvertex_(facet->vertices) polygon.push_back(index_of(vertex));
    } else {
      std::vector<std::pair<int, int>> ridge_edges;
      ridgeT* ridge = nullptr;
      ridgeT** ridgep = nullptr;
      FOREACHridge_(facet->ridges) {
        ridge_edges.emplace_back(index_of(SETfirstt_(ridge->vertices, vertexT)),
                                 index_of(SETsecondt_(ridge->vertices, vertexT)));
      }
      polygon = chain_ridges(ridge_edges);
    }
    if (polygon.size() < 3) {
      throw_invalid(where, "qhull returned a facet whose edges do not form a polygon");
    }
    // Orient counter-clockwise seen from outside: Newell's vector along qhull's outward normal.
    Vec3 newell = Vec3::Zero();
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const auto point_of = [&](int k) -> const Vec3& {
        return points[static_cast<std::size_t>(hull.vertex_indices[static_cast<std::size_t>(k)])];
      };
      const Vec3& a = point_of(polygon[i]);
      const Vec3& b = point_of(polygon[(i + 1) % polygon.size()]);
      newell += a.cross(b);
    }
    const Vec3 outward(facet->normal[0], facet->normal[1], facet->normal[2]);
    if (newell.dot(outward) < 0.0) std::reverse(polygon.begin() + 1, polygon.end());
    hull.faces.push_back(std::move(polygon));
  }
  return hull;
}

}  // namespace grainpack::detail

// qhull's generic-named macros stay out of every file that includes this one. Nothing after this
// point uses qhull, and no other grainpack header includes it.
#undef True
#undef False
#undef boolT
#undef realT
#undef coordT
#undef pointT
#undef flagT
#undef REALfloat
#undef REALmax
#undef REALmin
#undef REALepsilon
#undef COUNTmax
#undef getid_
#undef otherfacet_
#undef MAYdebugx
#undef MSG_ERROR
#undef MSG_FIX
#undef MSG_MAXLEN
#undef MSG_OUTPUT
#undef MSG_QHULL_ERROR
#undef MSG_STDERR
#undef MSG_TRACE0
#undef MSG_TRACE1
#undef MSG_TRACE2
#undef MSG_TRACE3
#undef MSG_TRACE4
#undef MSG_TRACE5
#undef MSG_WARNING
#undef FORALLfacets
#undef FORALLpoint_
#undef FORALLpoints
#undef FORALLvertices
#undef FOREACHelem_
#undef FOREACHfacet_
#undef FOREACHfacet_i_
#undef FOREACHneighbor_
#undef FOREACHneighbor_i_
#undef FOREACHpoint_
#undef FOREACHpoint_i_
#undef FOREACHridge_
#undef FOREACHridge_i_
#undef FOREACHset_
#undef FOREACHsetelement_
#undef FOREACHsetelement_i_
#undef FOREACHsetelementreverse12_
#undef FOREACHsetelementreverse_
#undef FOREACHvertex_
#undef FOREACHvertex_i_
#undef SETaddr_
#undef SETelem_
#undef SETelemaddr_
#undef SETelemsize
#undef SETelemt_
#undef SETempty_
#undef SETfirst_
#undef SETfirstt_
#undef SETindex_
#undef SETref_
#undef SETreturnsize_
#undef SETsecond_
#undef SETsecondt_
#undef SETsizeaddr_
#undef SETtruncate_
#undef wadd_
#undef wmax_
#undef wmin_
#undef wval_
#undef wwadd_
#undef wwmax_
#undef wwval_
#undef zadd_
#undef zdef_
#undef zinc_
#undef zmax_
#undef zmin_
#undef zval_
#undef zzadd_
#undef zzdef_
#undef zzinc_
#undef zzval_
