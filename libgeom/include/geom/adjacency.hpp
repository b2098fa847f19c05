// SPDX-License-Identifier: GPL-3.0-or-later
// Edge adjacency of a closed, consistently oriented triangle mesh: what silhouette
// extraction and shadow-volume extrusion read.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "geom/error.hpp"
#include "geom/mesh.hpp"

namespace geom {

inline constexpr uint32_t kNoFace = std::numeric_limits<uint32_t>::max();

// One undirected edge. (v0, v1) runs as in face0's winding (face0 is counter-clockwise,
// so face0 lies to the left of v0 -> v1 seen from outside); face1 runs v1 -> v0. face1 is
// kNoFace only for an open edge, which only AdjacencyOptions::allow_open admits.
struct Edge {
  uint32_t v0 = 0;
  uint32_t v1 = 0;
  uint32_t face0 = kNoFace;
  uint32_t face1 = kNoFace;
};

// Flat arrays, ready to copy into a GPU buffer or a glTF binary buffer.
// face_edges[3f + k] is the edge of face f from corner k to corner (k+1)%3, i.e. from
// indices[3f+k] to indices[3f+(k+1)%3]. Edges are ordered by (smaller vertex id, larger
// vertex id); face0 is the face with the smaller half-edge id 3f+k (deterministic,
// independent of threads).
struct EdgeAdjacency {
  std::vector<Edge> edges;
  std::vector<uint32_t> face_edges;  // 3 per face
  std::vector<uint32_t> open_edges;  // ids of edges with face1 == kNoFace (allow_open only)

  size_t edge_count() const { return edges.size(); }
  size_t face_count() const { return face_edges.size() / 3; }
  bool closed() const { return open_edges.empty(); }
};

struct AdjacencyOptions {
  // Accept boundary edges (one face): for sub-objects and open receivers. They get
  // face1 == kNoFace and are listed in open_edges. Non-manifold edges (three or more
  // faces), edges used twice in the same direction and degenerate faces stay errors.
  bool allow_open = false;
};

// Builds the edge adjacency of `mesh` in linear time (per-vertex buckets keyed by the
// smaller vertex of each half-edge, i.e. a CSR counting sort; parallel with TBB).
// Precondition: the mesh is welded (geom::weld): vertices are shared by index, positions
// are not compared. Errors (kInvalidMesh, location "edge (a, b) at (x, y, z)-(x, y, z)",
// message naming the faces): a face with a repeated vertex, an open edge (unless
// allow_open), an edge with three or more faces, two faces using an edge in the same
// direction (inconsistent orientation). The first problem by face index is reported, with
// the number of further problem edges. A vertex shared by two otherwise separate sheets
// (two tetrahedra touching at one vertex) is accepted: every edge still has two faces and
// silhouettes stay closed loops. An empty mesh gives kEmpty.
Result<EdgeAdjacency> build_edge_adjacency(const Mesh& mesh, const AdjacencyOptions& options = {});

// The adjacency of the same mesh with every face's second and third corners swapped, as
// world_mesh places a mirrored instance: the same edges under the same ids (so that k-d
// edge lists still hold), each running the other way.
EdgeAdjacency with_reversed_winding(EdgeAdjacency adjacency);

}  // namespace geom
