// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.

// Containers beyond the box: a cylinder (any coordinate axis, open or closed top) and a convex
// container of planes know their volume, their inside and their walls.

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "grainpack/dem/world.hpp"
#include "grainpack/packing/container.hpp"
#include "grainpack/random.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace test_container {

using namespace grainpack;

std::vector<Plane> box_planes(const Vec3& lower, const Vec3& upper) {
  std::vector<Plane> planes;
  for (int a = 0; a < 3; ++a) {
    planes.push_back(Plane::through(lower, Vec3::Unit(a)));
    planes.push_back(Plane::through(upper, -Vec3::Unit(a)));
  }
  return planes;
}

/// Whether x is on the free side of every wall (plane or cylinder).
bool inside_walls(const std::vector<Wall>& walls, const Vec3& x) {
  for (const Wall& w : walls) {
    const double d = w.kind == WallKind::plane ? w.plane.signed_distance(x) : w.cylinder.signed_distance(x);
    if (d < 0.0) return false;
  }
  return true;
}

// The test cases live in the namespace too: in the layer's unity build its helpers then hide
// other files' helpers of the same name.

TEST_CASE("Container: a cylinder on any axis knows its volume, its inside and its walls", "[packing][container]") {
  Rng rng(5);
  for (int axis = 0; axis < 3; ++axis) {
    for (const bool open_top : {false, true}) {
      const CylinderContainer c{axis, Vec3(0.1, -0.2, 0.3), 0.05, 0.12, open_top};
      CHECK(c.volume() == Approx(std::numbers::pi * 0.05 * 0.05 * 0.12).epsilon(1e-15));
      const std::vector<Wall> walls = container_walls(c);
      REQUIRE(walls.size() == (open_top ? 2u : 3u));
      CHECK(walls[0].kind == WallKind::cylinder);
      CHECK(walls[0].cylinder.radius == 0.05);
      CHECK(walls[0].cylinder.axis == Vec3::Unit(axis));
      CHECK(walls[1].kind == WallKind::plane);
      CHECK(walls[1].plane.normal == Vec3::Unit(axis));
      // The walls enclose the region: contains() agrees with them on random points around it
      // (below the lid's height when the top is open), and the points inside fill pi/4 of the box.
      const Container box = c.bounding_box();
      std::size_t inside = 0, total = 20000;
      for (std::size_t k = 0; k < total; ++k) {
        Vec3 x;
        for (int a = 0; a < 3; ++a) x[a] = uniform(rng, box.lower[a] - 0.01, box.upper[a] + 0.01);
        const bool below_top = x[axis] <= c.base[axis] + c.height;
        CHECK(c.contains(x) == (inside_walls(walls, x) && below_top));
        if ((x.array() >= box.lower.array()).all() && (x.array() <= box.upper.array()).all()) inside += c.contains(x);
      }
      CHECK(inside > 0);
    }
  }
  // The region's share of its bounding box: pi / 4, from 40000 uniform points (4 sigma).
  const CylinderContainer c{2, Vec3::Zero(), 1.0, 2.0};
  const Container box = c.bounding_box();
  CHECK(box.volume() == Approx(8.0).epsilon(1e-15));
  std::size_t inside = 0;
  const std::size_t total = 40000;
  for (std::size_t k = 0; k < total; ++k) {
    const Vec3 x(uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0), uniform(rng, 0.0, 2.0));
    inside += c.contains(x);
  }
  const double share = static_cast<double>(inside) / total, p = std::numbers::pi / 4;
  CHECK(share == Approx(p).margin(4.0 * std::sqrt(p * (1 - p) / total)));
}

TEST_CASE("Container: a convex container of planes knows its volume (box, tetrahedron, cut cube, prism)",
          "[packing][container]") {
  const ConvexContainer box(box_planes(Vec3(-1.0, 0.0, 2.0), Vec3(2.0, 0.5, 4.0)));
  CHECK(box.volume() == Approx(3.0 * 0.5 * 2.0).epsilon(1e-12));
  CHECK(box.vertices().size() == 8);
  CHECK(box.contains(Vec3(0.0, 0.25, 3.0)));
  CHECK_FALSE(box.contains(Vec3(0.0, 0.6, 3.0)));

  std::vector<Plane> tetrahedron{Plane::through(Vec3::Zero(), Vec3::UnitX()), Plane::through(Vec3::Zero(), Vec3::UnitY()),
                                 Plane::through(Vec3::Zero(), Vec3::UnitZ()),
                                 Plane::through(Vec3(1.0, 0.0, 0.0), -Vec3::Ones())};
  CHECK(ConvexContainer(tetrahedron).volume() == Approx(1.0 / 6.0).epsilon(1e-12));
  tetrahedron.push_back(Plane::through(Vec3(-1.0, 0.0, 0.0), Vec3::UnitX()));  // redundant
  CHECK(ConvexContainer(tetrahedron).volume() == Approx(1.0 / 6.0).epsilon(1e-12));

  // The unit cube cut by x + y + z <= 1.5 keeps half of it (central symmetry).
  std::vector<Plane> cut = box_planes(Vec3::Zero(), Vec3::Ones());
  cut.push_back(Plane::through(Vec3(0.5, 0.5, 0.5), -Vec3::Ones()));
  CHECK(ConvexContainer(cut).volume() == Approx(0.5).epsilon(1e-12));

  // A regular hexagonal prism of circumradius a, rotated: (3 sqrt 3 / 2) a^2 h.
  const double a = 0.07, h = 0.2;
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  const Vec3 shift(0.3, -0.1, 0.05);
  std::vector<Plane> prism;
  for (int k = 0; k < 6; ++k) {
    const double angle = k * std::numbers::pi / 3;
    const Vec3 outward(std::cos(angle), std::sin(angle), 0.0);
    prism.push_back(Plane::through(shift + rotation * (outward * a * std::sqrt(3.0) / 2), -(rotation * outward)));
  }
  prism.push_back(Plane::through(shift, rotation * Vec3::UnitZ()));
  prism.push_back(Plane::through(shift + rotation * Vec3(0.0, 0.0, h), -(rotation * Vec3::UnitZ())));
  const ConvexContainer hexagonal(prism);
  CHECK(hexagonal.volume() == Approx(1.5 * std::sqrt(3.0) * a * a * h).epsilon(1e-11));
  CHECK(hexagonal.vertices().size() == 12);
  const std::vector<Wall> walls = container_walls(hexagonal, 0);
  REQUIRE(walls.size() == 8);
  CHECK(walls[6].plane.normal.isApprox(rotation * Vec3::UnitZ(), 1e-15));
}

