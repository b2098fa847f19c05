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

// Near and far planes that hold every blocker and receiver seen from a light position, for
// a frustum whose rays make at most `half_angle` with its axis. The planes cut planar
// depth, not distance: a blocker at distance d off the axis lies only d cos(angle) deep, so
// the near plane sits at the nearest blocker's distance times the cosine of the widest ray
// (measured: with the distance alone, a spot's near plane clipped the corridor's trusses at
// the cone's side, and sm and the hybrid lost their shadows where sv-zfail and rt had them).
void near_far(const geom::Light& light, const geom::Bounds& scene, const geom::Bounds& blockers,
              double half_angle, double& znear, double& zfar) {
  zfar = 0.0;
  for (const glm::dvec3& c : corners(scene)) zfar = std::max(zfar, glm::length(c - light.position));
  zfar = std::max(zfar * 1.01, 1e-3);
  const glm::dvec3 nearest = glm::clamp(light.position, blockers.min, blockers.max);
  const double d = blockers.empty() ? zfar * 0.5 : glm::length(nearest - light.position);
  znear = std::max(zfar * 1e-4, d * 0.9 * std::cos(std::min(half_angle, 1.5)));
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
    // A cube face's widest rays, to its corners, make acos(1 / sqrt 3) with its axis.
    near_far(light, scene, blockers, std::acos(1.0 / std::sqrt(3.0)), views.znear, views.zfar);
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
    const double fov = std::min(2.0 * light.outer_cone * 1.02 + 1e-3, glm::radians(170.0));
    // The square frustum's corner rays are the widest: tan = sqrt 2 tan(fov / 2).
    near_far(light, scene, blockers, std::atan(std::sqrt(2.0) * std::tan(0.5 * fov)), views.znear,
             views.zfar);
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

bool same_shadow_light(const geom::Light& a, const geom::Light& b) {
  return a.kind == b.kind && a.position == b.position && a.direction == b.direction &&
         a.outer_cone == b.outer_cone && a.inner_cone == b.inner_cone;
}

LightViews shadow_map_views(const geom::Light& light, const geom::Bounds& scene,
                            const geom::Bounds& blockers) {
  if (light.kind != geom::LightKind::kPoint || blockers.empty()) {
    return light_views(light, scene, blockers);
  }
  const glm::dvec3 axis = blockers.center() - light.position;
  if (!(glm::length(axis) > 0.0)) return light_views(light, scene, blockers);
  const glm::dvec3 dir = glm::normalize(axis);
  const glm::dmat4 view =
      glm::lookAt(light.position, light.position + dir, any_perpendicular_up(dir));
  // The widest tangent of the blockers' box corners off the axis, in x and in y.
  double widest = 0.0;
  for (const glm::dvec3& c : corners(blockers)) {
    const glm::dvec3 v(view * glm::dvec4(c, 1.0));
    // A corner beside or behind the light: no frustum of under 180 degrees holds it.
    if (!(-v.z > 1e-9 * glm::length(v))) return light_views(light, scene, blockers);
    widest = std::max({widest, std::abs(v.x) / -v.z, std::abs(v.y) / -v.z});
  }
  const double tan_half = widest * 1.01 + 1e-6;  // the box's corners well inside
  if (!(tan_half <= 1.0)) return light_views(light, scene, blockers);
  LightViews views;
  // The square frustum's corner rays are the widest: tan = sqrt 2 tan(fov / 2).
  near_far(light, scene, blockers, std::atan(std::sqrt(2.0) * tan_half), views.znear, views.zfar);
  views.clip_from_world.push_back(
      glm::perspective(2.0 * std::atan(tan_half), 1.0, views.znear, views.zfar) * view);
  return views;
}

}  // namespace shadow
