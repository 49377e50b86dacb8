// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// I/O: checkpoints and restarts, CSV, VTK, OBJ/STL, SVG sections, voxel images (VTK ImageData,
// VCCTL/CEMHYD3D).
#include "grainpack/io/checkpoint.hpp"
#include "grainpack/io/csv.hpp"
#include "grainpack/io/mesh_files.hpp"
#include "grainpack/io/svg.hpp"
#include "grainpack/io/voxel_files.hpp"
#include "grainpack/io/vtk.hpp"
