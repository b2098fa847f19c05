// SPDX-License-Identifier: GPL-3.0-or-later
// "Robot" (Lloyd et al. 2004, Fig. 6): a room with a crowd of robots and a low light, so
// that robots hide each other and most casters lie in another's shadow.
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "samples/scenes.hpp"
#include "shapes.hpp"

namespace samples {
namespace {

// One robot, about 1.8 high, standing on y = 0 and facing +Z. Its parts are separate
// closed components with gaps between them (legs, torso, two arms, head, antenna, its tip),
// so the mesh is a valid blocker without boolean unions. `swing` turns the arms about the
// shoulder axis (X); arm axes stay outside the torso's radius so no swing touches it.
geom::Mesh make_robot(double swing_left, double swing_right) {
  geom::Mesh robot;
  const double leg_height = 0.7, torso_radius = 0.3, torso_height = 0.65;
  const double gap = 0.03;
  for (int side = -1; side <= 1; side += 2) {
    append(robot, make_box({side * 0.13, leg_height * 0.5, 0.0}, {0.09, leg_height * 0.5, 0.11}));
  }
  const double torso_base = leg_height + gap;
  glm::dmat4 upright = glm::rotate(glm::dmat4(1.0), -std::numbers::pi / 2.0, glm::dvec3(1, 0, 0));
  upright[3] = glm::dvec4(0.0, torso_base, 0.0, 1.0);
  append(robot, make_frustum(torso_radius, torso_radius * 0.85, torso_height, 16), upright);
  const double shoulder_y = torso_base + torso_height - 0.1;
  const double arm_radius = 0.06, arm_length = 0.6;
  for (int side = -1; side <= 1; side += 2) {
    const double swing = side < 0 ? swing_left : swing_right;
    const double x = side * (torso_radius + arm_radius + gap);
    const glm::dvec3 shoulder(x, shoulder_y, 0.0);
    const glm::dvec3 hand =
        shoulder + arm_length * glm::dvec3(0.0, -std::cos(swing), std::sin(swing));
    append(robot, make_frustum(1.0, 0.8, 1.0, 12),
           frame_between(shoulder, hand, arm_radius, arm_radius));
  }
  const double head_radius = 0.2;
  const double head_y = torso_base + torso_height + gap + head_radius;
  geom::Mesh head = make_sphere(16, 10, head_radius);
  append(robot, head, glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, head_y, 0.0)));
  const glm::dvec3 antenna_base(0.0, head_y + head_radius + gap, 0.0);
  const glm::dvec3 antenna_tip = antenna_base + glm::dvec3(0.0, 0.18, 0.0);
  append(robot, make_frustum(1.0, 1.0, 1.0, 6),
         frame_between(antenna_base, antenna_tip, 0.015, 0.015));
  append(robot, make_sphere(8, 6, 0.04),
         glm::translate(glm::dmat4(1.0), antenna_tip + glm::dvec3(0.0, gap + 0.04, 0.0)));
  return robot;
}

}  // namespace

geom::Scene make_robots(const RobotsParams& params) {
  geom::Scene scene;
  const double w = params.room_width, d = params.room_depth, h = params.wall_height;
  add_floor(scene, w * 0.5, d * 0.5);
  const double t = 0.2;  // wall thickness; walls stand on the floor, inside its extent
  geom::Mesh long_wall =
      make_box(glm::dvec3(0.0, h * 0.5, 0.0), glm::dvec3(w * 0.5, h * 0.5, t * 0.5));
  long_wall.name = "wall_long";
  geom::Mesh short_wall =
      make_box(glm::dvec3(0.0, h * 0.5, 0.0), glm::dvec3(t * 0.5, h * 0.5, d * 0.5 - t));
  short_wall.name = "wall_short";
  const uint32_t long_mesh = add_mesh(scene, std::move(long_wall));
  const uint32_t short_mesh = add_mesh(scene, std::move(short_wall));
  auto place = [](double x, double z) {
    return glm::translate(glm::dmat4(1.0), glm::dvec3(x, 0.0, z));
  };
  add_instance(scene, long_mesh, "wall_north", place(0.0, -d * 0.5 + t * 0.5));
  add_instance(scene, long_mesh, "wall_south", place(0.0, d * 0.5 - t * 0.5));
  add_instance(scene, short_mesh, "wall_west", place(-w * 0.5 + t * 0.5, 0.0));
  add_instance(scene, short_mesh, "wall_east", place(w * 0.5 - t * 0.5, 0.0));

  const double poses[][2] = {{0.0, 0.0}, {0.6, -0.4}, {-0.5, 1.2}, {1.4, 1.4}};
  uint32_t pose_mesh[4];
  for (int i = 0; i < 4; ++i) {
    geom::Mesh robot = make_robot(poses[i][0], poses[i][1]);
    robot.name = "robot_pose" + std::to_string(i);
    pose_mesh[i] = add_mesh(scene, std::move(robot));
  }
  Random random(params.seed);
  const double cell_x = (w - 2.0) / params.columns, cell_z = (d - 2.0) / params.rows;
  glm::dvec3 central(0.0);
  double central_distance = 1e300;
  for (int r = 0; r < params.rows; ++r) {
    for (int c = 0; c < params.columns; ++c) {
      // Jitter within the cell keeps robots 0.4 apart at least (a robot is ~1 wide).
      const double x = -w * 0.5 + 1.0 + (c + 0.5) * cell_x + random.uniform(-0.2, 0.2) * cell_x;
      const double z = -d * 0.5 + 1.0 + (r + 0.5) * cell_z + random.uniform(-0.2, 0.2) * cell_z;
      const double turn = random.uniform(0.0, 2.0 * std::numbers::pi);
      const int pose = static_cast<int>(random.next() % 4);
      glm::dmat4 m = glm::rotate(place(x, z), turn, glm::dvec3(0, 1, 0));
      add_instance(scene, pose_mesh[pose], "robot_" + std::to_string(r) + "_" + std::to_string(c),
                   m);
      const double distance = std::hypot(x - 0.15 * w, z);
      if (distance < central_distance) central_distance = distance, central = glm::dvec3(x, 1.0, z);
    }
  }

  scene.lights.push_back(make_light(params.light,
                                    glm::dvec3(-0.1 * w, params.light_height, 0.05 * d),
                                    glm::dvec3(0.0, 0.0, 0.0), 1.2));
  const geom::Light& light = scene.lights.back();
  scene.cameras.push_back(make_camera("overview", glm::dvec3(0.45 * w, 2.2 * h, 0.6 * d),
                                      glm::dvec3(0.0, 0.0, 0.0), 0.9));
  scene.cameras.push_back(make_camera("close", glm::dvec3(0.35 * w, 1.6, 0.3 * d),
                                      glm::dvec3(0.05 * w, 0.9, 0.0), 0.9));
  // Behind a robot's torso seen from the light, at chest height.
  const glm::dvec3 eye = behind_from_light(light, central, 0.9);
  scene.cameras.push_back(make_camera("inside_shadow", eye, eye + glm::dvec3(1.0, -0.2, 0.3), 0.9));
  return scene;
}

}  // namespace samples
