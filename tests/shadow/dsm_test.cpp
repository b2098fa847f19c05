// SPDX-License-Identifier: GPL-3.0-or-later
// Deep shadow maps (dsm) and rt's transmittance: the compression keeps every function within
// its error; rt passes 1 - alpha through a sheet; on the foliage scene dsm's visibility is
// within 0.02 RMS of rt's in at most a quarter of the samples' memory; on the opaque sample
// scenes its mask is as close to rt's as sm's at the same resolution; every light kind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "deep/visibility_function.hpp"
#include "render_test_support.hpp"
#include "samples/scenes.hpp"
#include "shadow/frame.hpp"
#include "shadow/ray_traced.hpp"
#include "shadow/stats.hpp"

namespace shadow {
namespace {

using namespace testing;

// The samples' average before compression at `depth` (1 less every drop at or before it).
float average_at(const std::vector<deep::Step>& steps, float depth) {
  float value = 1.0f;
  for (const deep::Step& s : steps) {
    if (s.depth <= depth) value -= s.drop;
  }
  return value;
}

// Checks the compressed function against the average between, before and after every depth
// (where the average is constant): within `error`, with float rounding.
void expect_within(std::vector<deep::Step> steps, float error) {
  std::vector<deep::Step> sorted = steps;
  const std::vector<deep::Vertex> f = deep::compress_steps(sorted, error);
  std::vector<float> depths;
  for (const deep::Step& s : sorted) depths.push_back(s.depth);
  depths.erase(std::unique(depths.begin(), depths.end()), depths.end());
  std::vector<float> probes = {depths.front() - 1.0f, depths.back() + 1.0f};
  for (size_t i = 0; i + 1 < depths.size(); ++i)
    probes.push_back(0.5f * (depths[i] + depths[i + 1]));
  for (float z : probes) {
    EXPECT_NEAR(deep::evaluate(f, z), average_at(steps, z), error + 2e-5f) << "at depth " << z;
  }
}

TEST(DsmFunction, CompressionKeepsEverySampleWithinTheError) {
  uint64_t state = 12345;
  auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>((state >> 40) & 0xffffff) / 16777216.0f;
  };
  for (float error : {0.0f, 0.002f, 0.01f, 0.05f}) {
    SCOPED_TRACE(error);
    for (int trial = 0; trial < 40; ++trial) {
      // Samples of opaque and semi-transparent layers at random depths, some shared.
      const int samples = 4 + trial % 100;
      std::vector<deep::Step> steps;
      for (int s = 0; s < samples; ++s) {
        float transmittance = 1.0f;
        for (int layer = 0; layer < 1 + trial % 4; ++layer) {
          const float opacity = layer == trial % 4 ? 1.0f : uniform();
          const float depth = trial % 3 == 0 ? std::floor(uniform() * 8.0f) : 5.0f + uniform();
          steps.push_back({depth + layer, transmittance * opacity / samples});
          transmittance *= 1.0f - opacity;
        }
      }
      expect_within(steps, error);
    }
  }
}

TEST(DsmFunction, APlaneOfManySamplesCompressesToAFewSegments) {
  std::vector<deep::Step> steps;
  for (int k = 0; k < 144; ++k) {
    const double y = 0.5 + k * 0.6180339887498949;
    steps.push_back(
        {static_cast<float>(8.0 + 0.003 * (k + 0.5) / 144 + 0.001 * (y - std::floor(y))),
         1.0f / 144});
  }
  std::vector<deep::Step> copy = steps;
  EXPECT_LE(deep::compress_steps(copy, 0.01f).size(), 16u);  // measured 14 for 144 steps
  expect_within(steps, 0.01f);
  EXPECT_TRUE(deep::compress_steps(std::span<deep::Step>(), 0.01f).empty());
  EXPECT_EQ(deep::evaluate({}, 3.0f), 1.0f);
}

// A floor slab, and a one-quad sheet 1 over it of `material`, lit from straight above.
geom::Scene sheet_over_floor(geom::LightKind kind, geom::Material material, float height = 1.0f) {
  geom::Scene scene;
  add_mesh(scene, box_mesh("floor", {-4, -0.2, -4}, {4, 0, 4}));
  geom::Mesh sheet;
  sheet.name = "sheet";
  sheet.positions = {{-1, height, -1}, {1, height, -1}, {1, height, 1}, {-1, height, 1}};
  sheet.indices = {0, 2, 1, 0, 3, 2};
  const glm::vec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (uint32_t i : sheet.indices) sheet.uvs.push_back(uv[i]);
  sheet.face_materials = {0, 0};
  scene.materials.push_back(material);
  add_mesh(scene, sheet);
  scene.lights.push_back({.kind = kind,
                          .position = {0.0, 5.0, 0.0},
                          .direction = {0.0, -1.0, 0.0},
                          .inner_cone = 0.7,
                          .outer_cone = 0.9});
  scene.cameras.push_back(look_at("overview", {0.0, 4.0, 3.5}, {0.0, 0.0, 0.0}));
  return scene;
}

// Probes on the floor: under the sheet's middle and far outside it.
SurfaceBuffer floor_probes(std::vector<glm::vec3> points) {
  SurfaceBuffer s{.width = static_cast<int>(points.size()), .height = 1};
  s.covered.assign(points.size(), 1);
  s.normal.assign(points.size(), glm::vec3(0, 1, 0));
  s.position = std::move(points);
  return s;
}

TEST(RtTransmittance, ASheetOfAlphaPassesOneMinusAlpha) {
  for (geom::LightKind kind :
       {geom::LightKind::kPoint, geom::LightKind::kSpot, geom::LightKind::kDirectional}) {
    SCOPED_TRACE(kind_name(kind));
    for (double alpha : {0.3, 0.6}) {
      const geom::Scene scene = sheet_over_floor(
          kind, {.base_color_factor = {1, 1, 1, alpha}, .alpha_mode = geom::AlphaMode::kBlend});
      const ShadowTrace traced =
          trace_shadows(scene, scene.lights[0], floor_probes({{0.2f, 0.0f, -0.3f}, {3, 0, 3}}));
      EXPECT_NEAR(traced.visibility.values[0], 1.0 - alpha, 1e-6);
      EXPECT_EQ(traced.mask.pixels[0], alpha > 0.5 ? kMaskShadowed : kMaskLit);
      EXPECT_EQ(traced.visibility.values[1], 1.0f);
    }
  }
}

TEST(RtTransmittance, MaskCutoutsAndOpaqueMaterials) {
  // A 2x2 alpha texture: holes at the top-left and bottom-right texels (uv (0, 0) top left).
  geom::Material mask{.base_color_texture = {.image = 0}, .alpha_mode = geom::AlphaMode::kMask};
  geom::Scene scene = sheet_over_floor(geom::LightKind::kDirectional, mask);
  scene.images.push_back(
      {.width = 2,
       .height = 2,
       .rgba = {255, 255, 255, 0, 255, 255, 255, 255, 255, 255, 255, 100, 255, 255, 255, 255}});
  // uv = ((x + 1) / 2, (z + 1) / 2): texel (0, 0) at x, z < 0; (1, 1) at x, z > 0.
  const SurfaceBuffer probes =
      floor_probes({{-0.5f, 0, -0.5f}, {0.5f, 0, -0.5f}, {-0.5f, 0, 0.5f}, {0.5f, 0, 0.5f}});
  const ShadowTrace traced = trace_shadows(scene, scene.lights[0], probes);
  EXPECT_EQ(traced.visibility.values, (std::vector<float>{1.0f, 0.0f, 1.0f, 0.0f}));
  // Alpha 100/255 is below the cutoff 0.5: a hole, as alpha 0 is.
  scene.materials[0].alpha_mode = geom::AlphaMode::kOpaque;
  EXPECT_EQ(trace_shadows(scene, scene.lights[0], probes).visibility.values,
            (std::vector<float>(4, 0.0f)));
}

// The eye sees through a MASK material's cut-outs as rt's rays do: a sheet whose alpha is
// under its cutoff leaves the mask of the floor alone, in the G-buffer's frame and in the
// forward frame; above the cutoff it covers pixels. With a 2x2 alpha texture, the holes
// show the floor under them.
TEST(DsmEyeView, CutOutsAreSeenThrough) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene floor_alone =
      sheet_over_floor(geom::LightKind::kSpot, {.alpha_mode = geom::AlphaMode::kMask});
  floor_alone.instances.pop_back();
  auto mask_of = [](const geom::Scene& scene, const std::string& method) {
    auto renderer = Renderer::create(*shared_context(), scene);
    EXPECT_TRUE(renderer.ok());
    auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
    EXPECT_TRUE(frame.ok());
    return render_or_die(*renderer, *frame, method).mask;
  };
  const Mask floor_rt = mask_of(floor_alone, "rt");
  for (const double alpha : {0.2, 0.8}) {
    SCOPED_TRACE(alpha);
    const geom::Scene scene = sheet_over_floor(
        geom::LightKind::kSpot,
        {.base_color_factor = {1, 1, 1, alpha}, .alpha_mode = geom::AlphaMode::kMask});
    const Mask rt = mask_of(scene, "rt");
    if (alpha < 0.5) {
      EXPECT_EQ(differing_pixels(rt, floor_rt), 0u);
      // The forward frame's depth pass cuts out the same fragments (sm casts it opaque).
      EXPECT_EQ(mask_of(scene, "none").pixels, mask_of(floor_alone, "none").pixels);
    } else {
      EXPECT_GT(differing_pixels(rt, floor_rt), 1000u);
    }
  }
  geom::Scene holes =
      sheet_over_floor(geom::LightKind::kSpot,
                       {.base_color_texture = {.image = 0}, .alpha_mode = geom::AlphaMode::kMask});
  holes.images.push_back(
      {.width = 2,
       .height = 2,
       .rgba = {255, 255, 255, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0}});
  const Mask with_holes = mask_of(holes, "rt");
  // Through the two holes the eye sees the floor, mostly in the shadow of the opaque texels
  // beside them, where the solid sheet shows its lit top: about half its pixels change.
  const Mask solid = mask_of(sheet_over_floor(geom::LightKind::kSpot, {}), "rt");
  size_t sheet_pixels = 0, changed = 0;
  for (size_t i = 0; i < solid.pixels.size(); ++i) {
    if (solid.pixels[i] == floor_rt.pixels[i]) continue;
    ++sheet_pixels;
    changed += with_holes.pixels[i] != solid.pixels[i];
  }
  std::printf("  %zu of the sheet's %zu pixels changed by its holes\n", changed, sheet_pixels);
  EXPECT_GT(sheet_pixels, 1000u);
  EXPECT_GT(changed, sheet_pixels / 4);
  EXPECT_LT(changed, 3 * sheet_pixels / 4);
}

