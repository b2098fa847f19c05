// SPDX-License-Identifier: GPL-3.0-or-later
// Continuous clamping of CC shadow volumes (Lloyd et al. 2004 §3.2.1).
#include "cc/clamping.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "geom/error.hpp"

namespace shadow::cc {

namespace {
constexpr float kEverywhere = 1e30f;  // finite, as the sweep-and-prune requires
}  // namespace

namespace {

// `box` grown by `pad` world units in every direction: its depths by pad * sqrt(3) (a cube of
// half-size pad, seen along any axis) and, in a perspective view, its rectangle by the
// largest image motion of such a displacement, |d| (1 + |x|) / (z - |d|); an orthographic
// image moves by |d|. A box whose grown part reaches the light's plane becomes unbounded.
geom::LightSpaceBox grown(const geom::LightView& view, geom::LightSpaceBox box, double pad) {
  const double d = pad * std::sqrt(3.0);
  box.zmin -= d;
  box.zmax += d;
  if (!box.in_front) return box;
  double image = d;
  if (view.projection == geom::LightProjection::kPerspective) {
    if (!(box.zmin > 0.0)) {
      box.in_front = false;
      box.inside = false;
      box.rect = view.window;
      return box;
    }
    const double x = std::max({std::abs(double(box.rect.min_x)), std::abs(double(box.rect.max_x)),
                               std::abs(double(box.rect.min_y)), std::abs(double(box.rect.max_y))});
    image = d * (1.0 + x) / box.zmin;
  }
  const auto out = [](double v) { return static_cast<float>(v); };
  box.rect = {std::nextafter(out(box.rect.min_x - image), -kEverywhere),
              std::nextafter(out(box.rect.min_y - image), -kEverywhere),
              std::nextafter(out(box.rect.max_x + image), kEverywhere),
              std::nextafter(out(box.rect.max_y + image), kEverywhere)};
  const geom::Rect& w = view.window;
  box.inside = box.rect.min_x >= w.min_x && box.rect.max_x <= w.max_x &&
               box.rect.min_y >= w.min_y && box.rect.max_y <= w.max_y;
  return box;
}

}  // namespace

void Overlaps::update(const geom::LightView& view, const PointSets& items, double pad,
                      std::span<const uint8_t> active) {
  const size_t count = items.size();
  light_boxes_.resize(count);
  id_of_item_.resize(count, kNone);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 256),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i != r.end(); ++i) {
                        light_boxes_[i] = grown(view, geom::project_points(view, items.of(i)), pad);
                      }
                    });
  for (uint32_t i = 0; i < count; ++i) {
    geom::LightSpaceBox& lb = light_boxes_[i];
    // project_points gives such a box the window, conservative only for casters inside it;
    // clamped casters may lie outside (all that clamping needs is to be in front).
    if (!lb.in_front) lb.rect = {-kEverywhere, -kEverywhere, kEverywhere, kEverywhere};
    const bool behind = view.projection == geom::LightProjection::kPerspective && lb.zmax <= 0.0;
    const bool on = active[i] && !behind;
    uint32_t& id = id_of_item_[i];
    if (on && id == kNone) {
      id = sap_.add(lb.rect);
      if (item_of_id_.size() <= id) item_of_id_.resize(id + 1, kNone);
      item_of_id_[id] = i;
    } else if (on) {
      sap_.update(id, lb.rect);
    } else if (id != kNone) {
      sap_.remove(id);
      id = kNone;
    }
  }
  sap_.commit();
  pairs_.clear();
  for (const geom::BoxPair& p : sap_.pairs()) {
    const uint32_t a = item_of_id_[p.a], b = item_of_id_[p.b];
    pairs_.push_back({std::min(a, b), std::max(a, b)});
  }
}

namespace {

std::vector<geom::DepthBox> depth_boxes(const Overlaps& overlaps, const Roles& roles) {
  const auto boxes = overlaps.light_boxes();
  std::vector<geom::DepthBox> out(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) {
    out[i] = {.zmin = boxes[i].zmin,
              .zmax = boxes[i].zmax,
              .caster = roles.caster[i] != 0,
              .receiver = roles.receiver[i] != 0,
              .cap_vertices = roles.cap_vertices[i],
              .silhouette_vertices = roles.silhouette_vertices[i]};
  }
  return out;
}

}  // namespace

