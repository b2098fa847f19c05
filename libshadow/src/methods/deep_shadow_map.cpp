// SPDX-License-Identifier: GPL-3.0-or-later
// `dsm`: deep shadow maps.
// Based on: T. Lokovic and E. Veach, "Deep shadow maps", SIGGRAPH 2000; the survey in
// ../shared/papers/shadow-map-survey.txt, §4. Each texel of the light's view (each cube face
// for a point light) stores a visibility function, the light's transmittance against depth,
// for casters that let light through (glTF BLEND and MASK materials, rt's surface_opacity):
// the average of dsm_samples^2 samples' step functions, compressed within dsm_error by the
// paper's greedy piecewise-linear algorithm (deep/visibility_function.hpp). The samples are
// Embree rays from the light through the texel (deep/deep_map.hpp: every surface a ray passes,
// as rt's shadow rays see them); the map is built on the CPU once per light view and kept
// across frames. The compressed functions go to the GPU as two SSBOs (per texel an offset and
// a count, then (depth, transmittance) pairs), and the shading pass evaluates them at each
// pixel's depth, bilinearly filtered over the four nearest texels (deep_lookup.glsl).
#include <algorithm>
#include <chrono>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deep/deep_map.hpp"
#include "frame_context.hpp"
#include "light_view.hpp"
#include "shadow/method.hpp"
#include "shadow/ray_traced.hpp"

namespace shadow {
namespace {

// The lookup's depth bias in texel widths: a constant, and per unit tangent of the angle
// between the surface normal and the light (a texel's samples spread over its surface's
// depths, and the bilinear filter reaches a texel further). Measured on the sample scenes'
// close views at 160x120 (dsm 256, 4x4 samples), pixels differing from rt: 0.5 and 0.5 gave
// 227 / 110 / 69 / 591 / 25 (corridor spot, cage spot, robots and cubes directional, knot
// point); 1 and 1.5 detached contact shadows (435 / 234 / 218 / 940), 0.25 and 0.25 let acne
// in on the foliage scene's floor (RMS 0.029 against 0.022), no slope term much more.
constexpr float kBiasTexels = 0.5f;
constexpr float kSlopeTexels = 0.5f;

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

class DeepShadowMap final : public Method {
 public:
  explicit DeepShadowMap(const MethodOptions& options) : options_(options) {}

  geom::Status prepare(const GpuScene& scene) override {
    try {
      tracer_.emplace(scene.blocker_scene);
    } catch (const std::exception& e) {
      return geom::Error{.code = geom::ErrorCode::kUnsupported, .message = e.what()};
    }
    return {};
  }

  // The lookup needs only the visible point and its normal: the lean, forward-shaded frame.
  bool reads_surface() const override { return false; }

  geom::Status render(FrameContext& ctx, Stats& stats) override {
    const LightViews views =
        light_views(ctx.frame.light, ctx.scene.bounds, ctx.scene.blocker_bounds);
    const bool build = map_.faces.empty() || views.clip_from_world != views_;
    if (build) {
      const auto start = std::chrono::steady_clock::now();
      map_ = deep::build_deep_map(*tracer_, views,
                                  {.size = options_.dsm_size,
                                   .samples = options_.dsm_samples,
                                   .error = options_.dsm_error});
      build_ms_ = ms_since(start);
      stats.cpu_ms.emplace_back("dsm_build", build_ms_);
      if (geom::Status uploaded = upload(); !uploaded) {
        map_ = {};
        return uploaded;
      }
      views_ = views.clip_from_world;
    }
    const auto start = std::chrono::steady_clock::now();
    geom::Status resolved = ctx.resolve(
        {.visibility = Visibility::kDeep, .bind_extra = [this](const gl::Program& p) { bind(p); }});
    if (!resolved) return resolved;
    // The lookup is the shading pass; a frame read back (render) may wait for it.
    if (ctx.write_mask) {
      glFinish();
      stats.extra.emplace_back("dsm_lookup_ms", ms_since(start));
    }
    add_stats(build, stats);
    return {};
  }

