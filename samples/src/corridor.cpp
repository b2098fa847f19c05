// SPDX-License-Identifier: GPL-3.0-or-later
// "Corridor" (Lloyd et al. 2004, Fig. 1): trusses overhead casting onto the floor and walls;
// most of their shadow volumes cross empty space, the case CC shadow volumes clamp.
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "samples/scenes.hpp"
#include "shapes.hpp"

namespace samples {
namespace {

// A flat Warren-like truss in the local XY plane, from x = 0 to `span`, `depth` high: a
// bottom and a top chord (z within +-bar) and two crossing diagonals per panel, one on the
// front (z > bar) and one on the back (z < -bar) face, so that no two bars touch: front
// diagonals are all parallel, back ones too, and each sits beside the chords, not in them.
geom::Mesh make_truss(double span, double depth, int panels, double bar) {
  geom::Mesh truss;
  const glm::dvec3 z(0.0, 0.0, 1.0);
  append(truss, make_bar({0.0, 0.0, 0.0}, {span, 0.0, 0.0}, {0.0, 1.0, 0.0}, bar, bar));
  append(truss, make_bar({0.0, depth, 0.0}, {span, depth, 0.0}, {0.0, 1.0, 0.0}, bar, bar));
  const double pitch = span / panels;
  const double gap = bar * 0.25;
  for (int i = 0; i < panels; ++i) {
    const double x0 = (i + 0.1) * pitch, x1 = (i + 0.9) * pitch;
    for (int face = 0; face < 2; ++face) {
      const bool front = face == 0;
      const double offset = front ? bar * 2.0 + gap : -(bar * 2.0 + gap);
      const glm::dvec3 a(x0, front ? 0.0 : depth, offset);
      const glm::dvec3 b(x1, front ? depth : 0.0, offset);
      // `side` is the in-plane normal of the diagonal; its depth axis is z.
      const glm::dvec3 along = glm::normalize(b - a);
      append(truss, make_bar(a, b, glm::cross(z, along), bar * 0.8, bar));
    }
  }
  return truss;
}

}  // namespace

geom::Scene make_corridor(const CorridorParams& params) {
  geom::Scene scene;
  const double w = params.width, h = params.height, l = params.length;
  add_floor(scene, w * 0.5 + 0.3, l * 0.5);
  geom::Mesh wall = make_box(glm::dvec3(0.0, h * 0.5, 0.0), glm::dvec3(0.15, h * 0.5, l * 0.5));
  wall.name = "wall";
  const uint32_t wall_mesh = add_mesh(scene, std::move(wall));
  for (int side = -1; side <= 1; side += 2) {
    glm::dmat4 m(1.0);
    m[3] = glm::dvec4(side * (w * 0.5 + 0.15), 0.0, 0.0, 1.0);
    add_instance(scene, wall_mesh, side < 0 ? "wall_left" : "wall_right", m);
  }

  const double bar = 0.04;
  const double depth = 0.7;
  // Transverse trusses span the corridor along X just under the top of the walls.
  geom::Mesh transverse = make_truss(w - 0.1, depth, params.transverse_panels, bar);
  transverse.name = "truss_transverse";
  const uint32_t transverse_mesh = add_mesh(scene, std::move(transverse));
  const int transverse_count = static_cast<int>(l / params.truss_spacing);
  for (int i = 0; i < transverse_count; ++i) {
    glm::dmat4 m(1.0);
    m[3] = glm::dvec4(-(w - 0.1) * 0.5, h - depth - 0.1,
                      -l * 0.5 + (i + 0.5) * params.truss_spacing, 1.0);
    add_instance(scene, transverse_mesh, "truss_t" + std::to_string(i), m);
  }
  // Longitudinal trusses run the length below the transverse ones (rotated about Y).
  geom::Mesh longitudinal =
      make_truss(l - 0.2, depth, static_cast<int>((l - 0.2) / 0.5), bar * 1.2);
  longitudinal.name = "truss_longitudinal";
  const uint32_t longitudinal_mesh = add_mesh(scene, std::move(longitudinal));
  for (int i = 0; i < params.longitudinal_trusses; ++i) {
    const double x = -w * 0.5 + w * (i + 0.5) / params.longitudinal_trusses;
    // Rotation taking local +X to world -Z (local Z to world +X).
    glm::dmat4 m(glm::dvec4(0, 0, -1, 0), glm::dvec4(0, 1, 0, 0), glm::dvec4(1, 0, 0, 0),
                 glm::dvec4(x, h - 2.0 * depth - 0.25, l * 0.5 - 0.1, 1.0));
    add_instance(scene, longitudinal_mesh, "truss_l" + std::to_string(i), m);
  }
  // Columns: vertical trusses against both walls (local X up).
  geom::Mesh column = make_truss(h - 0.05, 0.5, static_cast<int>((h - 0.05) / 0.3), bar);
  column.name = "truss_column";
  const uint32_t column_mesh = add_mesh(scene, std::move(column));
  const int columns = static_cast<int>(l / params.column_spacing);
  for (int side = -1; side <= 1; side += 2) {
    for (int i = 0; i < columns; ++i) {
      const double z = -l * 0.5 + (i + 0.5) * params.column_spacing;
      // Local X -> world +Y, local Y -> world -side X (into the corridor), local Z -> world Z
      // times side, keeping the frame right-handed.
      const glm::dvec3 ex(0, 1, 0), ey(-side, 0, 0);
      const glm::dvec3 ez = glm::cross(ex, ey);
      const glm::dmat4 m(glm::dvec4(ex, 0), glm::dvec4(ey, 0), glm::dvec4(ez, 0),
                         glm::dvec4(side * (w * 0.5 - 0.12), 0.02, z, 1.0));
      add_instance(scene, column_mesh,
                   std::string("column_") + (side < 0 ? "l" : "r") + std::to_string(i), m);
    }
  }

  const glm::dvec3 light_position(0.6, h + 2.5, -l * 0.15);
  scene.lights.push_back(
      make_light(params.light, light_position, glm::dvec3(0.0, 0.0, -l * 0.05), 1.0));
  const geom::Light& light = scene.lights.back();
  scene.cameras.push_back(make_camera("overview", glm::dvec3(0.3 * w, 0.45 * h, 0.42 * l),
                                      glm::dvec3(-0.1 * w, 0.25 * h, -0.1 * l), 0.9));
  scene.cameras.push_back(make_camera("close", glm::dvec3(-0.3 * w, 0.3 * h, -0.02 * l),
                                      glm::dvec3(0.1 * w, 0.8 * h, -0.12 * l), 0.9));
  // Under a transverse truss's bottom chord, in its shadow, looking along the corridor.
  const int middle = transverse_count / 2;
  const glm::dvec3 chord(0.2 * w, h - depth - 0.1,
                         -l * 0.5 + (middle + 0.5) * params.truss_spacing);
  const glm::dvec3 eye = behind_from_light(light, chord, 0.3);
  scene.cameras.push_back(
      make_camera("inside_shadow", eye, eye + glm::dvec3(0.0, -0.35, 1.0), 0.9));
  return scene;
}

}  // namespace samples
