// SPDX-License-Identifier: GPL-3.0-or-later
// A shadow-volume cap from its boundary alone. A cap closes a volume where every vertex of
// the caster's light-facing faces is projected from the light onto one plane (a clamped end,
// or infinity); there the faces cover, with multiplicity, exactly the region whose winding
// number the projected silhouette loops give (each face is front-facing, so the projection
// counts every preimage +1). Any set of triangles on that plane whose boundary is those
// loops closes the volume to the same stencil counts, and an ear-clipped loop needs n - 2
// triangles where the faces inside it are usually several times more.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

namespace geom {

// The closed walks that directed edges (from, to) form, as vertex sequences (the edge from
// each vertex to the next, and from the last to the first); nullopt when they form none (a
// vertex entered and left a different number of times). At a vertex several walks pass
// through, the walks are split there.
std::optional<std::vector<std::vector<uint32_t>>> closed_walks(
    std::span<const std::pair<uint32_t, uint32_t>> edges);

// Triangles (index triples in the loop's order) whose sum has `loop` as its boundary: any
// loop gives such a set, so the cap is closed whatever the input. Ears are cut where the
// loop turns with its own orientation (`points`, indexed by vertex) and holds no other
// vertex, so a simple loop gets a triangulation of its inside that covers every point once;
// where no ear is left (a loop that crosses itself) the next vertex is cut anyway.
void ear_clip(std::span<const uint32_t> loop, std::span<const glm::dvec2> points,
              std::vector<uint32_t>& triangles);

}  // namespace geom
