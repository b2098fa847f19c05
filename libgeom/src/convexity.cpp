// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/convexity.hpp"

#include <numeric>

#include <glm/geometric.hpp>

#include "geom/union_find.hpp"

namespace geom {
namespace {

// The vertex of `face` that is not on edge (v0, v1).
uint32_t far_vertex(const Mesh& mesh, uint32_t face, const Edge& edge) {
  for (int k = 0; k < 3; ++k) {
    const uint32_t v = mesh.indices[3 * face + k];
    if (v != edge.v0 && v != edge.v1) return v;
  }
  return mesh.indices[3 * face];
}

}  // namespace

bool is_convex(const Mesh& mesh, const EdgeAdjacency& adjacency) {
  const size_t faces = mesh.face_count();
  if (faces == 0 || !adjacency.closed() || adjacency.face_count() != faces) return false;
  const double tolerance = 1e-9 * compute_bounds(mesh).diagonal();
  UnionFind joined(faces);
  size_t pieces = faces;
  for (const Edge& e : adjacency.edges) {
    if (e.face0 == kNoFace || e.face1 == kNoFace) return false;
    const glm::dvec3& a = mesh.positions[mesh.indices[3 * e.face0]];
    const glm::dvec3& b = mesh.positions[mesh.indices[3 * e.face0 + 1]];
    const glm::dvec3& c = mesh.positions[mesh.indices[3 * e.face0 + 2]];
    const glm::dvec3 normal = glm::cross(b - a, c - a);
    const double length = glm::length(normal);
    if (!(length > 0.0)) return false;
    const glm::dvec3& p = mesh.positions[far_vertex(mesh, e.face1, e)];
    if (glm::dot(normal / length, p - a) > tolerance) return false;
    if (joined.unite(e.face0, e.face1)) --pieces;
  }
  return pieces == 1;
}

}  // namespace geom
