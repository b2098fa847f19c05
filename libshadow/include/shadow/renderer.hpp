// SPDX-License-Identifier: GPL-3.0-or-later
// The renderer: a scene uploaded once, then frames rendered with any registered method.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geom/error.hpp"
#include "geom/prepared.hpp"
#include "geom/scene.hpp"
#include "shadow/context.hpp"
#include "shadow/frame.hpp"
#include "shadow/frame_times.hpp"
#include "shadow/image.hpp"
#include "shadow/mask.hpp"
#include "shadow/method.hpp"
#include "shadow/stats.hpp"

namespace shadow {

// Which meshes cast shadows, and how: every one (valid closed blockers through their
// silhouettes, the others as triangle soups), only the valid closed blockers (the others
// receive only: today's experiments), or every one as a triangle soup (to measure what the
// general path costs on closed meshes).
enum class Casters { kAll, kValid, kSoup };

// The method name of the frame without shadows: the G-buffer and the shading, every surface
// lit. Not a shadow method (methods() does not list it): the baseline that says what a
// method's shadows add to a frame.
inline constexpr std::string_view kNoShadows = "none";

struct RenderOptions {
  std::string method = "sv-zfail";  // a name from methods(), or kNoShadows
  MethodOptions method_options;
  bool keep_surface = false;  // also return the G-buffer as a SurfaceBuffer
  // Per-pass times in Stats::gpu_ms. On a software rasterizer every timed pass is bracketed
  // by glFinish (gl/pass_timer.hpp), which a frame loop must not pay.
  bool profile = true;
};

struct RenderResult {
  Image image;  // RGBA (channels 4), row 0 at the top: Blinn-Phong, ambient + the one shadowed
                // light (or the --viz picture)
  Mask mask;    // 0 background, 64 facing away / outside the cone, 128 shadowed, 255 lit
  // The light's visibility per pixel (0..1, shadow/mask.hpp), which the mask thresholds:
  // fractional behind semi-transparent casters for rt and dsm, with PCF for sm.
  VisibilityImage visibility;
  Stats stats;
  std::optional<SurfaceBuffer> surface;  // when RenderOptions::keep_surface
};

// Owns the uploaded scene and the methods prepared on it. Needs a current Context that
// outlives it. Move-only.
class Renderer {
 public:
  // Uploads every instance (world space, float) and casts as the prepared scene decided
  // (geom/prepared.hpp, the one place that decides): a valid blocker takes the silhouette
  // path of the volume methods with its prepared adjacency, pieces and k-d split; another
  // mesh's closed parts take it too, and the rest of it casts as a triangle soup
  // (geom/soup_volume.hpp). Shadow maps, izb and rt draw every caster's triangles alike.
  // Casters::kValid makes the meshes that are not valid blockers receivers only, and
  // warnings() names each such mesh once; Casters::kSoup casts every mesh as a soup.
  // caster_paths() says which path each instance took. A mesh added to the scene after
  // prep (a ground) is prepared here. Errors: a scene without triangles.
  static geom::Result<Renderer> create(const Context& context, const geom::PreparedScene& scene,
                                       Casters casters = Casters::kAll);
  // Prepares `scene` in memory (geom::prepare, no repair) first.
  static geom::Result<Renderer> create(const Context& context, const geom::Scene& scene,
                                       Casters casters = Casters::kAll);

  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  ~Renderer();

  // One frame with options.method. The method is prepared on first use and kept.
  // Errors: an unknown method name (kUsage, listing the valid ones), a method's failure.
  geom::Result<RenderResult> render(const Frame& frame, const RenderOptions& options);

  // The same image left on the GPU, as an application draws it before its swap: the mask is
  // not written, nothing is read back and the mask classes are not counted (Stats::counts
  // stays 0); the counting
  // passes and pass timers run only as options asks. Does not wait for the GPU. Errors: as
  // render().
  geom::Result<Stats> draw(const Frame& frame, const RenderOptions& options);

  // loop.warmup untimed frames, then loop.frames frames of draw() timed by the wall clock,
  // each ended by glFinish (the sync a buffer swap imposes), with options' counting passes
  // and pass timers off: what a frame of options.method costs an application. Errors: as
  // render().
  geom::Result<FrameTimes> time_frames(const Frame& frame, RenderOptions options,
                                       const FrameLoop& loop = {});

  // The scene's blockers (instance names) and the receiver-only warnings.
  const std::vector<std::string>& warnings() const;
  size_t blocker_count() const;
  const std::vector<CasterPath>& caster_paths() const;

  struct State;

 private:
  explicit Renderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// Counts of each mask class.
MaskCounts count_mask(const Mask& mask);

}  // namespace shadow
