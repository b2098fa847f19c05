// SPDX-License-Identifier: GPL-3.0-or-later
#include "frame_context.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "eye_depth.hpp"

namespace shadow {

geom::Result<FrameTargets> FrameTargets::create(int width, int height) {
  FrameTargets t;
  t.width = width;
  t.height = height;
  t.position = gl::make_texture_2d(GL_RGBA32F, width, height);
  t.normal = gl::make_texture_2d(GL_RGBA32F, width, height);
  t.albedo = gl::make_texture_2d(GL_RGBA8, width, height);
  t.depth_stencil = gl::Renderbuffer::create();
  glNamedRenderbufferStorage(t.depth_stencil.id(), eye_depth::kFormat, width, height);
  t.gbuffer = gl::Framebuffer::create();
  const GLuint g = t.gbuffer.id();
  glNamedFramebufferTexture(g, GL_COLOR_ATTACHMENT0, t.position.id(), 0);
  glNamedFramebufferTexture(g, GL_COLOR_ATTACHMENT1, t.normal.id(), 0);
  glNamedFramebufferTexture(g, GL_COLOR_ATTACHMENT2, t.albedo.id(), 0);
  glNamedFramebufferRenderbuffer(g, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                 t.depth_stencil.id());
  const GLenum g_buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glNamedFramebufferDrawBuffers(g, 3, g_buffers);
  // sRGB: the shading writes linear colour and the store encodes it (GL_FRAMEBUFFER_SRGB).
  t.color = gl::make_texture_2d(GL_SRGB8_ALPHA8, width, height);
  t.color_bytes = gl::make_texture_view(t.color, GL_RGBA8);
  t.mask = gl::make_texture_2d(GL_R8, width, height);
  t.visibility = gl::make_texture_2d(GL_R16, width, height);
  t.empty = gl::VertexArray::create();
  t.output = gl::Framebuffer::create();
  const GLuint o = t.output.id();
  glNamedFramebufferTexture(o, GL_COLOR_ATTACHMENT0, t.color.id(), 0);
  glNamedFramebufferTexture(o, GL_COLOR_ATTACHMENT1, t.mask.id(), 0);
  glNamedFramebufferTexture(o, GL_COLOR_ATTACHMENT2, t.visibility.id(), 0);
  glNamedFramebufferRenderbuffer(o, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                 t.depth_stencil.id());
  glNamedFramebufferDrawBuffers(o, 3, kOutputAll);
  t.lit_first = gl::Framebuffer::create();
  const GLuint l = t.lit_first.id();
  glNamedFramebufferTexture(l, GL_COLOR_ATTACHMENT0, t.color.id(), 0);
  glNamedFramebufferTexture(l, GL_COLOR_ATTACHMENT1, t.mask.id(), 0);
  glNamedFramebufferTexture(l, GL_COLOR_ATTACHMENT2, t.visibility.id(), 0);
  glNamedFramebufferTexture(l, GL_COLOR_ATTACHMENT3, t.albedo.id(), 0);
  glNamedFramebufferRenderbuffer(l, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                 t.depth_stencil.id());
  for (GLuint fbo : {g, o, l}) {
    if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      return geom::Error{.code = geom::ErrorCode::kUnsupported,
                         .message = "the driver rejects the renderer's framebuffer formats"};
    }
  }
  return t;
}

FrameContext::FrameContext(const GpuScene& scene_in, const Frame& frame_in,
                           const MethodOptions& options_in, FrameTargets& targets_in,
                           gl::PassTimer& timer_in, gl::ProgramCache& programs_in)
    : scene(scene_in),
      frame(frame_in),
      options(options_in),
      targets(targets_in),
      timer(timer_in),
      programs(programs_in) {
  clip_from_world = glm::mat4(shadow::clip_from_world(frame));
  light_world = light_homogeneous(frame.light);
  eye = glm::vec3(frame.camera.world_from_camera[3]);
  seen_from = {.position = glm::dvec3(frame.camera.world_from_camera[3]),
               .near_reach = near_plane_reach(frame),
               .sides = view_sides(shadow::clip_from_world(frame))};
}

void FrameContext::bind_gbuffer_for_stencil() const {
  glBindFramebuffer(GL_FRAMEBUFFER, targets.gbuffer.id());
  glViewport(0, 0, targets.width, targets.height);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
}

