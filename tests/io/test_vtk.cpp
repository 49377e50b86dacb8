// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/io/vtk.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "io/io_test_support.hpp"
#include "io/vtk_arrays.hpp"
#include "io/xml_reader.hpp"

using grainpack::Vec3;

namespace {

// The arrays of one .vtp file, decoded from either encoding.
struct VtpContent {
  std::size_t points = 0, polys = 0;
  std::vector<double> coordinates, volume, diameter, velocity;
  std::vector<std::int64_t> connectivity, offsets, particle_id;
  std::vector<std::int32_t> shape_type;
  std::vector<std::uint32_t> tag;
  std::string text;
};

using io_test::decode;
using io_test::named;

VtpContent read_vtp(const std::filesystem::path& path) {
  const std::string text = io_test::slurp(path);
  const test_xml::Element root = test_xml::parse(text);
  REQUIRE(root.name == "VTKFile");
  REQUIRE(root.attribute("type") == "PolyData");
  REQUIRE(root.attribute("header_type") == "UInt64");
  const test_xml::Element* data = root.child("AppendedData");
  const std::string appended = data ? data->text : std::string();
  if (data) REQUIRE(data->attribute("encoding") == "raw");
  const test_xml::Element& piece = root.at("PolyData").at("Piece");
  VtpContent c;
  c.points = std::stoull(piece.attribute("NumberOfPoints"));
  c.polys = std::stoull(piece.attribute("NumberOfPolys"));
  const test_xml::Element& cells = piece.at("CellData");
  c.particle_id = decode<std::int64_t>(named(cells, "particle_id"), appended, "Int64");
  c.shape_type = decode<std::int32_t>(named(cells, "shape_type"), appended, "Int32");
  c.tag = decode<std::uint32_t>(named(cells, "tag"), appended, "UInt32");
  c.volume = decode<double>(named(cells, "volume"), appended, "Float64");
  c.diameter = decode<double>(named(cells, "equivalent_diameter"), appended, "Float64");
  c.velocity = decode<double>(named(cells, "velocity"), appended, "Float64");
  REQUIRE(named(cells, "velocity").attribute("NumberOfComponents") == "3");
  c.coordinates = decode<double>(piece.at("Points").at("DataArray"), appended, "Float64");
  c.connectivity = decode<std::int64_t>(named(piece.at("Polys"), "connectivity"), appended, "Int64");
  c.offsets = decode<std::int64_t>(named(piece.at("Polys"), "offsets"), appended, "Int64");
  c.text = text;
  return c;
}

/// The triangles of each particle as its own closed surface, by particle id.
std::map<std::int64_t, grainpack::TriangleMesh> meshes_by_particle(const VtpContent& c) {
  std::map<std::int64_t, grainpack::TriangleMesh> by_particle;
  for (std::size_t k = 0; k < c.polys; ++k) {
    grainpack::TriangleMesh& m = by_particle[c.particle_id[k]];
    std::array<int, 3> t;
    for (int v = 0; v < 3; ++v) {
      const auto p = static_cast<std::size_t>(c.connectivity[3 * k + v]);
      m.vertices.emplace_back(c.coordinates[3 * p], c.coordinates[3 * p + 1], c.coordinates[3 * p + 2]);
      t[v] = static_cast<int>(m.vertices.size()) - 1;
    }
    m.triangles.push_back(t);
  }
  return by_particle;
}

}  // namespace

