// SPDX-License-Identifier: GPL-3.0-or-later
// `asm`: adaptive shadow maps.
// Based on: R. Fernando, S. Fernandez, K. Bala and D. P. Greenberg, "Adaptive shadow maps",
// SIGGRAPH 2001; the survey in ../shared/papers/shadow-map-survey.txt, §5.1. The light's
// image (each cube face for a point light) is a quadtree of fixed-size depth tiles
// (adaptive/tile_tree.hpp), refined where the eye needs it: a pixel asks for the next level
// of the tile it looks up when that tile's texels are larger than the pixel's footprint
// (adaptive/light_samples.hpp) and a shadow boundary runs through its texel neighbourhood
// or between it and a neighbouring pixel on its surface (only pixels facing the light ask);
// boundaries are also refined to asm_boundary_texels at least, the traditional map's
// resolution, so that detail finer than the eye's pixels is not coarser than sm's, and then
// deeper until the memory cap is full (the survey: "the detail level continues to rise until
// the memory limit is reached").
// Requests are served most-wanted first (the pixels asking: the paper's view-driven
// priority) into an LRU cache of at most --asm-memory MiB; each round renders one level
// deeper, so a frame refines until no pixel asks or the cap is full, or, with
// asm_refine_steps, progressively over the frames of a static view. Tiles are drawn by the
// shadow map's own depth pass (depth_map.hpp: the same casters, the same slope-scaled bias)
// through a crop of the light view, and read back: the tree is walked and the depths are
// compared on the CPU, as the paper's implementation walked its tree on the host, each
// sample offset along its normal by half a texel of the tile it looks up.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "adaptive/light_samples.hpp"
#include "adaptive/tile_tree.hpp"
#include "depth_map.hpp"
#include "eye_depth.hpp"
#include "frame_context.hpp"
#include "shadow/method.hpp"
#include "visibility_texture.hpp"

namespace shadow {
namespace {

using adaptive::kMaxLevel;
using adaptive::kTileSize;
using adaptive::LightSample;
using adaptive::Tile;
using adaptive::TileKey;

// Down to this many texels per side tiles are refined wherever pixels want them, boundary or
// not: a blocker thinner than a texel leaves no boundary to find, and the root's texels are
// wide (measured: the corridor's trusses under a point light were never found from the
// root; 512 texels per side find them).
constexpr double kSearchedTexels = 512.0;

// The scratch atlas that tiles are drawn into between read-backs: kScratchTiles^2 cells.
constexpr int kScratchTiles = 32;
constexpr int kScratchTexels = kScratchTiles * kTileSize;

// Two neighbouring pixels lie on one surface when the step between them leaves the first's
// tangent plane by at most this slope (about 27 degrees).
constexpr float kSameSurfaceSlope = 0.5f;

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// Clip space of one tile from clip space of its whole light view: the tile's square of NDC
// stretched over [-1, 1]^2, depth untouched, so tile depths equal the whole view's.
glm::dmat4 tile_from_view(const TileKey& key) {
  const double n = static_cast<double>(1 << key.level);
  const double cx = -1.0 + (2.0 * key.x + 1.0) / n;
  const double cy = -1.0 + (2.0 * key.y + 1.0) / n;
  return glm::translate(glm::dmat4(1.0), glm::dvec3(-n * cx, -n * cy, 0.0)) *
         glm::scale(glm::dmat4(1.0), glm::dvec3(n, n, 1.0));
}

// Where world bounds land in a light view's image [0,1]^2: (u min, v min, u max, v max), the
// whole image where a corner lies behind the light.
glm::dvec4 image_rect(const glm::dmat4& clip_from_world, const geom::Bounds& bounds) {
  glm::dvec4 rect(INFINITY, INFINITY, -INFINITY, -INFINITY);
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 p(corner & 1 ? bounds.max.x : bounds.min.x,
                       corner & 2 ? bounds.max.y : bounds.min.y,
                       corner & 4 ? bounds.max.z : bounds.min.z);
    const glm::dvec4 clip = clip_from_world * glm::dvec4(p, 1.0);
    if (!(clip.w > 0.0)) return {0.0, 0.0, 1.0, 1.0};
    const glm::dvec2 uv = glm::dvec2(clip) / clip.w * 0.5 + 0.5;
    rect = glm::dvec4(glm::min(glm::dvec2(rect), uv), glm::max(glm::dvec2(rect.z, rect.w), uv));
  }
  return rect;
}

// Where a sample looks the map up: the finest tile there and the sample offset along its
// normal by that tile's texel (LightSample::root_offset). When the offset point falls in a
// coarser tile, its texel sets the offset instead.
struct Probe {
  adaptive::Tile* tile = nullptr;
  double u = 0.0, v = 0.0, depth = 0.0;
  bool lit() const { return depth <= tile->depth_at(u, v); }
};

Probe probe(adaptive::TileTree& tree, const LightSample& s) {
  Probe out;
  int level = tree.finest(s.face, s.u, s.v)->key.level;
  for (int attempt = 0; attempt < 2; ++attempt) {
    out.u = std::clamp(s.u_at(level), 0.0, 1.0);
    out.v = std::clamp(s.v_at(level), 0.0, 1.0);
    out.depth = s.depth_at(level);
    out.tile = tree.finest(s.face, out.u, out.v);
    if (out.tile->key.level >= level) break;
    level = out.tile->key.level;
  }
  return out;
}

// What one frame's refinement did, for the stats.
struct Refinement {
  int rounds = 0;
  int tiles_rendered = 0;
  bool converged = false;  // no pixel asked for more
  bool capped = false;     // pixels asked, but the cap left no tile to give way
  double ms = 0.0;
  double draw_ms = 0.0;  // of ms: drawing and reading back tiles
};

// The frame's per-pixel result: visibility, and for --viz tiles the tile each pixel used.
struct Lookup {
  std::vector<uint8_t> lit;      // row 0 at the top; 1 lit (or no map), 0 shadowed
  std::vector<TileKey> tile_of;  // level -1 where no tile was looked up
};

class AdaptiveShadowMap final : public Method {
 public:
  explicit AdaptiveShadowMap(const MethodOptions& options) : options_(options) {}

