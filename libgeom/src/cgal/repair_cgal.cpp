// SPDX-License-Identifier: GPL-3.0-or-later
// Every CGAL call of geom::repair() lives in this one translation unit: CGAL's templates are
// slow to compile, and the GPL boundary stays visible. The mesh is CGAL::Surface_mesh on the
// Epick kernel (exact predicates, double coordinates: the coordinates a file stores).
#include "cgal/repair_cgal.hpp"

#include "cgal/corefinement.hpp"
#include "cgal/surface_mesh.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iterator>
#include <optional>
#include <utility>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/refine.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/helpers.h>

#include "sys/bytes.hpp"
#include "sys/isolated.hpp"

namespace geom::cgal {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;

// Below this, V / A^1.5 says "no volume": a sphere has 0.094, a cube 0.068, a 1000:1 plate
// about 3.5e-4, a flat sheet closed by a patch lying on itself 0 up to rounding.
constexpr double kSheetVolumeRatio = 1e-5;
// The cubic fallback of triangulate_hole is O(n^3): beyond this many edges only the
// Delaunay search spaces are tried, so a huge hole fails quickly instead of hanging.
constexpr size_t kCubicHoleLimit = 200;
// The envelope of the retried self-intersection removal, as a fraction of the diagonal.
constexpr double kRetryEnvelope = 0.005;
// Open pieces without volume under this fraction of the mesh's area are debris.
constexpr double kDebrisArea = 1e-2;

// remove_self_intersections grows a region around each crossing and smooths or refills it;
// on a mesh with thousands of crossings that runs for minutes. CGAL asks its visitor
// whether to stop before each region: this one says yes once the budget is spent, so the
// step ends with a counted "stopped" instead of running unbounded.
struct BudgetVisitor {
  using Clock = std::chrono::steady_clock;
  Clock::time_point deadline;
  bool* stopped = nullptr;
  bool stop() const {
    if (Clock::now() < deadline) return false;
    *stopped = true;
    return true;
  }
  template <class FaceContainer>
  void status_update(const FaceContainer&) {}
  void start_main_loop() {}
  void end_main_loop() {}
  void start_iteration() {}
  void end_iteration() {}
  void start_component_handling() {}
  void end_component_handling() {}
  void parameters_used(bool, bool, int, double, double, double) {}
};

// A winding reversed by orient_polygon_soup keeps its first corner: (a, b, c) -> (a, c, b).
bool is_reversed(const Triangle& before, const Triangle& after) {
  for (int k = 0; k < 3; ++k) {
    if (after[0] == before[k]) return after[1] != before[(k + 1) % 3];
  }
  return false;
}

size_t count_degenerate_faces(const SurfaceMesh& surface) {
  std::vector<FaceIndex> faces;
  PMP::degenerate_faces(surface, std::back_inserter(faces));
  return faces.size();
}

std::array<Point, 3> corners_of(const SurfaceMesh& surface, FaceIndex f) {
  const HalfedgeIndex h = surface.halfedge(f);
  return {surface.point(surface.source(h)), surface.point(surface.target(h)),
          surface.point(surface.target(surface.next(h)))};
}

// Whether two faces that CGAL reports crossing only touch at one corner they share by
// position (two copies of a split pinch vertex): through that corner, the planes' common
// line leaves each triangle by its opposite edge, so they meet beyond it exactly when an
// opposite edge meets the other triangle.
bool touch_at_a_copy(const SurfaceMesh& surface, FaceIndex f, FaceIndex g) {
  const std::array<Point, 3> a = corners_of(surface, f), b = corners_of(surface, g);
  int shared = 0, i = 0, j = 0;
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) {
      if (a[x] == b[y]) {
        ++shared;
        i = x;
        j = y;
      }
    }
  }
  if (shared != 1) return false;
  const Kernel::Triangle_3 ta(a[0], a[1], a[2]), tb(b[0], b[1], b[2]);
  const Kernel::Segment_3 opposite_a(a[(i + 1) % 3], a[(i + 2) % 3]);
  const Kernel::Segment_3 opposite_b(b[(j + 1) % 3], b[(j + 2) % 3]);
  return !CGAL::do_intersect(opposite_a, tb) && !CGAL::do_intersect(opposite_b, ta);
}

// Pairs of faces that cross, as CGAL finds them, less those that only touch at a copy of a
// split pinch vertex (which the split copies, pulled apart at the end, no longer do).
size_t count_self_intersections(const SurfaceMesh& surface) {
  std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
  PMP::self_intersections(surface, std::back_inserter(pairs));
  return static_cast<size_t>(std::count_if(pairs.begin(), pairs.end(), [&](const auto& pair) {
    return !touch_at_a_copy(surface, pair.first, pair.second);
  }));
}

