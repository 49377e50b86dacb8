// SPDX-License-Identifier: GPL-3.0-or-later
// Figure 3 of He et al. (2015): S-V of composite polyhedra (the nine solids of Table 2 mixed by
// Guo's and by the revised proportions) against the crushed-rock regressions GR and LS of Table 1.
// Particles are sized by sieve size, drawn uniformly in 4-20 mm (volumes up to a few thousand
// mm^3, the range of Table 1). Writes figure3.csv into --out (default "out"); plot with
// examples/plot/figure3.gp. --particles: particles per mix.
#include <cstdio>

#include "command_line.hpp"
#include "example_output.hpp"
#include "grainpack/analysis/mixture.hpp"
#include "grainpack/analysis/regression.hpp"
#include "grainpack/random.hpp"

int main(int argc, char** argv) {
  std::filesystem::path out = "out";
  std::size_t count = 2000;
  examples::CommandLine line("figure3_composite_sv", "Figure 3: S-V of the composite polyhedra against Table 1");
  line.option("--out", out, "output directory (created)");
  line.option("--particles", count, "particles per mix, >= 2");
  if (const auto exit_code = line.parse_or_exit(argc, argv)) return *exit_code;
  if (count < 2) {
    std::fprintf(stderr, "figure3_composite_sv: --particles = %zu is invalid; allowed: >= 2\n", count);
    return 2;
  }
  const auto out_dir = examples::output_directory(out);
  constexpr double d_min = 4.0, d_max = 20.0;  // mm

  const auto csv = examples::open_output(out_dir, "figure3.csv");
  std::fprintf(csv.get(), "mix,shape_index,sieve_size_mm,volume_mm3,surface_area_mm2\n");
  std::printf("Figure 3: composite polyhedra, %zu particles per mix, sieve size %g-%g mm\n", count,
              d_min, d_max);
  std::printf("%-8s %10s %8s %10s %12s\n", "mix", "a' fit", "CV", "a' limit", "|a' - 6.125|");
  const struct {
    const char* label;
    grainpack::Table2Column column;
  } mixes[] = {{"guo", grainpack::Table2Column::guo},
               {"revised", grainpack::Table2Column::revised}};
  for (const auto& mix_spec : mixes) {
    const auto mix = grainpack::nine_polyhedra_mix(mix_spec.column);
    grainpack::Rng rng(20150692768ULL);  // same sieve sizes for both mixes
    const auto particles = grainpack::sample_mix(mix, count, d_min, d_max, rng);
    for (const auto& p : particles) {
      std::fprintf(csv.get(), "%s,%zu,%.6f,%.6f,%.6f\n", mix_spec.label, p.shape_index,
                   p.sieve_size, p.volume, p.surface_area);
    }
    const auto fit = grainpack::composite_fit(particles);
    const double target = 0.5 * (grainpack::table1[0].a_prime + grainpack::table1[1].a_prime);
    std::printf("%-8s %10.4f %8.4f %10.4f %12.4f\n", mix_spec.label, fit.a_prime, fit.cv,
                grainpack::composite_a_prime_limit(mix), std::abs(fit.a_prime - target));
  }
  std::printf("crushed rock (Table 1): GR a' = %.2f, LS a' = %.2f\n", grainpack::table1[0].a_prime,
              grainpack::table1[1].a_prime);
  std::printf("wrote %s\n", (out_dir / "figure3.csv").c_str());
  return 0;
}
