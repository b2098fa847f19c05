// SPDX-License-Identifier: GPL-3.0-or-later
// Continuous clamping of CC shadow volumes (Lloyd et al. 2004 §3.2.1): every object's box in
// the light view, their image-plane overlaps kept by an incremental sweep-and-prune across
// frames (temporal coherence), and the occupied depth intervals of each caster's volume.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>

#include "geom/light_space.hpp"
#include "geom/mesh.hpp"
#include "geom/occupied_intervals.hpp"
#include "geom/sweep_prune.hpp"

namespace shadow::cc {

// One point set per item: what the light sees of it (a sub-object's vertices, a receiver
// tile's clipped surface). The paper's overlap tests use "the AABBs of the objects'
// projection on the light's image plane": the rectangle of the points' images, much
// tighter than the image of a world box for tilted parts (a truss's diagonals, a slanted
// roof) seen from an oblique light.
struct PointSets {
  std::vector<glm::dvec3> points;
  std::vector<uint32_t> offsets{0};

  size_t size() const { return offsets.size() - 1; }
  std::span<const glm::dvec3> of(size_t item) const {
    return std::span<const glm::dvec3>(points).subspan(offsets[item],
                                                       offsets[item + 1] - offsets[item]);
  }
  void add(std::span<const glm::dvec3> item_points) {
    points.insert(points.end(), item_points.begin(), item_points.end());
    offsets.push_back(static_cast<uint32_t>(points.size()));
  }
};

// The overlap state of a fixed set of items, kept from frame to frame.
class Overlaps {
 public:
  // Projects every item's points into `view` and grows the result by `pad` world units
  // (geom::project_points, then every depth by pad and the rectangle by the image of a
  // displacement of pad), then updates the sweep-and-prune: items enter on their first
  // active frame and then move (one insertion-sort pass over nearly sorted endpoints);
  // inactive ones leave it. Items partly behind a perspective light get an unbounded
  // rectangle (their part in front projects without bound), so that their overlaps stay
  // conservative. Items wholly behind a perspective light (zmax <= 0) can be in no clamped
  // volume and are inactive, as are those the caller marks 0 in `active`.
  void update(const geom::LightView& view, const PointSets& items, double pad,
              std::span<const uint8_t> active);

  std::span<const geom::LightSpaceBox> light_boxes() const { return light_boxes_; }
  // Overlapping pairs of active items, as item indices.
  std::span<const geom::BoxPair> pairs() const { return pairs_; }
  const geom::SweepStats& sweep_stats() const { return sap_.last_stats(); }

