// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Umbrella header: everything public, layer by layer (lower first). Each header below also
// compiles on its own.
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

#include "grainpack/analysis/clipping.hpp"
#include "grainpack/analysis/mixture.hpp"
#include "grainpack/analysis/particle_size.hpp"
#include "grainpack/analysis/regression.hpp"
#include "grainpack/analysis/section.hpp"
#include "grainpack/analysis/shape_indices.hpp"
#include "grainpack/analysis/sieve_size.hpp"
#include "grainpack/analysis/structure.hpp"

#include "grainpack/grading/achieved_grading.hpp"
#include "grainpack/grading/size_distribution.hpp"

#include "grainpack/contact/broadphase.hpp"
#include "grainpack/contact/contact.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/contact/plane.hpp"

#include "grainpack/dem/contact_laws.hpp"
#include "grainpack/dem/material.hpp"
#include "grainpack/dem/rigid_body.hpp"
#include "grainpack/dem/walls.hpp"
#include "grainpack/dem/world.hpp"

#include "grainpack/packing/compaction.hpp"
#include "grainpack/packing/container.hpp"
#include "grainpack/packing/deposition.hpp"
#include "grainpack/packing/insertion.hpp"
#include "grainpack/packing/progress.hpp"
#include "grainpack/packing/shape_set.hpp"
#include "grainpack/packing/uniaxial.hpp"

#include "grainpack/structure/contact_network.hpp"
#include "grainpack/structure/order_parameter.hpp"
#include "grainpack/structure/packing_statistics.hpp"
#include "grainpack/structure/world_structure.hpp"

#include "grainpack/io/checkpoint.hpp"
#include "grainpack/io/csv.hpp"
#include "grainpack/io/mesh_files.hpp"
#include "grainpack/io/svg.hpp"
#include "grainpack/io/vtk.hpp"
