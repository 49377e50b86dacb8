// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Particle surfaces as Wavefront OBJ and STL (binary or ASCII) files: one file with all the
// particles of a structure, or one file per particle; and readers for both, so files written
// here (or by a CAD or meshing tool) read back as TriangleMesh. Meshes come from a MeshCache:
// tessellated once per distinct shape, then placed by each particle's pose.
//
// STL holds triangles only (no shared vertices); the reader merges vertices with identical
// coordinates. Binary STL stores float32 coordinates (relative rounding 6e-8); ASCII STL and
// OBJ are written with the shortest text that reads back as the same double. Lengths are the
// structure's, SI metres for a World (stated in the OBJ comment and the binary STL header).
// A scanned grain arrives as a surface (OBJ, STL) or as a point cloud (read_point_cloud: x y z
// per line, as scanners export XYZ or CSV); ConvexPolyhedron::from_points of either's points is
// the grain as a convex particle.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "grainpack/analysis/structure.hpp"
#include "grainpack/detail/validate.hpp"
#include "grainpack/io/detail/files.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "grainpack/shapes/pose.hpp"

namespace grainpack {

/// The mesh with its vertices moved from the body frame to the world by `pose`.
inline TriangleMesh posed_mesh(const TriangleMesh& body_mesh, const Pose& pose) {
  TriangleMesh out;
  out.triangles = body_mesh.triangles;
  out.vertices.reserve(body_mesh.vertices.size());
  const Mat3 rotation = pose.orientation.normalized().toRotationMatrix();
  for (const Vec3& p : body_mesh.vertices) out.vertices.push_back(pose.position + rotation * p);
  return out;
}

/// Calls f(body_mesh, record) for every particle of the view, with the body-frame mesh of its
/// shape from `cache` (a StructureMeshCache of the view's shape types).
template <class View, class Cache, class F>
void for_each_particle_mesh(const View& view, Cache& cache, F&& f) {
  view.for_each_particle([&](const auto& shape, const ParticleRecord& r) { f(cache.mesh(shape), r); });
}

/// All particle surfaces of a structure in one world-frame mesh (each particle a closed
/// component), and the dense particle index of each triangle.
struct StructureMesh {
  TriangleMesh mesh;
  std::vector<std::size_t> triangle_particle;
};

template <StructureSource Source>
StructureMesh structure_mesh(const Source& source, const MeshOptions& options = {}) {
  const auto view = structure_of(source);
  mesh_cache_t<decltype(view)> cache(options);
  StructureMesh out;
  for_each_particle_mesh(view, cache, [&](const TriangleMesh& body, const ParticleRecord& r) {
    const int base = static_cast<int>(out.mesh.vertices.size());
    const TriangleMesh placed = posed_mesh(body, r.pose);
    out.mesh.vertices.insert(out.mesh.vertices.end(), placed.vertices.begin(), placed.vertices.end());
    for (const auto& t : placed.triangles) {
      out.mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
      out.triangle_particle.push_back(r.index);
    }
  });
  return out;
}

/// STL flavours.
enum class StlFormat { binary, ascii };

namespace detail {

/// Structures are written in their own lengths: SI metres for a World, as every writer of io/.
inline constexpr std::string_view structure_length_unit = "length unit: m";

inline void append_vector(std::string& out, const Vec3& v) {
  append_number(out, v.x());
  out += ' ';
  append_number(out, v.y());
  out += ' ';
  append_number(out, v.z());
}

/// OBJ text of one mesh as object `name`, vertex numbers starting after `vertex_offset`.
inline void append_obj_object(std::string& out, const TriangleMesh& mesh, std::string_view name,
                              std::size_t vertex_offset) {
  out += "o ";
  out += name;
  out += '\n';
  for (const Vec3& p : mesh.vertices) {
    out += "v ";
    append_vector(out, p);
    out += '\n';
  }
  for (const auto& t : mesh.triangles) {
    out += 'f';
    for (const int i : t) {
      out += ' ';
      append_number(out, vertex_offset + static_cast<std::size_t>(i) + 1);  // OBJ counts from 1
    }
    out += '\n';
  }
}

inline Vec3 triangle_normal(const TriangleMesh& mesh, const std::array<int, 3>& t) {
  const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
  const Vec3 n = (mesh.vertices[static_cast<std::size_t>(t[1])] - a)
                     .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a);
  const double length = n.norm();
  return length > 0.0 ? Vec3(n / length) : Vec3::Zero();
}

inline void append_le32(std::string& out, std::uint32_t value) {
  char bytes[4];
  for (int k = 0; k < 4; ++k) bytes[k] = static_cast<char>((value >> (8 * k)) & 0xFFu);
  out.append(bytes, 4);
}

inline void append_float32(std::string& out, double value) {
  append_le32(out, std::bit_cast<std::uint32_t>(static_cast<float>(value)));
}

inline void append_stl_triangles(std::string& out, const TriangleMesh& mesh, StlFormat format) {
  for (const auto& t : mesh.triangles) {
    const Vec3 n = triangle_normal(mesh, t);
    if (format == StlFormat::binary) {
      for (int k = 0; k < 3; ++k) append_float32(out, n[k]);
      for (const int i : t) {
        for (int k = 0; k < 3; ++k) append_float32(out, mesh.vertices[static_cast<std::size_t>(i)][k]);
      }
      out.append(2, '\0');  // attribute byte count
    } else {
      out += "facet normal ";
      append_vector(out, n);
      out += "\n outer loop\n";
      for (const int i : t) {
        out += "  vertex ";
        append_vector(out, mesh.vertices[static_cast<std::size_t>(i)]);
        out += '\n';
      }
      out += " endloop\nendfacet\n";
    }
  }
}

inline std::string stl_text(const std::vector<const TriangleMesh*>& meshes, StlFormat format,
                            std::string_view solid_name) {
  std::string out;
  std::size_t triangles = 0;
  for (const TriangleMesh* m : meshes) {
    check_mesh_indices(*m, "write_stl");
    triangles += m->triangles.size();
  }
  if (format == StlFormat::binary) {
    if (triangles > 0xFFFFFFFFu) throw_invalid("write_stl", "more than 2^32 - 1 triangles");
    std::string header = "grainpack binary STL ";
    header += solid_name;
    header.resize(80, ' ');
    out += header;
    append_le32(out, static_cast<std::uint32_t>(triangles));
    out.reserve(84 + 50 * triangles);
  } else {
    out += "solid ";
    out += solid_name;
    out += '\n';
  }
  for (const TriangleMesh* m : meshes) append_stl_triangles(out, *m, format);
  if (format == StlFormat::ascii) {
    out += "endsolid ";
    out += solid_name;
    out += '\n';
  }
  return out;
}

inline void write_text_file(std::string_view where, const std::filesystem::path& path,
                            const std::string& content, bool binary) {
  std::ofstream out = open_output(where, path, binary);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  close_output(where, path, out);
}

/// Merges vertices with bit-identical coordinates (STL repeats them per triangle).
class VertexWelder {
 public:
  int index(const Vec3& p) {
    const std::array<double, 3> key{p.x() == 0.0 ? 0.0 : p.x(), p.y() == 0.0 ? 0.0 : p.y(),
                                    p.z() == 0.0 ? 0.0 : p.z()};
    const auto [it, inserted] = map_.emplace(key, static_cast<int>(vertices_.size()));
    if (inserted) vertices_.push_back(p);
    return it->second;
  }
  std::vector<Vec3> take() { return std::move(vertices_); }

