// SPDX-License-Identifier: GPL-3.0-or-later
// The Chan-Durand hybrid against the Embree reference and z-fail: hand-built scenes, every
// sample scene with every light kind and camera, the eye inside a shadow volume, the
// statistics, the classification picture, and how the shadow-map resolution matters.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "render_test_support.hpp"
#include "samples/scenes.hpp"
#include "shadow/frame.hpp"
#include "shadow/renderer.hpp"

namespace shadow {
namespace {

using namespace testing;
constexpr double kBudget = 0.001;  // at most 0.1% of pixels may differ
constexpr int kMapSize = 512;      // the shadow map for the correctness budget

MethodOptions hybrid_options(int map_size = kMapSize, Viz viz = Viz::kNone,
                             HybridMask mask = HybridMask::kAuto) {
  MethodOptions options;
  options.shadow_map_size = map_size;
  options.viz = viz;
  options.hybrid_mask = mask;
  return options;
}

constexpr size_t budget_pixels(double budget = kBudget) {
  return static_cast<size_t>(budget * kWidth * kHeight);
}

// Pixels where the hybrid differs from `truth`, split by who decided them: the shadow map
// (Figure 6's red and blue) or the volumes (black and green), read from --viz silhouette.
struct Differences {
  size_t by_map = 0;
  size_t by_volumes = 0;
};

Differences differences_by_class(const RenderResult& viz, const Mask& truth) {
  Differences d;
  for (size_t i = 0; i < truth.pixels.size(); ++i) {
    if (viz.mask.pixels[i] == truth.pixels[i]) continue;
    const uint8_t* rgb = &viz.image.pixels[4 * i];
    const bool volume_class = rgb[0] < 40 && (rgb[1] < 10 || rgb[1] > 200) && rgb[2] < 60;
    ++(volume_class ? d.by_volumes : d.by_map);
  }
  return d;
}

class HybridLights : public ::testing::TestWithParam<geom::LightKind> {};

TEST_P(HybridLights, MatchesRayTracedReferenceAndZFail) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(GetParam());
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
  for (const char* camera : {"overview", "inside_shadow"}) {
    SCOPED_TRACE(camera);
    auto frame = make_frame(scene, {.width = kWidth, .height = kHeight, .camera = camera});
    ASSERT_TRUE(frame.ok());
    const RenderResult rt = render_or_die(*renderer, *frame, "rt");
    ASSERT_GT(count_value(rt.mask, kMaskShadowed), 100u);
    const RenderResult zfail = render_or_die(*renderer, *frame, "sv-zfail");
    const RenderResult hybrid = render_or_die(*renderer, *frame, "hybrid", hybrid_options());
    EXPECT_LE(differing_pixels(hybrid.mask, rt.mask), budget_pixels());
    EXPECT_LE(differing_pixels(hybrid.mask, zfail.mask), budget_pixels());
    dump_masks(std::string("hybrid_") + kind_name(GetParam()) + "_" + camera, hybrid.mask, rt.mask);
    // The shadow edges went through the volumes, not the map.
    EXPECT_GT(stats_extra(hybrid.stats, "silhouette_pixels"), 0.0);
    EXPECT_GT(hybrid.stats.stencil_updates, 0u);
    // Both ways of confining the volumes to silhouette pixels decide the same pixels.
    for (HybridMask mask : {HybridMask::kCompute, HybridMask::kStencil}) {
      const RenderResult variant =
          render_or_die(*renderer, *frame, "hybrid", hybrid_options(kMapSize, Viz::kNone, mask));
      EXPECT_LE(differing_pixels(variant.mask, rt.mask), budget_pixels());
      EXPECT_LE(differing_pixels(variant.mask, hybrid.mask), budget_pixels(0.0005));
      EXPECT_EQ(stats_extra(variant.stats, "silhouette_pixels"),
                stats_extra(hybrid.stats, "silhouette_pixels"));
    }
    // cc-hybrid: the same classification, CC's clamped volumes at the silhouette pixels.
    const RenderResult clamped = render_or_die(*renderer, *frame, "cc-hybrid", hybrid_options());
    EXPECT_LE(differing_pixels(clamped.mask, rt.mask), budget_pixels());
    EXPECT_LE(differing_pixels(clamped.mask, hybrid.mask), budget_pixels(0.0005));
    EXPECT_GT(stats_extra(clamped.stats, "intervals_per_caster"), 0.0);  // the volumes were CC's
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, HybridLights, every_light_kind(), LightKindName());

// Every sample scene, light kind and camera. The volumes must decide their pixels as z-fail
// does (up to 0.05%: ties where the compute test and the GL rasterizer part ways). The map
// decides the rest; the default classification misses light gaps narrower than a texel (the
// corridor's lattice roof, the tree's twigs: the paper's Figure 9 the other way round), so
// the 0.1% holds for cubes, cage and tree with the point light and every view stays
// within 1.25% (the corridor's roof from inside, directional: 198 of 19200 pixels, all rt-lit
// gaps the map calls shadowed; 175 with the slope-scaled bias the midpoint map replaced,
// which also called some shadowed walls lit: GrazingLightUnderTheRoofIsNotLitByBias); with
// --hybrid-gaps every view is within 0.1% of rt and of sv-zfail. Per-view numbers are
// printed.
TEST(Hybrid, EverySampleSceneLightAndCameraMatchesReference) {
  SHADOWKIT_REQUIRE_GL();
  const std::set<std::string> strict = {"cubes", "cage", "tree"};
  size_t within_budget = 0, within_with_gaps = 0, views = 0;
  for (geom::LightKind kind :
       {geom::LightKind::kPoint, geom::LightKind::kSpot, geom::LightKind::kDirectional}) {
    for_each_sample_view(kind, [&](const std::string& scene_name, Renderer& renderer,
                                   const Frame& frame, const std::string& view) {
      const RenderResult rt = render_or_die(renderer, frame, "rt");
      const RenderResult zfail = render_or_die(renderer, frame, "sv-zfail");
      const RenderResult viz =
          render_or_die(renderer, frame, "hybrid", hybrid_options(kMapSize, Viz::kSilhouette));
      MethodOptions gaps = hybrid_options(kMapSize, Viz::kSilhouette);
      gaps.hybrid_gaps = true;
      const RenderResult exact = render_or_die(renderer, frame, "hybrid", gaps);
      const size_t vs_rt = differing_pixels(viz.mask, rt.mask);
      const size_t exact_vs_rt = differing_pixels(exact.mask, rt.mask);
      const Differences vs_zfail = differences_by_class(viz, zfail.mask);
      const Differences exact_vs_zfail = differences_by_class(exact, zfail.mask);
      EXPECT_LE(vs_zfail.by_volumes, budget_pixels(0.0005)) << scene_name;
      EXPECT_LE(vs_rt, budget_pixels(0.0125)) << scene_name;
      if (strict.count(scene_name) && kind == geom::LightKind::kPoint) {
        EXPECT_LE(vs_rt, budget_pixels()) << scene_name;
        EXPECT_LE(vs_zfail.by_map + vs_zfail.by_volumes, budget_pixels()) << scene_name;
      }
      EXPECT_LE(exact_vs_rt, budget_pixels()) << scene_name << " --hybrid-gaps";
      EXPECT_LE(exact_vs_zfail.by_map + exact_vs_zfail.by_volumes, budget_pixels())
          << scene_name << " --hybrid-gaps";
      // Gaps only ever hand more pixels to the volumes.
      EXPECT_GE(stats_extra(exact.stats, "silhouette_pixels"),
                stats_extra(viz.stats, "silhouette_pixels"));
      ++views;
      within_budget += vs_rt <= budget_pixels() ? 1 : 0;
      within_with_gaps += exact_vs_rt <= budget_pixels() ? 1 : 0;
      dump_masks("hybrid_" + view, viz.mask, rt.mask);
      std::printf(
          "  %-34s vs rt %3zu, vs z-fail %3zu by the map + %zu by volumes; --hybrid-gaps "
          "vs rt %3zu\n",
          view.c_str(), vs_rt, vs_zfail.by_map, vs_zfail.by_volumes, exact_vs_rt);
    });
  }
  std::printf("  %zu of %zu views within 0.1%% of rt with a %d map, %zu with --hybrid-gaps\n",
              within_budget, views, kMapSize, within_with_gaps);
}

// The corridor's wall right under its roof, lit at a grazing angle by the directional
// light and seen from high up (scripts/random-views.py --seed 53): a slope-scaled depth bias
// on the map pushed the roof's steep faces past the wall, and the map "proved" 605 of 19200
// pixels lit where rt has shadow. The midpoint comparison (hybrid_classify.comp) needs no
// bias; the volumes decide the rest.
TEST(Hybrid, GrazingLightUnderTheRoofIsNotLitByBias) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = samples::find_scene("corridor")->make(geom::LightKind::kDirectional);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const glm::dvec3 eye(4.142, 5.955, 9.677);
  const glm::dvec3 back(0.16578, 0.34678, 0.92318);
  frame->camera.world_from_camera =
      glm::inverse(glm::lookAt(eye, eye - 10.0 * back, glm::dvec3(0.0, 1.0, 0.0)));
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  ASSERT_GT(count_value(rt.mask, kMaskShadowed), budget_pixels(0.5));  // mostly in shadow
  for (int size : {256, 1024}) {
    const RenderResult hybrid = render_or_die(*renderer, *frame, "hybrid", hybrid_options(size));
    const size_t differing = differing_pixels(hybrid.mask, rt.mask);
    std::printf("  grazing wall, map %4d: differing from rt %zu\n", size, differing);
    EXPECT_LE(differing, budget_pixels()) << "map " << size;
  }
}

// The paper's Figures 9 and 11: a coarser map makes more silhouette pixels (more work for the
// volumes) and misses small features; a finer one fewer. Printed for the record; the
// silhouette fraction has to fall as the map grows, and every size stays near rt.
TEST(Hybrid, ShadowMapResolutionTradesSilhouettePixelsForAccuracy) {
  SHADOWKIT_REQUIRE_GL();
  const samples::SceneEntry* cage = samples::find_scene("cage");
  ASSERT_NE(cage, nullptr);
  const geom::Scene scene = cage->make(geom::LightKind::kPoint);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = 320, .height = 240});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  double previous_fraction = 1.0;
  for (int size : {256, 512, 1024, 2048}) {
    const RenderResult hybrid = render_or_die(*renderer, *frame, "hybrid", hybrid_options(size));
    const double fraction = stats_extra(hybrid.stats, "silhouette_fraction");
    const size_t differing = differing_pixels(hybrid.mask, rt.mask);
    std::printf("  cage 320x240, map %4d: silhouette pixels %.2f%%, differing from rt %zu\n", size,
                100.0 * fraction, differing);
    RecordProperty("map_" + std::to_string(size) + "_differing", std::to_string(differing));
    EXPECT_LT(fraction, previous_fraction) << "map " << size;
    EXPECT_LE(differing, static_cast<size_t>(0.004 * 320 * 240)) << "map " << size;
    previous_fraction = fraction;
  }
}