struct VolumeArea {
  double volume = 0.0;
  double area = 0.0;
};

// Signed volume and area of every edge-connected component (closed ones give true volumes;
// each component is measured about its own first vertex, so far-off origins cost no digits).
std::vector<VolumeArea> component_measures(const SurfaceMesh& surface,
                                           const SurfaceMesh::Property_map<FaceIndex, size_t>& cc,
                                           size_t component_count) {
  std::vector<VolumeArea> measures(component_count);
  std::vector<bool> has_origin(component_count, false);
  std::vector<Point> origins(component_count);
  for (FaceIndex f : surface.faces()) {
    const size_t c = cc[f];
    const HalfedgeIndex h = surface.halfedge(f);
    const Point& a = surface.point(surface.source(h));
    const Point& b = surface.point(surface.target(h));
    const Point& d = surface.point(surface.target(surface.next(h)));
    if (!has_origin[c]) {
      origins[c] = a;
      has_origin[c] = true;
    }
    const Kernel::Vector_3 u = a - origins[c], v = b - origins[c], w = d - origins[c];
    measures[c].volume += CGAL::scalar_product(u, CGAL::cross_product(v, w)) / 6.0;
    measures[c].area += std::sqrt(CGAL::cross_product(b - a, d - a).squared_length()) / 2.0;
  }
  return measures;
}

bool bounds_no_volume(const VolumeArea& m) {
  return m.area <= 0.0 || std::abs(m.volume) <= kSheetVolumeRatio * std::pow(m.area, 1.5);
}

// Closes the hole of border half-edge `h` with a fan about the centroid of its loop, then
// refines the fan: the fallback for a long loop that CGAL's Delaunay search spaces cannot
// triangulate (and the cubic search would take minutes on). The patch stays within the
// loop's bounding box; geom::validate judges it like any other. Returns the new faces.
std::vector<FaceIndex> fan_fill(SurfaceMesh& surface, HalfedgeIndex h) {
  double x = 0.0, y = 0.0, z = 0.0;
  size_t n = 0;
  for (HalfedgeIndex g : CGAL::halfedges_around_face(h, surface)) {
    const Point& p = surface.point(surface.target(g));
    x += p.x();
    y += p.y();
    z += p.z();
    ++n;
  }
  CGAL::Euler::fill_hole(h, surface);
  const HalfedgeIndex spoke = CGAL::Euler::add_center_vertex(h, surface);
  surface.point(surface.target(spoke)) = Point(x / n, y / n, z / n);
  std::vector<FaceIndex> fan;
  for (FaceIndex f : CGAL::faces_around_target(spoke, surface)) fan.push_back(f);
  std::vector<FaceIndex> refined;
  std::vector<VertexIndex> added;
  PMP::refine(surface, fan, std::back_inserter(refined), std::back_inserter(added));
  fan.insert(fan.end(), refined.begin(), refined.end());
  return fan;
}

struct FillOutcome {
  size_t filled = 0;
  size_t patch_faces = 0;
  size_t too_large = 0;
  size_t failed = 0;
  size_t fan_filled = 0;  // of `filled`: closed by the centroid fan fallback
};

// Fills holes from the smallest up: a small hole's patch is the most certain, and filling
// it first never makes a larger one harder. Patch faces are marked in `is_patch`.
FillOutcome fill_holes(SurfaceMesh& surface, const RepairOptions& options,
                       SurfaceMesh::Property_map<FaceIndex, bool>& is_patch) {
  FillOutcome outcome;
  std::vector<HalfedgeIndex> cycles;
  PMP::extract_boundary_cycles(surface, std::back_inserter(cycles));
  std::vector<std::pair<size_t, HalfedgeIndex>> holes;
  for (HalfedgeIndex h : cycles) {
    size_t length = 0;
    for (HalfedgeIndex g : CGAL::halfedges_around_face(h, surface)) {
      (void)g;
      ++length;
    }
    holes.emplace_back(length, h);
  }
  std::sort(holes.begin(), holes.end());
  for (const auto& [length, h] : holes) {
    if (!surface.is_border(h)) continue;  // already closed by an earlier patch
    if (length > options.max_hole_edges) {
      ++outcome.too_large;
      continue;
    }
    std::vector<FaceIndex> faces;
    std::vector<VertexIndex> vertices;
    const bool no_cubic = length > kCubicHoleLimit;
    if (options.fair_patches) {
      PMP::triangulate_refine_and_fair_hole(surface, h, std::back_inserter(faces),
                                            std::back_inserter(vertices),
                                            CGAL::parameters::do_not_use_cubic_algorithm(no_cubic));
    } else {
      PMP::triangulate_and_refine_hole(surface, h, std::back_inserter(faces),
                                       std::back_inserter(vertices),
                                       CGAL::parameters::do_not_use_cubic_algorithm(no_cubic));
    }
    if (faces.empty() && surface.is_border(h)) {
      faces = fan_fill(surface, h);
      outcome.fan_filled += faces.empty() ? 0 : 1;
    }
    if (faces.empty()) {
      ++outcome.failed;
      continue;
    }
    for (FaceIndex f : faces) is_patch[f] = true;
    ++outcome.filled;
    outcome.patch_faces += faces.size();
  }
  return outcome;
}

