// SPDX-License-Identifier: GPL-3.0-or-later
// The casters of CC shadow volumes (Lloyd et al. 2004 §4: large objects split into k-d
// sub-objects, each culled and clamped on its own): the blockers' k-d leaves as casters of
// their own, and each leaf's silhouette for one light, with the shared edges whose two sides
// both cast (§3.3 merges them).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec4.hpp>

#include "geom/adjacency.hpp"
#include "geom/kd_split.hpp"
#include "geom/mesh.hpp"
#include "geom/silhouette.hpp"
#include "gpu_scene.hpp"

namespace shadow::cc {

// One k-d leaf of a blocker as a caster of its own. `mesh` holds only its vertices (world
// space, the blocker's positions unchanged) and faces; global_vertices maps a local vertex
// to the blocker's (sorted, so lower_bound inverts it).
struct SubObject {
  uint32_t blocker = 0;
  uint32_t sub_object = 0;  // leaf id in the blocker's KdSplit
  geom::Mesh mesh;
  std::vector<uint32_t> global_vertices;
  geom::Bounds bounds;  // world, exact (unpadded)
};

// The leaves (caster indices) that hold each vertex of one blocker.
struct VertexLeaves {
  std::vector<uint32_t> offsets{0};  // per vertex, and one past the last
  std::vector<uint32_t> leaves;

  std::span<const uint32_t> of(uint32_t vertex) const {
    return std::span<const uint32_t>(leaves).subspan(offsets[vertex],
                                                     offsets[vertex + 1] - offsets[vertex]);
  }
};

// Every blocker's leaves, in blocker order; first_caster[b] is the index of blocker b's leaf 0.
struct Casters {
  std::vector<geom::KdSplit> splits;  // per blocker
  std::vector<SubObject> sub_objects;
  std::vector<uint32_t> first_caster;       // per blocker
  std::vector<VertexLeaves> vertex_leaves;  // per blocker
};

// Splits every blocker of `scene` (its prepared split when made with `options`, else
// geom::kd_split with them) and builds the leaves' local meshes. Deterministic.
Casters make_casters(const GpuScene& scene, const geom::KdSplitOptions& options);

// A leaf's silhouette for one light, in local vertex ids: its edges whose own face is lit
// and whose other face is unlit or in another leaf (geom::find_sub_object_silhouette), each
// with the leaf on the other side when that face is lit too (a shared edge whose sides the
// two leaves' volumes would both draw, §3.3), else kNoShared.
inline constexpr uint32_t kNoShared = 0xffffffffu;
//
// loop_cap: the cap of the leaf's volume at an end onto which every vertex of its lit faces
// is projected, from the silhouette loops alone (geom/loop_caps.hpp), as local triangles in
// the lit faces' orientation; empty where the lit faces take fewer triangles, or the loops
// cannot be seen from the light as one image (a vertex beside or behind a point light).
struct Silhouette {
  std::vector<geom::SilhouetteEdge> edges;
  std::vector<uint32_t> lit_neighbour;  // per edge: caster index of the lit other side
  std::vector<uint8_t> light_facing;    // per local face
  uint32_t lit_faces = 0;
  std::vector<uint32_t> lit_vertices;  // the lit faces' corners, sorted
  std::vector<uint32_t> loop_cap;
  std::vector<uint32_t> loop_cap_vertices;  // sorted

  // Triangles per cap (where the loop cap serves: the ends off the caster).
  uint32_t cap_triangles() const {
    return loop_cap.empty() ? lit_faces : static_cast<uint32_t>(loop_cap.size() / 3);
  }
};

// light_world: homogeneous (w = 0: directional), for the loop cap.
Silhouette find_caster_silhouette(const Casters& casters, uint32_t caster,
                                  const geom::EdgeAdjacency& adjacency,
                                  std::span<const uint8_t> light_facing, glm::dvec4 light_world);

}  // namespace shadow::cc
