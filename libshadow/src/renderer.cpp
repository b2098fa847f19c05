// SPDX-License-Identifier: GPL-3.0-or-later
// The frame loop every method shares: G-buffer, the method's visibility passes, the shading
// resolve, read-back. Methods live in methods/, one file each; this file knows none of them.
#include "shadow/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include <glm/geometric.hpp>

#include "eye_depth.hpp"
#include "frame_context.hpp"
#include "gpu_scene.hpp"

namespace shadow {

// ---- PassTimer ----

PassTimer::PassTimer() {
  const std::string name = gl::renderer_name();
  software_ = name.find("llvmpipe") != std::string::npos ||
              name.find("softpipe") != std::string::npos ||
              name.find("swrast") != std::string::npos;
}

void PassTimer::begin(const std::string& name) {
  if (software_) {
    glFinish();
    wall_.emplace_back(name, std::chrono::steady_clock::now());
    return;
  }
  if (!primed_) {
    // llvmpipe answered the first GL_TIME_ELAPSED query of a context with a clock value
    // (measured: 2.9e6 ms for a 160x120 pass); one empty query absorbs that kind of bug.
    gl::Query prime = gl::Query::create(GL_TIME_ELAPSED);
    glBeginQuery(GL_TIME_ELAPSED, prime.id());
    glEndQuery(GL_TIME_ELAPSED);
    GLuint64 ignored = 0;
    glGetQueryObjectui64v(prime.id(), GL_QUERY_RESULT, &ignored);
    primed_ = true;
  }
  queries_.emplace_back(name, gl::Query::create(GL_TIME_ELAPSED));
  glBeginQuery(GL_TIME_ELAPSED, queries_.back().second.id());
}

void PassTimer::end() {
  if (software_) {
    glFinish();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                                wall_.back().second)
                          .count();
    wall_ms_.emplace_back(wall_.back().first, ms);
    return;
  }
  glEndQuery(GL_TIME_ELAPSED);
}

std::vector<std::pair<std::string, double>> PassTimer::collect() {
  std::vector<std::pair<std::string, double>> out;
  auto add = [&](const std::string& name, double ms) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& p) { return p.first == name; });
    if (it == out.end()) {
      out.emplace_back(name, ms);
    } else {
      it->second += ms;
    }
  };
  for (const auto& [name, ms] : wall_ms_) add(name, ms);
  wall_.clear();
  wall_ms_.clear();
  for (auto& [name, query] : queries_) {
    GLuint64 ns = 0;
    glGetQueryObjectui64v(query.id(), GL_QUERY_RESULT, &ns);
    add(name, static_cast<double>(ns) * 1e-6);
  }
  queries_.clear();
  return out;
}

// ---- ProgramCache ----

geom::Result<const gl::Program*> ProgramCache::get(std::initializer_list<gl::Stage> stages,
                                                   const std::vector<std::string>& defines) {
  std::string key;
  for (const gl::Stage& stage : stages) key += std::string(stage.file) + "+";
  for (const std::string& d : defines) key += "|" + d;
  auto it = programs_.find(key);
  if (it != programs_.end()) return &it->second;
  geom::Result<gl::Program> program = gl::build_program(stages, defines);
  if (!program) return program.error();
  auto [inserted, ok] = programs_.emplace(key, std::move(program.value()));
  return &inserted->second;
}

// ---- FrameTargets ----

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
  t.color = gl::make_texture_2d(GL_RGBA8, width, height);
  t.mask = gl::make_texture_2d(GL_R8, width, height);
  t.empty = gl::VertexArray::create();
  t.output = gl::Framebuffer::create();
  const GLuint o = t.output.id();
  glNamedFramebufferTexture(o, GL_COLOR_ATTACHMENT0, t.color.id(), 0);
  glNamedFramebufferTexture(o, GL_COLOR_ATTACHMENT1, t.mask.id(), 0);
  glNamedFramebufferRenderbuffer(o, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                 t.depth_stencil.id());
  const GLenum o_buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glNamedFramebufferDrawBuffers(o, 2, o_buffers);
  for (GLuint fbo : {g, o}) {
    if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      return geom::Error{.code = geom::ErrorCode::kUnsupported,
                         .message = "the driver rejects the renderer's framebuffer formats"};
    }
  }
  return t;
}

