// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/framing.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

namespace geom {
namespace {

void centre_and_radius(const Bounds& bounds, glm::dvec3& centre, double& radius) {
  if (bounds.empty()) {
    centre = glm::dvec3(0.0);
    radius = std::sqrt(3.0) * 0.5;
    return;
  }
  centre = bounds.center();
  radius = std::max(0.5 * glm::length(bounds.max - bounds.min), 1e-6);
}

}  // namespace

Camera frame_camera(const Bounds& bounds, double aspect) {
  glm::dvec3 centre;
  double radius = 0.0;
  centre_and_radius(bounds, centre, radius);
  Camera camera;
  camera.name = "framing";
  camera.yfov = 0.8;
  const double half_v = camera.yfov * 0.5;
  const double half_h = std::atan(std::tan(half_v) * std::max(aspect, 1e-3));
  const double distance = radius / std::sin(std::min(half_v, half_h)) * 1.05;
  const glm::dvec3 eye = centre + glm::normalize(glm::dvec3(1.0, 0.8, 1.4)) * distance;
  camera.world_from_camera = glm::inverse(glm::lookAt(eye, centre, glm::dvec3(0.0, 1.0, 0.0)));
  camera.znear = radius * 0.01;
  camera.zfar = 0.0;
  return camera;
}

Light frame_light(const Bounds& bounds) {
  glm::dvec3 centre;
  double radius = 0.0;
  centre_and_radius(bounds, centre, radius);
  Light light;
  light.name = "framing";
  light.kind = LightKind::kPoint;
  light.position = centre + radius * glm::dvec3(-1.0, 2.5, 0.8);
  light.direction = glm::normalize(centre - light.position);
  return light;
}

}  // namespace geom
