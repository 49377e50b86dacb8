// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Analysis: shape indices, sieve sizes, S-V regressions, shape mixes, plane sections.
#include "grainpack/analysis/clipping.hpp"
#include "grainpack/analysis/mixture.hpp"
#include "grainpack/analysis/particle_size.hpp"
#include "grainpack/analysis/regression.hpp"
#include "grainpack/analysis/section.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/analysis/sieve_size.hpp"
#include "grainpack/analysis/structure.hpp"
