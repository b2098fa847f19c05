// SPDX-License-Identifier: GPL-3.0-or-later
// Shadow volumes of triangle soups: meshes that are open, non-manifold or inconsistently
// oriented, which have no silhouette in the closed-mesh sense (Stich, Wächter and Keller,
// "Efficient and Robust Shadow Volumes Using Hierarchical Occlusion Culling and Geometry
// Shaders", GPU Gems 3, 2007; Aldridge and Woods, "Robust, geometry-independent shadow
// volumes", 2004).
//
// Every triangle, turned to face the light, bounds a closed volume of its own: itself as the
// near cap, itself at infinity as the far cap and its three edges extruded. A point's stencil
// count is then the number of triangles between it and the light, never negative, so it is
// shadowed exactly when the count is not zero. Summed over the mesh, the side quads of an
// edge cancel by the multiplicity with which the turned triangles run along it: an edge
// shared by two triangles turned the same way along it cancels, an open edge, an edge between
// a triangle turned and one not, or a non-manifold edge keeps |multiplicity| quads.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec4.hpp>

#include "geom/mesh.hpp"
#include "geom/shadow_volume.hpp"

namespace geom {

// The undirected edges of a welded mesh and, per edge, every face that uses it.
// Precondition: welded (geom::weld): edges are matched by vertex index. Faces with a
// repeated vertex use no edge.
struct SoupEdges {
  std::vector<uint32_t> v0, v1;  // per edge, v0 < v1
  std::vector<uint32_t> first;   // per edge, its uses are uses[first[e] .. first[e + 1])
  std::vector<uint32_t> uses;    // 2 * face + 1 when the face runs v1 -> v0, 2 * face if v0 -> v1

  size_t edge_count() const { return v0.size(); }
};

SoupEdges build_soup_edges(const Mesh& mesh);

// Per face: +1 when its winding faces the light (classify_faces' test), -1 when it faces
// away (the volume uses it reversed), 0 when it is edge-on or degenerate (no volume).
std::vector<int8_t> turn_faces_to_light(const Mesh& mesh, glm::dvec4 light_object);

// The net number of times the turned faces (turn_faces_to_light) run v0 -> v1 along edge
// `e`: its side quads' count and direction.
int edge_multiplicity(const SoupEdges& edges, std::span<const int8_t> turn, size_t e);

// The sum of the triangles' volumes, laid out as build_shadow_volume's (positions =
// [vertices | extruded], the same vertex order), so that both paths share one draw:
// front caps = every face with a volume, turned to face the light by swapping its last two
// corners (its first corner and plane stay as drawn, so the cap lands on the depths the
// scene's own triangle has); back caps = the same faces reversed at infinity (none for a
// directional light) or, with `end` (volume_end), on the end plane; sides = |multiplicity|
// quads per edge. Closed and consistently oriented as a multiset of triangles,
// counter-clockwise seen from outside.
VolumeGeometry build_soup_shadow_volume(const Mesh& mesh, const SoupEdges& edges,
                                        glm::dvec4 light_object,
                                        const std::optional<VolumeEnd>& end = std::nullopt);

}  // namespace geom
