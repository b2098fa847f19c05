// SPDX-License-Identifier: GPL-3.0-or-later
// What a method sees of one frame: the G-buffer, the matrices, the pass timer, the shader
// cache, and resolve(), the shared shading pass that turns visibility into image and mask.
// The renderer (renderer.cpp) owns the targets, timer and cache across frames.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/mat4x4.hpp>

#include "geom/error.hpp"
#include "gl/gl.hpp"
#include "gl/pass_timer.hpp"
#include "gl/program.hpp"
#include "gl/program_cache.hpp"
#include "gpu_scene.hpp"
#include "shadow/frame.hpp"
#include "shadow/image.hpp"
#include "shadow/mask.hpp"
#include "shadow/method.hpp"
#include "volumes/passes.hpp"

namespace shadow {

// Where resolve() takes each pixel's visibility from.
enum class Visibility {
  kAllLit,       // no shadows
  kStencil,      // stencil != 0 means shadowed (two draws: EQUAL 0 lit, NOTEQUAL 0 shadowed)
  kShadowMap2D,  // sampler2DShadow `texture`, `shadow_from_world` to [0,1]^3 coordinates
  kShadowCube,   // samplerCubeShadow `texture` around the light, depths of a 90-degree
                 // perspective with cube_near / cube_far
  kTexture,      // R8 or R16 `texture` of visibility (1 lit, 0 shadowed), in window
                 // coordinates (GL rows)
  kDeep,         // dsm: the deep shadow map's SSBOs and uniforms, bound by bind_extra
};

struct ResolveInputs {
  Visibility visibility = Visibility::kAllLit;
  GLuint texture = 0;
  glm::mat4 shadow_from_world{1.0f};
  float cube_near = 0.1f;
  float cube_far = 100.0f;
  float depth_bias = 0.0f;  // subtracted from the compared depth
  bool pcf = false;
  // kStencil: the shading rows, stencil 0 lit and the rest shadowed (the hybrid keeps its
  // computation-mask bit out).
  std::span<const PassState, 2> stencil_shade = kStencilShade;
  // Binds what a method's own lookup reads (buffers, uniforms) once the shading program is
  // current: dsm's deep shadow map.
  std::function<void(const gl::Program&)> bind_extra;
};

// The output framebuffer's draw buffers: image, mask and visibility, or the image alone.
inline constexpr GLenum kOutputAll[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                        GL_COLOR_ATTACHMENT2};
inline constexpr GLenum kOutputImageOnly[] = {GL_COLOR_ATTACHMENT0, GL_NONE, GL_NONE};

// The framebuffers of one image size: the G-buffer and the output, sharing depth-stencil.
struct FrameTargets {
  int width = 0;
  int height = 0;
  gl::Texture position;            // RGBA32F world position, w = 1 where covered
  gl::Texture normal;              // RGBA32F unit geometric normal facing the eye
  gl::Texture albedo;              // RGBA8
  gl::Renderbuffer depth_stencil;  // eye_depth::kFormat, reversed Z
  gl::Framebuffer gbuffer;         // position, normal, albedo + depth_stencil
  gl::Texture color;               // SRGB8_ALPHA8 shaded image
  gl::Texture color_bytes;         // `color` viewed as RGBA8 (image load/store)
  gl::Texture mask;                // R8 mask value / 255
  gl::Texture visibility;          // R16 the light's visibility (0 background, facing away)
  gl::Framebuffer output;          // color, mask, visibility + depth_stencil
  // The frame shaded lit first (FrameContext::lit_first): color, mask, visibility, albedo
  // (its alpha the facing, shade.glsl's kLitFirstFacing) + depth_stencil.
  gl::Framebuffer lit_first;
  gl::Texture counts;     // R32UI per-pixel counters for counting passes (lazy)
  gl::VertexArray empty;  // full-screen passes draw without attributes (core needs a VAO)

  static geom::Result<FrameTargets> create(int width, int height);
};

class FrameContext {
 public:
  FrameContext(const GpuScene& scene, const Frame& frame, const MethodOptions& options,
               FrameTargets& targets, gl::PassTimer& timer, gl::ProgramCache& programs);

  const GpuScene& scene;
  const Frame& frame;
  const MethodOptions& options;
  FrameTargets& targets;
  gl::PassTimer& timer;
  gl::ProgramCache& programs;

