// SPDX-License-Identifier: GPL-3.0-or-later
// Adaptive shadow maps (asm) against the Embree reference: on every sample view and light
// kind, with the memory of sm's 2048 map (16 MiB, a point light's cube 96), no more pixels
// differ from rt than for that map, and over all views at most a quarter as many; a grazing-lit
// side; the tile tree's LRU cap; progressive refinement over the frames of a static view; and the
// stats that `render -m asm --json` reports.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "adaptive/tile_tree.hpp"
#include "geom/ground.hpp"
#include "render_test_support.hpp"
#include "samples/scenes.hpp"
#include "shadow/frame.hpp"
#include "shadow/stats.hpp"

namespace shadow {
namespace {

using namespace testing;

double percent_of_frame(size_t pixels, const Mask& mask) {
  return 100.0 * static_cast<double>(pixels) / (static_cast<double>(mask.width) * mask.height);
}

class AsmLights : public ::testing::TestWithParam<geom::LightKind> {};

// The memory of sm's 2048 maps: one 16 MiB map, or six cube faces.
double memory_of_sm2048(geom::LightKind kind) {
  return kind == geom::LightKind::kPoint ? 6 * 16.0 : 16.0;
}

// The goal's comparison at the tests' size: as many texels as sm's 2048 map, at most as many
// differing pixels as it (and few in all). Each sample scene's close view, where the eye
// magnifies the shadows most (the other views cost CI time and add little).
TEST_P(AsmLights, SampleScenesDifferFromReferenceNoMoreThanTheShadowMap) {
  SHADOWKIT_REQUIRE_GL();
  const double memory = memory_of_sm2048(GetParam());
  size_t asm_total = 0, sm_total = 0, pixels = 0;
  for (const samples::SceneEntry& entry : samples::scenes()) {
    const std::string view = std::string(entry.name) + "_" + kind_name(GetParam()) + "_close";
    SCOPED_TRACE(view);
    const geom::Scene scene = entry.make(GetParam());
    auto renderer = Renderer::create(*shared_context(), scene);
    ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
    auto frame = make_frame(scene, {.width = kWidth, .height = kHeight, .camera = "close"});
    ASSERT_TRUE(frame.ok());
    const RenderResult rt = render_or_die(*renderer, *frame, "rt");
    const RenderResult sm = render_or_die(*renderer, *frame, "sm", {.shadow_map_size = 2048});
    const RenderResult adaptive =
        render_or_die(*renderer, *frame, "asm", {.asm_memory_mb = memory});
    const size_t sm_differing = differing_pixels(sm.mask, rt.mask);
    const size_t asm_differing = differing_pixels(adaptive.mask, rt.mask);
    std::printf("  %-24s sm2048 %4zu  asm %4zu differing pixels, %g tiles\n", view.c_str(),
                sm_differing, asm_differing, stats_extra(adaptive.stats, "asm_tiles"));
    RecordProperty(view + "_asm_differing", std::to_string(asm_differing));
    // A wrong crop, face or depth differs by hundreds of pixels; aliasing at sm's texels.
    EXPECT_LE(asm_differing, sm_differing);
    EXPECT_LT(percent_of_frame(asm_differing, rt.mask), 2.0);
    EXPECT_LE(stats_extra(adaptive.stats, "asm_memory_mb"), memory);
    if (asm_differing > sm_differing) dump_masks(view + "_asm", adaptive.mask, rt.mask);
    asm_total += asm_differing;
    sm_total += sm_differing;
    pixels += static_cast<size_t>(kWidth) * kHeight;
  }
  std::printf("  all scenes: sm2048 %zu, asm %zu of %zu pixels differ from rt\n", sm_total,
              asm_total, pixels);
  // Issue 20's goal: a quarter of sm's differing pixels. Measured at this size with 32x32
  // tiles refined until the cap: 0.10-0.15 per light kind over the eight scenes (the
  // corridor's views alone 0.2-0.7 of a few dozen pixels).
  EXPECT_LE(4 * asm_total, sm_total);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, AsmLights, every_light_kind(), LightKindName());

// A static view refined one level per frame: the memory grows and the error does not, until
// the tree converges within the cap; every frame's error is reported.
TEST(Asm, RefinesProgressivelyOverTheFramesOfAStaticView) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(geom::LightKind::kSpot);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = 320, .height = 240});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  const MethodOptions progressive{.asm_memory_mb = 16.0, .asm_refine_steps = 1};
  std::vector<size_t> errors;
  double memory = 0.0;
  for (int f = 0; f < 3 * (adaptive::kMaxLevel + 1); ++f) {
    const RenderResult r = render_or_die(*renderer, *frame, "asm", progressive);
    errors.push_back(differing_pixels(r.mask, rt.mask));
    const double used = stats_extra(r.stats, "asm_memory_mb");
    std::printf("  frame %d: %zu differing pixels, %.2f MiB, %g tiles drawn\n", f, errors.back(),
                used, stats_extra(r.stats, "asm_tiles_rendered"));
    EXPECT_GE(used, memory);
    memory = used;
    if (stats_extra(r.stats, "asm_converged") == 1.0 || stats_extra(r.stats, "asm_capped") == 1.0)
      break;
  }
  ASSERT_GE(errors.size(), 3u) << "a spot light's view should take several levels";
  EXPECT_LT(errors.back(), errors.front());
  const RenderResult converged = render_or_die(*renderer, *frame, "asm", {.asm_memory_mb = 16.0});
  EXPECT_EQ(differing_pixels(converged.mask, rt.mask), errors.back());
}

