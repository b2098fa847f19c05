// SPDX-License-Identifier: GPL-3.0-or-later
// Turning a broken mesh into a valid blocker, or saying why that is not possible.
#pragma once

#include <string>
#include <vector>

#include "geom/mesh.hpp"
#include "geom/validate.hpp"

namespace geom {

struct RepairOptions {
  double weld_tolerance = 0.0;  // 0: weld bit-identical positions only
  bool fill_holes = true;
  size_t max_hole_edges = 1000;  // larger holes are left open (and reported)
  bool fair_patches = false;     // faired patches can bulge: off by default
  bool remove_self_intersections = true;
  // Wall-clock budget of self-intersection removal (all rounds of one attempt together; the
  // enveloped second attempt, when the first does not settle, gets it again): once spent,
  // CGAL is stopped before its next region and what is left is reported, never unbounded.
  // Each autorefinement (run in a child process) is killed past the same number of seconds.
  double self_intersection_budget_s = 5.0;
  // When > 0, self-intersection removal keeps a remeshed region only if it lies within this
  // fraction of the bounding-box diagonal of the surface it replaces (CGAL's polyhedral
  // envelope): the shape cannot move, but removal is slower and fixes fewer crossings.
  double self_intersection_envelope = 0.0;
  bool keep_largest = false;  // drop every component but the largest (counted)
};

// One thing repair did, with how many elements it touched. `step` is a stable key
// ("weld", "remove_degenerate", "remove_duplicate", "orient", "stitch", "fill_holes",
// "fill_hole_faces", "remove_self_intersections", "orient_outward", "drop_components", ...).
struct RepairStep {
  std::string step;
  size_t count = 0;
};

struct RepairResult {
  Mesh mesh;
  std::vector<RepairStep> steps;
  bool valid_blocker = false;
  std::string reason;  // empty when valid; else why the result is not a valid blocker
  // Largest move of a bounding-box corner, as a fraction of the input's diagonal (of the
  // kept part with keep_largest). Above 0.01 the result is not called valid.
  double bounds_change = 0.0;
  ValidationReport report;  // geom::validate of `mesh`, the final check
  // Non-empty when a step crashed or never returned (the half-edge steps run in a child
  // process): its key ("union_crossing_shells"); `mesh` is then the input, unrepaired,
  // and `reason` says how the step ended.
  std::string failed_step;
};

// Runs the repair pipeline (weld, drop degenerate and duplicate faces, orient the soup,
// build a half-edge mesh, stitch borders, fill holes, remove self-intersections, orient
// outward) and validates the result with geom::validate. An open sheet that cannot bound
// a volume is left open and reported ("open sheet: cannot bound a volume"), never closed
// into something meaningless. Patches stay near their holes: a bounds change over 1% of
// the diagonal makes the result invalid. Vertices split at non-manifold spots are pulled
// apart by ~1e-7 of the diagonal so a position-based check sees them apart. Never fails:
// empty or non-finite input gives valid_blocker false and a reason; a step that crashes
// or hangs inside CGAL (the half-edge steps run in a child process) gives failed_step.
// The repaired mesh has no surface attributes (normals, uvs, face materials): its faces are
// not the input's. A mesh returned unchanged (no faces, non-finite input) keeps them.
RepairResult repair(const Mesh& mesh, const RepairOptions& options = {});

}  // namespace geom
