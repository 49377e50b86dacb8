// A concrete mix, end to end: grading, crushed rock and gravel, a cylinder mould, pour, press, analyse, write.
#include <cmath>
#include <cstdio>
#include <string>
#include <grainpack/io.hpp>  // or grainpack/grainpack.hpp: everything, slower to compile
#include <grainpack/packing.hpp>
#include <grainpack/structure.hpp>
using namespace grainpack;

int main(int argc, char** argv) {
  const std::size_t count = argc > 1 ? std::stoul(argv[1]) : 1500;  // grains
  // Sieves 4 / 8 / 11.2 / 16 mm, 0 / 35 / 65 / 100 % passing.
  const double sieves[] = {4e-3, 8e-3, 11.2e-3, 16e-3}, passing[] = {0.0, 35.0, 65.0, 100.0};
  const Grading grading = sieve_table(sieves, passing);
  // 60 % crushed rock (Table 2 polyhedra, revised proportions), 40 % river gravel (ellipsoids).
  const MixedShapeSet<ConvexPolyhedron, Ellipsoid> shapes(
      {nine_polyhedra_set(Table2Column::revised), gravel_ellipsoid_set()}, {0.6, 0.4});
  Rng rng(2015);
  ParticleMix mix = sample_particles(shapes, grading, count, rng);
  for (auto& grain : mix.of<Ellipsoid>()) grain.tag = 1;  // tag 0: rock, 1: gravel
  // A cylinder mould, open at the top, 100 mm across for 1500 grains; grains stiff enough for the
  // fall (deposit checks), local damping to settle quickly (quasi-static: it is not a physical loss).
  const CylinderContainer mould{.radius = 0.05 * std::cbrt(count / 1500.0), .height = 0.4, .open_top = true};
  World<ConvexPolyhedron, Ellipsoid> world(WorldDef{.local_damping = 0.2}, {Material{.youngs_modulus = 5e7}});
  const DepositionResult pour = deposit(world, mould, std::move(mix), rng);
  // A piston presses the bed to 2 kPa, gravity on.
  const UniaxialResult press = compact_uniaxial(world, mould, {.control = PistonControl::stress, .target_stress = 2e3});
  // Packing fraction against the distance from the mould's wall (the wall effect), 2 mm shells.
  const CylinderPackingProfile profile = cylinder_packing_profile(
      world, CylinderSurface::through(mould.base, Vec3::UnitZ(), mould.radius), 0.0, press.piston_height, 2e-3, 10);
  std::printf("%zu grains: poured %.3f (bulk), %.3f (core); pressed %.3f at %.0f Pa; %.0f s\n", world.size(),
              pour.bulk_packing_fraction, pour.packing_fraction, press.packing_fraction, press.stress,
              pour.wall_seconds + press.wall_seconds);
  for (std::size_t i = 0; i < profile.fraction.size(); ++i) {
    std::printf("  %4.1f mm from the wall: %.3f\n", 1e3 * profile.distance[i], profile.fraction[i]);
  }
  write_particle_csv("concrete_mix.csv", world);  // SI units, a tag column
  write_vtp("concrete_mix.vtp", world);           // for ParaView
  return press.status == UniaxialStatus::reached_stress ? 0 : 1;
}
