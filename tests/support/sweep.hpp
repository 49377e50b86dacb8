// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Sample counts of the long accuracy sweeps. A sanitizer build (GRAINPACK_SANITIZE, which
// defines GRAINPACK_TESTS_SANITIZED) checks memory and undefined behaviour on each code path, and
// a third of the samples still runs every path: the three longest sweeps took 391 s of test time
// there in full. The Release build keeps the full sweep, and with it the accuracy verdict.

namespace grainpack_test {

#ifdef GRAINPACK_TESTS_SANITIZED
inline constexpr bool sanitized_build = true;
#else
inline constexpr bool sanitized_build = false;
#endif

/// `full` samples, or a third of them (at least 1) in a sanitizer build.
constexpr int sweep_samples(int full) { return sanitized_build ? (full + 2) / 3 : full; }

}  // namespace grainpack_test