void FrameContext::set_light_uniforms(const gl::Program& program) const {
  const geom::Light& light = frame.light;
  gl::set_uniform(program, "u_light", glm::vec4(light_world));
  gl::set_uniform(program, "u_light_dir", glm::vec3(glm::normalize(light.direction)));
  const bool spot = light.kind == geom::LightKind::kSpot;
  gl::set_uniform(program, "u_cos_outer",
                  spot ? static_cast<float>(std::cos(light.outer_cone)) : -2.0f);
  gl::set_uniform(program, "u_cos_inner",
                  spot ? static_cast<float>(std::cos(light.inner_cone)) : -2.0f);
  gl::set_uniform(program, "u_light_color", glm::vec3(1.0f));
  gl::set_uniform(program, "u_eye", eye);
}

namespace {

// The image where no surface is: the resolve's u_background, the forward frame's clear. Linear
// colour, which the sRGB target stores as (31, 33, 41).
constexpr float kBackground[4] = {0.01370f, 0.01521f, 0.02217f, 1.0f};

}  // namespace

geom::Result<const gl::Program*> FrameContext::shading_program(const ResolveInputs& inputs,
                                                               std::vector<std::string> extra) {
  std::vector<std::string> defines = std::move(extra);
  switch (inputs.visibility) {
    case Visibility::kAllLit:
      break;
    case Visibility::kStencil:
      defines.push_back("SHADOW_STENCIL");
      break;
    case Visibility::kShadowMap2D:
      defines.push_back("SHADOW_MAP_2D");
      break;
    case Visibility::kShadowCube:
      defines.push_back("SHADOW_CUBE");
      break;
    case Visibility::kTexture:
      defines.push_back("SHADOW_TEXTURE");
      break;
    case Visibility::kDeep:
      defines.push_back("SHADOW_DEEP");
      break;
  }
  if (inputs.pcf) defines.push_back("PCF");
  if (forward) {
    for (std::string& define : scene.surface_defines()) defines.push_back(std::move(define));
  }
  auto program =
      forward
          ? programs.get({{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "forward.frag"}},
                         defines)
          : programs.get(
                {{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "resolve.frag"}},
                defines);
  if (!program) return program.error();
  const gl::Program& p = **program;
  set_light_uniforms(p);
  gl::set_uniform(p, "u_bias", inputs.depth_bias);
  gl::set_uniform(p, "u_shadow_from_world", inputs.shadow_from_world);
  gl::set_uniform(p, "u_cube_near", inputs.cube_near);
  gl::set_uniform(p, "u_cube_far", inputs.cube_far);
  if (forward) {
    gl::set_uniform(p, "u_clip_from_world", clip_from_world);
  } else {
    gl::set_uniform(p, "u_background",
                    glm::vec4(kBackground[0], kBackground[1], kBackground[2], kBackground[3]));
    glBindTextureUnit(0, targets.position.id());
    glBindTextureUnit(1, targets.normal.id());
    glBindTextureUnit(2, targets.albedo.id());
  }
  if (inputs.texture != 0) glBindTextureUnit(3, inputs.texture);
  if (inputs.bind_extra) {
    glUseProgram(p.id());
    inputs.bind_extra(p);
  }
  return &p;
}

void FrameContext::bind_output(GLuint fbo, int extra, const gl::Program& program) const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, targets.width, targets.height);
  // Encodes what reaches the sRGB colour target (clears too); the other targets are linear.
  glEnable(GL_FRAMEBUFFER_SRGB);
  glUseProgram(program.id());
  const GLenum* written = write_mask ? kOutputAll : kOutputImageOnly;
  std::vector<GLenum> buffers(written, written + 3);
  for (int k = 0; k < extra; ++k) buffers.push_back(GL_COLOR_ATTACHMENT3 + k);
  glNamedFramebufferDrawBuffers(fbo, static_cast<GLsizei>(buffers.size()), buffers.data());
}

void FrameContext::clear_output(GLuint fbo, int extra) const {
  apply(kShade);  // its colour writes let the clears through
  glClearNamedFramebufferfv(fbo, GL_COLOR, 0, kBackground);
  if (write_mask) {
    const float background_mask = static_cast<float>(kMaskBackground) / 255.0f;
    const float no_light = 0.0f;
    glClearNamedFramebufferfv(fbo, GL_COLOR, 1, &background_mask);
    glClearNamedFramebufferfv(fbo, GL_COLOR, 2, &no_light);
  }
  const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  for (int k = 0; k < extra; ++k) glClearNamedFramebufferfv(fbo, GL_COLOR, 3 + k, zero);
}

geom::Status FrameContext::resolve(const ResolveInputs& inputs) {
  SHADOWKIT_ASSERT(!resolved_);
  resolved_ = true;
  timer.begin(kShade.name);
  geom::Status shaded = lit_first ? shade_shadowed(inputs) : shade(inputs);
  timer.end();
  return shaded;
}