geom::OccupiedIntervals clamp_intervals(const Overlaps& overlaps, const Roles& roles,
                                        const geom::OccupiedIntervalOptions& options) {
  const std::vector<geom::DepthBox> boxes = depth_boxes(overlaps, roles);
  geom::OccupiedIntervalOptions finer = options;
  finer.may_hold = [&roles](uint32_t t, uint32_t s) { return may_hold(roles, t, s); };
  return geom::occupied_intervals(boxes, overlaps.pairs(), finer);
}

bool may_hold(const Roles& roles, uint32_t t, uint32_t s) {
  if (!roles.solid.empty() && roles.solid[t] != Roles::kNoSolid && roles.solid[t] == roles.solid[s])
    return false;
  if (roles.front_offsets.empty() || roles.world.empty()) return true;
  const uint32_t first = roles.front_offsets[t], last = roles.front_offsets[t + 1];
  if (first == last) return true;
  const geom::Bounds& box = roles.world[s];
  for (uint32_t k = first; k < last; ++k) {
    const glm::dvec4& p = roles.front_planes[k];
    // The box's least value of the plane, less the growth (the unpadded box's).
    double least = p.w;
    for (int axis = 0; axis < 3; ++axis) {
      least += p[axis] * (p[axis] > 0.0 ? box.min[axis] : box.max[axis]) +
               std::abs(p[axis]) * roles.world_pad;
    }
    if (least < -roles.plane_tolerance) return true;  // partly behind this face
  }
  return false;
}

std::optional<FacePlanes> face_planes(const geom::Mesh& mesh, std::span<const uint8_t> included,
                                      size_t max_planes) {
  FacePlanes out;
  out.of_face.assign(mesh.face_count(), kNoPlane);
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    if (!included.empty() && !included[f]) continue;
    const glm::dvec3& a = mesh.positions[mesh.indices[3 * f]];
    const glm::dvec3& b = mesh.positions[mesh.indices[3 * f + 1]];
    const glm::dvec3& c = mesh.positions[mesh.indices[3 * f + 2]];
    const glm::dvec3 normal = glm::cross(b - a, c - a);
    const double length = glm::length(normal);
    if (!(length > 0.0)) continue;  // a degenerate face: no plane, no ray through it
    const glm::dvec3 n = normal / length;
    const glm::dvec4 plane(n, -std::max({glm::dot(n, a), glm::dot(n, b), glm::dot(n, c)}));
    auto same = [&](const glm::dvec4& q) {
      return glm::dot(glm::dvec3(q), n) > 1.0 - 1e-12 &&
             std::abs(q.w - plane.w) <= 1e-9 * (1.0 + std::abs(plane.w));
    };
    const auto found = std::find_if(out.planes.begin(), out.planes.end(), same);
    if (found != out.planes.end()) {
      out.of_face[f] = static_cast<uint32_t>(found - out.planes.begin());
      continue;
    }
    if (out.planes.size() == max_planes) return std::nullopt;
    out.of_face[f] = static_cast<uint32_t>(out.planes.size());
    out.planes.push_back(plane);
  }
  return out;
}

std::vector<glm::dvec4> front_planes(const geom::Mesh& mesh, std::span<const uint8_t> light_facing,
                                     size_t max_planes) {
  std::optional<FacePlanes> planes = face_planes(mesh, light_facing, max_planes);
  return planes ? std::move(planes->planes) : std::vector<glm::dvec4>();
}

std::vector<geom::Bounds> receivers_in_volumes(const Overlaps& overlaps, const Roles& roles,
                                               std::span<const geom::Bounds> world) {
  const auto boxes = overlaps.light_boxes();
  std::vector<geom::Bounds> out(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) {
    if (roles.caster[i] && roles.receiver[i] && may_hold(roles, i, i)) out[i] = world[i];
  }
  auto visit = [&](uint32_t t, uint32_t s) {
    if (!roles.caster[t] || !roles.receiver[s] || !(boxes[s].zmax > boxes[t].zmin)) return;
    if (!may_hold(roles, t, s)) return;
    out[t].extend(world[s].min);
    out[t].extend(world[s].max);
  };
  for (const geom::BoxPair& p : overlaps.pairs()) {
    visit(p.a, p.b);
    visit(p.b, p.a);
  }
  return out;
}