 private:
  std::map<std::array<double, 3>, int> map_;
  std::vector<Vec3> vertices_;
};

}  // namespace detail

/// Writes `mesh` as an OBJ file with one object. std::runtime_error naming the path on failure.
inline void write_obj(const std::filesystem::path& path, const TriangleMesh& mesh,
                      std::string_view object_name = "particle") {
  detail::check_mesh_indices(mesh, "write_obj");
  std::string text = "# grainpack OBJ\n";
  detail::append_obj_object(text, mesh, object_name, 0);
  detail::write_text_file("write_obj", path, text, false);
}

/// Writes every particle surface of `source` into one OBJ file, as objects particle_<id>.
template <StructureSource Source>
void write_obj(const std::filesystem::path& path, const Source& source, const MeshOptions& options = {}) {
  const auto view = structure_of(source);
  mesh_cache_t<decltype(view)> cache(options);
  std::string text = "# grainpack OBJ: " + std::to_string(view.size()) + " particles; " +
                     std::string(detail::structure_length_unit) + "\n";
  std::size_t offset = 0;
  for_each_particle_mesh(view, cache, [&](const TriangleMesh& body, const ParticleRecord& r) {
    const TriangleMesh placed = posed_mesh(body, r.pose);
    detail::append_obj_object(text, placed, "particle_" + std::to_string(r.id), offset);
    offset += placed.vertices.size();
  });
  detail::write_text_file("write_obj", path, text, false);
}

