// SPDX-License-Identifier: GPL-3.0-or-later
// Silhouette extraction: one plane test per face against the light in object space, then
// one comparison per edge. Each face is classified exactly once, so the two faces of an edge
// can never disagree about the shared test and the silhouette is closed by construction.
#include "geom/silhouette.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <glm/geometric.hpp>

namespace geom {

std::vector<uint8_t> classify_faces(const Mesh& mesh, glm::dvec4 light_object) {
  const size_t face_count = mesh.face_count();
  std::vector<uint8_t> flags(face_count);
  const glm::dvec3 l(light_object);
  const double w = light_object.w;
  const glm::dvec3* p = mesh.positions.data();
  const uint32_t* idx = mesh.indices.data();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, face_count, 16384),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t f = r.begin(); f != r.end(); ++f) {
                        const glm::dvec3& a = p[idx[3 * f]];
                        const glm::dvec3& b = p[idx[3 * f + 1]];
                        const glm::dvec3& c = p[idx[3 * f + 2]];
                        const glm::dvec3 normal = glm::cross(b - a, c - a);
                        // Edge-on (== 0) and degenerate faces are not light-facing.
                        flags[f] = glm::dot(normal, l - w * a) > 0.0 ? 1 : 0;
                      }
                    });
  return flags;
}

SilhouetteEdges find_silhouette(const Mesh& mesh, const EdgeAdjacency& adjacency,
                                glm::dvec4 light_object) {
  SilhouetteEdges out;
  out.light_facing = classify_faces(mesh, light_object);
  out.open = !adjacency.closed();
  const uint8_t* lit = out.light_facing.data();
  const Edge* edges = adjacency.edges.data();
  const size_t edge_count = adjacency.edges.size();

  // Fixed chunks, each collected separately and concatenated in order: the result is in
  // increasing edge id whatever the thread count.
  constexpr size_t kChunk = 65536;
  const size_t chunk_count = (edge_count + kChunk - 1) / kChunk;
  std::vector<std::vector<SilhouetteEdge>> parts(chunk_count);
  tbb::parallel_for(size_t(0), chunk_count, [&](size_t c) {
    std::vector<SilhouetteEdge>& part = parts[c];
    const size_t end = std::min(edge_count, (c + 1) * kChunk);
    for (size_t e = c * kChunk; e < end; ++e) {
      const Edge& edge = edges[e];
      const bool l0 = lit[edge.face0] != 0;
      const bool l1 = edge.face1 != kNoFace && lit[edge.face1] != 0;
      if (l0 == l1) continue;
      // The side quad follows the non-lit face's winding: face1 runs v1 -> v0.
      if (l0)
        part.push_back({uint32_t(e), edge.v1, edge.v0});
      else
        part.push_back({uint32_t(e), edge.v0, edge.v1});
    }
  });
  size_t total = 0;
  for (const auto& part : parts) total += part.size();
  out.edges.reserve(total);
  for (const auto& part : parts) out.edges.insert(out.edges.end(), part.begin(), part.end());
  return out;
}

}  // namespace geom
