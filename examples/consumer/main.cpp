// SPDX-License-Identifier: GPL-3.0-or-later
// A host code using the installed grainpack package (the README's API tour): shapes, their
// indices, a contact between two grains and a surface mesh. Exits non-zero if a result is off.
#include <cmath>
#include <cstdio>

#include <grainpack/analysis.hpp>
#include <grainpack/contact.hpp>
#include <grainpack/shapes.hpp>

int main() {
  using namespace grainpack;

  // River gravel: an ellipsoid by elongation b/a and flatness c/b (semi-axis a = 5 mm).
  const Ellipsoid gravel = Ellipsoid::from_elongation_flatness(5e-3, 0.7, 0.6);
  // Crushed rock: one of the nine polyhedra of Table 2 (edge 8 mm).
  const ConvexPolyhedron rock = make_polyhedron(PolyhedronKind::octahedron_2, 8e-3);
  // Cement: a random octahedron, longest axis 30 um, from a seed.
  Rng rng(2015);
  const ConvexPolyhedron grain = random_octahedron(rng, 30e-6);

  std::printf("gravel: a' = %.4f, sphericity = %.4f, sieve size = %.3f mm\n", a_prime(gravel),
              sphericity(gravel), 1e3 * sieve_size(gravel));
  std::printf("rock:   a' = %.4f (Table 2: 6.24), %zu faces\n", a_prime(rock), rock.faces().size());
  std::printf("cement: a' = %.4f (reference cement: 5.8)\n", a_prime(grain));

  // Two rock grains overlapping: depth, normal (from A to B) and contact point.
  Pose a, b;
  b.position = Vec3(13e-3, 0.0, 0.0);
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Vec3::UnitZ()));
  const Contact contact = collide(rock, a, rock, b);
  std::printf("contact: %s, depth %.4f mm, normal (%.3f, %.3f, %.3f)\n",
              contact.status == ContactStatus::overlap ? "overlap" : "separated",
              1e3 * contact.depth, contact.normal.x(), contact.normal.y(), contact.normal.z());

  // A surface mesh with elements of at most 0.5 mm: S and V converge to the exact values.
  const TriangleMesh mesh = tessellate(gravel, 0.5e-3);
  const double area_error = area(mesh) / gravel.surface_area() - 1.0;
  std::printf("mesh: %zu triangles, area error %.2e\n", mesh.triangles.size(), area_error);

  const bool ok = std::abs(a_prime(rock) - 6.2366) < 1e-3 && std::abs(area_error) < 1e-2 &&
                  contact.status == ContactStatus::overlap;
  return ok ? 0 : 1;
}