// Removes the patches of components that bound no volume after filling (a flat sheet
// closed by a copy of itself): such a sheet is reported open, never "repaired".
// Returns the number of such components.
size_t undo_sheet_patches(SurfaceMesh& surface,
                          const SurfaceMesh::Property_map<FaceIndex, bool>& is_patch) {
  auto cc = surface.add_property_map<FaceIndex, size_t>("f:sheet_cc", 0).first;
  const size_t count = PMP::connected_components(surface, cc);
  const std::vector<VolumeArea> measures = component_measures(surface, cc, count);
  std::vector<bool> patched(count, false);
  for (FaceIndex f : surface.faces()) {
    if (is_patch[f]) patched[cc[f]] = true;
  }
  std::vector<bool> sheet(count, false);
  size_t sheets = 0;
  for (size_t c = 0; c < count; ++c) {
    sheet[c] = patched[c] && bounds_no_volume(measures[c]);
    if (sheet[c]) ++sheets;
  }
  if (sheets > 0) {
    std::vector<FaceIndex> to_remove;
    for (FaceIndex f : surface.faces()) {
      if (is_patch[f] && sheet[cc[f]]) to_remove.push_back(f);
    }
    for (FaceIndex f : to_remove) CGAL::Euler::remove_face(surface.halfedge(f), surface);
  }
  surface.remove_property_map(cc);
  return sheets;
}

// The faces of the components whose `chosen` flag equals `want`, as a mesh of their own.
SurfaceMesh extract_components(const SurfaceMesh& surface,
                               const SurfaceMesh::Property_map<FaceIndex, size_t>& cc,
                               const std::vector<bool>& chosen, bool want) {
  std::vector<Point> points;
  std::vector<Triangle> triangles;
  std::vector<size_t> index_of(surface.number_of_vertices() + surface.number_of_removed_vertices(),
                               SIZE_MAX);
  for (FaceIndex f : surface.faces()) {
    if (chosen[cc[f]] != want) continue;
    Triangle t{};
    int k = 0;
    for (VertexIndex v : CGAL::vertices_around_face(surface.halfedge(f), surface)) {
      if (index_of[v.idx()] == SIZE_MAX) {
        index_of[v.idx()] = points.size();
        points.push_back(surface.point(v));
      }
      t[k++] = index_of[v.idx()];
    }
    triangles.push_back(t);
  }
  SurfaceMesh part;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, part);
  return part;
}

// A mesh as bytes and back (run_isolated's channel): its coordinates and corner indices.
void write_mesh(sys::ByteWriter& out, const Mesh& mesh) {
  out.array(mesh.positions);
  out.array(mesh.indices);
}

std::optional<Mesh> read_mesh(sys::ByteReader& in) {
  Mesh mesh;
  mesh.positions = in.array<glm::dvec3>();
  mesh.indices = in.array<uint32_t>();
  if (!in.ok() || mesh.indices.size() % 3 != 0) return std::nullopt;
  for (uint32_t i : mesh.indices) {
    if (i >= mesh.positions.size()) return std::nullopt;
  }
  return mesh;
}

std::vector<uint8_t> to_bytes(const Mesh& mesh) {
  sys::ByteWriter out;
  write_mesh(out, mesh);
  return out.take();
}

std::optional<Mesh> from_bytes(const std::vector<uint8_t>& bytes) {
  sys::ByteReader in(bytes);
  std::optional<Mesh> mesh = read_mesh(in);
  return mesh && in.at_end() ? mesh : std::nullopt;
}

