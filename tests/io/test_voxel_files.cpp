// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grainpack/io/voxel_files.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"
#include "io/io_test_support.hpp"
#include "io/vtk_arrays.hpp"
#include "io/xml_reader.hpp"

using grainpack::Vec3;

namespace {

/// Three grains in a periodic box of 40 x 30 x 20 um, voxelised at 1 um.
grainpack::PhaseImage three_grains() {
  grainpack::PackedStructure<grainpack::Sphere, grainpack::ConvexPolyhedron> grains;
  grains.domain = grainpack::PeriodicDomain{Vec3::Zero(), Vec3(40e-6, 30e-6, 20e-6), {true, true, true}};
  grains.add(grainpack::Sphere(6e-6), grainpack::Pose{Vec3(10e-6, 10e-6, 10e-6), Eigen::Quaterniond::Identity()});
  grains.add(grainpack::Sphere(5e-6), grainpack::Pose{Vec3(38e-6, 25e-6, 2e-6), Eigen::Quaterniond::Identity()});
  grains.add(grainpack::make_polyhedron(grainpack::PolyhedronKind::octahedron_1, 12e-6),
             grainpack::Pose{Vec3(26e-6, 12e-6, 11e-6), Eigen::Quaterniond(0.9, 0.1, 0.3, -0.2).normalized()});
  return grainpack::voxelize(grains, Eigen::AlignedBox3d(Vec3::Zero(), Vec3(40e-6, 30e-6, 20e-6)), 1e-6);
}

}  // namespace

TEST_CASE("write_vti: the ImageData parses back to the grid and every voxel's label", "[io][voxel]") {
  const grainpack::PhaseImage image = three_grains();
  REQUIRE(image.grid.count == std::array<std::size_t, 3>{40, 30, 20});
  const io_test::ScratchDirectory dir("voxel_vti");
  for (const auto encoding : {grainpack::VtkEncoding::ascii, grainpack::VtkEncoding::raw_appended}) {
    const auto path = dir / "image.vti";
    grainpack::write_vti(path, image, encoding);
    const std::string text = io_test::slurp(path);
    const test_xml::Element root = test_xml::parse(text);
    REQUIRE(root.attribute("type") == "ImageData");
    const test_xml::Element& data = root.at("ImageData");
    CHECK(data.attribute("WholeExtent") == "0 40 0 30 0 20");
    CHECK(io_test::numbers<double>(data.attribute("Spacing")) == std::vector<double>{1e-6, 1e-6, 1e-6});
    CHECK(io_test::numbers<double>(data.attribute("Origin")) == std::vector<double>{0, 0, 0});
    const test_xml::Element& cells = data.at("Piece").at("CellData");
    const test_xml::Element* appended = root.child("AppendedData");
    const std::string bytes = appended ? appended->text : std::string();
    CHECK(io_test::decode<std::uint32_t>(io_test::named(cells, "label"), bytes, "UInt32") == image.label);
    const auto solid = io_test::decode<std::uint8_t>(io_test::named(cells, "solid"), bytes, "UInt8");
    REQUIRE(solid.size() == image.label.size());
    for (std::size_t v = 0; v < solid.size(); ++v) REQUIRE(solid[v] == (image.label[v] != 0 ? 1 : 0));
  }
}

