// SPDX-License-Identifier: GPL-3.0-or-later
// Edge-collapse decimation with OpenMesh. Kept apart so that OpenMesh's headers stay in this
// folder.
#pragma once

#include <cstddef>

#include "geom/mesh.hpp"

namespace geom::openmesh {

// Collapses edges of a welded, closed 2-manifold mesh in quadric-error order (Garland and
// Heckbert) until it has at most `target_faces` faces or no collapse is allowed: a collapse
// must keep every original vertex within `tolerance` (absolute) of the result
// (ModHausdorffT), turn no face normal by more than 60 degrees (ModNormalFlippingT), and
// OpenMesh's link condition keeps the surface closed and manifold. Geometry only: surface
// attributes are dropped.
Mesh decimate(const Mesh& mesh, size_t target_faces, double tolerance);

}  // namespace geom::openmesh
