// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/kd_split.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include <gtest/gtest.h>

#include "prep_test_meshes.hpp"

namespace {

bool contains(const geom::Bounds& b, const glm::dvec3& p) {
  return p.x >= b.min.x && p.y >= b.min.y && p.z >= b.min.z && p.x <= b.max.x && p.y <= b.max.y &&
         p.z <= b.max.z;
}

// Everything kd_split promises, checked against brute force.
void expect_valid_split(const geom::Mesh& m, const geom::EdgeAdjacency& adj,
                        const geom::KdSplit& split, uint32_t max_leaf) {
  const uint32_t face_count = uint32_t(m.face_count());
  // triangle_order is a permutation, and the ranges tile it in order.
  std::vector<uint32_t> sorted = split.triangle_order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<uint32_t> identity(face_count);
  std::iota(identity.begin(), identity.end(), 0u);
  ASSERT_EQ(sorted, identity);
  uint32_t next = 0;
  for (uint32_t s = 0; s < split.sub_objects.size(); ++s) {
    const geom::SubObject& so = split.sub_objects[s];
    EXPECT_EQ(so.first_triangle, next);
    EXPECT_GT(so.triangle_count, 0u);
    EXPECT_LE(so.triangle_count, max_leaf);
    next += so.triangle_count;
    for (uint32_t i = so.first_triangle; i < so.first_triangle + so.triangle_count; ++i) {
      const uint32_t f = split.triangle_order[i];
      EXPECT_EQ(split.triangle_sub_object[f], s);
      for (int c = 0; c < 3; ++c)
        EXPECT_TRUE(contains(so.bounds, m.positions[m.indices[3 * f + c]]));
    }
  }
  EXPECT_EQ(next, face_count);

  // Edge lists and shared edges against a brute-force classification of every edge.
  std::map<uint32_t, std::set<uint32_t>> expected_edges;
  std::map<uint32_t, std::set<std::pair<uint32_t, uint32_t>>> expected_shared;
  for (uint32_t e = 0; e < adj.edges.size(); ++e) {
    const uint32_t s0 = split.triangle_sub_object[adj.edges[e].face0];
    expected_edges[s0].insert(e);
    if (adj.edges[e].face1 == geom::kNoFace) continue;
    const uint32_t s1 = split.triangle_sub_object[adj.edges[e].face1];
    expected_edges[s1].insert(e);
    if (s0 != s1) {
      expected_shared[s0].insert({e, s1});
      expected_shared[s1].insert({e, s0});
    }
  }
  size_t shared_total = 0;
  for (uint32_t s = 0; s < split.sub_objects.size(); ++s) {
    const geom::SubObject& so = split.sub_objects[s];
    const std::vector<uint32_t> edges(split.edges.begin() + so.first_edge,
                                      split.edges.begin() + so.first_edge + so.edge_count);
    EXPECT_TRUE(std::is_sorted(edges.begin(), edges.end()));
    EXPECT_EQ(std::set<uint32_t>(edges.begin(), edges.end()), expected_edges[s]);
    EXPECT_EQ(edges.size(), expected_edges[s].size());
    std::set<std::pair<uint32_t, uint32_t>> shared;
    for (uint32_t i = so.first_shared; i < so.first_shared + so.shared_count; ++i) {
      const geom::SharedEdge& se = split.shared_edges[i];
      shared.insert({se.edge, se.other});
      EXPECT_NE(se.other, s);
    }
    EXPECT_EQ(shared.size(), so.shared_count);
    EXPECT_EQ(shared, expected_shared[s]);
    shared_total += so.shared_count;
  }
  EXPECT_EQ(shared_total, split.shared_edges.size());

  // The tree: leaves name each sub-object once, node bounds contain their children's.
  std::vector<int> seen(split.sub_objects.size(), 0);
  for (const geom::KdNode& node : split.nodes) {
    if (node.leaf()) {
      ASSERT_LT(node.left, split.sub_objects.size());
      ++seen[node.left];
    } else {
      for (uint32_t child : {node.left, node.right}) {
        EXPECT_TRUE(contains(node.bounds, split.nodes[child].bounds.min));
        EXPECT_TRUE(contains(node.bounds, split.nodes[child].bounds.max));
      }
    }
  }
  for (int c : seen) EXPECT_EQ(c, 1);
}

TEST(KdSplit, GridSharedEdgesAreSymmetricAndCorrect) {
  const geom::Mesh m = prep_test::grid(16);  // 512 triangles, open
  auto adj = geom::build_edge_adjacency(m, {.allow_open = true});
  ASSERT_TRUE(adj.ok()) << adj.error().to_string();
  for (auto method : {geom::KdSplitMethod::kMedian, geom::KdSplitMethod::kSah}) {
    SCOPED_TRACE(method == geom::KdSplitMethod::kMedian ? "median" : "sah");
    const auto split = geom::kd_split(m, *adj, {.max_leaf_triangles = 64, .method = method});
    EXPECT_GE(split.sub_objects.size(), 8u);
    expect_valid_split(m, *adj, split, 64);
    EXPECT_FALSE(split.shared_edges.empty());
  }
}

TEST(KdSplit, MedianSplitOfAGridCutsAlongGridLines) {
  // 8 x 8 quads split at most twice by the median of the longest axis: four 4 x 4 blocks, so
  // exactly the 2 * 8 edges crossing the two middle lines are shared, each listed twice.
  const geom::Mesh m = prep_test::grid(8);
  auto adj = geom::build_edge_adjacency(m, {.allow_open = true});
  ASSERT_TRUE(adj.ok());
  const auto split = geom::kd_split(m, *adj, {.max_leaf_triangles = 32});
  ASSERT_EQ(split.sub_objects.size(), 4u);
  EXPECT_EQ(split.shared_edges.size(), 2u * 16u);
  for (const auto& so : split.sub_objects) {
    EXPECT_EQ(so.triangle_count, 32u);
    EXPECT_DOUBLE_EQ(so.bounds.max.x - so.bounds.min.x, 4.0);
    EXPECT_DOUBLE_EQ(so.bounds.max.y - so.bounds.min.y, 4.0);
  }
  expect_valid_split(m, *adj, split, 32);
}

TEST(KdSplit, TorusBothMethodsAndLimits) {
  const geom::Mesh m = prep_test::torus(96, 40);
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok());
  for (auto method : {geom::KdSplitMethod::kMedian, geom::KdSplitMethod::kSah}) {
    const auto split = geom::kd_split(m, *adj, {.max_leaf_triangles = 500, .method = method});
    expect_valid_split(m, *adj, split, 500);
    // Median leaves of the left subtree have centroids <= the split, right ones >=.
    if (method == geom::KdSplitMethod::kMedian) {
      for (const geom::KdNode& node : split.nodes) {
        if (node.leaf()) continue;
        const auto& left = split.nodes[node.left];
        const auto& right = split.nodes[node.right];
        if (!left.leaf() || !right.leaf()) continue;
        auto centroid = [&](uint32_t f) {
          return (m.positions[m.indices[3 * f]] + m.positions[m.indices[3 * f + 1]] +
                  m.positions[m.indices[3 * f + 2]]) /
                 3.0;
        };
        const auto& lo = split.sub_objects[left.left];
        const auto& hi = split.sub_objects[right.left];
        for (uint32_t i = lo.first_triangle; i < lo.first_triangle + lo.triangle_count; ++i)
          EXPECT_LE(float(centroid(split.triangle_order[i])[node.axis]), float(node.position));
        for (uint32_t i = hi.first_triangle; i < hi.first_triangle + hi.triangle_count; ++i)
          EXPECT_GE(float(centroid(split.triangle_order[i])[node.axis]), float(node.position));
      }
    }
  }
  // max_depth caps the tree: depth 2 gives at most 4 sub-objects.
  const auto shallow = geom::kd_split(m, *adj, {.max_leaf_triangles = 10, .max_depth = 2});
  EXPECT_EQ(shallow.sub_objects.size(), 4u);
  // A small mesh is one sub-object with no shared edges.
  const auto whole = geom::kd_split(m, *adj, {.max_leaf_triangles = 1u << 20});
  ASSERT_EQ(whole.sub_objects.size(), 1u);
  EXPECT_TRUE(whole.shared_edges.empty());
  EXPECT_EQ(whole.edges.size(), adj->edges.size());
}

