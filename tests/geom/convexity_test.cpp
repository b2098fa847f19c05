// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/convexity.hpp"

#include <gtest/gtest.h>

#include "prep_test_meshes.hpp"

namespace {

geom::EdgeAdjacency adjacency_of(const geom::Mesh& mesh) {
  auto adjacency = geom::build_edge_adjacency(mesh);
  EXPECT_TRUE(adjacency.ok());
  return adjacency.ok() ? std::move(adjacency.value()) : geom::EdgeAdjacency{};
}

geom::Mesh moved(geom::Mesh mesh, const glm::dvec3& offset) {
  for (glm::dvec3& p : mesh.positions) p += offset;
  return mesh;
}

geom::Mesh two_pieces(const geom::Mesh& a, const geom::Mesh& b) {
  geom::Mesh out = a;
  const uint32_t base = static_cast<uint32_t>(out.positions.size());
  out.positions.insert(out.positions.end(), b.positions.begin(), b.positions.end());
  for (uint32_t i : b.indices) out.indices.push_back(base + i);
  return out;
}

TEST(Convexity, BoxAndTetrahedronAreConvex) {
  const geom::Mesh cube = prep_test::cube();  // coplanar triangle pairs on every side
  EXPECT_TRUE(geom::is_convex(cube, adjacency_of(cube)));
  const geom::Mesh tetrahedron = prep_test::tetrahedron();
  EXPECT_TRUE(geom::is_convex(tetrahedron, adjacency_of(tetrahedron)));
}

TEST(Convexity, TorusTwoPiecesAndInsideOutAreNot) {
  const geom::Mesh torus = prep_test::torus(16, 8);
  EXPECT_FALSE(geom::is_convex(torus, adjacency_of(torus)));
  // Each piece is convex, their union is not: one may shadow the other.
  const geom::Mesh pair = two_pieces(prep_test::cube(), moved(prep_test::cube(), {3.0, 0.0, 0.0}));
  EXPECT_FALSE(geom::is_convex(pair, adjacency_of(pair)));
  geom::Mesh inside_out = prep_test::cube();
  for (size_t f = 0; f < inside_out.face_count(); ++f)
    std::swap(inside_out.indices[3 * f + 1], inside_out.indices[3 * f + 2]);
  EXPECT_FALSE(geom::is_convex(inside_out, adjacency_of(inside_out)));
}

TEST(Convexity, ADentedBoxIsNot) {
  // Push one corner of the cube inwards past its neighbours' planes: a concave edge.
  geom::Mesh dented = prep_test::cube();
  dented.positions[7] = {0.2, 0.2, 0.2};
  EXPECT_FALSE(geom::is_convex(dented, adjacency_of(dented)));
}

}  // namespace
