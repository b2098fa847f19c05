// SPDX-License-Identifier: GPL-3.0-or-later
// CC shadow-volume geometry (Lloyd et al. 2004 §3.3).
#include "cc/volumes.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <glm/geometric.hpp>

#include "geom/loop_caps.hpp"

namespace shadow::cc {
namespace {

constexpr double kFar = std::numeric_limits<double>::infinity();
// A standard volume is the clamped volume of this one interval: from the caster to infinity.
constexpr geom::DepthInterval kWholeRay = {-kFar, kFar};
// The depth of an interval end on the blocker's end plane (LightRays::end_plane): past every
// cut, so the interval logic (cuts, shared-edge cover) treats it as the ray's last end.
constexpr double kOnPlane = std::numeric_limits<double>::max();

// Where the light ray through p reaches light depth `target` (p itself when p already lies
// at or beyond it): the vertex rule of geom::build_clamped_shadow_volume. Every end of every
// interval, caps and side pieces alike, goes through this one function, so that two
// leaves computing the same vertex at the same depth get the same floats.
struct LightRays {
  geom::LightDepth depth;
  geom::DepthMover mover;
  glm::dvec4 end_plane{0.0};  // where interval ends at kOnPlane lie

  LightRays(glm::dvec4 l, const geom::LightDepth& dep) : depth(dep), mover(l, dep) {}

  // target = -inf: p itself; +inf: p extruded to infinity (w = 0), as
  // geom::build_shadow_volume computes it, so standard volumes go through here too.
  glm::vec4 at(const glm::dvec3& p, double z, double target) const {
    if (target == kFar) return glm::vec4(glm::vec3(dir(p)), 0.0f);
    if (target == kOnPlane) return glm::vec4(glm::vec3(p + crossing(end_plane, p) * dir(p)), 1.0f);
    return glm::vec4(glm::vec3(mover.to(p, z, target)), 1.0f);
  }

