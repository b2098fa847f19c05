// SPDX-License-Identifier: GPL-3.0-or-later
// CC shadow volumes: culled and clamped z-fail stencil shadow volumes.
// Based on: B. Lloyd, J. Wendt, N. Govindaraju and D. Manocha, "CC Shadow Volumes", EGSR 2004
// (../shared/papers/cc-shadow-volumes-lloyd-2004.txt): §3.1 culling of casters that are in
// shadow or whose shadows nobody sees (occlusion queries of bounding boxes from the eye and
// from the light, with the stencil variant), §3.2.1 continuous clamping to occupied depth
// intervals (light-space boxes, incremental sweep-and-prune, the V > R merge heuristic with
// costs measured on this machine), §3.2.2-3.2.3 discrete clamping (--cc discrete|both:
// slicing planes through the eye, conservative, cc/slicing.cpp), §3.3 clamped volumes with shared
// sub-object edges merged, §3.4 a point light's six cube faces as CC frusta (standard volumes
// only for blockers around the light). The volumes are
// drawn with Everitt-Kilgard z-fail (methods/stencil_volume.cpp), so the mask is sv-zfail's. The
// per-frame pipeline lives in cc/pipeline.cpp (culling: cc/culling.cpp, clamping: cc/clamping.cpp,
// geometry: cc/volumes.cpp), so that other volume methods can reuse it.
#include <algorithm>
#include <chrono>
#include <memory>

#include "cc/costs.hpp"
#include "cc/pipeline.hpp"
#include "eye_depth.hpp"
#include "frame_context.hpp"
#include "shadow/method.hpp"
#include "volumes/buffers.hpp"
#include "volumes/passes.hpp"

namespace shadow {
namespace {

// The culling queries (cc_eye_queries, cc_light_depth, cc_light_queries) and, with discrete
// clamping, the slice queries (cc_slice_queries) run first, inside cc::Pipeline::build (§4:
// occlusion queries make the CPU wait, so they go before the volumes). Then z-fail exactly as
// sv-zfail: the clamped volumes are closed, so counting the faces behind the visible surface
// still gives the winding number of the surface point. The volumes that neither the eye nor
// its near plane lies in are counted z-pass, in front of the surface, into the same stencil
// (the paper ran z-pass where it was faster, §4): their near caps on the casters' own lit
// faces and their caps at infinity are then never crossed on the way to a visible point, and
// are not drawn (cc/volumes.hpp). Both draws are one timed pass, in the kZFailVolumes and
// kZPassVolumes rows of volumes/passes.hpp.
void draw_counted(const VolumeBuffers& volumes) {
  apply(kZFailVolumes);
  draw_volume_buffers(volumes, true);
  apply(kZPassVolumes);
  draw_zpass_volume_buffers(volumes);
}

// The V > R heuristic's costs, measured as §3.2.1 says: "rendering at a low resolution, e.g.
// 10x10, gives an estimate of v. Rendering at high resolution and subtracting v gives an
// estimate of r." The typical set is the first frame's own volumes, drawn in the z-fail
// state into a depth-stencil target of their own (the frame's stencil stays untouched).
// Measured once per machine (GL renderer) and stored (cc/costs.hpp).

constexpr int kCalibrationSmall = 10;
constexpr int kCalibrationWidth = 1024;
constexpr int kCalibrationHeight = 768;
constexpr int kCalibrationRepeats = 3;

// Milliseconds of the fastest of a few draws of `volumes` at width x height.
double time_volumes(const gl::Program& program, const glm::mat4& clip_from_world,
                    const VolumeBuffers& volumes, int width, int height) {
  gl::Renderbuffer depth_stencil = gl::Renderbuffer::create();
  glNamedRenderbufferStorage(depth_stencil.id(), eye_depth::kFormat, width, height);
  gl::Framebuffer target = gl::Framebuffer::create();
  glNamedFramebufferRenderbuffer(target.id(), GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                 depth_stencil.id());
  glNamedFramebufferDrawBuffer(target.id(), GL_NONE);
  glBindFramebuffer(GL_FRAMEBUFFER, target.id());
  glViewport(0, 0, width, height);
  glUseProgram(program.id());
  gl::set_uniform(program, "u_clip_from_world", clip_from_world);
  double best = 1e300;
  for (int k = 0; k < kCalibrationRepeats; ++k) {
    glDepthMask(GL_TRUE);
    glStencilMask(0xFF);
    glClearDepth(eye_depth::kClear);
    glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    glFinish();
    const auto start = std::chrono::steady_clock::now();
    draw_counted(volumes);
    glFinish();
    best = std::min(
        best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                  .count());
  }
  return best;
}

cc::VolumeCosts calibrate(FrameContext& ctx, const gl::Program& program,
                          const VolumeBuffers& volumes, uint64_t fragments) {
  const double small =
      time_volumes(program, ctx.clip_from_world, volumes, kCalibrationSmall, kCalibrationSmall);
  // At one size whatever the frame's, so that the stored r does not depend on the size of
  // the run that measured it; the frame's fragment count scales with the pixels (the same
  // clip-space coverage).
  const double full =
      time_volumes(program, ctx.clip_from_world, volumes, kCalibrationWidth, kCalibrationHeight);
  fragments = static_cast<uint64_t>(static_cast<double>(fragments) * kCalibrationWidth *
                                    kCalibrationHeight / ctx.pixels());
  const double vertices = static_cast<double>(volumes.side_index_count + volumes.cap_index_count +
                                              volumes.zpass_index_count);
  cc::VolumeCosts costs;
  costs.vertex_ms = vertices > 0.0 ? small / vertices : 0.0;
  costs.pixel_ms =
      fragments > 0 ? std::max(full - small, 0.0) / static_cast<double>(fragments) : 0.0;
  return costs;
}

class CcVolume final : public Method {
 public:
  bool counts_volumes() const override { return true; }
  explicit CcVolume(const MethodOptions& options) : options_(options) {}

