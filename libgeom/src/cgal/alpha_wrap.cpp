// SPDX-License-Identifier: GPL-3.0-or-later
#include "cgal/alpha_wrap.hpp"

#include <CGAL/alpha_wrap_3.h>

#include "cgal/surface_mesh.hpp"

namespace geom::cgal {

Mesh alpha_wrap(const Mesh& soup, double alpha, double offset) {
  std::vector<Point> points;
  points.reserve(soup.positions.size());
  for (const glm::dvec3& p : soup.positions) points.push_back(to_point(p));
  std::vector<Triangle> triangles;
  triangles.reserve(soup.face_count());
  for (const Triangle& t : triangles_of(soup)) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    if (CGAL::collinear(points[t[0]], points[t[1]], points[t[2]])) continue;
    triangles.push_back(t);
  }
  SurfaceMesh wrap;
  if (!triangles.empty()) CGAL::alpha_wrap_3(points, triangles, alpha, offset, wrap);
  return to_mesh(wrap, soup.name);
}

}  // namespace geom::cgal
