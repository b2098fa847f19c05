// SPDX-License-Identifier: GPL-3.0-or-later
#include "light_view.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace shadow {
namespace {

glm::dvec3 any_perpendicular_up(const glm::dvec3& d) {
  return std::abs(d.y) < 0.99 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(1.0, 0.0, 0.0);
}

// Near and far distances that hold every blocker and receiver seen from a point light.
void near_far(const geom::Light& light, const geom::Bounds& scene, const geom::Bounds& blockers,
              double& znear, double& zfar) {
  zfar = 0.0;
  for (const glm::dvec3& c : corners(scene)) zfar = std::max(zfar, glm::length(c - light.position));
  zfar = std::max(zfar * 1.01, 1e-3);
  const glm::dvec3 nearest = glm::clamp(light.position, blockers.min, blockers.max);
  const double d = blockers.empty() ? zfar * 0.5 : glm::length(nearest - light.position);
  znear = std::max(zfar * 1e-4, d * 0.9);
}

}  // namespace

std::array<glm::dvec3, 8> corners(const geom::Bounds& b) {
  std::array<glm::dvec3, 8> out;
  for (int i = 0; i < 8; ++i) {
    out[i] =
        glm::dvec3(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z);
  }
  return out;
}

glm::dmat4 texture_from_clip() {
  return glm::translate(glm::dmat4(1.0), glm::dvec3(0.5)) *
         glm::scale(glm::dmat4(1.0), glm::dvec3(0.5));
}

LightViews light_views(const geom::Light& light, const geom::Bounds& scene,
                       const geom::Bounds& blockers) {
  LightViews views;
  const glm::dvec3 dir = glm::normalize(light.direction);
  if (light.kind == geom::LightKind::kPoint) {
    near_far(light, scene, blockers, views.znear, views.zfar);
    const glm::dmat4 projection =
        glm::perspective(glm::radians(90.0), 1.0, views.znear, views.zfar);
    // The GL cube-map face order and orientation (+X, -X, +Y, -Y, +Z, -Z).
    static const glm::dvec3 kAxes[6][2] = {{{1, 0, 0}, {0, -1, 0}}, {{-1, 0, 0}, {0, -1, 0}},
                                           {{0, 1, 0}, {0, 0, 1}},  {{0, -1, 0}, {0, 0, -1}},
                                           {{0, 0, 1}, {0, -1, 0}}, {{0, 0, -1}, {0, -1, 0}}};
    views.cube = true;
    for (const auto& axes : kAxes) {
      views.clip_from_world.push_back(
          projection * glm::lookAt(light.position, light.position + axes[0], axes[1]));
    }
  } else if (light.kind == geom::LightKind::kSpot) {
    near_far(light, scene, blockers, views.znear, views.zfar);
    const double fov = std::min(2.0 * light.outer_cone * 1.02 + 1e-3, glm::radians(170.0));
    views.clip_from_world.push_back(
        glm::perspective(fov, 1.0, views.znear, views.zfar) *
        glm::lookAt(light.position, light.position + dir, any_perpendicular_up(dir)));
  } else {
    // Directional: an orthographic box around the scene in light space.
    const glm::dvec3 centre = scene.center();
    const double radius = std::max(0.5 * glm::length(scene.max - scene.min), 1e-3);
    const glm::dmat4 view =
        glm::lookAt(centre - dir * radius * 2.0, centre, any_perpendicular_up(dir));
    geom::Bounds box;
    for (const glm::dvec3& c : corners(scene)) box.extend(glm::dvec3(view * glm::dvec4(c, 1.0)));
    const double pad = radius * 1e-3;
    views.clip_from_world.push_back(glm::ortho(box.min.x - pad, box.max.x + pad, box.min.y - pad,
                                               box.max.y + pad, -box.max.z - pad,
                                               -box.min.z + pad) *
                                    view);
  }
  return views;
}

}  // namespace shadow
