// SPDX-License-Identifier: GPL-3.0-or-later
// The edge-connected pieces of a closed blocker, and which of them are convex: a convex
// piece's shadow volume holds a point at most once, which bounds the stencil counts.
#pragma once

#include <cstdint>
#include <vector>

#include "geom/adjacency.hpp"
#include "geom/face_groups.hpp"
#include "geom/mesh.hpp"

namespace geom {

struct Pieces {
  FaceGroups faces;             // per piece, its face ids in face order; pieces by first face
  std::vector<uint8_t> convex;  // per piece
};

// The pieces of `mesh` joined through `adjacency`'s two-sided edges. A piece is convex when
// is_convex says so of it alone, or, for pieces of at most kNearlyConvexFaces faces, when
// every vertex lies behind or within float rounding (1e-6 of the largest coordinate) of
// every face's plane: frusta and spheres written in float fail the exact test by rounding.
inline constexpr size_t kNearlyConvexFaces = 512;
Pieces find_pieces(const Mesh& mesh, const EdgeAdjacency& adjacency);

}  // namespace geom
