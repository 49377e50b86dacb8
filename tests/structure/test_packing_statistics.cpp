// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "grainpack/analysis/clipping.hpp"
#include "grainpack/analysis/structure.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/dem/world.hpp"
#include "grainpack/grading/size_distribution.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"
#include "grainpack/shapes/sphere.hpp"
#include "grainpack/structure/contact_network.hpp"
#include "grainpack/structure/order_parameter.hpp"
#include "grainpack/structure/packing_statistics.hpp"
#include "grainpack/structure/world_structure.hpp"
#include "support/test_shapes.hpp"

using grainpack::ConvexPolyhedron;
using grainpack::Ellipsoid;
using grainpack::Pose;
using grainpack::Sphere;
using grainpack::Vec3;
using Region = Eigen::AlignedBox3d;

namespace {

using std::numbers::pi;

Eigen::Quaterniond random_rotation(grainpack::Rng& rng) {
  const Eigen::Vector4d q = grainpack::random_unit_quaternion_wxyz(rng);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

Pose at(const Vec3& x, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) { return Pose{x, q}; }

using grainpack_test::HostEllipsoid;  // a host code's own shape (tests/support/test_shapes.hpp)

// A window of n x n x n lattice periods at a random offset: it holds exactly n^3 cells of
// solid, whatever the offset, so its packing fraction is the lattice's.
Region periodic_window(grainpack::Rng& rng, int n, double period = 1.0) {
  const Vec3 offset(grainpack::uniform(rng, 0, period), grainpack::uniform(rng, 0, period),
                    grainpack::uniform(rng, 0, period));
  return Region(offset, offset + Vec3::Constant(n * period));
}

}  // namespace

TEST_CASE("Packing fraction: simple cubic spheres give pi/6 in any window of whole periods", "[structure]") {
  // Every window boundary cuts spheres (through their centres for the first window, off
  // centre for the others), so the exactness of the partial volumes is what is tested.
  grainpack::PackedStructure<Sphere> lattice;
  for (int i = -1; i <= 5; ++i)
    for (int j = -1; j <= 5; ++j)
      for (int k = -1; k <= 5; ++k) lattice.add(Sphere(0.5), at(Vec3(i, j, k)));
  CHECK(grainpack::packing_fraction(lattice, Region(Vec3::Zero(), Vec3::Constant(4.0))) ==
        Approx(pi / 6.0).epsilon(1e-10));
  grainpack::Rng rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    CHECK(grainpack::packing_fraction(lattice, periodic_window(rng, 3)) == Approx(pi / 6.0).epsilon(1e-10));
  }
  // The bulk window: a container of the lattice less half a period from every wall.
  CHECK(grainpack::bulk_packing_fraction(lattice, Region(Vec3::Constant(-0.5), Vec3::Constant(4.5)), 0.5) ==
        Approx(pi / 6.0).epsilon(1e-10));
}

TEST_CASE("Packing fraction: FCC spheres give pi/sqrt(18) = 0.7405", "[structure]") {
  // Kepler's density, pi / sqrt(18) = 0.74048 (Hales 2005 proved it the densest).
  const double a = 1.0, r = a / (2.0 * std::numbers::sqrt2);
  const std::array<Vec3, 4> basis{Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  grainpack::PackedStructure<Sphere> fcc;
  for (int i = -1; i <= 4; ++i)
    for (int j = -1; j <= 4; ++j)
      for (int k = -1; k <= 4; ++k)
        for (const Vec3& b : basis) fcc.add(Sphere(r), at(a * (Vec3(i, j, k) + b)));
  grainpack::Rng rng(12);
  for (int trial = 0; trial < 3; ++trial) {
    CHECK(grainpack::packing_fraction(fcc, periodic_window(rng, 2, a)) ==
          Approx(pi / std::sqrt(18.0)).epsilon(1e-10));
  }
}

TEST_CASE("Packing fraction: rotated polyhedra and ellipsoids on a lattice are exact", "[structure]") {
  grainpack::Rng rng(13);
  // Equal orientations on a unit lattice, sized to fit their cells: the fraction is V / 1.
  const Eigen::Quaterniond q = random_rotation(rng);
  const ConvexPolyhedron octahedron = grainpack::make_polyhedron(grainpack::PolyhedronKind::octahedron_1, 0.7);
  const ConvexPolyhedron cube = grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_1, 0.55);
  const Ellipsoid ellipsoid(0.45, 0.3, 0.2);
  REQUIRE(octahedron.bounding_radius() < 0.5);
  REQUIRE(cube.bounding_radius() < 0.5);
  grainpack::PackedStructure<ConvexPolyhedron> octahedra, cubes;
  grainpack::PackedStructure<Ellipsoid> ellipsoids;
  for (int i = -1; i <= 4; ++i)
    for (int j = -1; j <= 4; ++j)
      for (int k = -1; k <= 4; ++k) {
        octahedra.add(octahedron, at(Vec3(i, j, k), q));
        cubes.add(cube, at(Vec3(i, j, k), q));
        ellipsoids.add(ellipsoid, at(Vec3(i, j, k), q));
      }
  const Region window = periodic_window(rng, 3);
  CHECK(grainpack::packing_fraction(octahedra, window) == Approx(octahedron.volume()).epsilon(1e-12));
  CHECK(grainpack::packing_fraction(cubes, window) == Approx(0.55 * 0.55 * 0.55).epsilon(1e-12));
  CHECK(grainpack::packing_fraction(ellipsoids, window) == Approx(ellipsoid.volume()).epsilon(1e-10));
}

