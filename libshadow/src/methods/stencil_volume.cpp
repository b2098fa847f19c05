// SPDX-License-Identifier: GPL-3.0-or-later
// Stencil shadow volumes, z-pass and z-fail.
// Based on: F. Crow, "Shadow algorithms for computer graphics", SIGGRAPH 1977 (volumes);
// T. Heidmann 1991 (stencil counting, z-pass); C. Everitt and M. Kilgard, "Practical and
// Robust Stenciled Shadow Volumes for Hardware-Accelerated Rendering", NVIDIA 2002 (z-fail
// with front and back caps, infinite far plane, two-sided stencil with wrapping counters).
// The geometry is built on the CPU from libgeom's silhouettes (volumes/buffers.cpp);
// both variants read the G-buffer depth the renderer drew, and shade with the stencil.
#include <chrono>
#include <memory>

#include "eye_depth.hpp"
#include "frame_context.hpp"
#include "shadow/method.hpp"
#include "volumes/buffers.hpp"

namespace shadow {
namespace {

struct StencilFace {
  GLenum stencil_fail, depth_fail, depth_pass;  // glStencilOpSeparate's three ops
};

constexpr StencilFace kKeep = {GL_KEEP, GL_KEEP, GL_KEEP};

enum class PassKind {
  kShared,   // drawn by the renderer (G-buffer, shading); listed for the whole recipe
  kVolumes,  // drawn here
};

// One GPU pass, all its state in one row (STYLE.md point 5).
struct Pass {
  const char* name = "";
  PassKind kind = PassKind::kShared;
  bool depth_test = false;
  GLenum depth_func = eye_depth::kNearer;
  bool depth_write = false;
  bool color_write = false;
  bool stencil_test = false;
  GLenum stencil_func = GL_ALWAYS;  // reference 0, mask 0xFF
  StencilFace front = kKeep;        // counter-clockwise in window space
  StencilFace back = kKeep;
  bool caps = false;           // draw front and back caps with the sides
  float offset_factor = 0.0f;  // glPolygonOffset: volume faces pushed away, see below
  float offset_units = 0.0f;
};

// Where a side quad leaves a lit face at its silhouette edge, the quad and the face meet at
// nearly equal depths, and interpolation error can put the quad a hair IN FRONT of the face:
// the exit is then missed and a lit pixel reads as shadowed (measured: 20-50 such pixels of
// 19200 on the sample scenes' close views). Pushing every volume face slightly away fixes
// that, and keeps caps that coincide with the surface failing the nearer (GREATER) test.
constexpr float kOffsetFactor = 0.0f;
constexpr float kOffsetUnits = 0.0f;

// clang-format off
// Z-pass: count volume faces IN FRONT of the visible surface; front faces enter (+1), back
// faces leave (-1). Wrong where the near plane cuts a volume (the eye inside a shadow).
constexpr Pass kZPassPasses[] = {
    {.name = "gbuffer", .kind = PassKind::kShared,  // depth nearer with writes, stencil := 0
     .depth_test = true, .depth_func = eye_depth::kNearer, .depth_write = true,
     .color_write = true},
    {.name = "stencil_volumes", .kind = PassKind::kVolumes,
     .depth_test = true, .depth_func = eye_depth::kNearer, .depth_write = false,
     .color_write = false,
     .stencil_test = true, .stencil_func = GL_ALWAYS,
     .front = {GL_KEEP, GL_KEEP, GL_INCR_WRAP},  // depth pass: +1
     .back = {GL_KEEP, GL_KEEP, GL_DECR_WRAP},   // depth pass: -1
     .caps = false, .offset_factor = kOffsetFactor, .offset_units = kOffsetUnits},
    {.name = "shade", .kind = PassKind::kShared,  // stencil EQUAL 0 lit, NOTEQUAL 0 shadowed
     .depth_test = false, .color_write = true, .stencil_test = true, .stencil_func = GL_EQUAL},
};

// Z-fail (Everitt-Kilgard): count volume faces BEHIND the visible surface, back faces +1 and
// front faces -1, which needs closed volumes (front and back caps) and a far plane that
// never clips them: the camera projection has its far plane at infinity (frame.hpp), and w =
// 0 vertices land on it, at depth 0. Caps that coincide with the visible surface fail the
// nearer test, so a lit face counts its own cap behind it (+1 - 1 = 0).
constexpr Pass kZFailPasses[] = {
    {.name = "gbuffer", .kind = PassKind::kShared,  // depth nearer with writes, stencil := 0
     .depth_test = true, .depth_func = eye_depth::kNearer, .depth_write = true,
     .color_write = true},
    {.name = "stencil_volumes", .kind = PassKind::kVolumes,
     .depth_test = true, .depth_func = eye_depth::kNearer, .depth_write = false,
     .color_write = false,
     .stencil_test = true, .stencil_func = GL_ALWAYS,
     .front = {GL_KEEP, GL_DECR_WRAP, GL_KEEP},  // depth fail: -1
     .back = {GL_KEEP, GL_INCR_WRAP, GL_KEEP},   // depth fail: +1
     .caps = true, .offset_factor = kOffsetFactor, .offset_units = kOffsetUnits},
    {.name = "shade", .kind = PassKind::kShared,  // stencil EQUAL 0 lit, NOTEQUAL 0 shadowed
     .depth_test = false, .color_write = true, .stencil_test = true, .stencil_func = GL_EQUAL},
};

// clang-format on

void apply(const Pass& pass) {
  if (pass.depth_test) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(pass.depth_func);
  } else {
    glDisable(GL_DEPTH_TEST);
  }
  glDepthMask(pass.depth_write ? GL_TRUE : GL_FALSE);
  const GLboolean c = pass.color_write ? GL_TRUE : GL_FALSE;
  glColorMask(c, c, c, c);
  if (pass.stencil_test) {
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0xFF);
    glStencilFunc(pass.stencil_func, 0, 0xFF);
    glStencilOpSeparate(GL_FRONT, pass.front.stencil_fail, pass.front.depth_fail,
                        pass.front.depth_pass);
    glStencilOpSeparate(GL_BACK, pass.back.stencil_fail, pass.back.depth_fail,
                        pass.back.depth_pass);
  } else {
    glDisable(GL_STENCIL_TEST);
  }
  if (pass.offset_factor != 0.0f || pass.offset_units != 0.0f) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(pass.offset_factor, pass.offset_units);
  } else {
    glDisable(GL_POLYGON_OFFSET_FILL);
  }
  // Two-sided stencil needs both faces rasterized.
  glDisable(GL_CULL_FACE);
  glFrontFace(GL_CCW);
}

