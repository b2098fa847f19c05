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

Mesh submesh(const Mesh& mesh, std::span<const uint32_t> faces) {
  constexpr uint32_t kUnused = ~0u;
  Mesh out;
  out.name = mesh.name;
  out.indices.reserve(3 * faces.size());
  std::vector<uint32_t> vertex_of(mesh.positions.size(), kUnused);
  for (uint32_t f : faces) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.indices[3 * f + k];
      if (vertex_of[v] == kUnused) {
        vertex_of[v] = static_cast<uint32_t>(out.positions.size());
        out.positions.push_back(mesh.positions[v]);
      }
      out.indices.push_back(vertex_of[v]);
    }
  }
  copy_surface_attributes(mesh, faces, out);
  return out;
}

void append_mesh(Mesh& to, const Mesh& from) {
  const uint32_t base = static_cast<uint32_t>(to.positions.size());
  to.positions.insert(to.positions.end(), from.positions.begin(), from.positions.end());
  for (uint32_t i : from.indices) to.indices.push_back(base + i);
  drop_surface_attributes(to);
}

namespace {

// Through a volatile: GCC 12 at -O3 with -frounding-math (CGAL's flag) drops the round
// trip double -> float -> double of the x and y it vectorizes, leaving them unrounded.
double to_float(double x) {
  volatile float stored = static_cast<float>(x);
  return stored;
}

}  // namespace

glm::dvec3 to_float(const glm::dvec3& p) {
  return {to_float(p.x), to_float(p.y), to_float(p.z)};
}

size_t round_to_float(Mesh& mesh) {
  size_t moved = 0;
  for (glm::dvec3& p : mesh.positions) {
    const glm::dvec3 q = to_float(p);
    moved += q != p;
    p = q;
  }
  return moved;
}

}  // namespace geom
