// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/shadow_volume.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "geom/kd_split.hpp"
#include "prep_test_meshes.hpp"

namespace {

std::vector<std::vector<uint32_t>> all_lists(const geom::VolumeGeometry& v) {
  return {v.side_indices, v.front_cap_indices, v.back_cap_indices};
}

// Points at infinity stand in as finite points far along their direction: from the light
// for point lights, from the cube/torus centre (origin) for the directional apex.
auto finite_from(glm::dvec4 light, double far) {
  return [light, far](const glm::vec4& p) {
    if (p.w != 0.0f) return glm::dvec3(p) / double(p.w);
    const glm::dvec3 origin = light.w != 0.0 ? glm::dvec3(light) / light.w : glm::dvec3(0.0);
    return origin + far * glm::dvec3(p);
  };
}

struct Prepared {
  geom::Mesh mesh;
  geom::EdgeAdjacency adj;
};

Prepared prepare(geom::Mesh m) {
  auto adj = geom::build_edge_adjacency(m);
  EXPECT_TRUE(adj.ok());
  return {std::move(m), std::move(*adj)};
}

TEST(ShadowVolume, CubePointLightVolumeIsClosedAndOutward) {
  const Prepared p = prepare(prep_test::cube());
  const glm::dvec4 light(0.0, 5.0, 0.0, 1.0);
  const auto s = geom::find_silhouette(p.mesh, p.adj, light);
  const auto v = geom::build_shadow_volume(p.mesh, p.adj, s, light);
  EXPECT_EQ(v.positions.size(), 16u);
  EXPECT_EQ(v.side_indices.size(), 4u * 6u);
  EXPECT_EQ(v.front_cap_indices.size(), 2u * 3u);
  EXPECT_EQ(v.back_cap_indices.size(), 10u * 3u);
  for (size_t i = 8; i < 16; ++i) {
    EXPECT_EQ(v.positions[i].w, 0.0f);
    EXPECT_EQ(glm::dvec3(v.positions[i]), p.mesh.positions[i - 8] - glm::dvec3(light));
  }
  EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
  // With infinity stood in by distance 1000 from the light, the volume is the frustum from
  // the top square (side 2 at y = 1) to the far square: volume > 0 means outward.
  const double vol =
      prep_test::signed_volume(v.positions, all_lists(v), finite_from(light, 1000.0));
  EXPECT_GT(vol, 0.0);
}

TEST(ShadowVolume, DirectionalVolumeUsesOneApex) {
  const Prepared p = prepare(prep_test::cube());
  const glm::dvec4 light(1.0, 2.0, 3.0, 0.0);
  const auto s = geom::find_silhouette(p.mesh, p.adj, light);
  const auto v = geom::build_shadow_volume(p.mesh, p.adj, s, light);
  ASSERT_EQ(v.positions.size(), 9u);
  EXPECT_EQ(v.positions[8], glm::vec4(-1.0f, -2.0f, -3.0f, 0.0f));
  EXPECT_EQ(v.side_indices.size(), 6u * 3u);
  EXPECT_TRUE(v.back_cap_indices.empty());
  EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
  EXPECT_GT(prep_test::signed_volume(v.positions, all_lists(v), finite_from(light, 100.0)), 0.0);
}

TEST(ShadowVolume, DroppingACapOrFlippingASideIsDetected) {
  // The closure check itself must be able to fail.
  const Prepared p = prepare(prep_test::cube());
  const glm::dvec4 light(0.0, 5.0, 0.0, 1.0);
  const auto s = geom::find_silhouette(p.mesh, p.adj, light);
  auto v = geom::build_shadow_volume(p.mesh, p.adj, s, light);
  auto no_back = v;
  no_back.back_cap_indices.resize(no_back.back_cap_indices.size() - 3);
  EXPECT_NE(prep_test::unmatched_directed_edges(no_back.positions, all_lists(no_back)), 0u);
  std::swap(v.side_indices[1], v.side_indices[2]);
  EXPECT_NE(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
}

TEST(ShadowVolume, TorusRandomLightsClosedAndOutward) {
  const Prepared p = prepare(prep_test::torus(48, 20));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 12; ++trial) {
    glm::dvec4 light(u(rng), u(rng), u(rng), trial % 3 == 0 ? 0.0 : 1.0);
    if (light.w == 1.0 && glm::length(glm::dvec3(light)) < 2.0)
      light *= glm::dvec4(glm::dvec3(2.0), 1.0);
    const auto s = geom::find_silhouette(p.mesh, p.adj, light);
    const auto v = geom::build_shadow_volume(p.mesh, p.adj, s, light);
    EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u) << trial;
    EXPECT_GT(prep_test::signed_volume(v.positions, all_lists(v), finite_from(light, 1e4)), 0.0)
        << trial;
  }
}

