// SPDX-License-Identifier: GPL-3.0-or-later
// The CGAL half of geom::repair(): orienting the soup and every half-edge step. Internal to
// libgeom; no CGAL type crosses this header, so only repair_cgal.cpp pays CGAL's compile time.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "geom/mesh.hpp"
#include "geom/repair.hpp"

namespace geom::cgal {

struct OrientedSoup {
  Mesh mesh;                           // same faces (some reversed), maybe more vertices
  size_t reversed_face_count = 0;      // faces whose winding orient_polygon_soup flipped
  size_t duplicated_vertex_count = 0;  // copies made to split non-manifold vertices/edges
};

// CGAL::Polygon_mesh_processing::orient_polygon_soup on a welded soup without repeated
// indices. Non-manifold vertices and edges, and edges whose faces cannot agree on a
// winding, are split by duplicating vertices (the copies keep their position).
OrientedSoup orient_soup(const Mesh& soup);

// What the half-edge stage did and what it could not do.
struct HalfEdgeRepair {
  Mesh mesh;
  std::vector<RepairStep> steps;
  size_t holes_too_large = 0;          // boundary loops longer than max_hole_edges, left open
  size_t holes_failed = 0;             // loops CGAL could not triangulate
  size_t open_sheet_count = 0;         // components left open: their patch bounds no volume
  size_t self_intersecting_pairs = 0;  // left after removal (or when removal is off)
  size_t degenerate_faces_left = 0;    // zero-area faces CGAL could not collapse
  bool self_intersection_budget_spent = false;  // removal stopped early (time budget)
  bool closed = false;
  bool outward = false;  // every component encloses positive volume
  // Set when the stage did not finish (repair_half_edge_apart): the step it was in and
  // how it ended ("crashed (signal 11, SIGSEGV)"); `mesh` is then the input.
  std::string failed_step, failure;
};

// Builds a CGAL::Surface_mesh from an oriented soup (a polygon mesh: orient_soup's output)
// and runs: collapse of zero-area faces, stitch_borders, hole filling small to large
// (triangulate_and_refine_hole, faired only with options.fair_patches), undoing patches
// whose component then bounds no volume (an open sheet), remove_self_intersections, and
// outward orientation per shell (orient_to_bound_a_volume). Each step appends a RepairStep.
HalfEdgeRepair repair_half_edge(const Mesh& oriented, const RepairOptions& options);

// repair_half_edge in a child process (sys::run_isolated_traced), so that a crash or an
// endless loop inside CGAL costs only this mesh's repair: the result then names the step
// it happened in (failed_step, failure). Killed after half_edge_time_limit seconds.
HalfEdgeRepair repair_half_edge_apart(const Mesh& oriented, const RepairOptions& options);
double half_edge_time_limit(const RepairOptions& options);

}  // namespace geom::cgal
