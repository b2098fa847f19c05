// SPDX-License-Identifier: GPL-3.0-or-later
// "Figures": a crowd of small figures standing on a floor under a low light, each a body and
// a head (separate closed parts with a gap between them), of varied sizes and turns. Every
// figure casts a long shadow over the floor and onto the figures behind it: many small
// casters, each far smaller than the floor that receives most of their shadows.
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "samples/scenes.hpp"
#include "shapes.hpp"

namespace samples {
namespace {

// One figure, standing on y = 0: a tapered body of `sides` sides (so a turn about Y shows)
// and a head on top of it, with a gap. About `height` high, `width` wide at the shoulders.
geom::Mesh make_figure(double height, double width, int sides) {
  geom::Mesh figure;
  const double gap = 0.02 * height;
  const double head_radius = 0.16 * height;
  const double body_height = height - 2.0 * head_radius - gap;
  glm::dmat4 upright = glm::rotate(glm::dmat4(1.0), -std::numbers::pi / 2.0, glm::dvec3(1, 0, 0));
  append(figure, make_frustum(0.35 * width, 0.5 * width, body_height, sides), upright);
  append(figure, make_sphere(12, 8, head_radius),
         glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, body_height + gap + head_radius, 0.0)));
  return figure;
}

}  // namespace

geom::Scene make_figures(const FiguresParams& params) {
  geom::Scene scene;
  const double extent_x = params.columns * params.spacing;
  const double extent_z = params.rows * params.spacing;
  // Room on the floor for the long shadows of the last row.
  add_floor(scene, extent_x * 0.75, extent_z * 0.75);

  // A few shapes (slim and broad, 4 to 7 sides), instanced at random sizes and turns.
  const double shapes[][2] = {{1.0, 0.30}, {1.0, 0.42}, {1.0, 0.36}, {1.0, 0.48}};
  const int sides[] = {4, 5, 6, 7};
  uint32_t shape_mesh[4];
  for (int i = 0; i < 4; ++i) {
    geom::Mesh figure = make_figure(shapes[i][0], shapes[i][1], sides[i]);
    figure.name = "figure_shape" + std::to_string(i);
    shape_mesh[i] = add_mesh(scene, std::move(figure));
  }
  Random random(params.seed);
  glm::dvec3 central(0.0);
  double central_distance = 1e300;
  for (int r = 0; r < params.rows; ++r) {
    for (int c = 0; c < params.columns; ++c) {
      // Jitter within the cell keeps figures apart: at most 1.6 high and 0.8 wide, each stays
      // inside a disc of 0.4 * spacing around its cell's centre.
      const double x = (c + 0.5) * params.spacing - extent_x * 0.5 +
                       random.uniform(-0.15, 0.15) * params.spacing;
      const double z = (r + 0.5) * params.spacing - extent_z * 0.5 +
                       random.uniform(-0.15, 0.15) * params.spacing;
      const double scale = random.uniform(params.min_height, params.max_height);
      const double turn = random.uniform(0.0, 2.0 * std::numbers::pi);
      const int shape = static_cast<int>(random.next() % 4);
      glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(x, 0.0, z));
      m = glm::rotate(m, turn, glm::dvec3(0, 1, 0));
      m = glm::scale(m, glm::dvec3(scale));
      add_instance(scene, shape_mesh[shape],
                   "figure_" + std::to_string(r) + "_" + std::to_string(c), m);
      const double distance = std::hypot(x, z);
      if (distance < central_distance) {
        central_distance = distance;
        central = glm::dvec3(x, 0.45 * scale, z);
      }
    }
  }

  // Low and to one side: shadows several figure heights long, across the rows.
  const glm::dvec3 light_position(-0.8 * extent_x, params.light_height, -0.35 * extent_z);
  scene.lights.push_back(
      make_light(params.light, light_position, glm::dvec3(0.1 * extent_x, 0.0, 0.0), 1.0));
  const geom::Light& light = scene.lights.back();
  scene.cameras.push_back(make_camera("overview",
                                      glm::dvec3(0.55 * extent_x, 0.9 * extent_x, 0.9 * extent_z),
                                      glm::dvec3(0.0, 0.0, 0.0)));
  scene.cameras.push_back(make_camera("close", glm::dvec3(0.3 * extent_x, 1.6, 0.35 * extent_z),
                                      glm::dvec3(0.0, 0.5, 0.0)));
  // Behind the most central figure's body seen from the light.
  const glm::dvec3 eye = behind_from_light(light, central, 0.3 * params.spacing);
  scene.cameras.push_back(make_camera("inside_shadow", eye, eye + glm::dvec3(1.0, -0.3, 0.4)));
  return scene;
}

}  // namespace samples