// Closed shells that are each free of self-intersections but cross one another (a handle
// pushed into a body, a part modelled as overlapping boxes) are replaced by their union
// (corefinement, exact): the surface a blocker needs, with the same outer shape. Shells
// that cross nothing stay as they are, so nested cavities survive. The union runs in a
// child process within `seconds` (sys::run_isolated): its preconditions are checked, but
// CGAL 5.5's corefinement has still been seen to crash or loop on touching shells.
// Returns the number of shells merged; 0 leaves `surface` unchanged.
size_t union_crossing_shells(SurfaceMesh& surface, double seconds) {
  if (!CGAL::is_closed(surface)) return 0;
  auto cc = surface.add_property_map<FaceIndex, size_t>("f:union_cc", 0).first;
  const size_t count = PMP::connected_components(surface, cc);
  std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
  PMP::self_intersections(surface, std::back_inserter(pairs));
  std::vector<bool> crossing(count, false);
  bool only_between_shells = !pairs.empty() && count > 1;
  for (const auto& [a, b] : pairs) {
    if (cc[a] == cc[b]) only_between_shells = false;
    crossing[cc[a]] = crossing[cc[b]] = true;
  }
  if (!only_between_shells) {
    surface.remove_property_map(cc);
    return 0;
  }
  SurfaceMesh rest = extract_components(surface, cc, crossing, false);
  std::vector<SurfaceMesh> shells;
  for (size_t c = 0; c < count; ++c) {
    if (!crossing[c]) continue;
    std::vector<bool> one(count, false);
    one[c] = true;
    shells.push_back(extract_components(surface, cc, one, true));
    // Each shell outward on its own: inside the union a shell within another is no cavity.
    PMP::orient(shells.back());
  }
  surface.remove_property_map(cc);
  const size_t merged = shells.size();
  auto work = [&shells]() -> std::optional<std::vector<uint8_t>> {
    std::vector<Mesh> parts;
    for (const SurfaceMesh& shell : shells) parts.push_back(to_mesh(shell, ""));
    std::optional<Mesh> result = union_of_shells(parts);
    if (!result) return std::nullopt;
    return to_bytes(*result);
  };
  const std::optional<std::vector<uint8_t>> bytes = sys::run_isolated(work, seconds);
  const std::optional<Mesh> mesh = bytes ? from_bytes(*bytes) : std::nullopt;
  if (!mesh || mesh->face_count() == 0 ||
      !PMP::is_polygon_soup_a_polygon_mesh(triangles_of(*mesh))) {
    return 0;
  }
  SurfaceMesh result = to_surface_mesh(*mesh);
  CGAL::copy_face_graph(rest, result);
  result.add_property_map<FaceIndex, bool>("f:patch", false);
  surface = std::move(result);
  return merged;
}

double total_area(const SurfaceMesh& surface) {
  double area = 0.0;
  for (FaceIndex f : surface.faces()) area += PMP::face_area(f, surface);
  return area;
}

double diagonal_of(const CGAL::Bbox_3& box) {
  return std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                   CGAL::square(box.zmax() - box.zmin()));
}

// Whether b's corners lie within `fraction` of a's diagonal of a's (repair's bounds measure).
bool bounds_kept(const CGAL::Bbox_3& a, const CGAL::Bbox_3& b, double fraction) {
  double low = 0.0, high = 0.0;
  for (int k = 0; k < 3; ++k) {
    low += CGAL::square(b.min(k) - a.min(k));
    high += CGAL::square(b.max(k) - a.max(k));
  }
  return std::sqrt(std::max(low, high)) <= fraction * diagonal_of(a);
}

bool contains(const CGAL::Bbox_3& outer, const CGAL::Bbox_3& inner) {
  for (int k = 0; k < 3; ++k) {
    if (inner.min(k) < outer.min(k) || outer.max(k) < inner.max(k)) return false;
  }
  return true;
}

// Open pieces that bound no volume, hold under kDebrisArea of the surface's area and lie
// within the rest's bounding box (lone triangles that self-intersection removal leaves
// behind, stray slivers in a file) are removed: they cannot bound a volume, and nothing of
// the shape depends on them. A mesh made only of such pieces keeps them (nothing is left to
// be a blocker). Returns the number of pieces removed.
size_t remove_debris(SurfaceMesh& surface) {
  auto cc = surface.add_property_map<FaceIndex, size_t>("f:debris_cc", 0).first;
  const size_t count = PMP::connected_components(surface, cc);
  const std::vector<VolumeArea> measures = component_measures(surface, cc, count);
  std::vector<bool> open(count, false);
  for (HalfedgeIndex h : surface.halfedges()) {
    if (surface.is_border(h)) open[cc[surface.face(surface.opposite(h))]] = true;
  }
  double total = 0.0;
  for (const VolumeArea& m : measures) total += m.area;
  std::vector<bool> debris(count, false);
  for (size_t c = 0; c < count; ++c) {
    debris[c] = open[c] && bounds_no_volume(measures[c]) && measures[c].area < kDebrisArea * total;
  }
  // Only pieces within the rest's bounding box: one that carries the box is part of the
  // shape (a face of a part stored on its own), whatever its area.
  CGAL::Bbox_3 rest;
  std::vector<CGAL::Bbox_3> boxes(count);
  for (VertexIndex v : surface.vertices()) {
    const HalfedgeIndex h = surface.halfedge(v);
    if (h == SurfaceMesh::null_halfedge()) continue;
    const FaceIndex f = surface.is_border(h) ? surface.face(surface.opposite(h)) : surface.face(h);
    if (f == SurfaceMesh::null_face()) continue;
    (debris[cc[f]] ? boxes[cc[f]] : rest) += surface.point(v).bbox();
  }
  size_t removed = 0;
  for (size_t c = 0; c < count; ++c) {
    debris[c] = debris[c] && contains(rest, boxes[c]);
    removed += debris[c] ? 1 : 0;
  }
  if (removed > 0 && removed < count) {
    std::vector<FaceIndex> faces;
    for (FaceIndex f : surface.faces()) {
      if (debris[cc[f]]) faces.push_back(f);
    }
    for (FaceIndex f : faces) CGAL::Euler::remove_face(surface.halfedge(f), surface);
    surface.collect_garbage();
  } else {
    removed = 0;
  }
  surface.remove_property_map(cc);
  return removed;
}