TEST(ShadowVolume, ClampedCubeVolumeMatchesTheFrustumVolume) {
  const Prepared p = prepare(prep_test::cube());
  const glm::dvec4 light(0.0, 5.0, 0.0, 1.0);
  const auto s = geom::find_silhouette(p.mesh, p.adj, light);
  // Depth along -y from the light: z = 5 - y; the cube spans z in [4, 6].
  const geom::LightDepth depth = geom::light_depth(light, {0.0, -1.0, 0.0});
  EXPECT_DOUBLE_EQ(depth.z({0.0, 1.0, 0.0}), 4.0);
  auto finite = [](const glm::vec4& q) { return glm::dvec3(q); };

  // Interval holding the caster: near cap is the cube's top (side 2 at z = 4), far cap the
  // square of side 5 at z = 10; frustum volume h/3 (A1 + A2 + sqrt(A1 A2)) = 2 (4 + 25 + 10).
  auto v = geom::build_clamped_shadow_volume(p.mesh, p.adj, s, light, depth, 3.0, 10.0);
  EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
  EXPECT_NEAR(prep_test::signed_volume(v.positions, all_lists(v), finite), 78.0, 1e-3);
  EXPECT_EQ(v.positions[8 + 7], glm::vec4(2.5f, -5.0f, 2.5f, 1.0f));  // far image of (1,1,1)

  // An interval beyond the caster: side 4 at z = 8 to side 5 at z = 10: 2/3 (16 + 25 + 20).
  v = geom::build_clamped_shadow_volume(p.mesh, p.adj, s, light, depth, 8.0, 10.0);
  EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
  EXPECT_NEAR(prep_test::signed_volume(v.positions, all_lists(v), finite), 122.0 / 3.0, 1e-3);
  EXPECT_EQ(v.positions[7], glm::vec4(2.0f, -3.0f, 2.0f, 1.0f));  // near image of (1,1,1)

  // Directional light from +y, depth z = -y: a 2 x 2 prism from y = 1 down to y = -3.
  const glm::dvec4 sun(0.0, 1.0, 0.0, 0.0);
  const auto ss = geom::find_silhouette(p.mesh, p.adj, sun);
  const geom::LightDepth sun_depth = geom::light_depth(sun, glm::dvec3(0.0));
  v = geom::build_clamped_shadow_volume(p.mesh, p.adj, ss, sun, sun_depth, -2.0, 3.0);
  EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
  EXPECT_NEAR(prep_test::signed_volume(v.positions, all_lists(v), finite), 16.0, 1e-4);
}

TEST(ShadowVolume, ClampedTorusVolumesClosedAndOutward) {
  const Prepared p = prepare(prep_test::torus(40, 16));
  const glm::dvec4 light(0.5, -0.3, 4.0, 1.0);
  const auto s = geom::find_silhouette(p.mesh, p.adj, light);
  const geom::LightDepth depth = geom::light_depth(light, {0.0, 0.0, -1.0});
  auto finite = [](const glm::vec4& q) { return glm::dvec3(q); };
  for (auto [z0, z1] : {std::pair{3.0, 9.0}, std::pair{5.0, 6.0}}) {
    const auto v = geom::build_clamped_shadow_volume(p.mesh, p.adj, s, light, depth, z0, z1);
    EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
    EXPECT_GT(prep_test::signed_volume(v.positions, all_lists(v), finite), 0.0);
  }
}

