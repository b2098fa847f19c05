// SPDX-License-Identifier: GPL-3.0-or-later
// The repair pipeline. The soup steps (weld, drop degenerate and duplicate faces, keep the
// largest part) and the final checks are plain C++ here; orienting the soup and every
// half-edge step are CGAL calls in cgal/repair_cgal.cpp.
#include "geom/repair.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "cgal/alpha_wrap.hpp"
#include "cgal/repair_cgal.hpp"
#include "geom/fidelity.hpp"
#include "geom/union_find.hpp"
#include "geom/validate.hpp"
#include "geom/weld.hpp"
#include "half_edges.hpp"

namespace geom {
namespace {

// Split copies of a vertex are pulled apart by this fraction of the diagonal (capped by a
// fraction of their shortest edge) so that a position-based check sees them as distinct.
constexpr double kSeparation = 1e-7;

std::string format_count(size_t count, const char* what) {
  return std::to_string(count) + " " + what;
}

// Keeps only referenced vertices, in first-use order; returns how many were dropped.
size_t compact_vertices(Mesh& mesh) {
  std::vector<uint32_t> new_index(mesh.positions.size(), UINT32_MAX);
  std::vector<glm::dvec3> positions;
  for (uint32_t& i : mesh.indices) {
    if (new_index[i] == UINT32_MAX) {
      new_index[i] = static_cast<uint32_t>(positions.size());
      positions.push_back(mesh.positions[i]);
    }
    i = new_index[i];
  }
  const size_t dropped = mesh.positions.size() - positions.size();
  mesh.positions = std::move(positions);
  return dropped;
}

// How many faces use the edge of each half-edge, counting the faces keep[f] keeps.
std::vector<uint32_t> edge_use_counts(const Mesh& mesh, const std::vector<uint8_t>& keep) {
  const half_edges::EdgeBuckets buckets =
      half_edges::bucket_edges(mesh.indices.data(), mesh.face_count(), mesh.positions.size(),
                               [&](uint32_t f) { return keep[f] == 0; });
  std::vector<uint32_t> uses(mesh.indices.size(), 0);
  half_edges::for_each_edge(buckets, [&](const uint64_t* run, const uint64_t* run_end) {
    for (const uint64_t* e = run; e < run_end; ++e) {
      uses[half_edges::entry_halfedge(*e)] = static_cast<uint32_t>(run_end - run);
    }
  });
  return uses;
}

struct FaceDrops {
  size_t degenerate = 0;  // a repeated corner
  size_t duplicate = 0;   // same corners as a kept face
  size_t internal = 0;    // both copies of a wall between two volumes
};

// Drops faces with a repeated corner (zero area by construction) and faces with the same
// three corners as an earlier face. A face stored twice with opposite windings whose every
// edge has four or more faces is a wall between two volumes (two tetrahedra glued on a
// face): both copies go, which leaves the union's surface. Collinear faces with three
// distinct corners stay: CGAL collapses them on the half-edge mesh without opening a hole.
FaceDrops drop_degenerate_and_duplicates(Mesh& mesh) {
  struct KeyHash {
    size_t operator()(const std::array<uint32_t, 3>& k) const {
      uint64_t h = k[0];
      h = h * 0x9e3779b97f4a7c15ull ^ k[1];
      h = h * 0x9e3779b97f4a7c15ull ^ k[2];
      return static_cast<size_t>(h ^ (h >> 29));
    }
  };
  FaceDrops drops;
  const size_t n = mesh.face_count();
  std::vector<uint8_t> keep(n, 1);
  std::unordered_map<std::array<uint32_t, 3>, uint32_t, KeyHash> first;  // corners -> face
  first.reserve(n);
  std::vector<uint32_t> first_of(n, UINT32_MAX);  // duplicate -> the face it repeats
  for (uint32_t f = 0; f < n; ++f) {
    const uint32_t* t = &mesh.indices[3 * f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      keep[f] = 0;
      ++drops.degenerate;
      continue;
    }
    std::array<uint32_t, 3> key = {t[0], t[1], t[2]};
    std::sort(key.begin(), key.end());
    auto [it, inserted] = first.emplace(key, f);
    if (!inserted) first_of[f] = it->second;
  }
  const std::vector<uint32_t> edge_uses = edge_use_counts(mesh, keep);  // of faces not degenerate
  // The winding of a face relative to the one it repeats: same cyclic order or not.
  auto same_winding = [&](uint32_t f, uint32_t g) {
    const uint32_t* a = &mesh.indices[3 * f];
    const uint32_t* b = &mesh.indices[3 * g];
    for (int k = 0; k < 3; ++k) {
      if (b[k] == a[0]) return b[(k + 1) % 3] == a[1];
    }
    return false;
  };
  std::vector<uint8_t> internal(n, 0);  // indexed by the first face of a group
  for (uint32_t f = 0; f < n; ++f) {
    if (first_of[f] == UINT32_MAX) continue;
    const uint32_t g = first_of[f];
    if (same_winding(f, g)) continue;
    bool wall = true;
    for (uint32_t k = 0; k < 3; ++k) wall = wall && edge_uses[3 * g + k] >= 4;
    if (wall) internal[g] = 1;
  }
  for (uint32_t f = 0; f < n; ++f) {
    if (!keep[f]) continue;
    const uint32_t g = first_of[f] == UINT32_MAX ? f : first_of[f];
    if (internal[g]) {
      keep[f] = 0;
      ++drops.internal;
    } else if (g != f) {
      keep[f] = 0;
      ++drops.duplicate;
    }
  }
  std::vector<uint32_t> kept;
  kept.reserve(mesh.indices.size());
  for (uint32_t f = 0; f < n; ++f) {
    if (keep[f]) kept.insert(kept.end(), &mesh.indices[3 * f], &mesh.indices[3 * f + 3]);
  }
  mesh.indices = std::move(kept);
  return drops;
}

// Edge-connected components of faces (union-find over shared undirected edges).
std::vector<uint32_t> face_components(const Mesh& mesh, size_t& count) {
  const size_t n = mesh.face_count();
  UnionFind joined(n);
  const half_edges::EdgeBuckets buckets = half_edges::bucket_edges(
      mesh.indices.data(), n, mesh.positions.size(), [](uint32_t) { return false; });
  half_edges::for_each_edge(buckets, [&](const uint64_t* run, const uint64_t* run_end) {
    const uint32_t first_face = half_edges::entry_halfedge(*run) / 3;
    for (const uint64_t* e = run + 1; e < run_end; ++e) {
      joined.unite(first_face, half_edges::entry_halfedge(*e) / 3);
    }
  });
  std::vector<uint32_t> label(n), id(n, UINT32_MAX);
  count = 0;
  for (uint32_t f = 0; f < n; ++f) {
    const uint32_t r = joined.find(f);
    if (id[r] == UINT32_MAX) id[r] = static_cast<uint32_t>(count++);
    label[f] = id[r];
  }
  return label;
}

// Keeps the component with the most faces; returns (components dropped, faces dropped).
std::pair<size_t, size_t> keep_largest_component(Mesh& mesh) {
  size_t count = 0;
  const std::vector<uint32_t> label = face_components(mesh, count);
  if (count <= 1) return {0, 0};
  std::vector<size_t> size(count, 0);
  for (uint32_t l : label) ++size[l];
  const uint32_t largest =
      static_cast<uint32_t>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<uint32_t> kept;
  for (size_t f = 0; f < label.size(); ++f) {
    if (label[f] == largest)
      kept.insert(kept.end(), &mesh.indices[3 * f], &mesh.indices[3 * f + 3]);
  }
  const size_t dropped_faces = mesh.face_count() - kept.size() / 3;
  mesh.indices = std::move(kept);
  return {count - 1, dropped_faces};
}

// orient_polygon_soup splits non-manifold vertices into copies at one position; a check that
// judges connectivity by position would join them again. Each copy moves a hair towards the
// centre of its own fan, which separates fans that only touched. Returns vertices moved.
size_t separate_coincident_vertices(Mesh& mesh, bool float_positions) {
  const WeldResult groups = weld(mesh, 0.0);
  if (groups.merged_vertex_count == 0) return 0;
  std::vector<uint32_t> group_size(groups.mesh.positions.size(), 0);
  for (uint32_t g : groups.remap) ++group_size[g];
  const double diagonal = compute_bounds(mesh).diagonal();
  std::vector<glm::dvec3> neighbour_sum(mesh.positions.size(), glm::dvec3(0.0));
  std::vector<uint32_t> neighbour_count(mesh.positions.size(), 0);
  std::vector<double> shortest(mesh.positions.size(), 1e300);
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.indices[3 * f + k];
      if (group_size[groups.remap[v]] < 2) continue;
      for (int j = 1; j < 3; ++j) {
        const uint32_t w = mesh.indices[3 * f + (k + j) % 3];
        neighbour_sum[v] += mesh.positions[w];
        ++neighbour_count[v];
        shortest[v] = std::min(shortest[v], glm::length(mesh.positions[w] - mesh.positions[v]));
      }
    }
  }
  size_t moved = 0;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    if (group_size[groups.remap[v]] < 2 || neighbour_count[v] == 0) continue;
    const glm::dvec3 p = mesh.positions[v];
    const glm::dvec3 towards = neighbour_sum[v] / double(neighbour_count[v]) - p;
    const double length = glm::length(towards);
    if (!(length > 0.0)) continue;
    const double step = std::min(kSeparation * diagonal, 0.01 * shortest[v]);
    glm::dvec3 q = p + towards * (step / length);
    if (float_positions) q = to_float(q);
    if (q == (float_positions ? to_float(p) : p)) {
      // Below one step of the stored precision: move by the smallest representable amount.
      for (int c = 0; c < 3; ++c) {
        if (towards[c] == 0.0) continue;
        q[c] = float_positions
                   ? std::nextafter(static_cast<float>(p[c]), towards[c] > 0 ? 1e30f : -1e30f)
                   : std::nextafter(p[c], towards[c] > 0 ? 1e300 : -1e300);
      }
    }
    mesh.positions[v] = q;
    ++moved;
  }
  return moved;
}