TEST_CASE("Packing fraction: a host shape is counted through its mesh to 0.1%", "[structure]") {
  // Shapes the library cannot clip exactly are clipped as meshes at R/16, and the kept mesh
  // fraction scales the exact volume; the residual error is that of the mesh's shape, well
  // below 0.1% here (an ellipsoid's mesh volume at R/16 is 0.2% low, mostly cancelled).
  grainpack::Rng rng(14);
  const HostEllipsoid host{Vec3(0.45, 0.3, 0.2)};
  const Eigen::Quaterniond q = random_rotation(rng);
  grainpack::PackedStructure<HostEllipsoid> lattice;
  for (int i = -1; i <= 3; ++i)
    for (int j = -1; j <= 3; ++j)
      for (int k = -1; k <= 3; ++k) lattice.add(host, at(Vec3(i, j, k), q));
  CHECK(grainpack::packing_fraction(lattice, periodic_window(rng, 2)) == Approx(host.volume()).epsilon(1e-3));
}

TEST_CASE("Packing fraction: a periodic structure counts the images across the cell faces", "[structure]") {
  // Sphere centres on the faces of the periodic cell [0, 4)^3: without the images half of each
  // boundary sphere would be missing.
  grainpack::PackedStructure<Sphere> lattice;
  lattice.domain.lower = Vec3::Zero();
  lattice.domain.upper = Vec3::Constant(4.0);
  lattice.domain.periodic = {true, true, true};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) lattice.add(Sphere(0.5), at(Vec3(i, j, k)));
  CHECK(grainpack::packing_fraction(lattice, Region(Vec3::Zero(), Vec3::Constant(4.0))) ==
        Approx(pi / 6.0).epsilon(1e-10));
}

