// SPDX-License-Identifier: GPL-3.0-or-later
// Edge-collapse decimation with OpenMesh. Kept apart so that OpenMesh's headers stay in this
// folder.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "geom/mesh.hpp"

namespace geom::openmesh {

// Collapses edges of a welded, closed 2-manifold mesh in quadric-error order (Garland and
// Heckbert) until it has at most `target_faces` faces or no collapse is allowed: a collapse
// must keep every original vertex within `tolerance` (absolute) of the result
// (ModHausdorffT), turn no face normal by more than 60 degrees (ModNormalFlippingT), and
// OpenMesh's link condition keeps the surface closed and manifold. Geometry only: surface
// attributes are dropped. Vertices with locked[v] != 0 (an empty span locks none) are kept
// where they are: no collapse removes them.
Mesh decimate(const Mesh& mesh, size_t target_faces, double tolerance,
              std::span<const uint8_t> locked = {});

}  // namespace geom::openmesh