// Largest move of a bounds corner, as a fraction of the reference diagonal.
double bounds_change(const Bounds& reference, const Bounds& repaired) {
  if (reference.empty() || repaired.empty()) return 0.0;
  const double diagonal = reference.diagonal();
  const double moved = std::max(glm::length(repaired.min - reference.min),
                                glm::length(repaired.max - reference.max));
  return diagonal > 0.0 ? moved / diagonal : (moved > 0.0 ? 1.0 : 0.0);
}

void append(std::string& reason, const std::string& part) {
  if (!reason.empty()) reason += "; ";
  reason += part;
}

// Adds `more` into `steps`: counts of a key already there are summed (a step run again
// after rounding), new keys go at the end.
void merge_steps(std::vector<RepairStep>& steps, const std::vector<RepairStep>& more) {
  for (const RepairStep& step : more) {
    auto it = std::find_if(steps.begin(), steps.end(),
                           [&](const RepairStep& s) { return s.step == step.step; });
    if (it == steps.end()) {
      steps.push_back(step);
    } else {
      it->count += step.count;
    }
  }
}

// Why the input cannot be repaired at all, or empty.
std::string unusable_input(const Mesh& input) {
  if (input.face_count() == 0) return "empty: the mesh has no faces";
  for (uint32_t i : input.indices) {
    if (i >= input.positions.size()) {
      return "index " + std::to_string(i) + " out of range (" +
             std::to_string(input.positions.size()) + " vertices)";
    }
    const glm::dvec3& p = input.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      return "vertex " + std::to_string(i) + " has a non-finite coordinate";
    }
    if (std::abs(p.x) > 3e38 || std::abs(p.y) > 3e38 || std::abs(p.z) > 3e38) {
      return "vertex " + std::to_string(i) + " lies beyond float range";
    }
  }
  return {};
}