/// Writes `mesh` as an STL file (binary: float32; ascii: exact doubles).
inline void write_stl(const std::filesystem::path& path, const TriangleMesh& mesh,
                      StlFormat format = StlFormat::binary, std::string_view solid_name = "particle") {
  detail::write_text_file("write_stl", path, detail::stl_text({&mesh}, format, solid_name),
                          format == StlFormat::binary);
}

/// Writes every particle surface of `source` into one STL file.
template <StructureSource Source>
void write_stl(const std::filesystem::path& path, const Source& source,
               StlFormat format = StlFormat::binary, const MeshOptions& options = {}) {
  const StructureMesh all = structure_mesh(source, options);
  // Binary STL's free header states the unit; ASCII STL has no place for it but the name.
  write_stl(path, all.mesh, format,
            format == StlFormat::binary ? "structure; " + std::string(detail::structure_length_unit)
                                        : std::string("grainpack_structure"));
}

/// File formats for one file per particle.
enum class MeshFileFormat { obj, stl_binary, stl_ascii };

/// Writes one file per particle, `directory`/particle_<id>.obj or .stl (the directory is
/// created if missing); returns the paths in index order. Each distinct shape is tessellated
/// once.
template <StructureSource Source>
std::vector<std::filesystem::path> write_particle_mesh_files(const std::filesystem::path& directory,
                                                             const Source& source,
                                                             MeshFileFormat format = MeshFileFormat::obj,
                                                             const MeshOptions& options = {}) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) detail::throw_file_error("write_particle_mesh_files", directory, "cannot create directory: " + error.message());
  const auto view = structure_of(source);
  mesh_cache_t<decltype(view)> cache(options);
  std::vector<std::filesystem::path> paths;
  for_each_particle_mesh(view, cache, [&](const TriangleMesh& body, const ParticleRecord& r) {
    const std::string stem = "particle_" + std::to_string(r.id);
    const TriangleMesh placed = posed_mesh(body, r.pose);
    std::filesystem::path path = directory / (stem + (format == MeshFileFormat::obj ? ".obj" : ".stl"));
    if (format == MeshFileFormat::obj) {
      write_obj(path, placed, stem);
    } else {
      write_stl(path, placed, format == MeshFileFormat::stl_binary ? StlFormat::binary : StlFormat::ascii, stem);
    }
    paths.push_back(std::move(path));
  });
  return paths;
}

/// Reads the vertices and faces of an OBJ file (all objects and groups into one mesh; polygons
/// fanned into triangles; "f a/b/c" forms and negative, relative indices accepted; other lines
/// ignored). Throws std::runtime_error naming the path and line on a malformed or out-of-range
/// entry.
inline TriangleMesh read_obj(const std::filesystem::path& path);

