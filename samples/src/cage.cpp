// SPDX-License-Identifier: GPL-3.0-or-later
// "Dragon Cage" (Chan and Durand 2004, Fig. 7, 8, 10): a bumpy closed body inside a cage of
// bars. The body's silhouette folds many times and every bar throws a long thin volume, so
// the volumes overlap tens of times along a view ray: the fill problem of the papers.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "samples/scenes.hpp"
#include "shapes.hpp"

namespace samples {

geom::Scene make_cage(const CageParams& params) {
  geom::Scene scene;
  add_floor(scene, params.cage_radius * 4.0, params.cage_radius * 4.0);

  // The body: a star-shaped radial displacement (so it cannot self-intersect), stretched
  // along X like an animal's body. Bumps of several frequencies give a silhouette with many
  // folds seen from the light.
  const double bump = params.bump;
  geom::Mesh body =
      make_sphere(params.body_slices, params.body_stacks, [bump](const glm::dvec3& w) {
        const double theta = std::acos(std::clamp(w.y, -1.0, 1.0));
        const double phi = std::atan2(w.z, w.x);
        return 1.0 + bump * (0.55 * std::sin(6.0 * phi) * std::sin(5.0 * theta) +
                             0.30 * std::sin(11.0 * phi + 1.0) * std::sin(9.0 * theta) +
                             0.15 * std::cos(17.0 * phi) * std::sin(15.0 * theta));
      });
  body.name = "body";
  const double body_radius = params.cage_radius * 0.42;
  const glm::dvec3 body_centre(0.0, params.cage_height * 0.45, 0.0);
  for (glm::dvec3& p : body.positions) {
    p = body_centre + p * glm::dvec3(1.5, 1.0, 1.0) * body_radius;
  }
  add_instance(scene, add_mesh(scene, std::move(body)), "body");

  // Bars: one unit frustum (a cylinder) instanced; rings: tori. Bars cross the rings, which
  // is fine between separate closed blockers.
  geom::Mesh bar = make_frustum(1.0, 1.0, 1.0, params.bar_sides);
  bar.name = "bar";
  const uint32_t bar_mesh = add_mesh(scene, std::move(bar));
  const double bar_radius = 0.025 * params.cage_radius;
  for (int i = 0; i < params.bars; ++i) {
    const double a = 2.0 * std::numbers::pi * i / params.bars;
    const glm::dvec3 foot(params.cage_radius * std::cos(a), 0.05, params.cage_radius * std::sin(a));
    const glm::dvec3 head = foot + glm::dvec3(0.0, params.cage_height, 0.0);
    add_instance(scene, bar_mesh, "bar_" + std::to_string(i),
                 frame_between(foot, head, bar_radius, bar_radius));
  }
  geom::Mesh ring =
      make_torus(params.cage_radius, bar_radius * 1.3, params.ring_segments, params.ring_sides);
  ring.name = "ring";
  const uint32_t ring_mesh = add_mesh(scene, std::move(ring));
  for (int i = 0; i < params.rings; ++i) {
    const double t = params.rings == 1 ? 0.5 : static_cast<double>(i) / (params.rings - 1);
    glm::dmat4 m(1.0);
    m[3] = glm::dvec4(0.0, 0.15 + t * (params.cage_height - 0.2), 0.0, 1.0);
    add_instance(scene, ring_mesh, "ring_" + std::to_string(i), m);
  }

  const double r = params.cage_radius;
  const glm::dvec3 light_position(1.6 * r, params.cage_height * 1.9, 1.1 * r);
  scene.lights.push_back(make_light(params.light, light_position, body_centre * 0.5, 0.9));
  const geom::Light& light = scene.lights.back();

  // View from beyond the cage, opposite the light: the bars' volumes run toward the eye.
  scene.cameras.push_back(make_camera("overview",
                                      glm::dvec3(-2.6 * r, 1.7 * params.cage_height, -2.4 * r),
                                      glm::dvec3(0.0, 0.35 * params.cage_height, 0.0)));
  scene.cameras.push_back(
      make_camera("close", glm::dvec3(-1.4 * r, 0.6 * params.cage_height, -1.3 * r), body_centre));
  // Inside the body's shadow, under it, between body and floor.
  const glm::dvec3 below = body_centre - glm::dvec3(0.0, body_radius * 0.5, 0.0);
  const glm::dvec3 eye = behind_from_light(light, below, body_radius * 1.0);
  scene.cameras.push_back(
      make_camera("inside_shadow", eye, glm::dvec3(eye.x * 4.0, 0.0, eye.z * 4.0)));
  return scene;
}

}  // namespace samples
