// SPDX-License-Identifier: GPL-3.0-or-later
// `rt`: the ray-traced reference as a method. The G-buffer the rasterized methods use is read
// back as a SurfaceBuffer, so the reference has exactly their primary visibility; Embree
// (ray_traced.cpp, the only file that includes it) casts one shadow ray per covered
// pixel against the blockers, through the semi-transparent ones (their transmittance). Its
// mask and visibility image replace the resolve's; the image is shaded from the visibility.
#include <chrono>
#include <memory>
#include <vector>

#include "frame_context.hpp"
#include "shadow/method.hpp"
#include "shadow/ray_traced.hpp"
#include "visibility_texture.hpp"

namespace shadow {
namespace {

// Ray origins move along the normal by this fraction of the scene diagonal. Smaller than
// ray_traced.hpp's default on purpose: a normal offset shifts shadow boundaries by
// offset / tan(light elevation), which at 1e-4 moved grazing-light boundaries by a pixel
// in the sample scenes' close views. The G-buffer's float positions are off the surface by
// ~1e-7 of the coordinates, so 1e-6 of the diagonal still clears self-intersection near the
// origin; far from it, where those 1e-7 outgrow it, the move is counted in ULPs instead
// (trace_shadow_mask, after Wachter and Binder 2019).
constexpr double kOffsetScale = 1e-6;

class RayTracedReference final : public Method {
 public:
  geom::Status prepare(const GpuScene&) override { return {}; }

  geom::Status render(FrameContext& ctx, Stats& stats) override {
    const SurfaceBuffer& surface = ctx.surface();
    auto start = std::chrono::steady_clock::now();
    // The ray offset scales with the whole scene, not just the blockers' part of it.
    RayTraceOptions options{.offset_scale = kOffsetScale};
    const double blocker_diagonal = ctx.scene.blocker_bounds.diagonal();
    if (blocker_diagonal > 0.0) {
      options.offset_scale *= ctx.scene.bounds.diagonal() / blocker_diagonal;
    }
    // Semi-transparent casters (BLEND, MASK) pass a fraction of the light: transmittance.
    ShadowTrace traced = trace_shadows(ctx.scene.blocker_scene, ctx.frame.light, surface, options);
    stats.cpu_ms.emplace_back("ray_trace", std::chrono::duration<double, std::milli>(
                                               std::chrono::steady_clock::now() - start)
                                               .count());
    visibility_.upload(traced.visibility.values, traced.mask.width, traced.mask.height);
    ctx.mask_override = std::move(traced.mask);
    ctx.visibility_override = std::move(traced.visibility);
    return ctx.resolve({.visibility = Visibility::kTexture, .texture = visibility_.id()});
  }

 private:
  VisibilityTexture visibility_;
};

}  // namespace

std::unique_ptr<Method> make_ray_traced_reference(const MethodOptions&) {
  return std::make_unique<RayTracedReference>();
}

}  // namespace shadow