// The soup steps: connectivity by position, then faces that cannot be part of a blocker.
// The result is the reference the shape is measured against (internal walls, repeated and
// zero-area faces are no part of a surface).
Mesh clean_soup(const Mesh& input, const RepairOptions& options, bool keep_largest,
                std::vector<RepairStep>& steps) {
  WeldResult welded = weld(input, 0.0);
  steps.push_back({"weld", welded.merged_vertex_count});
  Mesh soup = std::move(welded.mesh);
  // The steps below remove and add faces; shading attributes do not follow them.
  drop_surface_attributes(soup);
  if (options.weld_tolerance > 0.0) {
    WeldResult near = weld(soup, options.weld_tolerance);
    steps.push_back({"weld_tolerance", near.merged_vertex_count});
    soup = std::move(near.mesh);
  }
  const FaceDrops drops = drop_degenerate_and_duplicates(soup);
  steps.push_back({"remove_degenerate", drops.degenerate});
  steps.push_back({"remove_duplicate", drops.duplicate});
  steps.push_back({"remove_internal_faces", drops.internal});
  if (keep_largest) {
    const auto [components, faces] = keep_largest_component(soup);
    steps.push_back({"drop_components", components});
    steps.push_back({"drop_component_faces", faces});
  }
  steps.push_back({"remove_unreferenced_vertices", compact_vertices(soup)});
  return soup;
}

