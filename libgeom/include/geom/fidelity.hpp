// SPDX-License-Identifier: GPL-3.0-or-later
// How far a repaired mesh is from the one it was made from: the two-sided Hausdorff
// distance, the change of volume and area, and the parts of the input it no longer covers.
#pragma once

#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "geom/mesh.hpp"

namespace geom {

// An edge-connected part of the reference whose surface the result no longer covers.
struct DroppedPart {
  size_t face_count = 0;
  double area_share = 0.0;   // of the reference's total area
  glm::dvec3 position{0.0};  // a point of it, to find it in a modelling tool
};

// Distances are fractions of the reference's bounding-box diagonal.
struct ShapeFidelity {
  double hausdorff = 0.0;  // two-sided: the larger of the next two
  double reference_to_result = 0.0;
  double result_to_reference = 0.0;
  double error_bound = 0.0;  // each distance is within this of the true one
  // Relative changes (result - reference) / reference; volume only when both are closed.
  std::optional<double> volume_change;
  double area_change = 0.0;
  // The reference's area (share of the total) farther than `tolerance` from the result,
  // and its parts of which most is that far (each listed).
  double dropped_area_share = 0.0;
  std::vector<DroppedPart> dropped_parts;
};

// Measures `result` against `reference` (any triangle soups: non-manifold, open, crossing).
// The Hausdorff distances are CGAL's bounded-error ones, to within a tenth of `tolerance`
// (a fraction of the diagonal); a reference face counts as dropped when its corners and
// centroid all lie farther than `tolerance` from the result. An empty mesh on either side
// gives a distance of 1 (the whole diagonal).
ShapeFidelity measure_fidelity(const Mesh& reference, const Mesh& result, double tolerance);

}  // namespace geom