  geom::Status prepare(const GpuScene&) override {
    scratch_ = gl::Texture::create(GL_TEXTURE_2D);
    glTextureStorage2D(scratch_.id(), 1, GL_DEPTH_COMPONENT32F, kScratchTexels, kScratchTexels);
    framebuffer_ = gl::Framebuffer::create();
    glNamedFramebufferTexture(framebuffer_.id(), GL_DEPTH_ATTACHMENT, scratch_.id(), 0);
    glNamedFramebufferDrawBuffer(framebuffer_.id(), GL_NONE);
    glNamedFramebufferReadBuffer(framebuffer_.id(), GL_NONE);
    return {};
  }

  geom::Status render(FrameContext& ctx, Stats& stats) override {
    ++frame_;
    const LightViews views =
        light_views(ctx.frame.light, ctx.scene.bounds, ctx.scene.blocker_bounds);
    auto start = std::chrono::steady_clock::now();
    const std::vector<LightSample> samples = adaptive::project_samples(
        ctx.surface(), views, ctx.frame.light, options_.asm_texels_per_pixel);
    stats.cpu_ms.emplace_back("asm_project", ms_since(start));

    geom::Result<Refinement> refinement = refine(ctx, views, samples);
    if (!refinement) return refinement.error();
    stats.cpu_ms.emplace_back("asm_refine", refinement->ms);

    start = std::chrono::steady_clock::now();
    const Lookup lookup = look_up(samples);
    stats.cpu_ms.emplace_back("asm_lookup", ms_since(start));
    add_stats(*refinement, stats);
    if (ctx.options.viz == Viz::kTiles) {  // per frame: not part of the method cache key
      ctx.image_override = tile_picture(lookup, ctx.width(), ctx.height());
    }
    visibility_.upload(lookup.lit, ctx.width(), ctx.height());
    return ctx.resolve({.visibility = Visibility::kTexture, .texture = visibility_.id()});
  }

 private:
  size_t capacity_tiles(int faces) const {
    const double map_bytes = static_cast<double>(options_.shadow_map_size) *
                             options_.shadow_map_size * sizeof(float) * faces;
    const double bytes =
        options_.asm_memory_mb > 0.0 ? options_.asm_memory_mb * 1024.0 * 1024.0 : map_bytes;
    return static_cast<size_t>(std::max(bytes, 0.0) / static_cast<double>(adaptive::kTileBytes));
  }