TEST_CASE("Container: bad containers are refused with the reason", "[packing][container]") {
  std::vector<Plane> open = box_planes(Vec3::Zero(), Vec3::Ones());
  open.pop_back();  // no lid
  CHECK_THROWS_WITH(ConvexContainer(open), "ConvexContainer: the planes do not bound a finite region (add planes that close it)");
  std::vector<Plane> slab{Plane::through(Vec3::Zero(), Vec3::UnitZ()), Plane::through(Vec3::UnitZ(), -Vec3::UnitZ()),
                          Plane::through(Vec3::Zero(), Vec3::UnitZ()), Plane::through(Vec3::UnitZ(), -Vec3::UnitZ())};
  CHECK_THROWS_WITH(ConvexContainer(slab), "ConvexContainer: the planes do not bound a finite region (add planes that close it)");
  std::vector<Plane> empty = box_planes(Vec3::Zero(), Vec3::Ones());
  empty.push_back(Plane::through(Vec3(2.0, 0.0, 0.0), Vec3::UnitX()));  // x >= 2 and x <= 1
  CHECK_THROWS_WITH(ConvexContainer(empty), "ConvexContainer: the planes enclose no volume (their free sides do not overlap)");
  CHECK_THROWS_WITH(ConvexContainer(std::vector<Plane>(3)), "ConvexContainer: plane count = 3 is invalid; allowed: 4 to 64");
  CHECK_THROWS_WITH(container_walls(CylinderContainer{3}), "container_walls: axis = 3 is invalid; allowed: 0, 1 or 2");
  CHECK_THROWS_WITH(container_walls(CylinderContainer{2, Vec3::Zero(), 0.0}),
                    "container_walls: radius = 0 is invalid; allowed: finite and > 0");
  CHECK_THROWS_WITH(container_walls(CylinderContainer{2, Vec3::Zero(), 1.0, -1.0}),
                    "container_walls: height = -1 is invalid; allowed: finite and > 0");
}

TEST_CASE("Container: which particles a cylinder or a convex container holds, and the packing fraction",
          "[packing][container]") {
  const CylinderContainer mould{2, Vec3::Zero(), 0.05, 0.1, true};
  const Ellipsoid grain(0.01, 0.005, 0.004);
  CHECK(holds(mould, grain, Pose{Vec3(0.039, 0.0, 0.05)}));
  CHECK_FALSE(holds(mould, grain, Pose{Vec3(0.041, 0.0, 0.05)}));  // into the side wall
  CHECK_FALSE(holds(mould, grain, Pose{Vec3(0.0, 0.0, 0.003)}));   // into the floor
  CHECK_FALSE(holds(mould, grain, Pose{Vec3(0.0, 0.0, 0.0985)}));  // above the (open) top
  const ConvexContainer box(box_planes(Vec3::Zero(), Vec3::Constant(0.1)));
  CHECK(holds(box, Sphere(0.01), Pose{Vec3(0.011, 0.05, 0.05)}));
  CHECK_FALSE(holds(box, Sphere(0.01), Pose{Vec3(0.009, 0.05, 0.05)}));
  CHECK(holds(Container{Vec3::Zero(), Vec3::Constant(0.1)}, Sphere(0.01), Pose{Vec3(0.011, 0.05, 0.05)}));

  World<Sphere, Ellipsoid> world;
  world.add(Sphere(0.01), Pose{Vec3(0.0, 0.0, 0.02)});
  world.add(grain, Pose{Vec3(0.02, 0.0, 0.02)});
  const double solid = 4.0 / 3.0 * std::numbers::pi * (1e-6 + 0.01 * 0.005 * 0.004);
  CHECK(container_packing_fraction(world, mould) == Approx(solid / mould.volume()).epsilon(1e-14));
  CHECK(container_packing_fraction(world, box) == Approx(solid / 1e-3).epsilon(1e-12));
}

}  // namespace test_container