 private:
  // Errors: a buffer larger than the driver's largest shader storage block (llvmpipe's is
  // 128 MiB: the foliage scene's spot light at the defaults needs 80).
  geom::Status upload() {
    GLint64 limit = 0;
    glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &limit);
    const size_t largest = std::max(map_.texels.size() * sizeof(glm::uvec2),
                                    map_.vertices.size() * sizeof(deep::Vertex));
    if (limit > 0 && largest > static_cast<size_t>(limit)) {
      return geom::Error{
          .code = geom::ErrorCode::kUnsupported,
          .message = "the deep shadow map needs a buffer of " + std::to_string(largest >> 20) +
                     " MiB, more than this driver's " + std::to_string(limit >> 20) +
                     " MiB shader storage blocks: lower --dsm-size or raise --dsm-error"};
    }
    texels_ = gl::make_buffer(map_.texels.data(), map_.texels.size() * sizeof(glm::uvec2));
    vertices_ = gl::make_buffer(map_.vertices.data(), map_.vertices.size() * sizeof(deep::Vertex));
    return {};
  }

  void bind(const gl::Program& program) const {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, texels_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, vertices_.id());
    for (size_t f = 0; f < map_.faces.size(); ++f) {
      const deep::Face& face = map_.faces[f];
      const std::string i = "[" + std::to_string(f) + "]";
      gl::set_uniform(program, ("u_deep_clip_from_world" + i).c_str(),
                      glm::mat4(face.clip_from_world));
      gl::set_uniform(program, ("u_deep_plane" + i).c_str(), glm::vec4(face.depth_plane));
      gl::set_uniform(program, ("u_deep_texel" + i).c_str(), static_cast<float>(face.texel_scale));
    }
    gl::set_uniform(program, "u_deep_size", map_.size);
    gl::set_uniform(program, "u_deep_cube", map_.faces.size() == 6 ? 1 : 0);
    gl::set_uniform(program, "u_deep_perspective", map_.perspective ? 1 : 0);
    gl::set_uniform(program, "u_deep_bias_texels", kBiasTexels);
    gl::set_uniform(program, "u_deep_slope_texels", kSlopeTexels);
  }

  void add_stats(bool built, Stats& stats) const {
    const double functions = static_cast<double>(map_.functions);
    auto add = [&stats](const char* key, double value) { stats.extra.emplace_back(key, value); };
    add("dsm_size", map_.size);
    add("dsm_samples", static_cast<double>(map_.samples) * map_.samples);
    add("dsm_error", options_.dsm_error);
    add("dsm_faces", static_cast<double>(map_.faces.size()));
    add("dsm_functions", functions);
    add("dsm_vertices", static_cast<double>(map_.vertices.size()));
    add("dsm_vertices_mean",
        functions > 0 ? static_cast<double>(map_.vertices.size()) / functions : 0.0);
    add("dsm_vertices_max", map_.max_vertices);
    add("dsm_memory_bytes", static_cast<double>(map_.memory_bytes()));
    add("dsm_uncompressed_bytes", static_cast<double>(map_.uncompressed_bytes()));
    add("dsm_memory_ratio", map_.uncompressed_bytes() > 0
                                ? static_cast<double>(map_.memory_bytes()) /
                                      static_cast<double>(map_.uncompressed_bytes())
                                : 0.0);
    add("dsm_build_ms", build_ms_);  // of the map in use, whichever frame built it
    add("dsm_built", built ? 1.0 : 0.0);
  }

  MethodOptions options_;
  std::optional<LayerTracer> tracer_;
  deep::DeepMap map_;
  std::vector<glm::dmat4> views_;  // the light views map_ was built for
  double build_ms_ = 0.0;
  gl::Buffer texels_;
  gl::Buffer vertices_;
};

}  // namespace

std::unique_ptr<Method> make_deep_shadow_map(const MethodOptions& options) {
  return std::make_unique<DeepShadowMap>(options);
}

}  // namespace shadow