  // A new light (or scene) invalidates every tile; the roots are drawn at once.
  geom::Status start_tree(FrameContext& ctx, const LightViews& views) {
    views_ = views.clip_from_world;
    const int faces = static_cast<int>(views.clip_from_world.size());
    chunk_rects_.assign(faces, {});
    for (int face = 0; face < faces; ++face) {
      for (const GpuScene::CasterChunk& chunk : ctx.scene.caster_chunks) {
        chunk_rects_[face].push_back(image_rect(views.clip_from_world[face], chunk.bounds));
      }
    }
    tree_.reset(faces, capacity_tiles(faces));
    std::vector<TileKey> roots;
    for (int face = 0; face < faces; ++face) roots.push_back({face, 0, 0, 0});
    return draw_tiles(ctx, views, roots);
  }

  // Draws `keys` into cells of the scratch atlas, a batch of up to kScratchTiles^2 at a
  // time, reads each batch back at once and adds its tiles to the tree (one read-back per
  // tile waited for the GPU each time: measured on robots' 24576 tiles at 1280x1024 with
  // llvmpipe, 14.7 s a frame).
  geom::Status draw_tiles(FrameContext& ctx, const LightViews& views,
                          const std::vector<TileKey>& keys) {
    auto program = ctx.programs.get(
        {{GL_VERTEX_SHADER, "shadow_map.vert"}, {GL_FRAGMENT_SHADER, "shadow_map.frag"}});
    if (!program) return program.error();
    glUseProgram((*program)->id());
    const eye_depth::ClipDepthScope light_view = eye_depth::light_view();
    begin_light_depth_pass(framebuffer_.id(), kScratchTexels, options_.bias_slope,
                           options_.bias_units);
    glClearDepth(1.0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    constexpr size_t kBatch = size_t{kScratchTiles} * kScratchTiles;
    std::vector<float> atlas;
    for (size_t first = 0; first < keys.size(); first += kBatch) {
      const size_t count = std::min(kBatch, keys.size() - first);
      glDisable(GL_SCISSOR_TEST);
      glClear(GL_DEPTH_BUFFER_BIT);
      glEnable(GL_SCISSOR_TEST);
      for (size_t k = 0; k < count; ++k) {
        const int x = static_cast<int>(k % kScratchTiles) * kTileSize;
        const int y = static_cast<int>(k / kScratchTiles) * kTileSize;
        glViewport(x, y, kTileSize, kTileSize);
        glScissor(x, y, kTileSize, kTileSize);
        gl::set_uniform(**program, "u_light_clip_from_world",
                        glm::mat4(tile_from_view(keys[first + k]) *
                                  views.clip_from_world[keys[first + k].face]));
        draw_tile_casters(ctx.scene, keys[first + k]);
      }
      glDisable(GL_SCISSOR_TEST);
      const int rows = static_cast<int>((count + kScratchTiles - 1) / kScratchTiles) * kTileSize;
      atlas.resize(static_cast<size_t>(kScratchTexels) * rows);
      glGetTextureSubImage(scratch_.id(), 0, 0, 0, 0, kScratchTexels, rows, 1, GL_DEPTH_COMPONENT,
                           GL_FLOAT, static_cast<GLsizei>(atlas.size() * sizeof(float)),
                           atlas.data());
      for (size_t k = 0; k < count; ++k) {
        const size_t x = (k % kScratchTiles) * kTileSize, y = (k / kScratchTiles) * kTileSize;
        std::vector<float> depth(static_cast<size_t>(kTileSize) * kTileSize);
        for (size_t row = 0; row < size_t{kTileSize}; ++row) {
          const float* from = &atlas[(y + row) * kScratchTexels + x];
          std::copy(from, from + kTileSize, &depth[row * kTileSize]);
        }
        tree_.insert(keys[first + k], std::move(depth), frame_);
      }
    }
    end_light_depth_pass();
    return {};
  }

  // The caster chunks whose image rectangles reach the tile's square, in runs (measured on
  // robots' point light at 1280x1024: drawing every caster into each of 24576 tiles took
  // 13 s a frame with llvmpipe).
  void draw_tile_casters(const GpuScene& scene, const TileKey& key) {
    const double n = static_cast<double>(1 << key.level);
    const glm::dvec4 square(key.x / n, key.y / n, (key.x + 1) / n, (key.y + 1) / n);
    run_first_.clear();
    run_count_.clear();
    for (size_t c = 0; c < scene.caster_chunks.size(); ++c) {
      const glm::dvec4& rect = chunk_rects_[key.face][c];
      if (rect.z < square.x || rect.x > square.z || rect.w < square.y || rect.y > square.w) {
        continue;
      }
      const GpuScene::CasterChunk& chunk = scene.caster_chunks[c];
      if (!run_first_.empty() && run_first_.back() + run_count_.back() == chunk.first) {
        run_count_.back() += chunk.count;
      } else {
        run_first_.push_back(chunk.first);
        run_count_.push_back(chunk.count);
      }
    }
    scene.draw_caster_runs(run_first_, run_count_);
  }

  // How far a refinement stage takes the pixels that ask (see refine()).
  enum class Stage {
    kFootprint,      // to their footprints' level
    kBoundaryFloor,  // and every boundary to asm_boundary_texels at least
    kUntilCap,       // every boundary kUntilCapLevels past that, or until the cap
  };
  // How much finer than their footprints boundaries get until the cap: 2 levels, 4 times
  // asm_texels_per_pixel across a pixel (measured at 1280x1024: robots' point light differs
  // from rt in 550 pixels at 4 texels per pixel, 283 at 8; past 16 the bias and the normal
  // offset decide more than the texels do, and a small image would fill the cap with tiles
  // 32768 texels wide).
  static constexpr int kUntilCapLevels = 2;

  // The tiles pixels ask for, most-asked first (ties: coarser first), to the level `stage`
  // sets; marking every tile a pixel looks up as used in this frame so that the cache keeps
  // it. Only pixels the map decides (LightSample::faces_light) ask. Past a searched level a
  // pixel asks only where a shadow boundary runs by: in the light's image (its depth texel's
  // neighbours compare differently) or in the eye's (a neighbouring pixel on the same
  // surface, by the G-buffer, looks up the other result; the paper's boundary pixels). The
  // eye's test finds the boundaries a coarse tile hides in its texels, e.g. a strip of a
  // grazing face wrongly shadowed by the texel of the edge above it, whose texel
  // neighbourhood agrees throughout.
  std::vector<TileKey> requests(const std::vector<LightSample>& samples,
                                const SurfaceBuffer& surface, Stage stage) {
    const size_t count = samples.size();
    // Kept across rounds: a frame's rounds would fault in fresh pages each time.
    std::vector<Probe>& probes = probes_;
    std::vector<int8_t>& lit = lit_;  // -1: the map does not decide the pixel
    probes.resize(count);
    lit.resize(count);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, count), [&](const auto& range) {
      for (size_t i = range.begin(); i != range.end(); ++i) {
        const LightSample& s = samples[i];
        probes[i] = Probe{};
        lit[i] = -1;
        if (s.face < 0 || !s.faces_light) continue;
        probes[i] = probe(tree_, s);
        lit[i] = probes[i].lit() ? 1 : 0;
      }
    });
    for (const Probe& p : probes) {
      if (p.tile != nullptr) p.tile->last_used = frame_;
    }
    const int width = surface.width, height = surface.height;
    auto eye_boundary = [&](size_t i, int x, int y) {
      const glm::vec3 p = surface.position[i], n = surface.normal[i];
      for (const auto& [dx, dy] :
           {std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
        if (x + dx < 0 || x + dx >= width || y + dy < 0 || y + dy >= height) continue;
        const size_t j = static_cast<size_t>(y + dy) * width + (x + dx);
        if (lit[j] < 0 || lit[j] == lit[i] || samples[j].face != samples[i].face) continue;
        // The same surface: the neighbour lies near this pixel's tangent plane (not across
        // a silhouette, where lit and shadowed meet without a shadow boundary).
        const glm::vec3 d = surface.position[j] - p;
        if (std::abs(glm::dot(n, d)) <= kSameSurfaceSlope * glm::length(d)) return true;
      }
      return false;
    };
    std::unordered_map<uint64_t, std::pair<TileKey, int>> asked;
    const int floor_level = adaptive::level_for_texels(options_.asm_boundary_texels);
    // The level a pixel asks for at most (see Stage).
    auto target_level = [&](const LightSample& s) {
      switch (stage) {
        case Stage::kFootprint:
          return s.wanted_level;
        case Stage::kBoundaryFloor:
          return std::max(s.wanted_level, floor_level);
        case Stage::kUntilCap:
          return std::max(s.wanted_level + kUntilCapLevels, floor_level);
      }
      return 0;
    };
    // Below this level a pixel asks whether or not a boundary shows. With the floor, as deep
    // as the pixel's footprint wants up to the floor: where the eye resolves the traditional
    // map's texels, a gap or bar thinner than a coarser tile's texel shows no boundary
    // (measured: the corridor's spot light at 1280x1024, 345 pixels differ from rt without,
    // 295 with). Until the cap, boundaries alone.
    auto searched_level = [&](const LightSample& s) {
      const int searched = adaptive::level_for_texels(kSearchedTexels);
      if (stage == Stage::kUntilCap) return 0;
      if (stage == Stage::kFootprint) return searched;
      return std::max(searched, std::min(s.wanted_level, floor_level));
    };
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (lit[i] < 0) continue;
        const LightSample& s = samples[i];
        const Probe& p = probes[i];
        const int level = p.tile->key.level;
        if (level >= target_level(s) || level >= kMaxLevel) continue;
        if (level >= searched_level(s) && p.tile->uniform_around(p.u, p.v, p.depth) &&
            !eye_boundary(i, x, y)) {
          continue;
        }
        const TileKey child = TileKey::at(s.face, level + 1, p.u, p.v);
        auto [it, added] = asked.try_emplace(child.packed(), child, 0);
        ++it->second.second;
      }
    }
    std::vector<std::pair<TileKey, int>> ranked;
    ranked.reserve(asked.size());
    for (const auto& [packed, request] : asked) ranked.push_back(request);
    std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
      if (a.second != b.second) return a.second > b.second;
      if (a.first.level != b.first.level) return a.first.level < b.first.level;
      return a.first.packed() < b.first.packed();
    });
    std::vector<TileKey> keys;
    keys.reserve(ranked.size());
    for (const auto& [key, count] : ranked) keys.push_back(key);
    return keys;
  }

  // Rounds of request -> draw until no pixel asks, the cap is full of this frame's tiles, or
  // asm_refine_steps rounds have run. In stages, so that under the cap the eye's needs come
  // first: the pixels' footprints alone (the paper's view-driven refinement), then with
  // asm_boundary_texels' floor on every boundary, detail finer than the eye's pixels
  // (measured: the corridor's spot light, capped in one stage at level 7 with 331 level-5
  // tiles on boundaries no pixel needed that fine, 565 pixels differ from rt; in two, 432),
  // then every boundary deeper until the memory limit (the paper's progressiveness: a
  // boundary pixel is wrong about as often as the texel is wide against the pixel).
  geom::Result<Refinement> refine(FrameContext& ctx, const LightViews& views,
                                  const std::vector<LightSample>& samples) {
    const auto start = std::chrono::steady_clock::now();
    Refinement done;
    if (tree_.faces() == 0 || views.clip_from_world != views_) {
      geom::Status started = start_tree(ctx, views);
      if (!started) return started.error();
      done.tiles_rendered += tree_.faces();
    }
    const int rounds =
        options_.asm_refine_steps > 0 ? options_.asm_refine_steps : 3 * (kMaxLevel + 1);
    for (const Stage stage : {Stage::kFootprint, Stage::kBoundaryFloor, Stage::kUntilCap}) {
      if (done.capped || done.rounds >= rounds) break;
      while (done.rounds < rounds) {
        const std::vector<TileKey> wanted = requests(samples, ctx.surface(), stage);
        if (wanted.empty()) {
          done.converged = stage == Stage::kUntilCap;
          break;
        }
        ++done.rounds;
        std::vector<TileKey> granted;
        for (const TileKey& key : wanted) {
          if (tree_.size() + granted.size() >= tree_.capacity() && !tree_.evict_one(frame_)) {
            done.capped = true;
            break;
          }
          granted.push_back(key);
        }
        if (granted.empty()) break;
        const auto draw_start = std::chrono::steady_clock::now();
        geom::Status drawn = draw_tiles(ctx, views, granted);
        if (!drawn) return drawn.error();
        done.draw_ms += ms_since(draw_start);
        done.tiles_rendered += static_cast<int>(granted.size());
        if (done.capped) break;
      }
    }
    done.ms = ms_since(start);
    return done;
  }

  // Read-only, so in parallel: requests() has marked every tile a pixel reaches as used.
  Lookup look_up(const std::vector<LightSample>& samples) {
    Lookup out;
    out.lit.assign(samples.size(), 1);
    out.tile_of.assign(samples.size(), TileKey{0, -1, 0, 0});
    tbb::parallel_for(tbb::blocked_range<size_t>(0, samples.size()), [&](const auto& range) {
      for (size_t i = range.begin(); i != range.end(); ++i) {
        const LightSample& s = samples[i];
        if (s.face < 0) continue;
        const Probe p = probe(tree_, s);
        out.lit[i] = p.lit() ? 1 : 0;
        out.tile_of[i] = p.tile->key;
      }
    });
    return out;
  }

  void add_stats(const Refinement& refinement, Stats& stats) const {
    const double mib = 1024.0 * 1024.0;
    stats.extra.emplace_back("asm_tiles", static_cast<double>(tree_.size()));
    const std::vector<int> per_level = tree_.tiles_per_level();
    for (size_t level = 0; level < per_level.size(); ++level) {
      stats.extra.emplace_back("asm_tiles_level_" + std::to_string(level), per_level[level]);
    }
    stats.extra.emplace_back("asm_levels", static_cast<double>(per_level.size()));
    stats.extra.emplace_back("asm_tile_size", kTileSize);
    // Depth texels held, the x of an error-against-memory plot (a 2048 map holds 2048^2).
    stats.extra.emplace_back("asm_texels",
                             static_cast<double>(tree_.size()) * kTileSize * kTileSize);
    stats.extra.emplace_back("asm_memory_mb",
                             static_cast<double>(tree_.size() * adaptive::kTileBytes) / mib);
    stats.extra.emplace_back("asm_memory_cap_mb",
                             static_cast<double>(tree_.capacity() * adaptive::kTileBytes) / mib);
    stats.extra.emplace_back("asm_tiles_rendered", refinement.tiles_rendered);
    stats.extra.emplace_back("asm_refine_rounds", refinement.rounds);
    stats.extra.emplace_back("asm_converged", refinement.converged ? 1.0 : 0.0);
    stats.extra.emplace_back("asm_capped", refinement.capped ? 1.0 : 0.0);
    stats.extra.emplace_back("asm_refine_ms", refinement.ms);
    stats.extra.emplace_back("asm_draw_ms", refinement.draw_ms);
  }

  // --viz tiles: each pixel coloured by the level of the tile it looked up (coarse blue to
  // fine red), darker where shadowed, the tiles' edges black.
  static Image tile_picture(const Lookup& lookup, int width, int height) {
    static const uint8_t kPalette[kMaxLevel + 1][3] = {
        {40, 70, 200},  {40, 150, 220}, {40, 190, 150}, {110, 200, 60},
        {220, 210, 50}, {240, 150, 40}, {230, 80, 40},  {200, 30, 90},
        {150, 20, 150}, {90, 20, 120},  {60, 10, 80}};
    Image image{.width = width, .height = height, .channels = 4};
    image.pixels.assign(static_cast<size_t>(width) * height * 4, 255);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        const TileKey& key = lookup.tile_of[i];
        uint8_t* rgb = &image.pixels[4 * i];
        if (key.level < 0) {
          rgb[0] = 31, rgb[1] = 33, rgb[2] = 41;
          continue;
        }
        const bool edge = (x + 1 < width && lookup.tile_of[i + 1].packed() != key.packed()) ||
                          (y + 1 < height && lookup.tile_of[i + width].packed() != key.packed());
        const float gain = edge ? 0.0f : lookup.lit[i] ? 1.0f : 0.55f;
        for (int c = 0; c < 3; ++c) rgb[c] = static_cast<uint8_t>(kPalette[key.level][c] * gain);
      }
    }
    return image;
  }

  MethodOptions options_;
  adaptive::TileTree tree_;
  std::vector<glm::dmat4> views_;  // the light views the tree's tiles were drawn for
  // Per light view, each caster chunk's image rectangle (image_rect); the runs of one tile.
  std::vector<std::vector<glm::dvec4>> chunk_rects_;
  std::vector<Probe> probes_;  // requests()' per pixel, kept across rounds
  std::vector<int8_t> lit_;
  std::vector<GLint> run_first_;
  std::vector<GLsizei> run_count_;
  uint64_t frame_ = 0;
  gl::Texture scratch_;  // the atlas of tiles drawn, then read back
  gl::Framebuffer framebuffer_;
  VisibilityTexture visibility_;
};

}  // namespace

std::unique_ptr<Method> make_adaptive_shadow_map(const MethodOptions& options) {
  return std::make_unique<AdaptiveShadowMap>(options);
}

}  // namespace shadow
