// SPDX-License-Identifier: GPL-3.0-or-later
// A light's view of the scene: world boxes projected to an image-plane rectangle and a depth
// interval, the inputs of CC shadow volumes' overlap tests (Lloyd et al. 2004 §3.2.1).
#pragma once

#include <array>
#include <span>

#include <glm/vec3.hpp>

#include "geom/mesh.hpp"
#include "geom/scene.hpp"
#include "geom/shadow_volume.hpp"
#include "geom/sweep_prune.hpp"

namespace geom {

enum class LightProjection {
  kPerspective,   // point and spot lights: image (x, y) = (dot(u, p - o), dot(v, p - o)) / z
  kOrthographic,  // directional lights: image (x, y) = (dot(u, p), dot(v, p))
};

// An orthonormal light frame. Depth z is planar, along `axis` (into the scene), the CC
// paper's light-space depth and the one build_clamped_shadow_volume clamps with:
// perspective z(p) = dot(axis, p - origin), orthographic z(p) = dot(axis, p).
// `window` is the part of the image plane the view covers: for a spot light the square
// around its cone (±tan outer_cone), for a point light the square around the region it was
// made for (see make_light_view), for a directional light the region's projection.
struct LightView {
  LightProjection projection = LightProjection::kPerspective;
  glm::dvec3 origin{0.0};  // the light's position (perspective); unused when orthographic
  glm::dvec3 u{1.0, 0.0, 0.0};
  glm::dvec3 v{0.0, 1.0, 0.0};
  glm::dvec3 axis{0.0, 0.0, -1.0};
  Rect window;

  // World-space depth as a LightDepth (for object space, see LightDepth's comment).
  LightDepth depth() const;
  // (image x, image y, depth) of a world point; x, y are meaningless when depth <= 0 in a
  // perspective view.
  glm::dvec3 project(const glm::dvec3& world) const;
};

// A world box seen from the light. `rect` encloses the projection of the box (rounded
// outwards to float); [zmin, zmax] are the depths of its corners. When part of the box lies
// at or behind the light's plane (perspective, zmin <= 0), the projection is unbounded:
// in_front is false and rect is the whole window (conservative for overlap tests inside
// the view). `inside` says the box lies in front and within the window: only such boxes may
// take CC clamping; the rest need standard volumes (§3.4).
struct LightSpaceBox {
  Rect rect;
  double zmin = 0.0;
  double zmax = 0.0;
  bool in_front = false;
  bool inside = false;
};

// The view of `light` for the world region `region` (usually the scene's bounds).
// Spot light: axis = direction, window = ±tan(outer_cone) (capped at 89 degrees).
// Directional light: axis = direction, window = the region's projection.
// Point light (one frustum, for the light-view culling queries; CC's clamping uses the six
// cube_face_views, §3.4 with six frusta): axis from the
// light to the region's centre, window = the smallest square holding the projected region,
// capped at ±tan 60 degrees; when the light is inside the region, or the region's corners
// do not all lie in front, the window is that cap and boxes outside it report inside=false.
// A zero-size region or direction gives an axis of -Z.
LightView make_light_view(const Light& light, const Bounds& region);

// The six 90-degree views of a point light around its position, axes +X, -X, +Y, -Y, +Z,
// -Z (the GL cube-map order), windows [-1, 1]^2. Every point but the light's own position
// lies in front of at least one, so an object that does not surround the light is wholly in
// front of one of them (CC §3.4 with six frusta instead of one).
std::array<LightView, 6> cube_face_views(const Light& light);

// The light-space box of a point set (world space): the bounding rectangle of the points'
// images and their depth range, which bound the images of the points' convex hull. No
// points give in_front = false, inside = false, zmin = zmax = 0 and an empty rect at the
// window's centre.
LightSpaceBox project_points(const LightView& view, std::span<const glm::dvec3> points);

// project_points of the eight corners of `box` (world space).
LightSpaceBox project_bounds(const LightView& view, const Bounds& box);

}  // namespace geom
