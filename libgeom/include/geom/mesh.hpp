// SPDX-License-Identifier: GPL-3.0-or-later
// The triangle mesh every stage passes along: plain arrays, nothing cached.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace geom {

// A triangle mesh (or triangle soup: nothing here promises connectivity).
// Triangle t is (indices[3t], indices[3t+1], indices[3t+2]), counter-clockwise seen from
// outside for a well-oriented blocker. Positions are double so that validation sees the
// coordinates a file stores (OBJ/PLY may hold more than float precision); the renderer
// converts to float at upload. Indices are 32-bit; meshes of millions of faces are normal.
// Readers never drop or fix faces: an index out of range is a read error, a repeated index
// stays (validation reports it as a degenerate face).
struct Mesh {
  std::string name;
  std::vector<glm::dvec3> positions;
  std::vector<uint32_t> indices;

  size_t vertex_count() const { return positions.size(); }
  size_t face_count() const { return indices.size() / 3; }
};

// Axis-aligned bounds; empty (min > max) for a mesh without vertices.
struct Bounds {
  glm::dvec3 min{1e300};
  glm::dvec3 max{-1e300};

  bool empty() const { return min.x > max.x; }
  void extend(const glm::dvec3& p);
  glm::dvec3 center() const { return (min + max) * 0.5; }
  bool contains(const glm::dvec3& p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y && p.z >= min.z &&
           p.z <= max.z;
  }
  bool overlaps(const Bounds& b) const {
    return min.x <= b.max.x && b.min.x <= max.x && min.y <= b.max.y && b.min.y <= max.y &&
           min.z <= b.max.z && b.min.z <= max.z;
  }
  double diagonal() const;
};

Bounds compute_bounds(const Mesh& mesh);

// The faces `faces` of `mesh` (face ids, in that order) as a mesh of its own: the vertices
// they use, exact copies, in order of first use; the same name.
Mesh submesh(const Mesh& mesh, std::span<const uint32_t> faces);

// Appends `from`'s vertices and faces to `to` (indices moved past `to`'s vertices).
void append_mesh(Mesh& to, const Mesh& from);

}  // namespace geom
