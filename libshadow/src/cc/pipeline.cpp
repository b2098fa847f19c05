// SPDX-License-Identifier: GPL-3.0-or-later
// CC shadow volumes per frame (Lloyd et al. 2004 §3, §4's order: queries first, then the
// CPU clamping and the volumes).
#include "cc/pipeline.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

#include "geom/convexity.hpp"
#include "geom/silhouette.hpp"
#include "geom/winding_number.hpp"
#include "light_view.hpp"

namespace shadow::cc {
namespace {

// Boxes are enlarged by this fraction of the scene's diagonal (the paper's "slightly
// enlarged bounding boxes", §5.1): clamping planes then stay clear of the receivers they
// bound (a far cap on a floor would z-fight with it), and query boxes clear of the surfaces
// they enclose. Along any eye ray the gap is at least this distance, well above the depth
// buffer's resolution at the sample scenes' distances.
constexpr double kPadding = 1e-3;
// Volume ends go onto the slicing planes moved this many paddings away from the wedge, off
// the eye, and keep their caps (thin slivers on the screen). Ends exactly on planes through
// the eye need no caps (§3.3), but a pixel centre within rounding of such a plane's image
// line is then decided by how the rasterizer rounds the sides' ends: measured, isolated
// wrong pixels in uniform regions (1 in 54 frames at 160x120) with kSliceOffset = 0.
constexpr double kSliceOffset = 1.0;
// Light-query boxes grow by this many texels (a texel's diagonal is 1.41 of its side).
constexpr double kTexelMargin = 1.5;
// Receivers wider than this fraction of the scene's diagonal are tiled (receiver_tiles).
constexpr double kReceiverCell = 1.0 / 32.0;
constexpr int kMaxReceiverCells = 64;
// Leaves of at most this many triangles, with at most kMaxFrontPlanes distinct light-facing
// planes, get the front-plane test (Roles::front_planes); a receiver within this fraction
// of the scene's diagonal in front of a plane is in front (objects standing on a floor).
constexpr size_t kFrontPlaneFaces = 64;
constexpr size_t kMaxFrontPlanes = 8;
constexpr double kPlaneTolerance = 1e-7;
// A cap lies inside a convex blocker when every vertex lies this fraction of the scene's
// diagonal inside each of its planes (well above the float positions' rounding).
constexpr double kSolidMargin = 1e-5;
// Convex blockers of at most this many face planes cut what they cover out of receiver tiles.
constexpr size_t kMaxSolidPlanes = 32;

geom::Bounds padded(geom::Bounds b, double pad) {
  if (b.empty()) return b;
  b.min -= glm::dvec3(pad);
  b.max += glm::dvec3(pad);
  return b;
}

// Spot cones are widened by this angle (radians) against the shader's float cone test.
constexpr double kConeMargin = 1e-2;

// 1 for each box that may meet the light's cone (every box for other lights): the box's
// bounding sphere against the cone, conservative.
std::vector<uint8_t> in_spot_cone(const geom::Light& light, std::span<const geom::Bounds> boxes) {
  std::vector<uint8_t> out(boxes.size(), 1);
  if (light.kind != geom::LightKind::kSpot) return out;
  const double cone = light.outer_cone + kConeMargin;
  if (cone >= 0.5 * std::numbers::pi) return out;
  const glm::dvec3 axis = glm::normalize(light.direction);
  for (size_t i = 0; i < boxes.size(); ++i) {
    const glm::dvec3 to = boxes[i].center() - light.position;
    const double distance = glm::length(to);
    const double radius = 0.5 * glm::length(boxes[i].max - boxes[i].min);
    if (distance <= radius) continue;
    const double angle = std::acos(std::clamp(glm::dot(to, axis) / distance, -1.0, 1.0));
    out[i] = angle <= cone + std::asin(radius / distance);
  }
  return out;
}

// Every sub-object's silhouette, from per-blocker face classes (parallel).
std::vector<Silhouette> find_silhouettes(const GpuScene& scene, const Casters& casters,
                                         glm::dvec4 light_world) {
  std::vector<std::vector<uint8_t>> light_facing(scene.blockers.size());
  tbb::parallel_for(size_t{0}, scene.blockers.size(), [&](size_t b) {
    light_facing[b] = geom::classify_faces(scene.blockers[b].mesh, light_world);
  });
  std::vector<Silhouette> out(casters.sub_objects.size());
  tbb::parallel_for(size_t{0}, out.size(), [&](size_t i) {
    const uint32_t b = casters.sub_objects[i].blocker;
    out[i] = find_caster_silhouette(casters, static_cast<uint32_t>(i), scene.blockers[b].adjacency,
                                    light_facing[b], light_world);
  });
  return out;
}

void add_volume_stats(const BuildCounts& counts, Stats& stats) {
  auto extra = [&](const char* name, double value) { stats.extra.emplace_back(name, value); };
  extra("casters_clamped", static_cast<double>(counts.clamped_casters));
  extra("casters_standard", static_cast<double>(counts.standard_casters));
  extra("intervals", static_cast<double>(counts.intervals));
  const double clamped = static_cast<double>(std::max<uint64_t>(counts.clamped_casters, 1));
  extra("intervals_per_caster", static_cast<double>(counts.intervals) / clamped);
  extra("shared_edges_lit_both_sides", static_cast<double>(counts.merged_edges));
}

// Per blocker, the cube face (index into `faces`) that every one of its leaves lies wholly
// in front of with the largest least depth, or -1 when none does (it surrounds the light).
std::vector<int> choose_faces(const Casters& casters, std::span<const Overlaps> faces) {
  std::vector<int> out(casters.splits.size(), -1);
  for (size_t b = 0; b < out.size(); ++b) {
    const uint32_t first = casters.first_caster[b];
    const size_t leaves = casters.splits[b].sub_objects.size();
    double best = 0.0;
    for (size_t f = 0; f < faces.size(); ++f) {
      const auto boxes = faces[f].light_boxes();
      double least = std::numeric_limits<double>::infinity();
      for (size_t i = first; i < first + leaves; ++i) {
        least = boxes[i].in_front ? std::min(least, boxes[i].zmin) : -1.0;
        if (least <= 0.0) break;
      }
      if (least > best) {
        best = least;
        out[b] = static_cast<int>(f);
      }
    }
  }
  return out;
}

// Per blocker: whether the (point or spot) light lies inside its closed mesh.
std::vector<uint8_t> blockers_around_light(const GpuScene& scene,
                                           std::span<const geom::Bounds> boxes,
                                           const glm::dvec4& light_world) {
  std::vector<uint8_t> out(scene.blockers.size(), 0);
  if (light_world.w == 0.0) return out;
  const glm::dvec3 light = glm::dvec3(light_world) / light_world.w;
  tbb::parallel_for(size_t{0}, out.size(), [&](size_t b) {
    out[b] = boxes[b].contains(light) && geom::winding_number(scene.blockers[b].mesh, light) > 0.5;
  });
  return out;
}

// A world box around the eye that holds every point of its near plane in the frame.
geom::Bounds eye_box(const FrameContext& ctx) {
  geom::Bounds out;
  out.extend(glm::dvec3(ctx.frame.camera.world_from_camera[3]));
  return padded(out, near_plane_reach(ctx.frame));
}

// Per box: 1 when the eye, and every point of the near plane with it, lies outside it.
std::vector<uint8_t> outside_of(std::span<const geom::Bounds> boxes, const geom::Bounds& eye) {
  std::vector<uint8_t> out(boxes.size());
  for (size_t b = 0; b < boxes.size(); ++b) out[b] = !boxes[b].overlaps(eye);
  return out;
}

// Whether the world box `eye` lies off every light ray through a caster (light-space box
// `caster`) beyond it: a volume lies on those rays, no nearer the light than the caster,
// and its light-view image is the caster's.
bool off_rays(const geom::LightSpaceBox& caster, const geom::LightSpaceBox& eye) {
  if (!caster.in_front) return false;
  if (eye.zmax < caster.zmin) return true;
  return eye.in_front && !geom::overlaps(caster.rect, eye.rect);
}

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

Options options_for(const MethodOptions& options) {
  return {
      .light_culling = options.cc_light_culling,
      .leaf_triangles = static_cast<uint32_t>(std::clamp(options.cc_leaf_triangles, 1, 1 << 20)),
      .clamping = options.cc_clamping,
      .slices = std::clamp(options.cc_slices, 1, 64),
      .refined = options.cc_refined_bounds};
}

void Pipeline::prepare(const GpuScene& scene, const Options& options) {
  options_ = options;
  casters_ = make_casters(scene, {.max_leaf_triangles = options.leaf_triangles});
  const double diagonal = scene.bounds.diagonal();
  const double pad = kPadding * diagonal;
  const double cell = kReceiverCell * diagonal;
  boxes_.clear();
  receives_.clear();
  item_blocker_.clear();
  item_plane_.clear();
  item_uncut_.clear();
  cutters_.clear();
  shapes_ = PointSets();
  convex_.assign(scene.blockers.size(), 0);
  blocker_boxes_.assign(scene.blockers.size(), geom::Bounds());
  tbb::parallel_for(size_t{0}, scene.blockers.size(), [&](size_t b) {
    const GpuScene::Blocker& blocker = scene.blockers[b];
    convex_[b] = geom::is_convex(blocker.mesh, blocker.adjacency);
    blocker_boxes_[b] = padded(geom::compute_bounds(blocker.mesh), pad);
  });
  // Convex blockers of few faces cut what they cover out of the receiver tiles.
  plane_tolerance_ = kPlaneTolerance * diagonal;
  solids_.clear();
  for (uint32_t b = 0; b < scene.blockers.size(); ++b) {
    if (!convex_[b]) continue;
    const geom::Mesh& mesh = scene.blockers[b].mesh;
    std::vector<glm::dvec4> planes =
        front_planes(mesh, std::vector<uint8_t>(mesh.face_count(), 1), kMaxSolidPlanes);
    if (planes.empty()) continue;
    solids_.push_back({geom::compute_bounds(mesh), std::move(planes)});
    cutters_.push_back(b);
  }
  const std::span<const ConvexSolid> covers =
      options.refined ? std::span<const ConvexSolid>(solids_) : std::span<const ConvexSolid>();
  std::vector<ReceiverTile> tiles;
  std::vector<uint32_t> tile_blocker;  // per tile: its blocker, or kNoSolid
  std::vector<uint8_t> tile_uncut;
  auto add_receiver = [&](const geom::Mesh& mesh, uint32_t blocker) {
    std::vector<ReceiverTile> whole =
        receiver_tiles(mesh, cell, kMaxReceiverCells, {}, 0.0, options.refined);
    if (blocker != Roles::kNoSolid) {
      receives_.push_back(whole.size() == 1);  // a small caster receives as itself
      if (whole.size() == 1) return;
    }
    // The other blockers that may cover part of it.
    const geom::Bounds bounds = geom::compute_bounds(mesh);
    std::vector<ConvexSolid> near;
    for (size_t k = 0; k < covers.size(); ++k) {
      if (cutters_[k] != blocker && covers[k].bounds.overlaps(bounds)) near.push_back(covers[k]);
    }
    const bool cut = !near.empty();
    auto push = [&](std::vector<ReceiverTile>& from, bool uncut) {
      for (ReceiverTile& tile : from) {
        tiles.push_back(std::move(tile));
        tile_blocker.push_back(blocker);
        tile_uncut.push_back(uncut);
      }
    };
    if (cut) {
      std::vector<ReceiverTile> rest =
          receiver_tiles(mesh, cell, kMaxReceiverCells, near, plane_tolerance_, true);
      push(rest, false);
    }
    push(whole, cut);
  };
  for (const SubObject& so : casters_.sub_objects) {
    boxes_.push_back(padded(so.bounds, pad));
    shapes_.add(so.mesh.positions);
    item_blocker_.push_back(so.blocker);
    item_plane_.push_back(glm::dvec4(0.0));
    item_uncut_.push_back(0);
    add_receiver(so.mesh, so.blocker);
  }
  for (const geom::Mesh& mesh : scene.receiver_meshes) add_receiver(mesh, Roles::kNoSolid);
  for (size_t i = 0; i < tiles.size(); ++i) {
    boxes_.push_back(padded(tiles[i].bounds, pad));
    shapes_.add(tiles[i].points);
    receives_.push_back(1);
    item_blocker_.push_back(tile_blocker[i]);
    item_plane_.push_back(options.refined && tiles[i].has_plane ? tiles[i].plane : glm::dvec4(0.0));
    item_uncut_.push_back(tile_uncut[i]);
  }
  pad_ = pad;
  // Twice the padding, so every padded box lies inside the directional window.
  region_ = padded(scene.bounds, 2.0 * pad);
  culling_.prepare(boxes_, options.light_size);
  overlaps_ = Overlaps();
  if (options.clamping != CcClamping::kContinuous) {
    slice_queries_.prepare(casters_.sub_objects.size(), options.slices);
  }
}

void Pipeline::set_costs(double vertex_cost, double raster_cost) {
  options_.vertex_cost = vertex_cost;
  options_.raster_cost = raster_cost;
  built_for_.reset();  // the costs choose the intervals
}

bool Pipeline::same_view(const BuiltView& built, const FrameContext& ctx) {
  const geom::Camera& a = built.camera;
  const geom::Camera& b = ctx.frame.camera;
  return same_shadow_light(built.light, ctx.frame.light) &&
         a.world_from_camera == b.world_from_camera && a.yfov == b.yfov && a.znear == b.znear &&
         a.aspect == b.aspect && built.width == ctx.width() && built.height == ctx.height();
}

std::vector<geom::Bounds> Pipeline::grown_for_light(
    const geom::LightView& view, std::span<const geom::LightSpaceBox> light_boxes) const {
  const geom::Rect& w = view.window;
  const double texel = std::max(double(w.max_x) - w.min_x, double(w.max_y) - w.min_y) /
                       std::max(options_.light_size, 1);
  const bool perspective = view.projection == geom::LightProjection::kPerspective;
  std::vector<geom::Bounds> grown(boxes_.size());
  for (size_t i = 0; i < boxes_.size(); ++i) {
    // A texel spans `texel` image units, i.e. texel * z world units at depth z (perspective).
    const double footprint = texel * (perspective ? std::max(light_boxes[i].zmax, 0.0) : 1.0);
    grown[i] = padded(boxes_[i], kTexelMargin * footprint);
  }
  return grown;
}

geom::Status Pipeline::cull_hidden_from_light(FrameContext& ctx, const geom::LightView& view,
                                              std::span<const uint8_t> psr,
                                              std::vector<CasterMode>& modes) {
  const auto light_boxes = overlaps_.light_boxes();
  std::vector<uint8_t> candidates(boxes_.size(), 0);
  double near = 1e300, far = 0.0;
  for (size_t i = 0; i < boxes_.size(); ++i) {
    // The light view covers its window only: casters outside it are never culled here.
    if (i < modes.size()) candidates[i] = modes[i] == CasterMode::kClamped && light_boxes[i].inside;
    if (light_boxes[i].in_front) near = std::min(near, light_boxes[i].zmin);
    far = std::max(far, light_boxes[i].zmax);
  }
  if (near > far) return {};
  const bool ortho = view.projection == geom::LightProjection::kOrthographic;
  const double znear = ortho ? near : std::max(near * 0.5, 1e-6 * far);
  const double zfar = far + 0.01 * std::abs(far - znear) + 1e-9;
  geom::Result<std::vector<uint8_t>> psc = culling_.light_visible(
      ctx, light_clip_from_world(view, znear, zfar), grown_for_light(view, light_boxes), candidates,
      options_.stencil_culling ? psr : std::span<const uint8_t>());
  if (!psc) return psc.error();
  for (size_t i = 0; i < modes.size(); ++i) {
    if (candidates[i] && !(*psc)[i]) modes[i] = CasterMode::kCulled;
  }
  return {};
}

// One build's working state, filled phase by phase (§3's order, §4's: the GPU queries
// before the CPU clamping). A point light clamps in its six cube faces (§3.4 with six
// frusta), any other light in its one view: every per-view step runs over `views`.
struct Pipeline::BuildState {
  std::vector<Silhouette> silhouettes;
  geom::LightView view;  // the light's own (the light-view culling queries; clamping if not cube)
  std::array<geom::LightView, 6> face_views;
  bool cube = false;
  std::span<const geom::LightView> views;     // the clamping views: `view`, or `face_views`
  std::span<const Overlaps> overlaps;         // per clamping view
  std::vector<int> face_of_blocker;           // cube: per blocker, its face, or -1 (none holds it)
  std::vector<geom::LightDepth> face_depths;  // cube: per blocker, its face's planar depth
  double zfar = 0.0;        // the light depth beyond every receiver, in the light's own view
  std::vector<double> far;  // the same per clamping view

