// SPDX-License-Identifier: GPL-3.0-or-later
// The sample scenes: every mesh a valid blocker, triangle counts near the papers', lights and
// cameras present for every light kind.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "geom/scene.hpp"
#include "geom/validate.hpp"
#include "samples/scenes.hpp"

namespace {

size_t world_triangle_count(const geom::Scene& scene) {
  size_t count = 0;
  for (const geom::Instance& instance : scene.instances) {
    count += scene.meshes[instance.mesh].face_count();
  }
  return count;
}

// An independent check of what validate() decides, so a validator bug cannot hide a scene
// bug: every directed edge once, its reverse once (closed, manifold, consistently
// oriented), no zero-area face, every edge-connected component of positive volume.
std::string closed_outward_problem(const geom::Mesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t < mesh.face_count(); ++t) {
    const uint32_t* f = &mesh.indices[3 * t];
    const glm::dvec3 n = glm::cross(mesh.positions[f[1]] - mesh.positions[f[0]],
                                    mesh.positions[f[2]] - mesh.positions[f[0]]);
    if (!(glm::length(n) > 1e-12)) return "degenerate face " + std::to_string(t);
    for (int e = 0; e < 3; ++e) {
      if (++directed[{f[e], f[(e + 1) % 3]}] > 1)
        return "directed edge repeated at face " + std::to_string(t);
    }
  }
  for (const auto& [edge, count] : directed) {
    if (!directed.count({edge.second, edge.first}))
      return "open edge at vertex " + std::to_string(edge.first);
  }
  std::vector<uint32_t> parent(mesh.vertex_count());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& [edge, count] : directed) parent[find(edge.first)] = find(edge.second);
  std::map<uint32_t, double> volume;
  for (size_t t = 0; t < mesh.face_count(); ++t) {
    const uint32_t* f = &mesh.indices[3 * t];
    // Relative to the first vertex of the face's component keeps the sum well conditioned.
    const glm::dvec3 o = mesh.positions[find(f[0])];
    volume[find(f[0])] += glm::dot(mesh.positions[f[0]] - o,
                                   glm::cross(mesh.positions[f[1]] - o, mesh.positions[f[2]] - o));
  }
  for (const auto& [root, v] : volume) {
    if (!(v > 0.0)) return "component at vertex " + std::to_string(root) + " is inward";
  }
  return "";
}

struct Target {
  const char* name;
  size_t low, high;  // world triangle count range
};
constexpr Target kTargets[] = {
    {"cubes", 11000, 13000},     {"cage", 10500, 13500},   {"tree", 36000, 44000},
    {"corridor", 88000, 104000}, {"robots", 15000, 60000}, {"knot", 14500, 17500},
    {"figures", 9000, 12500},    {"lattice", 3500, 4500},
};

TEST(Scenes, TableHasEveryScene) {
  for (const Target& target : kTargets) {
    EXPECT_NE(samples::find_scene(target.name), nullptr) << target.name;
  }
  EXPECT_EQ(samples::find_scene("no_such_scene"), nullptr);
  EXPECT_EQ(samples::scenes().size(), std::size(kTargets));
}

TEST(Scenes, TriangleCountsNearTargets) {
  for (const Target& target : kTargets) {
    const geom::Scene scene = samples::find_scene(target.name)->make(std::nullopt);
    const size_t count = world_triangle_count(scene);
    EXPECT_GE(count, target.low) << target.name;
    EXPECT_LE(count, target.high) << target.name;
  }
}

TEST(Scenes, EveryMeshIsClosedAndOutward) {
  for (const samples::SceneEntry& entry : samples::scenes()) {
    const geom::Scene scene = entry.make(std::nullopt);
    ASSERT_FALSE(scene.meshes.empty()) << entry.name;
    for (const geom::Mesh& mesh : scene.meshes) {
      EXPECT_EQ(closed_outward_problem(mesh), "") << entry.name << " / " << mesh.name;
    }
  }
}

TEST(Scenes, EveryMeshIsAValidBlocker) {
  for (const samples::SceneEntry& entry : samples::scenes()) {
    const geom::Scene scene = entry.make(std::nullopt);
    for (const geom::Mesh& mesh : scene.meshes) {
      const geom::ValidationReport report = geom::validate(mesh);
      EXPECT_TRUE(report.valid_blocker)
          << entry.name << " / " << mesh.name << ": " << geom::shadow_meaning(report);
    }
  }
}

TEST(Scenes, InstancesDoNotMirrorAndReferenceMeshes) {
  for (const samples::SceneEntry& entry : samples::scenes()) {
    const geom::Scene scene = entry.make(std::nullopt);
    ASSERT_FALSE(scene.instances.empty()) << entry.name;
    for (const geom::Instance& instance : scene.instances) {
      ASSERT_LT(instance.mesh, scene.meshes.size()) << entry.name;
      EXPECT_GT(glm::determinant(glm::dmat3(instance.world_from_object)), 0.0)
          << entry.name << " / " << instance.name;
    }
    // Every mesh is used: no dead data in the written glTF.
    std::vector<bool> used(scene.meshes.size(), false);
    for (const geom::Instance& instance : scene.instances) used[instance.mesh] = true;
    for (size_t m = 0; m < used.size(); ++m) EXPECT_TRUE(used[m]) << entry.name << " mesh " << m;
  }
}

