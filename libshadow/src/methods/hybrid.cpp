// SPDX-License-Identifier: GPL-3.0-or-later
// The hybrid of shadow maps and shadow volumes: a coarse shadow map decides every pixel
// except the shadow silhouette pixels, where z-fail shadow volumes decide.
// Based on: E. Chan and F. Durand, "An Efficient Hybrid Shadow Rendering Algorithm",
// EGSR 2004 (../shared/papers/hybrid-shadow-maps-and-volumes-chan-durand-2004.txt), §3-4;
// the volumes are Everitt-Kilgard z-fail (methods/stencil_volume.cpp).
//
// The paper's computation mask is EXT_depth_bounds_test, which llvmpipe lacks. Two masks
// here, chosen by measurement (--hybrid-mask):
// - stencil (the default): the computation mask in two stencil bits, the z-fail volumes
//   drawn by the GL rasterizer under the stencil test, plus the paper's depth-bounds test
//   where the driver has the extension. On llvmpipe at 1024x768 with a 512 map it cut the
//   volume pass of cubes from 274 to 156 ms (overdraw 81) but not that of cage or knot
//   (overdraw 24 and 5), and every frame came out faster than with the compute mask.
// - compute: skip the work before rasterization (measured on llvmpipe, a full-screen pass
//   under a stencil-bit mask of 5% of its tiles saved only about 25%, and one scissored draw
//   per run of tiles was 25 times slower: draw calls dominate). Classify pixels and mark the
//   8x8 tiles that hold silhouette pixels (§6.2's tile granularity), bin each volume
//   triangle into the marked tiles its edges may touch, then test each silhouette pixel of a
//   binned tile exactly against the triangle and add the z-fail +-1 to an integer "stencil"
//   image. Its work scales with silhouette tiles x the triangles crossing them, never with
//   the volumes' screen area; on llvmpipe its compute passes cost more per test than the
//   rasterizer does per fragment, so it only pays where overdraw is high.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include <glm/matrix.hpp>

#include "cc/pipeline.hpp"
#include "depth_map.hpp"
#include "frame_context.hpp"
#include "shadow/method.hpp"
#include "volumes/buffers.hpp"
#include "volumes/passes.hpp"

namespace shadow {
namespace {

constexpr int kTile = 8;  // pixels per tile side (one work group of the classification)
// A cap counts as behind S when it is at least this fraction of S's distance in front of
// it (hybrid_raster.comp): 2e-6 missed caps that coincide with the surface on cage, 1e-4
// counted crossings in front of S on knot (measured against rt at 1024x768).
constexpr float kBehindEpsilon = 2e-5f;

// The layout of hybrid_common.glsl's Counters block.
struct Counters {
  uint32_t silhouette_pixels = 0;
  uint32_t silhouette_tiles = 0;
  uint32_t pairs = 0;
  uint32_t pixel_tests = 0;
  uint32_t fragments = 0;
  uint32_t updates = 0;
};

// SSBO binding points of hybrid_common.glsl / hybrid_volume.glsl / the pair list.
enum Binding : GLuint {
  kTileBits = 0,
  kCounters = 2,
  kPositions = 3,
  kIndices = 4,
  kPairs = 5,
  kTileFill = 6,
  kTileStart = 7,
  kRowTiles = 8,
};

int ceil_div(int a, int b) {
  return (a + b - 1) / b;
}

// Per frame size: the images and buffers between the passes.
struct HybridTargets {
  int width = 0, height = 0;
  glm::ivec2 tiles{0};
  gl::Texture classes;     // R8UI, hybrid_common.glsl's kClass* per pixel
  gl::Texture stencil;     // R32I z-fail counts (non-zero: in a volume)
  gl::Texture visibility;  // R8, 1 lit, 0 shadowed (resolve's kTexture)
  gl::Buffer tile_bits;    // 2 x uint32 per tile
  gl::Buffer tile_fill;    // pairs per tile (the counting sort's counts and cursors)
  gl::Buffer tile_start;   // first pair of each tile
  gl::Buffer row_tiles;    // per tile row: count, then the columns with silhouette pixels

