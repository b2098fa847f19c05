// SPDX-License-Identifier: GPL-3.0-or-later
// Shadow-volume geometry on the CPU, ready for upload: infinite (Everitt-Kilgard z-fail
// form) and clamped to a light-space depth interval (CC shadow volumes, Lloyd et al. 2004
// §3.2.1 and §3.3).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "geom/adjacency.hpp"
#include "geom/mesh.hpp"
#include "geom/silhouette.hpp"

namespace geom {

// Homogeneous object-space positions (float, as uploaded: w = 1 finite, w = 0 a point at
// infinity) and three triangle lists into them. Every triangle is counter-clockwise seen
// from outside the volume, and sides + front cap + back cap together form a closed,
// consistently oriented surface (every directed edge matched by its reverse, by index).
// Draw with the object's clip_from_object matrix and an infinite far plane (or depth clamp).
struct VolumeGeometry {
  std::vector<glm::vec4> positions;
  std::vector<uint32_t> side_indices;       // silhouette extrusions, as triangles
  std::vector<uint32_t> front_cap_indices;  // near end (light-facing faces)
  std::vector<uint32_t> back_cap_indices;   // far end

  size_t triangle_count() const {
    return (side_indices.size() + front_cap_indices.size() + back_cap_indices.size()) / 3;
  }
};

// Light-space depth in object space: z(p) = dot(axis, p) + offset. The CC paper's intervals
// are depths along the light's view direction (planar projection, its §3.2: light-space
// AABBs and "depth interval (zmin, zmax) in light-space"), not distances from the light,
// so clamping planes are planes z = const. For a world-space depth z_w(p) = dot(a, p) + o and
// p_world = M p_object, use axis = transpose(mat3(M)) a and offset = dot(a, M's translation) + o.
struct LightDepth {
  glm::dvec3 axis{0.0, 0.0, -1.0};
  double offset = 0.0;

  double z(const glm::dvec3& p) const {
    return axis.x * p.x + axis.y * p.y + axis.z * p.z + offset;
  }
};

// Depth from the light along `view_axis` (object space, need not be unit; it must point
// from the light into the scene): point/spot light: z(p) = dot(view_axis, p - light);
// directional light: z(p) = dot(view_axis, p) (origin at the object's origin); pass a
// zero view_axis to use -l.xyz (the direction the light shines).
LightDepth light_depth(glm::dvec4 light_object, glm::dvec3 view_axis);

// Points moved away from the light along their rays to a light-space depth: the one rule
// of the bounded volumes' far ends, the clamped volumes' ends and CC's interval ends, so
// that each computes a vertex at a depth in the same floats.
class DepthMover {
 public:
  DepthMover(glm::dvec4 light_object, const LightDepth& depth)
      : depth_(depth), directional_(light_object.w == 0.0) {
    if (directional_) {
      // Parallel rays p + s * d with d = -l.xyz: depth grows by dot(axis, d) per unit of s.
      d_ = -glm::dvec3(light_object);
      rate_ = glm::dot(depth.axis, d_);
    } else {
      // Rays light + t (p - light): depth is z(light) + t dz, dz = z(p) - z(light).
      light_ = glm::dvec3(light_object) / light_object.w;
      zl_ = depth.z(light_);
    }
  }

  // p at depth `target`, or p itself where it lies at or beyond it (or its ray gains none).
  glm::dvec3 to(const glm::dvec3& p, double target) const { return to(p, depth_.z(p), target); }
  // The same, with p's depth z already known.
  glm::dvec3 to(const glm::dvec3& p, double z, double target) const {
    if (!(z < target)) return p;
    if (directional_) return rate_ > 0.0 ? p + d_ * ((target - z) / rate_) : p;
    const double dz = z - zl_;
    return dz > 0.0 ? light_ + (p - light_) * ((target - zl_) / dz) : p;
  }

  bool directional() const { return directional_; }
  // The light ray through p as p + lambda dir(p), lambda >= 0 beyond p; its depth grows by
  // step(z) per unit of lambda, z being p's depth.
  glm::dvec3 dir(const glm::dvec3& p) const { return directional_ ? d_ : p - light_; }
  double step(double z) const { return directional_ ? rate_ : z - zl_; }

