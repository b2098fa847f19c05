// SPDX-License-Identifier: GPL-3.0-or-later
// A receiving floor for scenes that bring none (a single object has nothing to cast its
// shadow on).
#pragma once

#include "geom/mesh.hpp"
#include "geom/scene.hpp"

namespace geom {

// The ground's top lies this fraction of the scene's size (its diagonal) below the scene.
inline constexpr double kGroundGap = 0.002;

// A thin box, closed and outward (a valid blocker), whose top face lies kGroundGap times
// the diagonal below bounds.min.y (+Y is up), centred under the bounds horizontally. Its square
// side is the largest of 1.5 times the bounds' largest horizontal extent, that extent plus twice
// their height (a light 45 degrees or more above the horizon, from any side, casts the scene's
// shadow within it) and the bounds' diagonal; its thickness is 1% of the diagonal. Empty bounds are
// taken as the cube [-0.5, 0.5]^3, flat or point-like ones get a size from their coordinates'
// magnitude. The mesh is named "ground".
Mesh ground_mesh(const Bounds& bounds);

// Adds ground_mesh(world_bounds(scene)) and an identity instance of it. Both are named
// "ground", or "ground_2", "ground_3", ... when a mesh or instance already has the name.
// Returns the new instance's index. Call it before anything frames the scene (a default
// camera or light, a look-at centre): the ground is then part of the bounds they frame.
size_t add_ground(Scene& scene);

}  // namespace geom
