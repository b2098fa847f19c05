// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to libgeom/src/cgal: what repair does with CGAL's corefinement code (exact): the
// union of closed shells, and the outer surface of a shell that crosses itself.
#pragma once

#include <optional>
#include <vector>

#include "geom/mesh.hpp"

namespace geom::cgal {

// The union of `shells`, each first checked against what CGAL's corefinement requires of an
// operand (closed, a triangle mesh, no self-intersection, bounding a volume; the union so
// far too, before each further union): anything else is undefined behaviour there, seen as
// a crash and as an endless loop. nullopt when an operand fails, or CGAL refuses (a
// non-manifold result). Run it apart (sys::run_isolated): CGAL 5.5 has still been seen to
// fail on operands that pass.
std::optional<Mesh> union_of_shells(const std::vector<Mesh>& shells);

// The outer surface of a closed mesh whose shells cross themselves, each shell enclosing
// positive volume: autorefinement cuts the faces along every crossing, then the patches
// inside the volume are dropped and the rest stitched; vertices left pinched are split.
// nullopt when CGAL fails. Experimental in CGAL 5.5, which segfaults on some meshes: run it
// apart (sys::run_isolated).
std::optional<Mesh> outer_surface(const Mesh& closed);

}  // namespace geom::cgal
