// SPDX-License-Identifier: GPL-3.0-or-later
// A loaded scene: meshes in object space, instances placing them in the world, lights, cameras.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "geom/mesh.hpp"

namespace geom {

// One placement of a mesh. world_from_object may mirror (negative determinant); use
// world_mesh() to get triangles in world space with the winding corrected.
struct Instance {
  std::string name;
  uint32_t mesh = 0;
  glm::dmat4 world_from_object{1.0};
};

enum class LightKind { kPoint, kSpot, kDirectional };

// "point", "spot" or "directional": the KHR_lights_punctual type names.
const char* light_kind_name(LightKind kind);

// KHR_lights_punctual semantics. position/direction are in world space; direction is where
// the light shines (the light node's -Z). Cone angles in radians from the axis.
struct Light {
  std::string name;
  LightKind kind = LightKind::kPoint;
  glm::dvec3 position{0.0};
  glm::dvec3 direction{0.0, 0.0, -1.0};
  glm::dvec3 color{1.0};
  double intensity = 1.0;
  double range = 0.0;  // 0: unlimited
  double inner_cone = 0.0;
  double outer_cone = 0.7853981633974483;  // pi/4, the glTF default
};

// A perspective camera looking down its -Z with +Y up (glTF convention).
struct Camera {
  std::string name;
  glm::dmat4 world_from_camera{1.0};
  double yfov = 0.8;  // radians
  double znear = 0.01;
  double zfar = 0.0;             // 0: infinite
  std::optional<double> aspect;  // width / height; the output size decides when absent
};

struct Scene {
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<Light> lights;
  std::vector<Camera> cameras;
  // Things the reader skipped or converted that a user should hear about
  // (non-triangle primitives, polygons triangulated). Never errors.
  std::vector<std::string> warnings;
};

// The instance's triangles in world space; winding is flipped when the transform mirrors,
// so that an outward mesh stays outward.
Mesh world_mesh(const Scene& scene, const Instance& instance);

// Bounds of all instances in world space.
Bounds world_bounds(const Scene& scene);

}  // namespace geom
