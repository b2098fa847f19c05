// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/ground.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace geom {
namespace {

// A name no mesh and no instance of the scene has yet.
std::string unique_name(const Scene& scene, const std::string& base) {
  auto taken = [&scene](const std::string& name) {
    return std::any_of(scene.meshes.begin(), scene.meshes.end(),
                       [&name](const Mesh& m) { return m.name == name; }) ||
           std::any_of(scene.instances.begin(), scene.instances.end(),
                       [&name](const Instance& i) { return i.name == name; });
  };
  std::string name = base;
  for (int n = 2; taken(name); ++n) name = base + "_" + std::to_string(n);
  return name;
}

// The size the slab scales with: the diagonal, or for bounds without extent (one point, a
// line) a length whose 1% still separates the slab's faces in the float the renderer draws
// in, at the coordinates' magnitude.
double scale_of(const Bounds& bounds) {
  const double magnitude =
      std::max({1.0, std::abs(bounds.min.x), std::abs(bounds.min.y), std::abs(bounds.min.z),
                std::abs(bounds.max.x), std::abs(bounds.max.y), std::abs(bounds.max.z)});
  return std::max(bounds.diagonal(), 1e-3 * magnitude);
}

}  // namespace

Mesh ground_mesh(const Bounds& scene_bounds) {
  Bounds bounds = scene_bounds;
  if (bounds.empty()) bounds = Bounds{.min = glm::dvec3(-0.5), .max = glm::dvec3(0.5)};
  const glm::dvec3 extent = bounds.max - bounds.min;
  const double scale = scale_of(bounds);
  const double horizontal = std::max(extent.x, extent.z);
  const double side = std::max({1.5 * horizontal, horizontal + 2.0 * extent.y, scale});
  const glm::dvec3 centre = bounds.center();
  // A hair below the scene: a horizontal face at its lowest height (a plane, a box's bottom)
  // would otherwise lie in the ground's top, and neither could shadow the other.
  const double top = bounds.min.y - kGroundGap * scale;
  const glm::dvec3 lo(centre.x - 0.5 * side, top - 0.01 * scale, centre.z - 0.5 * side);
  const glm::dvec3 hi(centre.x + 0.5 * side, top, centre.z + 0.5 * side);
  Mesh mesh;
  mesh.name = "ground";
  // Corner i takes hi on x, y, z where bit 0, 1, 2 of i is set.
  for (int i = 0; i < 8; ++i) {
    mesh.positions.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  }
  // Two triangles a face, counter-clockwise seen from outside: -z, +z, -y, +y, -x, +x.
  mesh.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                  2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  return mesh;
}

size_t add_ground(Scene& scene) {
  Mesh mesh = ground_mesh(world_bounds(scene));
  const std::string name = unique_name(scene, mesh.name);
  mesh.name = name;
  scene.meshes.push_back(std::move(mesh));
  scene.instances.push_back(
      Instance{.name = name, .mesh = static_cast<uint32_t>(scene.meshes.size() - 1)});
  return scene.instances.size() - 1;
}

}  // namespace geom
