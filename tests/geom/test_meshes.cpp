// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace geom::test {
namespace {

void append(Mesh& mesh, const Mesh& part) {
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), part.positions.begin(), part.positions.end());
  for (uint32_t v : part.indices) mesh.indices.push_back(base + v);
}

void reverse_face(Mesh& mesh, size_t face) {
  std::swap(mesh.indices[3 * face + 1], mesh.indices[3 * face + 2]);
}

// Lower cone (apex on top) when up is false; the mirror image, rewound, when true.
Mesh make_cone(int segments, bool up) {
  Mesh cone;
  const double z = up ? 1.0 : -1.0;
  cone.positions.push_back({0.0, 0.0, 0.0});  // apex
  cone.positions.push_back({0.0, 0.0, z});    // base centre
  for (int i = 0; i < segments; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / segments;
    cone.positions.push_back({std::cos(angle), std::sin(angle), z});
  }
  for (int i = 0; i < segments; ++i) {
    const uint32_t r0 = 2 + i, r1 = 2 + (i + 1) % segments;
    if (up) {
      cone.indices.insert(cone.indices.end(), {0, r1, r0, 1, r0, r1});
    } else {
      cone.indices.insert(cone.indices.end(), {0, r0, r1, 1, r1, r0});
    }
  }
  return cone;
}

}  // namespace

Mesh make_cube() {
  Mesh cube;
  cube.name = "cube";
  for (int i = 0; i < 8; ++i) cube.positions.push_back({i & 1, (i >> 1) & 1, (i >> 2) & 1});
  cube.indices = {0, 2, 3, 0, 3, 1,   // z=0
                  4, 5, 7, 4, 7, 6,   // z=1
                  0, 1, 5, 0, 5, 4,   // y=0
                  2, 6, 7, 2, 7, 3,   // y=1
                  0, 4, 6, 0, 6, 2,   // x=0
                  1, 3, 7, 1, 7, 5};  // x=1
  return cube;
}

Mesh make_cube_missing_face() {
  Mesh mesh = make_cube();
  mesh.indices.erase(mesh.indices.begin() + 6, mesh.indices.begin() + 12);
  return mesh;
}

Mesh make_two_cubes_sharing_edge() {
  Mesh mesh = make_cube();
  append(mesh, transformed(make_cube(), 1.0, {1.0, 1.0, 0.0}));
  return mesh;
}

Mesh make_two_cones_touching(int segments) {
  Mesh mesh;
  mesh.name = "two_cones";
  append(mesh, make_cone(segments, false));
  append(mesh, make_cone(segments, true));
  return mesh;
}

Mesh make_cube_one_flipped_face() {
  Mesh mesh = make_cube();
  reverse_face(mesh, 0);
  return mesh;
}

Mesh make_inside_out_cube() {
  Mesh mesh = make_cube();
  for (size_t f = 0; f < mesh.face_count(); ++f) reverse_face(mesh, f);
  return mesh;
}

Mesh make_two_intersecting_triangles() {
  Mesh mesh;
  mesh.positions = {{0, 0, 0},       {2, 0, 0},       {0, 2, 0},
                    {0.25, 0.5, -1}, {0.75, 0.5, -1}, {0.5, 0.5, 1}};
  mesh.indices = {0, 1, 2, 3, 4, 5};
  return mesh;
}

Mesh make_cube_with_zero_area_face() {
  Mesh mesh = make_cube();
  mesh.positions.push_back({0.5, 0.0, 0.0});
  mesh.indices.insert(mesh.indices.end(), {0, 1, 8});
  return mesh;
}

Mesh make_cube_with_repeated_index_face() {
  Mesh mesh = make_cube();
  mesh.indices.insert(mesh.indices.end(), {0, 0, 1});
  return mesh;
}

Mesh make_cube_with_duplicate_face() {
  Mesh mesh = make_cube();
  mesh.indices.insert(mesh.indices.end(), {mesh.indices[0], mesh.indices[1], mesh.indices[2]});
  return mesh;
}

Mesh make_triangle_and_reversed_twin() {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.indices = {0, 1, 2, 0, 2, 1};
  return mesh;
}

Mesh make_grid_sheet(int n) {
  Mesh mesh;
  mesh.name = "grid";
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) mesh.positions.push_back({x, y, 0});
  }
  const uint32_t row = n + 1;
  for (uint32_t y = 0; y < static_cast<uint32_t>(n); ++y) {
    for (uint32_t x = 0; x < static_cast<uint32_t>(n); ++x) {
      const uint32_t a = y * row + x, b = a + 1, c = a + row, d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  }
  return mesh;
}

Mesh make_tetrahedron() {
  Mesh mesh;
  mesh.name = "tetrahedron";
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return mesh;
}

Mesh make_torus(uint32_t rings, uint32_t sides, double major_radius, double minor_radius) {
  Mesh mesh;
  mesh.name = "torus";
  mesh.positions.reserve(size_t{rings} * sides);
  for (uint32_t i = 0; i < rings; ++i) {
    const double u = 2.0 * std::numbers::pi * i / rings;
    for (uint32_t j = 0; j < sides; ++j) {
      const double v = 2.0 * std::numbers::pi * j / sides;
      const double r = major_radius + minor_radius * std::cos(v);
      mesh.positions.push_back({r * std::cos(u), r * std::sin(u), minor_radius * std::sin(v)});
    }
  }
  mesh.indices.reserve(6 * size_t{rings} * sides);
  for (uint32_t i = 0; i < rings; ++i) {
    for (uint32_t j = 0; j < sides; ++j) {
      const uint32_t i1 = (i + 1) % rings, j1 = (j + 1) % sides;
      const uint32_t a = i * sides + j, b = i1 * sides + j, c = i1 * sides + j1, d = i * sides + j1;
      mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
    }
  }
  return mesh;
}

Mesh transformed(Mesh mesh, double scale, const glm::dvec3& offset) {
  for (glm::dvec3& p : mesh.positions) p = p * scale + offset;
  return mesh;
}

Mesh make_box_block(uint32_t seed, int boxes) {
  std::mt19937 random(seed);
  auto pick = [&random](int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(random);
  };
  Mesh block;
  block.name = "block" + std::to_string(seed);
  for (int b = 0; b < boxes; ++b) {
    const glm::dvec3 lo(0.5 * pick(0, 6), 0.5 * pick(0, 6), 0.0);
    const glm::dvec3 size(pick(1, 3), pick(1, 3), pick(1, 4));
    Mesh box = make_cube();
    for (glm::dvec3& p : box.positions) p = lo + p * size;
    // Faces 0-1 are the floor (z=0); the walls are faces 4-11.
    std::vector<bool> drop(12, false);
    if (pick(0, 1) == 0) drop[0] = drop[1] = true;
    if (pick(0, 4) == 0) {
      const int wall = pick(2, 5);
      drop[2 * wall] = drop[2 * wall + 1] = true;
    }
    Mesh kept;
    kept.positions = box.positions;
    for (size_t f = 0; f < 12; ++f) {
      if (drop[f]) continue;
      kept.indices.insert(kept.indices.end(), box.indices.begin() + 3 * static_cast<long>(f),
                          box.indices.begin() + 3 * static_cast<long>(f) + 3);
    }
    append(block, kept);
  }
  return block;
}

}  // namespace geom::test
