// SPDX-License-Identifier: GPL-3.0-or-later
// "Tree" (Chan and Durand 2004, Fig. 7, 9): thin branches that shadow each other, with
// many long, overlapping silhouette edges. Every branch is an instance of one closed
// frustum; a child starts inside its parent's tip, so the tree has no gaps (instances may
// interpenetrate: each is a closed blocker of its own).
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "samples/scenes.hpp"
#include "shapes.hpp"

namespace samples {
namespace {

constexpr double kTaper = 0.7;  // tip radius / base radius of every branch

struct Grower {
  geom::Scene& scene;
  uint32_t mesh;
  const TreeParams& params;
  Random& random;
  int count = 0;

  void grow(const glm::dvec3& base, const glm::dvec3& direction, double length, double radius,
            int level) {
    const glm::dvec3 tip = base + direction * length;
    add_instance(scene, mesh, "branch_" + std::to_string(count++),
                 frame_between(base, tip, radius, radius));
    if (level == params.depth) return;
    const glm::dmat3 frame = rotation_to(direction);
    const double phase = random.uniform(0.0, 2.0 * std::numbers::pi);
    for (int c = 0; c < params.branching; ++c) {
      const double azimuth =
          phase + 2.0 * std::numbers::pi * c / params.branching + random.uniform(-0.3, 0.3);
      const double spread = random.uniform(0.45, 0.75);  // radians from the parent's axis
      const glm::dvec3 local(std::sin(spread) * std::cos(azimuth),
                             std::sin(spread) * std::sin(azimuth), std::cos(spread));
      glm::dvec3 child = glm::normalize(frame * local);
      // Branches lean up a little, as trees do toward light.
      child = glm::normalize(child + glm::dvec3(0.0, 0.25, 0.0));
      // Start 4% inside the parent's tip: the child's base lies within the parent.
      const glm::dvec3 start = base + direction * (length * 0.96);
      grow(start, child, length * random.uniform(0.66, 0.78), radius * kTaper * 0.85, level + 1);
    }
  }
};

}  // namespace

geom::Scene make_tree(const TreeParams& params) {
  geom::Scene scene;
  const double h = params.trunk_length;
  add_floor(scene, h * 4.0, h * 4.0);
  geom::Mesh branch = make_frustum(1.0, kTaper, 1.0, params.sides);
  branch.name = "branch";
  const uint32_t mesh = add_mesh(scene, std::move(branch));
  Random random(params.seed);
  Grower grower{scene, mesh, params, random};
  grower.grow(glm::dvec3(0.0, 0.0, 0.0), glm::dvec3(0.0, 1.0, 0.0), h, params.trunk_radius, 0);

  const glm::dvec3 crown(0.0, h * 1.9, 0.0);
  scene.lights.push_back(make_light(params.light, glm::dvec3(1.8 * h, 4.5 * h, 1.2 * h),
                                    glm::dvec3(0.0, h * 0.8, 0.0), 0.85));
  const geom::Light& light = scene.lights.back();
  scene.cameras.push_back(
      make_camera("overview", glm::dvec3(-3.2 * h, 2.4 * h, 3.0 * h), crown * 0.8));
  scene.cameras.push_back(make_camera("close", glm::dvec3(-0.9 * h, 1.1 * h, 1.2 * h), crown));
  // In the trunk's shadow, close to the ground, looking out over the floor.
  const glm::dvec3 eye =
      behind_from_light(light, glm::dvec3(0.0, 0.35 * h, 0.0), params.trunk_radius * 3.0);
  scene.cameras.push_back(
      make_camera("inside_shadow", eye, glm::dvec3(eye.x * 6.0, 0.0, eye.z * 6.0)));
  return scene;
}

}  // namespace samples