// One run of the CGAL steps on a cleaned soup: orient it, then the half-edge steps (in a
// child process), then split vertex copies pulled apart.
struct Attempt {
  Mesh mesh;
  std::vector<RepairStep> steps;
  cgal::HalfEdgeRepair half_edge;  // its mesh moved into `mesh`
};

Attempt run_cgal_steps(const Mesh& soup, const RepairOptions& options) {
  Attempt attempt;
  cgal::OrientedSoup oriented = cgal::orient_soup(soup);
  attempt.steps.push_back({"orient", oriented.reversed_face_count});
  attempt.steps.push_back({"split_nonmanifold", oriented.duplicated_vertex_count});
  attempt.half_edge = cgal::repair_half_edge_apart(oriented.mesh, options);
  if (!attempt.half_edge.failed_step.empty()) return attempt;
  merge_steps(attempt.steps, attempt.half_edge.steps);
  attempt.mesh = std::move(attempt.half_edge.mesh);
  attempt.steps.push_back({"separate_split_vertices",
                           separate_coincident_vertices(attempt.mesh, options.float_positions)});
  return attempt;
}

// With float output: the mesh as the file will store it. Where rounding breaks it (faces
// that become collinear, surfaces that come to cross), the steps run again on the rounded
// mesh; the new vertices they make are rounded in turn, a few rounds at most.
void settle_to_float(Attempt& attempt, const RepairOptions& options) {
  if (!options.float_positions) return;
  // Only rounding can be blamed for what breaks in it: a result that is no valid blocker
  // in double is rounded and left to the final check, not repaired again.
  const bool valid_in_double = validate(attempt.mesh, {.max_samples = 0}).valid_blocker;
  size_t moved = round_to_float(attempt.mesh);
  size_t rounds = 0;
  for (; valid_in_double && rounds < kSettleRounds && moved > 0; ++rounds) {
    if (validate(attempt.mesh, {.max_samples = 0}).valid_blocker) break;
    std::vector<RepairStep> ignored;
    const Mesh soup = clean_soup(attempt.mesh, options, false, ignored);
    Attempt again = run_cgal_steps(soup, options);
    if (!again.half_edge.failed_step.empty() || again.mesh.face_count() == 0) break;
    merge_steps(attempt.steps, again.steps);
    attempt.mesh = std::move(again.mesh);
    attempt.half_edge = std::move(again.half_edge);
    moved = round_to_float(attempt.mesh);
  }
  attempt.steps.push_back({"round_to_float", moved});
  attempt.steps.push_back({"repair_after_rounding", rounds});
}

