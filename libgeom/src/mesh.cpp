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

}  // namespace geom
