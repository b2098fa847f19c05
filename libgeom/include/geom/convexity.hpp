// SPDX-License-Identifier: GPL-3.0-or-later
// Whether a closed mesh bounds one convex solid. Such a blocker never shadows its own
// light-facing surface: the part of its surface inside its own shadow volume faces away from
// the light, which every mask calls facing away whatever the volumes say.
#pragma once

#include "geom/adjacency.hpp"
#include "geom/mesh.hpp"

namespace geom {

// True for a closed mesh whose faces form one edge-connected piece in which every edge is
// convex: the far vertex of each edge's second face lies on or behind the first face's
// plane (within 1e-9 of the mesh's diagonal, so that coplanar faces pass). An inside-out,
// open, empty or multi-piece mesh is not convex.
bool is_convex(const Mesh& mesh, const EdgeAdjacency& adjacency);

}  // namespace geom