TEST(ShadowVolume, SubObjectVolumesAreClosed) {
  const Prepared p = prepare(prep_test::torus(64, 24));
  const auto split = geom::kd_split(p.mesh, p.adj, {.max_leaf_triangles = 300});
  ASSERT_GT(split.sub_objects.size(), 4u);
  const glm::dvec4 light(3.0, 1.0, 2.5, 1.0);
  const auto flags = geom::classify_faces(p.mesh, light);
  const geom::LightDepth depth = geom::light_depth(light, -glm::dvec3(light));
  size_t lit_sub_objects = 0;
  for (uint32_t so = 0; so < split.sub_objects.size(); ++so) {
    const auto s = geom::find_sub_object_silhouette(p.adj, split, so, flags);
    const auto v = geom::build_shadow_volume(p.mesh, p.adj, s, light);
    if (!v.front_cap_indices.empty()) ++lit_sub_objects;
    EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u) << so;
    const auto c = geom::build_clamped_shadow_volume(p.mesh, p.adj, s, light, depth, 0.5, 40.0);
    EXPECT_EQ(prep_test::unmatched_directed_edges(c.positions, all_lists(c)), 0u) << so;
  }
  EXPECT_GT(lit_sub_objects, 0u);
}

// A box of receivers [-10, 10] x [-4, 4] x [-10, 10] around the unit cube [-1, 1]^3.
geom::Bounds receiver_box() {
  geom::Bounds box;
  box.extend({-10.0, -4.0, -10.0});
  box.extend({10.0, 4.0, 10.0});
  return box;
}

geom::Bounds unit_cube_box() {
  geom::Bounds box;
  box.extend({-1.0, -1.0, -1.0});
  box.extend({1.0, 1.0, 1.0});
  return box;
}

TEST(ShadowVolume, EndPlaneLiesBeyondEveryReceiver) {
  // Point light above the cube: depth along -y from the light at y = 5, the receivers reach
  // y = -4 (depth 9), so the end is just past 9.
  const auto end = geom::volume_end(unit_cube_box(), receiver_box(), {0.0, 5.0, 0.0, 1.0});
  ASSERT_TRUE(end.has_value());
  EXPECT_GT(end->far, 9.0);
  EXPECT_LT(end->far, 9.1);
  for (double x : {-10.0, 10.0}) {
    for (double z : {-10.0, 10.0}) EXPECT_LT(end->depth.z({x, -4.0, z}), end->far);
  }
  // A directional light always has an end: the receivers' largest depth along its rays.
  const auto sun = geom::volume_end(unit_cube_box(), receiver_box(), {0.0, 1.0, 0.0, 0.0});
  ASSERT_TRUE(sun.has_value());
  EXPECT_GT(sun->far, sun->depth.z({0.0, -4.0, 0.0}));
  // A light inside the caster, or beside it so that the caster spans more than 75 degrees
  // of the light's view around the axis, keeps the volume infinite.
  EXPECT_FALSE(geom::volume_end(unit_cube_box(), receiver_box(), {0.0, 0.5, 0.0, 1.0}));
  EXPECT_FALSE(geom::volume_end(unit_cube_box(), receiver_box(), {0.0, 1.2, 0.0, 1.0}));
}

// The end plane need only pass the receivers the volume can reach: those within the planes
// through the light that hold the caster. A cube off to the side of a point light over a wide
// floor box ends just under the floor's part below it, not past the box's far corners; every
// point of the volume inside the box lies before the plane; a directional light likewise.
TEST(ShadowVolume, EndPlanePassesOnlyTheReceiversTheVolumeReaches) {
  geom::Bounds caster;
  caster.extend({3.0, -1.0, -1.0});
  caster.extend({5.0, 1.0, 1.0});
  geom::Bounds receivers;
  receivers.extend({-40.0, -4.0, -40.0});
  receivers.extend({40.0, 1.0, 40.0});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const glm::dvec4 light : {glm::dvec4(0.0, 5.0, 0.0, 1.0), glm::dvec4(0.3, 1.0, 0.2, 0.0)}) {
    SCOPED_TRACE(light.w);
    const auto end = geom::volume_end(caster, receivers, light);
    ASSERT_TRUE(end.has_value());
    double box_largest = 0.0;
    for (double x : {-40.0, 40.0}) {
      for (double y : {-4.0, 1.0}) {
        for (double z : {-40.0, 40.0}) {
          box_largest = std::max(box_largest, end->depth.z({x, y, z}));
        }
      }
    }
    EXPECT_LT(end->far, 0.5 * box_largest);
    // Rays from the light through points of the caster's box, followed to the floor's bottom.
    for (int i = 0; i < 2000; ++i) {
      const glm::dvec3 c =
          caster.min + (caster.max - caster.min) * glm::dvec3(unit(rng), unit(rng), unit(rng));
      const glm::dvec3 d = light.w == 0.0 ? -glm::dvec3(light) : c - glm::dvec3(light);
      const double t_floor = (-4.0 - c.y) / d.y;
      ASSERT_GT(t_floor, 0.0);
      const glm::dvec3 p = c + d * (t_floor * unit(rng));
      EXPECT_LT(end->depth.z(p), end->far) << i;
    }
  }
}

