// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Contact: broadphase and narrowphase between any two shapes, planes, cylinder walls.
#include "grainpack/contact/analytic.hpp"
#include "grainpack/contact/broadphase.hpp"
#include "grainpack/contact/ccd.hpp"
#include "grainpack/contact/contact.hpp"
#include "grainpack/contact/cylinder_wall.hpp"
#include "grainpack/contact/ellipsoid_pair.hpp"
#include "grainpack/contact/ellipsoid_polytope.hpp"
#include "grainpack/contact/epa.hpp"
#include "grainpack/contact/gjk.hpp"
#include "grainpack/contact/narrowphase.hpp"
#include "grainpack/contact/plane.hpp"
#include "grainpack/contact/polytope_sat.hpp"
