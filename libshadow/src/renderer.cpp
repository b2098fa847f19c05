// SPDX-License-Identifier: GPL-3.0-or-later
// The frame loop every method shares: G-buffer, the method's visibility passes, the shading
// resolve, read-back. Methods live in methods/, one file each; this file knows none of them.
#include "shadow/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <map>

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
  s.timer.begin(kGBuffer.name);
  glBindFramebuffer(GL_FRAMEBUFFER, s.targets->gbuffer.id());
  glViewport(0, 0, frame.width, frame.height);
  apply(kGBuffer);  // its write masks also let the clear reach every buffer
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClearDepth(eye_depth::kClear);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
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
    apply(kVolumeOverlay);
    glUseProgram((*overlay)->id());
    gl::set_uniform(**overlay, "u_clip_from_world", ctx.clip_from_world);
    gl::set_uniform(**overlay, "u_color", glm::vec4(1.0f, 0.85f, 0.2f, 0.12f));
    ctx.draw_volumes();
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
