// SPDX-License-Identifier: GPL-3.0-or-later
// Turning a broken mesh into a valid blocker, or saying why that is not possible.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geom/fidelity.hpp"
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
  // The output stores float32 positions (glTF, STL, float PLY): the final check runs on the
  // rounded mesh, and what rounding breaks is repaired again (up to kSettleRounds).
  bool float_positions = false;
  // Shape kept: two-sided Hausdorff distance to the input at most this fraction of the
  // bounding-box diagonal, and at most kMaxDroppedArea of the input's area dropped (unless
  // allow_drop).
  double max_deviation = 0.005;
  bool allow_drop = false;
  // When set and the steps give no valid blocker with the shape kept: CGAL's 3D alpha
  // wrapping of the input instead (when it is valid and the steps' result is not, or it is
  // nearer the input), alpha and offset as fractions of the diagonal (0: the
  // defaults, kWrapAlpha and kWrapOffset). The wrap is closed, manifold, outward and free of
  // self-intersections by construction; its Hausdorff distance is reported like any result.
  struct Wrap {
    double alpha = 0.0;
    double offset = 0.0;
  };
  std::optional<Wrap> wrap;
};

inline constexpr int kSettleRounds = 3;
inline constexpr double kMaxDroppedArea = 0.01;
inline constexpr double kWrapAlpha = 0.01;
inline constexpr double kWrapOffset = 0.002;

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
  // Two verdicts, apart: a valid blocker (geom::validate of `mesh` as the output stores it)
  // and the shape kept (fidelity within max_deviation and the drop limit).
  bool valid_blocker = false;
  std::string reason;  // empty when valid; else why the result is not a valid blocker
  bool shape_kept = false;
  std::string shape_reason;  // empty when kept; else how the shape changed
  ShapeFidelity fidelity;    // against the cleaned input (the kept part with keep_largest)
  bool wrapped = false;      // `mesh` is the alpha wrap (options.wrap)
  // Largest move of a bounding-box corner, as a fraction of the input's diagonal (reported;
  // the Hausdorff distance decides).
  double bounds_change = 0.0;
  ValidationReport report;  // geom::validate of `mesh`, the final check
  // Non-empty when a step crashed or never returned (the half-edge steps run in a child
  // process): its key ("union_crossing_shells"); `mesh` is then the input, unrepaired,
  // and `reason` says how the step ended.
  std::string failed_step;
};

// Runs the repair pipeline (weld, drop degenerate and duplicate faces, orient the soup,
// build a half-edge mesh, stitch borders, fill holes, remove self-intersections, orient
// outward) and validates the result with geom::validate, rounded to float first with
// float_positions (what rounding breaks, the steps repair again). An open sheet that cannot
// bound a volume is left open and reported ("open sheet: cannot bound a volume"), never
// closed into something meaningless. The shape is then measured against the cleaned input
// (geom::measure_fidelity): shape_kept says whether it stayed within max_deviation with at
// most kMaxDroppedArea of the area dropped. Vertices split at non-manifold spots are pulled
// apart by ~1e-7 of the diagonal (at least a float step with float_positions) so a
// position-based check sees them apart. Never fails: empty or non-finite input gives
// valid_blocker false and a reason; a step that crashes or hangs inside CGAL (the half-edge
// steps run in a child process) gives failed_step. The repaired mesh has no normals or uvs
// (its faces are not the input's); its faces keep the material when the input had one.
// A mesh returned unchanged (no faces, non-finite input) keeps its attributes.
RepairResult repair(const Mesh& mesh, const RepairOptions& options = {});

}  // namespace geom