  glm::dvec3 dir(const glm::dvec3& p) const { return mover.dir(p); }
  double step(double z) const { return mover.step(z); }
  // lambda where the ray meets `plane` (M = c (x) p - (p.c) I maps p to c (P.p) - (P.c) p:
  // on the ray, at lambda = -P.p / P.dir); callers check that it crosses ahead.
  double crossing(const glm::dvec4& plane, const glm::dvec3& p) const {
    return -(glm::dot(glm::dvec3(plane), p) + plane.w) / glm::dot(glm::dvec3(plane), dir(p));
  }
  // lambda where the ray reaches depth `target` (0 when p lies at or beyond it).
  double to_depth(double z, double target) const {
    const double s = step(z);
    if (target == kFar) return kFar;
    return std::isfinite(target) && s > 0.0 && z < target ? (target - z) / s : 0.0;
  }
};

void push_triangle(std::vector<uint32_t>& out, uint32_t a, uint32_t b, uint32_t c) {
  out.insert(out.end(), {a, b, c});
}

// One caster's part of the buffers, positions local to it.
struct Part {
  std::vector<glm::vec4> positions;
  std::vector<uint32_t> sides;
  std::vector<uint32_t> caps;
  // Caps that z-pass never crosses on the way to a visible point: near caps on the lit
  // faces themselves, caps at infinity (build_volumes).
  std::vector<uint32_t> zfail_caps;
  uint64_t merged_edges = 0;
  uint64_t buried_caps = 0;  // loop caps left to zfail_caps as they lie inside a solid
};

// Whether the vertices base + v (v in `vertices`) of `part` all lie inside one of `solids`,
// by `margin` inside each of its planes (VolumeInput::solids).
bool buried(const Part& part, uint32_t base, std::span<const uint32_t> vertices,
            std::span<const ConvexSolid> solids, double margin) {
  if (vertices.empty()) return false;
  for (const ConvexSolid& solid : solids) {
    bool inside = true;
    for (size_t k = 0; inside && k < vertices.size(); ++k) {
      const glm::vec4& p = part.positions[base + vertices[k]];
      if (p.w != 1.0f) return false;
      const glm::dvec3 q(p);
      inside = solid.bounds.contains(q);
      for (size_t j = 0; inside && j < solid.planes.size(); ++j) {
        inside = glm::dot(glm::dvec3(solid.planes[j]), q) + solid.planes[j].w < -margin;
      }
    }
    if (inside) return true;
  }
  return false;
}

// The leaf's loop cap on the vertices base + v, reversed at a far end, into `list`, or into
// zfail_caps when it lies inside a solid.
void push_loop_cap(Part& part, const Silhouette& s, const VolumeInput& in, uint32_t base, bool far,
                   std::vector<uint32_t>& list) {
  std::vector<uint32_t>* to = &list;
  if (to != &part.zfail_caps &&
      buried(part, base, s.loop_cap_vertices, in.solids, in.solid_margin)) {
    ++part.buried_caps;
    to = &part.zfail_caps;
  }
  for (size_t t = 0; t < s.loop_cap.size(); t += 3) {
    const uint32_t a = base + s.loop_cap[t], b = base + s.loop_cap[t + 1],
                   c = base + s.loop_cap[t + 2];
    if (far) {
      push_triangle(*to, a, c, b);
    } else {
      push_triangle(*to, a, b, c);
    }
  }
}

// Whether every volume of `part` stays clear of `eye`: its vertices are finite and their
// box misses it.
bool clear_of(const Part& part, const geom::Bounds& eye) {
  geom::Bounds box;
  for (const glm::vec4& p : part.positions) {
    if (p.w == 0.0f) return false;
    box.extend(glm::dvec3(p) / static_cast<double>(p.w));
  }
  return !box.overlaps(eye);
}

// The intervals a caster's volume spans (none when culled).
std::span<const geom::DepthInterval> spans(const VolumeInput& in, uint32_t caster) {
  switch (in.modes[caster]) {
    case CasterMode::kClamped:
      if (in.intervals == nullptr) return in.ranges->of(caster);
      return in.intervals->of(caster);
    case CasterMode::kStandard:
      return {&kWholeRay, 1};
    case CasterMode::kCulled:
      break;
  }
  return {};
}

// Whether `spans` covers the side piece [z0, z1] of an edge whose vertices lie at depths >=
// `below` (a span starting at or below them starts at the vertices, as the piece does).
bool covers(std::span<const geom::DepthInterval> spans, double z0, double z1, double below) {
  for (const geom::DepthInterval& iv : spans) {
    if ((iv.z0 <= z0 || iv.z0 <= below) && z1 <= iv.z1) return true;
  }
  return false;
}

// Caps at every interval end; sides per silhouette edge and interval. On the light ray of
// each vertex, every side puts a vertex at every interval end of every leaf holding that
// vertex (`vertex_leaves`), where those leaves' caps and sides have theirs: leaves then meet
// without T-junctions (which crack at pixel centres: measured, isolated wrong pixels on the
// knot). A side is split across at the interval ends of the leaf on its edge's other side,
// so that a piece of a shared edge that both sides span is the other side's piece
// reversed: neither draws it (§3.3). Within a piece the two rays' vertices are zipped into a
// strip: a cut that only one ray needs costs one triangle, not two, and never reaches the
// rest of the silhouette (cutting every side at every end of the blocker's leaves drew 2.5
// times the triangles on the robots).
//
// A blocker around the light (`encloses_light`) shadows everything outside it. Its
// (standard) leaves then also draw every face at infinity: seen from the light inside, the
// faces it leaves by outnumber those it enters by (lit from inside) by one in every
// direction, so that far cap adds one to every pixel's z-fail count, and the lit faces'
// own volumes only add more. Without a lit face, that is sv-zfail's volume.
Part caster_part(const SubObject& so, const Silhouette& s, uint32_t caster, const VolumeInput& in,
                 const LightRays& rays, const VertexLeaves& vertex_leaves, bool encloses_light) {
  Part part;
  const std::span<const geom::DepthInterval> mine = spans(in, caster);
  const uint32_t n = static_cast<uint32_t>(so.mesh.positions.size());
  std::vector<double> z(n);
  for (uint32_t v = 0; v < n; ++v) z[v] = rays.depth.z(so.mesh.positions[v]);
  const uint32_t* idx = so.mesh.indices.data();
  // An end that every lit vertex lies ahead of (rays.at projects them all onto it) takes the
  // loop cap.
  bool projectable = !s.loop_cap.empty();
  double lit_zmax = -kFar;
  for (uint32_t v : s.lit_vertices) {
    projectable = projectable && rays.step(z[v]) > 0.0;
    lit_zmax = std::max(lit_zmax, z[v]);
  }
  auto flat = [&](double target) {
    return projectable && (target == kFar || target == kOnPlane || lit_zmax < target);
  };
  for (const geom::DepthInterval& iv : mine) {
    const uint32_t base = static_cast<uint32_t>(part.positions.size());
    for (uint32_t v = 0; v < n; ++v)
      part.positions.push_back(rays.at(so.mesh.positions[v], z[v], iv.z0));
    for (uint32_t v = 0; v < n; ++v)
      part.positions.push_back(rays.at(so.mesh.positions[v], z[v], iv.z1));
    // The far caps at infinity; the near caps that are the lit faces themselves.
    std::vector<uint32_t>& far_caps = iv.z1 == kFar ? part.zfail_caps : part.caps;
    const bool flat_near = flat(iv.z0), flat_far = flat(iv.z1);
    if (flat_near) push_loop_cap(part, s, in, base, false, part.caps);
    if (flat_far) push_loop_cap(part, s, in, base + n, true, far_caps);
    for (size_t f = 0; f < s.light_facing.size(); ++f) {
      if (!s.light_facing[f]) continue;
      const uint32_t i0 = idx[3 * f], i1 = idx[3 * f + 1], i2 = idx[3 * f + 2];
      const bool on_face = z[i0] >= iv.z0 && z[i1] >= iv.z0 && z[i2] >= iv.z0;
      const uint32_t a = base + i0, b = base + i1, c = base + i2;
      // Near end, as the lit face; far end, reversed.
      if (!flat_near) push_triangle(on_face ? part.zfail_caps : part.caps, a, b, c);
      if (!flat_far) push_triangle(far_caps, a + n, c + n, b + n);
    }
    if (!encloses_light || iv.z1 != kFar) continue;
    for (size_t f = 0; f < s.light_facing.size(); ++f) {
      push_triangle(part.zfail_caps, base + n + idx[3 * f], base + n + idx[3 * f + 1],
                    base + n + idx[3 * f + 2]);
    }
  }
  // The depths of a side's vertices on the ray of local vertex v within [z0, z1]: both ends,
  // and every interval end in between of the leaves holding v (ends at or before v's own
  // depth all lie at v).
  auto ray_depths = [&](uint32_t v, double z0, double z1, std::vector<double>& out) {
    out.assign(1, z0);
    const double after = std::max(z0, z[v]);
    for (uint32_t leaf : vertex_leaves.of(so.global_vertices[v])) {
      for (const geom::DepthInterval& iv : spans(in, leaf)) {
        for (double d : {iv.z0, iv.z1}) {
          if (d > after && d < z1 && d != kOnPlane) out.push_back(d);
        }
      }
    }
    std::sort(out.begin() + 1, out.end());
    out.erase(std::unique(out.begin() + 1, out.end()), out.end());
    out.push_back(z1);
  };
  std::vector<double> d0, d1;
  auto piece = [&](const geom::SilhouetteEdge& e, double z0, double z1) {
    const glm::dvec3 &p0 = so.mesh.positions[e.v0], &p1 = so.mesh.positions[e.v1];
    ray_depths(e.v0, z0, z1, d0);
    ray_depths(e.v1, z0, z1, d1);
    const uint32_t base = static_cast<uint32_t>(part.positions.size());
    const uint32_t n0 = static_cast<uint32_t>(d0.size()), n1 = static_cast<uint32_t>(d1.size());
    for (double d : d0) part.positions.push_back(rays.at(p0, z[e.v0], d));
    for (double d : d1) part.positions.push_back(rays.at(p1, z[e.v1], d));
    // The strip p0(z0) p1(z0) ... p1(z1) p0(z1), counter-clockwise as the quad
    // (p0(z0), p1(z0), p1(z1)), (p0(z0), p1(z1), p0(z1)) it replaces, advancing along the ray
    // whose next vertex is nearer.
    uint32_t i = 0, j = 0;
    while (i + 1 < n0 || j + 1 < n1) {
      if (i + 1 >= n0 || (j + 1 < n1 && d1[j + 1] <= d0[i + 1])) {
        push_triangle(part.sides, base + i, base + n0 + j, base + n0 + j + 1);
        ++j;
      } else {
        push_triangle(part.sides, base + i, base + n0 + j, base + i + 1);
        ++i;
      }
    }
  };
  std::vector<double> splits;
  for (size_t k = 0; k < s.edges.size(); ++k) {
    const geom::SilhouetteEdge& e = s.edges[k];
    const uint32_t other = s.lit_neighbour[k];
    const std::span<const geom::DepthInterval> theirs =
        other == kNoShared || (!in.wedges.empty() && in.modes[other] == CasterMode::kClamped)
            ? std::span<const geom::DepthInterval>()  // a discrete neighbour draws its own
            : spans(in, other);
    splits.clear();
    for (const geom::DepthInterval& iv : theirs) {
      for (double d : {iv.z0, iv.z1}) {
        if (std::isfinite(d) && d != kOnPlane) splits.push_back(d);
      }
    }
    const double below = std::min(z[e.v0], z[e.v1]);  // cuts at or below it change nothing
    for (const geom::DepthInterval& iv : mine) {
      if (iv.z1 <= below) continue;
      double start = iv.z0;
      auto cut = std::upper_bound(splits.begin(), splits.end(), std::max(start, below));
      for (; cut != splits.end() && *cut < iv.z1; ++cut) {
        if (!covers(theirs, start, *cut, below)) piece(e, start, *cut);
        start = *cut;
      }
      if (!covers(theirs, start, iv.z1, below)) piece(e, start, iv.z1);
    }
    part.merged_edges += !theirs.empty();
  }
  return part;
}

// One end of a discretely clamped volume: lambda per vertex along its light ray, and
// whether all of them lie on one slicing plane (then the cap has no area on the screen).
struct End {
  std::vector<double> lambda;
  bool plane = false;     // on a wedge plane
  bool box = false;       // on a receiver-box face
  bool on_plane = false;  // on a wedge plane through the eye: no cap
};

// A candidate end of a blocker's discretely clamped ranges: {x : dot(plane, (x, 1)) >= 0}
// bounds the kept part. A wedge plane (slicing) or a face of the receiver box, which keeps
// the box inside.
struct EndPlane {
  glm::dvec4 plane{0.0};
  bool slicing = true;
};

std::vector<EndPlane> end_planes(const Wedge& wedge, const geom::Bounds& receivers) {
  std::vector<EndPlane> out;
  for (int k = 0; k < wedge.count; ++k) out.push_back({wedge.planes[k], true});
  if (receivers.empty()) return out;
  for (int axis = 0; axis < 3; ++axis) {
    glm::dvec4 low(0.0), high(0.0);
    low[axis] = 1.0;
    low.w = -receivers.min[axis];
    high[axis] = -1.0;
    high.w = receivers.max[axis];
    out.push_back({low, false});
    out.push_back({high, false});
  }
  return out;
}

// An end plane as a clamp of one end, when that is conservative for the whole caster: the
// light outside the half-space {dot(P, x) >= 0} makes it a near end (every vertex outside
// too, every ray entering ahead of it), the light inside a far end (every vertex inside,
// every ray leaving ahead). Anything else (a caster across the plane, a ray that never
// crosses it, the light on it, a wedge plane crossed beyond every receiver) keeps the depth
// ends: the paper's projection is only valid where the ray meets the plane beyond the object
// (§3.2.2); this is the conservative reading of its "extrude from the last plane onto
// which the object can be projected". Returns false, or fills `out`.
bool plane_end(const SubObject& so, const LightRays& rays, const VolumeInput& in,
               const EndPlane& end, bool near, End* out) {
  const glm::dvec4& plane = end.plane;
  const double light_side = glm::dot(plane, in.light_world);
  if (light_side == 0.0 || (light_side < 0.0) != near) return false;
  const glm::dvec3 normal(plane);
  const double beyond = in.blocker_receiver_depths.empty() ? in.receiver_depth
                                                           : in.blocker_receiver_depths[so.blocker];
  if (out != nullptr) {
    out->lambda.resize(so.mesh.positions.size());
    out->plane = end.slicing;
    out->box = !end.slicing;
    out->on_plane = in.planes_through_eye && end.slicing;
  }
  for (size_t v = 0; v < so.mesh.positions.size(); ++v) {
    const glm::dvec3& p = so.mesh.positions[v];
    const double at = glm::dot(normal, p) + plane.w;
    const double slope = glm::dot(normal, rays.dir(p));
    if (near ? (at > 0.0 || slope <= 0.0) : (at < 0.0 || slope >= 0.0)) return false;
    const double lambda = rays.crossing(plane, p);
    if (end.slicing && !(lambda <= rays.to_depth(rays.depth.z(p), beyond))) return false;
    if (out != nullptr) out->lambda[v] = lambda;
  }
  return true;
}

// The end's lambdas by `choice`: -1 the depth end of `iv`, else end plane `choice`.
End make_end(const SubObject& so, const LightRays& rays, const VolumeInput& in,
             std::span<const EndPlane> planes, const geom::DepthInterval& iv, bool near,
             int choice) {
  End end;
  if (choice >= 0 && plane_end(so, rays, in, planes[choice], near, &end)) return end;
  end.lambda.resize(so.mesh.positions.size());
  for (size_t v = 0; v < so.mesh.positions.size(); ++v) {
    end.lambda[v] = rays.to_depth(rays.depth.z(so.mesh.positions[v]), near ? iv.z0 : iv.z1);
  }
  return end;
}

double sum(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0);
}

// Per blocker, the end choices of its discretely clamped leaves (which share one wedge, one
// receiver box and one range): per end, the depth end or the end plane that is valid for
// every such leaf and clamps most (the largest total lambda at the near end, the smallest
// at the far end).
// One choice for the whole blocker puts every leaf's ends at the same points on a shared
// vertex's ray, so that shared edges merge as in the continuous case (§3.3).
struct EndChoice {
  int near = -1;
  int far = -1;
};

EndChoice choose_ends(const Casters& casters, std::span<const uint32_t> leaves,
                      const VolumeInput& in, const LightRays& rays,
                      std::span<const EndPlane> planes, size_t range) {
  EndChoice out;
  if (leaves.empty()) return out;
  const geom::DepthInterval& iv = in.ranges->of(leaves[0])[range];
  for (int e = 0; e < 2; ++e) {
    const bool near = e == 0;
    double best = 0.0;
    for (uint32_t c : leaves)
      best += sum(make_end(casters.sub_objects[c], rays, in, planes, iv, near, -1).lambda);
    int choice = -1;
    for (int k = 0; k < static_cast<int>(planes.size()); ++k) {
      double total = 0.0;
      bool valid = true;
      for (uint32_t c : leaves) {
        End end;
        valid = valid && plane_end(casters.sub_objects[c], rays, in, planes[k], near, &end);
        if (!valid) break;
        total += sum(end.lambda);
      }
      if (valid && (near ? total > best : total < best)) {
        best = total;
        choice = k;
      }
    }
    (near ? out.near : out.far) = choice;
  }
  return out;
}

// Continuous clamping: the receiver-box face, if any, that ends the last interval of every
// clamped leaf in `leaves` (one blocker) more tightly than their depth ends, in total lambda;
// -1 for the depth ends. A face qualifies when it is a far end of every leaf (plane_end) and
// every vertex's ray crosses it past every cut on that ray (the interval starts and inner
// ends of the leaves holding the vertex, where caster_part puts the ray's vertices), so that
// no side piece turns inside out.
int choose_last_end(const Casters& casters, std::span<const uint32_t> leaves, const VolumeInput& in,
                    const LightRays& rays, std::span<const EndPlane> faces) {
  if (leaves.empty()) return -1;
  const VertexLeaves& vertex_leaves = casters.vertex_leaves[casters.sub_objects[leaves[0]].blocker];
  auto last_cut_of = [&](uint32_t leaf) {
    double cut = -kFar;
    const std::span<const geom::DepthInterval> ivs = spans(in, leaf);
    for (size_t k = 0; k < ivs.size(); ++k) {
      cut = std::max(cut, ivs[k].z0);
      if (k + 1 < ivs.size()) cut = std::max(cut, ivs[k].z1);
    }
    return cut;
  };
  double best = 0.0;
  for (uint32_t c : leaves) {
    const std::span<const geom::DepthInterval> mine = in.intervals->of(c);
    if (mine.empty()) return -1;
    for (const glm::dvec3& p : casters.sub_objects[c].mesh.positions)
      best += rays.to_depth(rays.depth.z(p), mine.back().z1);
  }
  // Per leaf and local vertex, the lambda its ray must cross the face past.
  std::vector<std::vector<double>> past(leaves.size());
  for (size_t i = 0; i < leaves.size(); ++i) {
    const SubObject& so = casters.sub_objects[leaves[i]];
    for (size_t v = 0; v < so.mesh.positions.size(); ++v) {
      double cut = -kFar;
      for (uint32_t leaf : vertex_leaves.of(so.global_vertices[v])) {
        cut = std::max(cut, last_cut_of(leaf));
      }
      past[i].push_back(rays.to_depth(rays.depth.z(so.mesh.positions[v]), cut));
    }
  }
  int choice = -1;
  for (int k = 0; k < static_cast<int>(faces.size()); ++k) {
    double total = 0.0;
    bool valid = true;
    for (size_t i = 0; valid && i < leaves.size(); ++i) {
      const SubObject& so = casters.sub_objects[leaves[i]];
      End end;
      valid = plane_end(so, rays, in, faces[k], false, &end);
      for (size_t v = 0; valid && v < end.lambda.size(); ++v) {
        valid = end.lambda[v] > past[i][v];
        total += end.lambda[v];
      }
    }
    if (valid && total < best) {
      best = total;
      choice = k;
    }
  }
  return choice;
}

// A discretely clamped caster (§3.2.2, §3.3) over each of its ranges: near and far ends as
// chosen per range; sides are the silhouette edges' quads between the two ends' vertices
// (not the shared edges whose other side is discretely clamped too: the same quads
// reversed); caps are drawn only at ends off the slicing planes. A range that the wedge
// leaves empty along every ray draws nothing (its leaf's neighbours then meet it in
// zero-length rays at their shared vertices, which get the same ends).
void discrete_range(const SubObject& so, const Silhouette& s, const VolumeInput& in,
                    const LightRays& rays, std::span<const EndPlane> planes,
                    const geom::DepthInterval& iv, EndChoice choice, Part& part,
                    BuildCounts& counts) {
  const uint32_t n = static_cast<uint32_t>(so.mesh.positions.size());
  const uint32_t* idx = so.mesh.indices.data();
  End ends[2] = {make_end(so, rays, in, planes, iv, true, choice.near),
                 make_end(so, rays, in, planes, iv, false, choice.far)};
  // An empty stretch of a ray (its far end before its near end) stays empty; the far end
  // then leaves its plane, and its cap is drawn.
  bool empty = true, far_moved = false;
  for (uint32_t v = 0; v < n; ++v) {
    if (ends[1].lambda[v] > ends[0].lambda[v]) empty = false;
    if (ends[1].lambda[v] >= ends[0].lambda[v]) continue;
    ends[1].lambda[v] = ends[0].lambda[v];
    ends[1].on_plane = false;
    far_moved = true;
  }
  if (empty) return;
  // Which ends take the loop cap: those that move every lit vertex ahead along its ray onto
  // one plane (the end's, or the depth's), or all of them to infinity.
  bool flat[2] = {!s.loop_cap.empty(), !s.loop_cap.empty() && !far_moved};
  bool infinite[2] = {false, false};
  const std::vector<uint32_t>& lit = s.lit_vertices;
  for (int k = 0; k < 2 && !lit.empty(); ++k) {
    infinite[k] = std::isinf(ends[k].lambda[lit[0]]);
    for (uint32_t v : lit) {
      const double lambda = ends[k].lambda[v];
      flat[k] =
          flat[k] && (infinite[k] ? std::isinf(lambda) : lambda > 0.0 && std::isfinite(lambda));
    }
  }
  const uint32_t base = static_cast<uint32_t>(part.positions.size());
  for (const End& end : ends) {
    for (uint32_t v = 0; v < n; ++v) {
      const glm::dvec3& p = so.mesh.positions[v];
      // An infinite end (no plane, no receiver bound): extruded as sv-zfail does.
      part.positions.push_back(std::isinf(end.lambda[v])
                                   ? rays.at(p, rays.depth.z(p), kFar)
                                   : glm::vec4(glm::vec3(p + end.lambda[v] * rays.dir(p)), 1.0f));
    }
    ++(end.plane ? counts.plane_ends : end.box ? counts.box_ends : counts.depth_ends);
  }
  // Which caps z-pass needs: not the near ones on the lit faces (lambda 0 at every vertex),
  // nor the far ones at infinity.
  auto caps_for = [&](const End& end, uint32_t f, double zfail_lambda) -> std::vector<uint32_t>& {
    bool zfail_only = true;
    for (int k = 0; k < 3; ++k)
      zfail_only = zfail_only && end.lambda[idx[3 * f + k]] == zfail_lambda;
    return zfail_only ? part.zfail_caps : part.caps;
  };
  for (uint32_t f = 0; f < s.light_facing.size(); ++f) {
    if (!s.light_facing[f]) continue;
    const uint32_t a = base + idx[3 * f], b = base + idx[3 * f + 1], c = base + idx[3 * f + 2];
    if (!ends[0].on_plane && !flat[0]) push_triangle(caps_for(ends[0], f, 0.0), a, b, c);
    if (!ends[1].on_plane && !flat[1])
      push_triangle(caps_for(ends[1], f, kFar), a + n, c + n, b + n);
  }
  // A loop cap never lies on the caster; at infinity it is the z-fail far cap.
  if (!ends[0].on_plane && flat[0]) push_loop_cap(part, s, in, base, false, part.caps);
  if (!ends[1].on_plane && flat[1])
    push_loop_cap(part, s, in, base + n, true, infinite[1] ? part.zfail_caps : part.caps);
  for (size_t k = 0; k < s.edges.size(); ++k) {
    const geom::SilhouetteEdge& e = s.edges[k];
    const uint32_t other = s.lit_neighbour[k];
    if (other != kNoShared && in.modes[other] == CasterMode::kClamped) {
      ++part.merged_edges;
      continue;
    }
    const uint32_t a = base + e.v0, b = base + e.v1;
    push_triangle(part.sides, a, b, b + n);
    push_triangle(part.sides, a, b + n, a + n);
  }
}

Part discrete_part(const SubObject& so, const Silhouette& s, uint32_t caster, const VolumeInput& in,
                   const LightRays& rays, std::span<const EndPlane> planes,
                   std::span<const EndChoice> choices, BuildCounts& counts) {
  Part part;
  const std::span<const geom::DepthInterval> ranges = in.ranges->of(caster);
  for (size_t r = 0; r < ranges.size(); ++r) {
    discrete_range(so, s, in, rays, planes, ranges[r], choices[r], part, counts);
  }
  return part;
}

}  // namespace

