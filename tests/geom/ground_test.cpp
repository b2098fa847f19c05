// SPDX-License-Identifier: GPL-3.0-or-later
// The floor --ground adds: a valid blocker whose top face lies just below the scene and
// whose footprint holds the scene's, with room around it for shadows.
#include "geom/ground.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "geom/validate.hpp"
#include "test_meshes.hpp"

namespace {

geom::Scene scene_of(const geom::Mesh& mesh, const glm::dmat4& world) {
  geom::Scene scene;
  scene.meshes.push_back(mesh);
  scene.instances.push_back({.name = mesh.name, .mesh = 0, .world_from_object = world});
  return scene;
}

// The unit cube [0, 1]^3 moved and stretched into [2, 6] x [-1, 2] x [3, 4].
geom::Scene stretched_cube() {
  const glm::dmat4 world =
      glm::scale(glm::translate(glm::dmat4(1.0), {2.0, -1.0, 3.0}), glm::dvec3(4.0, 3.0, 1.0));
  return scene_of(geom::test::make_cube(), world);
}

TEST(Ground, IsAValidBlockerUnderTheScene) {
  geom::Scene scene = stretched_cube();
  const geom::Bounds before = geom::world_bounds(scene);
  const size_t index = geom::add_ground(scene);
  ASSERT_EQ(index, 1u);
  ASSERT_EQ(scene.meshes.size(), 2u);
  const geom::Instance& instance = scene.instances[index];
  EXPECT_EQ(instance.name, "ground");
  EXPECT_EQ(scene.meshes[instance.mesh].name, "ground");
  const geom::Mesh ground = geom::world_mesh(scene, instance);
  EXPECT_TRUE(geom::validate(ground).valid_blocker);

  const geom::Bounds slab = geom::compute_bounds(ground);
  const double diagonal = before.diagonal();
  // The top face lies a hair below the scene's lowest height.
  EXPECT_NEAR(slab.max.y, before.min.y - geom::kGroundGap * diagonal, 1e-12);
  EXPECT_LT(slab.max.y, before.min.y);
  EXPECT_NEAR(slab.max.y - slab.min.y, 0.01 * diagonal, 1e-12);
  // The footprint holds the scene's, centred, and reaches beyond it on every side.
  EXPECT_LT(slab.min.x, before.min.x);
  EXPECT_GT(slab.max.x, before.max.x);
  EXPECT_LT(slab.min.z, before.min.z);
  EXPECT_GT(slab.max.z, before.max.z);
  EXPECT_NEAR(slab.center().x, before.center().x, 1e-12);
  EXPECT_NEAR(slab.center().z, before.center().z, 1e-12);
  // Wide enough for the shadow of a light 45 degrees high: height 3 beyond the 4-wide scene.
  EXPECT_GE(slab.max.x - slab.min.x, std::max(4.0 + 2.0 * 3.0, diagonal));
  // The scene's world bounds now include the slab just below the old bottom.
  EXPECT_DOUBLE_EQ(geom::world_bounds(scene).min.y, slab.min.y);
}

TEST(Ground, FlatScenesGetAFloorWiderThanThemselves) {
  geom::Mesh quad;
  quad.name = "quad";
  quad.positions = {{0, 5, 0}, {10, 5, 0}, {10, 5, 2}, {0, 5, 2}};
  quad.indices = {0, 2, 1, 0, 3, 2};
  const geom::Mesh ground = geom::ground_mesh(geom::compute_bounds(quad));
  EXPECT_TRUE(geom::validate(ground).valid_blocker);
  const geom::Bounds slab = geom::compute_bounds(ground);
  // Below the quad, not in its plane: a plane lying on the ground could not shadow it.
  EXPECT_LT(slab.max.y, 5.0);
  EXPECT_GT(slab.max.y, 5.0 - 0.01 * slab.diagonal());
  EXPECT_NEAR(slab.max.x - slab.min.x, 15.0, 1e-9);  // 1.5 times the largest extent
  EXPECT_NEAR(slab.max.z - slab.min.z, 15.0, 1e-9);
}

TEST(Ground, EmptyAndPointLikeScenesStillGetAValidSlab) {
  EXPECT_TRUE(geom::validate(geom::ground_mesh(geom::Bounds{})).valid_blocker);
  geom::Bounds point;
  point.extend({1000.0, 2000.0, -3000.0});
  const geom::Mesh ground = geom::ground_mesh(point);
  EXPECT_TRUE(geom::validate(ground).valid_blocker);
  EXPECT_LT(geom::compute_bounds(ground).max.y, 2000.0);
  EXPECT_GT(geom::compute_bounds(ground).max.y, 1999.0);
}

TEST(Ground, TakesAFreeName) {
  geom::Scene scene = stretched_cube();
  scene.meshes[0].name = "ground";
  scene.instances[0].name = "ground_2";
  const size_t index = geom::add_ground(scene);
  EXPECT_EQ(scene.instances[index].name, "ground_3");
  EXPECT_EQ(scene.meshes[scene.instances[index].mesh].name, "ground_3");
  EXPECT_EQ(scene.instances[geom::add_ground(scene)].name, "ground_4");
}

}  // namespace
