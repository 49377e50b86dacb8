// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/io/csv.hpp"
#include "grainpack/structure/world_structure.hpp"
#include "io/io_test_support.hpp"

using grainpack::Vec3;

TEST_CASE("CSV: a particle list reads back exactly", "[io][csv]") {
  grainpack::Rng rng(21);
  const io_test::Mixed structure = io_test::mixed_structure(rng, 12);
  const io_test::ScratchDirectory dir("csv_roundtrip");
  const std::filesystem::path path = dir / "particles.csv";
  grainpack::write_particle_csv(path, structure, {.length_unit = "mm"});

  const std::string text = io_test::slurp(path);
  CHECK(text.rfind("# grainpack particle list; length unit: mm; size: volume-equivalent diameter", 0) == 0);
  CHECK(text.find("\nid,shape_type,shape,tag,size[mm],x[mm],y[mm],z[mm],qw,qx,qy,qz,volume[mm^3],surface_area[mm^2]\n") !=
        std::string::npos);

  const grainpack::CsvParticleList list = grainpack::read_particle_csv(path);
  CHECK(list.length_unit == "mm");
  CHECK(list.size_measure == "volume-equivalent diameter");
  REQUIRE(list.particles.size() == structure.size());
  const char* names[] = {"sphere", "polyhedron", "ellipsoid"};
  structure.view().for_each_particle([&](const auto& shape, const grainpack::ParticleRecord& r) {
    const grainpack::CsvParticle& p = list.particles[r.index];
    CHECK(p.id == r.id);
    CHECK(p.shape_type == r.shape_type);
    CHECK(p.shape == names[r.shape_type]);
    CHECK(p.tag == 0);
    // Shortest round-trip text: every double comes back bit for bit.
    CHECK(p.position == r.pose.position);
    CHECK(p.orientation.coeffs() == r.pose.orientation.coeffs());
    CHECK(p.volume == shape.volume());
    CHECK(p.surface_area == shape.surface_area());
    CHECK(p.size == grainpack::volume_equivalent_diameter(shape));
  });
}

TEST_CASE("CSV: units, scale and the sieve-size column", "[io][csv]") {
  grainpack::PackedStructure<grainpack::Sphere> spheres;
  spheres.add(grainpack::Sphere(0.002), {Vec3(0.01, 0.02, 0.03), Eigen::Quaterniond::Identity()});
  std::ostringstream out;
  grainpack::write_particle_csv(out, spheres,
                                {.length_unit = "mm", .length_scale = 1000.0, .size = grainpack::SizeMeasure::sieve_size});
  const std::string text = out.str();
  CHECK(text.find("size: sieve size") != std::string::npos);
  const io_test::ScratchDirectory dir("csv_units");
  { std::ofstream(dir / "s.csv") << text; }
  const grainpack::CsvParticleList list = grainpack::read_particle_csv(dir / "s.csv");
  REQUIRE(list.particles.size() == 1);
  CHECK(list.size_measure == "sieve size");
  CHECK(list.particles[0].position.x() == 0.01 * 1000.0);
  CHECK(list.particles[0].size == Approx(4.0).epsilon(1e-9));  // a sphere's sieve size is its diameter
  CHECK(list.particles[0].volume == Approx(4.0 / 3.0 * std::numbers::pi * 8.0));
  CHECK_THROWS_AS(grainpack::write_particle_csv(out, spheres, {.length_unit = "m,m"}), std::invalid_argument);
}

TEST_CASE("CSV: a World writes through its structure view", "[io][csv]") {
  grainpack::World<grainpack::Sphere> world(grainpack::WorldDef{.gravity = Vec3::Zero()});
  world.add(grainpack::Sphere(0.01), {Vec3(0.0, 0.0, 0.1), Eigen::Quaterniond::Identity()});
  world.add(grainpack::Sphere(0.02), {Vec3(0.5, 0.0, 0.1), Eigen::Quaterniond::Identity()});
  std::ostringstream out;
  grainpack::write_particle_csv(out, world);
  const std::string text = out.str();
  // id, type and name, then (after the size) position and the identity quaternion.
  CHECK(text.find("\n0,0,sphere,") != std::string::npos);
  CHECK(text.find(",0,0,0.1,1,0,0,0,") != std::string::npos);
  CHECK(text.find("\n1,0,sphere,") != std::string::npos);
  CHECK(text.find(",0.5,0,0.1,1,0,0,0,") != std::string::npos);
}

TEST_CASE("CSV: file errors name the path and the line", "[io][csv]") {
  grainpack::PackedStructure<grainpack::Sphere> one;
  one.add(grainpack::Sphere(1.0), {});
  CHECK_THROWS_WITH(grainpack::write_particle_csv(std::filesystem::path("/nonexistent_grainpack_dir/p.csv"), one),
                    Catch::Contains("/nonexistent_grainpack_dir/p.csv"));
  CHECK_THROWS_WITH(grainpack::read_particle_csv("/nonexistent_grainpack_dir/p.csv"),
                    Catch::Contains("/nonexistent_grainpack_dir/p.csv") && Catch::Contains("cannot open"));
  const io_test::ScratchDirectory dir("csv_errors");
  {
    std::ofstream bad(dir / "bad.csv");
    bad << "# grainpack particle list; length unit: m; size: volume-equivalent diameter\n"
        << "id,shape_type,shape,size[m],x[m],y[m],z[m],qw,qx,qy,qz,volume[m^3],surface_area[m^2]\n"
        << "0,0,sphere,2,0,0,0,1,0,0,0,4.18,12.5\n"
        << "1,0,sphere,2,zero,0,0,1,0,0,0,4.18,12.5\n";
  }
  CHECK_THROWS_WITH(grainpack::read_particle_csv(dir / "bad.csv"),
                    Catch::Contains("bad.csv") && Catch::Contains("line 4") && Catch::Contains("'zero'"));
  std::ofstream(dir / "short.csv") << "id,shape_type\n0,1\n";
  CHECK_THROWS_WITH(grainpack::read_particle_csv(dir / "short.csv"), Catch::Contains("line 2"));
}