namespace detail {

/// read_obj on the text of a file; `path` names it in errors.
inline TriangleMesh parse_obj(std::string_view content, const std::filesystem::path& path) {
  constexpr std::string_view where = "read_obj";
  TriangleMesh mesh;
  std::size_t begin = 0, line_number = 0;
  const auto fail = [&](const std::string& what) {
    detail::throw_file_error(where, path, "line " + std::to_string(line_number) + ": " + what);
  };
  const auto words = [](std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t k = 0;
    while (k < line.size()) {
      while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
      const std::size_t start = k;
      while (k < line.size() && line[k] != ' ' && line[k] != '\t') ++k;
      if (k > start) out.push_back(line.substr(start, k - start));
    }
    return out;
  };
  std::string_view line;
  while (detail::next_line(content, begin, line, line_number)) {
    const std::vector<std::string_view> w = words(line);
    if (w.empty() || w[0].front() == '#') continue;
    if (w[0] == "v") {
      if (w.size() < 4) fail("a vertex needs three coordinates");
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        if (!detail::parse_number(w[static_cast<std::size_t>(k) + 1], p[k]) || !std::isfinite(p[k])) {
          fail("vertex coordinate '" + std::string(w[static_cast<std::size_t>(k) + 1]) + "' is not a finite number");
        }
      }
      mesh.vertices.push_back(p);
    } else if (w[0] == "f") {
      if (w.size() < 4) fail("a face needs at least three vertices");
      std::vector<int> face;
      for (std::size_t k = 1; k < w.size(); ++k) {
        const std::string_view token = w[k].substr(0, w[k].find('/'));
        long long index = 0;
        if (!detail::parse_number(token, index) || index == 0) fail("face index '" + std::string(w[k]) + "' is invalid");
        const auto count = static_cast<long long>(mesh.vertices.size());
        const long long zero_based = index > 0 ? index - 1 : count + index;
        if (zero_based < 0 || zero_based >= count) fail("face index " + std::to_string(index) + " is out of range");
        face.push_back(static_cast<int>(zero_based));
      }
      for (std::size_t k = 1; k + 1 < face.size(); ++k) mesh.triangles.push_back({face[0], face[k], face[k + 1]});
    }
  }
  return mesh;
}

}  // namespace detail

inline TriangleMesh read_obj(const std::filesystem::path& path) {
  return detail::parse_obj(detail::read_file("read_obj", path, false), path);
}

/// Reads an STL file, binary or ASCII (ASCII if it starts with "solid" and its size is not that
/// of a binary file with the triangle count of its header). Vertices with identical
/// coordinates are merged. Throws std::runtime_error naming the path on malformed content.
inline TriangleMesh read_stl(const std::filesystem::path& path);

namespace detail {

/// read_stl on the bytes of a file; `path` names it in errors.
inline TriangleMesh parse_stl(std::string_view content, const std::filesystem::path& path) {
  constexpr std::string_view where = "read_stl";
  detail::VertexWelder welder;
  TriangleMesh mesh;
  bool binary = content.size() >= 84;
  std::uint32_t count = 0;
  if (binary) {
    for (int k = 0; k < 4; ++k) count |= static_cast<std::uint32_t>(static_cast<unsigned char>(content[80 + k])) << (8 * k);
    binary = content.size() == 84 + 50 * static_cast<std::size_t>(count);
  }
  if (!binary && content.compare(0, 5, "solid") != 0) {
    detail::throw_file_error(where, path, "neither a binary STL (size 84 + 50 n) nor ASCII ('solid ...')");
  }
  if (binary) {
    const auto read_float = [&](std::size_t at) {
      std::uint32_t bits = 0;
      for (int k = 0; k < 4; ++k) bits |= static_cast<std::uint32_t>(static_cast<unsigned char>(content[at + k])) << (8 * k);
      return static_cast<double>(std::bit_cast<float>(bits));
    };
    for (std::size_t t = 0; t < count; ++t) {
      const std::size_t at = 84 + 50 * t + 12;  // skip the normal
      std::array<int, 3> triangle;
      for (int v = 0; v < 3; ++v) {
        const Vec3 p(read_float(at + 12 * v), read_float(at + 12 * v + 4), read_float(at + 12 * v + 8));
        if (!p.allFinite()) detail::throw_file_error(where, path, "triangle " + std::to_string(t) + " has a non-finite vertex");
        triangle[v] = welder.index(p);
      }
      mesh.triangles.push_back(triangle);
    }
  } else {
    // Vertices count only inside "outer loop" ... "endloop", and the file must reach
    // "endsolid": a truncated file is an error, not a mesh missing its last facets.
    std::size_t begin = 0, line_number = 0;
    std::vector<Vec3> loop;
    bool in_loop = false, ended = false;
    const auto fail = [&](const std::string& what) {
      throw_file_error(where, path, "line " + std::to_string(line_number) + ": " + what);
    };
    std::string_view line;
    while (!ended && next_line(content, begin, line, line_number)) {
      while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
      if (line.substr(0, 7) == "vertex ") {
        if (!in_loop) fail("a vertex outside 'outer loop' ... 'endloop'");
        Vec3 p;
        std::string_view rest = line.substr(7);
        for (int k = 0; k < 3; ++k) {
          while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
          const std::size_t stop = std::min(rest.find(' '), rest.size());
          if (!parse_number(rest.substr(0, stop), p[k]) || !std::isfinite(p[k])) fail("bad vertex");
          rest.remove_prefix(stop);
        }
        loop.push_back(p);
      } else if (line.substr(0, 10) == "outer loop") {
        if (in_loop) fail("'outer loop' inside a loop");
        in_loop = true;
      } else if (line.substr(0, 7) == "endloop") {
        if (!in_loop) fail("'endloop' without 'outer loop'");
        if (loop.size() != 3) fail("a loop of " + std::to_string(loop.size()) + " vertices; expected 3");
        mesh.triangles.push_back({welder.index(loop[0]), welder.index(loop[1]), welder.index(loop[2])});
        loop.clear();
        in_loop = false;
      } else if (line.substr(0, 8) == "endsolid") {
        if (in_loop) fail("'endsolid' inside a loop");
        ended = true;
      }
    }
    if (!ended) fail("the file ends before 'endsolid' (truncated?)");
  }
  mesh.vertices = welder.take();
  return mesh;
}

}  // namespace detail