  geom::Status prepare(const GpuScene& scene) override {
    cc::Options cc_options = cc::options_for(options_);
    cc_options.zpass_outside = !options_.cc_zfail;
    volumes_.prepare(scene, cc_options);
    if (const std::optional<cc::VolumeCosts> stored = cc::load_volume_costs(gl::renderer_name())) {
      costs_ = *stored;
      volumes_.set_costs(costs_.vertex_ms, costs_.pixel_ms);
      calibrated_ = true;
      stored_ = true;
    }
    return {};
  }

  // Discrete clamping's slice queries read the surface's positions; the rest, depth alone.
  bool reads_surface() const override { return options_.cc_clamping != CcClamping::kContinuous; }

  geom::Status render(FrameContext& ctx, Stats& stats) override {
    auto program = ctx.programs.get(
        {{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "stencil_volume.frag"}});
    if (!program) return program.error();
    geom::Result<const VolumeBuffers*> built = volumes_.build(ctx, stats);
    if (!built) return built.error();
    const VolumeBuffers& volumes = **built;
    ctx.bind_gbuffer_for_stencil();
    glUseProgram((*program)->id());
    gl::set_uniform(**program, "u_clip_from_world", ctx.clip_from_world);
    const bool wide = needs_wide_count(ctx, kStencilRange, stats, bound_);
    geom::Status counted;
    ctx.timer.begin(kZFailVolumes.name);  // both groups, timed as one
    if (wide) {
      const WideDraw draws[] = {
          {.zfail = true, .draw = [&] { draw_volume_buffers(volumes, true); }},
          {.zfail = false, .draw = [&] { draw_zpass_volume_buffers(volumes); }}};
      counted = count_volumes_wide(ctx, draws, kWidePasses);
    } else {
      draw_counted(volumes);
    }
    ctx.timer.end();
    if (!counted) return counted;
    stats.volume_triangles = volumes.triangle_count(true);
    geom::Status shaded = ctx.resolve({.visibility = Visibility::kStencil});
    if (!shaded) return shaded;
    if (ctx.options.count_fragments || ctx.options.viz == Viz::kOverdraw) {
      geom::Result<VolumeCounts> counts = count_volume_fragments(ctx, volumes, true);
      if (!counts) return counts.error();
      stats.sv_fragments = counts->fragments;
      stats.fill_pixels = counts->fragments;
      stats.covered_pixels = counts->pixels;
      stats.stencil_updates = counts->stencil_updates(true);
      ctx.overdraw_counts = std::move(counts->per_pixel);
    }
    if (!calibrated_) {
      geom::Status measured = measure_costs(ctx, **program, volumes, stats);
      if (!measured) return measured;
    }
    stats.extra.emplace_back("cc_vertex_cost_ns", costs_.vertex_ms * 1e6);
    stats.extra.emplace_back("cc_raster_cost_ns", costs_.pixel_ms * 1e6);
    stats.extra.emplace_back("cc_costs_stored", stored_ ? 1.0 : 0.0);
    ctx.draw_volumes = [&volumes] {
      draw_volume_buffers(volumes, true);
      draw_zpass_volume_buffers(volumes);
    };
    return {};
  }

 private:
  // Once per method (the Renderer keeps it): v and r from this frame's volumes, for the
  // intervals of the frames that follow.
  geom::Status measure_costs(FrameContext& ctx, const gl::Program& program,
                             const VolumeBuffers& volumes, const Stats& stats) {
    uint64_t fragments = stats.sv_fragments;
    if (fragments == 0) {
      geom::Result<VolumeCounts> counts = count_volume_fragments(ctx, volumes, true);
      if (!counts) return counts.error();
      fragments = counts->fragments;
    }
    costs_ = calibrate(ctx, program, volumes, fragments);
    volumes_.set_costs(costs_.vertex_ms, costs_.pixel_ms);
    calibrated_ = true;
    (void)cc::store_volume_costs(gl::renderer_name(),
                                 costs_);  // best effort: else measured next run too
    return {};
  }

  MethodOptions options_;
  cc::Pipeline volumes_;
  CountBoundCache bound_;
  cc::VolumeCosts costs_;
  bool calibrated_ = false;
  bool stored_ = false;  // the costs came from the store (cc/costs.hpp), not this run
};

}  // namespace

std::unique_ptr<Method> make_cc_volume(const MethodOptions& options) {
  return std::make_unique<CcVolume>(options);
}

}  // namespace shadow