// The volume work is confined to silhouette pixels, and the counters say so consistently.
TEST(Hybrid, StatisticsAreConsistent) {
  SHADOWKIT_REQUIRE_GL();
  const samples::SceneEntry* cage = samples::find_scene("cage");
  ASSERT_NE(cage, nullptr);
  const geom::Scene scene = cage->make(geom::LightKind::kPoint);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult zfail = render_or_die(*renderer, *frame, "sv-zfail");
  const RenderResult computed = render_or_die(
      *renderer, *frame, "hybrid", hybrid_options(kMapSize, Viz::kNone, HybridMask::kCompute));
  const RenderResult stenciled = render_or_die(
      *renderer, *frame, "hybrid", hybrid_options(kMapSize, Viz::kNone, HybridMask::kStencil));
  for (const Stats* s : {&computed.stats, &stenciled.stats}) {
    const double silhouette = stats_extra(*s, "silhouette_pixels");
    EXPECT_GT(silhouette, 0.0);
    EXPECT_DOUBLE_EQ(stats_extra(*s, "silhouette_fraction"), silhouette / (kWidth * kHeight));
    EXPECT_LE(static_cast<double>(s->covered_pixels), silhouette);
    EXPECT_LE(s->stencil_updates, s->sv_fragments);
    // What plain z-fail would have drawn is what sv-zfail did draw.
    EXPECT_DOUBLE_EQ(stats_extra(*s, "zfail_sv_fragments"),
                     static_cast<double>(zfail.stats.sv_fragments));
    EXPECT_DOUBLE_EQ(stats_extra(*s, "zfail_overdraw"), zfail.stats.overdraw());
    EXPECT_EQ(s->volume_triangles, zfail.stats.volume_triangles);
  }
  // Compute: only the fragments at silhouette pixels exist, each one an exact test.
  EXPECT_LE(static_cast<double>(computed.stats.sv_fragments),
            stats_extra(computed.stats, "pixel_tests"));
  EXPECT_LT(computed.stats.sv_fragments, zfail.stats.sv_fragments);
  // Stencil: the rasterizer makes every fragment; the mask passes the same ones.
  EXPECT_EQ(stenciled.stats.sv_fragments, zfail.stats.sv_fragments);
  EXPECT_DOUBLE_EQ(stats_extra(stenciled.stats, "mask_passed_fragments"),
                   static_cast<double>(computed.stats.sv_fragments));
  auto has_pass = [](const Stats& s, const std::string& pass) {
    for (const auto& [name, ms] : s.gpu_ms) {
      if (name == pass) return true;
    }
    return false;
  };
  for (const char* pass : {"shadow_map", "classify", "volume_bin", "volume_raster", "shade"})
    EXPECT_TRUE(has_pass(computed.stats, pass)) << pass;
  for (const char* pass : {"shadow_map", "classify", "computation_mask", "stencil_volumes"})
    EXPECT_TRUE(has_pass(stenciled.stats, pass)) << pass;
}

// --viz silhouette paints Figure 6's four classes.
TEST(Hybrid, SilhouetteVizShowsTheFourClasses) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(geom::LightKind::kPoint);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult viz =
      render_or_die(*renderer, *frame, "hybrid", hybrid_options(kMapSize, Viz::kSilhouette));
  std::set<std::tuple<int, int, int>> colours;
  for (size_t i = 0; i + 3 < viz.image.pixels.size(); i += 4) {
    colours.emplace(viz.image.pixels[i], viz.image.pixels[i + 1], viz.image.pixels[i + 2]);
  }
  // rgba8 of hybrid_combine.comp's VIZ colours.
  for (auto rgb : {std::tuple{217, 31, 26}, std::tuple{38, 76, 230}, std::tuple{0, 0, 0},
                   std::tuple{26, 230, 51}}) {
    EXPECT_TRUE(colours.count(rgb))
        << std::get<0>(rgb) << "," << std::get<1>(rgb) << "," << std::get<2>(rgb);
  }
  // The mask is the method's, whatever the picture.
  const RenderResult plain = render_or_die(*renderer, *frame, "hybrid", hybrid_options());
  EXPECT_EQ(differing_pixels(viz.mask, plain.mask), 0u);
}

}  // namespace
}  // namespace shadow
