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
  kDegenerateFaces,       // "degenerate_faces": zero area (repeated index or collinear corners)
  kDuplicateFaces,        // "duplicate_faces": same three vertices as an earlier face
  kBoundaryEdges,         // "boundary_edges": edge of exactly one non-degenerate face
  kNonmanifoldEdges,      // "nonmanifold_edges": edge of three or more faces
  kNonmanifoldVertices,   // "nonmanifold_vertices": faces around it form several fans
  kInconsistentOrientation,  // "inconsistent_orientation": edge used twice in one direction
  kInwardOrientation,     // "inward_orientation": closed, consistent, negative volume
  kSelfIntersections,     // "self_intersections": pairs of faces that intersect improperly
  kEmpty,                 // "empty": no faces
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
  size_t vertex_count = 0;      // as stored
  size_t face_count = 0;
  size_t merged_vertex_count = 0;  // vertices merged by the position weld
  size_t degenerate_face_count = 0;
  size_t duplicate_face_count = 0;
  size_t boundary_edge_count = 0;
  size_t boundary_loop_count = 0;
  size_t nonmanifold_edge_count = 0;
  size_t nonmanifold_vertex_count = 0;
  bool orientation_consistent = false;
  std::optional<bool> outward;  // set only when closed and consistently oriented
  double signed_volume = 0.0;
  size_t component_count = 0;   // edge-connected components of faces
  std::optional<size_t> self_intersecting_pair_count;  // unset when not checked
  bool valid_blocker = false;
  std::vector<ProblemReport> problems;  // one entry per failing property, in Problem order

  bool closed() const { return boundary_edge_count == 0 && face_count > 0; }
};

struct ValidateOptions {
  bool weld = true;                // judge connectivity by bit-identical position
  bool self_intersections = true;  // the CGAL test, the only super-linear part
  size_t max_samples = 5;
};

// Full report. Topology is linear in the face count; the self-intersection test uses
// CGAL's box-intersection (exact predicates) on the non-degenerate faces.
// Never fails: any soup yields a report (an empty mesh reports Problem::kEmpty).
ValidationReport validate(const Mesh& mesh, const ValidateOptions& options = {});

// Topology only, no samples: closed, edge- and vertex-manifold, consistently and outwardly
// oriented, no degenerate faces. Does not test self-intersections.
bool is_closed_manifold(const Mesh& mesh);

// One sentence on what the report means for shadows (valid: safe for z-fail volumes;
// otherwise: receiver only until repaired, and why).
std::string shadow_meaning(const ValidationReport& report);

}  // namespace geom
