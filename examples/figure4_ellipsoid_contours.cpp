// SPDX-License-Identifier: GPL-3.0-or-later
// Figure 4 of He et al. (2015): sphericity and S/V^(2/3) of ellipsoids over elongation (b/a) and
// flatness (c/b), with the band of a' that matches the river gravels IN (6.06) and AZ (5.95).
// Writes figure4.csv into --out (default "out"); plot with examples/plot/figure4.gp.
#include <algorithm>
#include <cstdio>

#include "command_line.hpp"
#include "example_output.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/shapes/ellipsoid.hpp"

int main(int argc, char** argv) {
  std::filesystem::path out = "out";
  examples::CommandLine line("figure4_ellipsoid_contours", "Figure 4: sphericity and a' of ellipsoids");
  line.option("--out", out, "output directory (created)");
  if (const auto exit_code = line.parse_or_exit(argc, argv)) return *exit_code;
  const auto out_dir = examples::output_directory(out);
  const auto file = examples::open_output(out_dir, "figure4.csv");
  std::FILE* csv = file.get();
  std::fprintf(csv, "elongation,flatness,sphericity,a_prime\n");

  constexpr int steps = 190;  // grid of elongation x flatness in [0.05, 1]
  constexpr double lo = 0.05;
  double min_sphericity_above_half = 1.0;
  double band_min_elongation = 1.0, band_min_flatness = 1.0;
  for (int i = 0; i <= steps; ++i) {
    const double elongation = lo + (1.0 - lo) * i / steps;
    for (int j = 0; j <= steps; ++j) {
      const double flatness = lo + (1.0 - lo) * j / steps;
      const auto e = grainpack::Ellipsoid::from_elongation_flatness(1.0, elongation, flatness);
      const double ap = grainpack::a_prime(e);
      const double sph = grainpack::sphericity(e);
      std::fprintf(csv, "%.6f,%.6f,%.8f,%.8f\n", elongation, flatness, sph, ap);
      if (elongation > 0.5 && flatness > 0.5 && sph < min_sphericity_above_half) {
        min_sphericity_above_half = sph;
      }
      if (ap >= 5.95 && ap <= 6.06) {  // the IN/AZ band of Table 1
        band_min_elongation = std::min(band_min_elongation, elongation);
        band_min_flatness = std::min(band_min_flatness, flatness);
      }
    }
    std::fprintf(csv, "\n");  // gnuplot reads blank-line separated rows as a grid
  }

  std::printf("Figure 4: ellipsoids over elongation x flatness in [%.2f, 1] (%d x %d grid)\n", lo,
              steps + 1, steps + 1);
  std::printf("  min sphericity with elongation, flatness > 0.5: %.4f (paper: close to 1)\n",
              min_sphericity_above_half);
  std::printf("  IN/AZ band (5.95 <= a' <= 6.06): elongation >= %.3f, flatness >= %.3f"
              " (paper: above about 0.3 and 0.4)\n",
              band_min_elongation, band_min_flatness);
  std::printf("  wrote %s\n", (out_dir / "figure4.csv").c_str());
  return 0;
}