TEST(ShadowVolume, BoundedCubeVolumeIsTheFrustumToTheEndPlane) {
  const Prepared p = prepare(prep_test::cube());
  const glm::dvec4 light(0.0, 5.0, 0.0, 1.0);
  const auto end = geom::volume_end(unit_cube_box(), receiver_box(), light);
  ASSERT_TRUE(end.has_value());
  const auto s = geom::find_silhouette(p.mesh, p.adj, light);
  const auto v = geom::build_shadow_volume(p.mesh, p.adj, s, light, end);
  // The infinite layout with the far copies on the end plane (w = 1): same triangles.
  const auto infinite = geom::build_shadow_volume(p.mesh, p.adj, s, light);
  EXPECT_EQ(v.side_indices, infinite.side_indices);
  EXPECT_EQ(v.front_cap_indices, infinite.front_cap_indices);
  EXPECT_EQ(v.back_cap_indices, infinite.back_cap_indices);
  ASSERT_EQ(v.positions.size(), 16u);
  for (size_t i = 8; i < 16; ++i) {
    EXPECT_EQ(v.positions[i].w, 1.0f);
    EXPECT_NEAR(end->depth.z(glm::dvec3(v.positions[i])), end->far, 1e-5);
  }
  EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
  // The frustum from the top square (side 2 at depth 4) to the far square (side 2 F / 4 at
  // depth F): h/3 (A1 + A2 + sqrt(A1 A2)). The back cap, the unlit faces projected onto the
  // end plane, covers the far square once net.
  auto finite = [](const glm::vec4& q) { return glm::dvec3(q); };
  const double f = end->far, a1 = 4.0, a2 = (f / 2.0) * (f / 2.0);
  const double frustum = (f - 4.0) / 3.0 * (a1 + a2 + std::sqrt(a1 * a2));
  EXPECT_NEAR(prep_test::signed_volume(v.positions, all_lists(v), finite), frustum, 1e-2);
}

TEST(ShadowVolume, BoundedDirectionalVolumeHasAFarCopyInsteadOfTheApex) {
  const Prepared p = prepare(prep_test::cube());
  const glm::dvec4 sun(0.0, 1.0, 0.0, 0.0);
  const auto end = geom::volume_end(unit_cube_box(), receiver_box(), sun);
  ASSERT_TRUE(end.has_value());
  const auto s = geom::find_silhouette(p.mesh, p.adj, sun);
  const auto v = geom::build_shadow_volume(p.mesh, p.adj, s, sun, end);
  ASSERT_EQ(v.positions.size(), 16u);
  EXPECT_EQ(v.side_indices.size(), 4u * 6u);
  EXPECT_FALSE(v.back_cap_indices.empty());
  EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u);
  // A 2 x 2 prism from the cube's top (y = 1) down to the end plane just below y = -4.
  auto finite = [](const glm::vec4& q) { return glm::dvec3(q); };
  const double bottom = v.positions[8].y;
  EXPECT_LT(bottom, -4.0);
  EXPECT_GT(bottom, -4.1);
  EXPECT_NEAR(prep_test::signed_volume(v.positions, all_lists(v), finite), 4.0 * (1.0 - bottom),
              1e-3);
}

TEST(ShadowVolume, BoundedTorusVolumesClosedAndOutward) {
  const Prepared p = prepare(prep_test::torus(48, 20));
  const geom::Bounds caster = geom::compute_bounds(p.mesh);
  geom::Bounds receivers = receiver_box();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  int bounded = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const glm::dvec4 light(u(rng), u(rng), u(rng), trial % 3 == 0 ? 0.0 : 1.0);
    const auto end = geom::volume_end(caster, receivers, light);
    if (!end) continue;
    ++bounded;
    const auto s = geom::find_silhouette(p.mesh, p.adj, light);
    const auto v = geom::build_shadow_volume(p.mesh, p.adj, s, light, end);
    auto finite = [](const glm::vec4& q) { return glm::dvec3(q); };
    EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u) << trial;
    EXPECT_GT(prep_test::signed_volume(v.positions, all_lists(v), finite), 0.0) << trial;
  }
  EXPECT_GE(bounded, 6);
}

}  // namespace
