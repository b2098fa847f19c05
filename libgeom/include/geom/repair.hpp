// SPDX-License-Identifier: GPL-3.0-or-later
// Turning a broken mesh into a valid blocker, or saying why that is not possible.
#pragma once

#include <string>
#include <vector>

#include "geom/mesh.hpp"

namespace geom {

struct RepairOptions {
  double weld_tolerance = 0.0;    // 0: weld bit-identical positions only
  bool fill_holes = true;
  size_t max_hole_edges = 1000;   // larger holes are left open (and reported)
  bool fair_patches = false;      // faired patches can bulge: off by default
  bool remove_self_intersections = true;
  bool keep_largest = false;      // drop every component but the largest (counted)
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
};

// Runs the repair pipeline (weld, drop degenerate and duplicate faces, orient the soup,
// build a half-edge mesh, stitch borders, fill holes, remove self-intersections, orient
// outward) and validates the result. An open sheet that cannot bound a volume is left
// as it is and reported, never closed into something meaningless. Patches stay near
// their holes. Never modifies the input.
RepairResult repair(const Mesh& mesh, const RepairOptions& options = {});

}  // namespace geom
