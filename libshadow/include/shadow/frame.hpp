// SPDX-License-Identifier: GPL-3.0-or-later
// One view to render: image size, camera and light, and the matrices every pass shares.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "geom/error.hpp"
#include "geom/scene.hpp"

namespace shadow {

struct Frame {
  int width = 1024;
  int height = 768;
  geom::Camera camera;
  geom::Light light;
};

struct FrameOptions {
  int width = 1024;
  int height = 768;
  std::string camera;  // a camera's name or index ("0"); empty: the scene's first camera
  std::string light;   // a light's name or index; empty: the scene's first light

  // Overrides of the chosen camera (the scene's, or the framing one), in world space. The
  // camera keeps its yfov, znear, zfar and aspect, and looks from camera_position at look_at
  // with +Y up (with -Z up looking straight down, +Z straight up: a level camera pitched by
  // 90 degrees). Either one alone: camera_position looks at the scene's bounds centre,
  // look_at keeps the chosen camera's position.
  std::optional<glm::dvec3> camera_position;
  std::optional<glm::dvec3> look_at;

  // Overrides of the chosen light (the scene's, or the framing point light). Absent kind:
  // the chosen light's. A position is for point and spot lights, a direction (any nonzero
  // length) for spot and directional ones. What is not given comes from the chosen light
  // where it has it: a point or spot light needs a position (a directional one has none);
  // a directional light without a direction keeps the chosen light's, or shines from a
  // point light's position toward the bounds centre; a spot light without a direction keeps
  // a spot light's when it was not moved, and otherwise shines toward the bounds centre.
  std::optional<geom::LightKind> light_kind;
  std::optional<glm::dvec3> light_position;
  std::optional<glm::dvec3> light_direction;
};

// Picks camera and light from the scene by name (or decimal index), then applies the
// overrides. A scene without cameras gets geom::frame_camera of its bounds, one without
// lights geom::frame_light (a ground from geom::add_ground, added before, is part of those
// bounds). Errors (kUsage): a size below 1x1 or above 16384, an unknown camera or light name
// (the message lists the valid names), a name asked for in a scene that has none, an
// override that is not finite, a camera position equal to its look-at point, a zero light
// direction, a position or direction the light's kind has no use for, a point or spot light
// without a position, a view no image can come from: yfov outside (0, pi), znear not
// positive, a non-positive aspect ratio, a singular camera transform, a camera, light or
// scene coordinate beyond float's range.
geom::Result<Frame> make_frame(const geom::Scene& scene, const FrameOptions& options);

// What renders but makes the view's shadows ill-defined, one line each for a user: a point
// or spot light on a surface (within 1e-6 of the scene's diagonal), the camera and the light
// inside one closed outward solid (a "solid room"). Costs a pass over every triangle.
std::vector<std::string> frame_warnings(const geom::Scene& scene, const Frame& frame);

// camera_from_world: the inverse of the camera's world_from_camera (looks down -Z, +Y up).
glm::dmat4 camera_from_world(const Frame& frame);

// clip_from_camera: perspective with the camera's yfov and znear, aspect = width / height
// (or the camera's own), and an INFINITE far plane (Everitt-Kilgard), REVERSED: NDC z is
// znear / view depth, 1 at the near plane and 0 at infinity, where w = 0 shadow-volume
// vertices land (for glClipControl's zero-to-one depth; the camera's zfar is ignored).
glm::dmat4 clip_from_camera(const Frame& frame);

// clip_from_camera * camera_from_world.
glm::dmat4 clip_from_world(const Frame& frame);

// The farthest a point of the camera's near-plane rectangle lies from the eye, in world
// units: what a surface must keep clear of for the near plane not to cut it open.
double near_plane_reach(const Frame& frame);

// The light as a homogeneous world-space point: (position, 1) for point and spot lights,
// (-direction, 0) for directional lights (toward the light, as geom/silhouette.hpp wants).
glm::dvec4 light_homogeneous(const geom::Light& light);

}  // namespace shadow