// ---- FrameContext ----

FrameContext::FrameContext(const GpuScene& scene_in, const Frame& frame_in,
                           const MethodOptions& options_in, FrameTargets& targets_in,
                           PassTimer& timer_in, ProgramCache& programs_in)
    : scene(scene_in),
      frame(frame_in),
      options(options_in),
      targets(targets_in),
      timer(timer_in),
      programs(programs_in) {
  clip_from_world = glm::mat4(shadow::clip_from_world(frame));
  light_world = light_homogeneous(frame.light);
  eye = glm::vec3(frame.camera.world_from_camera[3]);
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

geom::Status FrameContext::resolve(const ResolveInputs& inputs) {
  SHADOWKIT_ASSERT(!resolved_);
  resolved_ = true;
  std::vector<std::string> defines;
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
  }
  if (inputs.pcf) defines.push_back("PCF");
  auto program = programs.get(
      {{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "resolve.frag"}}, defines);
  if (!program) return program.error();
  const gl::Program& p = **program;
  set_light_uniforms(p);
  gl::set_uniform(p, "u_bias", inputs.depth_bias);
  gl::set_uniform(p, "u_shadow_from_world", inputs.shadow_from_world);
  gl::set_uniform(p, "u_cube_near", inputs.cube_near);
  gl::set_uniform(p, "u_cube_far", inputs.cube_far);
  glBindTextureUnit(0, targets.position.id());
  glBindTextureUnit(1, targets.normal.id());
  glBindTextureUnit(2, targets.albedo.id());
  if (inputs.texture != 0) glBindTextureUnit(3, inputs.texture);

  timer.begin("shade");
  glBindFramebuffer(GL_FRAMEBUFFER, targets.output.id());
  glViewport(0, 0, targets.width, targets.height);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glDisable(GL_CULL_FACE);
  glUseProgram(p.id());
  glBindVertexArray(targets.empty.id());
  if (inputs.visibility == Visibility::kStencil) {
    // The shading rows of the stencil methods' pass tables: stencil 0 lit, else shadowed.
    glEnable(GL_STENCIL_TEST);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glStencilFunc(GL_EQUAL, 0, inputs.stencil_mask);
    gl::set_uniform(p, "u_shadowed", 0.0f);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glStencilFunc(GL_NOTEQUAL, 0, inputs.stencil_mask);
    gl::set_uniform(p, "u_shadowed", 1.0f);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDisable(GL_STENCIL_TEST);
  } else {
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  timer.end();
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

// ---- Renderer ----

struct Renderer::State {
  GpuScene scene;
  ProgramCache programs;
  PassTimer timer;
  std::optional<FrameTargets> targets;
  std::map<std::string, std::unique_ptr<Method>> methods;
  std::vector<std::string> warnings;
};

namespace {

// Downloads a texture of the frame into rows top-first.
std::vector<uint8_t> read_rows(GLuint texture, GLenum format, int channels, int w, int h) {
  std::vector<uint8_t> raw(static_cast<size_t>(w) * h * channels), out(raw.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(texture, 0, format, GL_UNSIGNED_BYTE, static_cast<GLsizei>(raw.size()),
                    raw.data());
  const size_t row = static_cast<size_t>(w) * channels;
  for (int y = 0; y < h; ++y) {
    std::copy_n(raw.begin() + static_cast<ptrdiff_t>((h - 1 - y) * row), row,
                out.begin() + static_cast<ptrdiff_t>(y * row));
  }
  return out;
}

// Overdraw heat map: black (0) through blue, red, yellow to white (>= the 99th percentile).
void paint_heat_map(const std::vector<uint32_t>& counts, Image& image) {
  std::vector<uint32_t> sorted;
  for (uint32_t c : counts) {
    if (c > 0) sorted.push_back(c);
  }
  uint32_t top = 1;
  if (!sorted.empty()) {
    auto nth = sorted.begin() + static_cast<ptrdiff_t>(sorted.size() * 99 / 100);
    std::nth_element(sorted.begin(), nth, sorted.end());
    top = std::max<uint32_t>(*nth, 1);
  }
  for (size_t i = 0; i < counts.size(); ++i) {
    const float t = std::min(1.0f, static_cast<float>(counts[i]) / static_cast<float>(top));
    const float r = std::clamp(3.0f * t - 0.5f, 0.0f, 1.0f);
    const float g = std::clamp(3.0f * t - 1.5f, 0.0f, 1.0f);
    const float b = counts[i] == 0
                        ? 0.0f
                        : std::clamp(1.0f - std::abs(3.0f * t - 0.7f), 0.25f, 1.0f) *
                              (t < 0.66f ? 1.0f : std::clamp(3.0f * t - 2.0f, 0.0f, 1.0f));
    uint8_t* px = &image.pixels[4 * i];
    // Keep a dim image of the scene under the heat so the volumes can be placed.
    auto mix = [&](uint8_t base, float heat) {
      return static_cast<uint8_t>(std::clamp(0.25f * base + 255.0f * heat, 0.0f, 255.0f));
    };
    px[0] = mix(px[0], r);
    px[1] = mix(px[1], g);
    px[2] = mix(px[2], b);
  }
}

}  // namespace

Renderer::Renderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

namespace {

geom::Result<std::unique_ptr<Renderer::State>> make_state(
    const Context& context, const geom::Scene& scene, Casters casters,
    std::span<const geom::MeshVerdict> verdicts) {
  context.make_current();
  geom::Result<GpuScene> gpu = GpuScene::create(scene, casters, verdicts);
  if (!gpu) return gpu.error();
  auto state = std::make_unique<Renderer::State>();
  state->scene = std::move(gpu.value());
  state->warnings = state->scene.warnings;
  return state;
}

}  // namespace

geom::Result<Renderer> Renderer::create(const Context& context, const geom::Scene& scene,
                                        Casters casters) {
  auto state = make_state(context, scene, casters, {});
  if (!state) return state.error();
  return Renderer(std::move(state.value()));
}

geom::Result<Renderer> Renderer::create(const Context& context, const geom::PreparedScene& prepared,
                                        Casters casters) {
  std::vector<geom::MeshVerdict> verdicts;
  for (const geom::PreparedMesh& pm : prepared.meshes) verdicts.push_back(pm.verdict);
  auto state = make_state(context, prepared.scene, casters, verdicts);
  if (!state) return state.error();
  return Renderer(std::move(state.value()));
}

const std::vector<std::string>& Renderer::warnings() const {
  return state_->warnings;
}
size_t Renderer::blocker_count() const {
  return state_->scene.blockers.size();
}
const std::vector<CasterPath>& Renderer::caster_paths() const {
  return state_->scene.caster_paths;
}

geom::Result<RenderResult> Renderer::render(const Frame& frame, const RenderOptions& options) {
  const MethodEntry* entry = find_method(options.method);
  if (entry == nullptr) {
    return geom::Error{
        .code = geom::ErrorCode::kUsage,
        .message = "unknown method '" + options.method + "' (methods: " + method_names() + ")"};
  }
  State& s = *state_;
  // Options shape a method at creation (shadow-map size, PCF, ...), so they are in the key.
  const MethodOptions& mo = options.method_options;
  const std::string key = options.method + "/" + creation_key(mo);
  auto it = s.methods.find(key);
  if (it == s.methods.end()) {
    std::unique_ptr<Method> method = entry->create(mo);
    geom::Status prepared = method->prepare(s.scene);
    if (!prepared) return prepared.error();
    it = s.methods.emplace(key, std::move(method)).first;
  }
  if (!s.targets || s.targets->width != frame.width || s.targets->height != frame.height) {
    geom::Result<FrameTargets> targets = FrameTargets::create(frame.width, frame.height);
    if (!targets) return targets.error();
    s.targets = std::move(targets.value());
  }
  FrameContext ctx(s.scene, frame, mo, *s.targets, s.timer, s.programs);
  // Every pass of the frame sees the eye's reversed depth, but for the light's depth maps.
  const eye_depth::ClipDepthScope eye_view = eye_depth::eye_view();

  // The G-buffer pass: primary visibility for every method (and the depth the stencil
  // passes test against). Stencil cleared to 0.
  auto gbuffer =
      s.programs.get({{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "gbuffer.frag"}});
  if (!gbuffer) return gbuffer.error();
  s.timer.begin("gbuffer");
  glBindFramebuffer(GL_FRAMEBUFFER, s.targets->gbuffer.id());
  glViewport(0, 0, frame.width, frame.height);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glStencilMask(0xFF);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClearDepth(eye_depth::kClear);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(eye_depth::kNearer);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glUseProgram((*gbuffer)->id());
  gl::set_uniform(**gbuffer, "u_clip_from_world", ctx.clip_from_world);
  gl::set_uniform(**gbuffer, "u_eye", ctx.eye);
  s.scene.draw_all();
  s.timer.end();

  Stats stats;
  stats.method = entry->name;
  stats.width = frame.width;
  stats.height = frame.height;
  stats.casters = s.scene.caster_paths;
  geom::Status rendered = it->second->render(ctx, stats);
  if (!rendered) {
    s.timer.collect();
    return rendered.error();
  }
  if (!ctx.resolved()) {
    geom::Status shaded = ctx.resolve({});
    if (!shaded) return shaded.error();
  }

  // --viz volumes: the method's volumes blended over the image, hidden by the scene.
  if (mo.viz == Viz::kVolumes && ctx.draw_volumes) {
    auto overlay = s.programs.get(
        {{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "volume_overlay.frag"}});
    if (!overlay) return overlay.error();
    glBindFramebuffer(GL_FRAMEBUFFER, s.targets->output.id());
    const GLenum color_only[] = {GL_COLOR_ATTACHMENT0, GL_NONE};
    glNamedFramebufferDrawBuffers(s.targets->output.id(), 2, color_only);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(eye_depth::kNearer);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram((*overlay)->id());
    gl::set_uniform(**overlay, "u_clip_from_world", ctx.clip_from_world);
    gl::set_uniform(**overlay, "u_color", glm::vec4(1.0f, 0.85f, 0.2f, 0.12f));
    ctx.draw_volumes();
    glDisable(GL_BLEND);
    const GLenum both[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(s.targets->output.id(), 2, both);
  }

  RenderResult result;
  result.image.width = result.mask.width = frame.width;
  result.image.height = result.mask.height = frame.height;
  result.image.channels = 4;
  if (ctx.image_override) {
    result.image = std::move(*ctx.image_override);
  } else {
    result.image.pixels = read_rows(s.targets->color.id(), GL_RGBA, 4, frame.width, frame.height);
  }
  if (ctx.mask_override) {
    result.mask = std::move(*ctx.mask_override);
  } else {
    result.mask.pixels = read_rows(s.targets->mask.id(), GL_RED, 1, frame.width, frame.height);
  }
  if (mo.viz == Viz::kOverdraw && !ctx.overdraw_counts.empty()) {
    paint_heat_map(ctx.overdraw_counts, result.image);
  }
  if (options.keep_surface) result.surface = ctx.surface();
  stats.gpu_ms = s.timer.collect();
  stats.counts = count_mask(result.mask);
  result.stats = std::move(stats);
  return result;
}

MaskCounts count_mask(const Mask& mask) {
  MaskCounts counts;
  for (uint8_t v : mask.pixels) {
    switch (v) {
      case kMaskBackground:
        ++counts.background;
        break;
      case kMaskFacingAway:
        ++counts.facing_away;
        break;
      case kMaskShadowed:
        ++counts.shadowed;
        break;
      default:
        ++counts.lit;
        break;
    }
  }
  return counts;
}

}  // namespace shadow
