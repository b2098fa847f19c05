// SPDX-License-Identifier: GPL-3.0-or-later
// The triangle mesh every stage passes along: plain arrays, nothing cached.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace geom {

// A face without a material (Mesh::face_materials), drawn with the renderer's own colours.
inline constexpr uint32_t kNoMaterial = 0xffffffffu;

// A triangle mesh (or triangle soup: nothing here promises connectivity).
// Triangle t is (indices[3t], indices[3t+1], indices[3t+2]), counter-clockwise seen from
// outside for a well-oriented blocker. Positions are double so that validation sees the
// coordinates a file stores (OBJ/PLY may hold more than float precision); the renderer
// converts to float at upload. Indices are 32-bit; meshes of millions of faces are normal.
// Readers never drop or fix faces: an index out of range is a read error, a repeated index
// stays (validation reports it as a degenerate face).
//
// Surface attributes are optional and for shading only: geometry ignores them. They belong
// to triangle corners, not to vertices, so that welding positions (which a blocker's edge
// adjacency needs) never merges the two sides of a normal or texture seam, and code that
// keeps the faces (weld, reordering, world_mesh) keeps them. Each is empty or complete.
// Code that adds or removes faces (repair) drops them: drop_surface_attributes.
struct Mesh {
  std::string name;
  std::vector<glm::dvec3> positions;
  std::vector<uint32_t> indices;
  std::vector<glm::vec3> normals;        // per index: unit, object space; (0,0,0) = none for it
  std::vector<glm::vec2> uvs;            // per index: glTF TEXCOORD_0, (0, 0) the image's top left
  std::vector<uint32_t> face_materials;  // per face: a Scene::materials index or kNoMaterial

  size_t vertex_count() const { return positions.size(); }
  size_t face_count() const { return indices.size() / 3; }
  bool has_normals() const { return !normals.empty(); }
  bool has_uvs() const { return !uvs.empty(); }
  uint32_t material_of(size_t face) const {
    return face_materials.empty() ? kNoMaterial : face_materials[face];
  }
};

// Whether every attribute array is empty or has its full size (one per index, one per face).
bool surface_attributes_consistent(const Mesh& mesh);

// Clears normals, uvs and face materials, for code that changes the faces.
void drop_surface_attributes(Mesh& mesh);

// The attributes of `from`'s faces in the order `face_order` (face i of `to` is face
// face_order[i] of `from`), for code that reorders or selects faces.
void copy_surface_attributes(const Mesh& from, std::span<const uint32_t> face_order, Mesh& to);

// `p` rounded to float, each coordinate the float nearest it (what glTF and STL store).
glm::dvec3 to_float(const glm::dvec3& p);

// Rounds every position to float; returns how many moved.
size_t round_to_float(Mesh& mesh);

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
// they use, exact copies, in order of first use, the faces' surface attributes; the same
// name.
Mesh submesh(const Mesh& mesh, std::span<const uint32_t> faces);

// Appends `from`'s vertices and faces to `to` (indices moved past `to`'s vertices); drops
// `to`'s surface attributes (geometry only).
void append_mesh(Mesh& to, const Mesh& from);

}  // namespace geom