  void create(int w, int h) {
    width = w;
    height = h;
    tiles = {ceil_div(w, kTile), ceil_div(h, kTile)};
    classes = gl::make_texture_2d(GL_R8UI, w, h);
    stencil = gl::make_texture_2d(GL_R32I, w, h);
    visibility = gl::make_texture_2d(GL_R8, w, h);
    tile_bits = gl::make_buffer(nullptr, sizeof(uint32_t) * 2 * tiles.x * tiles.y);
    tile_fill = gl::make_buffer(nullptr, sizeof(uint32_t) * tiles.x * tiles.y);
    tile_start = gl::make_buffer(nullptr, sizeof(uint32_t) * tiles.x * tiles.y);
    row_tiles = gl::make_buffer(nullptr, sizeof(uint32_t) * (tiles.x + 1) * tiles.y);
  }
};

// Eye rays through pixel coordinates (x, y) (window, GL rows), as ray = dx x + dy y + origin
// up to a positive factor: the unprojection of the near plane (NDC depth 1, reversed Z) is
// linear in homogeneous form. (Depth 0 is infinity, w = 0, where the sign below is a tie.)
struct PixelRays {
  glm::vec3 dx, dy, origin;
};

PixelRays pixel_rays(const glm::dmat4& clip_from_world, glm::dvec3 eye, int width, int height) {
  const glm::dmat4 m = glm::inverse(clip_from_world);
  const glm::dvec4 a = m[0] * (2.0 / width);
  const glm::dvec4 b = m[1] * (2.0 / height);
  const glm::dvec4 c = m[3] - m[0] - m[1] + m[2];  // NDC (-1, -1, 1, 1) at pixel (0, 0)
  auto direction = [&](const glm::dvec4& h) { return glm::dvec3(h) - eye * h.w; };
  const glm::dvec4 centre = a * (0.5 * width) + b * (0.5 * height) + c;
  const double s = centre.w < 0.0 ? -1.0 : 1.0;  // keep the factor positive
  return {glm::vec3(direction(a) * s), glm::vec3(direction(b) * s), glm::vec3(direction(c) * s)};
}

void set_grid_uniforms(const gl::Program& p, const HybridTargets& t) {
  gl::set_uniform(p, "u_size", glm::ivec2(t.width, t.height));
  gl::set_uniform(p, "u_tiles", t.tiles);
}

// hybrid_volume.glsl's eye and pixel-ray uniforms.
void set_ray_uniforms(const gl::Program& p, const FrameContext& ctx) {
  const PixelRays rays =
      pixel_rays(glm::dmat4(ctx.clip_from_world), glm::dvec3(ctx.eye), ctx.width(), ctx.height());
  gl::set_uniform(p, "u_eye", ctx.eye);
  gl::set_uniform(p, "u_ray_dx", rays.dx);
  gl::set_uniform(p, "u_ray_dy", rays.dy);
  gl::set_uniform(p, "u_ray_origin", rays.origin);
}

class Hybrid final : public Method {
 public:
  bool counts_volumes() const override { return true; }
  // `clamped`: draw CC shadow volumes (cc/pipeline.hpp, culled and clamped) instead of
  // the infinite ones: `cc-hybrid`, the two papers' approaches combined.
  Hybrid(const MethodOptions& options, bool clamped) : options_(options), clamped_(clamped) {}

  geom::Status prepare(const GpuScene& scene) override {
    // Continuous clamping only (the slice queries would cost more than the few silhouette
    // pixels save); v and r stay 0 (no V > R merging): cc calibrates them on its full
    // volume pass.
    if (clamped_) {
      cc::Options cc_options = cc::options_for(options_);
      cc_options.clamping = CcClamping::kContinuous;
      cc_.prepare(scene, cc_options);
    }
    depth_bounds_ = epoxy_has_gl_extension("GL_EXT_depth_bounds_test");
    rasterized_mask_ = options_.hybrid_mask != HybridMask::kCompute;
    // Conservative classification: "lit" only where no blocker touches a texel, and with
    // hybrid_gaps "shadowed" only from texels blockers cover wholly (hybrid_classify.comp);
    // --hybrid-plain: the paper's one map.
    // Each map twice: its nearest faces and its nearest back faces, raw depths for the
    // midpoint comparison (hybrid_classify.comp).
    const DepthMap::Coverage plain = options_.hybrid_conservative && options_.hybrid_gaps
                                         ? DepthMap::Coverage::kWhole
                                         : DepthMap::Coverage::kCentres;
    map_.create(options_.shadow_map_size, false, plain, DepthMap::Faces::kAll, true);
    map_back_.create(options_.shadow_map_size, false, plain, DepthMap::Faces::kBack, true);
    if (options_.hybrid_conservative) {
      conservative_map_.create(options_.shadow_map_size, false, DepthMap::Coverage::kTouched,
                               DepthMap::Faces::kAll, true);
      conservative_back_.create(options_.shadow_map_size, false, DepthMap::Coverage::kTouched,
                                DepthMap::Faces::kBack, true);
    }
    counters_ = gl::make_buffer(nullptr, sizeof(Counters));
    return {};
  }

