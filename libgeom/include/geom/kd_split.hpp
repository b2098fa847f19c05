// SPDX-License-Identifier: GPL-3.0-or-later
// Splitting a large object into sub-objects with a k-d tree over its triangles, for CC
// shadow volumes (Lloyd et al. 2004 §3: large casters become sub-objects that are culled and
// clamped one by one; §3.3: edges shared by sub-objects of one parent are recorded so their
// shadow-volume sides are not drawn twice).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "geom/adjacency.hpp"
#include "geom/mesh.hpp"
#include "geom/silhouette.hpp"

namespace geom {

enum class KdSplitMethod {
  kMedian,  // split the longest axis of the centroid bounds at the median centroid
  kSah,     // binned surface-area heuristic over the three axes (32 bins)
};

// CC's sub-object size: small enough that culling and clamping pay, large enough that the
// leaves' silhouettes stay few (measured on the sample scenes).
inline constexpr uint32_t kDefaultLeafTriangles = 256;

struct KdSplitOptions {
  uint32_t max_leaf_triangles = kDefaultLeafTriangles;  // a node with at most this many
                                                        // triangles is a leaf
  uint32_t max_depth = 24;  // nodes at this depth become leaves regardless
  KdSplitMethod method = KdSplitMethod::kMedian;
  bool operator==(const KdSplitOptions&) const = default;
};

// An edge on the border between two sub-objects: `edge` indexes EdgeAdjacency::edges,
// `other` is the sub-object on the other side.
struct SharedEdge {
  uint32_t edge = 0;
  uint32_t other = 0;
};

// One leaf of the split. Its triangles are triangle_order[first_triangle, +triangle_count)
// (original face ids); bounds is the AABB of those triangles' vertices (it may exceed the
// k-d cell, since a triangle goes wholly to the cell holding its centroid). Its edges
// (edges with at least one face in it) are edges[first_edge, +edge_count) and its shared
// edges shared_edges[first_shared, +shared_count) of KdSplit, each in increasing edge id.
struct SubObject {
  uint32_t first_triangle = 0;
  uint32_t triangle_count = 0;
  Bounds bounds;
  uint32_t first_edge = 0;
  uint32_t edge_count = 0;
  uint32_t first_shared = 0;
  uint32_t shared_count = 0;
};

// The k-d tree itself: an inner node splits `axis` at `position` (children left, right:
// node ids; left holds centroids <= position, right >= position, exactly for kMedian, up to the
// float rounding of the bin boundary for kSah); a leaf (axis == 3) names its sub-object.
struct KdNode {
  uint8_t axis = 3;
  double position = 0.0;
  uint32_t left = 0;   // inner: left child; leaf: sub-object id
  uint32_t right = 0;  // inner: right child
  Bounds bounds;       // AABB of the triangles below
  bool leaf() const { return axis == 3; }
};

struct KdSplit {
  std::vector<SubObject> sub_objects;
  std::vector<KdNode> nodes;                  // nodes[0] is the root
  std::vector<uint32_t> triangle_order;       // new position -> original face id
  std::vector<uint32_t> triangle_sub_object;  // original face id -> sub-object
  std::vector<uint32_t> edges;                // per sub-object edge lists, concatenated
  std::vector<SharedEdge> shared_edges;       // per sub-object, concatenated; symmetric
};

// Splits `mesh` top-down: a node with more than max_leaf_triangles triangles (and depth <
// max_depth) is split by `method` at a plane; triangles go to the side of their centroid;
// a split that would leave one side empty falls back to the median (or makes a leaf when
// all centroids coincide). A mesh with at most max_leaf_triangles triangles gives one
// sub-object. Shared edges come from `adjacency` (built from `mesh`, allow_open is fine):
// every edge whose two faces lie in different sub-objects appears once in each of their
// lists, naming the other. Deterministic; O(n log n), parallel with TBB.
KdSplit kd_split(const Mesh& mesh, const EdgeAdjacency& adjacency,
                 const KdSplitOptions& options = {});

// The sub-objects' and nodes' bounds again, from `mesh`: the same faces placed elsewhere (a
// prepared object's split on one of its instances, in world space). Precondition: `split`
// was made of a mesh with mesh's faces.
void refit_bounds(KdSplit& split, const Mesh& mesh);

// The mesh with its triangles in `triangle_order` (each sub-object a contiguous range);
// positions unchanged. Adjacency face ids refer to the ORIGINAL order; map them with
// inverse_permutation(triangle_order) when working on the reordered mesh.
Mesh reorder_triangles(const Mesh& mesh, std::span<const uint32_t> triangle_order);
std::vector<uint32_t> inverse_permutation(std::span<const uint32_t> order);

// The silhouette of one sub-object as a caster of its own (open surface): its edges whose
// sub-object face is light-facing and whose other face is not light-facing or lies in
// another sub-object. `light_facing` from classify_faces (per original face). The result has
// faces = the sub-object's faces and open = true, ready for build_shadow_volume and
// build_clamped_shadow_volume. Shared edges appear in both neighbours' silhouettes when
// both sides are lit: the CC renderer merges their occupied intervals (§3.3).
SilhouetteEdges find_sub_object_silhouette(const EdgeAdjacency& adjacency, const KdSplit& split,
                                           uint32_t sub_object,
                                           std::span<const uint8_t> light_facing);

}  // namespace geom
