// SPDX-License-Identifier: GPL-3.0-or-later
// Triangle-soup shadow volumes: closed as a multiset of triangles, and their winding number
// at a point is the number of triangles between the point and the light.
#include "geom/soup_volume.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "geom/winding_number.hpp"
#include "prep_test_meshes.hpp"

namespace {

std::vector<std::vector<uint32_t>> all_lists(const geom::VolumeGeometry& v) {
  return {v.side_indices, v.front_cap_indices, v.back_cap_indices};
}

// A cube that is every kind of broken: the +x quad missing (open), the -x quad flipped
// (inconsistent), a fin on the top front edge (non-manifold), a loose triangle above it and
// a duplicated -z triangle.
geom::Mesh broken_cube() {
  geom::Mesh m = prep_test::cube();
  m.indices.erase(m.indices.begin(), m.indices.begin() + 6);  // +x
  std::swap(m.indices[1], m.indices[2]);                      // -x, first half
  std::swap(m.indices[4], m.indices[5]);                      // -x, second half
  const uint32_t fin = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back({0.0, 2.0, 1.5});
  m.indices.insert(m.indices.end(), {6, 7, fin});  // the edge (6, 7) gets a third face
  const uint32_t loose = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back({-0.5, 1.6, -0.5});
  m.positions.push_back({0.5, 1.6, -0.5});
  m.positions.push_back({0.0, 1.6, 0.5});
  m.indices.insert(m.indices.end(), {loose, loose + 2, loose + 1});  // facing down
  m.indices.insert(m.indices.end(), {0, 2, 3});                      // -z, doubled
  return m;
}

// The triangles that segment p -> light crosses (Möller-Trumbore; a directional light is
// the ray toward it), edge-on ones excepted.
int crossings(const geom::Mesh& mesh, const glm::dvec3& p, glm::dvec4 light) {
  const glm::dvec3 d = light.w == 0.0 ? glm::dvec3(light) : glm::dvec3(light) - p;
  const double t_max = light.w == 0.0 ? INFINITY : 1.0;
  int count = 0;
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const glm::dvec3& a = mesh.positions[mesh.indices[3 * f]];
    const glm::dvec3 e1 = mesh.positions[mesh.indices[3 * f + 1]] - a;
    const glm::dvec3 e2 = mesh.positions[mesh.indices[3 * f + 2]] - a;
    const glm::dvec3 h = glm::cross(d, e2);
    const double det = glm::dot(e1, h);
    if (std::abs(det) < 1e-12) continue;
    const glm::dvec3 s = p - a;
    const double u = glm::dot(s, h) / det;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(d, q) / det;
    const double t = glm::dot(e2, q) / det;
    if (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0 && t < t_max) ++count;
  }
  return count;
}

// The volume as a finite mesh: points at infinity stood in far along their direction.
geom::Mesh finite_volume(const geom::VolumeGeometry& v, glm::dvec4 light, double far) {
  geom::Mesh out;
  for (const glm::vec4& q : v.positions) {
    const glm::dvec3 origin = light.w != 0.0 ? glm::dvec3(light) : glm::dvec3(0.0);
    out.positions.push_back(q.w != 0.0f ? glm::dvec3(q) : origin + far * glm::dvec3(q));
  }
  for (const auto& list : all_lists(v))
    out.indices.insert(out.indices.end(), list.begin(), list.end());
  return out;
}

void expect_counts_crossings(const geom::Mesh& soup, glm::dvec4 light, unsigned seed) {
  const geom::SoupEdges edges = geom::build_soup_edges(soup);
  const geom::VolumeGeometry v = geom::build_soup_shadow_volume(soup, edges, light);
  EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
  const geom::Mesh finite = finite_volume(v, light, 1e5);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  int checked = 0, shadowed = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const glm::dvec3 p(u(rng), u(rng), u(rng));
    const double w = geom::winding_number(finite, p);
    if (std::abs(w - std::round(w)) > 0.05) continue;  // on or near a face: unstable
    const int expected = crossings(soup, p, light);
    EXPECT_EQ(static_cast<int>(std::lround(w)), expected)
        << "at " << p.x << ", " << p.y << ", " << p.z;
    ++checked;
    shadowed += expected > 0;
  }
  EXPECT_GT(checked, 300);
  EXPECT_GT(shadowed, 20);  // the check saw shadow, not only light
}