MethodOptions small_dsm(int size = 128, int samples = 4) {
  return {.dsm_size = size, .dsm_samples = samples};
}

class DsmLights : public ::testing::TestWithParam<geom::LightKind> {};

// Every light kind: the deep map's faces and depths give 1 - alpha under a sheet, 1 outside,
// through the renderer's GPU lookup as rt gives it.
TEST_P(DsmLights, SheetVisibilityMatchesRt) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = sheet_over_floor(
      GetParam(), {.base_color_factor = {1, 1, 1, 0.4}, .alpha_mode = geom::AlphaMode::kBlend});
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  const RenderResult dsm = render_or_die(*renderer, *frame, "dsm", small_dsm());
  EXPECT_EQ(stats_extra(dsm.stats, "dsm_faces"), GetParam() == geom::LightKind::kPoint ? 6 : 1);
  const VisibilityError error = visibility_error(dsm.visibility, rt.visibility);
  size_t behind_sheet = 0;
  for (size_t i = 0; i < rt.visibility.values.size(); ++i) {
    behind_sheet += std::abs(rt.visibility.values[i] - 0.6f) < 1e-3f;
  }
  std::printf("  %-12s RMS %.4f, largest %.3f; %zu pixels behind the sheet\n",
              kind_name(GetParam()), error.rms, error.max, behind_sheet);
  EXPECT_GT(behind_sheet, 500u);
  EXPECT_LT(error.rms, 0.03);
  EXPECT_EQ(dsm.stats.counts.shadowed, 0u);  // 0.6 of the light is lit
}

