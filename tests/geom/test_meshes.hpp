// SPDX-License-Identifier: GPL-3.0-or-later
// Hand-built meshes with known properties, shared by the geometry tests. Every mesh is
// given with its own vertices (shared corners are separate vertices at bit-identical
// positions where a file would store them apart), so the weld is exercised too.
#pragma once

#include <cstdint>

#include "geom/mesh.hpp"

namespace geom::test {

// Unit cube [0,1]^3: 8 vertices, 12 outward counter-clockwise faces, volume 1.
// Faces 0-1 are z=0, 2-3 z=1, 4-5 y=0, 6-7 y=1, 8-9 x=0, 10-11 x=1.
Mesh make_cube();

// The cube without its two z=1 faces: one boundary loop of 4 edges.
Mesh make_cube_missing_face();

// Two unit cubes, the second moved by (1,1,0): they share only the edge x=y=1 (4 faces
// use it, two per cube); 16 vertices of which 2 weld.
Mesh make_two_cubes_sharing_edge();

// Two closed cones of `segments` sides (apex at the origin, bases at z=-1 and z=+1, radius
// 1, base caps fanned from a centre vertex) touching only at the apex; each cone has
// segments + 2 vertices and 2 * segments faces; the two apexes weld into one.
Mesh make_two_cones_touching(int segments = 6);

// The cube with face 0 wound the other way: its 3 edges are each used twice in one direction.
Mesh make_cube_one_flipped_face();

// The cube with every face reversed: closed, consistent, volume -1.
Mesh make_inside_out_cube();

// Two triangles (separate vertices): one in z=0, one vertical piercing it.
Mesh make_two_intersecting_triangles();

// The cube plus vertex 8 on the middle of edge 0-1 and face 12 = (0, 1, 8): collinear corners.
Mesh make_cube_with_zero_area_face();

// The cube plus face 12 = (0, 0, 1), a triangle using the same vertex twice.
Mesh make_cube_with_repeated_index_face();

// The cube plus face 12, a copy of face 0 (same orientation).
Mesh make_cube_with_duplicate_face();

// One triangle and the same triangle reversed: closed, consistent, zero volume.
Mesh make_triangle_and_reversed_twin();

// A flat n x n grid of unit squares in z=0, two triangles each, counter-clockwise from +z:
// (n+1)^2 vertices, 2 n^2 faces, 4 n boundary edges in one loop.
Mesh make_grid_sheet(int n);

// Tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), outward: volume 1/6.
Mesh make_tetrahedron();

// A closed torus grid: `rings` x `sides` quads, two triangles each (2 * rings * sides faces,
// rings * sides vertices), outward. Large ones are the benchmark mesh.
Mesh make_torus(uint32_t rings, uint32_t sides, double major_radius = 1.0,
                double minor_radius = 0.3);

// A city block as public models store one: `boxes` axis-aligned boxes on a half-unit grid
// within [0,6]^2 x [0,4], overlapping each other, touching along shared faces and edges,
// about half without their floor and some without a wall; one mesh, its boxes apart.
// The same `seed` gives the same block.
Mesh make_box_block(uint32_t seed, int boxes);

// Every vertex scaled by `scale` and then moved by `offset`.
Mesh transformed(Mesh mesh, double scale, const glm::dvec3& offset);

}  // namespace geom::test
