// SPDX-License-Identifier: GPL-3.0-or-later
// Silhouette edges of a mesh seen from a light, oriented for shadow-volume extrusion.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec4.hpp>

#include "geom/adjacency.hpp"
#include "geom/mesh.hpp"

namespace geom {

// A silhouette edge, oriented so that the side quad (v0, v1, v1 extruded, v0 extruded)
// is counter-clockwise seen from outside the shadow volume. (v0, v1) is the edge as it
// runs in the back-facing face's winding, i.e. reversed with respect to the light-facing
// face; for an open edge (no second face) the missing face counts as back-facing.
struct SilhouetteEdge {
  uint32_t edge = 0;  // id in EdgeAdjacency::edges
  uint32_t v0 = 0;
  uint32_t v1 = 0;
};

struct SilhouetteEdges {
  std::vector<SilhouetteEdge> edges;
  // 1 light-facing, 0 not: per face of the mesh when `faces` is empty, else per entry of
  // `faces` (light_facing[i] belongs to face faces[i]).
  std::vector<uint8_t> light_facing;
  // The faces of the caster, as face ids of the mesh; empty means every face of the mesh.
  // Sub-object silhouettes (kd_split.hpp) fill it so that caps use only those faces.
  std::vector<uint32_t> faces;
  // The caster's surface has boundary (a sub-object, or allow_open adjacency): the volume
  // builders then close the far end with the light-facing faces instead of the back-facing.
  bool open = false;
};

// Homogeneous light position in the mesh's OBJECT space: w = 1 for point and spot lights
// (xyz = position), w = 0 for directional lights (xyz = direction TOWARD the light, i.e.
// minus the direction it shines). Transform the light into object space with
// inverse(world_from_object) instead of moving the vertices (bgfx's approach). A spot
// light is a point light here (its cone does not restrict the silhouette). An instance
// whose world_from_object mirrors (negative determinant) turns the object-space winding
// inside out: classify its faces on a mesh with reversed winding (as world_mesh() does).
//
// Face f with vertices a, b, c is light-facing when dot(cross(b-a, c-a), l.xyz - l.w*a) > 0
// (in double). Faces exactly edge-on to the light (== 0), and degenerate faces, count as
// NOT light-facing, consistently for every caller; a silhouette is therefore always a set
// of closed loops on a closed mesh (every vertex has even silhouette degree).
std::vector<uint8_t> classify_faces(const Mesh& mesh, glm::dvec4 light_object);

// Edges between a light-facing and a non-light-facing face (plus open edges whose only
// face is light-facing), in increasing edge id, each oriented as described above.
// Precondition: `adjacency` was built from `mesh`. Linear in faces + edges, parallel.
SilhouetteEdges find_silhouette(const Mesh& mesh, const EdgeAdjacency& adjacency,
                                glm::dvec4 light_object);

// The silhouette edges only, from precomputed per-face flags (classify_faces, per face of
// the mesh), restricted to the given edges (empty span: all edges); a face counts as
// light-facing only if it is flagged and `in_caster(face)` holds, so that edges on a
// sub-object's border become silhouette edges when its own face is light-facing. Appends to
// `out` in the order of edge_ids. Used for sub-objects (kd_split.hpp).
template <class InCaster>
void append_silhouette_edges(const EdgeAdjacency& adjacency, std::span<const uint8_t> light_facing,
                             std::span<const uint32_t> edge_ids, InCaster in_caster,
                             std::vector<SilhouetteEdge>& out);

}  // namespace geom

// ---- template implementation ----
namespace geom {

template <class InCaster>
void append_silhouette_edges(const EdgeAdjacency& adjacency, std::span<const uint8_t> light_facing,
                             std::span<const uint32_t> edge_ids, InCaster in_caster,
                             std::vector<SilhouetteEdge>& out) {
  auto lit = [&](uint32_t f) { return f != kNoFace && light_facing[f] != 0 && in_caster(f); };
  auto visit = [&](uint32_t e) {
    const Edge& edge = adjacency.edges[e];
    const bool l0 = lit(edge.face0);
    const bool l1 = lit(edge.face1);
    if (l0 == l1) return;
    // The side runs along the non-lit face's winding: reversed from face0 when face0 is lit.
    if (l0)
      out.push_back({e, edge.v1, edge.v0});
    else
      out.push_back({e, edge.v0, edge.v1});
  };
  if (edge_ids.empty()) {
    for (uint32_t e = 0; e < adjacency.edges.size(); ++e) visit(e);
  } else {
    for (uint32_t e : edge_ids) visit(e);
  }
}

}  // namespace geom
