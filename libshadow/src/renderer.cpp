// SPDX-License-Identifier: GPL-3.0-or-later
// The frame every method shares: G-buffer, the method's visibility passes, the shading
// resolve, then read-back (render) or nothing (draw, and the timed frame loop). Methods live
// in methods/, one file each; this file knows none of them.
#include "shadow/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "eye_depth.hpp"
#include "frame_context.hpp"
#include "gpu_scene.hpp"
#include "volumes/passes.hpp"

namespace shadow {

struct Renderer::State {
  GpuScene scene;
  gl::ProgramCache programs;
  gl::PassTimer timer;
  std::optional<FrameTargets> targets;
  std::map<std::string, std::unique_ptr<Method>> methods;
  std::vector<std::string> warnings;

  // The targets of the frame's size, the timer on or off as options.profile says, and the
  // method of options (created and prepared on first use; null for kNoShadows).
  geom::Result<Method*> prepare(const Frame& frame, const RenderOptions& options);
  // A frame's Stats before any pass: method name, size, the casters' paths.
  Stats frame_stats(const Frame& frame, const RenderOptions& options) const;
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

// The R16 visibility target read back as floats, rows top-first.
VisibilityImage read_visibility(GLuint texture, int w, int h) {
  std::vector<uint16_t> raw(static_cast<size_t>(w) * h);
  glPixelStorei(GL_PACK_ALIGNMENT, 2);
  glGetTextureImage(texture, 0, GL_RED, GL_UNSIGNED_SHORT,
                    static_cast<GLsizei>(raw.size() * sizeof(uint16_t)), raw.data());
  VisibilityImage out{.width = w, .height = h};
  out.values.resize(raw.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      out.values[static_cast<size_t>(y) * w + x] =
          static_cast<float>(raw[static_cast<size_t>(h - 1 - y) * w + x]) / 65535.0f;
    }
  }
  return out;
}

// --viz visibility: the visibility image in grey, the background as the shaded image has it.
Image visibility_picture(const VisibilityImage& visibility, const Mask& mask) {
  Image image{.width = visibility.width, .height = visibility.height, .channels = 4};
  image.pixels.resize(visibility.values.size() * 4);
  for (size_t i = 0; i < visibility.values.size(); ++i) {
    uint8_t* px = &image.pixels[4 * i];
    const auto grey =
        static_cast<uint8_t>(std::lround(std::clamp(visibility.values[i], 0.0f, 1.0f) * 255.0f));
    const bool background = mask.pixels[i] == kMaskBackground;
    px[0] = background ? 31 : grey;
    px[1] = background ? 33 : grey;
    px[2] = background ? 41 : grey;
    px[3] = 255;
  }
  return image;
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

geom::Result<std::unique_ptr<Renderer::State>> make_state(const Context& context,
                                                          const geom::PreparedScene& prepared,
                                                          Casters casters) {
  context.make_current();
  geom::Result<GpuScene> gpu = GpuScene::create(prepared, casters);
  if (!gpu) return gpu.error();
  auto state = std::make_unique<Renderer::State>();
  state->scene = std::move(gpu.value());
  state->warnings = state->scene.warnings;
  return state;
}

}  // namespace

geom::Result<Renderer> Renderer::create(const Context& context, const geom::Scene& scene,
                                        Casters casters) {
  geom::Result<geom::PreparedScene> prepared = geom::prepare(scene);
  if (!prepared) return prepared.error();
  return create(context, *prepared, casters);
}

geom::Result<Renderer> Renderer::create(const Context& context, const geom::PreparedScene& prepared,
                                        Casters casters) {
  std::optional<geom::PreparedScene> completed;
  if (prepared.meshes.size() != prepared.scene.meshes.size()) {
    completed = prepared;
    if (geom::Status s = geom::prepare_added_meshes(*completed, {.kd = prepared.kd}); !s) {
      return s.error();
    }
  }
  auto state = make_state(context, completed ? *completed : prepared, casters);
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

namespace {

geom::Error unknown_method(const std::string& name) {
  return geom::Error{.code = geom::ErrorCode::kUsage,
                     .message = "unknown method '" + name + "' (methods: " + method_names() +
                                ", or " + std::string(kNoShadows) + " for no shadows)"};
}

// The lean frame, shaded forward, for a method that reads no surface target (and no frame
// that returns the surface), and for the frame without shadows.
bool shades_forward(const Method* method, const RenderOptions& options) {
  return !options.keep_surface && (method == nullptr || !method->reads_surface());
}

// The frame's passes as the method needs them: forward or G-buffer shading, back faces
// culled or drawn.
void shape_frame(FrameContext& ctx, const Method* method, const RenderOptions& options) {
  ctx.forward = shades_forward(method, options);
  if (method != nullptr && method->counts_volumes()) ctx.seen_from.culls_back_faces = false;
  // The forward frame shades in one pass, its draws nearest first (GpuScene::nearest_first):
  // sm on cubes at 1024x768 took 9.0 ms so, 12.5 with a depth pass first. Where volumes are
  // counted against the eye's depth, that pass comes first and shades the frame lit.
  ctx.lit_first = ctx.forward && method != nullptr && method->counts_volumes();
}

// The G-buffer pass: primary visibility for every method (and the depth the stencil passes
// test against), stencil cleared to 0. A forward frame only clears here and shades in
// resolve(), but where it is shaded lit first (FrameContext::lit_first).
geom::Status draw_gbuffer(FrameContext& ctx) {
  const gl::Program* gbuffer = nullptr;
  if (!ctx.forward) {
    auto program =
        ctx.programs.get({{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "gbuffer.frag"}},
                         ctx.scene.surface_defines());
    if (!program) return program.error();
    gbuffer = *program;
  }
  ctx.timer.begin(kGBuffer.name);
  glBindFramebuffer(GL_FRAMEBUFFER, ctx.targets.gbuffer.id());
  glViewport(0, 0, ctx.width(), ctx.height());
  // Its write masks also let the clear reach every buffer it draws.
  apply(ctx.forward ? kForwardClear : kGBuffer);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClearDepth(eye_depth::kClear);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  geom::Status drawn;
  if (gbuffer != nullptr) {
    glUseProgram(gbuffer->id());
    gl::set_uniform(*gbuffer, "u_clip_from_world", ctx.clip_from_world);
    gl::set_uniform(*gbuffer, "u_eye", ctx.eye);
    ctx.scene.draw_all(ctx.seen_from);
  } else if (ctx.lit_first) {
    drawn = ctx.shade_lit_first();
  }
  ctx.timer.end();
  return drawn;
}

// --viz volumes: the method's volumes blended over the image, hidden by the scene.
geom::Status draw_volume_overlay(FrameContext& ctx) {
  auto overlay = ctx.programs.get(
      {{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "volume_overlay.frag"}});
  if (!overlay) return overlay.error();
  const GLuint output = ctx.targets.output.id();
  glBindFramebuffer(GL_FRAMEBUFFER, output);
  glNamedFramebufferDrawBuffers(output, 3, kOutputImageOnly);
  apply(kVolumeOverlay);
  glUseProgram((*overlay)->id());
  gl::set_uniform(**overlay, "u_clip_from_world", ctx.clip_from_world);
  gl::set_uniform(**overlay, "u_color", glm::vec4(1.0f, 0.85f, 0.2f, 0.12f));
  ctx.draw_volumes();
  glNamedFramebufferDrawBuffers(output, 3, kOutputAll);
  return {};
}

// Everything a frame draws on the GPU, from the G-buffer to the shaded image and mask in the
// output targets; `method` null for the frame without shadows.
geom::Status draw_frame(FrameContext& ctx, Method* method, Stats& stats) {
  // Every pass of the frame sees the eye's reversed depth, but for the light's depth maps.
  const eye_depth::ClipDepthScope eye_view = eye_depth::eye_view();
  if (geom::Status drawn = draw_gbuffer(ctx); !drawn) return drawn;
  if (method != nullptr) {
    if (geom::Status rendered = method->render(ctx, stats); !rendered) return rendered;
  }
  if (!ctx.resolved()) {
    if (geom::Status shaded = ctx.resolve({}); !shaded) return shaded;
  }
  if (ctx.options.viz == Viz::kVolumes && ctx.draw_volumes) return draw_volume_overlay(ctx);
  return {};
}

}  // namespace

geom::Result<Method*> Renderer::State::prepare(const Frame& frame, const RenderOptions& options) {
  if (!targets || targets->width != frame.width || targets->height != frame.height) {
    geom::Result<FrameTargets> made = FrameTargets::create(frame.width, frame.height);
    if (!made) return made.error();
    targets = std::move(made.value());
  }
  timer.set_enabled(options.profile);
  if (options.method == kNoShadows) return nullptr;
  const MethodEntry* entry = find_method(options.method);
  if (entry == nullptr) return unknown_method(options.method);
  // Options shape a method at creation (shadow-map size, PCF, ...), so they are in the key.
  const MethodOptions& mo = options.method_options;
  const std::string key = options.method + "/" + creation_key(mo);
  auto it = methods.find(key);
  if (it == methods.end()) {
    std::unique_ptr<Method> method = entry->create(mo);
    geom::Status prepared = method->prepare(scene);
    if (!prepared) return prepared.error();
    it = methods.emplace(key, std::move(method)).first;
  }
  return it->second.get();
}

Stats Renderer::State::frame_stats(const Frame& frame, const RenderOptions& options) const {
  Stats stats;
  const MethodEntry* entry = find_method(options.method);
  stats.method = entry != nullptr ? entry->name : std::string(kNoShadows);
  stats.width = frame.width;
  stats.height = frame.height;
  stats.casters = scene.caster_paths;
  return stats;
}

geom::Result<Stats> Renderer::draw(const Frame& frame, const RenderOptions& options) {
  State& s = *state_;
  geom::Result<Method*> method = s.prepare(frame, options);
  if (!method) return method.error();
  FrameContext ctx(s.scene, frame, options.method_options, *s.targets, s.timer, s.programs);
  shape_frame(ctx, *method, options);
  ctx.write_mask = false;
  Stats stats = s.frame_stats(frame, options);
  geom::Status drawn = draw_frame(ctx, *method, stats);
  stats.gpu_ms = s.timer.collect();
  if (!drawn) return drawn.error();
  return stats;
}

geom::Result<FrameTimes> Renderer::time_frames(const Frame& frame, RenderOptions options,
                                               const FrameLoop& loop) {
  options.profile = false;
  options.keep_surface = false;
  options.method_options.count_fragments = false;
  FrameTimes times;
  for (int i = 0; i < loop.warmup + loop.frames; ++i) {
    const auto start = std::chrono::steady_clock::now();
    geom::Result<Stats> drawn = draw(frame, options);
    if (!drawn) return drawn.error();
    glFinish();
    const auto end = std::chrono::steady_clock::now();
    if (i >= loop.warmup) {
      times.frame_ms.push_back(std::chrono::duration<double, std::milli>(end - start).count());
    }
  }
  return times;
}

geom::Result<RenderResult> Renderer::render(const Frame& frame, const RenderOptions& options) {
  State& s = *state_;
  geom::Result<Method*> method = s.prepare(frame, options);
  if (!method) return method.error();
  const MethodOptions& mo = options.method_options;
  FrameContext ctx(s.scene, frame, mo, *s.targets, s.timer, s.programs);
  shape_frame(ctx, *method, options);
  Stats stats = s.frame_stats(frame, options);
  geom::Status drawn = draw_frame(ctx, *method, stats);
  if (!drawn) {
    s.timer.collect();
    return drawn.error();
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
  if (ctx.visibility_override) {
    result.visibility = std::move(*ctx.visibility_override);
  } else {
    result.visibility = read_visibility(s.targets->visibility.id(), frame.width, frame.height);
  }
  if (mo.viz == Viz::kOverdraw && !ctx.overdraw_counts.empty()) {
    paint_heat_map(ctx.overdraw_counts, result.image);
  }
  if (mo.viz == Viz::kVisibility) result.image = visibility_picture(result.visibility, result.mask);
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
