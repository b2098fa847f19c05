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
  return out;
}

void append_mesh(Mesh& to, const Mesh& from) {
  const uint32_t base = static_cast<uint32_t>(to.positions.size());
  to.positions.insert(to.positions.end(), from.positions.begin(), from.positions.end());
  for (uint32_t i : from.indices) to.indices.push_back(base + i);
}

}  // namespace geom
