// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/adjacency.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "prep_test_meshes.hpp"

namespace {

using geom::Edge;
using geom::kNoFace;

bool face_has_directed(const geom::Mesh& m, uint32_t f, uint32_t a, uint32_t b) {
  for (int k = 0; k < 3; ++k)
    if (m.indices[3 * f + k] == a && m.indices[3 * f + (k + 1) % 3] == b) return true;
  return false;
}

// The invariants every adjacency must satisfy, whatever the mesh.
void expect_consistent(const geom::Mesh& m, const geom::EdgeAdjacency& adj) {
  ASSERT_EQ(adj.face_edges.size(), m.indices.size());
  for (uint32_t e = 0; e < adj.edges.size(); ++e) {
    const Edge& edge = adj.edges[e];
    EXPECT_TRUE(face_has_directed(m, edge.face0, edge.v0, edge.v1)) << "edge " << e;
    if (edge.face1 != kNoFace) {
      EXPECT_TRUE(face_has_directed(m, edge.face1, edge.v1, edge.v0)) << "edge " << e;
    }
  }
  for (uint32_t h = 0; h < m.indices.size(); ++h) {
    const uint32_t a = m.indices[h], b = m.indices[h % 3 == 2 ? h - 2 : h + 1];
    const Edge& edge = adj.edges[adj.face_edges[h]];
    EXPECT_TRUE((edge.v0 == a && edge.v1 == b) || (edge.v0 == b && edge.v1 == a))
        << "half-edge " << h;
    EXPECT_TRUE(edge.face0 == h / 3 || edge.face1 == h / 3) << "half-edge " << h;
  }
}

TEST(Adjacency, TetrahedronExactArray) {
  const geom::Mesh m = prep_test::tetrahedron();
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok()) << adj.error().to_string();
  // Worked out by hand from the faces (0,2,1) (0,1,3) (0,3,2) (1,2,3): edges by (min, max),
  // face0 = the face with the lower half-edge, (v0, v1) in face0's winding.
  const std::vector<Edge> expected = {
      {1, 0, 0, 1}, {0, 2, 0, 2}, {3, 0, 1, 2}, {2, 1, 0, 3}, {1, 3, 1, 3}, {3, 2, 2, 3},
  };
  ASSERT_EQ(adj->edges.size(), expected.size());
  for (size_t e = 0; e < expected.size(); ++e) {
    EXPECT_EQ(adj->edges[e].v0, expected[e].v0) << e;
    EXPECT_EQ(adj->edges[e].v1, expected[e].v1) << e;
    EXPECT_EQ(adj->edges[e].face0, expected[e].face0) << e;
    EXPECT_EQ(adj->edges[e].face1, expected[e].face1) << e;
  }
  EXPECT_EQ(adj->face_edges, (std::vector<uint32_t>{1, 3, 0, 0, 4, 2, 2, 5, 1, 3, 5, 4}));
  EXPECT_TRUE(adj->closed());
  expect_consistent(m, *adj);
}

TEST(Adjacency, OpenTetrahedronNamesTheOpenEdge) {
  geom::Mesh m = prep_test::tetrahedron();
  m.indices.resize(9);  // drop face (1,2,3): edges (1,2), (1,3), (2,3) are open
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_FALSE(adj.ok());
  EXPECT_EQ(adj.error().code, geom::ErrorCode::kInvalidMesh);
  // The first by face: face 0's half-edge 2 -> 1.
  EXPECT_NE(adj.error().location.find("edge (2, 1)"), std::string::npos) << adj.error().to_string();
  EXPECT_NE(adj.error().location.find("(0, 1, 0)-(1, 0, 0)"), std::string::npos)
      << adj.error().to_string();
  EXPECT_NE(adj.error().message.find("open edge"), std::string::npos) << adj.error().to_string();
  EXPECT_NE(adj.error().message.find("face 0"), std::string::npos) << adj.error().to_string();
  EXPECT_NE(adj.error().message.find("2 more"), std::string::npos) << adj.error().to_string();
  EXPECT_EQ(adj.error().file, "tetrahedron");
}

TEST(Adjacency, OpenEdgeIsReportedNotPairedWhenAllowed) {
  geom::Mesh m = prep_test::tetrahedron();
  m.indices.resize(9);
  auto adj = geom::build_edge_adjacency(m, {.allow_open = true});
  ASSERT_TRUE(adj.ok()) << adj.error().to_string();
  EXPECT_EQ(adj->edges.size(), 6u);
  ASSERT_EQ(adj->open_edges.size(), 3u);
  EXPECT_FALSE(adj->closed());
  for (uint32_t e : adj->open_edges) {
    EXPECT_EQ(adj->edges[e].face1, kNoFace);
    EXPECT_NE(adj->edges[e].v0, 0u);  // the open edges avoid vertex 0
    EXPECT_NE(adj->edges[e].v1, 0u);
  }
  expect_consistent(m, *adj);
}

TEST(Adjacency, TwoTetrahedraSharingAnEdgeAreNonManifold) {
  geom::Mesh m = prep_test::tetrahedron();
  // A copy rotated 180 degrees about the x axis keeps vertices 0 and 1 (the shared edge).
  m.positions.push_back({0, -1, 0});  // 4 = image of 2
  m.positions.push_back({0, 0, -1});  // 5 = image of 3
  const std::vector<uint32_t> copy = {0, 4, 1, 0, 1, 5, 0, 5, 4, 1, 4, 5};
  m.indices.insert(m.indices.end(), copy.begin(), copy.end());
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_FALSE(adj.ok());
  EXPECT_EQ(adj.error().code, geom::ErrorCode::kInvalidMesh);
  EXPECT_NE(adj.error().message.find("non-manifold edge: used by 4 faces"), std::string::npos)
      << adj.error().to_string();
  EXPECT_NE(adj.error().location.find("edge (1, 0)"), std::string::npos) << adj.error().to_string();
  // Tolerating open edges does not tolerate non-manifold ones.
  EXPECT_FALSE(geom::build_edge_adjacency(m, {.allow_open = true}).ok());
}

