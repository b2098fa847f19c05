// SPDX-License-Identifier: GPL-3.0-or-later
// `izb`: irregular z-buffer shadow maps, hard shadows sampled exactly where the eye needs them.
// Based on: G. S. Johnson, J. Lee, C. A. Burns, W. R. Mark, "The irregular Z-buffer: Hardware
// acceleration for irregular data structures", ACM TOG 24(4), 2005
// (../shared/papers/irregular-z-buffer-johnson-2005.txt): §4 and Figure 5 (eye-view points P
// projected into the light view as the shadow map's samples, shadowed iff Znear < Zp), §5
// and Figure 9 (logical grid hashed onto a physical grid of lists, mask of empty cells,
// conservative rasterization with edge tests per sample), Table 1 (the per-light-view
// statistics in Stats::light_views), Tables 3-4 (construction per point and rasterization
// per triangle-sample, as times), Figure 6 (--viz samples).
// The layout and the CPU back end are izb/grid.hpp/.cpp (its raster step reads a compacted
// copy of the lists, izb::CellRanges, and stops testing a sample once shadowed: the speed
// target of 2x rt's time at 1280x1024, scripts/bench-izb.sh); the GL back end is
// shaders/izb_{insert,raster,visibility}.comp on the same layout: GL 4.5 compute shaders give
// the atomic list heads and scattered writes the paper proposed as new hardware (§5.1).
// Light views come from light_view.hpp (one view; six cube faces for point lights); only
// blockers are rasterized, as in every method.
//
// Depth and self-shadowing: each sample's ray starts at its G-buffer point moved along the
// normal by rt's offset (1e-6 of the scene diagonal) and runs to the light; a blocker counts
// when the ray meets it strictly between origin and light (Znear < Zp along that ray, in
// float with the light or a plane beyond the scene as depth origin). The sample's own
// triangle then lies behind the origin by the offset, ~16 float ulps of the scene size at
// the least (more at grazing angles), so no window-depth bias is needed, and the masks match
// rt's rays up to ties at exactly shared edges.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "frame_context.hpp"
#include "gpu_scene.hpp"
#include "izb/grid.hpp"
#include "light_view.hpp"
#include "shadow/method.hpp"