TEST_CASE("CSV: each grain's tag from the World is in the tag column", "[io][csv]") {
  grainpack::World<grainpack::Sphere, grainpack::Ellipsoid> world(grainpack::WorldDef{.gravity = Vec3::Zero()});
  const std::uint32_t tags[] = {3, 0, 4'294'967'295u, 12};
  for (int n = 0; n < 4; ++n) {
    const grainpack::Pose pose{Vec3(0.1 * n, 0.0, 0.0), Eigen::Quaterniond::Identity()};
    if (n % 2 == 0) {
      world.add(grainpack::Sphere(0.01), pose, Vec3::Zero(), Vec3::Zero(), 0, tags[n]);
    } else {
      world.add(grainpack::Ellipsoid(0.02, 0.01, 0.005), pose, Vec3::Zero(), Vec3::Zero(), 0, tags[n]);
    }
  }
  world.step(3);
  const io_test::ScratchDirectory dir("csv_tags");
  grainpack::write_particle_csv(dir / "tags.csv", world);
  const std::string text = io_test::slurp(dir / "tags.csv");
  CHECK(text.rfind("# grainpack particle list; length unit: m;", 0) == 0);  // SI, as the World
  CHECK(text.find("\n0,0,sphere,3,") != std::string::npos);
  CHECK(text.find("\n2,0,sphere,4294967295,") != std::string::npos);
  CHECK(text.find("\n3,1,ellipsoid,12,") != std::string::npos);
  const grainpack::CsvParticleList list = grainpack::read_particle_csv(dir / "tags.csv");
  REQUIRE(list.particles.size() == 4);
  for (const grainpack::CsvParticle& p : list.particles) {
    CHECK(p.tag == world.tag(p.id));
    CHECK(p.position == world.pose(p.id).position);
  }
}

TEST_CASE("CSV: lists without the tag column still read, with tags 0", "[io][csv]") {
  const io_test::ScratchDirectory dir("csv_old");
  {
    std::ofstream old(dir / "old.csv");
    old << "# grainpack particle list; length unit: m; size: volume-equivalent diameter\n"
        << "id,shape_type,shape,size[m],x[m],y[m],z[m],qw,qx,qy,qz,volume[m^3],surface_area[m^2]\n"
        << "5,0,sphere,2,0.5,0,0,1,0,0,0,4.18,12.5\n";
  }
  const grainpack::CsvParticleList list = grainpack::read_particle_csv(dir / "old.csv");
  REQUIRE(list.particles.size() == 1);
  CHECK(list.particles[0].id == 5);
  CHECK(list.particles[0].tag == 0);
  CHECK(list.particles[0].position.x() == 0.5);
  CHECK(list.particles[0].surface_area == 12.5);
  // With the tag column, a bad tag is named with its line; a row must have all 14 fields.
  {
    std::ofstream bad(dir / "bad_tag.csv");
    bad << "id,shape_type,shape,tag,size[m],x[m],y[m],z[m],qw,qx,qy,qz,volume[m^3],surface_area[m^2]\n"
        << "0,0,sphere,-1,2,0,0,0,1,0,0,0,4.18,12.5\n";
  }
  CHECK_THROWS_WITH(grainpack::read_particle_csv(dir / "bad_tag.csv"),
                    Catch::Contains("line 2") && Catch::Contains("tag '-1'"));
  {
    std::ofstream short_row(dir / "short_row.csv");
    short_row << "id,shape_type,shape,tag,size[m],x[m],y[m],z[m],qw,qx,qy,qz,volume[m^3],surface_area[m^2]\n"
              << "0,0,sphere,2,0,0,0,1,0,0,0,4.18,12.5\n";
  }
  CHECK_THROWS_WITH(grainpack::read_particle_csv(dir / "short_row.csv"), Catch::Contains("expected 14"));
  // Field numbers in messages are the file's: x is field 6 with the tag column, 5 without.
  {
    std::ofstream bad_x(dir / "bad_x.csv");
    bad_x << "id,shape_type,shape,tag,size[m],x[m],y[m],z[m],qw,qx,qy,qz,volume[m^3],surface_area[m^2]\n"
          << "0,0,sphere,1,2,zero,0,0,1,0,0,0,4.18,12.5\n";
    std::ofstream old_bad_x(dir / "old_bad_x.csv");
    old_bad_x << "id,shape_type,shape,size[m],x[m],y[m],z[m],qw,qx,qy,qz,volume[m^3],surface_area[m^2]\n"
              << "0,0,sphere,2,zero,0,0,1,0,0,0,4.18,12.5\n";
  }
  CHECK_THROWS_WITH(grainpack::read_particle_csv(dir / "bad_x.csv"), Catch::Contains("field 6 'zero'"));
  CHECK_THROWS_WITH(grainpack::read_particle_csv(dir / "old_bad_x.csv"), Catch::Contains("field 5 'zero'"));
}