TEST_CASE("write_vcctl_phase_image: VCCTL's header, one phase id per voxel, x fastest", "[io][voxel]") {
  const grainpack::PhaseImage image = three_grains();
  const io_test::ScratchDirectory dir("voxel_vcctl");
  // The spheres are cement (C3S), the octahedron an inert aggregate.
  grainpack::write_vcctl_phase_image(dir / "paste.img", image, [](std::size_t particle) {
    return particle == 2 ? grainpack::vcctl_phase::inert_aggregate : grainpack::vcctl_phase::c3s;
  });
  grainpack::write_vcctl_particle_image(dir / "paste.pimg", image);
  std::istringstream phases(io_test::slurp(dir / "paste.img"));
  std::istringstream particles(io_test::slurp(dir / "paste.pimg"));
  for (std::istringstream* in : {&phases, &particles}) {
    std::string key, value;
    const std::vector<std::pair<std::string, std::string>> header = {
        {"Version:", "7.0"}, {"X_Size:", "40"}, {"Y_Size:", "30"}, {"Z_Size:", "20"}, {"Image_Resolution:", "1.00"}};
    for (const auto& [expected_key, expected_value] : header) {
      *in >> key >> value;
      CHECK(key == expected_key);
      CHECK(value == expected_value);
    }
  }
  std::size_t counts[3] = {0, 0, 0};
  for (std::size_t k = 0; k < 20; ++k)
    for (std::size_t j = 0; j < 30; ++j)
      for (std::size_t i = 0; i < 40; ++i) {
        int phase = -1;
        long long particle = -1;
        phases >> phase;
        particles >> particle;
        const std::uint32_t label = image.label[image.grid.index(i, j, k)];
        REQUIRE(particle == label);
        REQUIRE(phase == (label == 0 ? 0 : label == 3 ? 13 : 1));
        if (label > 0) ++counts[label - 1];
      }
  int extra = 0;
  CHECK_FALSE(phases >> extra);
  // The sphere across the periodic faces (radius 5 um, centre 2 um from the upper x face and
  // the lower z face, on a voxel corner) is drawn whole: its voxels are the voxel centres
  // (half-integers about its centre) within 5 um, counted here directly (552; 4/3 pi r^3 is 523.6).
  std::size_t lattice = 0;
  for (int i = -6; i < 6; ++i)
    for (int j = -6; j < 6; ++j)
      for (int k = -6; k < 6; ++k) lattice += (i + 0.5) * (i + 0.5) + (j + 0.5) * (j + 0.5) + (k + 0.5) * (k + 0.5) <= 25.0;
  CHECK(counts[1] == lattice);
  CHECK_THROWS_WITH(grainpack::write_vcctl_phase_image(dir / "bad.img", image, [](std::size_t) { return 300; }),
                    Catch::Contains("phase id") && Catch::Contains("[0, 255]"));
  CHECK_THROWS_WITH(grainpack::write_vcctl_particle_image(dir / "missing/dir/x.pimg", image), Catch::Contains("missing"));
}

TEST_CASE("write_raw_image: little-endian labels, x fastest, and a header that says so", "[io][voxel]") {
  const grainpack::PhaseImage image = three_grains();
  const io_test::ScratchDirectory dir("voxel_raw");
  grainpack::write_raw_image(dir / "paste.raw", image);
  const std::string bytes = io_test::slurp(dir / "paste.raw");
  REQUIRE(bytes.size() == 4 * image.label.size());
  for (std::size_t v = 0; v < image.label.size(); ++v) {
    std::uint32_t value = 0;
    for (int b = 0; b < 4; ++b) value |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[4 * v + b])) << (8 * b);
    REQUIRE(value == image.label[v]);
  }
  std::istringstream header(io_test::slurp(dir / "paste.raw.txt"));
  std::string line;
  std::getline(header, line);
  CHECK(line == "# grainpack voxel image: paste.raw");
  std::string key;
  double value = 0.0;
  header >> key >> value;
  CHECK((key == "size_x" && value == 40));
  header >> key >> value;
  CHECK((key == "size_y" && value == 30));
  header >> key >> value;
  CHECK((key == "size_z" && value == 20));
  header >> key >> value;
  CHECK((key == "voxel_size" && value == 1e-6));
  CHECK(io_test::slurp(dir / "paste.raw.txt").find("type uint32\nbyte_order little_endian\norder x_fastest\n") !=
        std::string::npos);
  CHECK_THROWS_WITH(grainpack::write_raw_image(dir / "missing" / "x.raw", image), Catch::Contains("missing"));
}
