// SPDX-License-Identifier: GPL-3.0-or-later
// River gravel as He et al. (2015) model it: ellipsoids whose a' lies in the band of the river
// gravels IN and AZ (Table 1: a' 6.06 and 5.95), drawn with elongation b/a above 0.3 and
// flatness c/b above 0.4 (the region the paper finds for that band, gravel_ellipsoid_set's
// ranges) and kept when their a' is in the band; sized by their exact sieve size on a Fuller
// grading (q = 0.5, 4-8 mm), inserted at random into a walled box and
// compacted concurrently (frictionless, Hertz) to a target packing fraction or to jamming.
// Reports the loose and compacted packing fractions against the ellipsoid literature, the S-V
// fit of the packed grains against IN and AZ, the shape statistics, a section and the wall
// profile. Writes into --out: loose.csv/.vtp, dense.csv/.vtp, vtk/compaction.pvd, sv.csv,
// section.svg, section.dat, profile.csv, history.csv, summary.txt and summary.csv.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "packing_example.hpp"
#include "grainpack/analysis/regression.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/grading/size_distribution.hpp"
#include "grainpack/packing/shape_set.hpp"

int main(int argc, char** argv) {
  return examples::run_main("pack_gravel", [&] {
    using namespace grainpack;
    examples::RunOptions run;
    run.seed = 11;
    run.out = "pack_gravel";
    run.frames = 4;  // ellipsoid meshes are large
    examples::CompactionSettings settings;
    settings.target = 0.6;
    GravelEllipsoidSpec spec;
    double band_min = 5.95, band_max = 6.06;
    examples::CommandLine line("pack_gravel",
                               "river gravel as ellipsoids in the IN/AZ band of He et al. (2015) on a Fuller "
                               "grading, inserted loose into a walled box and compacted concurrently");
    examples::add_run_options(line, run, 5000);
    examples::add_compaction_options(line, settings);
    line.option("--elongation-min", spec.elongation_min, "smallest elongation b/a");
    line.option("--flatness-min", spec.flatness_min, "smallest flatness c/b");
    line.option("--band-min", band_min, "smallest a' of a grain (IN/AZ band, Table 1: AZ 5.95); 0: no band");
    line.option("--band-max", band_max, "largest a' of a grain (Table 1: IN 6.06)");
    if (!examples::parse_run_options(line, argc, argv, run)) return 0;
    examples::settle_compaction_options(line, settings);
    const auto wall_start = std::chrono::steady_clock::now();
    using examples::format;

    const double mm = 1e-3;
    const Grading grading = fuller(4 * mm, 8 * mm, 0.5);
    // The band: each grain's elongation and flatness are drawn uniformly from the spec's ranges
    // until its a' lies in [band_min, band_max] (rejection; about one draw in 25 is kept with
    // the defaults), then it is scaled to the drawn sieve size. A host's own ShapeKind, built the
    // way gravel_ellipsoid_set builds its single kind.
    const ShapeSet<Ellipsoid> set =
        band_min > 0.0
            ? ShapeSet<Ellipsoid>({{"Gravel ellipsoid in the IN/AZ band", 1.0,
                                    [spec, band_min, band_max](Rng& r, double size) {
                                      for (int attempt = 0; attempt < 100000; ++attempt) {
                                        const Ellipsoid unit = Ellipsoid::from_elongation_flatness(
                                            1.0, uniform(r, spec.elongation_min, spec.elongation_max),
                                            uniform(r, spec.flatness_min, spec.flatness_max));
                                        const double ap = a_prime(unit);
                                        if (ap < band_min || ap > band_max) continue;
                                        return scaled_shape(unit, size / particle_size(unit, SizeMeasure::sieve_size));
                                      }
                                      throw std::invalid_argument(
                                          "--band-min/--band-max: no ellipsoid of the spec has a' in the band");
                                    }}},
                                  SizeMeasure::sieve_size)
            : gravel_ellipsoid_set(spec);
    Rng rng(run.seed);
    std::vector<SampledParticle<Ellipsoid>> particles = sample_particles(set, grading, run.count, rng);

    // Shape statistics and S-V of the drawn grains (mm), against Table 1's river gravels.
    std::vector<double> areas, volumes;
    double elongation = 0.0, flatness = 0.0, sphericity_sum = 0.0;
    {
      const auto sv = examples::open_output(run.out, "sv.csv");
      std::fprintf(sv.get(), "sieve_size_mm,volume_mm3,surface_area_mm2,a_prime,elongation,flatness\n");
      for (const auto& p : particles) {
        std::array<double, 3> sorted{p.shape.semi_axes().x(), p.shape.semi_axes().y(), p.shape.semi_axes().z()};
        std::sort(sorted.begin(), sorted.end(), std::greater<>());
        const Vec3 axes(sorted[0], sorted[1], sorted[2]);  // a >= b >= c
        areas.push_back(p.shape.surface_area() / (mm * mm));
        volumes.push_back(p.volume / (mm * mm * mm));
        elongation += axes.y() / axes.x();
        flatness += axes.z() / axes.y();
        sphericity_sum += sphericity(p.shape);
        std::fprintf(sv.get(), "%.5g,%.6g,%.6g,%.6f,%.5f,%.5f\n", p.size / mm, volumes.back(), areas.back(),
                     a_prime(p.shape), axes.y() / axes.x(), axes.z() / axes.y());
      }
    }
    const double n = static_cast<double>(particles.size());
    const APrimeFit fit = fit_a_prime(areas, volumes);
    const PowerLawFit power = fit_power_law(areas, volumes);
    std::size_t in_band = 0;
    for (std::size_t i = 0; i < areas.size(); ++i) {
      const double ap = a_prime(areas[i], volumes[i]);
      if (ap >= 5.95 && ap <= 6.06) ++in_band;
    }

    // Quartz gravel (2650 kg/m^3) with the soft DEM modulus, frictionless.
    const Material quartz{2650.0, 1e7, 0.3, 0.3, 0.0, 0.0};
    World<Ellipsoid> world(run.on_threads(WorldDef{.gravity = Vec3::Zero(), .local_damping = 0.1}), {quartz});
    examples::ProgressBar bar;
    examples::History history;
    std::printf("pack_gravel: %zu ellipsoids, elongation >= %g, flatness >= %g, Fuller q = 0.5 on 4-8 mm, seed %llu\n",
                run.count, spec.elongation_min, spec.flatness_min, run.seed);
    const CompactionOptions compaction = settings.options();
    const MeshOptions coarse{.relative_element_size = 0.6};  // VTK: about 130 triangles a grain
    const Container loose_box = examples::loose_cube(particles, settings.loose, false);
    const examples::CompactionRun packed = examples::insert_and_compact(
        world, std::move(particles), rng, loose_box, compaction, run, bar, history, "m", 1.0, coarse);
    const Container& box = packed.compaction.container;
    SvgOptions svg;
    svg.particle_fill = "#c8a878";
    const examples::DenseAnalysis dense =
        examples::analyse_dense(world, box, 8 * mm, 0.4 * mm, run, "m", 1.0, svg, coarse);
    history.write(run.out);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

    examples::Summary summary(format("pack_gravel: %zu ellipsoids, seed %llu", world.size(), run.seed));
    summary.add("mean elongation / flatness", format("%.3f / %.3f", elongation / n, flatness / n),
                format("drawn uniform in [%g, %g] / [%g, %g]%s", spec.elongation_min, spec.elongation_max,
                       spec.flatness_min, spec.flatness_max, band_min > 0.0 ? ", kept in the a' band" : ""));
    summary.add("S-V fit S = a' V^(2/3): a'", format("%.4f (CV %.2f%%)", fit.a_prime, 100.0 * fit.cv),
                "river gravel IN 6.06, AZ 5.95 (Table 1)");
    summary.add("grains with a' in [5.95, 6.06]", format("%.1f%%", 100.0 * static_cast<double>(in_band) / n), "");
    summary.add("S-V fit S = a V^b (mm)", format("a %.3f, b %.4f", power.a, power.b), "IN 8.6, 0.62; AZ 9.1, 0.61");
    summary.add("mean sphericity", format("%.4f", sphericity_sum / n), "IN 0.80, AZ 0.81");
    examples::add_compaction_rows(summary, packed, dense, compaction, "m", 1.0,
                                  "ellipsoids 1.25:1:0.8, frictionless: 0.735 (Donev et al. 2004)");
    summary.add("wall time", format("%.1f s", wall));
    summary.write(run.out);
    std::printf("\nwrote %s: loose.csv/.vtp, dense.csv/.vtp, vtk/compaction.pvd (%zu frames), sv.csv,\n"
                "  section.svg, section.dat, profile.csv, history.csv, summary.txt, summary.csv\n",
                run.out.c_str(), packed.frames);
    return 0;
  });
}
