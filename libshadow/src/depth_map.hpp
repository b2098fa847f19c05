// SPDX-License-Identifier: GPL-3.0-or-later
// The blockers' depth seen from the light, in a 2D depth texture (spot, directional) or a
// depth cube map (point): the shadow map of `sm`, and the coarse maps the hybrid classifies
// pixels with. Comparison sampling (LEQUAL) is set unless created raw, so
// sampler2DShadow/samplerCubeShadow lookups and textureGather return the depth tests
// directly; raw maps give the depths themselves (sampler2D/samplerCube).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "frame_context.hpp"
#include "gl/gl.hpp"
#include "light_view.hpp"

namespace shadow {

// The raster state of every depth pass from the light (the shadow map's faces, the adaptive
// map's tiles): depth only into `framebuffer` over size x size texels, GL_LESS, and the
// slope-scaled bias as glPolygonOffset, so that every map is biased by one policy. The end
// restores culling, offset and depth clamp to the defaults the other passes expect.
void begin_light_depth_pass(GLuint framebuffer, int size, float bias_slope, float bias_units);
void end_light_depth_pass();

class DepthMap {
 public:
  // How blocker triangles cover texels: the GL rule (texel centres), every texel a triangle
  // touches, or only the texels it covers wholly (shadow_map_conservative.geom).
  enum class Coverage { kCentres, kTouched, kWhole };
  // Which faces of the casters it holds: all, or only the closed blockers' faces facing away
  // from the light (the nearest back face: where the light leaves the first blocker) and
  // the soups' triangles pushed back (a sheet is its own back face).
  enum class Faces { kAll, kBack };

  // Texels per side (per cube face); `linear` gives the hardware 2x2 compare filtering;
  // `raw`: no comparison sampling.
  void create(int size, bool linear, Coverage coverage = Coverage::kCentres,
              Faces faces = Faces::kAll, bool raw = false);
  int size() const { return size_; }

  // Draws the map for the frame's light with slope-scaled polygon offset, timed as `pass`;
  // keeps the last one while the light and the bias stay (a Renderer's casters never move).
  // Returns what resolve() (and any shader reading the map) needs: visibility kind, texture,
  // shadow_from_world or the cube's near/far.
  geom::Result<ResolveInputs> draw(FrameContext& ctx, float bias_slope, float bias_units,
                                   const char* pass);

 private:
  // Slope and units of the extra polygon offset of soup triangles in a kBack map.
  static constexpr float kSoupBackSlope = 4.0f;
  static constexpr float kSoupBackUnits = 8.0f;
  // The caster chunks (GpuScene::caster_chunks) a view can see, closed and soup apart, as
  // runs of adjacent vertices.
  struct Runs {
    std::vector<GLint> closed_first, soup_first;
    std::vector<GLsizei> closed_count, soup_count;
  };
  Runs runs_in_view(const GpuScene& scene, const glm::dmat4& clip_from_world) const;
  // `cull_back`: a kAll map leaves out the closed blockers' faces turned from the light.
  void draw_casters(const GpuScene& scene, const Runs& runs, bool cull_back, float bias_slope,
                    float bias_units) const;

  int size_ = 0;
  Coverage coverage_ = Coverage::kCentres;
  Faces faces_ = Faces::kAll;
  geom::Status draw_views(FrameContext& ctx, const LightViews& views, float bias_slope,
                          float bias_units);
  // What the map was last drawn for.
  struct Drawn {
    geom::Light light;
    float bias_slope = 0.0f, bias_units = 0.0f;
  };
  std::optional<Drawn> drawn_;
  // Per view (0: the 2D map, 1-6: the cube's faces): whether it holds the clear alone.
  std::array<bool, 7> cleared_{};
  gl::Texture map_;
  gl::Texture cube_;
  gl::Framebuffer framebuffer_;
};

}  // namespace shadow