TEST_CASE("Packing profile: a layer of spheres on a wall is zero at the wall and peaks at one radius", "[structure]") {
  // Spheres of radius R on a square lattice of spacing 2R, touching the wall z = 0: the solid
  // area fraction at height z is pi (R^2 - (z - R)^2) / (2R)^2, so a slab [z0, z1] holds
  // pi / (4 R^2) * integral of that bracket (Desmond & Weeks 2009 for the shape of the wall
  // effect: zero at the wall, a peak at one radius).
  const double radius = 1.0, thickness = 0.125;
  grainpack::PackedStructure<Sphere> layer;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) layer.add(Sphere(radius), at(Vec3(radius * (2 * i + 1), radius * (2 * j + 1), radius)));
  const Region region(Vec3::Zero(), Vec3(12.0, 12.0, 3.0));
  const grainpack::PackingProfile profile =
      grainpack::packing_profile(layer, region, 2, grainpack::BoxFace::lower, thickness);
  REQUIRE(profile.fraction.size() == 24);
  const auto primitive = [&](double z) { return radius * radius * z - std::pow(z - radius, 3) / 3.0; };
  for (std::size_t k = 0; k < profile.fraction.size(); ++k) {
    const double z0 = std::min(2.0 * radius, k * thickness), z1 = std::min(2.0 * radius, (k + 1) * thickness);
    const double expected = pi / (4.0 * radius * radius) * (primitive(z1) - primitive(z0)) / thickness;
    CHECK(profile.fraction[k] == Approx(expected).margin(1e-12).epsilon(0));
  }
  CHECK(profile.fraction.front() < 0.1);
  const auto peak = std::max_element(profile.fraction.begin(), profile.fraction.end()) - profile.fraction.begin();
  CHECK(std::abs(profile.distance[static_cast<std::size_t>(peak)] - radius) <= thickness);
  // The same slabs counted from the upper face of a region ending at z = 2R.
  const grainpack::PackingProfile upper =
      grainpack::packing_profile(layer, Region(Vec3(0, 0, -1), Vec3(12.0, 12.0, 2.0)), 2, grainpack::BoxFace::upper, thickness, 16);
  for (std::size_t k = 0; k < 16; ++k) CHECK(upper.fraction[k] == Approx(profile.fraction[15 - k]).margin(1e-12).epsilon(0));
}

TEST_CASE("Packing profile: a slab's value is the mean of the plane area fractions across it", "[structure]") {
  // Two independent paths: the 3D clip of each polyhedron by the slab, and Simpson's rule over
  // exact section areas. Between the heights of the vertices the area of a polyhedron's section
  // is a quadratic (Simpson is exact there); a fine composite rule bounds the kinks.
  grainpack::Rng rng(15);
  grainpack::PackedStructure<ConvexPolyhedron, Ellipsoid> layer;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const Vec3 x(1.0 + 2.0 * i, 1.0 + 2.0 * j, 1.0);
      if ((i + j) % 2 == 0) {
        layer.add(grainpack::random_octahedron(rng, 1.8), at(x, random_rotation(rng)));
      } else {
        layer.add(Ellipsoid(0.9, 0.6, 0.5), at(x, random_rotation(rng)));
      }
    }
  const Region region(Vec3(0.3, 0.3, 0.0), Vec3(7.7, 7.7, 2.0));  // laterally cuts the outer particles
  const double thickness = 0.5;
  const grainpack::PackingProfile profile = grainpack::packing_profile(layer, region, 2, grainpack::BoxFace::lower, thickness);
  REQUIRE(profile.fraction.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    const int intervals = 400;
    double sum = 0.0;
    for (int n = 0; n <= intervals; ++n) {
      const double z = k * thickness + thickness * n / intervals;
      const double weight = (n == 0 || n == intervals) ? 1.0 : (n % 2 == 1 ? 4.0 : 2.0);
      sum += weight * grainpack::section_area_fraction(layer, grainpack::SectionPlane{Vec3(0, 0, z), Vec3::UnitZ()}, region).fraction;
    }
    const double simpson_mean = sum / (3.0 * intervals);
    CHECK(profile.fraction[k] == Approx(simpson_mean).margin(1e-5).epsilon(0));
  }
}

