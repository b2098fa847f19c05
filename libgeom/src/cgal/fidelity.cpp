// SPDX-License-Identifier: GPL-3.0-or-later
// geom::measure_fidelity on CGAL: bounded-error Hausdorff distances between Surface_meshes
// made from the oriented soups, and an AABB tree of the result for the dropped faces.
#include "geom/fidelity.hpp"

#include <algorithm>
#include <cmath>

// The kernel first: distance.h calls CGAL::midpoint by its qualified name, which must be
// declared where the template is defined.
#include "cgal/surface_mesh.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <glm/geometric.hpp>

#include "geom/union_find.hpp"

namespace geom {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using cgal::Point;
using cgal::SurfaceMesh;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<cgal::Kernel, Primitive>>;

double face_area(const Mesh& mesh, size_t f) {
  const glm::dvec3& a = mesh.positions[mesh.indices[3 * f]];
  const glm::dvec3& b = mesh.positions[mesh.indices[3 * f + 1]];
  const glm::dvec3& c = mesh.positions[mesh.indices[3 * f + 2]];
  return 0.5 * glm::length(glm::cross(b - a, c - a));
}

bool is_usable(const Mesh& mesh, size_t f) {
  const uint32_t* v = &mesh.indices[3 * f];
  return v[0] != v[1] && v[1] != v[2] && v[0] != v[2] && face_area(mesh, f) > 0.0;
}

// Any soup as a Surface_mesh: orient_polygon_soup duplicates vertices where the faces cannot
// form a polygon mesh (non-manifold spots, inconsistent windings); zero-area faces are left
// out (they cover nothing and CGAL's distance code divides by their area).
SurfaceMesh surface_of(const Mesh& mesh) {
  std::vector<Point> points;
  points.reserve(mesh.positions.size());
  for (const glm::dvec3& p : mesh.positions) points.push_back(cgal::to_point(p));
  std::vector<cgal::Triangle> triangles;
  triangles.reserve(mesh.face_count());
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    if (is_usable(mesh, f)) {
      triangles.push_back({mesh.indices[3 * f], mesh.indices[3 * f + 1], mesh.indices[3 * f + 2]});
    }
  }
  PMP::orient_polygon_soup(points, triangles);
  SurfaceMesh surface;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, surface);
  return surface;
}

double one_sided(const SurfaceMesh& from, const SurfaceMesh& to, double error_bound) {
  return PMP::bounded_error_Hausdorff_distance<CGAL::Sequential_tag>(from, to, error_bound);
}

std::optional<double> closed_volume(const SurfaceMesh& surface) {
  if (!CGAL::is_closed(surface)) return std::nullopt;
  return PMP::volume(surface);
}

// Faces of `reference` whose corners and centroid are all farther than `distance` from
// `result`, summed into parts (edge-connected components of the reference's faces).
void find_dropped(const Mesh& reference, const SurfaceMesh& result, double distance,
                  ShapeFidelity& fidelity) {
  Tree tree(faces(result).first, faces(result).second, result);
  tree.accelerate_distance_queries();
  const double limit = distance * distance;
  auto far = [&](const glm::dvec3& p) { return tree.squared_distance(cgal::to_point(p)) > limit; };
  const size_t n = reference.face_count();
  UnionFind parts(reference.positions.size());
  for (size_t f = 0; f < n; ++f) {
    parts.unite(reference.indices[3 * f], reference.indices[3 * f + 1]);
    parts.unite(reference.indices[3 * f], reference.indices[3 * f + 2]);
  }
  struct Part {
    size_t faces = 0, lost_faces = 0;
    double area = 0.0, lost_area = 0.0, largest_lost = 0.0;
    glm::dvec3 position{0.0};
  };
  std::vector<Part> part(reference.positions.size());
  double total_area = 0.0, lost_area = 0.0;
  for (size_t f = 0; f < n; ++f) {
    const uint32_t* v = &reference.indices[3 * f];
    Part& p = part[parts.find(v[0])];
    const double area = face_area(reference, f);
    ++p.faces;
    p.area += area;
    total_area += area;
    const glm::dvec3 &a = reference.positions[v[0]], &b = reference.positions[v[1]],
                     &c = reference.positions[v[2]];
    const glm::dvec3 centroid = (a + b + c) / 3.0;
    if (!(far(centroid) && far(a) && far(b) && far(c))) continue;
    ++p.lost_faces;
    p.lost_area += area;
    lost_area += area;
    if (area >= p.largest_lost) {
      p.largest_lost = area;
      p.position = centroid;
    }
  }
  if (!(total_area > 0.0)) return;
  fidelity.dropped_area_share = lost_area / total_area;
  for (const Part& p : part) {
    if (p.faces == 0 || !(p.lost_area > 0.5 * p.area)) continue;
    fidelity.dropped_parts.push_back({p.faces, p.area / total_area, p.position});
  }
  std::sort(fidelity.dropped_parts.begin(), fidelity.dropped_parts.end(),
            [](const DroppedPart& a, const DroppedPart& b) { return a.area_share > b.area_share; });
}

}  // namespace

ShapeFidelity measure_fidelity(const Mesh& reference, const Mesh& result, double tolerance) {
  ShapeFidelity fidelity;
  const double diagonal = compute_bounds(reference).diagonal();
  const SurfaceMesh from = surface_of(reference), to = surface_of(result);
  if (from.is_empty() || to.is_empty() || !(diagonal > 0.0)) {
    const bool same = from.is_empty() && to.is_empty();
    fidelity.hausdorff = fidelity.reference_to_result = fidelity.result_to_reference =
        same ? 0.0 : 1.0;
    fidelity.dropped_area_share = to.is_empty() && !from.is_empty() ? 1.0 : 0.0;
    return fidelity;
  }
  const double error_bound = 0.1 * tolerance * diagonal;
  fidelity.error_bound = 0.1 * tolerance;
  fidelity.reference_to_result = one_sided(from, to, error_bound) / diagonal;
  fidelity.result_to_reference = one_sided(to, from, error_bound) / diagonal;
  fidelity.hausdorff = std::max(fidelity.reference_to_result, fidelity.result_to_reference);

  const double area_before = PMP::area(from), area_after = PMP::area(to);
  if (area_before > 0.0) fidelity.area_change = (area_after - area_before) / area_before;
  const std::optional<double> before = closed_volume(from), after = closed_volume(to);
  if (before && after && std::abs(*before) > 0.0) {
    fidelity.volume_change = (std::abs(*after) - std::abs(*before)) / std::abs(*before);
  }
  find_dropped(reference, to, tolerance * diagonal, fidelity);
  return fidelity;
}

}  // namespace geom