 private:
  static constexpr uint32_t kNone = 0xffffffffu;
  geom::SweepAndPrune sap_;
  std::vector<uint32_t> id_of_item_;  // kNone while inactive
  std::vector<uint32_t> item_of_id_;
  std::vector<geom::LightSpaceBox> light_boxes_;
  std::vector<geom::BoxPair> pairs_;
};

// Per item of Overlaps: whether it takes a clamped volume (caster) and whether its
// surface may be seen (receiver), plus the heuristic's vertex counts (casters only).
struct Roles {
  static constexpr uint32_t kNoSolid = 0xffffffffu;
  std::vector<uint8_t> caster;
  std::vector<uint8_t> receiver;
  std::vector<uint32_t> cap_vertices;
  std::vector<uint32_t> silhouette_vertices;
  // Per item (empty: kNoSolid for all): the convex solid it is part of (geom/convexity.hpp;
  // the eye outside it), whose volumes need not reach its own surface: items of one solid
  // are no receivers of each other's volumes, nor of their own.
  std::vector<uint32_t> solid;
  // Per item (empty, or an empty range: unknown): the planes of a caster's light-facing
  // faces, {x : dot(plane, (x, 1)) >= 0} in front. Every ray of its volume enters through
  // one of those faces, so the volume lies behind one of the planes.
  std::vector<glm::dvec4> front_planes;
  std::vector<uint32_t> front_offsets;
  // The items' world boxes, each grown by world_pad (for the front-plane test); a receiver
  // box within plane_tolerance of a plane's front counts as in front (objects resting on a
  // face, up to rounding).
  std::span<const geom::Bounds> world;
  double world_pad = 0.0;
  double plane_tolerance = 0.0;
};

// Whether receiver item s may lie in caster item t's volume, as far as more than the
// light-view overlap and the depths tell: not when both are parts of one convex solid, nor
// when s's box lies in front of every plane of t's light-facing faces.
bool may_hold(const Roles& roles, uint32_t t, uint32_t s);

// The distinct planes of the faces of `mesh` that `included` flags (every face when empty),
// each through the face's corner farthest along its normal (the face lies on or behind it),
// and each face's plane index (kNoPlane when not included); nullopt when there are more than
// max_planes of them (a test would cost more than it saves).
inline constexpr uint32_t kNoPlane = 0xffffffffu;
struct FacePlanes {
  std::vector<glm::dvec4> planes;
  std::vector<uint32_t> of_face;
};
std::optional<FacePlanes> face_planes(const geom::Mesh& mesh, std::span<const uint8_t> included,
                                      size_t max_planes);

// The distinct planes of the light-facing faces of `mesh` (`light_facing` per face), or none
// when there are more than max_planes of them.
std::vector<glm::dvec4> front_planes(const geom::Mesh& mesh, std::span<const uint8_t> light_facing,
                                     size_t max_planes);

// The occupied intervals of every caster (geom::occupied_intervals on the light boxes and
// the sweep-and-prune's pairs). `options` carries v, r and the gap-area estimate.
geom::OccupiedIntervals clamp_intervals(const Overlaps& overlaps, const Roles& roles,
                                        const geom::OccupiedIntervalOptions& options);

// Per caster, the world box of every receiver its volume may hold (a pair with a receiver
// whose zmax exceeds the caster's zmin, and the caster itself when it is a receiver), from
// the items' world boxes `world`; empty for the others, which cast shadows that nobody sees
// (§3.1) and need no volume. No receiver lies beyond a face of that box, so any face the
// volume's rays leave through can end it (cc/volumes.hpp receiver_boxes).
std::vector<geom::Bounds> receivers_in_volumes(const Overlaps& overlaps, const Roles& roles,
                                               std::span<const geom::Bounds> world);

// The boxes that stand for one object as a receiver. The paper localizes large objects by
// k-d sub-objects (§3); a floor or a wall of a dozen triangles stays one sub-object, yet its
// box would reach every volume over its whole depth range. So an object wider than `cell`
// becomes its triangles clipped to each cell of a grid over its box (about
// `cell` world units, at most max_cells per axis; empty cells dropped), each holding
// exactly the object's surface inside that cell. A smaller object gives its bounds.
// Each tile keeps its clipped surface's corners (deduplicated) for Overlaps.
//
// A mesh of few distinct face planes (a floor, a wall) is tiled per plane as well: each tile
// then holds one plane's part of the cell (`plane`, outward), and a frame can drop the tiles
// that face away from the light or the eye (cc/pipeline.cpp).
struct ReceiverTile {
  geom::Bounds bounds;
  std::vector<glm::dvec3> points;
  glm::dvec4 plane{0.0};
  bool has_plane = false;
};
// A convex blocker as the intersection of {x : dot(plane, (x, 1)) <= 0} over its face planes.
struct ConvexSolid {
  geom::Bounds bounds;
  std::vector<glm::dvec4> planes;
};
// `covers`: convex blockers whose inside and boundary, within `tolerance`, are cut out of the
// tiles: a floor under a wall standing on it is seen by nobody outside the wall.
// `per_plane`: tile a mesh of few planes per plane as well.
std::vector<ReceiverTile> receiver_tiles(const geom::Mesh& mesh, double cell, int max_cells,
                                         std::span<const ConvexSolid> covers = {},
                                         double tolerance = 0.0, bool per_plane = true);

// A: the eye-image area in pixels that a caster's volume covers between light depths z0 <
// z1, estimated as the screen rectangle of the light-view frustum piece over the caster's
// light-image rectangle `rect` (clipped to the image; the whole image when a corner lies
// behind the eye). An overestimate, as the heuristic's crude model allows.
double gap_area_pixels(const geom::LightView& view, const geom::Rect& rect, double z0, double z1,
                       const glm::dmat4& clip_from_world, int width, int height);

}  // namespace shadow::cc
