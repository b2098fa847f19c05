// SPDX-License-Identifier: GPL-3.0-or-later
// The light's views of the scene, shared by every method that looks from the light (shadow
// maps, the hybrid's map, the irregular z-buffer's light grid): one perspective view over a
// spot cone, one orthographic view fitted to the scene for a directional light, six
// 90-degree faces of a cube for a point light (or, for shadow maps, one view fitted to its
// blockers where they allow it).
#pragma once

#include <array>
#include <vector>

#include <glm/common.hpp>
#include <glm/mat4x4.hpp>

#include "geom/mesh.hpp"
#include "geom/scene.hpp"

namespace shadow {

struct LightViews {
  bool cube = false;  // six faces in the GL cube-map order +X, -X, +Y, -Y, +Z, -Z
  // Clip space from world per view (1 or 6). Window depth is the GL [0,1] depth of that clip.
  std::vector<glm::dmat4> clip_from_world;
  // The perspective's near and far distances (cube faces and spot); unused for directional.
  double znear = 0.0;
  double zfar = 0.0;
};

// Views that hold every receiver (`scene`) and blocker (`blockers`) the light reaches.
LightViews light_views(const geom::Light& light, const geom::Bounds& scene,
                       const geom::Bounds& blockers);

// light_views for a shadow map: a point light whose blockers all lie within a square frustum
// of at most 90 degrees gets that one 2D view instead of the cube (a sixth of the texels to
// clear and draw, and at least a cube face's texels per angle wherever a blocker is; a point
// outside the frustum sees no blocker toward the light and is lit).
LightViews shadow_map_views(const geom::Light& light, const geom::Bounds& scene,
                            const geom::Bounds& blockers);

// Whether data built for light `a` serves light `b`: every field that shapes a shadow volume
// or a light view is equal (kind, position, direction, spot cone). A Renderer's casters never
// move, so what a frame builds from the light alone (volumes, depth maps) stays valid while
// the light stands still.
bool same_shadow_light(const geom::Light& a, const geom::Light& b);

// The cube face GL's cube-map lookup picks for direction d from the light: the major axis
// and its sign, in the face order of LightViews (+X, -X, +Y, -Y, +Z, -Z). Float or double.
template <class Vec3>
int cube_face(const Vec3& d) {
  const Vec3 a = glm::abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x >= 0 ? 0 : 1;
  if (a.y >= a.z) return d.y >= 0 ? 2 : 3;
  return d.z >= 0 ? 4 : 5;
}

// [0,1]^3 texture coordinates (and window depth) from clip space.
glm::dmat4 texture_from_clip();

std::array<glm::dvec3, 8> corners(const geom::Bounds& b);

}  // namespace shadow