geom::Status FrameContext::shade(const ResolveInputs& inputs) {
  geom::Result<const gl::Program*> program = shading_program(inputs);
  if (!program) return program.error();
  const gl::Program& p = **program;
  const GLuint output = targets.output.id();
  bind_output(output, 0, p);
  if (forward) clear_output(output, 0);
  auto draw = [&] {
    if (forward) {
      scene.draw_all(seen_from);
    } else {
      glBindVertexArray(targets.empty.id());
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
  };
  if (inputs.visibility == Visibility::kStencil) {
    // The full-screen pass of a G-buffer frame, once per stencil class (a forward frame that
    // counts volumes is shaded lit first).
    SHADOWKIT_ASSERT(!forward);
    for (int shadowed = 0; shadowed < 2; ++shadowed) {
      apply(inputs.stencil_shade[shadowed]);
      gl::set_uniform(p, "u_shadowed", static_cast<float>(shadowed));
      draw();
    }
  } else {
    apply(forward ? nearest_depth(kShade) : kShade);
    draw();
  }
  glNamedFramebufferDrawBuffers(output, 3, kOutputAll);
  return {};
}

geom::Status FrameContext::shade_lit_first() {
  geom::Result<const gl::Program*> program = shading_program({}, {"LIT_FIRST"});
  if (!program) return program.error();
  const GLuint fbo = targets.lit_first.id();
  bind_output(fbo, 1, **program);
  clear_output(fbo, 1);
  apply(nearest_depth(kShade));
  scene.draw_all(seen_from);
  return {};
}

geom::Status FrameContext::shade_shadowed(const ResolveInputs& inputs) {
  if (inputs.visibility == Visibility::kAllLit) return {};      // as shaded
  SHADOWKIT_ASSERT(inputs.visibility == Visibility::kStencil);  // what counts volumes
  auto program = programs.get(
      {{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "lit_first_shadowed.frag"}});
  if (!program) return program.error();
  const GLuint output = targets.output.id();
  bind_output(output, 0, **program);
  apply(inputs.stencil_shade[1]);
  glBindTextureUnit(0, targets.albedo.id());
  glBindVertexArray(targets.empty.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glNamedFramebufferDrawBuffers(output, 3, kOutputAll);
  return {};
}

const SurfaceBuffer& FrameContext::surface() {
  if (surface_) return *surface_;
  const int w = targets.width, h = targets.height;
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<glm::vec4> position(n), normal(n);
  glGetTextureImage(targets.position.id(), 0, GL_RGBA, GL_FLOAT,
                    static_cast<GLsizei>(n * sizeof(glm::vec4)), position.data());
  glGetTextureImage(targets.normal.id(), 0, GL_RGBA, GL_FLOAT,
                    static_cast<GLsizei>(n * sizeof(glm::vec4)), normal.data());
  SurfaceBuffer s;
  s.width = w;
  s.height = h;
  s.covered.resize(n);
  s.position.resize(n);
  s.normal.resize(n);
  for (int y = 0; y < h; ++y) {
    const size_t src_row = static_cast<size_t>(h - 1 - y) * w;  // GL row 0 is the bottom
    for (int x = 0; x < w; ++x) {
      const size_t src = src_row + x, dst = static_cast<size_t>(y) * w + x;
      s.covered[dst] = position[src].w != 0.0f ? 1 : 0;
      s.position[dst] = glm::vec3(position[src]);
      s.normal[dst] = glm::vec3(normal[src]);
    }
  }
  surface_ = std::move(s);
  return *surface_;
}

void FrameContext::clear_and_bind_counts() {
  if (!targets.counts)
    targets.counts = gl::make_texture_2d(GL_R32UI, targets.width, targets.height);
  const GLuint zero = 0;
  glClearTexImage(targets.counts.id(), 0, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
  glBindImageTexture(0, targets.counts.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
}

std::vector<uint32_t> FrameContext::read_counts() const {
  glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
  const int w = targets.width, h = targets.height;
  std::vector<uint32_t> raw(static_cast<size_t>(w) * h), out(raw.size());
  glGetTextureImage(targets.counts.id(), 0, GL_RED_INTEGER, GL_UNSIGNED_INT,
                    static_cast<GLsizei>(raw.size() * sizeof(uint32_t)), raw.data());
  for (int y = 0; y < h; ++y) {
    std::copy_n(raw.begin() + static_cast<ptrdiff_t>(h - 1 - y) * w, w,
                out.begin() + static_cast<ptrdiff_t>(y) * w);
  }
  return out;
}

}  // namespace shadow
