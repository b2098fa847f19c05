// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/scene.hpp"

#include <utility>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "geom/error.hpp"

namespace geom {

const char* light_kind_name(LightKind kind) {
  switch (kind) {
    case LightKind::kPoint:
      return "point";
    case LightKind::kSpot:
      return "spot";
    case LightKind::kDirectional:
      return "directional";
  }
  return "?";
}

Mesh world_mesh(const Scene& scene, const Instance& instance) {
  SHADOWKIT_ASSERT(instance.mesh < scene.meshes.size());
  const Mesh& object = scene.meshes[instance.mesh];
  Mesh world;
  world.name = instance.name.empty() ? object.name : instance.name;
  world.positions.reserve(object.positions.size());
  for (const glm::dvec3& p : object.positions) {
    world.positions.push_back(glm::dvec3(instance.world_from_object * glm::dvec4(p, 1.0)));
  }
  world.indices = object.indices;
  // A mirroring transform turns counter-clockwise into clockwise: swap two corners back.
  if (glm::determinant(glm::dmat3(instance.world_from_object)) < 0.0) {
    for (size_t i = 0; i + 2 < world.indices.size(); i += 3) {
      std::swap(world.indices[i + 1], world.indices[i + 2]);
    }
  }
  return world;
}

Bounds world_bounds(const Scene& scene) {
  Bounds bounds;
  for (const Instance& instance : scene.instances) {
    const Mesh& object = scene.meshes[instance.mesh];
    for (const glm::dvec3& p : object.positions) {
      bounds.extend(glm::dvec3(instance.world_from_object * glm::dvec4(p, 1.0)));
    }
  }
  return bounds;
}

}  // namespace geom