 private:
  LightDepth depth_;
  bool directional_;
  glm::dvec3 d_{0.0}, light_{0.0};
  double rate_ = 0.0, zl_ = 0.0;
};

// Where a volume may end instead of at infinity: at light-space depth `far`, a plane beyond
// every surface that can receive the shadow. Capped there, the volume holds the same
// receiving points, so every stencil count and mask is unchanged, but it no longer reaches
// to the horizon: the fill a volume costs beyond the last receiver (the ground under the
// casters, the walls of a room) is gone. Engines bound their volumes the same way (by the
// light's range); the scene's own bounds need no range from the user.
struct VolumeEnd {
  LightDepth depth;
  double far = 0.0;
};

// The end plane for a caster inside the box `caster` when nothing receives outside the box
// `receivers`: depths along the light's direction (directional) or along the axis from a
// point or spot light to the caster's centre, `far` past the caster's largest depth and
// the largest depth of the part of `receivers` within the four planes through the light (or
// along its rays) that hold the caster's box: the volume reaches no other receiver.
// None where the caster, seen from a point or spot light, is not within 75 degrees of that
// axis (the light among or near it): its extrusion would reach unboundedly far, so it
// stays infinite. Boxes in the space of the light (world for world-space meshes).
std::optional<VolumeEnd> volume_end(const Bounds& caster, const Bounds& receivers,
                                    glm::dvec4 light);

// The shadow volume of a caster extruded from the light (object space, as in
// silhouette.hpp; `silhouette` from find_silhouette with the same light), to infinity or,
// with `end`, to its end plane.
// Point/spot light: positions = [vertices (w=1) | extruded vertices], side quads
// (v0, v1, v1', v0') as two triangles, front cap = light-facing faces as they are, back cap =
// the other faces extruded (indices + vertex_count). For an open caster (silhouette.open)
// the back cap is the light-facing faces reversed at the far end instead. The extruded
// vertices are vertices - light (w=0) at infinity, or on the end plane (w=1).
// Directional light without an end: every extruded vertex is the same point at infinity, so
// positions = [vertices | one point (-l.xyz, 0)], sides are triangles (v0, v1, apex) and the
// back cap is empty (it would have zero area); with an end, the point-light layout. Only
// faces in silhouette.faces (or all) contribute.
VolumeGeometry build_shadow_volume(const Mesh& mesh, const EdgeAdjacency& adjacency,
                                   const SilhouetteEdges& silhouette, glm::dvec4 light_object,
                                   const std::optional<VolumeEnd>& end = std::nullopt);

// The positions of build_shadow_volume: [vertices (w = 1) | vertices - light (w = 0)] for a
// point or spot light, [vertices | (-l.xyz, 0)] for a directional one; with `end`,
// [vertices | each vertex moved along its light ray to the end plane (w = 1)] for every
// light kind (`end` from volume_end for a box holding the mesh).
std::vector<glm::vec4> volume_positions(const Mesh& mesh, glm::dvec4 light_object,
                                        const std::optional<VolumeEnd>& end = std::nullopt);

// Whether build_shadow_volume's layout for this light and end has one apex (a directional
// light extruded to infinity) instead of a far copy of every vertex.
inline bool volume_has_apex(glm::dvec4 light_object, const std::optional<VolumeEnd>& end) {
  return light_object.w == 0.0 && !end;
}

// The shadow volume restricted to the depth slab z0 <= z <= z1 (a CC "clamped volume" for
// one occupied interval). Every caster vertex v is moved along its light ray to depth
// max(z(v), z0) for the near end and max(z(v), z1) for the far end; near cap = the
// light-facing faces there, far cap (back_cap_indices) = the same faces reversed at the far
// end, sides = silhouette quads between the two ends, positions = [near | far], all w = 1.
// Closed and outward by construction. Exact (the volume intersected with the slab) for the
// CC paper's intervals: z0 <= the caster's minimum depth (the interval holding the caster
// itself, so the near cap is the caster's light-facing surface) or z0 >= its maximum depth
// (an interval beyond it). A z0 inside the caster's depth range is approximated per vertex.
// Precondition: every caster vertex lies in front of the light (dot(view_axis, v - light)
// > 0 for point lights; dot(view_axis, -l.xyz) > 0 for directional ones) and z0 <= z1.
VolumeGeometry build_clamped_shadow_volume(const Mesh& mesh, const EdgeAdjacency& adjacency,
                                           const SilhouetteEdges& silhouette,
                                           glm::dvec4 light_object, const LightDepth& depth,
                                           double z0, double z1);

}  // namespace geom
