// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Writes the seed corpora of the file-reader fuzz targets (fuzz_checkpoint, fuzz_csv,
// fuzz_mesh_files) with the library's own writers, plus truncated and damaged copies:
//   cmake --build build --target fuzz_write_seeds && build/tests/fuzz_write_seeds tests/fuzz/corpus
// Rerun after a change of a file format; regression inputs (regression_*) are kept as they are.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "grainpack/analysis/structure.hpp"
#include "grainpack/io/checkpoint.hpp"
#include "grainpack/io/csv.hpp"
#include "grainpack/io/mesh_files.hpp"
#include "grainpack/packing/container.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"

namespace fs = std::filesystem;
using namespace grainpack;

namespace {

void write(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string as_string(const std::vector<unsigned char>& bytes) { return {bytes.begin(), bytes.end()}; }

/// `text` and copies cut at a few places and with one byte flipped, each prefixed by `prefix`.
void write_family(const fs::path& dir, const std::string& stem, const std::string& prefix, const std::string& text) {
  write(dir / stem, prefix + text);
  for (const double cut : {0.1, 0.5, 0.97}) {
    write(dir / (stem + "_cut" + std::to_string(static_cast<int>(cut * 100))),
          prefix + text.substr(0, static_cast<std::size_t>(cut * static_cast<double>(text.size()))));
  }
  std::string flipped = text;
  if (!flipped.empty()) flipped[flipped.size() / 3] ^= 0x10;
  write(dir / (stem + "_flip"), prefix + flipped);
}

Eigen::Quaterniond rotation(Rng& rng) {
  const Eigen::Vector4d q = random_unit_quaternion_wxyz(rng);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

using MixedWorld = World<Sphere, Ellipsoid, ConvexPolyhedron>;

/// A few particles of each type in a box, periodic in x, that touch each other and the walls.
MixedWorld touching_world(Rng& rng) {
  const Container box{Vec3::Zero(), Vec3(6e-3, 4e-3, 4e-3), {true, false, false}};
  MixedWorld world(with_container(WorldDef{.gravity = Vec3(0, 0, -9.81)}, box),
                   {Material{2650.0, 1e7, 0.3, 0.5, 0.5, 0.05}});
  world.add_walls(container_walls(box));
  world.add(Sphere(1e-3), {Vec3(1e-3, 2e-3, 1.0e-3), Eigen::Quaterniond::Identity()});
  world.add(Sphere(0.8e-3), {Vec3(2.75e-3, 2e-3, 0.85e-3), rotation(rng)});
  world.add(Ellipsoid(1e-3, 0.7e-3, 0.5e-3), {Vec3(4.7e-3, 2e-3, 1.05e-3), rotation(rng)});
  world.add(make_polyhedron(PolyhedronKind::hexahedron_1, 1e-3), {Vec3(3e-3, 2e-3, 2.8e-3), rotation(rng)});
  world.step(50);
  return world;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus directory>\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  Rng rng(2024);

  // Checkpoints: mode byte 0 = whole file, 1 = payload (header made by the target); +2 = one Rng.
  const fs::path checkpoint = root / "checkpoint";
  fs::create_directories(checkpoint);
  const MixedWorld empty;
  MixedWorld spheres;
  spheres.add(Sphere(0.5), {Vec3(0, 0, 1), Eigen::Quaterniond::Identity()});
  spheres.add(Sphere(0.25), {Vec3(1, 0, 1), Eigen::Quaterniond::Identity()});
  const MixedWorld touching = touching_world(rng);
  const Rng generator(99);
  for (const auto& [stem, payload] :
       {std::pair{std::string("empty"), detail::checkpoint_payload_of(empty)},
        std::pair{std::string("spheres"), detail::checkpoint_payload_of(spheres)},
        std::pair{std::string("touching"), detail::checkpoint_payload_of(touching)}}) {
    write_family(checkpoint, stem + "_file", std::string(1, '\0'), as_string(detail::checkpoint_header(payload)) + as_string(payload));
    write_family(checkpoint, stem + "_payload", std::string(1, '\1'), as_string(payload));
  }
  write(checkpoint / "spheres_rng_payload", std::string(1, '\3') + as_string(detail::checkpoint_payload_of(spheres, generator)));

  // CSV particle lists.
  const fs::path csv = root / "csv";
  fs::create_directories(csv);
  PackedStructure<Sphere, ConvexPolyhedron, Ellipsoid> mixed;
  mixed.add(Sphere(1.0), {Vec3(0, 0, 0), rotation(rng)});
  mixed.add(random_octahedron(rng, 2.0), {Vec3(3, -0.5, 0.25), rotation(rng)});
  mixed.add(Ellipsoid(1.0, 0.7, 0.4), {Vec3(6, 1e-9, -2), rotation(rng)});
  for (const auto& [stem, options] : {std::pair{std::string("mixed_m"), CsvOptions{}},
                                      std::pair{std::string("mixed_mm"), CsvOptions{.length_unit = "mm", .length_scale = 1000.0}}}) {
    std::ostringstream out;
    write_particle_csv(out, mixed, options);
    write_family(csv, stem, "", out.str());
  }
  {
    std::ostringstream out;
    write_particle_csv(out, mixed);
    std::string crlf;
    for (const char c : out.str()) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    write(csv / "mixed_crlf", crlf);
  }

  // Meshes: mode byte odd = STL, 2 mod 4 = point cloud, else OBJ.
  const fs::path mesh = root / "mesh_files";
  fs::create_directories(mesh);
  const fs::path scratch = fs::temp_directory_path() / "grainpack_write_seeds";
  fs::create_directories(scratch);
  const auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const TriangleMesh cube = tessellate(make_polyhedron(PolyhedronKind::hexahedron_1), 10.0);
  const TriangleMesh ellipsoid = tessellate(Ellipsoid(1.0, 0.6, 0.3), 0.5);
  PackedStructure<Sphere, ConvexPolyhedron> pair;
  pair.add(Sphere(1.0), {Vec3(0, 0, 0), rotation(rng)});
  pair.add(make_polyhedron(PolyhedronKind::tetrahedron, 1.0), {Vec3(3, 0, 0), rotation(rng)});
  write_obj(scratch / "cube.obj", cube);
  write_obj(scratch / "pair.obj", pair, MeshOptions{.relative_element_size = 0.8});
  write_stl(scratch / "cube_binary.stl", cube, StlFormat::binary);
  write_stl(scratch / "cube_ascii.stl", cube, StlFormat::ascii);
  write_stl(scratch / "ellipsoid_binary.stl", ellipsoid, StlFormat::binary);
  write_family(mesh, "cube_obj", std::string(1, '\0'), slurp(scratch / "cube.obj"));
  write_family(mesh, "pair_obj", std::string(1, '\0'), slurp(scratch / "pair.obj"));
  write_family(mesh, "cube_binary_stl", std::string(1, '\1'), slurp(scratch / "cube_binary.stl"));
  write_family(mesh, "cube_ascii_stl", std::string(1, '\1'), slurp(scratch / "cube_ascii.stl"));
  write(mesh / "ellipsoid_binary_stl", std::string(1, '\1') + slurp(scratch / "ellipsoid_binary.stl"));
  write(mesh / "quads_slashes_negative_obj",
        std::string(1, '\0') + "# hand-written\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n"
                               "vt 0 0\nvn 0 0 1\ng base\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -5 -4 -1\nf 2//1 3//1 5//1\n");
  write_family(mesh, "scan_points", std::string(1, '\2'),
               "x,y,z,nx,ny,nz\n# scanner export\n0.1,0.2,-0.3,0,0,1\n1e-3\t2.5e-3\t7 255 255 255\n"
               "-4;5;6.25\n  \n0.5 0.5 0.5 # last\n");
  fs::remove_all(scratch);
  std::printf("wrote seeds under %s\n", root.string().c_str());
  return 0;
}
