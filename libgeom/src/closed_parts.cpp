// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/closed_parts.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "geom/soup_volume.hpp"
#include "geom/union_find.hpp"

namespace geom {
namespace {

// Below this fraction of the cube on the part's diagonal, a volume counts as none: a sheet
// doubled back on itself sums to about zero, whatever its rounding.
constexpr double kFlatVolume = 1e-9;

double signed_volume(const Mesh& mesh) {
  double volume = 0.0;
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const glm::dvec3& a = mesh.positions[mesh.indices[3 * f]];
    const glm::dvec3& b = mesh.positions[mesh.indices[3 * f + 1]];
    const glm::dvec3& c = mesh.positions[mesh.indices[3 * f + 2]];
    volume += glm::dot(a, glm::cross(b, c));
  }
  return volume / 6.0;
}

void reverse_winding(Mesh& mesh) {
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    std::swap(mesh.indices[3 * f + 1], mesh.indices[3 * f + 2]);
  }
}

bool has_three_corners(const Mesh& mesh, uint32_t f) {
  const uint32_t* v = &mesh.indices[3 * f];
  return v[0] != v[1] && v[1] != v[2] && v[2] != v[0];
}

// A part's mesh as cut out of `mesh`, turned outward when `reversed`.
Mesh cut_part(const Mesh& mesh, std::span<const uint32_t> faces, bool reversed) {
  Mesh part = submesh(mesh, faces);
  if (reversed) reverse_winding(part);
  return part;
}

}  // namespace

ClosedPartFaces find_closed_parts(const Mesh& mesh, const std::function<bool(const Mesh&)>& keep) {
  const uint32_t face_count = static_cast<uint32_t>(mesh.face_count());
  const SoupEdges edges = build_soup_edges(mesh);
  // Faces join through edges that two faces use in opposite directions; a face with any
  // other edge (open, non-manifold, or used twice the same way) opens its part.
  UnionFind parts(face_count);
  std::vector<uint8_t> opens(face_count, 0);
  for (size_t e = 0; e < edges.edge_count(); ++e) {
    const uint32_t first = edges.first[e], end = edges.first[e + 1];
    const bool manifold =
        end - first == 2 && (edges.uses[first] & 1u) != (edges.uses[first + 1] & 1u);
    if (manifold) {
      parts.unite(edges.uses[first] / 2, edges.uses[first + 1] / 2);
    } else {
      for (uint32_t i = first; i < end; ++i) opens[edges.uses[i] / 2] = 1;
    }
  }
  std::vector<uint8_t> open_part(face_count, 0);
  for (uint32_t f = 0; f < face_count; ++f) open_part[parts.find(f)] |= opens[f];

  // Faces per closed part (by root), in face order. A face with a repeated vertex has no
  // area and no edge (build_soup_edges skips it): it belongs to no part.
  std::vector<std::vector<uint32_t>> faces_of(face_count);
  for (uint32_t f = 0; f < face_count; ++f) {
    const uint32_t root = parts.find(f);
    if (has_three_corners(mesh, f) && !open_part[root]) faces_of[root].push_back(f);
  }
  ClosedPartFaces out;
  for (const std::vector<uint32_t>& faces : faces_of) {
    if (faces.empty()) continue;
    Mesh part = submesh(mesh, faces);
    const double volume = signed_volume(part);
    const double diagonal = compute_bounds(part).diagonal();
    const bool flat = std::abs(volume) <= kFlatVolume * diagonal * diagonal * diagonal;
    if (volume < 0.0) reverse_winding(part);
    if (flat || (keep && !keep(part))) continue;
    out.parts.add(faces);
    out.reversed.push_back(volume < 0.0 ? 1 : 0);
  }
  return out;
}

ClosedParts cut_closed_parts(const Mesh& mesh, const ClosedPartFaces& found) {
  std::vector<uint8_t> in_part(mesh.face_count(), 0);
  ClosedParts out;
  for (size_t p = 0; p < found.parts.size(); ++p) {
    for (uint32_t f : found.parts[p]) in_part[f] = 1;
    out.closed.push_back(cut_part(mesh, found.parts[p], found.reversed[p] != 0));
  }
  std::vector<uint32_t> rest;
  for (uint32_t f = 0; f < mesh.face_count(); ++f) {
    if (!in_part[f] && has_three_corners(mesh, f)) rest.push_back(f);
  }
  out.rest = submesh(mesh, rest);
  return out;
}

ClosedParts split_closed_parts(const Mesh& mesh, const std::function<bool(const Mesh&)>& keep) {
  return cut_closed_parts(mesh, find_closed_parts(mesh, keep));
}

}  // namespace geom