namespace {

// Meshes of at most this many face planes are tiled per plane (ReceiverTile::plane).
constexpr size_t kMaxTilePlanes = 32;

// Sutherland-Hodgman: the part of a convex polygon where side(p) >= 0; `pin` puts each new
// crossing point exactly on the cut.
template <class Side, class Pin>
std::vector<glm::dvec3> clip_where(const std::vector<glm::dvec3>& polygon, Side side, Pin pin) {
  std::vector<glm::dvec3> out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec3& a = polygon[i];
    const glm::dvec3& b = polygon[(i + 1) % polygon.size()];
    const double da = side(a), db = side(b);
    if (da >= 0.0) out.push_back(a);
    if ((da < 0.0) != (db < 0.0)) {
      glm::dvec3 p = a + (b - a) * (da / (da - db));
      pin(p);
      out.push_back(p);
    }
  }
  return out;
}

// The part with p[axis] >= value (side > 0) or <= value (side < 0), crossings exactly on it
// whatever the rounding.
std::vector<glm::dvec3> clip(const std::vector<glm::dvec3>& polygon, int axis, double value,
                             double side) {
  return clip_where(
      polygon, [&](const glm::dvec3& p) { return side * (p[axis] - value); },
      [&](glm::dvec3& p) { p[axis] = value; });
}

// The part with dot(plane, (p, 1)) >= offset (front) or <= offset.
std::vector<glm::dvec3> clip(const std::vector<glm::dvec3>& polygon, const glm::dvec4& plane,
                             double offset, bool front) {
  const double sign = front ? 1.0 : -1.0;
  return clip_where(
      polygon,
      [&](const glm::dvec3& p) {
        return sign * (glm::dot(glm::dvec3(plane), p) + plane.w - offset);
      },
      [](glm::dvec3&) {});
}

// The pieces of `polygon` outside `solid` grown by `tolerance` (one per face plane crossed).
void outside_pieces(std::vector<glm::dvec3> polygon, const ConvexSolid& solid, double tolerance,
                    std::vector<std::vector<glm::dvec3>>& out) {
  for (const glm::dvec4& plane : solid.planes) {
    std::vector<glm::dvec3> outside = clip(polygon, plane, tolerance, true);
    if (outside.size() >= 3) out.push_back(std::move(outside));
    polygon = clip(polygon, plane, tolerance, false);
    if (polygon.size() < 3) return;
  }
}

// `piece` less every solid of `covers` that its box meets.
std::vector<std::vector<glm::dvec3>> uncovered(std::vector<glm::dvec3> piece,
                                               std::span<const ConvexSolid> covers,
                                               double tolerance) {
  std::vector<std::vector<glm::dvec3>> pieces{std::move(piece)};
  for (const ConvexSolid& solid : covers) {
    std::vector<std::vector<glm::dvec3>> next;
    for (std::vector<glm::dvec3>& p : pieces) {
      geom::Bounds box;
      for (const glm::dvec3& q : p) box.extend(q);
      if (box.overlaps(solid.bounds)) {
        outside_pieces(std::move(p), solid, tolerance, next);
      } else {
        next.push_back(std::move(p));
      }
    }
    pieces = std::move(next);
  }
  return pieces;
}

}  // namespace

