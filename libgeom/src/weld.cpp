// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/weld.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include <glm/geometric.hpp>

namespace geom {
namespace {

// Bit pattern of a coordinate with -0.0 folded onto +0.0 (they are the same point).
uint64_t coordinate_bits(double v) {
  return v == 0.0 ? 0u : std::bit_cast<uint64_t>(v);
}

uint64_t mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

// Open addressing over vertex ids keyed by exact position: far faster than
// std::unordered_map for the millions of vertices a scan of a large mesh meets.
std::vector<uint32_t> exact_remap(const std::vector<glm::dvec3>& positions, size_t& out_count) {
  const size_t n = positions.size();
  size_t capacity = 16;
  while (capacity < 2 * n) capacity <<= 1;
  const uint32_t kEmpty = UINT32_MAX;
  std::vector<uint32_t> table(capacity, kEmpty);  // holds the representative's old index
  std::vector<uint32_t> remap(n);
  std::vector<uint32_t> new_index_of(n, kEmpty);
  uint32_t next = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const glm::dvec3& p = positions[i];
    const uint64_t bx = coordinate_bits(p.x), by = coordinate_bits(p.y), bz = coordinate_bits(p.z);
    size_t slot = mix(bx ^ mix(by ^ mix(bz))) & (capacity - 1);
    while (true) {
      const uint32_t rep = table[slot];
      if (rep == kEmpty) {
        table[slot] = i;
        new_index_of[i] = next;
        remap[i] = next++;
        break;
      }
      const glm::dvec3& q = positions[rep];
      if (coordinate_bits(q.x) == bx && coordinate_bits(q.y) == by && coordinate_bits(q.z) == bz) {
        remap[i] = new_index_of[rep];
        break;
      }
      slot = (slot + 1) & (capacity - 1);
    }
  }
  out_count = next;
  return remap;
}

struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  size_t operator()(const CellKey& k) const {
    return mix(static_cast<uint64_t>(k.x) ^
               mix(static_cast<uint64_t>(k.y) ^ mix(static_cast<uint64_t>(k.z))));
  }
};

// Greedy clustering: each vertex joins the first earlier representative within
// `tolerance`, found among the 27 grid cells around it; otherwise it becomes one.
std::vector<uint32_t> tolerance_remap(const std::vector<glm::dvec3>& positions, double tolerance,
                                      size_t& out_count) {
  std::unordered_map<CellKey, std::vector<uint32_t>, CellHash> cells;  // cell -> representatives
  std::vector<uint32_t> remap(positions.size());
  std::vector<uint32_t> representatives;  // new index -> old index
  const double tolerance2 = tolerance * tolerance;
  auto cell_of = [&](const glm::dvec3& p) {
    return CellKey{static_cast<int64_t>(std::floor(p.x / tolerance)),
                   static_cast<int64_t>(std::floor(p.y / tolerance)),
                   static_cast<int64_t>(std::floor(p.z / tolerance))};
  };
  for (uint32_t i = 0; i < positions.size(); ++i) {
    const glm::dvec3& p = positions[i];
    const CellKey c = cell_of(p);
    uint32_t found = UINT32_MAX;
    for (int dx = -1; dx <= 1 && found == UINT32_MAX; ++dx) {
      for (int dy = -1; dy <= 1 && found == UINT32_MAX; ++dy) {
        for (int dz = -1; dz <= 1 && found == UINT32_MAX; ++dz) {
          auto it = cells.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == cells.end()) continue;
          for (uint32_t rep_new : it->second) {
            const glm::dvec3 d = positions[representatives[rep_new]] - p;
            if (glm::dot(d, d) <= tolerance2) {
              found = rep_new;
              break;
            }
          }
        }
      }
    }
    if (found == UINT32_MAX) {
      found = static_cast<uint32_t>(representatives.size());
      representatives.push_back(i);
      cells[c].push_back(found);
    }
    remap[i] = found;
  }
  out_count = representatives.size();
  return remap;
}

}  // namespace

WeldResult weld(const Mesh& mesh, double tolerance) {
  WeldResult result;
  size_t new_count = 0;
  const bool finite_tolerance = tolerance > 0.0 && std::isfinite(tolerance);
  result.remap = finite_tolerance ? tolerance_remap(mesh.positions, tolerance, new_count)
                                  : exact_remap(mesh.positions, new_count);
  result.mesh.name = mesh.name;
  result.mesh.positions.resize(new_count);
  // Representatives are the first occurrences, so writing in reverse leaves theirs.
  for (size_t i = mesh.positions.size(); i-- > 0;) {
    result.mesh.positions[result.remap[i]] = mesh.positions[i];
  }
  // Same faces in the same order: their corner attributes stay as they are.
  result.mesh.normals = mesh.normals;
  result.mesh.uvs = mesh.uvs;
  result.mesh.face_materials = mesh.face_materials;
  result.mesh.indices.resize(mesh.indices.size());
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    result.mesh.indices[i] = result.remap[mesh.indices[i]];
  }
  result.merged_vertex_count = mesh.positions.size() - new_count;
  return result;
}

}  // namespace geom
