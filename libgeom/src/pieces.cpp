// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/pieces.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "geom/convexity.hpp"
#include "geom/union_find.hpp"

namespace geom {
namespace {

// The test is quadratic in the piece's size, hence only for small pieces.
bool nearly_convex(const Mesh& piece) {
  if (piece.face_count() > kNearlyConvexFaces) return false;
  double extent = 0.0;
  for (const glm::dvec3& p : piece.positions) {
    extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  }
  const double tolerance = 1e-6 * extent;
  for (size_t f = 0; f < piece.face_count(); ++f) {
    const glm::dvec3& a = piece.positions[piece.indices[3 * f]];
    const glm::dvec3 n = glm::cross(piece.positions[piece.indices[3 * f + 1]] - a,
                                    piece.positions[piece.indices[3 * f + 2]] - a);
    const double length = glm::length(n);
    if (!(length > 0.0)) return false;
    for (const glm::dvec3& p : piece.positions) {
      if (glm::dot(n, p - a) / length > tolerance) return false;
    }
  }
  return true;
}

}  // namespace

Pieces find_pieces(const Mesh& mesh, const EdgeAdjacency& adjacency) {
  const size_t face_count = mesh.face_count();
  UnionFind joined(face_count);
  for (const Edge& e : adjacency.edges) {
    if (e.face1 != kNoFace) joined.unite(e.face0, e.face1);
  }
  std::vector<std::vector<uint32_t>> faces_of;
  std::vector<uint32_t> piece_of_root(face_count, kNoFace);
  for (uint32_t f = 0; f < face_count; ++f) {
    uint32_t& piece = piece_of_root[joined.find(f)];
    if (piece == kNoFace) {
      piece = static_cast<uint32_t>(faces_of.size());
      faces_of.emplace_back();
    }
    faces_of[piece].push_back(f);
  }
  Pieces out;
  for (const std::vector<uint32_t>& faces : faces_of) {
    out.faces.add(faces);
    const Mesh part = submesh(mesh, faces);
    const Result<EdgeAdjacency> part_adjacency = build_edge_adjacency(part);
    out.convex.push_back(
        part_adjacency.ok() && (is_convex(part, *part_adjacency) || nearly_convex(part)) ? 1 : 0);
  }
  return out;
}

}  // namespace geom