// Why the validated attempt is not a valid blocker, from what the steps left and the check.
std::string invalid_reason(const cgal::HalfEdgeRepair& half_edge, const ValidationReport& report,
                           const RepairOptions& options) {
  std::string reason;
  if (half_edge.open_sheet_count > 0) {
    append(reason, "open sheet: cannot bound a volume (" +
                       format_count(half_edge.open_sheet_count, "component(s) left open") + ")");
  }
  if (half_edge.holes_too_large > 0) {
    append(reason, format_count(half_edge.holes_too_large, "hole(s)") +
                       " longer than max_hole_edges (" + std::to_string(options.max_hole_edges) +
                       ") left open");
  }
  if (half_edge.holes_failed > 0) {
    append(reason, format_count(half_edge.holes_failed, "hole(s) CGAL could not triangulate"));
  }
  if (!options.fill_holes && !half_edge.closed) append(reason, "hole filling is off");
  if (half_edge.self_intersection_budget_spent) {
    char text[120];
    std::snprintf(text, sizeof text, "self-intersection removal stopped after its %.1f s budget",
                  options.self_intersection_budget_s);
    append(reason, text);
  }
  // Self-intersections are reported from the final validation: CGAL's count before the
  // split copies are pulled apart also counts faces that merely touch at those copies.
  std::string problems;
  for (const ProblemReport& problem : report.problems) {
    if (!problems.empty()) problems += ", ";
    problems += std::string(problem_name(problem.kind)) + " " + std::to_string(problem.count);
  }
  append(reason, problems.empty() ? "validation fails" : "validation: " + problems);
  if (options.float_positions) append(reason, "as rounded to float for the output format");
  return reason;
}

// How the shape changed beyond what options allow, or empty when it is kept.
std::string shape_reason(const ShapeFidelity& fidelity, const RepairOptions& options) {
  std::string reason;
  char text[200];
  // Which way the distance runs says what happened: new surface far from the input (a
  // patch over a large hole, a refill) or input surface far from the result (dropped).
  if (fidelity.hausdorff > options.max_deviation) {
    const bool added = fidelity.result_to_reference >= fidelity.reference_to_result;
    std::snprintf(text, sizeof text,
                  added ? "the result lies up to %.3f%% of the diagonal from the input (limit "
                          "%.3f%%: surface added or moved, as a patch over a large hole)"
                        : "the input lies up to %.3f%% of the diagonal from the result (limit "
                          "%.3f%%: surface dropped or moved)",
                  100.0 * fidelity.hausdorff, 100.0 * options.max_deviation);
    append(reason, text);
  }
  if (!options.allow_drop && fidelity.dropped_area_share > kMaxDroppedArea) {
    std::snprintf(text, sizeof text,
                  "%.2f%% of the input's area dropped (limit %.0f%%; %zu part(s) gone)",
                  100.0 * fidelity.dropped_area_share, 100.0 * kMaxDroppedArea,
                  fidelity.dropped_parts.size());
    append(reason, text);
  }
  return reason;
}

// The material every face of `mesh` has, or kNoMaterial when they differ.
uint32_t uniform_material(const Mesh& mesh) {
  if (mesh.face_materials.empty()) return kNoMaterial;
  const uint32_t first = mesh.face_materials.front();
  for (uint32_t m : mesh.face_materials) {
    if (m != first) return kNoMaterial;
  }
  return first;
}

