// SPDX-License-Identifier: GPL-3.0-or-later
// Blocker validation in a few linear passes over flat arrays (no maps, no per-face
// allocation): one pass classifies faces and sums the volume, a counting sort buckets the
// half-edges by their smaller vertex, one pass over the buckets finds every edge's uses
// (boundary, manifold pairs, non-manifold fans, duplicates, orientation, components), and a
// walk around each vertex over the manifold pairs counts its fans. Self-intersections are
// the only super-linear part and live in cgal/self_intersections.cpp.
#include "geom/validate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "cgal/self_intersections.hpp"
#include "geom/error.hpp"
#include "geom/union_find.hpp"
#include "geom/weld.hpp"
#include "geom/winding_number.hpp"
#include "half_edges.hpp"

namespace geom {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

using half_edges::entry_halfedge;
using half_edges::entry_other;
using half_edges::for_each_edge_in_bucket;
using half_edges::next_corner;
using half_edges::prev_corner;
using half_edges::sort_bucket;

// Shewchuk's error bound for a 2x2 orientation determinant evaluated in double
// ("Adaptive Precision Floating-Point Arithmetic", 1997, ccwerrboundA): if |det| exceeds it,
// the sign of the computed det is the sign of the exact one.
constexpr double kHalfEps = std::numeric_limits<double>::epsilon() / 2;
constexpr double kOrientBound = (3.0 + 16.0 * kHalfEps) * kHalfEps;
// Below this magnitude products may have underflowed and the bound no longer holds.
constexpr double kUnderflowGuard = 1e-280;

bool surely_nonzero(double p1, double p2) {
  const double magnitude = std::abs(p1) + std::abs(p2);
  return std::abs(p1 - p2) > kOrientBound * magnitude && magnitude > kUnderflowGuard;
}

// Three points are collinear iff their three axis-plane projections are. One projection
// that is certainly not degenerate settles it without exact arithmetic; inf and NaN fail
// every comparison, so non-finite corners always reach the slow path.
bool surely_not_collinear(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 u = b - a, v = c - a;
  return surely_nonzero(u.x * v.y, u.y * v.x) || surely_nonzero(u.y * v.z, u.z * v.y) ||
         surely_nonzero(u.z * v.x, u.x * v.z);
}

bool is_finite(const glm::dvec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Neumaier's compensated sum: the volume of a large mesh is a sum of millions of terms of
// both signs, and its sign decides "outward".
struct CompensatedSum {
  double sum = 0.0;
  double compensation = 0.0;
  void add(double term) {
    const double t = sum + term;
    if (std::abs(sum) >= std::abs(term)) {
      compensation += (sum - t) + term;
    } else {
      compensation += (term - t) + sum;
    }
    sum = t;
  }
  double value() const { return sum + compensation; }
};

// Maps coordinates into [-1, 1]^3 around the bounds centre with a power-of-two scale: the
// tetrahedron volumes against the centre then neither overflow (coordinates of 1e200) nor
// cancel catastrophically (a small mesh far from the origin).
struct VolumeFrame {
  glm::dvec3 centre{0.0};
  double inverse_scale = 1.0;
  int exponent = 0;  // scale = 2^exponent

  glm::dvec3 map(const glm::dvec3& p) const { return (p - centre) * inverse_scale; }
};

VolumeFrame volume_frame(const std::vector<glm::dvec3>& positions) {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const glm::dvec3& p : positions) {
    if (!is_finite(p)) continue;
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  VolumeFrame frame;
  if (lo.x > hi.x) return frame;
  double half = 0.0;
  for (int d = 0; d < 3; ++d) {
    frame.centre[d] = lo[d] / 2 + hi[d] / 2;  // halves first: no overflow
    half = std::max(half, hi[d] / 2 - lo[d] / 2);
  }
  if (half > 0.0) {
    std::frexp(half, &frame.exponent);
    frame.inverse_scale = std::ldexp(1.0, -frame.exponent);
  }
  return frame;
}

// A problem found while scanning, as mesh corners (half-edge h runs from corner h to
// next_corner(h)); turned into positions at the end, from the caller's own mesh.
struct Finding {
  std::vector<uint32_t> corners;
  void note(uint32_t corner, size_t max_samples) {
    if (corners.size() < max_samples) corners.push_back(corner);
  }
};

glm::dvec3 face_position(const Mesh& mesh, uint32_t face) {
  glm::dvec3 sum(0.0);
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    const uint32_t v = mesh.indices[3 * size_t{face} + k];
    if (v < mesh.positions.size()) {
      sum += mesh.positions[v];
      ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : sum;
}

Sample face_sample(const Mesh& mesh, uint32_t face) {
  return Sample{face, face_position(mesh, face), {}};
}

Sample edge_sample(const Mesh& mesh, uint32_t half_edge) {
  const uint32_t from = mesh.indices[half_edge], to = mesh.indices[next_corner(half_edge)];
  return Sample{from, mesh.positions[from], mesh.positions[to]};
}

Sample vertex_sample(const Mesh& mesh, uint32_t corner) {
  const uint32_t v = mesh.indices[corner];
  return Sample{v, mesh.positions[v], {}};
}

}  // namespace

const char* problem_name(Problem problem) {
  switch (problem) {
    case Problem::kDegenerateFaces:
      return "degenerate_faces";
    case Problem::kDuplicateFaces:
      return "duplicate_faces";
    case Problem::kBoundaryEdges:
      return "boundary_edges";
    case Problem::kNonmanifoldEdges:
      return "nonmanifold_edges";
    case Problem::kNonmanifoldVertices:
      return "nonmanifold_vertices";
    case Problem::kInconsistentOrientation:
      return "inconsistent_orientation";
    case Problem::kInwardOrientation:
      return "inward_orientation";
    case Problem::kSelfIntersections:
      return "self_intersections";
    case Problem::kEmpty:
      return "empty";
  }
  return "unknown";
}

namespace {

// The mesh whose connectivity is judged: the caller's, or its exact position weld.
// Out-of-range indices (the readers reject them, but validate takes any soup) become kNone
// so that those faces classify as degenerate.
const Mesh& connectivity_mesh(const Mesh& mesh, bool weld_positions, WeldResult& welded) {
  if (!weld_positions) return mesh;
  const size_t corners = 3 * mesh.face_count();
  const bool in_range = std::all_of(mesh.indices.begin(), mesh.indices.begin() + corners,
                                    [&](uint32_t v) { return v < mesh.positions.size(); });
  if (in_range) {
    welded = weld(mesh);
    return welded.mesh;
  }
  Mesh positions_only{mesh.name, mesh.positions, {}};
  welded = weld(positions_only);
  welded.mesh.indices.resize(corners);
  for (size_t i = 0; i < corners; ++i) {
    const uint32_t v = mesh.indices[i];
    welded.mesh.indices[i] = v < mesh.positions.size() ? welded.remap[v] : kNone;
  }
  return welded.mesh;
}

bool is_degenerate(const Mesh& work, uint32_t f) {
  const size_t vertex_count = work.positions.size();
  const uint32_t* v = &work.indices[3 * size_t{f}];
  if (v[0] >= vertex_count || v[1] >= vertex_count || v[2] >= vertex_count || v[0] == v[1] ||
      v[1] == v[2] || v[0] == v[2]) {
    return true;
  }
  const glm::dvec3 &a = work.positions[v[0]], &b = work.positions[v[1]], &c = work.positions[v[2]];
  if (surely_not_collinear(a, b, c)) return false;
  // Rare: exact arithmetic settles it. A non-finite corner has no area to speak of.
  return !is_finite(a) || !is_finite(b) || !is_finite(c) || detail::exact_collinear(a, b, c);
}

// Six times the signed volume of the tetrahedron (centre, a, b, c) in `frame`, with the
// corners rotated so the smallest index comes first: a face and its reversed twin then give
// exactly opposite terms (a . (b x c) = -a . (c x b) in floating point as well).
double volume_term(const Mesh& work, const VolumeFrame& frame, uint32_t f) {
  const uint32_t* v = &work.indices[3 * size_t{f}];
  const int first = v[0] < v[1] ? (v[0] < v[2] ? 0 : 2) : (v[1] < v[2] ? 1 : 2);
  const glm::dvec3 a = frame.map(work.positions[v[first]]);
  const glm::dvec3 b = frame.map(work.positions[v[(first + 1) % 3]]);
  const glm::dvec3 c = frame.map(work.positions[v[(first + 2) % 3]]);
  return a.x * (b.y * c.z - b.z * c.y) + a.y * (b.z * c.x - b.x * c.z) +
         a.z * (b.x * c.y - b.y * c.x);
}

// Pass 1: classify faces, sum the volume, count corners per vertex and half-edges per
// bucket (the bucket of edge {a, b} is min(a, b)).
struct FaceScan {
  std::vector<uint8_t> degenerate;
  std::vector<uint32_t> corner_count;   // per vertex, of non-degenerate faces
  std::vector<uint32_t> first_corner;   // per vertex
  std::vector<uint32_t> bucket_offset;  // vertex_count + 1 half-edge counts
  Finding degenerate_found;
  size_t degenerate_count = 0;
  VolumeFrame frame;
  double normalized_volume = 0.0;  // 6 x volume in the frame's units
};

FaceScan scan_faces(const Mesh& work, size_t max_samples) {
  const size_t face_count = work.face_count(), vertex_count = work.positions.size();
  FaceScan scan;
  scan.degenerate.assign(face_count, 0);
  scan.corner_count.assign(vertex_count, 0);
  scan.first_corner.assign(vertex_count, kNone);
  scan.bucket_offset.assign(vertex_count + 1, 0);
  scan.frame = volume_frame(work.positions);
  CompensatedSum volume;
  for (uint32_t f = 0; f < face_count; ++f) {
    if (is_degenerate(work, f)) {
      scan.degenerate[f] = 1;
      ++scan.degenerate_count;
      scan.degenerate_found.note(3 * f, max_samples);
      continue;
    }
    volume.add(volume_term(work, scan.frame, f));
    const uint32_t* v = &work.indices[3 * size_t{f}];
    for (int k = 0; k < 3; ++k) {
      ++scan.corner_count[v[k]];
      if (scan.first_corner[v[k]] == kNone) scan.first_corner[v[k]] = 3 * f + k;
      ++scan.bucket_offset[std::min(v[k], v[(k + 1) % 3])];
    }
  }
  scan.normalized_volume = volume.value();
  return scan;
}

// Counting sort of the non-degenerate faces' half-edges into buckets; pass 1 counted them.
std::vector<uint64_t> bucket_half_edges(const Mesh& work, const std::vector<uint8_t>& degenerate,
                                        std::vector<uint32_t>& bucket_offset) {
  return half_edges::fill_buckets(work.indices.data(), work.face_count(), bucket_offset,
                                  [&](uint32_t f) { return degenerate[f] != 0; });
}

// Pass 2: every edge's uses.
struct EdgeScan {
  std::vector<uint32_t> opposite;  // partner over a manifold edge, per half-edge
  UnionFind face_sets{0};          // faces joined through edges (any number of uses)
  size_t boundary_edge_count = 0, boundary_loop_count = 0, nonmanifold_edge_count = 0;
  size_t inconsistent_count = 0;
  std::vector<uint32_t> duplicates;
  Finding boundary_found, nonmanifold_found, inconsistent_found;
};

EdgeScan scan_edges(const Mesh& work, std::vector<uint64_t>& entries,
                    const std::vector<uint32_t>& bucket_offset, size_t max_samples) {
  const size_t vertex_count = work.positions.size();
  const uint32_t* idx = work.indices.data();
  EdgeScan scan;
  scan.opposite.assign(3 * work.face_count(), kNone);
  scan.face_sets = UnionFind(work.face_count());
  // Boundary vertices joined through boundary edges, only when there are holes.
  std::optional<UnionFind> boundary_sets;
  std::vector<uint8_t> on_boundary;
  std::vector<uint64_t> fan;  // (third vertex << 32 | face) of a non-manifold edge's uses
  auto third_vertex = [&](uint32_t h) { return idx[prev_corner(h)]; };
  for (uint32_t lo = 0; lo < vertex_count; ++lo) {
    uint64_t* begin = entries.data() + bucket_offset[lo];
    uint64_t* end = entries.data() + bucket_offset[lo + 1];
    sort_bucket(begin, end);
    for_each_edge_in_bucket(begin, end, [&](const uint64_t* run, const uint64_t* run_end) {
      const uint32_t hi = entry_other(*run);
      const size_t uses = static_cast<size_t>(run_end - run);
      const uint32_t h0 = entry_halfedge(*run);
      if (uses == 1) {
        ++scan.boundary_edge_count;
        scan.boundary_found.note(h0, max_samples);
        if (!boundary_sets) {
          boundary_sets.emplace(vertex_count);
          on_boundary.assign(vertex_count, 0);
        }
        on_boundary[lo] = on_boundary[hi] = 1;
        boundary_sets->unite(lo, hi);
      } else if (uses == 2) {
        const uint32_t h1 = entry_halfedge(run[1]);
        scan.opposite[h0] = h1;
        scan.opposite[h1] = h0;
        if ((idx[h0] == lo) == (idx[h1] == lo)) {
          ++scan.inconsistent_count;
          scan.inconsistent_found.note(h0, max_samples);
        }
        scan.face_sets.unite(h0 / 3, h1 / 3);
        // A face is examined for duplication at its one edge that avoids its largest vertex.
        const uint32_t t0 = third_vertex(h0);
        if (t0 > hi && t0 == third_vertex(h1)) scan.duplicates.push_back(std::max(h0, h1) / 3);
      } else {
        ++scan.nonmanifold_edge_count;
        scan.nonmanifold_found.note(h0, max_samples);
        fan.clear();
        for (const uint64_t* e = run; e < run_end; ++e) {
          const uint32_t h = entry_halfedge(*e);
          scan.face_sets.unite(h0 / 3, h / 3);
          const uint32_t t = third_vertex(h);
          if (t > hi) fan.push_back((uint64_t{t} << 32) | (h / 3));
        }
        std::sort(fan.begin(), fan.end());
        for (size_t i = 1; i < fan.size(); ++i) {
          // Same third vertex as the previous entry: a copy of an earlier (smaller) face.
          if ((fan[i] >> 32) == (fan[i - 1] >> 32)) {
            scan.duplicates.push_back(static_cast<uint32_t>(fan[i]));
          }
        }
      }
    });
  }
  for (uint32_t v = 0; v < on_boundary.size(); ++v) {
    if (on_boundary[v] && boundary_sets->find(v) == v) ++scan.boundary_loop_count;
  }
  std::sort(scan.duplicates.begin(), scan.duplicates.end());
  return scan;
}

// Pass 3: fans. The corners at a vertex, linked through manifold edges, form paths and
// cycles (each corner has two edges at the vertex, each manifold edge links two corners);
// one walk from any corner must reach them all. Returns the vertices with several fans.
size_t count_nonmanifold_vertices(const Mesh& work, const FaceScan& faces,
                                  const std::vector<uint32_t>& opposite, size_t max_samples,
                                  Finding& found) {
  const uint32_t* idx = work.indices.data();
  size_t count = 0;
  for (uint32_t v = 0; v < work.positions.size(); ++v) {
    const uint32_t corners = faces.corner_count[v];
    if (corners == 0) continue;
    const uint32_t start = faces.first_corner[v];
    uint32_t visited = 1;
    // Crossing half-edge x (an edge at v of the current corner's face) lands on the
    // neighbour's corner at v; the walk leaves that corner through its other edge at v.
    auto walk = [&](uint32_t exit) {
      while (visited <= corners) {
        const uint32_t o = opposite[exit];
        if (o == kNone) return false;
        const bool leaves_v = idx[o] == v;
        const uint32_t corner = leaves_v ? o : next_corner(o);
        if (corner == start) return true;
        ++visited;
        exit = leaves_v ? prev_corner(corner) : corner;
      }
      return true;
    };
    if (!walk(start)) walk(prev_corner(start));
    if (visited != corners) {
      ++count;
      found.note(start, max_samples);
    }
  }
  return count;
}

// A closed shell of faces: its signed volume, bounds, and a point on its surface (the
// centroid of its largest face) that no other shell passes through unless they intersect.
struct Shell {
  std::vector<uint32_t> faces;
  double normalized_volume = 0.0;
  Bounds bounds;
  glm::dvec3 probe{0.0};
  uint32_t probe_face = 0;
};

std::vector<Shell> collect_shells(const Mesh& work, const FaceScan& faces, UnionFind& sets) {
  std::vector<Shell> shells;
  std::vector<uint32_t> shell_of(work.face_count(), kNone);
  std::vector<CompensatedSum> volumes;
  std::vector<double> largest_area;
  for (uint32_t f = 0; f < work.face_count(); ++f) {
    if (faces.degenerate[f]) continue;
    uint32_t& id = shell_of[sets.find(f)];
    if (id == kNone) {
      id = static_cast<uint32_t>(shells.size());
      shells.emplace_back();
      volumes.emplace_back();
      largest_area.push_back(-1.0);
    }
    Shell& shell = shells[id];
    shell.faces.push_back(f);
    volumes[id].add(volume_term(work, faces.frame, f));
    const uint32_t* v = &work.indices[3 * size_t{f}];
    const glm::dvec3 &a = work.positions[v[0]], &b = work.positions[v[1]],
                     &c = work.positions[v[2]];
    for (const glm::dvec3* p : {&a, &b, &c}) shell.bounds.extend(*p);
    const double area = glm::length(glm::cross(b - a, c - a));
    if (area > largest_area[id]) {
      largest_area[id] = area;
      shell.probe = (a + b + c) / 3.0;
      shell.probe_face = f;
    }
  }
  for (size_t s = 0; s < shells.size(); ++s) shells[s].normalized_volume = volumes[s].value();
  return shells;
}

// Shells whose orientation disagrees with their nesting: a shell inside an even number of
// others (none: an outer surface) must enclose positive volume, one inside an odd number
// (a cavity) negative, so that the winding number is 0 or 1 everywhere. Judging the total
// volume instead would pass a flipped box beside a larger outward one. Returns the probe
// faces of the shells that break it.
std::vector<uint32_t> misoriented_shells(const Mesh& work, const std::vector<Shell>& shells) {
  // A sweep along x: at each probe, only shells whose x-range holds it are open, so many
  // small disjoint shells (a soup of tetrahedra) cost n log n rather than n^2 box tests.
  struct Event {
    double x;
    int order;  // 0 opens a shell, 1 is a probe, 2 closes a shell: ties keep the box closed
    uint32_t shell;
  };
  std::vector<Event> events;
  events.reserve(3 * shells.size());
  for (uint32_t s = 0; s < shells.size(); ++s) {
    events.push_back({shells[s].bounds.min.x, 0, s});
    events.push_back({shells[s].probe.x, 1, s});
    events.push_back({shells[s].bounds.max.x, 2, s});
  }
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.x != b.x ? a.x < b.x : a.order < b.order;
  });
  std::vector<uint32_t> open, slot(shells.size(), kNone), depth(shells.size(), 0);
  for (const Event& e : events) {
    if (e.order == 0) {
      slot[e.shell] = static_cast<uint32_t>(open.size());
      open.push_back(e.shell);
    } else if (e.order == 2) {
      const uint32_t last = open.back();
      open[slot[e.shell]] = last;
      slot[last] = slot[e.shell];
      open.pop_back();
    } else {
      const Shell& probed = shells[e.shell];
      for (uint32_t t : open) {
        if (t == e.shell || !shells[t].bounds.contains(probed.probe)) continue;
        if (std::abs(winding_number(work, shells[t].faces, probed.probe)) > 0.5) ++depth[e.shell];
      }
    }
  }
  std::vector<uint32_t> wrong;
  for (size_t s = 0; s < shells.size(); ++s) {
    const bool cavity = depth[s] % 2 == 1;
    const double volume = shells[s].normalized_volume;
    if (cavity ? !(volume < 0.0) : !(volume > 0.0)) wrong.push_back(shells[s].probe_face);
  }
  return wrong;
}

}  // namespace