TEST(Scenes, EveryLightKindAndTheNamedCameras) {
  const geom::LightKind kinds[] = {geom::LightKind::kPoint, geom::LightKind::kSpot,
                                   geom::LightKind::kDirectional};
  for (const samples::SceneEntry& entry : samples::scenes()) {
    for (geom::LightKind kind : kinds) {
      const geom::Scene scene = entry.make(kind);
      ASSERT_EQ(scene.lights.size(), 1u) << entry.name;
      const geom::Light& light = scene.lights[0];
      EXPECT_EQ(light.kind, kind) << entry.name;
      EXPECT_NEAR(glm::length(light.direction), 1.0, 1e-9) << entry.name;
      EXPECT_GT(light.outer_cone, 0.0);
      EXPECT_LE(light.inner_cone, light.outer_cone);
      const geom::Bounds bounds = geom::world_bounds(scene);
      // The light looks at the scene: the bounds' centre is in front of it.
      EXPECT_GT(glm::dot(bounds.center() - light.position, light.direction), 0.0) << entry.name;
      ASSERT_EQ(scene.cameras.size(), 3u) << entry.name;
      EXPECT_EQ(scene.cameras[0].name, "overview");
      EXPECT_EQ(scene.cameras[1].name, "close");
      EXPECT_EQ(scene.cameras[2].name, "inside_shadow");
      for (const geom::Camera& camera : scene.cameras) {
        EXPECT_GT(camera.znear, 0.0);
        EXPECT_GT(camera.yfov, 0.1);
        const glm::dvec3 eye(camera.world_from_camera[3]);
        EXPECT_GT(eye.y, 0.0) << entry.name << " / " << camera.name << ": eye under the floor";
      }
    }
  }
}

TEST(Scenes, SameParametersSameScene) {
  for (const samples::SceneEntry& entry : samples::scenes()) {
    const geom::Scene a = entry.make(std::nullopt);
    const geom::Scene b = entry.make(std::nullopt);
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    ASSERT_EQ(a.instances.size(), b.instances.size());
    for (size_t m = 0; m < a.meshes.size(); ++m) {
      EXPECT_EQ(a.meshes[m].positions, b.meshes[m].positions) << entry.name;
      EXPECT_EQ(a.meshes[m].indices, b.meshes[m].indices) << entry.name;
    }
    for (size_t i = 0; i < a.instances.size(); ++i) {
      EXPECT_EQ(a.instances[i].world_from_object, b.instances[i].world_from_object) << entry.name;
    }
  }
}

// The two scenes of shapes that cc's bounds found hard (issue 18): 56 small figures standing
// on the floor (each resting on y = 0, under a tenth of the floor's width, no two touching)
// and thin bars (each far longer than wide) above the floor's receivers.
TEST(Scenes, FiguresStandOnTheFloor) {
  const geom::Scene scene = samples::find_scene("figures")->make(std::nullopt);
  std::vector<geom::Bounds> figures;
  geom::Bounds floor;
  for (const geom::Instance& instance : scene.instances) {
    geom::Bounds box;
    for (const glm::dvec3& p : scene.meshes[instance.mesh].positions)
      box.extend(glm::dvec3(instance.world_from_object * glm::dvec4(p, 1.0)));
    (instance.name == "floor" ? floor : figures.emplace_back()) = box;
  }
  ASSERT_EQ(figures.size(), 56u);
  ASSERT_FALSE(floor.empty());
  const double floor_width = floor.max.x - floor.min.x;
  for (size_t i = 0; i < figures.size(); ++i) {
    EXPECT_NEAR(figures[i].min.y, 0.0, 1e-9) << i;
    EXPECT_LT(figures[i].max.x - figures[i].min.x, 0.1 * floor_width) << i;
    for (size_t j = 0; j < i; ++j) EXPECT_FALSE(figures[i].overlaps(figures[j])) << i << " " << j;
  }
  // The light is low: the tallest figures' shadows are longer than their distance to it.
  double tallest = 0.0;
  for (const geom::Bounds& box : figures) tallest = std::max(tallest, box.max.y);
  EXPECT_GT(2.0 * tallest, scene.lights.front().position.y);
}

TEST(Scenes, LatticeBarsAreThin) {
  const geom::Scene scene = samples::find_scene("lattice")->make(std::nullopt);
  size_t bars = 0;
  for (const geom::Instance& instance : scene.instances) {
    if (instance.name.rfind("bar_", 0) != 0) continue;
    ++bars;
    geom::Bounds box;
    for (const glm::dvec3& p : scene.meshes[instance.mesh].positions)
      box.extend(glm::dvec3(instance.world_from_object * glm::dvec4(p, 1.0)));
    const glm::dvec3 size = box.max - box.min;
    const double longest = std::max({size.x, size.y, size.z});
    const double shortest = std::min({size.x, size.y, size.z});
    EXPECT_GT(longest, 30.0 * shortest) << instance.name;
  }
  EXPECT_GT(bars, 20u);
}

TEST(Scenes, ParametersChangeTheScene) {
  const geom::Scene small = samples::make_cubes({.count_x = 2, .count_y = 3, .count_z = 4});
  EXPECT_EQ(small.instances.size(), 2u * 3u * 4u + 1u);  // cubes and the floor
  const geom::Scene shallow = samples::make_tree({.depth = 2, .branching = 2});
  EXPECT_EQ(shallow.instances.size(), 7u + 1u);
}

}  // namespace
