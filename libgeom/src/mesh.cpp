// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/mesh.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace geom {

void Bounds::extend(const glm::dvec3& p) {
  min = glm::min(min, p);
  max = glm::max(max, p);
}

double Bounds::diagonal() const {
  return empty() ? 0.0 : glm::length(max - min);
}

Bounds compute_bounds(const Mesh& mesh) {
  Bounds bounds;
  for (const glm::dvec3& p : mesh.positions) bounds.extend(p);
  return bounds;
}

bool surface_attributes_consistent(const Mesh& mesh) {
  return (mesh.normals.empty() || mesh.normals.size() == mesh.indices.size()) &&
         (mesh.uvs.empty() || mesh.uvs.size() == mesh.indices.size()) &&
         (mesh.face_materials.empty() || mesh.face_materials.size() == mesh.face_count());
}

void drop_surface_attributes(Mesh& mesh) {
  mesh.normals.clear();
  mesh.uvs.clear();
  mesh.face_materials.clear();
}

void copy_surface_attributes(const Mesh& from, std::span<const uint32_t> face_order, Mesh& to) {
  drop_surface_attributes(to);
  if (!surface_attributes_consistent(from)) return;
  auto corners = [&](const auto& in, auto& out) {
    if (in.empty()) return;
    out.reserve(3 * face_order.size());
    for (uint32_t f : face_order) {
      for (size_t c = 0; c < 3; ++c) out.push_back(in[3 * size_t{f} + c]);
    }
  };
  corners(from.normals, to.normals);
  corners(from.uvs, to.uvs);
  if (!from.face_materials.empty()) {
    to.face_materials.reserve(face_order.size());
    for (uint32_t f : face_order) to.face_materials.push_back(from.face_materials[f]);
  }
}

}  // namespace geom