// A closed surface whose shells cross themselves (a horn grown into the head, a limb
// modelled through the body) is replaced by its outer surface: autorefinement cuts the
// faces along every crossing (exact), then the patches inside the volume are dropped and
// the rest stitched. That keeps the shape where removal cuts a region out and refills it.
// Each shell is first turned to enclose positive volume, since which patches lie inside
// follows the orientation. CGAL 5.5's autorefinement is experimental and segfaults on some
// meshes (corpus beetle-alt.obj), so it runs in a child process (sys::run_isolated) within
// `seconds`. Returns whether it replaced `surface` (then nothing crosses); false leaves it
// unchanged (CGAL failed, or its result lost the shape).
bool autorefine_crossings(SurfaceMesh& surface, double seconds) {
  if (!CGAL::is_closed(surface)) return false;
  auto work = [&surface]() -> std::optional<std::vector<uint8_t>> {
    SurfaceMesh copy = surface;
    auto cc = copy.add_property_map<FaceIndex, size_t>("f:refine_cc", 0).first;
    const size_t count = PMP::connected_components(copy, cc);
    const std::vector<VolumeArea> measures = component_measures(copy, cc, count);
    std::vector<FaceIndex> inward;
    for (FaceIndex f : copy.faces()) {
      if (measures[cc[f]].volume < 0.0) inward.push_back(f);
    }
    copy.remove_property_map(cc);
    if (!inward.empty()) PMP::reverse_face_orientations(inward, copy);
    const std::optional<Mesh> outer = outer_surface(to_mesh(copy, ""));
    if (!outer) return std::nullopt;
    return to_bytes(*outer);
  };
  const std::optional<std::vector<uint8_t>> bytes = sys::run_isolated(work, seconds);
  if (!bytes) return false;
  const std::optional<Mesh> mesh = from_bytes(*bytes);
  if (!mesh || mesh->face_count() == 0) return false;
  if (!PMP::is_polygon_soup_a_polygon_mesh(triangles_of(*mesh))) return false;
  SurfaceMesh refined = to_surface_mesh(*mesh);
  // Cuts along the crossings, rounded to doubles, can leave slivers of zero area.
  if (!CGAL::is_closed(refined) || count_self_intersections(refined) != 0 ||
      count_degenerate_faces(refined) > count_degenerate_faces(surface)) {
    return false;
  }
  // The outer surface keeps the bounding box and most of the area; on a fold that the patch
  // classification misreads it keeps a sliver instead (seen: 10 faces of the cow's 5804).
  if (!bounds_kept(PMP::bbox(surface), PMP::bbox(refined), 1e-3) ||
      total_area(refined) < 0.5 * total_area(surface)) {
    return false;
  }
  // The patch marks do not survive the trip; the refined faces count as the model's own.
  refined.add_property_map<FaceIndex, bool>("f:patch", false);
  surface = std::move(refined);
  return true;
}

// Flips, per shell, every face of shells that enclose negative volume (nested shells are
// judged by nesting: orient_to_bound_a_volume). Returns the number of faces reversed.
size_t orient_outward(SurfaceMesh& surface) {
  std::vector<std::array<VertexIndex, 3>> before;
  before.reserve(surface.number_of_faces());
  for (FaceIndex f : surface.faces()) {
    const HalfedgeIndex h = surface.halfedge(f);
    before.push_back({surface.source(h), surface.target(h), surface.target(surface.next(h))});
  }
  PMP::orient_to_bound_a_volume(surface);
  size_t reversed = 0;
  size_t i = 0;
  for (FaceIndex f : surface.faces()) {
    // After a reversal the corners read (a, c, b) from some start: find a's successor.
    const std::array<VertexIndex, 3>& b = before[i++];
    HalfedgeIndex h = surface.halfedge(f);
    for (int k = 0; k < 3; ++k, h = surface.next(h)) {
      if (surface.source(h) == b[0]) {
        if (surface.target(h) != b[1]) ++reversed;
        break;
      }
    }
  }
  return reversed;
}