TEST(KdSplit, ReorderedMeshHasContiguousSubObjects) {
  const geom::Mesh m = prep_test::torus(32, 12);
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok());
  const auto split = geom::kd_split(m, *adj, {.max_leaf_triangles = 100});
  const geom::Mesh r = geom::reorder_triangles(m, split.triangle_order);
  const auto inverse = geom::inverse_permutation(split.triangle_order);
  ASSERT_EQ(r.indices.size(), m.indices.size());
  for (uint32_t f = 0; f < m.face_count(); ++f) {
    const uint32_t g = inverse[f];
    EXPECT_EQ(split.triangle_order[g], f);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(r.indices[3 * g + c], m.indices[3 * f + c]);
  }
  // The reordered mesh is still a closed manifold.
  EXPECT_TRUE(geom::build_edge_adjacency(r).ok());
}

TEST(KdSplit, SubObjectSilhouettesCoverTheWholeSilhouette) {
  // The whole object's silhouette edges are exactly the sub-object silhouette edges that are
  // not shared edges lit on both sides (those are the duplicates §3.3 avoids drawing twice).
  const geom::Mesh m = prep_test::torus(64, 24);
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok());
  const auto split =
      geom::kd_split(m, *adj, {.max_leaf_triangles = 256, .method = geom::KdSplitMethod::kSah});
  const glm::dvec4 light(2.0, -1.0, 3.0, 1.0);
  const auto whole = geom::find_silhouette(m, *adj, light);
  const auto flags = geom::classify_faces(m, light);
  std::multiset<uint32_t> from_parts;
  for (uint32_t s = 0; s < split.sub_objects.size(); ++s)
    for (const auto& e : geom::find_sub_object_silhouette(*adj, split, s, flags).edges)
      from_parts.insert(e.edge);
  std::set<uint32_t> expected;
  for (const auto& e : whole.edges) expected.insert(e.edge);
  std::set<uint32_t> got;
  for (uint32_t e : from_parts) {
    const auto& edge = adj->edges[e];
    const bool both_lit = flags[edge.face0] && flags[edge.face1];
    if (both_lit) {
      EXPECT_EQ(from_parts.count(e), 2u);
      EXPECT_NE(split.triangle_sub_object[edge.face0], split.triangle_sub_object[edge.face1]);
    } else {
      got.insert(e);
    }
  }
  EXPECT_EQ(got, expected);
}

}  // namespace
