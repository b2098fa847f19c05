// SPDX-License-Identifier: GPL-3.0-or-later
// Conversions between geom::Mesh and CGAL's Surface_mesh (cgal/surface_mesh.hpp).
#include "cgal/surface_mesh.hpp"

#include <cstdint>

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/boost/graph/helpers.h>

namespace geom::cgal {

namespace PMP = CGAL::Polygon_mesh_processing;

Point to_point(const glm::dvec3& p) {
  return Point(p.x, p.y, p.z);
}

std::vector<Triangle> triangles_of(const Mesh& mesh) {
  std::vector<Triangle> triangles(mesh.face_count());
  for (size_t f = 0; f < triangles.size(); ++f) {
    triangles[f] = {mesh.indices[3 * f], mesh.indices[3 * f + 1], mesh.indices[3 * f + 2]};
  }
  return triangles;
}

SurfaceMesh to_surface_mesh(const Mesh& mesh) {
  std::vector<Point> points;
  points.reserve(mesh.positions.size());
  for (const glm::dvec3& p : mesh.positions) points.push_back(to_point(p));
  std::vector<Triangle> triangles = triangles_of(mesh);
  SurfaceMesh surface;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, surface);
  return surface;
}

Mesh to_mesh(const SurfaceMesh& surface, const std::string& name) {
  Mesh mesh;
  mesh.name = name;
  std::vector<uint32_t> index_of(
      surface.number_of_vertices() + surface.number_of_removed_vertices(), UINT32_MAX);
  for (VertexIndex v : surface.vertices()) {
    const Point& p = surface.point(v);
    index_of[v.idx()] = static_cast<uint32_t>(mesh.positions.size());
    mesh.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (FaceIndex f : surface.faces()) {
    for (VertexIndex v : CGAL::vertices_around_face(surface.halfedge(f), surface)) {
      mesh.indices.push_back(index_of[v.idx()]);
    }
  }
  return mesh;
}

}  // namespace geom::cgal
