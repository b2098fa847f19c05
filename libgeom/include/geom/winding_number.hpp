// SPDX-License-Identifier: GPL-3.0-or-later
// The winding number of a closed mesh about a point: the solid angle its faces subtend, over
// 4 pi. 1 inside a closed, outward mesh and 0 outside, whatever its shape (a ray's parity
// would have to dodge edges and vertices); for a point on the surface, in between.
#pragma once

#include <span>

#include <glm/vec3.hpp>

#include "geom/mesh.hpp"

namespace geom {

double winding_number(const Mesh& mesh, const glm::dvec3& p);

// The same over the faces `faces` of `mesh` (one closed shell of it).
double winding_number(const Mesh& mesh, std::span<const uint32_t> faces, const glm::dvec3& p);

}  // namespace geom