TEST(Adjacency, TwoTetrahedraSharingAVertexAreAccepted) {
  geom::Mesh m = prep_test::tetrahedron();
  m.positions.push_back({-1, 0, 0});
  m.positions.push_back({0, -1, 0});
  m.positions.push_back({0, 0, -1});
  // Point reflection through vertex 0 (1 -> 4, 2 -> 5, 3 -> 6) mirrors, so faces reverse.
  const std::vector<uint32_t> reversed = {0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5};
  m.indices.insert(m.indices.end(), reversed.begin(), reversed.end());
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok()) << adj.error().to_string();
  EXPECT_EQ(adj->edges.size(), 12u);
  expect_consistent(m, *adj);
}

TEST(Adjacency, FlippedFaceIsInconsistentOrientation) {
  geom::Mesh m = prep_test::tetrahedron();
  std::swap(m.indices[10], m.indices[11]);  // face 3 becomes (1, 3, 2)
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_FALSE(adj.ok());
  EXPECT_NE(adj.error().message.find("inconsistent orientation"), std::string::npos)
      << adj.error().to_string();
  EXPECT_NE(adj.error().message.find("faces 0 and 3"), std::string::npos)
      << adj.error().to_string();
}

TEST(Adjacency, DegenerateFaceAndBadInput) {
  geom::Mesh m = prep_test::tetrahedron();
  m.indices.insert(m.indices.end(), {1, 1, 2});
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_FALSE(adj.ok());
  EXPECT_NE(adj.error().message.find("degenerate face 4"), std::string::npos)
      << adj.error().to_string();
  EXPECT_NE(adj.error().location.find("face 4 at (1, 0, 0)"), std::string::npos)
      << adj.error().to_string();

  geom::Mesh empty;
  EXPECT_EQ(geom::build_edge_adjacency(empty).error().code, geom::ErrorCode::kEmpty);

  geom::Mesh bad = prep_test::tetrahedron();
  bad.indices[4] = 9;
  auto r = geom::build_edge_adjacency(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, geom::ErrorCode::kRange);
  EXPECT_EQ(r.error().location, "face 1");
}

TEST(Adjacency, TorusIsClosedWithEulerCharacteristicZero) {
  const geom::Mesh m = prep_test::torus(40, 24);
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok()) << adj.error().to_string();
  EXPECT_EQ(adj->edges.size(), m.face_count() * 3 / 2);
  EXPECT_EQ(long(m.vertex_count()) - long(adj->edges.size()) + long(m.face_count()), 0);
  expect_consistent(m, *adj);
  // Sorted by (min, max) and no duplicates.
  for (size_t e = 1; e < adj->edges.size(); ++e) {
    const Edge& a = adj->edges[e - 1];
    const Edge& b = adj->edges[e];
    EXPECT_LT(std::make_pair(std::min(a.v0, a.v1), std::max(a.v0, a.v1)),
              std::make_pair(std::min(b.v0, b.v1), std::max(b.v0, b.v1)));
  }
}

TEST(Adjacency, ShuffledTorusStaysConsistentAndRemovingAFaceOpensThreeEdges) {
  geom::Mesh m = prep_test::torus(17, 9);
  std::mt19937 rng(7);
  std::vector<uint32_t> perm(m.vertex_count());
  std::iota(perm.begin(), perm.end(), 0u);
  std::shuffle(perm.begin(), perm.end(), rng);
  for (uint32_t& i : m.indices) i = perm[i];
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok()) << adj.error().to_string();
  expect_consistent(m, *adj);

  m.indices.erase(m.indices.begin() + 30, m.indices.begin() + 33);  // face 10
  auto open = geom::build_edge_adjacency(m, {.allow_open = true});
  ASSERT_TRUE(open.ok());
  EXPECT_EQ(open->open_edges.size(), 3u);
  expect_consistent(m, *open);
  auto strict = geom::build_edge_adjacency(m);
  ASSERT_FALSE(strict.ok());
  EXPECT_NE(strict.error().message.find("2 more problem edges"), std::string::npos)
      << strict.error().to_string();
}

}  // namespace

namespace {

// Two cones sharing a rim of n vertices: the apexes have valence n, so their buckets take
// the large-bucket path (more than 64 entries).
TEST(Adjacency, HighValenceBipyramid) {
  const uint32_t n = 300;
  geom::Mesh m;
  m.positions.push_back({0, 0, 1});   // 0: top
  m.positions.push_back({0, 0, -1});  // 1: bottom
  for (uint32_t i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * i / n;
    m.positions.push_back({std::cos(a), std::sin(a), 0.0});
  }
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t r0 = 2 + i, r1 = 2 + (i + 1) % n;
    m.indices.insert(m.indices.end(), {0, r0, r1, 1, r1, r0});
  }
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok()) << adj.error().to_string();
  EXPECT_EQ(adj->edges.size(), 3u * n);
  expect_consistent(m, *adj);
  // Flip one bottom face: the error names it against its neighbour.
  std::swap(m.indices[6 * 7 + 4], m.indices[6 * 7 + 5]);
  auto bad = geom::build_edge_adjacency(m);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("inconsistent orientation"), std::string::npos)
      << bad.error().to_string();
}

}  // namespace
