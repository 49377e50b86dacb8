// SPDX-License-Identifier: GPL-3.0-or-later
// The reference case of every packing code: 1000 monodisperse spheres of 1 mm, (1) poured under
// gravity (frictional, Hertz-Mindlin) into a box with periodic sides, and (2) the same number
// compacted frictionless in a periodic cube until jammed. The packing fractions are checked
// against the literature (poured 0.58-0.62, Scott 1960; dense random 0.634-0.64, Scott &
// Kilgour 1969, Song, Wang & Makse 2008) and the bond order Q6 (Steinhardt et al. 1983) tells a
// random packing from a crystallised one (FCC 0.575). Writes into --out: poured.csv/.vtp,
// dense.csv/.vtp, vtk/pouring.pvd and vtk/compaction.pvd (time series for ParaView),
// profile.csv (packing fraction from the floor of the poured bed), history.csv, summary.txt
// and summary.csv.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "packing_example.hpp"
#include "grainpack/packing/compaction.hpp"
#include "grainpack/packing/deposition.hpp"
#include "grainpack/packing/insertion.hpp"
#include "grainpack/packing/shape_set.hpp"
#include "grainpack/structure/order_parameter.hpp"
#include "grainpack/structure/packing_statistics.hpp"

int main(int argc, char** argv) {
  return examples::run_main("pack_spheres", [&] {
    using namespace grainpack;
    examples::RunOptions run;
    run.seed = 2024;
    run.out = "pack_spheres";
    run.frames = 4;  // sphere meshes are large: about 6 MB a frame
    double strain = 2e-5;
    examples::CommandLine line("pack_spheres",
                               "monodisperse spheres poured under gravity (frictional) and compacted "
                               "frictionless until jammed, against the literature");
    examples::add_run_options(line, run, 10000);
    line.option("--strain", strain, "linear contraction of the box per compaction step");
    if (!examples::parse_run_options(line, argc, argv, run)) return 0;
    const auto wall_start = std::chrono::steady_clock::now();
    const double d = 1e-3;  // diameter, m
    const Grading one_size = uniform_by_volume(d, d * (1.0 + 1e-9));
    examples::ProgressBar bar;
    examples::History history;
    const MeshOptions coarse{.relative_element_size = 1.0};  // VTK: a coarse outline of each sphere
    using examples::format;

    // ---- (1) poured: frictional spheres rain onto the floor of a box with periodic sides ----
    // The peers' reference scene material (restitution 0.5, friction 0.5, E = 10 MPa); the base
    // grows with the count so that the bed stays about 13 diameters high.
    const Material grain{2650.0, 1e7, 0.3, 0.5, 0.5, 0.0};
    const double side = 8.0 * d * std::sqrt(static_cast<double>(run.count) / 1000.0);
    const Container bed_box{Vec3::Zero(), Vec3(side, side, side), {true, true, false}};
    World<Sphere> poured(with_container(run.on_threads(WorldDef{.time_step = 8.9e-6}), bed_box), {grain});
    Rng rng(run.seed);
    DepositionOptions deposition;
    deposition.progress.interval_steps = 500;
    // The settling takes about 2.5 free-fall times from the top of the inserted cloud.
    const double cloud = static_cast<double>(run.count) * std::numbers::pi / 6.0 * d * d * d /
                         (side * side * deposition.insertion_fraction);
    const double settle_time = 2.5 * std::sqrt(2.0 * cloud / 9.81);
    examples::FrameWriter<Sphere> pour_frames(run.out, "pouring", run.frames, VtkOptions{.mesh = coarse});
    std::printf("pack_spheres: %zu spheres of 1 mm, seed %llu\n", run.count, run.seed);
    const auto pour_done = [&](const Progress& p) { return std::min(0.99, p.time / settle_time); };
    deposition.progress.callback = bar.stage("pouring", pour_done, [&](const Progress& p) {
      history.add("pouring", p, bar.seconds());
      pour_frames.at(poured, pour_done(p));
    });
    const DepositionResult pour =
        deposit(poured, bed_box, sample_particles(sphere_set(), one_size, run.count, rng), rng, deposition);
    bar.finish();
    pour_frames.write(poured);
    // Bonds: centroids closer than 1.2 d, the first minimum of the radial distribution.
    const auto poured_bonds = neighbor_pairs(poured, 1.2 * d);
    const double q6_poured = bond_order_parameter(poured, poured_bonds, 6);
    examples::write_structure(run.out, "poured", poured, "m", 1.0, coarse);
    Container bed = bed_box;
    bed.upper.z() = pour.bed_height;
    const PackingProfile profile = examples::write_wall_profile(run.out, poured, bed, 0.05 * d, "m", 1.0);

    // ---- (2) dense: frictionless spheres compacted in a periodic cube until jammed ----
    const Material frictionless{2650.0, 1e7, 0.3, 0.3, 0.0, 0.0};
    const double start = 0.3;
    const Container cube{Vec3::Zero(),
                         Vec3::Constant(std::cbrt(static_cast<double>(run.count) * std::numbers::pi / 6.0 * d * d * d / start)),
                         {true, true, true}};
    World<Sphere> dense(with_container(run.on_threads(WorldDef{.gravity = Vec3::Zero(), .local_damping = 0.1}), cube), {frictionless});
    InsertionOptions insertion;
    insertion.progress.interval_steps = std::max<std::size_t>(1, run.count / 100);
    insertion.progress.callback = bar.stage("insertion");
    insert_random(dense, cube, sample_particles(sphere_set(), one_size, run.count, rng), rng, insertion);
    bar.finish();
    examples::FrameWriter<Sphere> frames(run.out, "compaction", run.frames, VtkOptions{.mesh = coarse});
    frames.write(dense);
    frames.stage();
    CompactionOptions compaction;
    compaction.strain_per_step = strain;
    compaction.progress.interval_steps = 500;
    const auto compaction_done = [&](const Progress& p) {
      return examples::compression_done(start, 0.64, p.packing_fraction);
    };
    compaction.progress.callback = bar.stage("compaction", compaction_done, [&](const Progress& p) {
      history.add("compaction", p, bar.seconds());
      frames.at(dense, compaction_done(p));
    });
    const CompactionResult r = compact(dense, cube, compaction);
    bar.finish();
    frames.write(dense);
    const auto dense_bonds = neighbor_pairs(dense, 1.2 * d);
    const double q6_dense = bond_order_parameter(dense, dense_bonds, 6);
    const CoordinationStatistics coordination = coordination_statistics(dense, dense.contacts());
    examples::write_structure(run.out, "dense", dense, "m", 1.0, coarse);
    history.write(run.out);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

    examples::Summary summary("pack_spheres: " + std::to_string(run.count) + " spheres of 1 mm, seed " +
                              std::to_string(run.seed));
    summary.add("poured: status", pour.status == DepositionStatus::settled ? "settled" : "NOT settled",
                format("%zu steps", pour.steps));
    summary.add("poured: core packing fraction", format("%.4f", pour.packing_fraction),
                "0.58-0.62 poured frictional (Scott 1960)");
    summary.add("poured: bulk (solid / base x bed height)", format("%.4f", pour.bulk_packing_fraction),
                format("bed height %.2f mm", 1e3 * pour.bed_height));
    summary.add("poured: floor profile first slab / peak",
                format("%.3f / %.3f", profile.fraction.front(),
                       *std::max_element(profile.fraction.begin(), profile.fraction.end())),
                "0 at the wall, peak near one radius (Desmond & Weeks 2009)");
    summary.add("poured: Q6", format("%.4f (%zu bonds)", q6_poured, poured_bonds.size()),
                format("random bonds %.4f; FCC 0.575 (Steinhardt et al. 1983)",
                       1.0 / std::sqrt(static_cast<double>(poured_bonds.size()))));
    summary.add("dense: status", examples::status_text(r.status), format("%zu steps, %zu pauses", r.steps, r.pauses));
    summary.add("dense: packing fraction (periodic)", format("%.4f", r.packing_fraction),
                "0.634-0.64 dense random (Scott & Kilgour 1969; Song et al. 2008)");
    summary.add("dense: solid volume / periodic cube", format("%.4g mm^3 / %.4g mm edge", 1e9 * solid_volume(dense),
                                                              1e3 * r.container.extent().x()),
                "their ratio is the packing fraction");
    summary.add("dense: Q6", format("%.4f (%zu bonds)", q6_dense, dense_bonds.size()),
                format("random bonds %.4f; FCC 0.575, HCP 0.485",
                       1.0 / std::sqrt(static_cast<double>(dense_bonds.size()))));
    summary.add("dense: coordination excl. rattlers", format("%.2f (%zu rattlers)", coordination.mean_excluding_rattlers,
                                                            coordination.rattlers),
                "isostatic frictionless spheres: 6");
    summary.add("dense: largest / mean overlap", format("%.3f%% / %.3f%%", 100.0 * r.overlaps.max_relative,
                                                       100.0 * r.overlaps.mean_relative),
                format("limit %.2f%% of the radius", 100.0 * compaction.overlap_limit));
    summary.add("wall time", format("%.1f s (pouring %.1f s, compaction %.1f s)", wall, pour.wall_seconds,
                                    r.wall_seconds), "");
    summary.write(run.out);
    std::printf("\nwrote %s: poured.csv/.vtp, dense.csv/.vtp, vtk/pouring.pvd (%zu frames), vtk/compaction.pvd "
                "(%zu frames),\n  profile.csv, history.csv, summary.txt, summary.csv\n",
                run.out.c_str(), pour_frames.size(), frames.size());
    return 0;
  });
}