std::vector<ReceiverTile> receiver_tiles(const geom::Mesh& mesh, double cell, int max_cells,
                                         std::span<const ConvexSolid> covers, double tolerance,
                                         bool per_plane) {
  const geom::Bounds box = geom::compute_bounds(mesh);
  if (box.empty()) return {};
  auto unique = [](std::vector<glm::dvec3> points) {
    auto less = [](const glm::dvec3& a, const glm::dvec3& b) {
      return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
    };
    std::sort(points.begin(), points.end(), less);
    points.erase(std::unique(points.begin(), points.end()), points.end());
    return points;
  };
  // Cell counts and indices are clamped as doubles before they become ints: a flat side of
  // the box (a plane receiver) divides 0 by 0, and a NaN or an infinity cast to int is
  // undefined (UBSan found it on a planar glTF model).
  auto clamped = [](double value, int lo, int hi) {
    return std::isnan(value) ? lo : static_cast<int>(std::clamp(value, double(lo), double(hi)));
  };
  glm::ivec3 n(1);
  for (int k = 0; k < 3; ++k) {
    n[k] = clamped(std::ceil((box.max[k] - box.min[k]) / cell), 1, max_cells);
  }
  if (n == glm::ivec3(1)) return {{box, unique(mesh.positions)}};
  const glm::dvec3 size = (box.max - box.min) / glm::dvec3(n);
  const std::optional<FacePlanes> planes =
      per_plane ? face_planes(mesh, {}, kMaxTilePlanes) : std::nullopt;
  const size_t per_cell = planes ? std::max<size_t>(planes->planes.size(), 1) : 1;
  std::vector<ReceiverTile> cells(static_cast<size_t>(n.x) * n.y * n.z * per_cell);
  auto cell_of = [&](double x, int k) {
    return n[k] == 1 ? 0 : clamped(std::floor((x - box.min[k]) / size[k]), 0, n[k] - 1);
  };
  for (size_t t = 0; t < mesh.face_count(); ++t) {
    const std::vector<glm::dvec3> triangle = {mesh.positions[mesh.indices[3 * t]],
                                              mesh.positions[mesh.indices[3 * t + 1]],
                                              mesh.positions[mesh.indices[3 * t + 2]]};
    geom::Bounds tb;
    for (const glm::dvec3& p : triangle) tb.extend(p);
    const glm::ivec3 lo(cell_of(tb.min.x, 0), cell_of(tb.min.y, 1), cell_of(tb.min.z, 2));
    const glm::ivec3 hi(cell_of(tb.max.x, 0), cell_of(tb.max.y, 1), cell_of(tb.max.z, 2));
    for (int z = lo.z; z <= hi.z; ++z) {
      for (int y = lo.y; y <= hi.y; ++y) {
        for (int x = lo.x; x <= hi.x; ++x) {
          const glm::ivec3 c(x, y, z);
          std::vector<glm::dvec3> piece = triangle;
          for (int k = 0; k < 3 && !piece.empty(); ++k) {
            // The outermost cells reach the box faces exactly (no rounding at the border).
            const double lo_k = c[k] == 0 ? box.min[k] : box.min[k] + size[k] * c[k];
            const double hi_k = c[k] == n[k] - 1 ? box.max[k] : box.min[k] + size[k] * (c[k] + 1);
            piece = clip(piece, k, lo_k, 1.0);
            if (!piece.empty()) piece = clip(piece, k, hi_k, -1.0);
          }
          const uint32_t plane = planes ? planes->of_face[t] : kNoPlane;
          if (piece.empty() || (planes && plane == kNoPlane)) continue;  // degenerate face
          ReceiverTile& tile = cells[((static_cast<size_t>(z) * n.y + y) * n.x + x) * per_cell +
                                     (planes ? plane : 0)];
          if (planes) {
            tile.plane = planes->planes[plane];
            tile.has_plane = true;
          }
          for (const std::vector<glm::dvec3>& part : uncovered(piece, covers, tolerance)) {
            for (const glm::dvec3& p : part) tile.bounds.extend(p);
            tile.points.insert(tile.points.end(), part.begin(), part.end());
          }
        }
      }
    }
  }
  std::erase_if(cells, [](const ReceiverTile& t) { return t.bounds.empty(); });
  for (ReceiverTile& t : cells) t.points = unique(std::move(t.points));
  return cells;
}

double gap_area_pixels(const geom::LightView& view, const geom::Rect& rect, double z0, double z1,
                       const glm::dmat4& clip_from_world, int width, int height) {
  const double full = static_cast<double>(width) * height;
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (int i = 0; i < 8; ++i) {
    const double x = i & 1 ? rect.max_x : rect.min_x;
    const double y = i & 2 ? rect.max_y : rect.min_y;
    const double z = i & 4 ? z1 : z0;
    // The world point at image (x, y) and planar depth z.
    const glm::dvec3 world = view.projection == geom::LightProjection::kPerspective
                                 ? view.origin + z * (view.axis + x * view.u + y * view.v)
                                 : x * view.u + y * view.v + z * view.axis;
    const glm::dvec4 clip = clip_from_world * glm::dvec4(world, 1.0);
    if (clip.w <= 1e-9) return full;
    lo_x = std::min(lo_x, clip.x / clip.w);
    hi_x = std::max(hi_x, clip.x / clip.w);
    lo_y = std::min(lo_y, clip.y / clip.w);
    hi_y = std::max(hi_y, clip.y / clip.w);
  }
  const double w = std::clamp(hi_x, -1.0, 1.0) - std::clamp(lo_x, -1.0, 1.0);
  const double h = std::clamp(hi_y, -1.0, 1.0) - std::clamp(lo_y, -1.0, 1.0);
  return std::max(w, 0.0) * std::max(h, 0.0) * 0.25 * full;
}

}  // namespace shadow::cc