bool every_shell_outward(const SurfaceMesh& surface) {
  SurfaceMesh copy = surface;
  auto cc = copy.add_property_map<FaceIndex, size_t>("f:outward_cc", 0).first;
  const size_t count = PMP::connected_components(copy, cc);
  for (const VolumeArea& m : component_measures(copy, cc, count)) {
    if (!(m.volume > 0.0)) return false;
  }
  return count > 0;
}

// What hole filling and self-intersection removal did (fill_and_untangle).
struct Untangled {
  size_t holes_filled = 0, patch_faces = 0, holes_fan_filled = 0;
  size_t holes_too_large = 0, holes_failed = 0;  // of the last filling
  size_t sheets = 0;                             // of the last filling, less the debris
  size_t debris = 0;
  size_t shells_merged = 0, refined = 0, self_intersections_fixed = 0;
  bool budget_spent = false;
};

// Fills holes, then resolves crossings (union of crossing shells, autorefinement, and what
// is left by CGAL's removal, its refills held within `envelope` when positive). Removal
// cuts faces out and refills the cut: up to three rounds of filling and removal settle most
// of what the first leaves. Then the debris goes. Patch faces are marked in the "f:patch" map.
Untangled fill_and_untangle(SurfaceMesh& surface, const RepairOptions& options, double envelope,
                            BudgetVisitor::Clock::time_point deadline) {
  Untangled out;
  for (int round = 0; round < 3; ++round) {
    // Fetched each round: autorefinement replaces the surface, and its maps with it.
    auto is_patch = surface.property_map<FaceIndex, bool>("f:patch").first;
    if (options.fill_holes) {
      sys::mark_step("fill_holes");
      const FillOutcome fill = fill_holes(surface, options, is_patch);
      out.holes_filled += fill.filled;
      out.patch_faces += fill.patch_faces;
      out.holes_fan_filled += fill.fan_filled;
      out.holes_too_large = fill.too_large;
      out.holes_failed = fill.failed;
      if (fill.filled > 0) {
        out.sheets = undo_sheet_patches(surface, is_patch);
        if (out.sheets > 0) surface.collect_garbage();
      }
    }
    if (!options.remove_self_intersections || out.budget_spent) break;
    size_t before = count_self_intersections(surface);
    if (before == 0) break;
    sys::mark_step("union_crossing_shells");
    const size_t merged = union_crossing_shells(surface, options.self_intersection_budget_s);
    if (merged > 0) {
      out.shells_merged += merged;
      before = count_self_intersections(surface);
      if (before == 0) break;
    }
    // Autorefinement has its own limit: its time does not come out of removal's budget.
    sys::mark_step("autorefine_crossings");
    const auto refine_start = BudgetVisitor::Clock::now();
    const bool refined = autorefine_crossings(surface, options.self_intersection_budget_s);
    deadline += BudgetVisitor::Clock::now() - refine_start;
    if (refined) {
      out.refined += before;
      break;
    }
    sys::mark_step("remove_self_intersections");
    PMP::experimental::remove_self_intersections(
        surface, CGAL::parameters::preserve_genus(round == 0)
                     .apply_per_connected_component(true)
                     .polyhedral_envelope_epsilon(envelope)
                     .visitor(BudgetVisitor{deadline, &out.budget_spent}));
    surface.collect_garbage();
    const size_t after = count_self_intersections(surface);
    out.self_intersections_fixed += before - std::min(before, after);
    if (after == 0 && CGAL::is_closed(surface)) break;
  }
  // Debris was patched and found to bound no volume like any sheet: it is no longer open.
  sys::mark_step("remove_debris");
  out.debris = remove_debris(surface);
  out.sheets -= std::min(out.sheets, out.debris);
  return out;
}

// Closed, free of crossings, and within repair's 1% of the box it started from.
bool settled(const SurfaceMesh& surface, const CGAL::Bbox_3& start) {
  return !surface.is_empty() && CGAL::is_closed(surface) &&
         count_self_intersections(surface) == 0 && bounds_kept(start, PMP::bbox(surface), 0.01);
}

}  // namespace