  std::vector<uint8_t> lit;  // per item: it may meet the light's cone (a spot's)
  glm::dvec3 eye{0.0};
  geom::Bounds eye_reach;            // the eye and its near plane
  std::vector<uint8_t> eye_outside;  // per blocker: eye_reach stays outside its box
  std::vector<uint8_t> around_light;
  std::vector<CasterMode> modes;             // per caster
  std::vector<uint8_t> psr;                  // per item: visible from the eye
  std::vector<uint32_t> solid;               // per item: Roles::solid
  std::vector<uint8_t> facing;               // per item: its plane can be both seen and lit
  Roles roles;                               // over every view
  std::vector<Roles> view_roles;             // per clamping view: its casters only
  std::vector<geom::Bounds> receiver_boxes;  // per blocker
  geom::OccupiedIntervals intervals;         // continuous clamping, per caster
  std::vector<Wedge> wedges;                 // discrete clamping, per caster
  geom::OccupiedIntervals ranges;

  uint64_t culled_light = 0, culled_unseen = 0, culled_slices = 0;
  uint64_t occupied_slices = 0, sliced_casters = 0;
  Stopwatch clock;
  double culling_ms = 0.0, clamping_ms = 0.0;
  BuildCounts counts;

  // The caster's clamping view: its blocker's face (cube), else the one view.
  int view_of(const Casters& casters, size_t caster) const {
    return cube ? std::max(face_of_blocker[casters.sub_objects[caster].blocker], 0) : 0;
  }
};

geom::Result<const VolumeBuffers*> Pipeline::build(FrameContext& ctx, Stats& stats) {
  if (built_for_ && same_view(*built_for_, ctx)) {
    for (const char* phase :
         {"cc_silhouettes", "cc_culling", "cc_clamping", "cc_volume_geometry"}) {
      stats.cpu_ms.emplace_back(phase, 0.0);
    }
    stats.extra.insert(stats.extra.end(), built_extra_.begin(), built_extra_.end());
    return &volumes_;
  }
  built_for_.reset();
  const size_t extra_before = stats.extra.size();
  BuildState f;
  f.silhouettes = find_silhouettes(ctx.scene, casters_, ctx.light_world);
  stats.cpu_ms.emplace_back("cc_silhouettes", f.clock.lap());
  view_light(ctx, f);
  f.clamping_ms += f.clock.lap();
  if (geom::Status s = cull(ctx, f); !s) return s.error();
  find_receivers(f);
  clamp_continuous(ctx, f);
  f.clamping_ms += f.clock.lap();
  if (geom::Status s = clamp_discrete(ctx, f); !s) return s.error();
  f.clamping_ms += f.clock.lap();
  build_volumes_of(ctx, f);
  stats.cpu_ms.emplace_back("cc_culling", f.culling_ms);
  stats.cpu_ms.emplace_back("cc_clamping", f.clamping_ms);
  stats.cpu_ms.emplace_back("cc_volume_geometry", f.clock.lap());
  add_stats(f, stats);
  built_extra_.assign(stats.extra.begin() + static_cast<ptrdiff_t>(extra_before),
                      stats.extra.end());
  built_for_ = BuiltView{.light = ctx.frame.light,
                         .camera = ctx.frame.camera,
                         .width = ctx.width(),
                         .height = ctx.height()};
  return &volumes_;
}

void Pipeline::view_light(const FrameContext& ctx, BuildState& f) {
  const geom::Light& light = ctx.frame.light;
  // Light-space boxes and their overlaps (incremental).
  f.view = geom::make_light_view(light, region_);
  f.lit = in_spot_cone(light, boxes_);
  // Per blocker: the eye, and the near plane with it, stays outside its box.
  f.eye = glm::dvec3(ctx.frame.camera.world_from_camera[3]);
  f.eye_reach = eye_box(ctx);
  f.eye_outside = outside_of(blocker_boxes_, f.eye_reach);
  // Tiles as no convex blocker cut them stand in for the cut ones while the eye is inside
  // one of the cutting blockers.
  const bool eye_in_cutter =
      std::any_of(cutters_.begin(), cutters_.end(), [&](uint32_t b) { return !f.eye_outside[b]; });
  for (size_t i = 0; i < boxes_.size(); ++i) {
    if (item_uncut_[i] && !eye_in_cutter) f.lit[i] = 0;
  }
  // A point light clamps every blocker in the cube face it lies deepest in front of (§3.4
  // with six frusta): only blockers around the light keep standard volumes. The one view
  // then serves the light-view culling queries alone.
  f.cube = light.kind == geom::LightKind::kPoint;
  if (!f.cube || options_.light_culling) overlaps_.update(f.view, shapes_, pad_, f.lit);
  f.face_views = geom::cube_face_views(light);
  if (f.cube) {
    for (int k = 0; k < 6; ++k) face_overlaps_[k].update(f.face_views[k], shapes_, pad_, f.lit);
    f.face_of_blocker = choose_faces(casters_, face_overlaps_);
    for (int k : f.face_of_blocker) f.face_depths.push_back(f.face_views[std::max(k, 0)].depth());
    f.views = f.face_views;
    f.overlaps = face_overlaps_;
  } else {
    f.views = std::span(&f.view, 1);
    f.overlaps = std::span(&overlaps_, 1);
  }
  auto far_in = [&](const geom::LightView& v) {
    double out = -1e300;
    for (const glm::dvec3& c : corners(region_)) out = std::max(out, v.depth().z(c));
    return out;
  };
  f.zfar = far_in(f.view);
  for (const geom::LightView& v : f.views) f.far.push_back(far_in(v));
}

// Culling (§3.1). A spot light's PSC and PSR start with its cone: outside it every pixel is
// "outside the cone" whatever the stencil says, and a caster outside it casts only there.
// Casters partly behind the light (in no cube face) keep standard volumes (§3.4).
geom::Status Pipeline::cull(FrameContext& ctx, BuildState& f) {
  const size_t caster_count = casters_.sub_objects.size();
  const size_t item_count = boxes_.size();
  const auto light_boxes = overlaps_.light_boxes();
  f.modes.assign(caster_count, CasterMode::kClamped);
  for (size_t i = 0; i < caster_count; ++i) {
    const bool in_a_view =
        f.cube ? f.face_of_blocker[casters_.sub_objects[i].blocker] >= 0 : light_boxes[i].in_front;
    if (!f.lit[i]) {
      f.modes[i] = CasterMode::kCulled;
    } else if (!in_a_view) {
      f.modes[i] = CasterMode::kStandard;
    }
  }
  // A blocker around the light shadows everything outside it, through whichever face a ray
  // leaves by, lit from inside or not: all its leaves keep standard volumes, closed by
  // every face at infinity (cc/volumes.hpp).
  f.around_light = blockers_around_light(ctx.scene, blocker_boxes_, ctx.light_world);
  for (size_t i = 0; i < caster_count; ++i) {
    if (f.around_light[casters_.sub_objects[i].blocker] && f.modes[i] != CasterMode::kCulled)
      f.modes[i] = CasterMode::kStandard;
  }
  f.psr.assign(item_count, 1);
  // While the eye, and the near plane with it, stays outside a blocker (inside, the near
  // plane would show its faces from behind), a convex one never shadows its own visible
  // surface, and its faces seen from behind are hidden. A planar tile counts as a receiver
  // only where its plane could be both seen and lit: the eye and the light on its front (a
  // blocker's, the eye outside it), or on one side (seen from behind, the G-buffer normal
  // turns to the eye; the mask calls it facing away unless the light is on that side too).
  f.solid.assign(item_count, Roles::kNoSolid);
  f.facing.assign(item_count, 1);
  if (options_.refined) {
    // Clearly behind, by more than rounding (the mask's own test runs in floats); a
    // directional light's side is a cosine.
    const double eye_tol = plane_tolerance_;
    const double light_tol = ctx.light_world.w == 0.0 ? 1e-9 : plane_tolerance_;
    for (size_t i = 0; i < item_count; ++i) {
      const uint32_t b = item_blocker_[i];
      const bool outside = b != Roles::kNoSolid && f.eye_outside[b];
      if (outside && convex_[b]) f.solid[i] = b;
      const glm::dvec4& plane = item_plane_[i];
      if (plane == glm::dvec4(0.0)) continue;
      const double seen = glm::dot(plane, glm::dvec4(f.eye, 1.0));
      const double lit_side = glm::dot(plane, ctx.light_world);  // light_world.w is 0 or 1
      f.facing[i] = outside ? seen > -eye_tol && lit_side > -light_tol
                            : !((seen < -eye_tol && lit_side > light_tol) ||
                                (seen > eye_tol && lit_side < -light_tol));
    }
  }
  if (options_.culling) {
    std::vector<uint8_t> frustum = culling_.frustum_test(ctx.frame);
    for (size_t i = 0; i < item_count; ++i) {
      if (!receives_[i]) frustum[i] = Culling::kOutside;  // its tiles stand for it
    }
    f.culling_ms += f.clock.lap();
    geom::Result<std::vector<uint8_t>> eye = culling_.eye_visible(ctx, frustum);
    if (!eye) return eye.error();
    f.psr = std::move(eye.value());
    f.clock.lap();  // GPU time, booked by the pass timer
  }
  if (options_.light_culling) {
    geom::Status culled = cull_hidden_from_light(ctx, f.view, f.psr, f.modes);
    if (!culled) return culled.error();
    f.clock.lap();
  }
  for (CasterMode m : f.modes) f.culled_light += m == CasterMode::kCulled;
  f.culling_ms += f.clock.lap();
  return {};
}

// The receivers of continuous clamping (§3.2.1): the visible, lit, facing items, and the
// casters' roles per view. A clamped caster with no visible receiver in its volume casts a
// shadow nobody sees, and is culled (§3.1's PSR test, made per volume); per blocker, the
// box of the receivers in its leaves' volumes bounds where they may end.
void Pipeline::find_receivers(BuildState& f) const {
  const size_t caster_count = casters_.sub_objects.size();
  const size_t item_count = boxes_.size();
  Roles& roles = f.roles;
  roles.caster.assign(item_count, 0);
  roles.receiver.resize(item_count);
  for (size_t i = 0; i < item_count; ++i)
    roles.receiver[i] = f.psr[i] && receives_[i] && f.lit[i] && f.facing[i];
  roles.cap_vertices.assign(item_count, 0);
  roles.silhouette_vertices.assign(item_count, 0);
  roles.solid = std::move(f.solid);
  // Small leaves (floors, walls, boxes) get their light-facing planes: the volume of a floor
  // lies below it, whatever its light-view rectangle overlaps.
  roles.front_offsets.assign(1, 0);
  for (size_t i = 0; i < item_count; ++i) {
    if (options_.refined && i < caster_count && f.modes[i] != CasterMode::kCulled &&
        casters_.sub_objects[i].mesh.face_count() <= kFrontPlaneFaces) {
      const std::vector<glm::dvec4> planes = front_planes(
          casters_.sub_objects[i].mesh, f.silhouettes[i].light_facing, kMaxFrontPlanes);
      roles.front_planes.insert(roles.front_planes.end(), planes.begin(), planes.end());
    }
    roles.front_offsets.push_back(static_cast<uint32_t>(roles.front_planes.size()));
  }
  roles.world = boxes_;
  roles.world_pad = pad_;
  roles.plane_tolerance = plane_tolerance_;
  for (size_t i = 0; i < caster_count; ++i) {
    roles.caster[i] = f.modes[i] == CasterMode::kClamped;
    roles.cap_vertices[i] = 3 * f.silhouettes[i].cap_triangles();
    roles.silhouette_vertices[i] = 2 * static_cast<uint32_t>(f.silhouettes[i].edges.size());
  }
  f.view_roles.assign(f.views.size(), roles);
  if (f.cube) {
    for (size_t v = 0; v < f.views.size(); ++v) {
      for (size_t i = 0; i < caster_count; ++i)
        f.view_roles[v].caster[i] =
            roles.caster[i] && f.face_of_blocker[casters_.sub_objects[i].blocker] == int(v);
    }
  }
  f.receiver_boxes.assign(casters_.splits.size(), geom::Bounds());
  for (size_t v = 0; v < f.views.size(); ++v) {
    const std::vector<geom::Bounds> seen =
        receivers_in_volumes(f.overlaps[v], f.view_roles[v], boxes_);
    for (size_t i = 0; i < caster_count; ++i) {
      if (!f.view_roles[v].caster[i]) continue;
      if (seen[i].empty()) {
        f.modes[i] = CasterMode::kCulled;
        roles.caster[i] = f.view_roles[v].caster[i] = 0;
        ++f.culled_unseen;
      } else {
        geom::Bounds& box = f.receiver_boxes[casters_.sub_objects[i].blocker];
        box.extend(seen[i].min);
        box.extend(seen[i].max);
      }
    }
  }
}

// Continuous clamping (§3.2.1), per view over its casters; also the ranges of kBoth, and
// the slice queries' far ends.
void Pipeline::clamp_continuous(const FrameContext& ctx, BuildState& f) const {
  const glm::dmat4 clip = clip_from_world(ctx.frame);
  std::vector<geom::OccupiedIntervals> per_view;
  for (size_t v = 0; v < f.views.size(); ++v) {
    const geom::LightView& lv = f.views[v];
    const auto boxes = f.overlaps[v].light_boxes();
    geom::OccupiedIntervalOptions interval_options{.vertex_cost = options_.vertex_cost,
                                                   .raster_cost = options_.raster_cost};
    if (options_.vertex_cost > 0.0 && options_.raster_cost > 0.0) {
      interval_options.gap_area = [&, boxes](uint32_t caster, double z0, double z1) {
        return gap_area_pixels(lv, boxes[caster].rect, z0, z1, clip, ctx.width(), ctx.height());
      };
    }
    per_view.push_back(clamp_intervals(f.overlaps[v], f.view_roles[v], interval_options));
  }
  if (!f.cube) {
    f.intervals = std::move(per_view[0]);
    return;
  }
  const size_t caster_count = casters_.sub_objects.size();
  f.intervals.offsets.assign(1, 0);
  for (size_t i = 0; i < boxes_.size(); ++i) {
    if (i < caster_count && f.face_of_blocker[casters_.sub_objects[i].blocker] >= 0) {
      const auto mine = per_view[f.view_of(casters_, i)].of(static_cast<uint32_t>(i));
      f.intervals.intervals.insert(f.intervals.intervals.end(), mine.begin(), mine.end());
    }
    f.intervals.offsets.push_back(static_cast<uint32_t>(f.intervals.intervals.size()));
  }
}

// Discrete clamping (§3.2.2): the occupied slices of every clamped caster, then per blocker
// one wedge and one list of ranges for all its leaves.
geom::Status Pipeline::clamp_discrete(FrameContext& ctx, BuildState& f) {
  if (options_.clamping == CcClamping::kContinuous) return {};
  const size_t caster_count = casters_.sub_objects.size();
  const double pad = kPadding * ctx.scene.bounds.diagonal();
  const Slicing slicing =
      make_slicing(clip_from_world(ctx.frame), ctx.light_world, options_.slices);
  std::vector<uint8_t> candidates(caster_count, 0);
  std::vector<double> far_depths(caster_count);
  std::vector<int> caster_views(caster_count);
  std::vector<geom::LightSpaceBox> caster_boxes(caster_count);
  for (size_t i = 0; i < caster_count; ++i) {
    candidates[i] = f.roles.caster[i];
    caster_views[i] = f.view_of(casters_, i);
    caster_boxes[i] = f.overlaps[caster_views[i]].light_boxes()[i];
    const auto mine = f.intervals.of(static_cast<uint32_t>(i));
    // No receiver in the volume beyond its last interval.
    far_depths[i] = mine.empty() ? f.far[caster_views[i]] : mine.back().z1;
  }
  geom::Result<std::vector<uint8_t>> flags = slice_queries_.occupied(ctx, slicing,
                                                                     {.views = f.views,
                                                                      .view_of = caster_views,
                                                                      .light_boxes = caster_boxes,
                                                                      .candidates = candidates,
                                                                      .far_depths = far_depths,
                                                                      .depth_margin = pad});
  if (!flags) return flags.error();
  f.clock.lap();  // GPU time, booked by the pass timer
  // Per blocker, the union of its leaves' occupied slices and (kBoth) of their continuous
  // intervals: one wedge and one list of ranges for all its leaves, so that their shared
  // edges merge (cc/volumes.hpp). kDiscrete: the whole ray, as sv-zfail's.
  const size_t k = static_cast<size_t>(slicing.count);
  const size_t blocker_count = casters_.splits.size();
  std::vector<uint8_t> blocker_flags(blocker_count * k, 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<geom::DepthInterval>> unions(blocker_count);
  for (size_t i = 0; i < caster_count; ++i) {
    if (!candidates[i]) continue;
    const std::span<const uint8_t> mine = std::span(*flags).subspan(i * k, k);
    uint64_t occupied = 0;
    for (uint8_t flag : mine) occupied += flag;
    f.occupied_slices += occupied;
    ++f.sliced_casters;
    if (occupied == 0) {
      // No visible surface point lies in the caster's shadow region (§3.1's PSR test
      // made per pixel): its volume changes no pixel.
      f.modes[i] = CasterMode::kCulled;
      ++f.culled_slices;
      continue;
    }
    const uint32_t b = casters_.sub_objects[i].blocker;
    for (size_t s = 0; s < k; ++s) blocker_flags[b * k + s] |= mine[s];
    if (options_.clamping == CcClamping::kBoth) {
      const auto intervals = f.intervals.of(static_cast<uint32_t>(i));
      unions[b].insert(unions[b].end(), intervals.begin(), intervals.end());
    }
  }
  for (std::vector<geom::DepthInterval>& u : unions) {
    std::sort(u.begin(), u.end(), [](const auto& a, const auto& b) { return a.z0 < b.z0; });
    std::vector<geom::DepthInterval> merged;
    for (const geom::DepthInterval& iv : u) {
      if (!merged.empty() && iv.z0 <= merged.back().z1) {
        merged.back().z1 = std::max(merged.back().z1, iv.z1);
      } else {
        merged.push_back(iv);
      }
    }
    u = std::move(merged);
  }
  f.wedges.resize(caster_count);
  f.ranges.offsets.assign(1, 0);
  const geom::DepthInterval whole_ray{-kInf, kInf};
  for (size_t i = 0; i < caster_count; ++i) {
    if (f.modes[i] == CasterMode::kClamped) {
      const uint32_t b = casters_.sub_objects[i].blocker;
      f.wedges[i] = occupied_wedge(slicing, std::span(blocker_flags).subspan(b * k, k));
      for (int j = 0; j < f.wedges[i].count; ++j) f.wedges[i].planes[j].w += kSliceOffset * pad;
      if (options_.clamping == CcClamping::kBoth && !unions[b].empty()) {
        f.ranges.intervals.insert(f.ranges.intervals.end(), unions[b].begin(), unions[b].end());
      } else {
        f.ranges.intervals.push_back(whole_ray);
      }
    }
    f.ranges.offsets.push_back(static_cast<uint32_t>(f.ranges.intervals.size()));
  }
  return {};
}

// The volumes (§3.3), with the z-pass group: casters whose light rays miss the eye and its
// near plane.
void Pipeline::build_volumes_of(const FrameContext& ctx, BuildState& f) {
  const GpuScene& scene = ctx.scene;
  const size_t caster_count = casters_.sub_objects.size();
  const double pad = kPadding * scene.bounds.diagonal();
  std::vector<double> receiver_depths;
  if (f.cube) {
    for (int k : f.face_of_blocker) receiver_depths.push_back(f.far[std::max(k, 0)] + 2.0 * pad);
  }
  std::vector<uint8_t> eye_off_rays;
  if (options_.zpass_outside) {
    std::array<geom::LightSpaceBox, 6> eye_in_view;
    for (size_t v = 0; v < f.views.size(); ++v)
      eye_in_view[v] = geom::project_bounds(f.views[v], f.eye_reach);
    eye_off_rays.resize(caster_count);
    for (size_t i = 0; i < caster_count; ++i) {
      const int v = f.view_of(casters_, i);
      eye_off_rays[i] = off_rays(f.overlaps[v].light_boxes()[i], eye_in_view[v]);
    }
  }
  // The convex blockers that the eye and its near plane stay outside of.
  std::vector<ConvexSolid> solids_outside_eye;
  for (size_t k = 0; k < solids_.size() && options_.zpass_outside; ++k) {
    if (f.eye_outside[cutters_[k]]) solids_outside_eye.push_back(solids_[k]);
  }
  const bool discrete = options_.clamping != CcClamping::kContinuous;
  const std::vector<geom::VolumeGeometry> soups = build_soup_volumes(scene, ctx.light_world);
  volumes_ = build_volumes(
      casters_,
      {.light_world = ctx.light_world,
       .depth = f.view.depth(),
       .blocker_depths = f.face_depths,
       .modes = f.modes,
       .silhouettes = f.silhouettes,
       .intervals = discrete ? nullptr : &f.intervals,
       .wedges = f.wedges,
       .ranges = &f.ranges,
       .receiver_depth = f.zfar + 2.0 * pad,
       .blocker_receiver_depths = receiver_depths,
       .receiver_boxes = options_.refined ? std::span<const geom::Bounds>(f.receiver_boxes)
                                          : std::span<const geom::Bounds>(),
       .planes_through_eye = kSliceOffset == 0.0,
       .eye = options_.zpass_outside ? f.eye_reach : geom::Bounds(),
       .eye_off_rays = eye_off_rays,
       .around_light = f.around_light,
       .solids = solids_outside_eye,
       .solid_margin = kSolidMargin * scene.bounds.diagonal(),
       .soups = soups},
      f.counts);
}

void Pipeline::add_stats(const BuildState& f, Stats& stats) const {
  const size_t caster_count = casters_.sub_objects.size();
  uint64_t receivers_visible = 0;
  for (uint8_t v : f.roles.receiver) receivers_visible += v;
  auto extra = [&](const char* name, double value) { stats.extra.emplace_back(name, value); };
  // Not "casters": that is the per-instance path list every method reports.
  extra("casters_total", static_cast<double>(caster_count));
  extra("casters_culled", static_cast<double>(f.culled_light + f.culled_unseen + f.culled_slices));
  extra("casters_culled_light", static_cast<double>(f.culled_light));  // spot cone, PSC queries
  extra("casters_culled_unseen", static_cast<double>(f.culled_unseen));
  add_volume_stats(f.counts, stats);
  if (options_.clamping != CcClamping::kContinuous) {
    extra("slices", static_cast<double>(options_.slices));
    extra("slices_occupied_per_caster",
          static_cast<double>(f.occupied_slices) /
              static_cast<double>(std::max<uint64_t>(f.sliced_casters, 1)));
    extra("casters_culled_slices", static_cast<double>(f.culled_slices));
    extra("plane_ends", static_cast<double>(f.counts.plane_ends));
    extra("depth_ends", static_cast<double>(f.counts.depth_ends));
  }
  extra("box_ends", static_cast<double>(f.counts.box_ends));
  extra("casters_zpass", static_cast<double>(f.counts.zpass_casters));
  extra("caps_buried", static_cast<double>(f.counts.buried_caps));
  extra("receiver_tiles", static_cast<double>(boxes_.size() - caster_count));
  extra("receivers_visible", static_cast<double>(receivers_visible));
  uint64_t sap_pairs = 0, sap_swaps = 0;
  for (const Overlaps& o : f.overlaps) {
    sap_pairs += o.pairs().size();
    sap_swaps += o.sweep_stats().swaps;
  }
  extra("sap_pairs", static_cast<double>(sap_pairs));
  extra("sap_swaps", static_cast<double>(sap_swaps));
}

}  // namespace shadow::cc
