// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/scene.hpp"

#include <utility>

#include <glm/geometric.hpp>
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
  Mesh world = placed(object, instance.world_from_object);
  world.name = instance.name.empty() ? object.name : instance.name;
  return world;
}

Mesh placed(const Mesh& object, const glm::dmat4& world_from_object) {
  Mesh world;
  world.name = object.name;
  world.positions.reserve(object.positions.size());
  for (const glm::dvec3& p : object.positions) {
    world.positions.push_back(glm::dvec3(world_from_object * glm::dvec4(p, 1.0)));
  }
  world.indices = object.indices;
  if (surface_attributes_consistent(object)) {
    world.uvs = object.uvs;
    world.face_materials = object.face_materials;
    const glm::dmat3 normal_from_object =
        glm::transpose(glm::inverse(glm::dmat3(world_from_object)));
    world.normals.reserve(object.normals.size());
    for (const glm::vec3& n : object.normals) {
      const glm::dvec3 w = normal_from_object * glm::dvec3(n);
      const double length = glm::length(w);
      // A zero normal means "none for this corner" and stays zero.
      world.normals.push_back(length > 0.0 ? glm::vec3(w / length) : glm::vec3(0.0f));
    }
  }
  // A mirroring transform turns counter-clockwise into clockwise: swap two corners back.
  if (glm::determinant(glm::dmat3(world_from_object)) < 0.0) {
    for (size_t i = 0; i + 2 < world.indices.size(); i += 3) {
      std::swap(world.indices[i + 1], world.indices[i + 2]);
      if (!world.normals.empty()) std::swap(world.normals[i + 1], world.normals[i + 2]);
      if (!world.uvs.empty()) std::swap(world.uvs[i + 1], world.uvs[i + 2]);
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