  glm::mat4 clip_from_world{1.0f};  // the camera's, infinite far plane
  glm::dvec4 light_world{0.0};      // homogeneous light (frame.hpp light_homogeneous)
  glm::vec3 eye{0.0f};
  // The eye and its near plane's reach, for GpuScene::draw_all.
  EyeView seen_from;

  int width() const { return targets.width; }
  int height() const { return targets.height; }
  double pixels() const { return static_cast<double>(targets.width) * targets.height; }

  // Binds the G-buffer framebuffer (its colour writes off) with the frame's viewport, so a
  // method can rasterize against the scene depth and write the stencil.
  void bind_gbuffer_for_stencil() const;

  // The shared shading pass (timed as "shade"): Blinn-Phong with ambient and the light, the
  // mask classes from the G-buffer's geometric normal and the spot cone, shadowed where
  // `inputs` says (shade.glsl). Call exactly once per frame. In a frame shaded lit first, it
  // shades in shadow the pixels the stencil's shadowed row passes (kStencil; kAllLit leaves the
  // lit frame).
  geom::Status resolve(const ResolveInputs& inputs);

  // The frame shaded lit first (lit_first), from the G-buffer pass: the scene drawn once with
  // the nearer-or-equal test, its depth written and every surface shaded lit, as resolve()
  // would shade it with kAllLit; the albedo and the facing kept for resolve().
  geom::Status shade_lit_first();

  // The light, spot cone and eye uniforms of common.glsl (u_light, u_light_dir, u_cos_outer,
  // u_cos_inner, u_light_color, u_eye).
  void set_light_uniforms(const gl::Program& program) const;

  // The G-buffer read back as world positions and normals (row 0 at the top); cached.
  const SurfaceBuffer& surface();

  // A cleared R32UI counter image of the frame size, bound to image unit 0.
  void clear_and_bind_counts();
  // The counter image read back, row 0 at the TOP.
  std::vector<uint32_t> read_counts() const;

  // Set by a method whose mask is computed elsewhere (rt): replaces the resolve's mask, and
  // its visibility image the resolve's.
  std::optional<Mask> mask_override;
  std::optional<VisibilityImage> visibility_override;
  // Set by a method whose --viz picture is not the shaded image (izb's --viz samples): the
  // image the renderer returns instead (row 0 at the top, RGBA).
  std::optional<Image> image_override;
  // Set by methods with volumes: per-pixel volume fragments (row 0 at the top) for
  // --viz overdraw.
  std::vector<uint32_t> overdraw_counts;
  // Set by methods with volumes for --viz volumes: draws the volumes (positions only) with
  // whatever program and state are bound.
  std::function<void()> draw_volumes;

  bool resolved() const { return resolved_; }

  // The lean frame (Method::reads_surface false): the G-buffer pass drew depth and stencil
  // alone, so resolve() shades the scene's fragments at the visible depth instead of reading
  // the surface targets in a full-screen pass.
  bool forward = false;
  // Forward, the shading draws the scene with the nearer-or-equal test and writes depth itself:
  // one pass, and the same surface wins each pixel (the last drawn of those nearest). Where the
  // method counts volumes against that depth (Method::counts_volumes), the frame is shaded lit
  // first, in the G-buffer pass (shade_lit_first), and resolve() shades only the pixels in
  // shadow again: the shading pass after the volumes is a full-screen one of the stencil.
  bool lit_first = false;
  // False in a frame that nobody reads back (Renderer::draw): the shading writes the image
  // alone, not the mask and visibility targets.
  bool write_mask = true;

 private:
  // resolve()'s program for `inputs`, its uniforms set; `extra`: more defines.
  geom::Result<const gl::Program*> shading_program(const ResolveInputs& inputs,
                                                   std::vector<std::string> extra = {});
  // resolve()'s work: in a frame that shades in resolve(), and in one shaded lit first.
  geom::Status shade(const ResolveInputs& inputs);
  geom::Status shade_shadowed(const ResolveInputs& inputs);
  // Binds the output framebuffer `fbo` (the image, mask and visibility, then `extra` more
  // targets) for a pass that draws `program`: the frame's viewport, the draw buffers (without
  // the mask and visibility where nobody reads them) and the sRGB encoding of the image.
  void bind_output(GLuint fbo, int extra, const gl::Program& program) const;
  // What a forward frame's fragments leave as background: cleared, `extra` targets to 0.
  void clear_output(GLuint fbo, int extra) const;

  std::optional<SurfaceBuffer> surface_;
  bool resolved_ = false;
};

}  // namespace shadow
