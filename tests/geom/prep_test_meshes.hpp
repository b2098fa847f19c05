// SPDX-License-Identifier: GPL-3.0-or-later
// Small procedural meshes and checks shared by the adjacency, silhouette, shadow-volume and
// k-d split tests and by bench_prep.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "geom/mesh.hpp"

namespace prep_test {

// Regular tetrahedron corner at the origin, faces counter-clockwise from outside.
inline geom::Mesh tetrahedron() {
  geom::Mesh m;
  m.name = "tetrahedron";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}

// Cube [-1, 1]^3: vertex i has x = bit 0, y = bit 1, z = bit 2 (0 -> -1, 1 -> +1).
inline geom::Mesh cube() {
  geom::Mesh m;
  m.name = "cube";
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({(i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0});
  // Each quad counter-clockwise seen from outside, split along its first diagonal.
  const uint32_t quads[6][4] = {
      {1, 3, 7, 5},  // +x
      {0, 4, 6, 2},  // -x
      {2, 6, 7, 3},  // +y
      {0, 1, 5, 4},  // -y
      {4, 5, 7, 6},  // +z
      {0, 2, 3, 1},  // -z
  };
  for (const auto& q : quads) {
    m.indices.insert(m.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  }
  return m;
}

// Torus around +z: nu segments around the main ring, nv around the tube; 2*nu*nv triangles,
// closed, outward. Radii R and r, centred at `centre`.
inline geom::Mesh torus(uint32_t nu, uint32_t nv, double R = 1.0, double r = 0.35,
                        glm::dvec3 centre = glm::dvec3(0.0)) {
  geom::Mesh m;
  m.name = "torus";
  m.positions.reserve(size_t(nu) * nv);
  const double two_pi = 6.283185307179586;
  for (uint32_t i = 0; i < nu; ++i) {
    const double u = two_pi * i / nu;
    for (uint32_t j = 0; j < nv; ++j) {
      const double v = two_pi * j / nv;
      const double rr = R + r * std::cos(v);
      m.positions.push_back(centre +
                            glm::dvec3(rr * std::cos(u), rr * std::sin(u), r * std::sin(v)));
    }
  }
  m.indices.reserve(size_t(nu) * nv * 6);
  for (uint32_t i = 0; i < nu; ++i) {
    const uint32_t i1 = (i + 1) % nu;
    for (uint32_t j = 0; j < nv; ++j) {
      const uint32_t j1 = (j + 1) % nv;
      const uint32_t a = i * nv + j, b = i1 * nv + j, c = i1 * nv + j1, d = i * nv + j1;
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  }
  return m;
}

// Flat n x n grid of unit quads in the z = 0 plane, facing +z (open).
inline geom::Mesh grid(uint32_t n) {
  geom::Mesh m;
  m.name = "grid";
  for (uint32_t y = 0; y <= n; ++y)
    for (uint32_t x = 0; x <= n; ++x) m.positions.push_back({double(x), double(y), 0.0});
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      const uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  return m;
}

// Directed-edge balance of a triangle list over position keys: 0 when every directed edge
// (p, q) is matched by as many (q, p), i.e. the surface is closed and consistently oriented.
// Positions compare by their exact float bits, so this checks the geometry as uploaded.
inline size_t unmatched_directed_edges(const std::vector<glm::vec4>& positions,
                                       const std::vector<std::vector<uint32_t>>& lists) {
  // Canonical id per distinct position (exact float bits, -0 folded onto +0), then a
  // balance per undirected pair of ids.
  struct PointHash {
    size_t operator()(const std::pair<uint64_t, uint64_t>& k) const {
      return std::hash<uint64_t>()(k.first * 0x9e3779b97f4a7c15ull ^ k.second);
    }
  };
  std::unordered_map<std::pair<uint64_t, uint64_t>, uint32_t, PointHash> ids;
  std::vector<uint32_t> id_of(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    const glm::vec4 p = positions[i] + glm::vec4(0.0f);
    const std::pair<uint64_t, uint64_t> k{
        (uint64_t(std::bit_cast<uint32_t>(p.x)) << 32) | std::bit_cast<uint32_t>(p.y),
        (uint64_t(std::bit_cast<uint32_t>(p.z)) << 32) | std::bit_cast<uint32_t>(p.w)};
    id_of[i] = ids.emplace(k, uint32_t(ids.size())).first->second;
  }
  std::unordered_map<uint64_t, long> balance;
  for (const auto& list : lists)
    for (size_t t = 0; t + 2 < list.size(); t += 3)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = id_of[list[t + k]], b = id_of[list[t + (k + 1) % 3]];
        if (a == b) continue;  // a zero-length edge (both corners at one point) has no direction
        if (a < b)
          ++balance[(uint64_t(a) << 32) | b];
        else
          --balance[(uint64_t(b) << 32) | a];
      }
  size_t bad = 0;
  for (const auto& [k, v] : balance) bad += size_t(std::abs(v));
  return bad;
}

// Signed volume of a closed triangle surface whose points at infinity (w = 0) are replaced
// by `origin + far * xyz` for point lights (origin = light) or `p + far * xyz` style: the
// caller passes the finite stand-in through `finite`.
template <class Finite>
double signed_volume(const std::vector<glm::vec4>& positions,
                     const std::vector<std::vector<uint32_t>>& lists, Finite finite) {
  double v = 0.0;
  for (const auto& list : lists)
    for (size_t t = 0; t + 2 < list.size(); t += 3) {
      const glm::dvec3 a = finite(positions[list[t]]);
      const glm::dvec3 b = finite(positions[list[t + 1]]);
      const glm::dvec3 c = finite(positions[list[t + 2]]);
      v += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
  return v;
}

}  // namespace prep_test