TEST_CASE("VTK: a .vtp file parses back to the particles' meshes and cell data", "[io][vtk]") {
  grainpack::Rng rng(31);
  const io_test::Mixed structure = io_test::mixed_structure(rng, 8);
  const auto view = structure.view();
  const io_test::ScratchDirectory dir("vtk_roundtrip");
  grainpack::write_vtp(dir / "ascii.vtp", structure, {.encoding = grainpack::VtkEncoding::ascii});
  grainpack::write_vtp(dir / "raw.vtp", structure, {.encoding = grainpack::VtkEncoding::raw_appended});
  const VtpContent ascii = read_vtp(dir / "ascii.vtp");
  const VtpContent raw = read_vtp(dir / "raw.vtp");

  // Both encodings carry the same numbers, bit for bit.
  CHECK(ascii.coordinates == raw.coordinates);
  CHECK(ascii.connectivity == raw.connectivity);
  CHECK(ascii.offsets == raw.offsets);
  CHECK(ascii.particle_id == raw.particle_id);
  CHECK(ascii.shape_type == raw.shape_type);
  CHECK(ascii.tag == raw.tag);
  CHECK(ascii.volume == raw.volume);
  CHECK(ascii.velocity == raw.velocity);

  const VtpContent& c = raw;
  REQUIRE(c.coordinates.size() == 3 * c.points);
  REQUIRE(c.offsets.size() == c.polys);
  REQUIRE(c.connectivity.size() == 3 * c.polys);
  for (std::size_t k = 0; k < c.polys; ++k) REQUIRE(c.offsets[k] == static_cast<std::int64_t>(3 * (k + 1)));
  for (const std::int64_t i : c.connectivity) REQUIRE((i >= 0 && i < static_cast<std::int64_t>(c.points)));

  // Group the triangles by particle and measure each closed surface independently.
  std::map<std::int64_t, grainpack::TriangleMesh> by_particle = meshes_by_particle(c);
  std::map<std::int64_t, std::size_t> cell_of;
  for (std::size_t k = 0; k < c.polys; ++k) cell_of[c.particle_id[k]] = k;
  REQUIRE(by_particle.size() == structure.size());
  view.for_each_particle([&](const auto& shape, const grainpack::ParticleRecord& r) {
    const auto id = static_cast<std::int64_t>(r.id);
    REQUIRE(by_particle.count(id) == 1);
    const double volume = grainpack::enclosed_volume(by_particle[id]);
    // Exact faces (polytopes) or a mesh scaled to the exact volume (curved), moved by the pose.
    CHECK(volume == Approx(shape.volume()).epsilon(1e-12));
    const std::size_t k = cell_of[id];
    CHECK(c.volume[k] == shape.volume());
    CHECK(c.diameter[k] == Approx(std::cbrt(6.0 * shape.volume() / std::numbers::pi)));
    CHECK(c.shape_type[k] == static_cast<std::int32_t>(r.shape_type));
    CHECK(c.tag[k] == r.tag);
    CHECK(Vec3(c.velocity[3 * k], c.velocity[3 * k + 1], c.velocity[3 * k + 2]) == r.velocity);
  });
}

TEST_CASE("VTK: a series lists its frames in a .pvd collection and meshes each shape once", "[io][vtk]") {
  grainpack::Rng rng(32);
  io_test::Mixed structure = io_test::mixed_structure(rng, 8);
  const io_test::ScratchDirectory dir("vtk_series");
  grainpack::VtkSeries<grainpack::Sphere, grainpack::ConvexPolyhedron, grainpack::Ellipsoid> series(dir / "run", "packing");
  for (int frame = 0; frame < 3; ++frame) series.write(structure, 0.5 * frame);
  CHECK(series.size() == 3);
  // Distinct shapes: spheres of radius 1 and 0.5, two random octahedra, one ellipsoid.
  CHECK(series.meshed_shapes() == 5);
  CHECK_THROWS_WITH(series.write(structure, 1.0), Catch::Contains("time"));

  const test_xml::Element root = test_xml::parse(io_test::slurp(series.collection()));
  REQUIRE(root.attribute("type") == "Collection");
  const auto sets = root.at("Collection").all("DataSet");
  REQUIRE(sets.size() == 3);
  for (int frame = 0; frame < 3; ++frame) {
    CHECK(std::stod(sets[frame]->attribute("timestep")) == 0.5 * frame);
    const std::filesystem::path file = dir / "run" / sets[frame]->attribute("file");
    CHECK(std::filesystem::exists(file));
    CHECK(read_vtp(file).particle_id.size() > 0);
  }
}