OrientedSoup orient_soup(const Mesh& soup) {
  std::vector<Point> points;
  points.reserve(soup.positions.size());
  for (const glm::dvec3& p : soup.positions) points.push_back(to_point(p));
  std::vector<Triangle> triangles = triangles_of(soup);
  const std::vector<Triangle> original = triangles;
  PMP::orient_polygon_soup(points, triangles);

  OrientedSoup result;
  result.duplicated_vertex_count = points.size() - soup.positions.size();
  result.mesh.name = soup.name;
  result.mesh.positions.reserve(points.size());
  for (const Point& p : points) result.mesh.positions.emplace_back(p.x(), p.y(), p.z());
  result.mesh.indices.reserve(3 * triangles.size());
  for (size_t f = 0; f < triangles.size(); ++f) {
    // Duplicated corners get new indices: compare windings through the original positions.
    Triangle seen = triangles[f];
    for (size_t& v : seen) {
      if (v >= soup.positions.size()) {
        for (size_t k = 0; k < 3; ++k) {
          if (soup.positions[original[f][k]] == result.mesh.positions[v]) v = original[f][k];
        }
      }
    }
    if (is_reversed(original[f], seen)) ++result.reversed_face_count;
    for (size_t v : triangles[f]) result.mesh.indices.push_back(static_cast<uint32_t>(v));
  }
  return result;
}

HalfEdgeRepair repair_half_edge(const Mesh& oriented, const RepairOptions& options) {
  HalfEdgeRepair result;
  if (!PMP::is_polygon_soup_a_polygon_mesh(triangles_of(oriented))) {
    // orient_soup guarantees a polygon mesh; anything else is our bug, reported not crashed.
    result.mesh = oriented;
    result.steps.push_back({"build_half_edge_failed", oriented.face_count()});
    return result;
  }
  SurfaceMesh surface = to_surface_mesh(oriented);

  // Zero-area faces with distinct corners (needles, caps): removing them from the soup
  // would leave a zero-area hole, so CGAL collapses or flips them on the half-edge mesh.
  sys::mark_step("collapse_degenerate");
  const size_t degenerate_before = count_degenerate_faces(surface);
  if (degenerate_before > 0) {
    PMP::remove_degenerate_faces(surface);
    surface.collect_garbage();
  }
  result.steps.push_back(
      {"collapse_degenerate",
       degenerate_before - std::min(degenerate_before, count_degenerate_faces(surface))});

  sys::mark_step("stitch");
  result.steps.push_back({"stitch", PMP::stitch_borders(surface)});
  result.steps.push_back(
      {"split_nonmanifold_vertices", PMP::duplicate_non_manifold_vertices(surface)});

  const CGAL::Bbox_3 box = PMP::bbox(surface);
  const double diagonal = diagonal_of(box);
  // Each attempt at removal has the whole budget.
  auto deadline = [&options] {
    return BudgetVisitor::Clock::now() +
           std::chrono::duration_cast<BudgetVisitor::Clock::duration>(
               std::chrono::duration<double>(std::max(0.0, options.self_intersection_budget_s)));
  };
  surface.add_property_map<FaceIndex, bool>("f:patch", false);
  // Unconstrained removal may refill a region far from the surface it replaces (on the
  // corpus bunny.ply it leaves crossings, on the cow it moves the box 5.7%); then the same
  // steps run again from the same start with the refills held within kRetryEnvelope of the
  // diagonal (half of repair's limit on the box), and that result is taken when it settles
  // (closed, no crossing, box kept). Measured on the corpus: 0.01 settles bunny.ply but
  // not the cow, 0.005 both, 0.003 and 0.001 run out of budget on bunny.ply.
  const bool may_retry =
      options.remove_self_intersections && options.self_intersection_envelope == 0.0;
  SurfaceMesh start;
  if (may_retry) start = surface;
  Untangled done = fill_and_untangle(surface, options,
                                     options.self_intersection_envelope * diagonal, deadline());
  size_t retried = 0;
  if (may_retry && done.self_intersections_fixed > 0 && !done.budget_spent &&
      !settled(surface, box)) {
    Untangled again = fill_and_untangle(start, options, kRetryEnvelope * diagonal, deadline());
    if (settled(start, box)) {
      surface = std::move(start);
      done = again;
      retried = 1;
    }
  }
  // Removal can leave two refills touching at a vertex: such pinches are split as before.
  const size_t pinches = PMP::duplicate_non_manifold_vertices(surface);
  auto is_patch = surface.property_map<FaceIndex, bool>("f:patch").first;
  const size_t sheets = done.sheets;
  result.holes_too_large = done.holes_too_large;
  result.holes_failed = done.holes_failed;
  const bool budget_spent = done.budget_spent;
  result.steps.push_back({"fill_holes", done.holes_filled});
  result.steps.push_back({"fill_hole_faces", done.patch_faces});
  result.steps.push_back({"fill_holes_fan", done.holes_fan_filled});
  result.steps.push_back({"open_sheets", sheets});
  result.steps.push_back({"remove_debris", done.debris});
  if (options.remove_self_intersections) {
    result.steps.push_back({"union_crossing_shells", done.shells_merged});
    result.steps.push_back({"autorefine_crossings", done.refined});
    result.steps.push_back({"remove_self_intersections", done.self_intersections_fixed});
    result.steps.push_back({"remove_self_intersections_enveloped", retried});
    // 1 when the time budget ended removal early (the pairs left are reported as usual).
    result.steps.push_back({"remove_self_intersections_stopped", budget_spent ? 1u : 0u});
  }
  result.steps.push_back({"split_removal_pinches", pinches});
  result.self_intersection_budget_spent = budget_spent;
  result.open_sheet_count = sheets;
  result.self_intersecting_pairs = count_self_intersections(surface);
  result.degenerate_faces_left = count_degenerate_faces(surface);
  result.closed = surface.number_of_faces() > 0 && CGAL::is_closed(surface);

  size_t reversed = 0;
  if (result.closed && result.self_intersecting_pairs == 0) {
    sys::mark_step("orient_outward");
    reversed = orient_outward(surface);
  }
  result.steps.push_back({"orient_outward", reversed});
  result.outward = result.closed && every_shell_outward(surface);
  surface.remove_property_map(is_patch);
  result.mesh = to_mesh(surface, oriented.name);
  return result;
}