  geom::Status render(FrameContext& ctx, Stats& stats) override {
    if (clamped_) {
      geom::Result<const VolumeBuffers*> built = cc_.build(ctx, stats);
      if (!built) return built.error();
      volumes_ = *built;
    } else {
      volumes_ = &standard_volumes_.get(ctx, stats);
    }
    stats.volume_triangles = volumes_->triangle_count(true);

    // No depth bias: the midpoint comparison needs none.
    geom::Result<ResolveInputs> map = map_.draw(ctx, 0.0f, 0.0f, "shadow_map");
    if (!map) return map.error();
    geom::Result<ResolveInputs> back = map_back_.draw(ctx, 0.0f, 0.0f, "shadow_map");
    if (!back) return back.error();
    MapTextures textures{.plain = map->texture, .plain_back = back->texture};
    if (options_.hybrid_conservative) {
      geom::Result<ResolveInputs> drawn =
          conservative_map_.draw(ctx, 0.0f, 0.0f, "shadow_map_conservative");
      if (!drawn) return drawn.error();
      geom::Result<ResolveInputs> drawn_back =
          conservative_back_.draw(ctx, 0.0f, 0.0f, "shadow_map_conservative");
      if (!drawn_back) return drawn_back.error();
      textures.conservative = drawn->texture;
      textures.conservative_back = drawn_back->texture;
    }
    if (targets_.width != ctx.width() || targets_.height != ctx.height()) {
      targets_.create(ctx.width(), ctx.height());
    }
    const Counters zero;
    glNamedBufferSubData(counters_.id(), 0, sizeof zero, &zero);
    const uint32_t no_pairs = 0;
    glClearNamedBufferData(targets_.tile_fill.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT,
                           &no_pairs);
    const int32_t no_count = 0;
    glClearTexImage(targets_.stencil.id(), 0, GL_RED_INTEGER, GL_INT, &no_count);
    bind_buffers();

    if (geom::Status s = classify(ctx, *map, textures); !s) return s;
    geom::Status shaded = rasterized_mask_ ? draw_masked_volumes(ctx, stats) : compute_volumes(ctx);
    if (!shaded) return shaded;

    if (ctx.options.viz == Viz::kSilhouette) {
      if (geom::Status s = combine(ctx, true); !s) return s;
    }
    if (geom::Status s = count(ctx, stats); !s) return s;
    stats.extra.emplace_back("shadow_map_size", map_.size());
    ctx.draw_volumes = [this] { draw_volume_buffers(*volumes_, true); };
    return {};
  }

 private:
  void bind_buffers() const {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kTileBits, targets_.tile_bits.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kCounters, counters_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kPositions, volumes_->positions.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kIndices, volumes_->indices.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kTileFill, targets_.tile_fill.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kTileStart, targets_.tile_start.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kRowTiles, targets_.row_tiles.id());
    if (pairs_) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kPairs, pairs_.id());
  }

  Counters read_counters() const {
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    Counters c;
    glGetNamedBufferSubData(counters_.id(), 0, sizeof c, &c);
    return c;
  }

  // Step 2: classes, tile masks, super-tile flags.
  // The raw depth maps classify reads: nearest faces and nearest back faces, plain and
  // (0 when not conservative) conservative.
  struct MapTextures {
    GLuint plain = 0;
    GLuint plain_back = 0;
    GLuint conservative = 0;
    GLuint conservative_back = 0;
  };