namespace {

// Random non-overlapping spheres, cubes and octahedra with centres in [0, L]^3 (so some stick
// out of the window), by rejection with the exact narrowphase.
grainpack::PackedStructure<Sphere, ConvexPolyhedron> random_arrangement(grainpack::Rng& rng, double length, int attempts) {
  grainpack::PackedStructure<Sphere, ConvexPolyhedron> out;
  std::vector<std::pair<int, std::size_t>> placed;  // (kind, index in its list)
  std::vector<Sphere> spheres;
  std::vector<ConvexPolyhedron> polyhedra;
  std::vector<Pose> sphere_poses, polyhedron_poses;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const Pose pose = at(Vec3(grainpack::uniform(rng, 0, length), grainpack::uniform(rng, 0, length),
                              grainpack::uniform(rng, 0, length)),
                         random_rotation(rng));
    const double u = grainpack::uniform01(rng);
    const bool is_sphere = u < 0.4;
    const Sphere sphere(grainpack::uniform(rng, 0.5, 1.0));
    const ConvexPolyhedron polyhedron = grainpack::make_polyhedron(
        u < 0.7 ? grainpack::PolyhedronKind::hexahedron_1 : grainpack::PolyhedronKind::octahedron_1,
        grainpack::uniform(rng, 0.8, 1.6));
    bool free = true;
    const auto test = [&](const auto& shape) {
      for (std::size_t i = 0; free && i < spheres.size(); ++i) {
        free = grainpack::collide(shape, pose, spheres[i], sphere_poses[i]).status == grainpack::ContactStatus::separated;
      }
      for (std::size_t i = 0; free && i < polyhedra.size(); ++i) {
        free = grainpack::collide(shape, pose, polyhedra[i], polyhedron_poses[i]).status == grainpack::ContactStatus::separated;
      }
    };
    if (is_sphere) test(sphere); else test(polyhedron);
    if (!free) continue;
    if (is_sphere) {
      spheres.push_back(sphere);
      sphere_poses.push_back(pose);
      out.add(sphere, pose);
    } else {
      polyhedra.push_back(polyhedron);
      polyhedron_poses.push_back(pose);
      out.add(polyhedron, pose);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("Delesse: the mean section area fraction over random planes is the volume fraction", "[structure]") {
  // Delesse (1847): E[A_A] = V_V for isotropic uniform random sections; for parallel planes at
  // uniform random offsets it holds for any structure (Cavalieri), with a sampling error the
  // standard error measures. Checked within 3 standard errors, for a normal along an axis and
  // an oblique one (whose window areas vary; the ratio estimator then applies).
  grainpack::Rng rng(16);
  const double length = 8.0;
  const auto arrangement = random_arrangement(rng, length, 400);
  REQUIRE(arrangement.size() > 60);
  const Region window(Vec3::Zero(), Vec3::Constant(length));
  const double exact = grainpack::packing_fraction(arrangement, window);
  INFO("particles " << arrangement.size() << ", exact volume fraction " << exact);
  REQUIRE(exact > 0.1);
  for (const Vec3& normal : {Vec3(0, 0, 1), Vec3(0.3, -0.5, 1.0)}) {
    const grainpack::SectionFractionEstimate estimate =
        grainpack::random_section_fractions(arrangement, window, normal, 400, rng);
    INFO("normal " << normal.transpose() << ": mean " << estimate.mean << " +- " << estimate.standard_error);
    CHECK(std::abs(estimate.mean - exact) < 3.0 * estimate.standard_error);
    CHECK(estimate.standard_error < 0.02);  // the test has power: the error bar is tight
  }
}

TEST_CASE("Section area fraction: exact for spheres cut through their centres", "[structure]") {
  // The plane z = 0 through a simple cubic layer of unit-spacing spheres of radius 0.5: every
  // cell of the window [0, 4] x [0, 4] holds pi/4 of a disc.
  grainpack::PackedStructure<Sphere> lattice;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      for (int k = -1; k <= 1; ++k) lattice.add(Sphere(0.5), at(Vec3(i, j, k)));
  const grainpack::SectionAreaFraction f = grainpack::section_area_fraction(
      lattice, grainpack::SectionPlane{Vec3::Zero(), Vec3::UnitZ()}, Region(Vec3(0, 0, -1), Vec3(4, 4, 1)));
  CHECK(f.window_area == Approx(16.0));
  CHECK(f.fraction == Approx(pi / 4.0).epsilon(1e-12));
  CHECK(f.particles_cut == 25);
}

TEST_CASE("Coordination: a simple cubic lattice has 6 contacts per particle", "[structure]") {
  grainpack::PackedStructure<Sphere> periodic;
  periodic.domain.lower = Vec3::Zero();
  periodic.domain.upper = Vec3::Constant(4.0);
  periodic.domain.periodic = {true, true, true};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) periodic.add(Sphere(0.5), at(Vec3(i, j, k)));
  const grainpack::CoordinationStatistics z = grainpack::coordination_statistics(periodic, 1e-9);
  CHECK(z.mean == 6.0);
  CHECK(z.particle_contacts == 3 * 64);
  CHECK(z.rattlers == 0);
  REQUIRE(z.histogram.size() == 7);
  CHECK(z.histogram[6] == 64);

  // A finite 3 x 3 x 3 block: 3 * 3 * 3 * 2 = 54 bonds, mean 108 / 27 = 4; the centre has 6.
  grainpack::PackedStructure<Sphere> block;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) block.add(Sphere(0.5), at(Vec3(i, j, k)));
  const grainpack::CoordinationStatistics b = grainpack::coordination_statistics(block, 1e-9);
  CHECK(b.particle_contacts == 54);
  CHECK(b.mean == Approx(4.0));
  CHECK(b.contacts_per_particle[13] == 6);
  // A gap of 1e-6 is not a contact at a tolerance of 1e-9, and is at 1e-5.
  grainpack::PackedStructure<Sphere, ConvexPolyhedron> pair;
  pair.add(Sphere(0.5), at(Vec3::Zero()));
  pair.add(grainpack::make_polyhedron(grainpack::PolyhedronKind::hexahedron_1, 1.0), at(Vec3(1.0 + 1e-6, 0, 0)));
  CHECK(grainpack::find_contacts(pair, 1e-9).empty());
  const auto touching = grainpack::find_contacts(pair, 1e-5);
  REQUIRE(touching.size() == 1);
  CHECK(touching[0].distance == Approx(1e-6).margin(1e-9).epsilon(0));
}

TEST_CASE("Coordination: from the World's contact list", "[structure]") {
  // A 3 x 3 x 3 block of slightly overlapping spheres in a World without gravity: after one
  // step its contact list gives the same 54 bonds as the geometry.
  grainpack::World<Sphere> world(grainpack::WorldDef{.gravity = Vec3::Zero()});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) world.add(Sphere(0.5005), at(Vec3(i, j, k)));
  world.step(1);
  const grainpack::CoordinationStatistics z = grainpack::coordination_statistics(world, world.contacts());
  CHECK(z.particle_contacts == 54);
  CHECK(z.mean == Approx(4.0));
  CHECK(grainpack::coordination_statistics(world, 0.0).particle_contacts == 54);
}

