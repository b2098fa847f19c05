// SPDX-License-Identifier: GPL-3.0-or-later
// The winding number of a closed mesh about a point: the solid angle its faces subtend, over
// 4 pi. 1 inside a closed, outward mesh and 0 outside, whatever its shape (a ray's parity
// would have to dodge edges and vertices); for a point on the surface, in between.
#pragma once

#include <glm/vec3.hpp>

#include "geom/mesh.hpp"

namespace geom {

double winding_number(const Mesh& mesh, const glm::dvec3& p);

}  // namespace geom
