// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Umbrella header: every module, lower layers first. It is the slowest header to compile
// (README, "Compile cost"); a host that needs only some modules includes those instead, e.g.
// grainpack/shapes.hpp and grainpack/analysis.hpp for shape indices alone. Each module header,
// and each header it includes, also compiles on its own.
#include "grainpack/shapes.hpp"
#include "grainpack/analysis.hpp"
#include "grainpack/grading.hpp"
#include "grainpack/contact.hpp"
#include "grainpack/dem.hpp"
#include "grainpack/packing.hpp"
#include "grainpack/structure.hpp"
#include "grainpack/io.hpp"