VolumeBuffers build_volumes(const Casters& casters, const VolumeInput& input, BuildCounts& counts) {
  const size_t n = casters.sub_objects.size();
  std::vector<LightRays> blocker_rays;
  blocker_rays.reserve(casters.splits.size());
  for (size_t b = 0; b < casters.splits.size(); ++b) {
    blocker_rays.emplace_back(input.light_world,
                              input.blocker_depths.empty() ? input.depth : input.blocker_depths[b]);
  }
  const bool discrete = !input.wedges.empty();
  // Clamped leaves per blocker; blockers with a standard leaf keep depth ends (continuous).
  std::vector<std::vector<uint32_t>> leaves(casters.splits.size());
  std::vector<uint8_t> has_standard(casters.splits.size(), 0);
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t b = casters.sub_objects[i].blocker;
    if (input.modes[i] == CasterMode::kClamped) leaves[b].push_back(i);
    has_standard[b] |= input.modes[i] == CasterMode::kStandard;
  }
  // Blockers around the light: those the caller found so, and closed meshes without a
  // single light-facing face.
  std::vector<uint8_t> encloses_light(casters.splits.size(), 1);
  for (uint32_t i = 0; i < n; ++i) {
    if (input.silhouettes[i].lit_faces != 0) encloses_light[casters.sub_objects[i].blocker] = 0;
  }
  for (size_t b = 0; b < input.around_light.size(); ++b) encloses_light[b] |= input.around_light[b];
  // Continuous: a blocker whose receiver box has a face that ends its leaves' last intervals
  // more tightly gets those ends on it (kOnPlane), in a copy of the intervals.
  geom::OccupiedIntervals on_faces;
  VolumeInput in = input;
  std::vector<uint8_t> on_face(casters.splits.size(), 0);
  if (!discrete && input.intervals != nullptr && !input.receiver_boxes.empty()) {
    on_faces = *input.intervals;
    tbb::parallel_for(size_t{0}, leaves.size(), [&](size_t b) {
      if (leaves[b].empty() || has_standard[b]) return;
      const std::vector<EndPlane> faces = end_planes(Wedge{}, input.receiver_boxes[b]);
      const int k = choose_last_end(casters, leaves[b], input, blocker_rays[b], faces);
      if (k < 0) return;
      blocker_rays[b].end_plane = faces[static_cast<size_t>(k)].plane;
      on_face[b] = 1;
      for (uint32_t c : leaves[b]) on_faces.intervals[on_faces.offsets[c + 1] - 1].z1 = kOnPlane;
    });
    in.intervals = &on_faces;
  }
  std::vector<Part> parts(n);
  std::vector<BuildCounts> discrete_counts(n);
  // Per blocker, its candidate end planes and the end choices of each of its ranges (shared
  // by all its leaves).
  std::vector<std::vector<EndPlane>> planes(casters.splits.size());
  std::vector<std::vector<EndChoice>> choices(casters.splits.size());
  if (discrete) {
    tbb::parallel_for(size_t{0}, leaves.size(), [&](size_t b) {
      if (leaves[b].empty()) return;
      planes[b] =
          end_planes(input.wedges[leaves[b][0]],
                     input.receiver_boxes.empty() ? geom::Bounds() : input.receiver_boxes[b]);
      const size_t ranges = input.ranges->of(leaves[b][0]).size();
      for (size_t r = 0; r < ranges; ++r) {
        choices[b].push_back(choose_ends(casters, leaves[b], input, blocker_rays[b], planes[b], r));
      }
    });
  }
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    const uint32_t c = static_cast<uint32_t>(i);
    const SubObject& so = casters.sub_objects[i];
    const LightRays& rays = blocker_rays[so.blocker];
    if (discrete && input.modes[i] == CasterMode::kClamped) {
      parts[i] = discrete_part(so, input.silhouettes[i], c, input, rays, planes[so.blocker],
                               choices[so.blocker], discrete_counts[i]);
    } else if (input.modes[i] != CasterMode::kCulled) {
      parts[i] = caster_part(so, input.silhouettes[i], c, in, rays,
                             casters.vertex_leaves[so.blocker], encloses_light[so.blocker] != 0);
    }
  });
  // The blockers whose volumes all stay clear of the eye: the z-pass group.
  std::vector<uint8_t> zpass(casters.splits.size(), input.eye.empty() ? 0 : 1);
  for (size_t i = 0; i < n && !input.eye.empty(); ++i) {
    const uint32_t b = casters.sub_objects[i].blocker;
    switch (input.modes[i]) {
      case CasterMode::kCulled:
        break;
      case CasterMode::kStandard:
        zpass[b] = 0;
        break;
      case CasterMode::kClamped:
        if (encloses_light[b] || !(input.eye_off_rays[i] || clear_of(parts[i], input.eye)))
          zpass[b] = 0;
        break;
    }
  }
  std::vector<glm::vec4> positions;
  std::vector<uint32_t> sides, caps, zpass_triangles;
  for (size_t i = 0; i < n; ++i) {
    const Part& part = parts[i];
    if (input.modes[i] == CasterMode::kClamped) {
      ++counts.clamped_casters;
      counts.intervals += spans(input, static_cast<uint32_t>(i)).size();
      counts.plane_ends += discrete_counts[i].plane_ends;
      counts.depth_ends += discrete_counts[i].depth_ends;
      counts.box_ends +=
          discrete ? discrete_counts[i].box_ends : on_face[casters.sub_objects[i].blocker];
    } else if (input.modes[i] == CasterMode::kStandard) {
      ++counts.standard_casters;
    }
    counts.merged_edges += part.merged_edges;
    const uint32_t base = static_cast<uint32_t>(positions.size());
    positions.insert(positions.end(), part.positions.begin(), part.positions.end());
    auto append = [base](std::vector<uint32_t>& to, const std::vector<uint32_t>& from) {
      for (uint32_t k : from) to.push_back(base + k);
    };
    if (zpass[casters.sub_objects[i].blocker] && input.modes[i] != CasterMode::kCulled) {
      ++counts.zpass_casters;
      counts.buried_caps += part.buried_caps;
      append(zpass_triangles, part.sides);
      append(zpass_triangles, part.caps);
    } else {
      append(sides, part.sides);
      append(caps, part.caps);
      append(caps, part.zfail_caps);
    }
  }
  for (const geom::VolumeGeometry& soup : input.soups) append_volume(soup, positions, sides, caps);
  return upload_volume_buffers(positions, std::move(sides), caps, zpass_triangles);
}

}  // namespace shadow::cc
