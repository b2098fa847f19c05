// SPDX-License-Identifier: GPL-3.0-or-later
// "Knot": a (p, q) torus-knot tube and a few spheres over a floor. The tube's volume twists
// through itself, giving self-shadowing and a long, curved silhouette.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "samples/scenes.hpp"
#include "shapes.hpp"

namespace samples {

geom::Scene make_knot(const KnotParams& params) {
  geom::Scene scene;
  add_floor(scene, 8.0, 8.0);
  // The knot winds p times around the Y axis and q times through the torus hole; R and r
  // keep strands at least ~0.7 apart, more than twice the default tube radius.
  const double major = 1.6, minor = 0.7, height = 2.4;
  std::vector<glm::dvec3> centre;
  centre.reserve(static_cast<size_t>(params.segments));
  for (int i = 0; i < params.segments; ++i) {
    const double t = 2.0 * std::numbers::pi * i / params.segments;
    const double ring = major + minor * std::cos(params.q * t);
    centre.emplace_back(ring * std::cos(params.p * t), height + minor * std::sin(params.q * t),
                        ring * std::sin(params.p * t));
  }
  geom::Mesh knot = make_tube(centre, params.tube_radius, params.sides);
  knot.name = "knot";
  add_instance(scene, add_mesh(scene, std::move(knot)), "knot");

  geom::Mesh sphere = make_sphere(params.sphere_slices, params.sphere_stacks, 0.5);
  sphere.name = "sphere";
  const uint32_t sphere_mesh = add_mesh(scene, std::move(sphere));
  for (int i = 0; i < params.spheres; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + 0.5) / params.spheres;
    const double size = 1.0 + 0.5 * (i % 2);
    glm::dmat4 m = glm::translate(
        glm::dmat4(1.0), glm::dvec3(4.0 * std::cos(a), 0.5 * size + 0.01, 4.0 * std::sin(a)));
    add_instance(scene, sphere_mesh, "sphere_" + std::to_string(i),
                 glm::scale(m, glm::dvec3(size)));
  }

  const glm::dvec3 light_position(2.5, 8.0, 2.0);
  scene.lights.push_back(make_light(params.light, light_position, glm::dvec3(0.0, 0.5, 0.0), 0.8));
  const geom::Light& light = scene.lights.back();
  scene.cameras.push_back(
      make_camera("overview", glm::dvec3(-6.0, 5.5, 7.0), glm::dvec3(0.0, 1.2, 0.0)));
  scene.cameras.push_back(
      make_camera("close", glm::dvec3(-2.2, 3.4, 2.6), glm::dvec3(0.0, 2.2, 0.0)));
  // Under the knot, in the shadow of the strand point nearest the light's line of sight to
  // the origin, looking across the floor.
  const glm::dvec3 strand = centre[0];
  const glm::dvec3 eye = behind_from_light(light, strand, params.tube_radius * 3.0);
  scene.cameras.push_back(
      make_camera("inside_shadow", eye, glm::dvec3(-eye.x * 2.0, 0.0, -eye.z * 2.0)));
  return scene;
}

}  // namespace samples