inline TriangleMesh read_stl(const std::filesystem::path& path) {
  return detail::parse_stl(detail::read_file("read_stl", path, true), path);
}

namespace detail {

/// read_point_cloud on the text of a file; `path` names it in errors.
inline std::vector<Vec3> parse_point_cloud(std::string_view content, const std::filesystem::path& path) {
  constexpr std::string_view where = "read_point_cloud";
  std::vector<Vec3> points;
  std::size_t begin = 0, line_number = 0;
  std::string_view line;
  while (next_line(content, begin, line, line_number)) {
    // Fields split at spaces, tabs, commas and semicolons; '#' starts a comment.
    std::vector<std::string_view> fields;
    std::size_t k = 0;
    while (k < line.size() && line[k] != '#') {
      const auto separator = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r'; };
      while (k < line.size() && separator(line[k])) ++k;
      const std::size_t start = k;
      while (k < line.size() && line[k] != '#' && !separator(line[k])) ++k;
      if (k > start) fields.push_back(line.substr(start, k - start));
    }
    if (fields.empty()) continue;
    Vec3 p;
    bool numeric = fields.size() >= 3;
    for (int a = 0; a < 3 && numeric; ++a) {
      numeric = parse_number(fields[static_cast<std::size_t>(a)], p[a]) && std::isfinite(p[a]);
    }
    if (!numeric) {
      // A first line of column names (no field a number) is a header.
      const bool names = line_number == 1 && std::none_of(fields.begin(), fields.end(), [](std::string_view f) {
        double x = 0.0;
        return parse_number(f, x);
      });
      if (names) continue;
      throw_file_error(where, path, "line " + std::to_string(line_number) +
                                        ": a point needs three finite coordinates (x y z, then anything)");
    }
    points.push_back(p);
  }
  return points;
}

}  // namespace detail

/// Reads a point cloud: one point per line as x y z (separated by spaces, tabs, commas or
/// semicolons; further columns such as normals or colours are ignored), '#' comments, and an
/// optional header line of column names. Throws std::runtime_error naming the path and line on
/// a line without three finite numbers, or if it cannot be read.
inline std::vector<Vec3> read_point_cloud(const std::filesystem::path& path) {
  return detail::parse_point_cloud(detail::read_file("read_point_cloud", path, false), path);
}

}  // namespace grainpack
