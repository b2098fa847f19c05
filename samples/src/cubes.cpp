// SPDX-License-Identifier: GPL-3.0-or-later
// "Cubes" (Chan and Durand 2004, Fig. 7): a lattice of small cubes over a floor, every cube
// casting onto the cubes below, so volumes overlap many times along a view ray.
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "samples/scenes.hpp"
#include "shapes.hpp"

namespace samples {

geom::Scene make_cubes(const CubesParams& params) {
  geom::Scene scene;
  const double extent_x = params.count_x * params.spacing;
  const double extent_z = params.count_z * params.spacing;
  const double extent_y = params.count_y * params.spacing;
  add_floor(scene, extent_x * 1.5, extent_z * 1.5);
  geom::Mesh cube = make_box(glm::dvec3(0.0), glm::dvec3(params.cube_size * 0.5));
  cube.name = "cube";
  const uint32_t cube_mesh = add_mesh(scene, std::move(cube));

  Random random(params.seed);
  const double base_y = 1.5 * params.spacing;  // room under the lattice for an eye
  glm::dvec3 lowest_centre(0.0);
  double lowest_distance = 1e300;
  for (int k = 0; k < params.count_z; ++k) {
    for (int j = 0; j < params.count_y; ++j) {
      for (int i = 0; i < params.count_x; ++i) {
        const glm::dvec3 centre((i + 0.5) * params.spacing - extent_x * 0.5,
                                base_y + (j + 0.5) * params.spacing,
                                (k + 0.5) * params.spacing - extent_z * 0.5);
        // A random rotation: a random axis and angle (rotations keep the lattice
        // non-overlapping because the cube's circumscribed sphere fits in a cell).
        const double z = random.uniform(-1.0, 1.0);
        const double phi = random.uniform(0.0, 2.0 * std::numbers::pi);
        const double s = std::sqrt(1.0 - z * z);
        const glm::dvec3 axis(s * std::cos(phi), z, s * std::sin(phi));
        const double angle = random.uniform(0.0, std::numbers::pi);
        glm::dmat4 m(rotation_around(axis, angle));
        m[3] = glm::dvec4(centre, 1.0);
        add_instance(
            scene, cube_mesh,
            "cube_" + std::to_string(i) + "_" + std::to_string(j) + "_" + std::to_string(k), m);
        const double d = j == 0 ? glm::length(glm::dvec2(centre.x, centre.z)) : 1e300;
        if (d < lowest_distance) lowest_distance = d, lowest_centre = centre;
      }
    }
  }

  const glm::dvec3 centre(0.0, base_y + extent_y * 0.5, 0.0);
  const glm::dvec3 light_position = centre + glm::dvec3(0.4, 1.4, 0.5) * extent_y;
  const glm::dvec3 light_target(0.0, base_y, 0.0);
  scene.lights.push_back(make_light(params.light, light_position, light_target, 0.75));
  const geom::Light& light = scene.lights.back();

  scene.cameras.push_back(make_camera("overview", centre + glm::dvec3(-1.3, 0.5, 1.4) * extent_y,
                                      glm::dvec3(0.0, base_y * 0.7, 0.0)));
  scene.cameras.push_back(make_camera("close", centre + glm::dvec3(-0.35, -0.35, 0.75) * extent_y,
                                      centre - glm::dvec3(0.0, 0.3 * extent_y, 0.0)));
  // Under the lowest layer, in the shadow of its most central cube, looking across.
  const glm::dvec3 eye = behind_from_light(light, lowest_centre, 0.8 * params.spacing);
  scene.cameras.push_back(make_camera("inside_shadow", eye, eye + glm::dvec3(-1.0, -0.15, 1.0)));
  return scene;
}

}  // namespace samples
