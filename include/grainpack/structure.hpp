// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Structure: packing fraction, wall profile, contact network, coordination, Q6, voxel images
// and the percolation of their phases.
#include "grainpack/structure/contact_network.hpp"
#include "grainpack/structure/order_parameter.hpp"
#include "grainpack/structure/packing_statistics.hpp"
#include "grainpack/structure/voxel_image.hpp"
#include "grainpack/structure/world_structure.hpp"
