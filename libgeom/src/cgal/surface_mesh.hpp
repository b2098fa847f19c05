// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to libgeom/src/cgal: the CGAL mesh every repair unit works on (Surface_mesh on the
// Epick kernel: exact predicates, double coordinates, the coordinates a file stores) and
// the conversions from and to geom::Mesh.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "geom/mesh.hpp"

namespace geom::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;
using HalfedgeIndex = SurfaceMesh::Halfedge_index;
using Triangle = std::array<size_t, 3>;

Point to_point(const glm::dvec3& p);

// The faces of `mesh` as CGAL's polygon-soup triangles.
std::vector<Triangle> triangles_of(const Mesh& mesh);

// `mesh` as a Surface_mesh; it must be a polygon mesh (PMP::is_polygon_soup_a_polygon_mesh).
SurfaceMesh to_surface_mesh(const Mesh& mesh);

// The live vertices and faces of `surface`, renumbered densely.
Mesh to_mesh(const SurfaceMesh& surface, const std::string& name);

}  // namespace geom::cgal
