// SPDX-License-Identifier: GPL-3.0-or-later
// CGAL's corefinement code: the union of closed shells and autorefinement
// (cgal/corefinement.hpp). A unit of its own: corefinement is the heaviest of CGAL's
// templates, and apart it compiles beside the rest of repair.
#include "cgal/corefinement.hpp"

#include <utility>

#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/boost/graph/helpers.h>

#include "cgal/surface_mesh.hpp"

namespace geom::cgal {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;

// Whether `shell` meets what CGAL's corefinement requires of an operand (its Booleans'
// preconditions: closed, free of self-intersections, bounding a volume). Anything else is
// undefined behaviour there, not an error: seen as a crash and as an endless loop. A
// closed shell free of self-intersections bounds a volume when it encloses a positive one
// (PMP::does_bound_a_volume says the same for one shell, at many times the compile cost).
bool is_corefinement_operand(const SurfaceMesh& shell) {
  return !shell.is_empty() && CGAL::is_closed(shell) && CGAL::is_triangle_mesh(shell) &&
         !PMP::does_self_intersect(shell) && PMP::volume(shell) > 0.0;
}

}  // namespace

std::optional<Mesh> union_of_shells(const std::vector<Mesh>& parts) {
  if (parts.empty()) return std::nullopt;
  std::vector<SurfaceMesh> shells;
  for (const Mesh& part : parts) {
    if (!PMP::is_polygon_soup_a_polygon_mesh(triangles_of(part))) return std::nullopt;
    shells.push_back(to_surface_mesh(part));
    if (!is_corefinement_operand(shells.back())) return std::nullopt;
  }
  SurfaceMesh result = std::move(shells[0]);
  for (size_t i = 1; i < shells.size(); ++i) {
    // The union so far is an operand of the next union: it must still be one.
    if (i > 1 && !is_corefinement_operand(result)) return std::nullopt;
    SurfaceMesh out;
    if (!PMP::corefine_and_compute_union(result, shells[i], out)) return std::nullopt;
    result = std::move(out);
  }
  return to_mesh(result, "");
}

std::optional<Mesh> outer_surface(const Mesh& closed) {
  if (!PMP::is_polygon_soup_a_polygon_mesh(triangles_of(closed))) return std::nullopt;
  SurfaceMesh surface = to_surface_mesh(closed);
  if (!PMP::experimental::autorefine_and_remove_self_intersections(surface)) return std::nullopt;
  surface.collect_garbage();
  // Where two patches meet at a single vertex it is left pinched, which a soup cannot carry:
  // split (the copies touch, and count as no crossing).
  PMP::duplicate_non_manifold_vertices(surface);
  return to_mesh(surface, closed.name);
}

}  // namespace geom::cgal
