// SPDX-License-Identifier: GPL-3.0-or-later
// Shadow-volume geometry: Everitt & Kilgard's robust z-fail volume (front cap = light-facing
// faces, sides = silhouette edges extruded to w = 0, back cap = the other faces at infinity),
// and the CC clamped volume of Lloyd et al. 2004 §3.3 (sides spanning one occupied depth
// interval, caps at both of its ends).
//
// Orientation: a light-facing face is counter-clockwise seen from the light, and the volume
// lies behind it, so the front cap keeps the mesh winding. A silhouette edge (v0, v1) runs as
// in the non-lit face's winding, i.e. against the lit face, so the side quad
// (v0, v1, v1', v0') traverses the edge opposite to the front cap and its extruded edge
// opposite to the back cap: every directed edge of the result is matched by its reverse.
#include "geom/shadow_volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <glm/geometric.hpp>

namespace geom {
namespace {

void push_triangle(std::vector<uint32_t>& out, uint32_t a, uint32_t b, uint32_t c) {
  out.push_back(a);
  out.push_back(b);
  out.push_back(c);
}

enum class BackCap { kNone, kUnlitFaces, kLitFacesReversed };

// Front cap = the caster's lit faces; back cap per `back`, shifted by `shift` (the far copy
// of the vertices). Parallel over fixed chunks with a prefix over their counts, so the output
// order is the face order whatever the thread count.
void build_caps(const Mesh& mesh, const SilhouetteEdges& silhouette, uint32_t shift, BackCap back,
                VolumeGeometry& out) {
  const bool subset = !silhouette.faces.empty();
  const size_t count = subset ? silhouette.faces.size() : mesh.face_count();
  const uint8_t* lit = silhouette.light_facing.data();
  const uint32_t* faces = silhouette.faces.data();
  const uint32_t* idx = mesh.indices.data();
  constexpr size_t kChunk = 32768;
  const size_t chunk_count = (count + kChunk - 1) / kChunk;
  std::vector<size_t> lit_before(chunk_count + 1, 0);
  tbb::parallel_for(size_t(0), chunk_count, [&](size_t c) {
    size_t k = 0;
    for (size_t i = c * kChunk, end = std::min(count, (c + 1) * kChunk); i < end; ++i)
      k += lit[i] != 0;
    lit_before[c + 1] = k;
  });
  for (size_t c = 0; c < chunk_count; ++c) lit_before[c + 1] += lit_before[c];
  const size_t lit_total = lit_before[chunk_count];
  out.front_cap_indices.resize(3 * lit_total);
  const size_t back_total =
      back == BackCap::kNone ? 0 : (back == BackCap::kUnlitFaces ? count - lit_total : lit_total);
  out.back_cap_indices.resize(3 * back_total);
  uint32_t* front = out.front_cap_indices.data();
  uint32_t* backs = out.back_cap_indices.data();
  tbb::parallel_for(size_t(0), chunk_count, [&](size_t c) {
    size_t fi = 3 * lit_before[c];
    size_t bi = back == BackCap::kUnlitFaces ? 3 * (c * kChunk - lit_before[c]) : 3 * lit_before[c];
    for (size_t i = c * kChunk, end = std::min(count, (c + 1) * kChunk); i < end; ++i) {
      const size_t f = subset ? faces[i] : i;
      const uint32_t a = idx[3 * f], b = idx[3 * f + 1], d = idx[3 * f + 2];
      if (lit[i]) {
        front[fi++] = a;
        front[fi++] = b;
        front[fi++] = d;
        if (back == BackCap::kLitFacesReversed) {
          backs[bi++] = a + shift;
          backs[bi++] = d + shift;
          backs[bi++] = b + shift;
        }
      } else if (back == BackCap::kUnlitFaces) {
        backs[bi++] = a + shift;
        backs[bi++] = b + shift;
        backs[bi++] = d + shift;
      }
    }
  });
}

// A plane's inside half-space {p : dot(n, p) + d >= 0}.
struct HalfSpace {
  glm::dvec3 n{0.0};
  double d = 0.0;
};

// Sutherland-Hodgman: the part of the convex polygon `poly` inside `h`.
std::vector<glm::dvec3> clip_polygon(const std::vector<glm::dvec3>& poly, const HalfSpace& h) {
  std::vector<glm::dvec3> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const glm::dvec3& a = poly[i];
    const glm::dvec3& b = poly[(i + 1) % poly.size()];
    const double da = glm::dot(h.n, a) + h.d, db = glm::dot(h.n, b) + h.d;
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

// The largest light depth of `box` within the half-spaces (a convex polyhedron's largest
// linear value lies at a vertex, and every vertex that is not the frustum's apex lies on a
// face of the box); -infinity when nothing of the box is inside.
double largest_depth_within(const Bounds& box, const std::array<HalfSpace, 4>& sides,
                            const LightDepth& depth) {
  double largest = -std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    for (const double w : {box.min[axis], box.max[axis]}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      std::vector<glm::dvec3> face(4);
      for (int k = 0; k < 4; ++k) {
        face[k][axis] = w;
        face[k][u] = (k == 1 || k == 2) ? box.max[u] : box.min[u];
        face[k][v] = k >= 2 ? box.max[v] : box.min[v];
      }
      for (const HalfSpace& h : sides) face = clip_polygon(face, h);
      for (const glm::dvec3& p : face) largest = std::max(largest, depth.z(p));
    }
  }
  return largest;
}

// The four planes through the light (or along a directional light's rays) that hold the box
// `caster` between them, in the frame (axis, e1, e2), each pushed a hair outward.
std::array<HalfSpace, 4> caster_frustum(const Bounds& caster, glm::dvec3 l, bool directional,
                                        const glm::dvec3& axis) {
  const glm::dvec3 e1 = glm::normalize(
      glm::cross(axis, std::abs(axis.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0)));
  const glm::dvec3 e2 = glm::cross(axis, e1);
  glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 p((corner & 1) ? caster.max.x : caster.min.x,
                       (corner & 2) ? caster.max.y : caster.min.y,
                       (corner & 4) ? caster.max.z : caster.min.z);
    const glm::dvec3 q = directional ? p : p - l;
    const double z = directional ? 1.0 : glm::dot(axis, q);  // > 0: volume_end checked it
    const glm::dvec2 uv(glm::dot(e1, q) / z, glm::dot(e2, q) / z);
    lo = glm::min(lo, uv);
    hi = glm::max(hi, uv);
  }
  const glm::dvec2 pad = 1e-6 * (hi - lo) + 1e-9 * (glm::abs(lo) + glm::abs(hi)) + 1e-12;
  lo -= pad;
  hi += pad;
  // Point light: lo.x z(p) <= dot(e1, p - l) <= hi.x z(p), z(p) = dot(axis, p - l).
  // Directional: lo.x <= dot(e1, p) <= hi.x.
  auto side = [&](const glm::dvec3& e, double bound, double sign) {
    HalfSpace h;
    if (directional) {
      h.n = sign * e;
      h.d = -sign * bound;
    } else {
      h.n = sign * (e - bound * axis);
      h.d = -glm::dot(h.n, l);
    }
    return h;
  };
  return {side(e1, lo.x, 1.0), side(e1, hi.x, -1.0), side(e2, lo.y, 1.0), side(e2, hi.y, -1.0)};
}

}  // namespace