ValidationReport validate(const Mesh& mesh, const ValidateOptions& options) {
  ValidationReport report;
  report.name = mesh.name;
  report.vertex_count = mesh.vertex_count();
  report.face_count = mesh.face_count();
  const size_t max_samples = options.max_samples;
  // Half-edge ids are 32-bit (3 per face).
  SHADOWKIT_ASSERT(report.face_count < kNone / 3);

  WeldResult welded;
  const Mesh& work = connectivity_mesh(mesh, options.weld, welded);
  report.merged_vertex_count = welded.merged_vertex_count;

  FaceScan faces = scan_faces(work, max_samples);
  report.degenerate_face_count = faces.degenerate_count;
  // The sign is read before scaling back: 1e-160 coordinates give a volume that underflows.
  report.signed_volume = std::ldexp(faces.normalized_volume / 6.0, 3 * faces.frame.exponent);

  std::vector<uint64_t> entries = bucket_half_edges(work, faces.degenerate, faces.bucket_offset);
  EdgeScan edges = scan_edges(work, entries, faces.bucket_offset, max_samples);
  report.boundary_edge_count = edges.boundary_edge_count;
  report.boundary_loop_count = edges.boundary_loop_count;
  report.nonmanifold_edge_count = edges.nonmanifold_edge_count;
  report.duplicate_face_count = edges.duplicates.size();
  report.orientation_consistent = edges.inconsistent_count == 0;
  for (uint32_t f = 0; f < report.face_count; ++f) {
    if (!faces.degenerate[f] && edges.face_sets.find(f) == f) ++report.component_count;
  }

  Finding nonmanifold_vertex_found;
  report.nonmanifold_vertex_count = count_nonmanifold_vertices(
      work, faces, edges.opposite, max_samples, nonmanifold_vertex_found);

  // Orientation is meaningful only for a closed, consistently oriented, edge-manifold
  // surface (a non-manifold vertex, like two cones touching at their apex, changes nothing).
  std::vector<uint32_t> misoriented;
  const bool closed = report.boundary_edge_count == 0 && faces.degenerate_count < report.face_count;
  if (closed && report.orientation_consistent && report.nonmanifold_edge_count == 0) {
    misoriented = misoriented_shells(work, collect_shells(work, faces, edges.face_sets));
    report.misoriented_shell_count = misoriented.size();
    report.outward = misoriented.empty();
  }

  detail::SelfIntersections intersections;
  if (options.self_intersections) {
    intersections = detail::count_self_intersections(work.positions, work.indices, faces.degenerate,
                                                     max_samples, options.parallel);
    report.self_intersecting_pair_count = intersections.pair_count;
  }

  // Problems, in enum order, with samples located in the caller's mesh (same faces; a
  // corner's original vertex sits at the welded position).
  auto add = [&](Problem kind, size_t count, std::vector<Sample> samples) {
    if (count > 0) report.problems.push_back({kind, count, std::move(samples)});
  };
  auto corner_samples = [&](const Finding& found, Sample (*make)(const Mesh&, uint32_t)) {
    std::vector<Sample> samples;
    for (uint32_t c : found.corners) samples.push_back(make(mesh, c));
    return samples;
  };
  auto face_samples = [&](const std::vector<uint32_t>& face_ids) {
    std::vector<Sample> samples;
    for (size_t i = 0; i < face_ids.size() && i < max_samples; ++i) {
      samples.push_back(face_sample(mesh, face_ids[i]));
    }
    return samples;
  };
  {
    std::vector<Sample> samples;
    for (uint32_t c : faces.degenerate_found.corners) samples.push_back(face_sample(mesh, c / 3));
    add(Problem::kDegenerateFaces, report.degenerate_face_count, std::move(samples));
  }
  add(Problem::kDuplicateFaces, report.duplicate_face_count, face_samples(edges.duplicates));
  add(Problem::kBoundaryEdges, report.boundary_edge_count,
      corner_samples(edges.boundary_found, edge_sample));
  add(Problem::kNonmanifoldEdges, report.nonmanifold_edge_count,
      corner_samples(edges.nonmanifold_found, edge_sample));
  add(Problem::kNonmanifoldVertices, report.nonmanifold_vertex_count,
      corner_samples(nonmanifold_vertex_found, vertex_sample));
  add(Problem::kInconsistentOrientation, edges.inconsistent_count,
      corner_samples(edges.inconsistent_found, edge_sample));
  add(Problem::kInwardOrientation, misoriented.size(), face_samples(misoriented));
  if (report.self_intersecting_pair_count) {
    std::vector<Sample> samples;
    for (const auto& [f, g] : intersections.samples) {
      samples.push_back(Sample{f, face_position(mesh, f), face_position(mesh, g)});
    }
    add(Problem::kSelfIntersections, intersections.pair_count, std::move(samples));
  }
  if (report.face_count == 0) add(Problem::kEmpty, 1, {});

  report.valid_blocker = report.closed() && report.nonmanifold_edge_count == 0 &&
                         report.nonmanifold_vertex_count == 0 && report.orientation_consistent &&
                         report.outward == true && report.degenerate_face_count == 0 &&
                         report.duplicate_face_count == 0 &&
                         report.self_intersecting_pair_count.value_or(0) == 0;
  return report;
}

