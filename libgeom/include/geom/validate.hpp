// SPDX-License-Identifier: GPL-3.0-or-later
// Is a mesh a valid shadow-volume blocker? A cheap predicate and a detailed report.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "geom/mesh.hpp"

namespace geom {

// What can be wrong with a blocker. The names are the "kind" strings of the JSON report.
enum class Problem {
  kDegenerateFaces,          // "degenerate_faces": zero area (repeated index or collinear corners)
  kDuplicateFaces,           // "duplicate_faces": same three vertices as an earlier face
  kBoundaryEdges,            // "boundary_edges": edge of exactly one non-degenerate face
  kNonmanifoldEdges,         // "nonmanifold_edges": edge of three or more faces
  kNonmanifoldVertices,      // "nonmanifold_vertices": faces around it form several fans
  kInconsistentOrientation,  // "inconsistent_orientation": edge used twice in one direction
  kInwardOrientation,        // "inward_orientation": shells oriented against their nesting
  kSelfIntersections,        // "self_intersections": pairs of faces that intersect improperly
  kEmpty,                    // "empty": no faces
};
const char* problem_name(Problem problem);

// Where a problem is: an element index (face, vertex, or the edge's first vertex) and
// one or two positions, so a user can find it in a modelling tool.
struct Sample {
  uint32_t element = 0;
  glm::dvec3 position{0.0};
  std::optional<glm::dvec3> position2;  // the other end of an edge, the other face
};

struct ProblemReport {
  Problem kind;
  size_t count = 0;
  std::vector<Sample> samples;  // at most ValidateOptions::max_samples
};

struct ValidationReport {
  std::string name;
  size_t vertex_count = 0;  // as stored
  size_t face_count = 0;
  size_t merged_vertex_count = 0;  // vertices merged by the position weld
  size_t degenerate_face_count = 0;
  size_t duplicate_face_count = 0;
  size_t boundary_edge_count = 0;
  size_t boundary_loop_count = 0;
  size_t nonmanifold_edge_count = 0;
  size_t nonmanifold_vertex_count = 0;
  bool orientation_consistent = false;
  std::optional<bool> outward;         // set only when closed and consistently oriented
  size_t misoriented_shell_count = 0;  // shells whose orientation disagrees with their nesting
  double signed_volume = 0.0;
  size_t component_count = 0;                          // edge-connected components of faces
  std::optional<size_t> self_intersecting_pair_count;  // unset when not checked
  bool valid_blocker = false;
  std::vector<ProblemReport> problems;  // one entry per failing property, in Problem order

  bool closed() const { return boundary_edge_count == 0 && face_count > 0; }
};

struct ValidateOptions {
  bool weld = true;                // judge connectivity by bit-identical position
  bool self_intersections = true;  // the CGAL test, the only super-linear part
  size_t max_samples = 5;
  // Run the self-intersection test on TBB tasks: faster on an idle many-core machine, but
  // about twice the total CPU (CGAL's parallel box split), so off by default (`check`
  // already validates files in parallel). The count is the same either way.
  bool parallel = false;
};

// Full report. Topology is linear in the face count; the self-intersection test uses
// CGAL's box-intersection (exact predicates) on the non-degenerate faces.
// Never fails: any soup yields a report (an empty mesh reports Problem::kEmpty).
// Semantics, after the weld (options.weld; vertex indices in samples are the caller's):
// - degenerate: an index out of range or repeated, a non-finite corner, or exactly collinear
//   corners (a floating-point filter with Shewchuk's bound, CGAL Epick when unsure). Degenerate
//   faces take part in nothing below.
// - duplicate: same vertex set as an earlier face, either orientation. Duplicates still count
//   as edge uses (a copy makes its three edges non-manifold) and as self-intersecting pairs.
// - edges are undirected: boundary = 1 use, non-manifold = 3 or more. boundary_loop_count is
//   the number of connected components of the boundary-edge graph (two holes meeting at a
//   vertex are one loop).
// - non-manifold vertex: its faces form more than one fan when linked only through edges of
//   exactly two uses; the two ends of a non-manifold edge are therefore usually counted too.
// - orientation_consistent: every edge of exactly two uses is used once in each direction
//   (non-manifold edges are not judged here; they are their own problem).
// - signed_volume: sum of tetrahedra against the bounds centre (the enclosed volume when
//   closed and consistent). outward is set when closed, consistent and without non-manifold
//   edges (a non-manifold vertex does not change a volume), per shell (edge-connected
//   component): a shell inside an even number of others (an outer surface) must enclose
//   positive volume, one inside an odd number (a cavity) negative, so the winding number is
//   0 or 1 everywhere; nesting is the winding number of each other shell at a point of this
//   one. kInwardOrientation counts the shells that break it (misoriented_shell_count), one
//   sample each. A zero-volume shell (a face and its reversed twin) is never outward.
// - components: faces joined through shared edges (any number of uses), degenerate excluded.
// - self-intersections: CGAL PMP::self_intersections() semantics on vertex indices (touching
//   in a shared vertex or edge is fine), counted exactly.
ValidationReport validate(const Mesh& mesh, const ValidateOptions& options = {});

// Topology only, no samples: closed, edge- and vertex-manifold, consistently and outwardly
// oriented, no degenerate or duplicate faces (after the exact weld). Does not test
// self-intersections: it is validate(...).valid_blocker without them.
bool is_closed_manifold(const Mesh& mesh);

// One sentence on what the report means for shadows (valid: safe for z-fail volumes;
// otherwise: why, and what it costs, for the renderer casts it as a triangle soup).
std::string shadow_meaning(const ValidationReport& report);

}  // namespace geom
