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

}  // namespace

ClosedParts split_closed_parts(const Mesh& mesh, const std::function<bool(const Mesh&)>& keep) {
  const uint32_t face_count = static_cast<uint32_t>(mesh.face_count());
  const SoupEdges edges = build_soup_edges(mesh);
  // Faces join through edges that two faces use in opposite directions; a face with any
  // other edge (open, non-manifold, or used twice the same way) opens its part.
  UnionFind parts(face_count);
  std::vector<uint8_t> opens(face_count, 0);
  std::vector<uint8_t> has_edges(face_count, 0);
  for (size_t e = 0; e < edges.edge_count(); ++e) {
    const uint32_t first = edges.first[e], end = edges.first[e + 1];
    for (uint32_t i = first; i < end; ++i) has_edges[edges.uses[i] / 2] = 1;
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

  // Faces per closed part (by root), in face order, and the rest.
  std::vector<std::vector<uint32_t>> faces_of(face_count);
  std::vector<uint32_t> rest;
  for (uint32_t f = 0; f < face_count; ++f) {
    if (!has_edges[f]) continue;  // a repeated vertex: no area, no edge
    const uint32_t root = parts.find(f);
    (open_part[root] ? rest : faces_of[root]).push_back(f);
  }
  ClosedParts out;
  for (const std::vector<uint32_t>& faces : faces_of) {
    if (faces.empty()) continue;
    Mesh part = submesh(mesh, faces);
    const double volume = signed_volume(part);
    const double diagonal = compute_bounds(part).diagonal();
    const bool flat = std::abs(volume) <= kFlatVolume * diagonal * diagonal * diagonal;
    if (volume < 0.0) reverse_winding(part);
    if (flat || (keep && !keep(part))) {
      rest.insert(rest.end(), faces.begin(), faces.end());
      continue;
    }
    out.closed.push_back(std::move(part));
  }
  std::sort(rest.begin(), rest.end());
  out.rest = submesh(mesh, rest);
  return out;
}

}  // namespace geom