bool is_closed_manifold(const Mesh& mesh) {
  const ValidationReport report =
      validate(mesh, {.weld = true, .self_intersections = false, .max_samples = 0});
  return report.valid_blocker;
}

std::string shadow_meaning(const ValidationReport& report) {
  if (report.valid_blocker) {
    return report.self_intersecting_pair_count
               ? "valid blocker: safe for z-fail shadow volumes"
               : "valid blocker (self-intersections not checked): safe for z-fail shadow "
                 "volumes if it does not intersect itself";
  }
  auto plural = [](size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  std::vector<std::string> reasons;
  std::string consequence;
  // The first reason found names the consequence: the worst failure comes first.
  auto reason = [&](std::string text, const char* why) {
    reasons.push_back(std::move(text));
    if (consequence.empty()) consequence = why;
  };
  if (report.face_count == 0) reason("no faces", "it casts no shadow");
  if (report.boundary_edge_count > 0) {
    reason(plural(report.boundary_loop_count, "boundary loop", "boundary loops"),
           "its shadow volume would leak through the holes");
  }
  if (report.nonmanifold_edge_count > 0) {
    reason(plural(report.nonmanifold_edge_count, "non-manifold edge", "non-manifold edges"),
           "silhouette edges there are ambiguous, so stencil counts break");
  }
  if (report.nonmanifold_vertex_count > 0) {
    reason(plural(report.nonmanifold_vertex_count, "non-manifold vertex", "non-manifold vertices"),
           "the volume pinches at a vertex, so silhouette extraction is ambiguous there");
  }
  if (!report.orientation_consistent) {
    reason("inconsistent orientation", "mixed front and back faces make stencil counts wrong");
  }
  if (report.outward == false) {
    if (report.component_count > 1) {
      reason(plural(report.misoriented_shell_count, "shell", "shells") +
                 " oriented against its nesting (outer shells face out, cavities in)",
             "inside that shell the volume is inside out, so its shadow would be inverted");
    } else {
      reason("oriented inward", "its volume is inside out, so its shadow would be inverted");
    }
  }
  if (report.self_intersecting_pair_count.value_or(0) > 0) {
    reason(plural(*report.self_intersecting_pair_count, "self-intersecting face pair",
                  "self-intersecting face pairs"),
           "overlapping parts count twice in the stencil");
  }
  if (report.degenerate_face_count > 0) {
    reason(plural(report.degenerate_face_count, "degenerate face", "degenerate faces"),
           "zero-area faces give undefined silhouettes and cracks");
  }
  if (report.duplicate_face_count > 0) {
    reason(plural(report.duplicate_face_count, "duplicate face", "duplicate faces"),
           "doubled faces count twice in the stencil");
  }
  if (reasons.empty()) {
    // Closed and consistent but of zero volume (no degenerate or duplicate face to blame).
    reason("encloses no volume", "it has no inside to shadow from");
  }
  std::string joined;
  for (size_t i = 0; i < reasons.size(); ++i) joined += (i ? ", " : "") + reasons[i];
  return "not a blocker (" + joined + "): " + consequence +
         "; it casts through the triangle-soup volumes instead (every triangle a volume of its "
         "own: about twice the silhouette path's fill) until repaired";
}

}  // namespace geom
