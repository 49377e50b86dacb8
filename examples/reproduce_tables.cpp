// SPDX-License-Identifier: GPL-3.0-or-later
// Tables 1 and 2 of He et al. (2015), recomputed: the S-V arithmetic of Table 1 (a' and
// sphericity from the printed S = a V^b fits) and the shape indices of the nine polyhedra of
// Table 2. Prints both tables and writes table1.csv and table2.csv into --out (default "out").
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "example_output.hpp"
#include "grainpack/analysis/regression.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/sphere.hpp"

namespace {

// The paper fits a' for V < 4000 mm^3; the particles' smallest volume is not given, so the
// printed curve S = a V^b is sampled log-uniformly over [lo, 4000] mm^3.
grainpack::APrimeFit a_prime_of_curve(double a, double b, double lo) {
  std::vector<double> areas, volumes;
  for (int i = 0; i <= 200; ++i) {
    const double v = lo * std::pow(4000.0 / lo, i / 200.0);
    volumes.push_back(v);
    areas.push_back(a * std::pow(v, b));
  }
  return grainpack::fit_a_prime(areas, volumes);
}

std::string rounds_to(double computed, double printed) {
  return std::abs(std::round(computed * 100.0) / 100.0 - printed) < 1e-9 ? "yes" : "NO";
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = "out";
  examples::CommandLine line("reproduce_tables", "Tables 1 and 2 of He et al. (2015), recomputed");
  line.option("--out", out, "output directory (created)");
  if (const auto exit_code = line.parse_or_exit(argc, argv)) return *exit_code;
  const auto out_dir = examples::output_directory(out);

  std::printf("Table 1: S = a V^b of Erdogan et al., a' = fit of S = a' V^(2/3), sphericity = 4.836/a'\n");
  std::printf("%-5s %5s %5s %6s | %8s %12s %12s | %8s %10s\n", "type", "a", "b", "R^2",
              "a' paper", "a' 100-4000", "a' 1000-4000", "sph paper", "4.836/a'");
  const auto table1_csv = examples::open_output(out_dir, "table1.csv");
  std::fprintf(table1_csv.get(),
               "type,a,b,r_squared,a_prime_printed,a_prime_fit_100_4000,a_prime_fit_1000_4000,"
               "sphericity_printed,sphericity_from_printed_a_prime\n");
  for (const auto& row : grainpack::table1) {
    const double wide = a_prime_of_curve(row.a, row.b, 100.0).a_prime;
    const double narrow = a_prime_of_curve(row.a, row.b, 1000.0).a_prime;
    const double sph = grainpack::sphericity_from_a_prime(row.a_prime);
    std::printf("%-5.*s %5.2f %5.2f %6.3f | %8.2f %12.3f %12.3f | %8.2f %10.4f\n",
                static_cast<int>(row.type.size()), row.type.data(), row.a, row.b, row.r_squared,
                row.a_prime, wide, narrow, row.sphericity, sph);
    std::fprintf(table1_csv.get(), "%.*s,%g,%g,%g,%g,%.6f,%.6f,%g,%.6f\n",
                 static_cast<int>(row.type.size()), row.type.data(), row.a, row.b, row.r_squared,
                 row.a_prime, wide, narrow, row.sphericity, sph);
  }

  std::printf("\nTable 2: the nine polyhedra, computed from their definitions vs printed\n");
  std::printf("%-22s %6s | %8s %8s %6s | %8s %8s %6s | %6s %7s\n", "shape", "facets",
              "a'", "printed", "match", "sph", "printed", "match", "Guo", "revised");
  const auto table2_csv = examples::open_output(out_dir, "table2.csv");
  std::fprintf(table2_csv.get(), "shape,facets,a_prime,a_prime_printed,sphericity,"
                                 "sphericity_printed,guo_proportion,revised_proportion\n");
  for (const auto& row : grainpack::table2) {
    const auto solid = grainpack::make_polyhedron(row.kind);
    const double ap = grainpack::a_prime(solid);
    const double sph = grainpack::sphericity(solid);
    const auto shape_name = grainpack::name(row.kind);
    std::printf("%-22.*s %6zu | %8.4f %8.2f %6s | %8.4f %8.2f %6s | %5.1f%% %6.1f%%\n",
                static_cast<int>(shape_name.size()), shape_name.data(), solid.faces().size(), ap,
                row.a_prime, rounds_to(ap, row.a_prime).c_str(), sph, row.sphericity,
                rounds_to(sph, row.sphericity).c_str(), 100.0 * row.guo_proportion,
                100.0 * row.revised_proportion);
    std::fprintf(table2_csv.get(), "%.*s,%zu,%.6f,%g,%.6f,%g,%g,%g\n",
                 static_cast<int>(shape_name.size()), shape_name.data(), solid.faces().size(), ap,
                 row.a_prime, sph, row.sphericity, row.guo_proportion, row.revised_proportion);
  }
  const grainpack::Sphere sphere(1.0);
  std::printf("%-22s %6s | %8.4f %8.2f %6s | %8.4f %8.2f %6s |\n", "Sphere", "inf",
              grainpack::a_prime(sphere), 4.84, rounds_to(grainpack::a_prime(sphere), 4.84).c_str(),
              grainpack::sphericity(sphere), 1.00,
              rounds_to(grainpack::sphericity(sphere), 1.0).c_str());
  std::printf("\nwrote %s and %s\n", (out_dir / "table1.csv").c_str(),
              (out_dir / "table2.csv").c_str());
  return 0;
}