TEST_CASE("VTK: thousands of equal particles are tessellated once", "[io][vtk]") {
  // 2000 spheres of one radius: one tessellation (80 triangles at element size R, its volume
  // allowed to be far off), placed 2000 times.
  grainpack::PackedStructure<grainpack::Sphere> many;
  for (int n = 0; n < 2000; ++n) many.add(grainpack::Sphere(0.4), {Vec3(n % 20, (n / 20) % 10, n / 200), Eigen::Quaterniond::Identity()});
  const io_test::ScratchDirectory dir("vtk_many");
  grainpack::VtkSeries<grainpack::Sphere> series(dir.path(), "many", {.mesh = {.relative_element_size = 1.0}});
  series.write(many, 0.0);
  CHECK(series.meshed_shapes() == 1);
  const VtpContent c = read_vtp(dir / "many_000000.vtp");
  const std::size_t per_sphere = grainpack::tessellate(grainpack::Sphere(0.4), 0.4).triangles.size();
  CHECK(c.polys == 2000 * per_sphere);
  CHECK(std::set<std::int64_t>(c.particle_id.begin(), c.particle_id.end()).size() == 2000);
}

TEST_CASE("VTK: file errors name the path", "[io][vtk]") {
  grainpack::PackedStructure<grainpack::Sphere> one;
  one.add(grainpack::Sphere(1.0), {});
  const std::filesystem::path bad = "/nonexistent_grainpack_dir/out.vtp";
  CHECK_THROWS_WITH(grainpack::write_vtp(bad, one), Catch::Contains("/nonexistent_grainpack_dir/out.vtp"));
  CHECK_THROWS_AS(grainpack::write_vtp(bad, one), std::runtime_error);
  const io_test::ScratchDirectory dir("vtk_errors");
  using Series = grainpack::VtkSeries<grainpack::Sphere>;
  CHECK_THROWS_AS(Series(dir.path(), "a/b"), std::invalid_argument);
}

TEST_CASE("VTK: gravel surfaces enclose their grain's exact volume at the default element size", "[io][vtk]") {
  // A needle, a disc and a near-sphere (semi-axes in m), each with its own tag.
  const grainpack::Ellipsoid grains[] = {grainpack::Ellipsoid(4e-3, 1.2e-3, 0.5e-3),
                                         grainpack::Ellipsoid(4e-3, 4e-3, 0.6e-3),
                                         grainpack::Ellipsoid(4e-3, 3.8e-3, 3.6e-3)};
  grainpack::PackedStructure<grainpack::Ellipsoid> gravel;
  for (std::uint32_t n = 0; n < 3; ++n) {
    gravel.add(grains[n], {Vec3(0.01 * n, 0.0, 0.0), Eigen::Quaterniond(0.6, 0.0, 0.8, 0.0)}, Vec3::Zero(), 10 + n);
  }
  const io_test::ScratchDirectory dir("vtk_volume");
  grainpack::write_vtp(dir / "gravel.vtp", gravel);
  const VtpContent c = read_vtp(dir / "gravel.vtp");
  CHECK(c.text.find("<!-- grainpack particle surfaces; units: SI (length m,") != std::string::npos);
  CHECK(c.text.find("every surface encloses its grain's exact volume") != std::string::npos);
  for (std::size_t k = 0; k < c.polys; ++k) CHECK(static_cast<std::int64_t>(c.tag[k]) == 10 + c.particle_id[k]);
  std::map<std::int64_t, grainpack::TriangleMesh> by_particle = meshes_by_particle(c);
  REQUIRE(by_particle.size() == 3);
  for (std::int64_t id = 0; id < 3; ++id) {
    const double exact = grains[id].volume();
    const double meshed = grainpack::enclosed_volume(by_particle[id]);
    INFO("grain " << id << ": mesh volume error " << 100.0 * (1.0 - meshed / exact) << "%, "
                  << by_particle[id].triangles.size() << " triangles");
    // Exact to rounding (the pose moves the vertices), with the default mesh's triangles.
    CHECK(meshed == Approx(exact).epsilon(1e-12));
    const grainpack::TriangleMesh inscribed = grainpack::tessellate(grains[id], 0.25 * grains[id].bounding_radius());
    CHECK(by_particle[id].triangles.size() == inscribed.triangles.size());
    // The inscribed mesh alone misses by more than 0.5%: the scaling does the work.
    CHECK(grainpack::enclosed_volume(inscribed) < (1.0 - 0.005) * exact);
  }
  // exact_volume = false writes the inscribed mesh, and says so.
  grainpack::write_vtp(dir / "inscribed.vtp", gravel, {.exact_volume = false});
  const VtpContent raw = read_vtp(dir / "inscribed.vtp");
  CHECK(raw.text.find("curved surfaces are inscribed meshes") != std::string::npos);
  CHECK(raw.polys == c.polys);
}