// The opaque sample scenes' close views: dsm's mask differs from rt's in no more pixels than
// sm's at the same resolution (measured at 256 with 4x4 samples: 10-75% fewer on every view,
// its functions filtered over the samples instead of one depth per texel). It is not equal to
// sm's mask: they differ by about as many pixels as sm differs from rt.
TEST_P(DsmLights, OpaqueScenesDifferFromRtNoMoreThanShadowMaps) {
  SHADOWKIT_REQUIRE_GL();
  size_t dsm_total = 0, sm_total = 0;
  auto visit = [&](const std::string&, Renderer& renderer, const Frame& frame,
                   const std::string& view) {
    const RenderResult rt = render_or_die(renderer, frame, "rt");
    const RenderResult sm = render_or_die(renderer, frame, "sm", {.shadow_map_size = 256});
    const RenderResult dsm = render_or_die(renderer, frame, "dsm", small_dsm(256, 4));
    const size_t sm_differing = differing_pixels(sm.mask, rt.mask);
    const size_t dsm_differing = differing_pixels(dsm.mask, rt.mask);
    std::printf("  %-26s sm256 %4zu  dsm256 %4zu differing from rt, %4zu from sm\n", view.c_str(),
                sm_differing, dsm_differing, differing_pixels(dsm.mask, sm.mask));
    if (dsm_differing > sm_differing) dump_masks(view + "_dsm", dsm.mask, rt.mask);
    EXPECT_LE(dsm_differing, sm_differing + kWidth * kHeight / 500);
    dsm_total += dsm_differing;
    sm_total += sm_differing;
  };
  for_each_sample_view(GetParam(), visit, "close");
  EXPECT_LE(dsm_total, sm_total);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, DsmLights, every_light_kind(), LightKindName());

