// SPDX-License-Identifier: GPL-3.0-or-later
// CC shadow volumes per frame (Lloyd et al. 2004 §3): cull the casters (§3.1), clamp the
// rest to the depth intervals that hold visible receivers (§3.2.1), build the clamped
// volumes (§3.3), a point light's blockers in the cube face they lie in front of and standard
// volumes for those around the light (§3.4 with six frusta). The result is a
// VolumeBuffers [sides | caps] that any volume method can draw (cc's z-fail passes, or the
// hybrid's silhouette-pixel passes). The object persists across frames: the sweep-and-prune
// inside keeps its sorted endpoints from one frame to the next (temporal coherence).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec4.hpp>

#include "cc/clamping.hpp"
#include "cc/culling.hpp"
#include "cc/slicing.hpp"
#include "cc/volumes.hpp"
#include "frame_context.hpp"
#include "geom/error.hpp"
#include "geom/kd_split.hpp"
#include "gpu_scene.hpp"
#include "shadow/method.hpp"
#include "shadow/stats.hpp"
#include "volumes/buffers.hpp"

namespace shadow::cc {

struct Options {
  bool culling = true;          // PSR culling (§3.1): receivers and casters nobody sees
  bool light_culling = false;   // PSC culling by light-view occlusion queries
  bool stencil_culling = true;  // with light_culling: only casters over shadowed PSR
  int light_size = 1024;        // light-view texels per side for the PSC queries
  uint32_t leaf_triangles = geom::kDefaultLeafTriangles;  // k-d leaf size of the sub-objects
  // The V > R merge heuristic's costs (ms per vertex, ms per pixel); 0 turns it off.
  double vertex_cost = 0.0;
  double raster_cost = 0.0;
  // Discrete clamping (§3.2.2, conservative as §3.2.3): alone or within the continuous
  // intervals (kBoth), over `slices` slicing planes.
  CcClamping clamping = CcClamping::kContinuous;
  int slices = 8;
  bool refined = true;  // MethodOptions::cc_refined_bounds
  // Volumes the eye and its near plane are outside of go into the z-pass group
  // (VolumeBuffers); false: every volume is counted z-fail (the hybrid draws z-fail alone).
  bool zpass_outside = false;
};

// The Options of a method's options (the flags cc and cc-hybrid share), values clamped to
// their ranges.
Options options_for(const MethodOptions& options);

class Pipeline {
 public:
  // Splits the blockers into sub-objects and uploads every object's (padded) box.
  void prepare(const GpuScene& scene, const Options& options);
  void set_costs(double vertex_cost, double raster_cost);

  // The frame's volumes, valid until the next build (kept, with 0 for the CPU times, while
  // the light and the view stay as they were). Adds cpu_ms "cc_silhouettes",
  // "cc_culling", "cc_clamping", "cc_volume_geometry", the culling passes' GPU times and
  // the extras casters, casters_culled (_light: spot cone and PSC queries, _unseen: no
  // visible receiver in the volume), casters_clamped, casters_standard, intervals,
  // intervals_per_caster, shared_edges_lit_both_sides, receiver_tiles, receivers_visible,
  // casters_zpass (with zpass_outside: casters whose volumes are counted z-pass),
  // sap_pairs, sap_swaps; with discrete clamping also "cc_slice_queries" and slices,
  // slices_occupied_per_caster, casters_culled_slices (no occupied slice), plane_ends,
  // depth_ends.
  geom::Result<const VolumeBuffers*> build(FrameContext& ctx, Stats& stats);

 private:
  // PSC: clamped casters inside the light's window whose grown boxes are hidden from the
  // light (or, stencil variant, cover no shadowed part of PSR) become culled.
  geom::Status cull_hidden_from_light(FrameContext& ctx, const geom::LightView& view,
                                      std::span<const uint8_t> psr, std::vector<CasterMode>& modes);
  std::vector<geom::Bounds> grown_for_light(const geom::LightView& view,
                                            std::span<const geom::LightSpaceBox> light_boxes) const;

  // The view the volumes were last built for. They depend on the light and the eye's view
  // alone (a Renderer's casters never move, and the G-buffer is the eye's), so a frame of
  // the same view keeps them, as the standard volumes are kept while the light stands still.
  struct BuiltView {
    geom::Light light;
    geom::Camera camera;
    int width = 0, height = 0;
  };
  static bool same_view(const BuiltView& built, const FrameContext& ctx);
  std::optional<BuiltView> built_for_;
  std::vector<std::pair<std::string, double>> built_extra_;  // the build's stats extras

  // build's phases, in order, over one frame's working state (pipeline.cpp).
  struct BuildState;
  // The light's views (§3.4: a point light's six cube faces), boxes and overlaps in each.
  void view_light(const FrameContext& ctx, BuildState& f);
  // §3.1: casters outside the light's cone, PSR by occlusion queries, PSC optionally.
  geom::Status cull(FrameContext& ctx, BuildState& f);
  // The receivers and each view's casters; casters with no receiver in their volume culled.
  void find_receivers(BuildState& f) const;
  // §3.2.1: the occupied depth intervals of every clamped caster, in its view.
  void clamp_continuous(const FrameContext& ctx, BuildState& f) const;
  // §3.2.2-3.2.3 (with --cc discrete|both): the occupied slices, a wedge per blocker.
  geom::Status clamp_discrete(FrameContext& ctx, BuildState& f);
  // §3.3: the clamped and standard volumes, uploaded into volumes_.
  void build_volumes_of(const FrameContext& ctx, BuildState& f);
  void add_stats(const BuildState& f, Stats& stats) const;

  Options options_;
  Casters casters_;
  // Items: the casters, then receiver tiles (of large casters and of receiver-only objects).
  std::vector<geom::Bounds> boxes_;
  PointSets shapes_;                    // per item: what the light sees of it
  double pad_ = 0.0;                    // world units every item's light-space box grows by
  double plane_tolerance_ = 0.0;        // world units: "on a plane" (kPlaneTolerance)
  std::vector<uint8_t> receives_;       // per item: it stands for a receiver surface
  std::vector<uint32_t> item_blocker_;  // per item: the blocker it is part of, or kNoSolid
  std::vector<glm::dvec4> item_plane_;  // per item: a planar tile's plane (outward), or 0
  // Per item: 1 for a tile as no convex blocker cut it, kept for frames whose eye is inside
  // one of those blockers (their cut parts may then be seen); only such frames use it.
  std::vector<uint8_t> item_uncut_;
  // Convex blockers of few faces, and their blockers: they cut receiver tiles (refined
  // bounds), and z-pass need not cross a cap that lies inside one (cc/volumes.hpp).
  std::vector<ConvexSolid> solids_;
  std::vector<uint32_t> cutters_;
  std::vector<geom::Bounds> blocker_boxes_;  // per blocker, padded
  std::vector<uint8_t> convex_;              // per blocker: geom::is_convex
  geom::Bounds region_;                      // the light view's region (the scene, padded)
  Culling culling_;
  Overlaps overlaps_;
  std::array<Overlaps, 6> face_overlaps_;  // a point light's cube faces
  SliceQueries slice_queries_;
  VolumeBuffers volumes_;
};

}  // namespace shadow::cc