TEST_CASE("Bond order: Q_l of single bonds and of the ideal neighbour shells", "[structure][order]") {
  // Addition theorem: sum_m |Y_lm(r)|^2 = (2l + 1) / (4 pi), so one bond has Q_l = 1.
  grainpack::Rng rng(17);
  for (int l = 0; l <= 12; ++l) {
    const Vec3 bond = grainpack::random_unit_vector(rng);
    CHECK(grainpack::bond_order_parameter(std::vector<Vec3>{bond}, l) == Approx(1.0).epsilon(1e-12));
  }
  // Shells of Steinhardt, Nelson & Ronchetti 1983 (Table I); five digits as tabulated by
  // Lechner & Dellago 2008 (J. Chem. Phys. 129:114707).
  std::vector<Vec3> sc{Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ()};
  CHECK(grainpack::bond_order_parameter(sc, 4) == Approx(0.76376).margin(1e-5).epsilon(0));
  CHECK(grainpack::bond_order_parameter(sc, 6) == Approx(0.35355).margin(1e-5).epsilon(0));
  std::vector<Vec3> icosahedron;
  const double phi = std::numbers::phi;
  for (const double s : {-1.0, 1.0})
    for (const double t : {-1.0, 1.0}) {
      icosahedron.emplace_back(0, s, t * phi);
      icosahedron.emplace_back(s, t * phi, 0);
      icosahedron.emplace_back(t * phi, 0, s);
    }
  CHECK(grainpack::bond_order_parameter(icosahedron, 4) == Approx(0.0).margin(1e-12).epsilon(0));
  CHECK(grainpack::bond_order_parameter(icosahedron, 6) == Approx(0.66332).margin(1e-5).epsilon(0));
  std::vector<Vec3> hcp;  // six in the plane, three above and three below, eclipsed
  for (int k = 0; k < 6; ++k) hcp.emplace_back(std::cos(k * pi / 3), std::sin(k * pi / 3), 0.0);
  for (const double z : {-1.0, 1.0})
    for (int k = 0; k < 3; ++k) {
      const double angle = pi / 6 + k * 2 * pi / 3;
      hcp.emplace_back(std::cos(angle) / std::sqrt(3.0), std::sin(angle) / std::sqrt(3.0), z * std::sqrt(2.0 / 3.0));
    }
  CHECK(grainpack::bond_order_parameter(hcp, 6) == Approx(0.48476).margin(1e-5).epsilon(0));
}

