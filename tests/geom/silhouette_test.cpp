// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/silhouette.hpp"

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "prep_test_meshes.hpp"

namespace {

using Segment = std::pair<glm::dvec3, glm::dvec3>;

struct Less {
  bool operator()(const glm::dvec3& a, const glm::dvec3& b) const {
    return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
  }
  bool operator()(const Segment& a, const Segment& b) const {
    if ((*this)(a.first, b.first)) return true;
    if ((*this)(b.first, a.first)) return false;
    return (*this)(a.second, b.second);
  }
};

// Directed silhouette segments by position.
std::set<Segment, Less> segments(const geom::Mesh& m, const geom::SilhouetteEdges& s) {
  std::set<Segment, Less> out;
  for (const auto& e : s.edges) out.insert({m.positions[e.v0], m.positions[e.v1]});
  return out;
}

// Every silhouette edge runs against its lit face's winding and along the unlit one's.
void expect_oriented(const geom::Mesh& m, const geom::EdgeAdjacency& adj,
                     const geom::SilhouetteEdges& s) {
  for (const auto& se : s.edges) {
    const geom::Edge& e = adj.edges[se.edge];
    const uint32_t lit_face = s.light_facing[e.face0] ? e.face0 : e.face1;
    ASSERT_NE(lit_face, geom::kNoFace);
    EXPECT_TRUE(s.light_facing[lit_face]);
    bool reversed_in_lit = false;
    for (int k = 0; k < 3; ++k)
      if (m.indices[3 * lit_face + k] == se.v1 && m.indices[3 * lit_face + (k + 1) % 3] == se.v0)
        reversed_in_lit = true;
    EXPECT_TRUE(reversed_in_lit) << "edge " << se.edge;
  }
}

TEST(Silhouette, CubePointLightAboveSeesTheTopSquare) {
  const geom::Mesh m = prep_test::cube();
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok());
  const auto s = geom::find_silhouette(m, *adj, {0.0, 5.0, 0.0, 1.0});
  // Only the +y quad (triangles 4 and 5) faces the light; the sides are back-facing.
  std::vector<uint8_t> expected_lit(12, 0);
  expected_lit[4] = expected_lit[5] = 1;
  EXPECT_EQ(s.light_facing, expected_lit);
  // The top square, clockwise seen from above (reverse of the +y face's counter-clockwise
  // 2 -> 6 -> 7 -> 3): 6 -> 2, 2 -> 3, 3 -> 7, 7 -> 6.
  const std::set<Segment, Less> expected = {
      {m.positions[6], m.positions[2]},
      {m.positions[2], m.positions[3]},
      {m.positions[3], m.positions[7]},
      {m.positions[7], m.positions[6]},
  };
  EXPECT_EQ(segments(m, s), expected);
  EXPECT_EQ(s.edges.size(), 4u);
  expect_oriented(m, *adj, s);
}

TEST(Silhouette, CubeDirectionalLightTreatsEdgeOnFacesAsBackFacing) {
  const geom::Mesh m = prep_test::cube();
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok());
  // Light from straight above: the four side faces are exactly edge-on (dot == 0).
  const auto s = geom::find_silhouette(m, *adj, {0.0, 1.0, 0.0, 0.0});
  EXPECT_EQ(std::count(s.light_facing.begin(), s.light_facing.end(), 1), 2);
  EXPECT_TRUE(s.light_facing[4] && s.light_facing[5]);
  const std::set<Segment, Less> expected = {
      {m.positions[6], m.positions[2]},
      {m.positions[2], m.positions[3]},
      {m.positions[3], m.positions[7]},
      {m.positions[7], m.positions[6]},
  };
  EXPECT_EQ(segments(m, s), expected);
  expect_oriented(m, *adj, s);
}

TEST(Silhouette, CubeCornerLightsGiveTheHexagon) {
  const geom::Mesh m = prep_test::cube();
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok());
  // Lit: +x, +y, +z. The hexagon avoids corners 7 (+,+,+) and 0 (-,-,-); it runs clockwise
  // seen from the light: 1 -> 5 -> 4 -> 6 -> 2 -> 3 -> 1 (each against its lit face).
  const std::set<Segment, Less> expected = {
      {m.positions[1], m.positions[5]}, {m.positions[5], m.positions[4]},
      {m.positions[4], m.positions[6]}, {m.positions[6], m.positions[2]},
      {m.positions[2], m.positions[3]}, {m.positions[3], m.positions[1]},
  };
  for (const glm::dvec4 light : {glm::dvec4(5, 5, 5, 1), glm::dvec4(1, 2, 3, 0)}) {
    const auto s = geom::find_silhouette(m, *adj, light);
    EXPECT_EQ(std::count(s.light_facing.begin(), s.light_facing.end(), 1), 6);
    EXPECT_EQ(segments(m, s), expected);
    expect_oriented(m, *adj, s);
  }
  // A light inside the cube sees no face from the outside: no silhouette.
  const auto inside = geom::find_silhouette(m, *adj, {0.1, 0.2, 0.3, 1.0});
  EXPECT_TRUE(inside.edges.empty());
}

TEST(Silhouette, TorusSilhouettesAreOrientedClosedLoops) {
  const geom::Mesh m = prep_test::torus(64, 32);
  auto adj = geom::build_edge_adjacency(m);
  ASSERT_TRUE(adj.ok());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int trial = 0; trial < 20; ++trial) {
    const glm::dvec4 light(u(rng), u(rng), u(rng), trial % 2 == 0 ? 1.0 : 0.0);
    const auto s = geom::find_silhouette(m, *adj, light);
    ASSERT_FALSE(s.edges.empty());
    std::map<uint32_t, int> balance;
    for (const auto& e : s.edges) {
      ++balance[e.v0];
      --balance[e.v1];
    }
    for (const auto& [v, b] : balance) EXPECT_EQ(b, 0) << "vertex " << v << " trial " << trial;
    EXPECT_TRUE(std::is_sorted(s.edges.begin(), s.edges.end(),
                               [](const auto& a, const auto& b) { return a.edge < b.edge; }));
    expect_oriented(m, *adj, s);
    // classify_faces is what find_silhouette uses.
    EXPECT_EQ(geom::classify_faces(m, light), s.light_facing);
  }
}

TEST(Silhouette, OpenEdgeWithLitFaceIsASilhouetteEdge) {
  geom::Mesh m = prep_test::tetrahedron();
  m.indices.resize(9);  // faces (0,2,1) (0,1,3) (0,3,2): open rim 1-2-3
  auto adj = geom::build_edge_adjacency(m, {.allow_open = true});
  ASSERT_TRUE(adj.ok());
  // From far below z = 0 only face 0 (normal -z) is lit: its three edges are the silhouette.
  const auto s = geom::find_silhouette(m, *adj, {0.2, 0.2, -10.0, 1.0});
  EXPECT_TRUE(s.open);
  EXPECT_EQ(s.light_facing, (std::vector<uint8_t>{1, 0, 0}));
  EXPECT_EQ(s.edges.size(), 3u);
  expect_oriented(m, *adj, s);
}

}  // namespace