std::optional<VolumeEnd> volume_end(const Bounds& caster, const Bounds& receivers,
                                    glm::dvec4 light) {
  if (caster.empty()) return std::nullopt;
  const bool directional = light.w == 0.0;
  const glm::dvec3 l = directional ? glm::dvec3(light) : glm::dvec3(light) / light.w;
  glm::dvec3 axis = directional ? -l : caster.center() - l;
  const double axis_length = glm::length(axis);
  if (!(axis_length > 0.0) || !std::isfinite(axis_length)) return std::nullopt;
  axis /= axis_length;
  const VolumeEnd unit{.depth = light_depth(light, axis)};
  // Within 75 degrees of the axis: an extruded vertex lands at most 1 / cos(75) ~ 3.9 times
  // the end plane's distance from the light.
  constexpr double kMinCosine = 0.2588;
  double largest = -std::numeric_limits<double>::infinity();
  double smallest = std::numeric_limits<double>::infinity();
  for (const Bounds* box : {&caster, &receivers}) {
    if (box->empty()) continue;
    for (int corner = 0; corner < 8; ++corner) {
      const glm::dvec3 p((corner & 1) ? box->max.x : box->min.x,
                         (corner & 2) ? box->max.y : box->min.y,
                         (corner & 4) ? box->max.z : box->min.z);
      const double z = unit.depth.z(p);
      if (box == &caster && !directional && !(z > kMinCosine * glm::length(p - l))) {
        return std::nullopt;
      }
      // The receivers count only where the volume can reach them: inside the planes through
      // the light that hold the caster (below).
      if (box == &caster) largest = std::max(largest, z);
      smallest = std::min(smallest, z);
    }
  }
  if (!receivers.empty()) {
    largest = std::max(
        largest,
        largest_depth_within(receivers, caster_frustum(caster, l, directional, axis), unit.depth));
  }
  // Past the last receiver by a margin, so that no receiving surface meets the far cap.
  VolumeEnd end = unit;
  end.far = largest + 1e-3 * (largest - smallest) + 1e-9 * std::abs(largest);
  if (!std::isfinite(end.far)) return std::nullopt;
  return end;
}

