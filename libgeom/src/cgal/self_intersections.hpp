// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: the exact-predicate parts of validation, behind a CGAL-free interface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

namespace geom::detail {

// True when a, b and c lie on one line (or coincide), decided exactly (CGAL Epick
// filtered predicates). Preconditions: finite coordinates.
bool exact_collinear(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

struct SelfIntersections {
  size_t pair_count = 0;
  // The lexicographically smallest pairs (f < g), at most the requested number, sorted.
  std::vector<std::pair<uint32_t, uint32_t>> samples;
};

// Counts the unordered pairs of faces that intersect other than in a shared vertex or a
// shared edge, with the semantics of CGAL PMP::self_intersections(): faces sharing an edge
// intersect only when coplanar and folded onto each other; faces sharing one vertex only
// when an opposite edge meets the other face; faces sharing three vertices (duplicates)
// always do. Sharing means the same vertex index, so weld first to judge by position.
// Faces with skip[f] != 0 are left out (degenerate faces: the caller decides). Works on any
// soup (non-manifold, unoriented). `parallel` runs the box intersection on TBB tasks.
// Preconditions: indices in range, coordinates of non-skipped faces finite.
SelfIntersections count_self_intersections(std::span<const glm::dvec3> positions,
                                           std::span<const uint32_t> indices,
                                           std::span<const uint8_t> skip, size_t max_samples,
                                           bool parallel);

// The same pair test between two groups of faces only: faces [0, first_b) against faces
// [first_b, end), pairs (f, g) with f < first_b <= g. For two surfaces that share no vertex
// index (a mesh and a copy of another appended), the pairs where they cross, without the
// cost of testing either against itself.
SelfIntersections count_crossings(std::span<const glm::dvec3> positions,
                                  std::span<const uint32_t> indices, size_t first_b,
                                  size_t max_samples);

}  // namespace geom::detail