// The goal at the defaults (768 texels, 10x10 samples, error 0.01): the foliage
// scene's visibility within 0.02 RMS of rt's, in at most a quarter of the samples' memory.
TEST(Dsm, FoliageWithinTwoHundredthsOfRtInAQuarterOfTheMemory) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = samples::make_foliage();
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  const RenderResult dsm = render_or_die(*renderer, *frame, "dsm");
  const VisibilityError error = visibility_error(dsm.visibility, rt.visibility);
  const double ratio = stats_extra(dsm.stats, "dsm_memory_ratio");
  std::printf(
      "  foliage: RMS %.4f, largest %.3f; memory %.3f of the samples'; %.2f vertices "
      "per function (max %g); build %.0f ms\n",
      error.rms, error.max, ratio, stats_extra(dsm.stats, "dsm_vertices_mean"),
      stats_extra(dsm.stats, "dsm_vertices_max"), stats_extra(dsm.stats, "dsm_build_ms"));
  RecordProperty("foliage_rms", std::to_string(error.rms));
  EXPECT_LE(error.rms, 0.02);
  EXPECT_LE(ratio, 0.25);
  // Shadows of every kind: through sheets (fractions), under leaves (none).
  size_t fractional = 0;
  for (float v : rt.visibility.values) fractional += v > 0.05f && v < 0.95f;
  EXPECT_GT(fractional, static_cast<size_t>(kWidth * kHeight / 20));
}

TEST(Dsm, StatsJsonHasTheDsmKeysAndTheMapIsKept) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(geom::LightKind::kSpot);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult first = render_or_die(*renderer, *frame, "dsm", small_dsm(64, 2));
  const RenderResult second = render_or_die(*renderer, *frame, "dsm", small_dsm(64, 2));
  expect_json_keys(to_json(second.stats),
                   {"\"dsm_size\"", "\"dsm_samples\"", "\"dsm_error\"", "\"dsm_faces\"",
                    "\"dsm_functions\"", "\"dsm_vertices_mean\"", "\"dsm_vertices_max\"",
                    "\"dsm_memory_bytes\"", "\"dsm_uncompressed_bytes\"", "\"dsm_memory_ratio\"",
                    "\"dsm_build_ms\"", "\"dsm_lookup_ms\"", "\"dsm_built\""});
  EXPECT_EQ(stats_extra(first.stats, "dsm_built"), 1.0);
  EXPECT_EQ(stats_extra(second.stats, "dsm_built"), 0.0);  // same light: the map is kept
  EXPECT_EQ(stats_extra(second.stats, "dsm_samples"), 4.0);
  EXPECT_EQ(second.mask.pixels, first.mask.pixels);
  EXPECT_GT(second.stats.counts.shadowed, 100u);
  // An opaque scene: every sample's function is one step, so every texel's average has at
  // most one jump per sample.
  EXPECT_LE(stats_extra(second.stats, "dsm_vertices_max"), 2.0 * 4.0);
}

}  // namespace
}  // namespace shadow