std::vector<glm::vec4> volume_positions(const Mesh& mesh, glm::dvec4 light_object,
                                        const std::optional<VolumeEnd>& end) {
  const uint32_t n = uint32_t(mesh.positions.size());
  const bool apex = volume_has_apex(light_object, end);
  std::optional<DepthMover> mover;
  if (end) mover.emplace(light_object, end->depth);
  std::vector<glm::vec4> out(apex ? n + 1 : 2 * size_t(n));
  const glm::dvec3* p = mesh.positions.data();
  glm::vec4* q = out.data();
  tbb::parallel_for(
      tbb::blocked_range<uint32_t>(0, n, 16384), [&](const tbb::blocked_range<uint32_t>& r) {
        for (uint32_t v = r.begin(); v != r.end(); ++v) {
          q[v] = glm::vec4(glm::vec3(p[v]), 1.0f);
          if (apex) continue;
          // Extrusions computed in double, then rounded once.
          q[n + v] = end ? glm::vec4(glm::vec3(mover->to(p[v], end->far)), 1.0f)
                         : glm::vec4(glm::vec3(p[v] - glm::dvec3(light_object)), 0.0f);
        }
      });
  if (apex) q[n] = glm::vec4(glm::vec3(-light_object), 0.0f);
  return out;
}

VolumeGeometry build_shadow_volume(const Mesh& mesh, const EdgeAdjacency& adjacency,
                                   const SilhouetteEdges& silhouette, glm::dvec4 light_object,
                                   const std::optional<VolumeEnd>& end) {
  (void)adjacency;  // the silhouette already carries the oriented edges
  VolumeGeometry out;
  const uint32_t n = uint32_t(mesh.positions.size());
  const bool apex = volume_has_apex(light_object, end);
  out.positions = volume_positions(mesh, light_object, end);

  out.side_indices.reserve(silhouette.edges.size() * (apex ? 3 : 6));
  for (const SilhouetteEdge& s : silhouette.edges) {
    if (apex) {
      push_triangle(out.side_indices, s.v0, s.v1, n);
    } else {
      push_triangle(out.side_indices, s.v0, s.v1, s.v1 + n);
      push_triangle(out.side_indices, s.v0, s.v1 + n, s.v0 + n);
    }
  }

  // An open caster has no back-facing faces covering its shadow: close the volume with the
  // lit faces themselves, reversed, at the far end. A directional back cap at infinity would
  // have zero area.
  build_caps(
      mesh, silhouette, n,
      apex ? BackCap::kNone : (silhouette.open ? BackCap::kLitFacesReversed : BackCap::kUnlitFaces),
      out);
  return out;
}

LightDepth light_depth(glm::dvec4 light_object, glm::dvec3 view_axis) {
  const glm::dvec3 l(light_object);
  LightDepth depth;
  if (light_object.w == 0.0) {
    depth.axis = view_axis == glm::dvec3(0.0) ? -l : view_axis;
    depth.offset = 0.0;
  } else {
    depth.axis = view_axis;
    depth.offset = -glm::dot(view_axis, l / light_object.w);
  }
  return depth;
}

VolumeGeometry build_clamped_shadow_volume(const Mesh& mesh, const EdgeAdjacency& adjacency,
                                           const SilhouetteEdges& silhouette,
                                           glm::dvec4 light_object, const LightDepth& depth,
                                           double z0, double z1) {
  (void)adjacency;
  VolumeGeometry out;
  const uint32_t n = uint32_t(mesh.positions.size());
  out.positions.resize(2 * size_t(n));
  const DepthMover mover(light_object, depth);
  for (uint32_t v = 0; v < n; ++v) {
    const glm::dvec3& p = mesh.positions[v];
    out.positions[v] = glm::vec4(glm::vec3(mover.to(p, z0)), 1.0f);
    out.positions[n + v] = glm::vec4(glm::vec3(mover.to(p, z1)), 1.0f);
  }

  out.side_indices.reserve(silhouette.edges.size() * 6);
  for (const SilhouetteEdge& s : silhouette.edges) {
    push_triangle(out.side_indices, s.v0, s.v1, s.v1 + n);
    push_triangle(out.side_indices, s.v0, s.v1 + n, s.v0 + n);
  }
  build_caps(mesh, silhouette, n, BackCap::kLitFacesReversed, out);
  return out;
}

}  // namespace geom
