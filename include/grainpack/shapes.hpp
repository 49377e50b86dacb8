// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Shapes: spheres, ellipsoids, convex polyhedra (hulls, Table 2, cement octahedra), meshes.
#include "grainpack/random.hpp"
#include "grainpack/shapes/concepts.hpp"
#include "grainpack/shapes/convex_polyhedron.hpp"
#include "grainpack/shapes/ellipsoid.hpp"
#include "grainpack/shapes/mass_properties.hpp"
#include "grainpack/shapes/mesh.hpp"
#include "grainpack/shapes/periodic_domain.hpp"
#include "grainpack/shapes/polyhedra.hpp"
#include "grainpack/shapes/pose.hpp"
#include "grainpack/shapes/random_octahedron.hpp"
#include "grainpack/shapes/ray_cast.hpp"
#include "grainpack/shapes/sphere.hpp"
