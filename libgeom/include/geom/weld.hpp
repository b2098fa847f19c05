// SPDX-License-Identifier: GPL-3.0-or-later
// Merging vertices that share a position.
#pragma once

#include <cstdint>
#include <vector>

#include "geom/mesh.hpp"

namespace geom {

struct WeldResult {
  Mesh mesh;                       // same faces, indices into the merged vertices
  std::vector<uint32_t> remap;     // old vertex -> new vertex
  size_t merged_vertex_count = 0;  // input vertices minus output vertices
};

// tolerance == 0: vertices with bit-identical positions (-0.0 == +0.0) become one; the
// first occurrence keeps its position. tolerance > 0: vertices closer than `tolerance`
// (Euclidean) merge, clustered greedily on a grid of that cell size. Unreferenced
// vertices are kept, so vertex counts stay comparable. Linear expected time.
WeldResult weld(const Mesh& mesh, double tolerance = 0.0);

}  // namespace geom
