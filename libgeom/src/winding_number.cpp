// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/winding_number.hpp"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace geom {

namespace {

// Van Oosterom and Strackee: the solid angle of triangle (a, b, c) seen from the origin.
double solid_angle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  const double numerator = glm::dot(a, glm::cross(b, c));
  const double denominator =
      la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

double face_solid_angle(const Mesh& mesh, size_t f, const glm::dvec3& p) {
  const uint32_t* v = &mesh.indices[3 * f];
  return solid_angle(mesh.positions[v[0]] - p, mesh.positions[v[1]] - p, mesh.positions[v[2]] - p);
}

}  // namespace

double winding_number(const Mesh& mesh, const glm::dvec3& p) {
  double total = 0.0;
  for (size_t f = 0; f < mesh.face_count(); ++f) total += face_solid_angle(mesh, f, p);
  return total / (4.0 * std::numbers::pi);
}

double winding_number(const Mesh& mesh, std::span<const uint32_t> faces, const glm::dvec3& p) {
  double total = 0.0;
  for (uint32_t f : faces) total += face_solid_angle(mesh, f, p);
  return total / (4.0 * std::numbers::pi);
}

}  // namespace geom
