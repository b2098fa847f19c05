// SPDX-License-Identifier: GPL-3.0-or-later
// "Lattice": layers of thin bars (crossing layer by layer, like a space frame) over a floor
// and a few solid receivers, with posts around them. Every bar's shadow is a long thin
// sliver; the slivers cross the receivers, the floor and the bars below.
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "samples/scenes.hpp"
#include "shapes.hpp"

namespace samples {

geom::Scene make_lattice(const LatticeParams& params) {
  geom::Scene scene;
  const double half = 0.5 * params.bars_per_layer * params.pitch;
  add_floor(scene, half * 1.8, half * 1.8);

  // One unit bar along +Z (a box from z = 0 to 1), placed by frame_between.
  geom::Mesh bar = make_box(glm::dvec3(0.0, 0.0, 0.5), glm::dvec3(1.0, 1.0, 0.5));
  bar.name = "bar";
  const uint32_t bar_mesh = add_mesh(scene, std::move(bar));
  const double r = params.bar_half_width;
  int count = 0;
  auto add_bar = [&](const glm::dvec3& a, const glm::dvec3& b) {
    add_instance(scene, bar_mesh, "bar_" + std::to_string(count++), frame_between(a, b, r, r));
  };
  // Layers alternate along X and Z, a pitch apart in height, so bars of two layers cross
  // with a gap between them; each layer is shifted by half a pitch from the one of its
  // direction below.
  for (int layer = 0; layer < params.layers; ++layer) {
    const double y = params.base_height + layer * params.layer_spacing;
    const double shift = (layer / 2) % 2 == 0 ? 0.0 : 0.5 * params.pitch;
    for (int i = 0; i < params.bars_per_layer; ++i) {
      const double t = -half + (i + 0.5) * params.pitch + shift - 0.25 * params.pitch;
      if (layer % 2 == 0) {
        add_bar({-half, y, t}, {half, y, t});
      } else {
        add_bar({t, y, -half}, {t, y, half});
      }
    }
  }
  // Posts along the sides, from the floor to above the top layer, outside the layers' ends.
  const double top = params.base_height + params.layers * params.layer_spacing;
  const double post_off = half + 3.0 * r;
  for (int i = 0; i < params.posts_per_side; ++i) {
    const double t = -half + (i + 0.5) * (2.0 * half / params.posts_per_side);
    add_bar({t, 0.0, -post_off}, {t, top, -post_off});
    add_bar({t, 0.0, post_off}, {t, top, post_off});
    add_bar({-post_off, 0.0, t}, {-post_off, top, t});
    add_bar({post_off, 0.0, t}, {post_off, top, t});
  }

  // Receivers under the lattice: boxes and spheres standing on the floor.
  Random random(params.seed);
  geom::Mesh ball = make_sphere(24, 16, 1.0);
  ball.name = "ball";
  const uint32_t ball_mesh = add_mesh(scene, std::move(ball));
  geom::Mesh block = make_box(glm::dvec3(0.0, 1.0, 0.0), glm::dvec3(1.0));
  block.name = "block";
  const uint32_t block_mesh = add_mesh(scene, std::move(block));
  const double ring = 0.55 * half;
  for (int i = 0; i < params.receivers; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + random.uniform(0.0, 0.3)) / params.receivers;
    const double size = random.uniform(0.18, 0.3) * half / 3.0;
    const glm::dvec3 at(ring * std::cos(a), 0.0, ring * std::sin(a));
    glm::dmat4 m;
    if (i % 2 == 0) {
      m = glm::translate(glm::dmat4(1.0), at + glm::dvec3(0.0, size, 0.0));
      m = glm::scale(m, glm::dvec3(size));
      add_instance(scene, ball_mesh, "ball_" + std::to_string(i), m);
    } else {
      m = glm::translate(glm::dmat4(1.0), at);
      m = glm::rotate(m, random.uniform(0.0, 1.5), glm::dvec3(0, 1, 0));
      m = glm::scale(m, glm::dvec3(size, 1.6 * size, size));
      add_instance(scene, block_mesh, "block_" + std::to_string(i), m);
    }
  }

  const glm::dvec3 light_position(0.6 * half, top + 2.2 * half, 0.35 * half);
  scene.lights.push_back(make_light(params.light, light_position, glm::dvec3(0.0), 0.8));
  const geom::Light& light = scene.lights.back();
  scene.cameras.push_back(make_camera("overview", glm::dvec3(-2.0 * half, 1.4 * top, 2.2 * half),
                                      glm::dvec3(0.0, 0.3 * top, 0.0)));
  scene.cameras.push_back(make_camera("close", glm::dvec3(-0.5 * half, 0.45 * top, 0.9 * half),
                                      glm::dvec3(0.1 * half, 0.0, 0.0)));
  // Under the lowest layer, in the shadow of its middle bar, looking across the floor.
  const double y0 = params.base_height;
  const double t0 = -half + (params.bars_per_layer / 2 + 0.5) * params.pitch - 0.25 * params.pitch;
  const glm::dvec3 eye = behind_from_light(light, glm::dvec3(0.1 * half, y0, t0), 0.3 * y0);
  scene.cameras.push_back(make_camera("inside_shadow", eye, eye + glm::dvec3(-1.0, -0.4, 0.6)));
  return scene;
}

}  // namespace samples