// Judges `mesh` (already as stored): the two verdicts and the fidelity to `reference`.
void judge(RepairResult& result, const Mesh& reference, const Bounds& reference_bounds,
           const cgal::HalfEdgeRepair& half_edge, const RepairOptions& options) {
  result.report = validate(result.mesh);
  result.valid_blocker = result.report.valid_blocker;
  result.reason =
      result.valid_blocker ? std::string() : invalid_reason(half_edge, result.report, options);
  result.bounds_change = bounds_change(reference_bounds, compute_bounds(result.mesh));
  result.fidelity = measure_fidelity(reference, result.mesh, options.max_deviation);
  result.shape_reason = shape_reason(result.fidelity, options);
  result.shape_kept = result.shape_reason.empty();
}

// options.wrap: CGAL's alpha wrap of the cleaned soup, rounded and judged like the steps'
// result. Replaces `result` when it gives a valid blocker and the result was none, or the
// wrap keeps the shape, or lies nearer the input.
void wrap_instead(RepairResult& result, const Mesh& reference, const Bounds& reference_bounds,
                  const RepairOptions& options) {
  const double diagonal = reference_bounds.diagonal();
  const double alpha = (options.wrap->alpha > 0.0 ? options.wrap->alpha : kWrapAlpha) * diagonal;
  const double offset =
      (options.wrap->offset > 0.0 ? options.wrap->offset : kWrapOffset) * diagonal;
  RepairResult wrapped;
  wrapped.mesh = cgal::alpha_wrap(reference, alpha, offset);
  wrapped.steps = result.steps;
  wrapped.steps.push_back({"alpha_wrap", wrapped.mesh.face_count()});
  if (options.float_positions) {
    wrapped.steps.push_back({"round_to_float", round_to_float(wrapped.mesh)});
  }
  judge(wrapped, reference, reference_bounds, {.closed = true, .outward = true}, options);
  // A valid result of the steps gives way only to a wrap that is nearer the input.
  const bool better = !result.valid_blocker || wrapped.shape_kept ||
                      wrapped.fidelity.hausdorff < result.fidelity.hausdorff;
  if (!wrapped.valid_blocker || !better) return;
  wrapped.wrapped = true;
  result = std::move(wrapped);
}

}  // namespace

RepairResult repair(const Mesh& input, const RepairOptions& options) {
  RepairResult result;
  result.mesh = input;
  result.reason = unusable_input(input);
  if (!result.reason.empty()) {
    if (input.face_count() == 0) result.report = validate(input);
    return result;
  }
  Mesh soup;
  if (options.float_positions) {
    Mesh rounded = input;  // the input as a float format holds it
    round_to_float(rounded);
    soup = clean_soup(rounded, options, options.keep_largest, result.steps);
  } else {
    soup = clean_soup(input, options, options.keep_largest, result.steps);
  }
  if (soup.face_count() == 0) {
    result.mesh = soup;
    result.reason = "empty: every face is degenerate";
    result.report = validate(soup);
    return result;
  }
  const Bounds reference_bounds = compute_bounds(soup);

  Attempt attempt = run_cgal_steps(soup, options);
  if (!attempt.half_edge.failed_step.empty()) {
    // Nothing past the failed step can be trusted: the input comes back, not a half-repair.
    result.failed_step = attempt.half_edge.failed_step;
    result.reason = "repair step '" + result.failed_step + "' " + attempt.half_edge.failure;
    result.report = validate(input);
    return result;
  }
  settle_to_float(attempt, options);
  merge_steps(result.steps, attempt.steps);
  result.mesh = std::move(attempt.mesh);
  judge(result, soup, reference_bounds, attempt.half_edge, options);
  if (options.wrap && !(result.valid_blocker && result.shape_kept)) {
    wrap_instead(result, soup, reference_bounds, options);
  }
  result.mesh.name = input.name;
  const uint32_t material = uniform_material(input);
  if (material != kNoMaterial)
    result.mesh.face_materials.assign(result.mesh.face_count(), material);
  return result;
}

}  // namespace geom
