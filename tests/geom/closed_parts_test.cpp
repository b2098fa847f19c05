// SPDX-License-Identifier: GPL-3.0-or-later
// The closed parts of a mesh that is not a valid blocker: each closed and outward, the rest
// every other face.
#include "geom/closed_parts.hpp"

#include <gtest/gtest.h>

#include "geom/adjacency.hpp"
#include "geom/validate.hpp"
#include "prep_test_meshes.hpp"

namespace {

geom::Mesh moved(geom::Mesh m, glm::dvec3 by) {
  for (glm::dvec3& p : m.positions) p += by;
  return m;
}

geom::Mesh reversed(geom::Mesh m) {
  for (size_t f = 0; f < m.face_count(); ++f) std::swap(m.indices[3 * f + 1], m.indices[3 * f + 2]);
  return m;
}

// Two cubes (the second inside out), an open sheet, a sheet doubled back on itself (closed,
// no volume), and a face with a repeated vertex.
geom::Mesh assorted() {
  geom::Mesh m = prep_test::cube();
  geom::append_mesh(m, reversed(moved(prep_test::cube(), {4.0, 0.0, 0.0})));
  geom::Mesh sheet;
  sheet.positions = {{0, 3, 0}, {1, 3, 0}, {0, 3, 1}, {1, 3, 1}};
  sheet.indices = {0, 2, 1, 1, 2, 3};
  geom::append_mesh(m, sheet);
  geom::Mesh doubled;
  doubled.positions = {{0, 5, 0}, {1, 5, 0}, {0, 5, 1}};
  doubled.indices = {0, 2, 1, 0, 1, 2};
  geom::append_mesh(m, doubled);
  m.indices.insert(m.indices.end(), {0, 0, 1});
  return m;
}

TEST(ClosedParts, SplitsClosedOutwardPartsFromTheRest) {
  const geom::ClosedParts parts = geom::split_closed_parts(assorted());
  ASSERT_EQ(parts.closed.size(), 2u);
  for (const geom::Mesh& part : parts.closed) {
    EXPECT_EQ(part.face_count(), 12u);
    EXPECT_EQ(part.vertex_count(), 8u);
    const geom::ValidationReport report = geom::validate(part);
    EXPECT_TRUE(report.valid_blocker) << geom::shadow_meaning(report);  // the inside-out one turned
    EXPECT_TRUE(geom::build_edge_adjacency(part).ok());
  }
  EXPECT_EQ(parts.rest.face_count(), 4u);  // the sheet and the doubled sheet
  EXPECT_EQ(parts.rest.vertex_count(), 7u);
}

TEST(ClosedParts, KeepDecidesWhichPartsStayClosed) {
  size_t asked = 0;
  const geom::ClosedParts parts = geom::split_closed_parts(assorted(), [&](const geom::Mesh& part) {
    ++asked;
    return part.positions[0].x > 2.0;  // only the second cube
  });
  EXPECT_EQ(asked, 2u);
  ASSERT_EQ(parts.closed.size(), 1u);
  EXPECT_GT(parts.closed[0].positions[0].x, 2.0);
  EXPECT_EQ(parts.rest.face_count(), 4u + 12u);
}

TEST(ClosedParts, AnOpenOrNonManifoldPartIsRest) {
  geom::Mesh open = prep_test::cube();
  open.indices.resize(open.indices.size() - 3);  // one triangle missing
  geom::ClosedParts parts = geom::split_closed_parts(open);
  EXPECT_TRUE(parts.closed.empty());
  EXPECT_EQ(parts.rest.face_count(), 11u);

  geom::Mesh fin = prep_test::cube();
  fin.positions.push_back({0.0, 3.0, 0.0});
  fin.indices.insert(fin.indices.end(),
                     {fin.indices[0], fin.indices[1], 8});  // a third face on an edge
  parts = geom::split_closed_parts(fin);
  EXPECT_TRUE(parts.closed.empty());
  EXPECT_EQ(parts.rest.face_count(), 13u);
}

}  // namespace
