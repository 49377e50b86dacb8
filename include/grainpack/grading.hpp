// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Grading: size distributions (sieve tables, Fuller, Rosin-Rammler), achieved gradings, cement
// paste proportions (w/c to cement volume fraction).
#include "grainpack/grading/achieved_grading.hpp"
#include "grainpack/grading/paste.hpp"
#include "grainpack/grading/size_distribution.hpp"
