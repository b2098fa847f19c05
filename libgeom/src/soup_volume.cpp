// SPDX-License-Identifier: GPL-3.0-or-later
// Triangle-soup shadow volumes: per-triangle volumes summed, shared sides cancelled by their
// multiplicity (see soup_volume.hpp).
#include "geom/soup_volume.hpp"

#include <algorithm>
#include <cstdlib>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <glm/geometric.hpp>

namespace geom {

SoupEdges build_soup_edges(const Mesh& mesh) {
  // (smaller vertex << 32 | larger vertex, use) per half-edge, sorted by edge.
  std::vector<std::pair<uint64_t, uint32_t>> half_edges;
  half_edges.reserve(mesh.indices.size());
  for (uint32_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* v = &mesh.indices[3 * f];
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = v[k], b = v[(k + 1) % 3];
      const uint64_t key = (uint64_t{std::min(a, b)} << 32) | std::max(a, b);
      half_edges.emplace_back(key, 2 * f + (a > b ? 1u : 0u));
    }
  }
  tbb::parallel_sort(half_edges.begin(), half_edges.end());
  SoupEdges out;
  out.uses.reserve(half_edges.size());
  for (size_t i = 0; i < half_edges.size(); ++i) {
    const uint64_t key = half_edges[i].first;
    if (i == 0 || key != half_edges[i - 1].first) {
      out.v0.push_back(static_cast<uint32_t>(key >> 32));
      out.v1.push_back(static_cast<uint32_t>(key));
      out.first.push_back(static_cast<uint32_t>(out.uses.size()));
    }
    out.uses.push_back(half_edges[i].second);
  }
  out.first.push_back(static_cast<uint32_t>(out.uses.size()));
  return out;
}

std::vector<int8_t> turn_faces_to_light(const Mesh& mesh, glm::dvec4 light_object) {
  std::vector<int8_t> turn(mesh.face_count());
  const glm::dvec3 l(light_object);
  const double w = light_object.w;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, turn.size(), 16384),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t f = r.begin(); f != r.end(); ++f) {
                        const glm::dvec3& a = mesh.positions[mesh.indices[3 * f]];
                        const glm::dvec3& b = mesh.positions[mesh.indices[3 * f + 1]];
                        const glm::dvec3& c = mesh.positions[mesh.indices[3 * f + 2]];
                        const double facing = glm::dot(glm::cross(b - a, c - a), l - w * a);
                        turn[f] = facing > 0.0 ? 1 : (facing < 0.0 ? -1 : 0);
                      }
                    });
  return turn;
}

int edge_multiplicity(const SoupEdges& edges, std::span<const int8_t> turn, size_t e) {
  int m = 0;
  for (uint32_t i = edges.first[e]; i < edges.first[e + 1]; ++i) {
    const uint32_t use = edges.uses[i];
    const int t = turn[use / 2];
    m += (use & 1u) ? -t : t;
  }
  return m;
}

namespace {

void push_triangle(std::vector<uint32_t>& out, uint32_t a, uint32_t b, uint32_t c) {
  out.insert(out.end(), {a, b, c});
}

// Side triangles of the edges [begin, end): per unit of multiplicity one quad running
// against the turned faces (as build_shadow_volume's sides run against the lit faces).
void append_sides(const SoupEdges& edges, std::span<const int8_t> turn, size_t begin, size_t end,
                  uint32_t n, bool apex, std::vector<uint32_t>& out) {
  for (size_t e = begin; e < end; ++e) {
    const int m = edge_multiplicity(edges, turn, e);
    if (m == 0) continue;
    // Turned faces run v0 -> v1 (m > 0): the side runs v1 -> v0.
    const uint32_t a = m > 0 ? edges.v1[e] : edges.v0[e];
    const uint32_t b = m > 0 ? edges.v0[e] : edges.v1[e];
    for (int k = std::abs(m); k > 0; --k) {
      if (apex) {
        push_triangle(out, a, b, n);
      } else {
        push_triangle(out, a, b, b + n);
        push_triangle(out, a, b + n, a + n);
      }
    }
  }
}

}  // namespace

VolumeGeometry build_soup_shadow_volume(const Mesh& mesh, const SoupEdges& edges,
                                        glm::dvec4 light_object,
                                        const std::optional<VolumeEnd>& end) {
  VolumeGeometry out;
  const uint32_t n = static_cast<uint32_t>(mesh.positions.size());
  const bool apex = volume_has_apex(light_object, end);
  out.positions = volume_positions(mesh, light_object, end);
  const std::vector<int8_t> turn = turn_faces_to_light(mesh, light_object);

  // Sides per fixed chunk of edges, concatenated in order: deterministic whatever the threads.
  constexpr size_t kChunk = 65536;
  const size_t chunk_count = (edges.edge_count() + kChunk - 1) / kChunk;
  std::vector<std::vector<uint32_t>> sides(chunk_count);
  tbb::parallel_for(size_t{0}, chunk_count, [&](size_t c) {
    append_sides(edges, turn, c * kChunk, std::min(edges.edge_count(), (c + 1) * kChunk), n, apex,
                 sides[c]);
  });
  for (const std::vector<uint32_t>& part : sides) {
    out.side_indices.insert(out.side_indices.end(), part.begin(), part.end());
  }

  for (uint32_t f = 0; f < mesh.face_count(); ++f) {
    if (turn[f] == 0) continue;
    const uint32_t a = mesh.indices[3 * f];
    uint32_t b = mesh.indices[3 * f + 1], c = mesh.indices[3 * f + 2];
    if (turn[f] < 0) std::swap(b, c);
    push_triangle(out.front_cap_indices, a, b, c);
    if (!apex) push_triangle(out.back_cap_indices, a + n, c + n, b + n);
  }
  return out;
}

}  // namespace geom
