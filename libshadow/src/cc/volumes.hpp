// SPDX-License-Identifier: GPL-3.0-or-later
// The geometry of CC shadow volumes (Lloyd et al. 2004 §3.3, rendering clamped volumes): each
// caster's volume, either clamped to occupied depth intervals (sides between interval planes,
// caps at interval ends) or standard (extruded to infinity, for casters no CC frustum holds,
// §3.4). The output is the VolumeBuffers layout [sides | caps] every volume method draws.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec4.hpp>

#include "cc/casters.hpp"
#include "cc/clamping.hpp"
#include "geom/occupied_intervals.hpp"
#include "geom/shadow_volume.hpp"
#include "volumes/buffers.hpp"

namespace shadow::cc {

enum class CasterMode : uint8_t {
  kCulled,    // no volume
  kClamped,   // one closed volume per occupied interval
  kStandard,  // the infinite z-fail volume
};

// Discrete clamping (§3.2.2): the half-spaces {x : dot(plane, (x, 1)) >= 0} a caster's
// clamped volume is also clamped to, the wedge in front of the eye over its occupied slices
// (cc/slicing.hpp). count 0: none.
struct Wedge {
  glm::dvec4 planes[2] = {glm::dvec4(0.0), glm::dvec4(0.0)};
  uint8_t count = 0;
};

struct VolumeInput {
  glm::dvec4 light_world{0.0};  // homogeneous (frame.hpp light_homogeneous)
  geom::LightDepth depth;       // the light view's planar depth
  // Per blocker, when its volumes are clamped in a view of their own (a point light's cube
  // face, §3.4): that view's planar depth, in which `intervals` are then given. Empty:
  // `depth` for all. All leaves of a blocker share one depth (their sides are cut at the
  // same depths, so that their volumes meet without T-junctions).
  std::span<const geom::LightDepth> blocker_depths;
  std::span<const CasterMode> modes;
  std::span<const Silhouette> silhouettes;
  const geom::OccupiedIntervals* intervals = nullptr;  // indexed by caster (clamped ones)
  // Discrete clamping: per caster, or empty (continuous only); then `intervals` is null and
  // every clamped caster spans the depth ranges ranges->of(caster), each further clamped to
  // its wedge (kBoth: the continuous intervals of its blocker's leaves, merged; kDiscrete:
  // the whole ray). All leaves of a blocker must have the same wedge and ranges (their
  // shared edges merge).
  std::span<const Wedge> wedges;
  const geom::OccupiedIntervals* ranges = nullptr;
  double receiver_depth = 0.0;  // light depth beyond every receiver (planes beyond: unused)
  std::span<const double> blocker_receiver_depths;  // the same per blocker, in its depth
  // Per blocker, a world box that holds every receiver in its leaves' volumes (empty: none
  // known). Past the face a ray leaves through, its volume holds no receiver, so the volume
  // may end on that face (a cap there, the lit faces projected onto it from the light): a
  // candidate end of each discretely clamped range, and of each continuous leaf's last
  // interval (one face for all the blocker's leaves, so that their shared edges merge).
  std::span<const geom::Bounds> receiver_boxes;

  bool planes_through_eye = true;  // ends on wedge planes need no caps

  // The z-pass group (VolumeBuffers): `eye` is a world box around the eye that holds its
  // near plane (empty: every volume is counted z-fail), and eye_off_rays per caster says
  // that box lies off the light rays through the caster (beside its light-view rectangle, or
  // nearer the light than it), so that no volume of the caster reaches it.
  geom::Bounds eye;
  std::span<const uint8_t> eye_off_rays;
  // Per blocker (empty: none): the light lies inside it (geom::winding_number), and its
  // leaves are all standard (or culled outside a spot's cone).
  std::span<const uint8_t> around_light;
  // Convex blockers that the eye and its near plane lie outside of. Every eye ray that
  // reaches a point inside one has met its surface first, and sees that surface: a cap
  // whose every vertex lies inside one by solid_margin lies behind every visible point,
  // and z-pass leaves it out, as it does caps at infinity (a far cap on the floor's
  // plane, just under its top face, inside the floor slab).
  std::span<const ConvexSolid> solids;
  double solid_margin = 0.0;
  // The triangle soups' volumes (build_soup_volumes), infinite and counted z-fail: neither
  // culled nor clamped.
  std::span<const geom::VolumeGeometry> soups;
};

// What was built, for the stats.
struct BuildCounts {
  uint64_t clamped_casters = 0;
  uint64_t standard_casters = 0;
  uint64_t intervals = 0;
  uint64_t merged_edges = 0;   // shared silhouette edges whose other side has a volume too
  uint64_t plane_ends = 0;     // discrete: volume ends on a slicing plane
  uint64_t depth_ends = 0;     // discrete: ends at the caster, at a depth or at infinity
  uint64_t box_ends = 0;       // ends on a receiver-box face (continuous: last intervals)
  uint64_t zpass_casters = 0;  // casters with a volume in the z-pass group
  uint64_t buried_caps = 0;    // z-pass group: caps left out inside a convex blocker
};

// Every caster's volume, uploaded as [sides | caps]: caps at both ends of each interval
// (lit faces, the far ones reversed; the loop cap at ends off the caster), sides per silhouette
// edge and interval. Standard volumes are the one interval from the caster to infinity (w = 0 far
// end). In a blocker split into several leaves, every side has a vertex on a vertex's light ray at
// every interval end of the leaves holding that vertex, so that leaves put the same vertices on the
// light rays they share (no T-junctions), and the pieces of a shared edge that both sides span,
// being the same strips reversed, are drawn by neither (§3.3). With wedges (discrete clamping), a
// clamped caster's range's ends are projected onto a wedge plane where that is conservative for all
// the blocker's discrete leaves (no cap is drawn there when planes_through_eye: it has no area on
// the screen), or onto a face of its receiver box, and are the depth ends otherwise; shared edges
// between discrete leaves merge.
//
// A blocker all of whose volumes are clamped (none standard, none around the light) and
// stay clear of input.eye (off the light rays through each leaf, or each leaf's volume
// vertices' box misses it) goes into the z-pass group: a closed surface has winding number 0
// outside the hull of its vertices, so every near-plane point is outside its volumes. Its
// near caps lying on the leaves' own lit faces (every vertex at its place) are left out, as
// no eye ray reaches a visible point through the opaque face they lie on (the G-buffer draws
// both sides of every face), and so are caps at infinity, which lie behind every visible
// point. Parallel over casters.
VolumeBuffers build_volumes(const Casters& casters, const VolumeInput& input, BuildCounts& counts);

}  // namespace shadow::cc