namespace shadow {
namespace {

// The counters izb_common.glsl's Counters buffer holds per view.
constexpr int kCounterStride = 8;
// Eye-view tiles coloured alike in --viz samples (the paper's Figure 6 colours by tile).
constexpr int kVizTile = 32;
// ray_traced.cpp / reference.cpp: ray origins move along the normal by this much of the
// scene diagonal.
constexpr double kOffsetScale = 1e-6;

// llvmpipe ends an invocation's loops after 65,535 iterations in all, silently (gallivm's
// LP_MAX_TGSI_LOOP_ITERATIONS, one count shared by every loop of a shader): with one
// invocation per triangle, corridor's floor and walls lost every cell past it (768x768, a
// directional light: 1.35% of the pixels lit where the CPU back end had them shadowed). So the
// GL raster step runs over jobs, a triangle in one view and a block of at most kJobSide^2 cells
// of its footprint, whose cells, edge tests and list visits stay far below that.
constexpr int kJobSide = 32;
constexpr GLuint kJobsPerDispatch = 64u * 65535u;  // the work-group count limit

struct RasterJob {  // izb_raster.comp's
  uint32_t triangle, view, x0, y0, x1, y1;
};

std::vector<RasterJob> raster_jobs(const izb::Light& light, int logical, int view_count,
                                   std::span<const glm::vec3> triangles) {
  std::vector<RasterJob> jobs;
  for (size_t t = 0; t < triangles.size() / 3; ++t) {
    for (int view = 0; view < view_count; ++view) {
      const izb::Footprint f = izb::footprint(light, view, logical, &triangles[3 * t]);
      if (f.vertex_count < 3 || f.flat || f.cells.x > f.cells.z || f.cells.y > f.cells.w) continue;
      for (int y = f.cells.y; y <= f.cells.w; y += kJobSide) {
        for (int x = f.cells.x; x <= f.cells.z; x += kJobSide) {
          jobs.push_back({static_cast<uint32_t>(t), static_cast<uint32_t>(view),
                          static_cast<uint32_t>(x), static_cast<uint32_t>(y),
                          static_cast<uint32_t>(std::min(x + kJobSide - 1, f.cells.z)),
                          static_cast<uint32_t>(std::min(y + kJobSide - 1, f.cells.w))});
        }
      }
    }
  }
  return jobs;
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

izb::Light make_light(const FrameContext& ctx, const LightViews& views) {
  const geom::Light& light = ctx.frame.light;
  izb::Light out;
  const bool directional = light.kind == geom::LightKind::kDirectional;
  const glm::dvec3 toward = -glm::normalize(light.direction);
  out.light =
      directional ? glm::vec4(glm::vec3(toward), 0.0f) : glm::vec4(glm::vec3(light.position), 1.0f);
  out.spot_direction = glm::vec3(glm::normalize(light.direction));
  out.cos_outer =
      light.kind == geom::LightKind::kSpot ? static_cast<float>(std::cos(light.outer_cone)) : -2.0f;
  const double diagonal = ctx.scene.bounds.diagonal();
  out.offset = static_cast<float>(kOffsetScale * diagonal);
  // Directional depths start on a plane beyond the scene, so every depth is positive.
  out.reference = static_cast<float>(glm::dot(ctx.scene.bounds.center(), toward) + diagonal);
  out.cube = views.cube;
  for (const glm::dmat4& m : views.clip_from_world) out.clip_from_world.emplace_back(m);
  // Blockers lie beyond light_view.hpp's near plane; 1% of it is nearer than any blocker point
  // a sample's ray in the view can meet, and keeps projected coordinates finite.
  out.clip_w_min = directional ? 0.0f : static_cast<float>(0.01 * views.znear);
  return out;
}

// Table 1 of the paper for one light view, plus the counts behind it.
std::vector<std::pair<std::string, double>> view_table(const izb::ViewStats& s,
                                                       const izb::GridSize& size,
                                                       const glm::ivec4& box) {
  const double samples = static_cast<double>(s.samples);
  auto per = [](uint64_t n, double d) { return d > 0.0 ? static_cast<double>(n) / d : 0.0; };
  return {
      {"samples", samples},
      // Framebuffer fragments before the Z test per sample: the triangles over a sample. The
      // CPU back end stops testing a sample once it is shadowed, so there it counts the
      // tests made (lower than GL's).
      {"depth_complexity", per(s.sample_tests, samples)},
      {"logical_grid", size.logical},
      {"physical_grid", size.physical},
      {"avg_list_length", per(s.samples, static_cast<double>(s.physical_cells_used))},
      {"stencil_width", box.x <= box.z ? box.z - box.x + 1 : 0},
      {"stencil_height", box.y <= box.w ? box.w - box.y + 1 : 0},
      {"logical_cells_used", static_cast<double>(s.logical_cells_used)},
      {"physical_cells_used", static_cast<double>(s.physical_cells_used)},
      {"grid_fragments", static_cast<double>(s.grid_fragments)},
      {"grid_fragments_masked", static_cast<double>(s.grid_fragments_masked)},
      {"list_visits", static_cast<double>(s.list_visits)},
      {"edge_tests", static_cast<double>(s.edge_tests)},
      {"sample_tests", static_cast<double>(s.sample_tests)},
      {"sample_tests_depth_pass", static_cast<double>(s.depth_pass)},
      // CPU back end: list elements not tested again, their sample already shadowed.
      {"shadowed_skips", static_cast<double>(s.shadowed_skips)},
      // CPU back end: masked cells not visited at all, every sample already shadowed.
      {"shadowed_cells", static_cast<double>(s.shadowed_cells)},
  };
}

// Figure 6: where the samples fall in each light view (a 3x2 atlas of cube faces), every
// sample one dot coloured by the eye-view tile of its pixel, brighter where dense.
Image density_picture(const izb::Grid& grid, int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = 4;
  image.pixels.assign(static_cast<size_t>(width) * height * 4, 0);
  for (size_t i = 0; i < image.pixels.size(); i += 4) {
    image.pixels[i] = 18, image.pixels[i + 1] = 20, image.pixels[i + 2] = 26,
    image.pixels[i + 3] = 255;
  }
  const int columns = grid.views == 6 ? 3 : 1, rows = grid.views == 6 ? 2 : 1;
  const int side = std::max(1, std::min(width / columns, height / rows));
  const int left = (width - side * columns) / 2, top = (height - side * rows) / 2;
  std::vector<uint32_t> count(static_cast<size_t>(width) * height, 0), last(count.size(), 0);
  const uint64_t per_view = grid.logical_cells();
  const int logical = grid.size.logical;
  for (size_t i = 0; i < grid.samples.size(); ++i) {
    const uint32_t cell = grid.samples[i].cell;
    if (cell == izb::kEmpty) continue;
    const int view = static_cast<int>(cell / per_view);
    const int in_view = static_cast<int>(cell % per_view);
    const int x = left + (view % columns) * side + (in_view % logical) * side / logical;
    const int y = top + (view / columns) * side + side - 1 - (in_view / logical) * side / logical;
    const size_t p = static_cast<size_t>(y) * width + x;
    ++count[p];
    last[p] = static_cast<uint32_t>(i);
  }
  for (size_t p = 0; p < count.size(); ++p) {
    if (count[p] == 0) continue;
    const glm::ivec2 pixel = grid.sample_pixel(last[p]);
    const uint32_t px = static_cast<uint32_t>(pixel.x / kVizTile),
                   py = static_cast<uint32_t>(pixel.y / kVizTile);
    const uint32_t hash = (px * 73856093u) ^ (py * 19349663u);
    const float gain = std::min(1.0f, 0.45f + 0.15f * static_cast<float>(count[p]));
    for (int c = 0; c < 3; ++c) {
      const float base = 90.0f + static_cast<float>((hash >> (8 * c)) & 0xFF) * (165.0f / 255.0f);
      image.pixels[4 * p + c] = static_cast<uint8_t>(base * gain);
    }
  }
  return image;
}

class IrregularZBuffer final : public Method {
 public:
  explicit IrregularZBuffer(const MethodOptions& options) : options_(options) {}

  geom::Status prepare(const GpuScene& scene) override {
    for (const geom::Mesh& mesh : scene.blocker_scene.meshes) {
      for (uint32_t index : mesh.indices) triangles_.emplace_back(mesh.positions[index]);
    }
    if (options_.izb_backend == IzbBackend::kGl && !triangles_.empty()) {
      std::vector<glm::vec4> padded;
      padded.reserve(triangles_.size());
      for (const glm::vec3& v : triangles_) padded.emplace_back(v, 1.0f);
      triangle_buffer_ = gl::make_buffer(padded.data(), padded.size() * sizeof(glm::vec4));
    }
    return {};
  }

  geom::Status render(FrameContext& ctx, Stats& stats) override {
    const LightViews views =
        light_views(ctx.frame.light, ctx.scene.bounds, ctx.scene.blocker_bounds);
    const izb::Light light = make_light(ctx, views);
    const izb::GridSize size = izb::choose_grid_size(ctx.width(), ctx.height(),
                                                     options_.izb_logical, options_.izb_physical);
    const int view_count = static_cast<int>(views.clip_from_world.size());
    ensure_texture(ctx.width(), ctx.height());
    Timings times;
    if (options_.izb_backend == IzbBackend::kGl) {
      geom::Status done = render_gl(ctx, light, size, view_count, times);
      if (!done) return done;
    } else {
      render_cpu(ctx, light, size, view_count, stats, times);
    }
    add_stats(size, times, stats);
    if (ctx.options.viz == Viz::kSamples) {  // per frame: not part of the method cache key
      if (options_.izb_backend == IzbBackend::kGl) read_samples();
      ctx.image_override = density_picture(grid_, ctx.width(), ctx.height());
    }
    return ctx.resolve({.visibility = Visibility::kTexture, .texture = visibility_.id()});
  }

 private:
  struct Timings {
    double construct_ms = 0.0;
    double raster_ms = 0.0;
  };

  void ensure_texture(int width, int height) {
    if (visibility_ && texture_width_ == width && texture_height_ == height) return;
    visibility_ = gl::make_texture_2d(GL_R8, width, height);
    texture_width_ = width;
    texture_height_ = height;
  }

  // The CPU back end: G-buffer read back in GL row order, then izb/grid.cpp's steps.
  void render_cpu(FrameContext& ctx, const izb::Light& light, const izb::GridSize& size,
                  int view_count, Stats& stats, Timings& times) {
    const int w = ctx.width(), h = ctx.height();
    const size_t n = static_cast<size_t>(w) * h;
    auto start = std::chrono::steady_clock::now();
    position_.resize(n);
    normal_.resize(n);
    glGetTextureImage(ctx.targets.position.id(), 0, GL_RGBA, GL_FLOAT,
                      static_cast<GLsizei>(n * sizeof(glm::vec4)), position_.data());
    glGetTextureImage(ctx.targets.normal.id(), 0, GL_RGBA, GL_FLOAT,
                      static_cast<GLsizei>(n * sizeof(glm::vec4)), normal_.data());
    stats.cpu_ms.emplace_back("izb_readback", ms_since(start));
    start = std::chrono::steady_clock::now();
    grid_.reset(w, h, size, view_count);
    stats.cpu_ms.emplace_back("izb_clear", ms_since(start));
    start = std::chrono::steady_clock::now();
    izb::construct(light, position_, normal_, grid_);
    times.construct_ms = ms_since(start);
    stats.cpu_ms.emplace_back("izb_construct", times.construct_ms);
    start = std::chrono::steady_clock::now();
    izb::build_ranges(light, grid_, ranges_);
    const double ranges_ms = ms_since(start);
    stats.cpu_ms.emplace_back("izb_ranges", ranges_ms);
    start = std::chrono::steady_clock::now();
    izb::rasterize(light, triangles_, grid_, ranges_);
    const double raster_ms = ms_since(start);
    stats.cpu_ms.emplace_back("izb_raster", raster_ms);
    times.raster_ms = ranges_ms + raster_ms;  // the compacted lists are part of step 3
    start = std::chrono::steady_clock::now();
    const std::vector<uint8_t> lit = izb::visibility(light, grid_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(visibility_.id(), 0, 0, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, lit.data());
    stats.cpu_ms.emplace_back("izb_visibility", ms_since(start));
    grid_.count_cells();
  }

  void ensure_buffer(gl::Buffer& buffer, size_t& capacity, size_t bytes) {
    if (buffer && capacity >= bytes) return;
    buffer = gl::make_buffer(nullptr, bytes);
    capacity = bytes;
  }

  void set_common_uniforms(const gl::Program& p, const izb::Light& light, const izb::GridSize& size,
                           int view_count, int w, int h) const {
    gl::set_uniform(p, "u_light", light.light);
    gl::set_uniform(p, "u_spot_dir", light.spot_direction);
    gl::set_uniform(p, "u_cos_outer", light.cos_outer);
    gl::set_uniform(p, "u_offset", light.offset);
    gl::set_uniform(p, "u_reference", light.reference);
    gl::set_uniform(p, "u_cube", light.cube ? 1 : 0);
    gl::set_uniform(p, "u_clip_w_min", light.clip_w_min);
    gl::set_uniform(p, "u_logical", size.logical);
    gl::set_uniform(p, "u_physical", size.physical);
    gl::set_uniform(p, "u_views", view_count);
    glProgramUniform2i(p.id(), glGetUniformLocation(p.id(), "u_size"), w, h);
    for (int v = 0; v < view_count; ++v) {
      const std::string name = "u_clip_from_world[" + std::to_string(v) + "]";
      gl::set_uniform(p, name.c_str(), light.clip_from_world[v]);
    }
  }

  // The GL back end: the same layout in shader storage buffers, filled by compute passes.
  geom::Status render_gl(FrameContext& ctx, const izb::Light& light, const izb::GridSize& size,
                         int view_count, Timings& times) {
    auto insert = ctx.programs.get({{GL_COMPUTE_SHADER, "izb_insert.comp"}});
    if (!insert) return insert.error();
    auto raster = ctx.programs.get({{GL_COMPUTE_SHADER, "izb_raster.comp"}});
    if (!raster) return raster.error();
    auto resolve = ctx.programs.get({{GL_COMPUTE_SHADER, "izb_visibility.comp"}});
    if (!resolve) return resolve.error();
    const int w = ctx.width(), h = ctx.height();
    grid_.reset(0, 0, size, view_count);  // the CPU copy holds only what is read back
    grid_.width = w;
    grid_.height = h;
    const size_t pixels = grid_.sample_count();  // padded to whole tiles
    const size_t head_count = static_cast<size_t>(view_count) * grid_.physical_cells();
    const size_t mask_words = (view_count * grid_.logical_cells() + 31) / 32;
    ensure_buffer(samples_, samples_bytes_, pixels * sizeof(izb::Sample));
    ensure_buffer(next_, next_bytes_, pixels * 4);
    ensure_buffer(znear_, znear_bytes_, pixels * 4);
    ensure_buffer(head_, head_bytes_, head_count * 4);
    ensure_buffer(mask_, mask_bytes_, mask_words * 4);
    ensure_buffer(bbox_, bbox_bytes_, izb::kMaxViews * 4 * 4);
    ensure_buffer(counters_, counters_bytes_, izb::kMaxViews * kCounterStride * 4);

    ctx.timer.begin("izb_clear");
    const uint32_t empty = izb::kEmpty, zero = 0;
    glClearNamedBufferSubData(head_.id(), GL_R32UI, 0, head_count * 4, GL_RED_INTEGER,
                              GL_UNSIGNED_INT, &empty);
    glClearNamedBufferSubData(mask_.id(), GL_R32UI, 0, mask_words * 4, GL_RED_INTEGER,
                              GL_UNSIGNED_INT, &zero);
    glClearNamedBufferData(counters_.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    std::vector<uint32_t> box_init;
    for (int v = 0; v < izb::kMaxViews; ++v) box_init.insert(box_init.end(), {empty, empty, 0, 0});
    glNamedBufferSubData(bbox_.id(), 0, box_init.size() * 4, box_init.data());
    ctx.timer.end();

    const GLuint buffers[] = {samples_.id(), next_.id(),  head_.id(),     mask_.id(),
                              bbox_.id(),    znear_.id(), counters_.id(), triangle_buffer_.id()};
    for (GLuint b = 0; b < 8; ++b) {
      if (buffers[b] != 0) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, b, buffers[b]);
    }
    const GLuint groups_x = static_cast<GLuint>((w + 7) / 8),
                 groups_y = static_cast<GLuint>((h + 7) / 8);

    auto start = std::chrono::steady_clock::now();
    ctx.timer.begin("izb_construct");
    set_common_uniforms(**insert, light, size, view_count, w, h);
    glBindTextureUnit(0, ctx.targets.position.id());
    glBindTextureUnit(1, ctx.targets.normal.id());
    glUseProgram((*insert)->id());
    glDispatchCompute(groups_x, groups_y, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    ctx.timer.end();
    glFinish();
    times.construct_ms = ms_since(start);

    start = std::chrono::steady_clock::now();
    ctx.timer.begin("izb_raster");
    const std::vector<RasterJob> jobs = raster_jobs(light, size.logical, view_count, triangles_);
    const auto job_count = static_cast<GLuint>(jobs.size());
    if (job_count > 0) {
      ensure_buffer(jobs_, jobs_bytes_, jobs.size() * sizeof(RasterJob));
      glNamedBufferSubData(jobs_.id(), 0, static_cast<GLsizeiptr>(jobs.size() * sizeof(RasterJob)),
                           jobs.data());
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 8, jobs_.id());
      set_common_uniforms(**raster, light, size, view_count, w, h);
      gl::set_uniform(**raster, "u_job_count", static_cast<int>(job_count));
      glUseProgram((*raster)->id());
      for (GLuint first = 0; first < job_count; first += kJobsPerDispatch) {
        gl::set_uniform(**raster, "u_first_job", static_cast<int>(first));
        glDispatchCompute((std::min(kJobsPerDispatch, job_count - first) + 63) / 64, 1, 1);
      }
      glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    }
    ctx.timer.end();
    glFinish();
    times.raster_ms = ms_since(start);

    ctx.timer.begin("izb_visibility");
    set_common_uniforms(**resolve, light, size, view_count, w, h);
    glBindImageTexture(0, visibility_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R8);
    glUseProgram((*resolve)->id());
    glDispatchCompute(groups_x, groups_y, 1);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    ctx.timer.end();
    read_stats(view_count, head_count, mask_words);
    return {};
  }

  // Untimed: counters, sample bounds, list heads and mask for Table 1.
  void read_stats(int view_count, size_t head_count, size_t mask_words) {
    std::vector<uint32_t> counters(izb::kMaxViews * kCounterStride), box(izb::kMaxViews * 4);
    glGetNamedBufferSubData(counters_.id(), 0, counters.size() * 4, counters.data());
    glGetNamedBufferSubData(bbox_.id(), 0, box.size() * 4, box.data());
    grid_.head.resize(head_count);
    grid_.mask.resize(mask_words);
    glGetNamedBufferSubData(head_.id(), 0, head_count * 4, grid_.head.data());
    glGetNamedBufferSubData(mask_.id(), 0, mask_words * 4, grid_.mask.data());
    for (int v = 0; v < view_count; ++v) {
      const uint32_t* c = &counters[v * kCounterStride];
      izb::ViewStats& s = grid_.stats[v];
      s.samples = c[0];
      s.grid_fragments = c[1];
      s.grid_fragments_masked = c[2];
      s.list_visits = c[3];
      s.edge_tests = c[4];
      s.sample_tests = c[5];
      s.depth_pass = c[6];
      const uint32_t* b = &box[v * 4];
      grid_.bbox[v] =
          b[0] == izb::kEmpty ? glm::ivec4(0, 0, -1, -1) : glm::ivec4(b[0], b[1], b[2], b[3]);
    }
    grid_.count_cells();
  }

  void read_samples() {
    grid_.samples.resize(grid_.sample_count());
    glGetNamedBufferSubData(samples_.id(), 0, grid_.samples.size() * sizeof(izb::Sample),
                            grid_.samples.data());
  }

  void add_stats(const izb::GridSize& size, const Timings& times, Stats& stats) const {
    uint64_t samples = 0, edge_tests = 0;
    for (int v = 0; v < grid_.views; ++v) {
      stats.light_views.push_back(view_table(grid_.stats[v], size, grid_.bbox[v]));
      samples += grid_.stats[v].samples;
      edge_tests += grid_.stats[v].edge_tests;
    }
    stats.extra.emplace_back("izb_gl_backend", options_.izb_backend == IzbBackend::kGl ? 1 : 0);
    stats.extra.emplace_back("izb_samples", static_cast<double>(samples));
    stats.extra.emplace_back("izb_triangles", static_cast<double>(triangles_.size() / 3));
    stats.extra.emplace_back("izb_logical_grid", size.logical);
    stats.extra.emplace_back("izb_physical_grid", size.physical);
    // Tables 3 and 4 of the paper, as times on this machine.
    stats.extra.emplace_back("izb_construct_ns_per_point",
                             samples > 0 ? times.construct_ms * 1e6 / samples : 0.0);
    stats.extra.emplace_back("izb_raster_ns_per_triangle_sample",
                             edge_tests > 0 ? times.raster_ms * 1e6 / edge_tests : 0.0);
  }

  MethodOptions options_;
  std::vector<glm::vec3> triangles_;  // blockers, 3 world-space vertices per triangle
  izb::Grid grid_;
  izb::CellRanges ranges_;  // the CPU raster's compacted lists, storage kept across frames
  std::vector<glm::vec4> position_, normal_;
  gl::Texture visibility_;
  int texture_width_ = 0, texture_height_ = 0;
  gl::Buffer triangle_buffer_, samples_, next_, znear_, head_, mask_, bbox_, counters_, jobs_;
  size_t samples_bytes_ = 0, next_bytes_ = 0, znear_bytes_ = 0, head_bytes_ = 0, mask_bytes_ = 0,
         bbox_bytes_ = 0, counters_bytes_ = 0, jobs_bytes_ = 0;
};

}  // namespace

std::unique_ptr<Method> make_irregular_zbuffer(const MethodOptions& options) {
  return std::make_unique<IrregularZBuffer>(options);
}

}  // namespace shadow