  geom::Status classify(FrameContext& ctx, const ResolveInputs& map, const MapTextures& textures) {
    const bool cube = map.visibility == Visibility::kShadowCube;
    std::vector<std::string> defines = {cube ? "SHADOW_CUBE" : "SHADOW_MAP_2D"};
    if (textures.conservative != 0) defines.push_back("CONSERVATIVE");
    auto program = ctx.programs.get({{GL_COMPUTE_SHADER, "hybrid_classify.comp"}}, defines);
    if (!program) return program.error();
    const gl::Program& p = **program;
    ctx.set_light_uniforms(p);
    set_grid_uniforms(p, targets_);
    gl::set_uniform(p, "u_shadow_from_world", map.shadow_from_world);
    gl::set_uniform(p, "u_cube_near", map.cube_near);
    gl::set_uniform(p, "u_cube_far", map.cube_far);
    glBindTextureUnit(0, ctx.targets.position.id());
    glBindTextureUnit(1, ctx.targets.normal.id());
    glBindTextureUnit(3, textures.plain);
    glBindTextureUnit(5, textures.plain_back);
    if (textures.conservative != 0) {
      glBindTextureUnit(4, textures.conservative);
      glBindTextureUnit(6, textures.conservative_back);
    }
    glBindImageTexture(0, targets_.classes.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R8UI);
    glUseProgram(p.id());
    ctx.timer.begin("classify");
    glDispatchCompute(targets_.tiles.x, targets_.tiles.y, 1);
    ctx.timer.end();
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    return {};
  }

  // Step 3a: (tile, triangle) pairs, sorted by tile: count per tile, prefix sum, place.
  geom::Status bin(FrameContext& ctx, bool timed = true) {
    auto counting = ctx.programs.get({{GL_COMPUTE_SHADER, "hybrid_bin.comp"}});
    if (!counting) return counting.error();
    auto placing = ctx.programs.get({{GL_COMPUTE_SHADER, "hybrid_bin.comp"}}, {"WRITE"});
    if (!placing) return placing.error();
    auto scan = ctx.programs.get({{GL_COMPUTE_SHADER, "hybrid_scan.comp"}});
    if (!scan) return scan.error();
    auto rows = ctx.programs.get({{GL_COMPUTE_SHADER, "hybrid_rows.comp"}});
    if (!rows) return rows.error();
    set_grid_uniforms(**rows, targets_);
    const int triangles = static_cast<int>(volumes_->triangle_count(true));
    for (const gl::Program* p : {*counting, *placing, *scan}) {
      set_grid_uniforms(*p, targets_);
      gl::set_uniform(*p, "u_clip_from_world", ctx.clip_from_world);
      gl::set_uniform(*p, "u_triangles", triangles);
      set_ray_uniforms(*p, ctx);
    }
    const GLuint groups = static_cast<GLuint>(ceil_div(std::max(triangles, 1), 64));
    if (timed) ctx.timer.begin("volume_bin");
    glUseProgram((*rows)->id());
    glDispatchCompute(static_cast<GLuint>(ceil_div(targets_.tiles.y, 64)), 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glUseProgram((*counting)->id());
    glDispatchCompute(groups, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glUseProgram((*scan)->id());
    glDispatchCompute(1, 1, 1);
    pair_count_ = read_counters().pairs;
    if (pair_count_ > pair_capacity_ || !pairs_) {
      // Rare (the first frames of a big scene): size the list to what is asked.
      pair_capacity_ = std::max<uint64_t>(pair_count_ + pair_count_ / 4, pair_capacity_);
      if (pair_capacity_ > (uint64_t{1} << 28)) {
        if (timed) ctx.timer.end();
        return geom::Error{.code = geom::ErrorCode::kUnsupported,
                           .message = "hybrid: " + std::to_string(pair_count_) +
                                      " (tile, triangle) pairs exceed the pair list"};
      }
      pairs_ = gl::make_buffer(nullptr, sizeof(uint32_t) * 2 * pair_capacity_);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kPairs, pairs_.id());
    }
    gl::set_uniform(**placing, "u_capacity", static_cast<int>(pair_capacity_));
    glUseProgram((*placing)->id());
    glDispatchCompute(groups, 1, 1);
    if (timed) ctx.timer.end();
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    return {};
  }

  // Step 3b: the stencil counts at silhouette pixels (or, `count`, the statistics pass).
  geom::Status rasterize(FrameContext& ctx, bool count) {
    std::vector<std::string> defines;
    if (count) defines.push_back("COUNT");
    auto program = ctx.programs.get({{GL_COMPUTE_SHADER, "hybrid_raster.comp"}}, defines);
    if (!program) return program.error();
    const gl::Program& p = **program;
    set_grid_uniforms(p, targets_);
    set_ray_uniforms(p, ctx);
    gl::set_uniform(p, "u_pairs", static_cast<int>(pair_count_));
    gl::set_uniform(p, "u_epsilon", kBehindEpsilon);
    glBindTextureUnit(0, ctx.targets.position.id());
    if (count) {
      ctx.clear_and_bind_counts();  // image unit 0 ...
      glBindImageTexture(1, ctx.targets.counts.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32UI);
    } else {
      glBindImageTexture(0, targets_.stencil.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32I);
    }
    glUseProgram(p.id());
    const int groups = ceil_div(static_cast<int>(pair_count_), 64);
    const int gx = std::clamp(groups, 1, 65535);
    const int gy = ceil_div(std::max(groups, 1), gx);
    if (!count) ctx.timer.begin("volume_raster");
    if (pair_count_ > 0) glDispatchCompute(gx, gy, 1);
    if (!count) ctx.timer.end();
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    return {};
  }

  // Step 4: the visibility texture, or (viz, after the resolve) Figure 6 painted over the
  // shaded image.
  geom::Status combine(FrameContext& ctx, bool viz) {
    std::vector<std::string> defines;
    if (viz) defines.push_back("VIZ");
    auto program = ctx.programs.get({{GL_COMPUTE_SHADER, "hybrid_combine.comp"}}, defines);
    if (!program) return program.error();
    set_grid_uniforms(**program, targets_);
    glBindImageTexture(0, targets_.classes.id(), 0, GL_FALSE, 0, GL_READ_ONLY, GL_R8UI);
    if (viz) {
      glBindImageTexture(1, ctx.targets.mask.id(), 0, GL_FALSE, 0, GL_READ_ONLY, GL_R8);
      glBindImageTexture(2, ctx.targets.color_bytes.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_RGBA8);
    } else {
      glBindImageTexture(1, targets_.stencil.id(), 0, GL_FALSE, 0, GL_READ_ONLY, GL_R32I);
      glBindImageTexture(2, targets_.visibility.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R8);
    }
    glUseProgram((*program)->id());
    if (!viz) ctx.timer.begin("combine");
    glDispatchCompute(targets_.tiles.x, targets_.tiles.y, 1);
    if (!viz) ctx.timer.end();
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT |
                    GL_TEXTURE_UPDATE_BARRIER_BIT);
    return {};
  }

