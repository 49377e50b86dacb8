// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/io/mesh_files.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "io/io_test_support.hpp"

using grainpack::Vec3;

namespace {

// What the default MeshOptions give, counted independently of the writer: a polytope keeps
// its faces (V vertices, sum (face size - 2) triangles); a curved shape is tessellated at a
// quarter of its bounding radius.
struct Expected {
  std::size_t vertices = 0, triangles = 0;
  double area = 0.0, volume = 0.0;
};

template <class View>
Expected expected_meshes(const View& view) {
  Expected e;
  view.for_each_particle([&](const auto& shape, const grainpack::ParticleRecord&) {
    using S = std::remove_cvref_t<decltype(shape)>;
    if constexpr (grainpack::Polytope<S>) {
      e.vertices += shape.vertices().size();
      for (const auto& f : shape.faces()) e.triangles += f.size() - 2;
      e.area += shape.surface_area();
      e.volume += shape.volume();
    } else {
      const grainpack::TriangleMesh m = grainpack::tessellate(shape, 0.25 * shape.bounding_radius());
      e.vertices += m.vertices.size();
      e.triangles += m.triangles.size();
      e.area += grainpack::area(m);
      e.volume += grainpack::enclosed_volume(m);
    }
  });
  return e;
}

}  // namespace

TEST_CASE("Mesh files: OBJ and STL of a structure read back with the same counts, area and volume", "[io][mesh]") {
  grainpack::Rng rng(41);
  const io_test::Mixed structure = io_test::mixed_structure(rng, 12);
  const Expected e = expected_meshes(structure.view());
  const io_test::ScratchDirectory dir("mesh_files");

  grainpack::write_obj(dir / "all.obj", structure);
  const grainpack::TriangleMesh obj = grainpack::read_obj(dir / "all.obj");
  CHECK(obj.vertices.size() == e.vertices);
  CHECK(obj.triangles.size() == e.triangles);
  CHECK(grainpack::area(obj) == Approx(e.area).epsilon(1e-12));
  CHECK(grainpack::enclosed_volume(obj) == Approx(e.volume).epsilon(1e-12));
  CHECK(io_test::slurp(dir / "all.obj").find("\no particle_11\n") != std::string::npos);

  // ASCII STL keeps the doubles; the reader welds the repeated vertices back together (the
  // particles do not touch, so no two distinct vertices coincide).
  grainpack::write_stl(dir / "all_ascii.stl", structure, grainpack::StlFormat::ascii);
  const grainpack::TriangleMesh ascii = grainpack::read_stl(dir / "all_ascii.stl");
  CHECK(ascii.vertices.size() == e.vertices);
  CHECK(ascii.triangles.size() == e.triangles);
  CHECK(grainpack::area(ascii) == Approx(e.area).epsilon(1e-12));
  CHECK(grainpack::enclosed_volume(ascii) == Approx(e.volume).epsilon(1e-12));
  CHECK(grainpack::is_watertight(ascii));

  // Binary STL stores float32: 6e-8 relative rounding per coordinate.
  grainpack::write_stl(dir / "all.stl", structure);
  CHECK(std::filesystem::file_size(dir / "all.stl") == 84 + 50 * e.triangles);
  const grainpack::TriangleMesh binary = grainpack::read_stl(dir / "all.stl");
  CHECK(binary.vertices.size() == e.vertices);
  CHECK(binary.triangles.size() == e.triangles);
  CHECK(grainpack::area(binary) == Approx(e.area).epsilon(1e-6));
  CHECK(grainpack::enclosed_volume(binary) == Approx(e.volume).epsilon(1e-6));
}

TEST_CASE("Mesh files: one file per particle", "[io][mesh]") {
  grainpack::Rng rng(42);
  const io_test::Mixed structure = io_test::mixed_structure(rng, 6);
  const io_test::ScratchDirectory dir("mesh_per_particle");
  for (const auto format : {grainpack::MeshFileFormat::obj, grainpack::MeshFileFormat::stl_binary,
                            grainpack::MeshFileFormat::stl_ascii}) {
    const auto paths = grainpack::write_particle_mesh_files(dir / "parts", structure, format);
    REQUIRE(paths.size() == structure.size());
    structure.view().for_each_particle([&](const auto& shape, const grainpack::ParticleRecord& r) {
      using S = std::remove_cvref_t<decltype(shape)>;
      const std::filesystem::path& path = paths[r.index];
      CHECK(path.filename().string().rfind("particle_" + std::to_string(r.id) + ".", 0) == 0);
      const grainpack::TriangleMesh m = format == grainpack::MeshFileFormat::obj ? grainpack::read_obj(path)
                                                                                  : grainpack::read_stl(path);
      CHECK(grainpack::is_watertight(m));
      const double tolerance = format == grainpack::MeshFileFormat::stl_binary ? 1e-6 : 1e-12;
      if constexpr (grainpack::Polytope<S>) {
        CHECK(grainpack::enclosed_volume(m) == Approx(shape.volume()).epsilon(tolerance));
      } else {
        const double meshed = grainpack::enclosed_volume(grainpack::tessellate(shape, 0.25 * shape.bounding_radius()));
        CHECK(grainpack::enclosed_volume(m) == Approx(meshed).epsilon(tolerance));
      }
    });
  }
}