TEST(SoupVolume, EdgesListEveryUseOnce) {
  const geom::Mesh m = broken_cube();
  const geom::SoupEdges edges = geom::build_soup_edges(m);
  EXPECT_EQ(edges.uses.size(), m.indices.size());
  EXPECT_EQ(edges.first.size(), edges.edge_count() + 1);
  size_t three_faces = 0;
  for (size_t e = 0; e < edges.edge_count(); ++e) {
    EXPECT_LT(edges.v0[e], edges.v1[e]);
    three_faces += edges.first[e + 1] - edges.first[e] >= 3 ? 1 : 0;
  }
  EXPECT_GE(three_faces, 2u);  // the fin's edge and the doubled triangle's
}

TEST(SoupVolume, TurnsFacesToTheLight) {
  const geom::Mesh cube = prep_test::cube();
  const std::vector<int8_t> turn = geom::turn_faces_to_light(cube, {0.0, 5.0, 0.0, 1.0});
  int up = 0, away = 0, edge_on = 0;
  for (int8_t t : turn) (t > 0 ? up : (t < 0 ? away : edge_on))++;
  // From above the cube: the top's two triangles face the light, the bottom's face away,
  // and the sides lean away from a light above their top edges.
  EXPECT_EQ(up, 2);
  EXPECT_EQ(away, 10);
  EXPECT_EQ(edge_on, 0);
  const std::vector<int8_t> sun = geom::turn_faces_to_light(cube, {0.0, 1.0, 0.0, 0.0});
  EXPECT_EQ(std::count(sun.begin(), sun.end(), 0), 8);  // the sides are edge-on to the sun
}

TEST(SoupVolume, ClosedMeshSidesDoubleOnTheSilhouette) {
  // A closed cube as a soup: its silhouette runs against both turned faces (multiplicity
  // 2), the edges between two lit or two unlit faces cancel.
  const geom::Mesh cube = prep_test::cube();
  const glm::dvec4 light(0.3, 5.0, 0.2, 1.0);
  const geom::VolumeGeometry v =
      geom::build_soup_shadow_volume(cube, geom::build_soup_edges(cube), light);
  EXPECT_EQ(v.front_cap_indices.size(), 12u * 3u);
  EXPECT_EQ(v.back_cap_indices.size(), 12u * 3u);
  EXPECT_EQ(v.side_indices.size(), 4u * 2u * 6u);  // 4 silhouette edges, twice, 2 triangles
  EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
}

TEST(SoupVolume, CountsTheTrianglesBetweenAPointAndAPointLight) {
  expect_counts_crossings(broken_cube(), {0.4, 6.0, 0.7, 1.0}, 1);
  expect_counts_crossings(broken_cube(), {-5.0, 1.0, 3.0, 1.0}, 2);
}

TEST(SoupVolume, CountsTheTrianglesBetweenAPointAndTheSun) {
  expect_counts_crossings(broken_cube(), {0.2, 1.0, 0.3, 0.0}, 3);
  expect_counts_crossings(broken_cube(), {-1.0, 0.5, 0.25, 0.0}, 4);
}

TEST(SoupVolume, EdgeOnAndDegenerateFacesHaveNoVolume) {
  geom::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  m.indices = {0, 1, 2, 0, 1, 3, 1, 1, 2};  // a triangle in the light's plane, a line, a repeat
  const glm::dvec4 light(0.0, 0.0, 5.0, 1.0);
  const geom::VolumeGeometry v =
      geom::build_soup_shadow_volume(m, geom::build_soup_edges(m), light);
  EXPECT_EQ(v.front_cap_indices.size(), 3u);  // the first triangle only
  EXPECT_EQ(v.side_indices.size(), 3u * 6u);
  EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
}

}  // namespace
