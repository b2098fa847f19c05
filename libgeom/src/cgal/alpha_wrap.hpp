// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to libgeom: CGAL's 3D alpha wrapping of a triangle soup (no CGAL type crosses).
#pragma once

#include "geom/mesh.hpp"

namespace geom::cgal {

// CGAL::alpha_wrap_3 of `soup`'s non-degenerate faces: a closed, 2-manifold, outward surface
// free of self-intersections that encloses the input at `offset` (alpha: the smallest
// opening the wrap does not enter). Both in model units, both > 0. Empty input, empty wrap.
Mesh alpha_wrap(const Mesh& soup, double alpha, double offset);

}  // namespace geom::cgal