  // The compute variant: bin, rasterize at silhouette pixels, combine, shade.
  geom::Status compute_volumes(FrameContext& ctx) {
    if (geom::Status s = bin(ctx); !s) return s;
    if (geom::Status s = rasterize(ctx, false); !s) return s;
    if (geom::Status s = combine(ctx, false); !s) return s;
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    return ctx.resolve({.visibility = Visibility::kTexture, .texture = targets_.visibility.id()});
  }

  // The rasterized variant: the computation mask in the stencil (hybrid_mask.frag: bit 7 at
  // map-decided pixels, bit 6 at map-shadowed ones; with EXT_depth_bounds_test also their
  // depth moved out of bounds), then the z-fail volumes under the stencil test, counting in
  // the low six bits, then the resolve reads every bit but 7 (the rows of volumes/passes.hpp). A
  // net count of 64 volumes would read as 0 (64 stacked slabs): where the frame's count bound
  // allows it, the volumes count in 32 bits instead and mark the low bits (count_volumes_wide).
  geom::Status draw_masked_volumes(FrameContext& ctx, Stats& stats) {
    std::vector<std::string> defines;
    if (depth_bounds_) defines.push_back("DEPTH_BOUNDS");
    auto mask = ctx.programs.get(
        {{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "hybrid_mask.frag"}}, defines);
    if (!mask) return mask.error();
    auto volumes = ctx.programs.get(
        {{GL_VERTEX_SHADER, "scene.vert"}, {GL_FRAGMENT_SHADER, "stencil_volume.frag"}});
    if (!volumes) return volumes.error();
    ctx.bind_gbuffer_for_stencil();
    ctx.timer.begin("computation_mask");
    glUseProgram((*mask)->id());
    glBindTextureUnit(0, targets_.classes.id());
    glBindVertexArray(ctx.targets.empty.id());
    const PassState* mask_passes = depth_bounds_ ? kComputationMaskWithDepth : kComputationMask;
    for (int select = 0; select < 2; ++select) {
      apply(mask_passes[select]);
      gl::set_uniform(**mask, "u_select", select);
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    ctx.timer.end();

    glUseProgram((*volumes)->id());
    gl::set_uniform(**volumes, "u_clip_from_world", ctx.clip_from_world);
    apply(depth_bounds_ ? kMaskedZFailVolumesDepthBounds : kMaskedZFailVolumes);
    const bool wide = needs_wide_count(ctx, kStencilRange >> 2, stats, bound_);  // six bits
    geom::Status counted;
    ctx.timer.begin("stencil_volumes");
    if (wide) {
      const WideDraw draw{.zfail = true, .draw = [this] { draw_volume_buffers(*volumes_, true); }};
      counted = count_volumes_wide(
          ctx, {&draw, 1}, depth_bounds_ ? kMaskedWidePassesDepthBounds : kMaskedWidePasses);
    } else {
      draw_volume_buffers(*volumes_, true);
    }
    ctx.timer.end();
    if (!counted) return counted;
    return ctx.resolve({.visibility = Visibility::kStencil, .stencil_shade = kMaskedStencilShade});
  }

  // Untimed: the hybrid's own fragment counts, and what plain z-fail would have drawn.
  geom::Status count(FrameContext& ctx, Stats& stats) {
    const Counters classified = read_counters();
    const double pixels = ctx.pixels();
    stats.extra.emplace_back("silhouette_pixels", classified.silhouette_pixels);
    stats.extra.emplace_back("silhouette_fraction", classified.silhouette_pixels / pixels);
    stats.extra.emplace_back("silhouette_tiles", classified.silhouette_tiles);
    stats.extra.emplace_back("hybrid_mask", rasterized_mask_ ? (depth_bounds_ ? 2 : 1) : 0);
    if (!ctx.options.count_fragments && ctx.options.viz != Viz::kOverdraw) return {};
    bind_buffers();
    // The rasterized variant did not bin; its counts come from the same exact test.
    if (rasterized_mask_) {
      if (geom::Status s = bin(ctx, false); !s) return s;
    }
    if (geom::Status s = rasterize(ctx, true); !s) return s;
    stats.extra.emplace_back("bin_pairs", static_cast<double>(pair_count_));
    const Counters counted = read_counters();
    stats.sv_fragments = counted.fragments;
    stats.stencil_updates = counted.updates;
    stats.extra.emplace_back("pixel_tests", counted.pixel_tests);
    std::vector<uint32_t> per_pixel = ctx.read_counts();
    stats.fill_pixels = counted.fragments;
    stats.covered_pixels = static_cast<uint64_t>(
        std::count_if(per_pixel.begin(), per_pixel.end(), [](uint32_t c) { return c != 0; }));
    ctx.overdraw_counts = std::move(per_pixel);
    geom::Result<VolumeCounts> zfail = count_volume_fragments(ctx, *volumes_, true);
    if (!zfail) return zfail.error();
    stats.extra.emplace_back("zfail_sv_fragments", static_cast<double>(zfail->fragments));
    stats.extra.emplace_back("zfail_overdraw", zfail->fragments / pixels);
    stats.extra.emplace_back("zfail_fill_pixels", static_cast<double>(zfail->fragments));
    stats.extra.emplace_back("zfail_covered_pixels", static_cast<double>(zfail->pixels));
    stats.extra.emplace_back("zfail_stencil_updates",
                             static_cast<double>(zfail->stencil_updates(true)));
    if (rasterized_mask_) {
      // The GL rasterizer produced every volume fragment; the mask passed only those above.
      stats.extra.emplace_back("mask_passed_fragments", static_cast<double>(counted.fragments));
      stats.sv_fragments = zfail->fragments;
      stats.fill_pixels = zfail->fragments;
    }
    return {};
  }

  MethodOptions options_;
  bool depth_bounds_ = false;     // the driver has EXT_depth_bounds_test
  bool rasterized_mask_ = false;  // draw_masked_volumes, not compute_volumes
  DepthMap map_;
  DepthMap map_back_;           // the same, its nearest back faces
  DepthMap conservative_map_;   // the same view, every touched texel (hybrid_classify.comp)
  DepthMap conservative_back_;  // and its nearest back faces
  bool clamped_ = false;
  cc::Pipeline cc_;                         // clamped_: its volumes
  VolumeBufferCache standard_volumes_;      // otherwise (sv-zfail's)
  const VolumeBuffers* volumes_ = nullptr;  // this frame's
  CountBoundCache bound_;
  HybridTargets targets_;
  gl::Buffer counters_;
  gl::Buffer pairs_;
  uint64_t pair_capacity_ = uint64_t{1} << 20;
  uint64_t pair_count_ = 0;
};

}  // namespace

std::unique_ptr<Method> make_hybrid(const MethodOptions& options) {
  return std::make_unique<Hybrid>(options, false);
}

std::unique_ptr<Method> make_cc_hybrid(const MethodOptions& options) {
  return std::make_unique<Hybrid>(options, true);
}

}  // namespace shadow
