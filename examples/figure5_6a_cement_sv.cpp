// SPDX-License-Identifier: GPL-3.0-or-later
// Figures 5 and 6(a) of He et al. (2015): S-V of the nine polyhedra (each follows S = a' V^(2/3))
// and of 1000 random octahedra with longest axis 10-50 um, against the reference cement
// (NIST cement 133: a' = 5.8, and NIST's own fit S = 8.0 V^0.64). Writes figure5.csv (one row per
// polyhedron and volume) and figure6a.csv (one row per octahedron) into --out (default "out");
// plot with examples/plot/figure5_6a.gp. --seed: the octahedra's random seed.
#include <cmath>
#include <cstdio>
#include <vector>

#include "command_line.hpp"
#include "example_output.hpp"
#include "grainpack/analysis/regression.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/random_octahedron.hpp"

int main(int argc, char** argv) {
  std::filesystem::path out = "out";
  unsigned long long seed = 133;
  examples::CommandLine line("figure5_6a_cement_sv", "Figures 5 and 6(a): S-V of polyhedra and random octahedra");
  line.option("--out", out, "output directory (created)");
  line.option("--seed", seed, "random seed of the octahedra");
  if (const auto exit_code = line.parse_or_exit(argc, argv)) return *exit_code;
  const auto out_dir = examples::output_directory(out);

  // Figure 5: each solid scaled through the reference cement's volume range, 1e4-1.5e5 um^3.
  const auto fig5 = examples::open_output(out_dir, "figure5.csv");
  std::fprintf(fig5.get(), "shape_index,shape,volume_um3,surface_area_um2\n");
  std::printf("Figure 5: polyhedra against the reference cement (a' = 5.8, sphericity 0.83)\n");
  std::printf("%-22s %8s %10s\n", "shape", "a'", "a' - 5.8");
  for (std::size_t k = 0; k < grainpack::all_polyhedron_kinds.size(); ++k) {
    const auto kind = grainpack::all_polyhedron_kinds[k];
    const auto unit = grainpack::make_polyhedron(kind);
    for (int i = 0; i <= 20; ++i) {
      const double volume = 1e4 + (1.5e5 - 1e4) * i / 20.0;
      const auto solid = unit.scaled(std::cbrt(volume / unit.volume()));
      const auto shape_name = grainpack::name(kind);
      std::fprintf(fig5.get(), "%zu,%.*s,%.3f,%.3f\n", k, static_cast<int>(shape_name.size()),
                   shape_name.data(), solid.volume(), solid.surface_area());
    }
    const auto shape_name = grainpack::name(kind);
    std::printf("%-22.*s %8.4f %+10.4f\n", static_cast<int>(shape_name.size()), shape_name.data(),
                grainpack::a_prime(unit), grainpack::a_prime(unit) - 5.8);
  }

  // Figure 6(a): 1000 random octahedra, longest axis uniform in 10-50 um.
  grainpack::Rng rng(seed);
  const auto grains = grainpack::random_octahedra(rng, 1000, 10.0, 50.0);
  const auto fig6 = examples::open_output(out_dir, "figure6a.csv");
  std::fprintf(fig6.get(), "index,volume_um3,surface_area_um2,a_prime\n");
  std::vector<double> areas, volumes;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    areas.push_back(grains[i].surface_area());
    volumes.push_back(grains[i].volume());
    std::fprintf(fig6.get(), "%zu,%.4f,%.4f,%.6f\n", i, volumes.back(), areas.back(),
                 grainpack::a_prime(grains[i]));
  }
  double mean = 0.0;
  for (std::size_t i = 0; i < grains.size(); ++i) mean += areas[i] / std::cbrt(volumes[i] * volumes[i]);
  mean /= static_cast<double>(grains.size());
  const auto fit = grainpack::fit_a_prime(areas, volumes);
  const auto power = grainpack::fit_power_law(areas, volumes);
  std::printf("\nFigure 6(a): %zu random octahedra, longest axis 10-50 um, seed %llu\n",
              grains.size(), seed);
  std::printf("  mean a' = %.4f, CV = %.2f%% (reference cement: 5.8, CV < 5%%)\n", mean,
              100.0 * fit.cv);
  std::printf("  fit S = a' V^(2/3): a' = %.4f, sphericity %.4f\n", fit.a_prime,
              grainpack::sphericity_from_a_prime(fit.a_prime));
  std::printf("  fit S = a V^b: a = %.3f, b = %.4f, R^2 = %.4f (NIST cement 133: 8.0, 0.64, 0.98)\n",
              power.a, power.b, power.r_squared);
  std::printf("wrote %s and %s\n", (out_dir / "figure5.csv").c_str(),
              (out_dir / "figure6a.csv").c_str());
  return 0;
}
