// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/winding_number.hpp"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace geom {

double winding_number(const Mesh& mesh, const glm::dvec3& p) {
  double total = 0.0;
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const glm::dvec3 a = mesh.positions[mesh.indices[3 * f]] - p;
    const glm::dvec3 b = mesh.positions[mesh.indices[3 * f + 1]] - p;
    const glm::dvec3 c = mesh.positions[mesh.indices[3 * f + 2]] - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    // Van Oosterom and Strackee: tan(omega / 2) for the triangle's solid angle omega.
    const double numerator = glm::dot(a, glm::cross(b, c));
    const double denominator =
        la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * std::numbers::pi);
}

}  // namespace geom
