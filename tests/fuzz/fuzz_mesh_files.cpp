// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Fuzz target: the OBJ, STL and point-cloud readers (io/mesh_files.hpp, read_obj, read_stl and
// read_point_cloud) on arbitrary bytes; the first byte picks the reader (odd: STL; 2 mod 4:
// point cloud; else OBJ). Contract: bad content throws std::runtime_error naming the file; never
// a crash, a sanitizer report or another exception type. A mesh that reads has finite vertices
// and triangle indices in range (STL: every vertex used, no two alike), and written out again
// (OBJ; ASCII STL, which keeps doubles exactly) reads back the same; a point cloud's points are
// finite and, written as x y z lines, read back the same.
// Seeds (tests/fuzz/corpus/mesh_files/): OBJ, binary STL and ASCII STL files written by
// write_obj / write_stl for a polyhedron, an ellipsoid mesh and a two-particle structure, an
// OBJ with quads, slashes and negative indices, a point cloud with a header, normals and
// comments, plus truncated and damaged copies.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "byte_reader.hpp"
#include "grainpack/io/mesh_files.hpp"

namespace {

const std::string file_name = "fuzz.mesh";

void check_mesh(const grainpack::TriangleMesh& mesh) {
  for (const auto& v : mesh.vertices) GRAINPACK_FUZZ_REQUIRE(v.allFinite());
  for (const auto& t : mesh.triangles) {
    for (const int i : t) GRAINPACK_FUZZ_REQUIRE(i >= 0 && static_cast<std::size_t>(i) < mesh.vertices.size());
  }
}

bool same(const grainpack::TriangleMesh& a, const grainpack::TriangleMesh& b) {
  return a.vertices == b.vertices && a.triangles == b.triangles;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool stl = (data[0] & 1) != 0;
  const std::string_view content(reinterpret_cast<const char*>(data + 1), size - 1);
  if (data[0] % 4 == 2) {
    std::vector<grainpack::Vec3> points;
    try {
      points = grainpack::detail::parse_point_cloud(content, file_name);
    } catch (const std::runtime_error& error) {
      GRAINPACK_FUZZ_REQUIRE(std::strstr(error.what(), file_name.c_str()) != nullptr);
      return 0;
    }
    std::string again;
    for (const auto& p : points) {
      GRAINPACK_FUZZ_REQUIRE(p.allFinite());
      for (int a = 0; a < 3; ++a) {
        grainpack::detail::append_number(again, p[a]);
        again += a < 2 ? ' ' : '\n';
      }
    }
    GRAINPACK_FUZZ_REQUIRE(grainpack::detail::parse_point_cloud(again, file_name) == points);
    return 0;
  }
  grainpack::TriangleMesh mesh;
  try {
    mesh = stl ? grainpack::detail::parse_stl(content, file_name) : grainpack::detail::parse_obj(content, file_name);
  } catch (const std::runtime_error& error) {
    GRAINPACK_FUZZ_REQUIRE(std::strstr(error.what(), file_name.c_str()) != nullptr);
    return 0;
  }
  check_mesh(mesh);
  if (stl) {
    std::vector<bool> used(mesh.vertices.size(), false);
    for (const auto& t : mesh.triangles) {
      for (const int i : t) used[static_cast<std::size_t>(i)] = true;
    }
    for (const bool u : used) GRAINPACK_FUZZ_REQUIRE(u);
    std::set<std::tuple<double, double, double>> distinct;
    for (const auto& v : mesh.vertices) distinct.emplace(v.x(), v.y(), v.z());
    GRAINPACK_FUZZ_REQUIRE(distinct.size() == mesh.vertices.size());
    const std::string again = grainpack::detail::stl_text({&mesh}, grainpack::StlFormat::ascii, "again");
    GRAINPACK_FUZZ_REQUIRE(same(grainpack::detail::parse_stl(again, file_name), mesh));
  } else {
    std::string again;
    grainpack::detail::append_obj_object(again, mesh, "again", 0);
    GRAINPACK_FUZZ_REQUIRE(same(grainpack::detail::parse_obj(again, file_name), mesh));
  }
  return 0;
}