class StencilVolume final : public Method {
 public:
  explicit StencilVolume(std::span<const Pass> passes) : passes_(passes) {}

  geom::Status prepare(const GpuScene&) override { return {}; }

  geom::Status render(FrameContext& ctx, Stats& stats) override {
    auto program = ctx.programs.get(
        {{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "stencil_volume.frag"}});
    if (!program) return program.error();
    auto start = std::chrono::steady_clock::now();
    volumes_ = build_volume_buffers(ctx.scene, ctx.light_world);
    stats.cpu_ms.emplace_back("volume_geometry", std::chrono::duration<double, std::milli>(
                                                     std::chrono::steady_clock::now() - start)
                                                     .count());
    const bool wide = needs_wide_count(ctx, kStencilRange, stats);
    bool caps = false;
    for (const Pass& pass : passes_) {
      if (pass.kind != PassKind::kVolumes) continue;
      caps = caps || pass.caps;
      ctx.bind_gbuffer_for_stencil();
      apply(pass);
      glUseProgram((*program)->id());
      gl::set_uniform(**program, "u_clip_from_world", ctx.clip_from_world);
      geom::Status counted;
      ctx.timer.begin(pass.name);
      if (wide) {
        // The pass's counting, in 32 bits: z-fail where its ops count failed depths.
        const WideDraw draw{.zfail = pass.front.depth_fail != GL_KEEP,
                            .draw = [&] { draw_volume_buffers(volumes_, pass.caps); }};
        counted = count_volumes_wide(ctx, {&draw, 1}, 0xFF);
      } else {
        draw_volume_buffers(volumes_, pass.caps);
      }
      ctx.timer.end();
      if (!counted) return counted;
    }
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    stats.volume_triangles = volumes_.triangle_count(caps);
    geom::Status shaded = ctx.resolve({.visibility = Visibility::kStencil});
    if (!shaded) return shaded;
    if (ctx.options.count_fragments || ctx.options.viz == Viz::kOverdraw) {
      geom::Result<VolumeCounts> counts = count_volume_fragments(ctx, volumes_, caps);
      if (!counts) return counts.error();
      stats.sv_fragments = counts->fragments;
      stats.fill_pixels = counts->fragments;
      stats.covered_pixels = counts->pixels;
      // z-pass updates where the depth test passes, z-fail where it fails.
      stats.stencil_updates = counts->stencil_updates(caps);
      ctx.overdraw_counts = std::move(counts->per_pixel);
    }
    ctx.draw_volumes = [this, caps] { draw_volume_buffers(volumes_, caps); };
    return {};
  }

 private:
  std::span<const Pass> passes_;
  VolumeBuffers volumes_;
};

}  // namespace

std::unique_ptr<Method> make_stencil_volume_zpass(const MethodOptions&) {
  return std::make_unique<StencilVolume>(kZPassPasses);
}

std::unique_ptr<Method> make_stencil_volume_zfail(const MethodOptions&) {
  return std::make_unique<StencilVolume>(kZFailPasses);
}

}  // namespace shadow