TEST_CASE("Bond order: Q6 of an FCC packing is 0.5745, of random points about N^-1/2", "[structure][order]") {
  const double r = 1.0 / (2.0 * std::numbers::sqrt2);
  const std::array<Vec3, 4> basis{Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  grainpack::PackedStructure<Sphere> fcc;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (const Vec3& b : basis) fcc.add(Sphere(r), at(Vec3(i, j, k) + b));
  const auto contacts = grainpack::find_contacts(fcc, 1e-9);
  CHECK(grainpack::bond_order_parameter(fcc, contacts, 6) == Approx(0.57452).margin(1e-5).epsilon(0));
  CHECK(grainpack::bond_order_parameter(fcc, contacts, 4) == Approx(0.19094).margin(1e-5).epsilon(0));

  // Independent isotropic bonds: E[Q_l^2] = 1 / N_bonds; Q6^2 N_b is then about chi^2_13 / 13,
  // which exceeds 3^2 with probability far below 1e-6.
  grainpack::Rng rng(18);
  grainpack::PackedStructure<Sphere> cloud;
  for (int n = 0; n < 600; ++n) {
    cloud.add(Sphere(0.1), at(Vec3(grainpack::uniform(rng, 0, 10), grainpack::uniform(rng, 0, 10), grainpack::uniform(rng, 0, 10))));
  }
  const auto neighbours = grainpack::neighbor_pairs(cloud, 1.5);
  REQUIRE(neighbours.size() > 300);
  const double q6 = grainpack::bond_order_parameter(cloud, neighbours, 6);
  INFO("bonds " << neighbours.size() << ", Q6 " << q6);
  CHECK(q6 * std::sqrt(static_cast<double>(neighbours.size())) < 3.0);
  CHECK(q6 < 0.1);
}

TEST_CASE("Sizes: S-V fits and grading of the packed particles", "[structure]") {
  // Spheres of any sizes lie on S = 4.836 V^(2/3) exactly (He et al. 2015, Eq. 1).
  grainpack::Rng rng(19);
  grainpack::PackedStructure<Sphere, ConvexPolyhedron> mixed;
  for (int n = 0; n < 20; ++n) mixed.add(Sphere(grainpack::uniform(rng, 0.5, 2.0)), at(Vec3(3.0 * n, 0, 0)));
  const grainpack::ParticleSizes spheres_only = grainpack::particle_sizes(mixed);
  const grainpack::SurfaceVolumeStatistics sv = grainpack::surface_volume_statistics(spheres_only);
  CHECK(sv.a_prime.a_prime == Approx(grainpack::sphere_a_prime).epsilon(1e-12));
  REQUIRE(sv.power_law.has_value());
  CHECK(sv.power_law->b == Approx(2.0 / 3.0).epsilon(1e-10));
  CHECK(sv.mean_sphericity == Approx(1.0).epsilon(1e-12));
  for (std::size_t i = 0; i < spheres_only.size.size(); ++i) {
    CHECK(spheres_only.size[i] == Approx(std::cbrt(6.0 * spheres_only.volume[i] / pi)));
  }
  // Cement octahedra with the default spread: a' near the 5.80 the spec is calibrated to
  // (He et al. 2015, section 3), within the sampling spread of 200 grains.
  for (int n = 0; n < 200; ++n) mixed.add(grainpack::random_octahedron(rng, grainpack::uniform(rng, 10, 50)), at(Vec3(0, 100.0 * n, 0)));
  grainpack::ParticleSizes all = grainpack::particle_sizes(mixed);
  grainpack::ParticleSizes octahedra;
  octahedra.volume.assign(all.volume.begin() + 20, all.volume.end());
  octahedra.surface_area.assign(all.surface_area.begin() + 20, all.surface_area.end());
  octahedra.size.assign(all.size.begin() + 20, all.size.end());
  CHECK(grainpack::surface_volume_statistics(octahedra).a_prime.a_prime == Approx(5.80).margin(0.05).epsilon(0));
  // Grading by sieve size: a sphere's sieve size is its diameter.
  const grainpack::ParticleSizes sieved = grainpack::particle_sizes(mixed, grainpack::SizeMeasure::sieve_size);
  for (std::size_t i = 0; i < 20; ++i) CHECK(sieved.size[i] == Approx(2.0 * std::cbrt(3.0 * sieved.volume[i] / (4.0 * pi))).epsilon(1e-6));
  const grainpack::Grading target = grainpack::fuller(0.5, 60.0, 0.5);
  const std::vector<double> sieves{1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0};
  const grainpack::GradingComparison grading = grainpack::compare_grading(target, sieved, sieves);
  double below_4 = 0.0, total = 0.0;
  for (std::size_t i = 0; i < sieved.size.size(); ++i) {
    total += sieved.volume[i];
    if (sieved.size[i] <= 4.0) below_4 += sieved.volume[i];
  }
  CHECK(grading.achieved_percent[2] == Approx(100.0 * below_4 / total));
  CHECK(grading.achieved_percent.back() == Approx(100.0));
}

TEST_CASE("Packing statistics: bad input is rejected with the parameter named", "[structure]") {
  grainpack::PackedStructure<Sphere> one;
  one.add(Sphere(1.0), at(Vec3::Zero()));
  CHECK_THROWS_WITH(grainpack::packing_fraction(one, Region(Vec3::Zero(), Vec3(1, 0, 1))),
                    Catch::Contains("window extent along axis 1"));
  CHECK_THROWS_WITH(grainpack::bulk_window(Region(Vec3::Zero(), Vec3::Ones()), 0.6), Catch::Contains("margin"));
  CHECK_THROWS_WITH(grainpack::packing_profile(one, Region(Vec3::Zero(), Vec3::Ones()), 3, grainpack::BoxFace::lower, 0.1),
                    Catch::Contains("axis"));
  CHECK_THROWS_WITH(grainpack::packing_profile(one, Region(Vec3::Zero(), Vec3::Ones()), 2, grainpack::BoxFace::lower, 0.1, 11),
                    Catch::Contains("slab_count"));
  CHECK_THROWS_AS(grainpack::find_contacts(one, -1.0), std::invalid_argument);
  const std::vector<std::pair<std::size_t, std::size_t>> unknown{{0, 7}};
  CHECK_THROWS_WITH(grainpack::coordination_statistics(one, unknown), Catch::Contains("id"));
  CHECK_THROWS_WITH(grainpack::bond_order_parameter(std::vector<Vec3>{Vec3::Zero()}, 6), Catch::Contains("bond 0"));
  CHECK_THROWS_WITH(grainpack::bond_order_parameter(std::vector<Vec3>{Vec3::UnitX()}, -1), Catch::Contains("l = -1"));
}

TEST_CASE("Structure view: a host code's own arrays, ids and all", "[structure]") {
  // A host stepper keeps its particles in its own arrays; a StructureView points at them.
  std::vector<Sphere> shapes(27, Sphere(0.5));
  std::vector<Vec3> positions;
  std::vector<Eigen::Quaterniond> orientations(27, Eigen::Quaterniond::Identity());
  std::vector<std::size_t> ids;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        positions.emplace_back(i, j, k);
        ids.push_back(1000 + 10 * ids.size());  // the host's own numbering
      }
  const auto view = grainpack::make_structure(grainpack::ParticleSpan<Sphere>{shapes, positions, orientations, {}, ids});
  CHECK(view.size() == 27);
  CHECK(grainpack::packing_fraction(view, Region(Vec3::Zero(), Vec3::Constant(2.0))) == Approx(pi / 6.0).epsilon(1e-10));
  const auto contacts = grainpack::find_contacts(view, 1e-9);
  REQUIRE(contacts.size() == 54);
  CHECK(contacts.front().first >= 1000);
  const grainpack::CoordinationStatistics z = grainpack::coordination_statistics(view, contacts);
  CHECK(z.mean == Approx(4.0));
  CHECK(z.contacts_per_particle[13] == 6);
  // Spans of different lengths are refused, naming the array.
  std::vector<Vec3> short_positions(positions.begin(), positions.end() - 1);
  CHECK_THROWS_WITH(grainpack::make_structure(grainpack::ParticleSpan<Sphere>{shapes, short_positions, orientations}),
                    Catch::Contains("positions"));
}