TEST_CASE("Mesh files: readers reject malformed files, naming the path and line", "[io][mesh]") {
  const io_test::ScratchDirectory dir("mesh_errors");
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n";
  CHECK_THROWS_WITH(grainpack::read_obj(dir / "bad.obj"), Catch::Contains("bad.obj") && Catch::Contains("line 4"));
  std::ofstream(dir / "quad.obj") << "# a unit square as one quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2/2 3/3 -1/4\n";
  const grainpack::TriangleMesh quad = grainpack::read_obj(dir / "quad.obj");
  CHECK(quad.triangles.size() == 2);
  CHECK(grainpack::area(quad) == Approx(1.0));
  std::ofstream(dir / "bad.stl") << "not an stl file at all";
  CHECK_THROWS_WITH(grainpack::read_stl(dir / "bad.stl"), Catch::Contains("bad.stl"));
  CHECK_THROWS_AS(grainpack::read_stl(dir / "missing.stl"), std::runtime_error);
  grainpack::TriangleMesh broken;
  broken.vertices = {Vec3::Zero()};
  broken.triangles = {{0, 1, 2}};
  CHECK_THROWS_AS(grainpack::write_obj(dir / "broken.obj", broken), std::invalid_argument);
}

TEST_CASE("Point clouds: a scanned gravel grain becomes a convex particle with its S, V and a'", "[io][mesh]") {
  // A scan of a 20 x 14 x 8 mm ellipsoid: 2000 points on its surface with 0.1% radial noise,
  // exported as CSV with normals and a header line, as scanners do. Its convex hull is inscribed,
  // so it falls short in V and S by about the facets' sagitta: measured -0.57% in V, -0.28% in S,
  // +0.10% in a' = S / V^(2/3); asserted within 1%, 0.5% and 0.3% (the error falls as 1 / points).
  const grainpack::Ellipsoid gravel(10e-3, 7e-3, 4e-3);
  grainpack::Rng rng(5);
  const io_test::ScratchDirectory dir("point_cloud");
  {
    std::ofstream out(dir / "scan.csv");
    out << "x,y,z,nx,ny,nz\n";
    out.precision(17);
    for (int i = 0; i < 2000; ++i) {
      const Vec3 u = grainpack::random_unit_vector(rng);
      const Vec3 p = gravel.semi_axes().cwiseProduct(u) * (1.0 + 1e-3 * (2.0 * grainpack::uniform01(rng) - 1.0));
      out << p.x() + 0.1 << ',' << p.y() + 0.2 << ',' << p.z() - 0.3 << ',' << u.x() << ',' << u.y() << ',' << u.z() << '\n';
    }
  }
  const std::vector<Vec3> points = grainpack::read_point_cloud(dir / "scan.csv");
  REQUIRE(points.size() == 2000);
  const grainpack::ConvexPolyhedron grain = grainpack::ConvexPolyhedron::from_points(points);
  CHECK(grain.volume() / gravel.volume() - 1.0 == Approx(0.0).margin(0.01));
  CHECK(grain.volume() < gravel.volume() * (1.0 + 1e-3));
  CHECK(grain.surface_area() / gravel.surface_area() - 1.0 == Approx(0.0).margin(0.005));
  CHECK(grainpack::a_prime(grain) / grainpack::a_prime(gravel) - 1.0 == Approx(0.0).margin(0.003));
  // The hull's centroid is the scan's centre: the particle sits at its own centroid.
  CHECK((grain.centroid_offset() - Vec3(0.1, 0.2, -0.3)).norm() < 1e-5);

  // Separators, comments and bad lines.
  {
    std::ofstream out(dir / "mixed.xyz");
    out << "# scanner export\n1 2 3\n4\t5\t6 255 255 255\n7;8;9\n\n  # end\n";
  }
  CHECK(grainpack::read_point_cloud(dir / "mixed.xyz") == std::vector<Vec3>{Vec3(1, 2, 3), Vec3(4, 5, 6), Vec3(7, 8, 9)});
  {
    std::ofstream out(dir / "bad.xyz");
    out << "1 2 3\n4 5\n";
  }
  CHECK_THROWS_WITH(grainpack::read_point_cloud(dir / "bad.xyz"), Catch::Contains("bad.xyz") && Catch::Contains("line 2"));
  {
    std::ofstream out(dir / "nan.xyz");
    out << "1 2 nan\n";
  }
  CHECK_THROWS_WITH(grainpack::read_point_cloud(dir / "nan.xyz"), Catch::Contains("line 1"));
  CHECK_THROWS_WITH(grainpack::read_point_cloud(dir / "missing.xyz"), Catch::Contains("missing.xyz"));
}
