// SPDX-License-Identifier: GPL-3.0-or-later
// Crushed rock as He et al. (2015) model it: the nine convex polyhedra of Table 2 in the revised
// volume proportions, sized by sieve size on a Fuller grading (q = 0.5, 2-8 mm), inserted at
// random into a walled box and compacted concurrently (frictionless, Hertz) to a target packing
// fraction or to jamming. Reports the achieved grading against the Fuller target at the ISO 565
// R 20/3 sieves, the realised shape proportions, the composite S-V fit against the crushed
// rocks GR and LS (a' = 6.13, 6.12), the loose and compacted packing fractions, a section and
// the wall profile. Writes into --out: loose.csv/.vtp, dense.csv/.vtp (sizes are sieve sizes),
// vtk/compaction.pvd, grading.csv, section.svg, section.dat, profile.csv, history.csv,
// summary.txt and summary.csv.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "packing_example.hpp"
#include "grainpack/analysis/regression.hpp"
#include "grainpack/grading/size_distribution.hpp"
#include "grainpack/packing/shape_set.hpp"

int main(int argc, char** argv) {
  return examples::run_main("pack_crushed_rock", [&] {
    using namespace grainpack;
    examples::RunOptions run;
    run.seed = 7;
    run.out = "pack_crushed_rock";
    examples::CompactionSettings settings;
    double d_min = 2.0, d_max = 8.0, q = 0.5;
    examples::CommandLine line("pack_crushed_rock",
                               "the nine-polyhedra revised mix (He et al. 2015, Table 2) on a Fuller grading, "
                               "inserted loose into a walled box and compacted concurrently");
    examples::add_run_options(line, run, 5000);
    examples::add_compaction_options(line, settings);
    line.option("--dmin", d_min, "smallest sieve size, mm");
    line.option("--dmax", d_max, "largest sieve size, mm");
    line.option("--q", q, "Fuller exponent: volume passing (d / dmax)^q");
    if (!examples::parse_run_options(line, argc, argv, run)) return 0;
    examples::settle_compaction_options(line, settings);
    const auto wall_start = std::chrono::steady_clock::now();
    using examples::format;

    const double mm = 1e-3;
    const Grading grading = fuller(d_min * mm, d_max * mm, q);
    const ShapeSet<ConvexPolyhedron> set = nine_polyhedra_set(Table2Column::revised);
    Rng rng(run.seed);
    std::vector<SampledParticle<ConvexPolyhedron>> particles = sample_particles(set, grading, run.count, rng);

    // The achieved grading of the drawn particles (sizes are sieve sizes, volumes exact) at the
    // ISO 565 R 20/3 sieves inside the range, and the realised shape proportions.
    std::vector<double> sieves;
    for (double s : {1.0, 1.4, 2.0, 2.8, 4.0, 5.6, 8.0, 11.2, 16.0, 22.4, 31.5}) {
      if (s > d_min * (1.0 + 1e-9) && s < d_max * (1.0 - 1e-9)) sieves.push_back(s * mm);
    }
    sieves.push_back(d_max * mm);
    const GradingComparison achieved =
        achieved_grading(grading, std::span<const SampledParticle<ConvexPolyhedron>>(particles), sieves);
    const std::vector<double> proportions =
        kind_volume_fractions(std::span<const SampledParticle<ConvexPolyhedron>>(particles), set.size());
    std::vector<double> areas, volumes;
    for (const auto& p : particles) {
      areas.push_back(p.shape.surface_area() / (mm * mm));
      volumes.push_back(p.volume / (mm * mm * mm));
    }
    const APrimeFit composite = fit_a_prime(areas, volumes);
    {
      const auto file = examples::open_output(run.out, "grading.csv");
      std::fprintf(file.get(), "sieve_mm,target_percent_passing,achieved_percent_passing\n");
      for (std::size_t k = 0; k < achieved.sieve_sizes.size(); ++k) {
        std::fprintf(file.get(), "%.4g,%.3f,%.3f\n", achieved.sieve_sizes[k] / mm, achieved.target_percent[k],
                     achieved.achieved_percent[k]);
      }
    }

    // Rock (2650 kg/m^3) with the soft DEM modulus, frictionless: the dense random state of
    // the shapes, not a frictional loose one.
    const Material rock{2650.0, 1e7, 0.3, 0.3, 0.0, 0.0};
    World<ConvexPolyhedron> world(run.on_threads(WorldDef{.gravity = Vec3::Zero(), .local_damping = 0.1}), {rock});
    examples::ProgressBar bar;
    examples::History history;
    std::printf("pack_crushed_rock: %zu polyhedra (Table 2, revised), Fuller q = %g on %g-%g mm, seed %llu\n",
                run.count, q, d_min, d_max, run.seed);
    const CompactionOptions compaction = settings.options();
    const Container loose_box = examples::loose_cube(particles, settings.loose, false);
    const examples::CompactionRun packed = examples::insert_and_compact(
        world, std::move(particles), rng, loose_box, compaction, run, bar, history, "m", 1.0);
    const Container& box = packed.compaction.container;
    const examples::DenseAnalysis dense =
        examples::analyse_dense(world, box, d_max * mm, 0.1 * d_min * mm, run, "m", 1.0);
    history.write(run.out);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

    examples::Summary summary(format("pack_crushed_rock: %zu polyhedra, seed %llu", world.size(), run.seed));
    summary.add("grading: largest deviation at the sieves",
                format("%.2f points (%zu sieves)", achieved.max_sieve_deviation_percent, sieves.size()),
                format("Fuller q = %g on %g-%g mm", q, d_min, d_max));
    summary.add("grading: Kolmogorov distance", format("%.4f", achieved.kolmogorov_distance),
                format("~ 1/sqrt(effective count %.0f) = %.3f", achieved.effective_count,
                       1.0 / std::sqrt(achieved.effective_count)));
    std::string realised;
    for (std::size_t k = 0; k < proportions.size(); ++k) realised += format(k ? " %.1f" : "%.1f", 100.0 * proportions[k]);
    summary.add("shape proportions by volume, %", realised, "Table 2 revised: 5 5 5 10 10 15.5 15.5 17 17");
    summary.add("composite S-V fit a'", format("%.4f (CV %.2f%%)", composite.a_prime, 100.0 * composite.cv),
                "crushed rock GR 6.13, LS 6.12 (Erdogan et al., Table 1)");
    examples::add_compaction_rows(summary, packed, dense, compaction, "m", 1.0,
                                  "tetrahedra / cubes / octahedra: loose 0.51-0.54, dense 0.64-0.67 (Baker & "
                                  "Kudrolli 2010)");
    summary.add("wall time", format("%.1f s", wall));
    summary.write(run.out);
    for (std::size_t k = 0; k < achieved.sieve_sizes.size(); ++k) {
      std::printf("  sieve %5.2f mm: target %6.2f%%, achieved %6.2f%% passing\n", achieved.sieve_sizes[k] / mm,
                  achieved.target_percent[k], achieved.achieved_percent[k]);
    }
    std::printf("\nwrote %s: loose.csv/.vtp, dense.csv/.vtp, vtk/compaction.pvd (%zu frames), grading.csv,\n"
                "  section.svg, section.dat, profile.csv, history.csv, summary.txt, summary.csv\n",
                run.out.c_str(), packed.frames);
    return 0;
  });
}
