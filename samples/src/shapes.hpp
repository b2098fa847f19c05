// SPDX-License-Identifier: GPL-3.0-or-later
// Closed, outward, manifold building blocks for the sample scenes (internal to samples/).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "geom/scene.hpp"

namespace samples {

// Deterministic pseudo-random numbers (splitmix64), identical on every platform, unlike
// the standard distributions.
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  uint64_t next();
  double uniform(double lo = 0.0, double hi = 1.0);  // in [lo, hi)

 private:
  uint64_t state_;
};

// A box with corners a + u*(+-half.x) + v*(+-half.y) + d*(+-half.z) for the right-handed
// orthonormal frame (u, v, d) of a rotation `rotation` around `center`.
geom::Mesh make_box(const glm::dvec3& center, const glm::dvec3& half,
                    const glm::dmat3& rotation = glm::dmat3(1.0));

// A bar of rectangular section from a to b: `half_side` along `side` (made perpendicular to
// b - a), `half_depth` along the third axis.
geom::Mesh make_bar(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& side,
                    double half_side, double half_depth);

// A capped frustum along +Z from z = 0 (radius r0) to z = length (radius r1 > 0),
// `sides` >= 3; caps are fans around a centre vertex. 4 * sides triangles.
geom::Mesh make_frustum(double r0, double r1, double length, int sides);

// A star-shaped sphere: vertex at direction w gets radius radius(w) > 0; poles on +-Y.
// 2 * slices * (stacks - 1) triangles. Star-shaped meshes cannot self-intersect.
geom::Mesh make_sphere(int slices, int stacks,
                       const std::function<double(const glm::dvec3&)>& radius);
geom::Mesh make_sphere(int slices, int stacks, double radius);

// A closed tube of circular section around the closed polyline `centre` (no repeated first
// point), with parallel-transport frames whose twist is spread evenly so the tube closes.
// 2 * centre.size() * sides triangles.
geom::Mesh make_tube(const std::vector<glm::dvec3>& centre, double radius, int sides);

// A torus around the Y axis in the XZ plane.
geom::Mesh make_torus(double major, double minor, int segments, int sides);

// Appends `part` to `mesh` (transformed by a rigid or positively scaled matrix).
void append(geom::Mesh& mesh, const geom::Mesh& part,
            const glm::dmat4& transform = glm::dmat4(1.0));

// Signed volume (positive for an outward closed mesh).
double signed_volume(const geom::Mesh& mesh);

// Reverses every face when the signed volume is negative: builders only need to be
// consistent, not to get the sign right by hand.
void orient_outward(geom::Mesh& mesh);

// translation(a) * rotation(+Z -> b - a) * scale(sx, sy, |b - a|): places a +Z-aligned unit
// length part between a and b (the form glTF node matrices allow: T * R * S).
glm::dmat4 frame_between(const glm::dvec3& a, const glm::dvec3& b, double sx, double sy);

// A rotation whose third column is `axis` (normalized), right-handed.
glm::dmat3 rotation_to(const glm::dvec3& axis);

// Rotation by `angle` radians around `axis` (unit).
glm::dmat3 rotation_around(const glm::dvec3& axis, double angle);

// Scene assembly helpers.
uint32_t add_mesh(geom::Scene& scene, geom::Mesh mesh);
void add_instance(geom::Scene& scene, uint32_t mesh, const std::string& name,
                  const glm::dmat4& world_from_object = glm::dmat4(1.0));

// The floor: a closed slab whose top is y = 0, spanning [-half_x, half_x] x [-half_z, half_z].
void add_floor(geom::Scene& scene, double half_x, double half_z, double thickness = 0.1);

// A light of `kind` at `position` aimed at `target`; a spot's outer cone is `cone` radians
// (inner cone 80% of it).
geom::Light make_light(geom::LightKind kind, const glm::dvec3& position, const glm::dvec3& target,
                       double cone);

// A camera at `eye` looking at `target` with +Y up.
geom::Camera make_camera(const std::string& name, const glm::dvec3& eye, const glm::dvec3& target,
                         double yfov = 0.8);

// A point `distance` beyond `blocker` on the ray from the light through it: inside the
// shadow volume of whatever contains `blocker`.
glm::dvec3 behind_from_light(const geom::Light& light, const glm::dvec3& blocker, double distance);

}  // namespace samples
