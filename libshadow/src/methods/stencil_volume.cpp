// SPDX-License-Identifier: GPL-3.0-or-later
// Stencil shadow volumes, z-pass and z-fail.
// Based on: F. Crow, "Shadow algorithms for computer graphics", SIGGRAPH 1977 (volumes);
// T. Heidmann 1991 (stencil counting, z-pass); C. Everitt and M. Kilgard, "Practical and
// Robust Stenciled Shadow Volumes for Hardware-Accelerated Rendering", NVIDIA 2002 (z-fail
// with front and back caps, infinite far plane, two-sided stencil with wrapping counters).
// The geometry is built on the CPU from libgeom's silhouettes (volumes/buffers.cpp), again
// only when the light moves;
// both variants read the G-buffer depth the renderer drew, and shade with the stencil. Their
// pass states are the kZPassVolumes and kZFailVolumes rows of volumes/passes.hpp.
#include <memory>

#include "frame_context.hpp"
#include "shadow/method.hpp"
#include "volumes/buffers.hpp"
#include "volumes/passes.hpp"

namespace shadow {
namespace {

class StencilVolume final : public Method {
 public:
  bool counts_volumes() const override { return true; }
  // Z-fail counts behind the surface and needs closed volumes; z-pass, in front of it, never
  // crosses a cap on the way to a visible point.
  explicit StencilVolume(bool zfail) : zfail_(zfail) {}

  geom::Status prepare(const GpuScene&) override { return {}; }
  bool reads_surface() const override { return false; }  // the depth and the stencil alone

  geom::Status render(FrameContext& ctx, Stats& stats) override {
    auto program = ctx.programs.get(
        {{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "stencil_volume.frag"}});
    if (!program) return program.error();
    const VolumeBuffers& volumes = volumes_.get(ctx, stats);
    const bool wide = needs_wide_count(ctx, kStencilRange, stats, bound_);
    const bool caps = zfail_;
    const PassState& pass = zfail_ ? kZFailVolumes : kZPassVolumes;
    ctx.bind_gbuffer_for_stencil();
    apply(pass);
    glUseProgram((*program)->id());
    gl::set_uniform(**program, "u_clip_from_world", ctx.clip_from_world);
    geom::Status counted;
    ctx.timer.begin(pass.name);
    if (wide) {
      const WideDraw draw{.zfail = zfail_, .draw = [&] { draw_volume_buffers(volumes, caps); }};
      counted = count_volumes_wide(ctx, {&draw, 1}, kWidePasses);
    } else {
      draw_volume_buffers(volumes, caps);
    }
    ctx.timer.end();
    if (!counted) return counted;
    stats.volume_triangles = volumes.triangle_count(caps);
    geom::Status shaded = ctx.resolve({.visibility = Visibility::kStencil});
    if (!shaded) return shaded;
    if (ctx.options.count_fragments || ctx.options.viz == Viz::kOverdraw) {
      geom::Result<VolumeCounts> counts = count_volume_fragments(ctx, volumes, caps);
      if (!counts) return counts.error();
      stats.sv_fragments = counts->fragments;
      stats.fill_pixels = counts->fragments;
      stats.covered_pixels = counts->pixels;
      // z-pass updates where the depth test passes, z-fail where it fails.
      stats.stencil_updates = counts->stencil_updates(caps);
      ctx.overdraw_counts = std::move(counts->per_pixel);
    }
    ctx.draw_volumes = [&volumes, caps] { draw_volume_buffers(volumes, caps); };
    return {};
  }

 private:
  bool zfail_ = false;
  VolumeBufferCache volumes_;
  CountBoundCache bound_;
};

}  // namespace

std::unique_ptr<Method> make_stencil_volume_zpass(const MethodOptions&) {
  return std::make_unique<StencilVolume>(false);
}

std::unique_ptr<Method> make_stencil_volume_zfail(const MethodOptions&) {
  return std::make_unique<StencilVolume>(true);
}

}  // namespace shadow