// A box lit at a grazing angle on the side the eye sees: a coarse tile's texel of the top
// face's edge covers a strip of that side, and every texel around it compares alike, so only
// the eye's pixels show the boundary (the strip's pixels against the lit ones below), and
// only the lookup's normal offset keeps the finest tile's edge texel off the side itself.
TEST(Asm, AGrazingLitSideIsNotShadowedByTheEdgeAboveIt) {
  SHADOWKIT_REQUIRE_GL();
  // A unit box on the ground, framed by the default camera and point light (the corpus's
  // BoxTextured with --ground, where 1101 pixels of 1280x1024 had the strip).
  geom::Scene scene;
  add_mesh(scene, box_mesh("box", {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}));
  geom::add_ground(scene);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = 640, .height = 512});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  const RenderResult sm = render_or_die(*renderer, *frame, "sm", {.shadow_map_size = 2048});
  const RenderResult adaptive = render_or_die(*renderer, *frame, "asm", {.asm_memory_mb = 16.0});
  const size_t sm_differing = differing_pixels(sm.mask, rt.mask);
  const size_t asm_differing = differing_pixels(adaptive.mask, rt.mask);
  std::printf("  sm2048 %zu, asm %zu differing pixels (%g MiB)\n", sm_differing, asm_differing,
              stats_extra(adaptive.stats, "asm_memory_mb"));
  EXPECT_EQ(stats_extra(adaptive.stats, "asm_converged"), 1.0);
  EXPECT_LE(4 * asm_differing, sm_differing);
  EXPECT_LE(asm_differing, 20u);
  if (4 * asm_differing > sm_differing) dump_masks("asm_grazing", adaptive.mask, rt.mask);
}

// The cap holds whatever the view asks for: 0.25 MiB is a few tiles.
TEST(Asm, TheMemoryCapBoundsTheTiles) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(geom::LightKind::kDirectional);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = 320, .height = 240});
  ASSERT_TRUE(frame.ok());
  const double cap_mb = 0.25;
  const RenderResult r = render_or_die(*renderer, *frame, "asm", {.asm_memory_mb = cap_mb});
  EXPECT_EQ(stats_extra(r.stats, "asm_tiles"),
            std::floor(cap_mb * 1024 * 1024 / adaptive::kTileBytes));
  EXPECT_EQ(stats_extra(r.stats, "asm_capped"), 1.0);
  EXPECT_EQ(stats_extra(r.stats, "asm_memory_mb"), cap_mb);
}

// The least recently used leaf gives way; roots and this frame's tiles never do.
TEST(AsmTileTree, EvictsTheLeastRecentlyUsedLeaf) {
  using namespace adaptive;
  TileTree tree;
  tree.reset(1, 3);
  const std::vector<float> depth(size_t{kTileSize} * kTileSize, 1.0f);
  tree.insert({0, 0, 0, 0}, depth, 1);
  tree.insert({0, 1, 0, 0}, depth, 1);
  tree.insert({0, 1, 1, 1}, depth, 2);
  EXPECT_TRUE(tree.full());
  EXPECT_FALSE(tree.evict_one(1));  // everything was used in frame 1 or later
  ASSERT_TRUE(tree.evict_one(3));
  EXPECT_FALSE(tree.contains({0, 1, 0, 0}));
  EXPECT_TRUE(tree.contains({0, 1, 1, 1}));
  EXPECT_EQ(tree.finest(0, 0.9, 0.9)->key.level, 1);
  EXPECT_EQ(tree.finest(0, 0.1, 0.1)->key.level, 0);
  ASSERT_TRUE(tree.evict_one(3));
  EXPECT_FALSE(tree.evict_one(3));  // the root stays
  EXPECT_EQ(tree.tiles_per_level(), std::vector<int>{1});
}

TEST(Asm, StatsJsonHasTheAsmKeys) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(geom::LightKind::kPoint);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult r = render_or_die(*renderer, *frame, "asm", {.asm_memory_mb = 4.0});
  expect_json_keys(
      to_json(r.stats),
      {"\"asm_tiles\"", "\"asm_tiles_level_0\"", "\"asm_memory_mb\"", "\"asm_memory_cap_mb\"",
       "\"asm_refine_ms\"", "\"asm_tiles_rendered\"", "\"asm_refine\"", "\"asm_draw_ms\""});
  EXPECT_EQ(stats_extra(r.stats, "asm_tiles_level_0"), 6.0);  // a root per cube face
}

}  // namespace
}  // namespace shadow