namespace {

void write_repair(sys::ByteWriter& out, const HalfEdgeRepair& r) {
  write_mesh(out, r.mesh);
  out.value(uint64_t{r.steps.size()});
  for (const RepairStep& step : r.steps) {
    out.text(step.step);
    out.value(uint64_t{step.count});
  }
  for (size_t n : {r.holes_too_large, r.holes_failed, r.open_sheet_count, r.self_intersecting_pairs,
                   r.degenerate_faces_left}) {
    out.value(uint64_t{n});
  }
  for (bool b : {r.self_intersection_budget_spent, r.closed, r.outward}) out.value(b);
}

std::optional<HalfEdgeRepair> read_repair(const std::vector<uint8_t>& bytes) {
  sys::ByteReader in(bytes);
  HalfEdgeRepair r;
  std::optional<Mesh> mesh = read_mesh(in);
  if (!mesh) return std::nullopt;
  r.mesh = std::move(*mesh);
  const uint64_t steps = in.value<uint64_t>();
  for (uint64_t i = 0; i < steps && in.ok(); ++i) {
    std::string name = in.text();
    r.steps.push_back({std::move(name), static_cast<size_t>(in.value<uint64_t>())});
  }
  for (size_t* n : {&r.holes_too_large, &r.holes_failed, &r.open_sheet_count,
                    &r.self_intersecting_pairs, &r.degenerate_faces_left}) {
    *n = static_cast<size_t>(in.value<uint64_t>());
  }
  for (bool* b : {&r.self_intersection_budget_spent, &r.closed, &r.outward}) *b = in.value<bool>();
  if (!in.ok() || !in.at_end()) return std::nullopt;
  return r;
}

}  // namespace

double half_edge_time_limit(const RepairOptions& options) {
  // Two attempts of removal and three of autorefinement and union each, with room for
  // filling and the checks: a backstop against a step that never returns, not a budget.
  return 120.0 + 24.0 * std::max(0.0, options.self_intersection_budget_s);
}

HalfEdgeRepair repair_half_edge_apart(const Mesh& oriented, const RepairOptions& options) {
  const double limit = half_edge_time_limit(options);
  const sys::IsolatedOutcome outcome = sys::run_isolated_traced(
      [&]() -> std::optional<std::vector<uint8_t>> {
        sys::ByteWriter out;
        write_repair(out, repair_half_edge(oriented, options));
        return out.take();
      },
      limit);
  if (outcome.end == sys::IsolatedOutcome::End::kCannotRun) {
    return repair_half_edge(oriented, options);  // no fork here: unguarded, as before
  }
  if (outcome.bytes) {
    if (std::optional<HalfEdgeRepair> r = read_repair(*outcome.bytes)) return std::move(*r);
  }
  HalfEdgeRepair failed;
  failed.mesh = oriented;
  failed.failed_step = outcome.last_step.empty() ? "build_half_edge" : outcome.last_step;
  failed.failure = sys::describe(outcome, limit);
  return failed;
}

}  // namespace geom::cgal
