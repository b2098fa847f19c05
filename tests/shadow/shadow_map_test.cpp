// SPDX-License-Identifier: GPL-3.0-or-later
// Shadow maps against the Embree reference. Aliasing is expected, so the differences are
// reported per resolution (RecordProperty, visible in the XML and the log) under a loose
// sanity bound; higher resolution must not get much worse.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "render_test_support.hpp"
#include "samples/scenes.hpp"
#include "shadow/frame.hpp"

namespace shadow {
namespace {

// shadow::testing (render_test_support.hpp): the frame size, scenes, mask comparison.
using namespace testing;

class ShadowMapLights : public ::testing::TestWithParam<geom::LightKind> {};

TEST_P(ShadowMapLights, DifferencesFromReferencePerResolution) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(GetParam());
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  auto rt = renderer->render(*frame, {.method = "rt"});
  ASSERT_TRUE(rt.ok()) << rt.error().to_string();
  ASSERT_GT(count_value(rt->mask, kMaskShadowed), 100u);
  for (int size : {256, 512, 1024}) {
    for (bool pcf : {false, true}) {
      auto sm = renderer->render(
          *frame, {.method = "sm", .method_options = {.shadow_map_size = size, .pcf = pcf}});
      ASSERT_TRUE(sm.ok()) << sm.error().to_string();
      const size_t differing = differing_pixels(sm->mask, rt->mask);
      const double percent = 100.0 * static_cast<double>(differing) / (kWidth * kHeight);
      const std::string key = "sm" + std::to_string(size) + (pcf ? "_pcf" : "") + "_percent";
      RecordProperty(key, std::to_string(percent));
      std::printf("  sm %4d%s: %.3f%% of pixels differ from rt\n", size, pcf ? " pcf" : "    ",
                  percent);
      // Loose: a broken map (wrong matrix, no bias, flipped faces) differs by far more.
      EXPECT_LT(percent, size >= 1024 ? 2.0 : 5.0) << key;
      EXPECT_GT(count_value(sm->mask, kMaskShadowed), 100u);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, ShadowMapLights, every_light_kind(), LightKindName());

// A point light whose blockers all lie within 90 degrees of one axis gets one 2D map
// (shadow_map_views), which must shadow as the cube did: points outside its frustum see no
// blocker toward the light. Beside the blockers, the light keeps its cube.
TEST(ShadowMap, APointLightOverItsBlockersUsesOneMap) {
  SHADOWKIT_REQUIRE_GL();
  for (const double height : {40.0, 5.0}) {
    SCOPED_TRACE("light at height " + std::to_string(height));
    geom::Scene scene = cube_over_floor(geom::LightKind::kPoint);
    scene.lights[0].position.y = height;
    auto renderer = Renderer::create(*shared_context(), scene);
    ASSERT_TRUE(renderer.ok());
    auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
    ASSERT_TRUE(frame.ok());
    const RenderResult rt = render_or_die(*renderer, *frame, "rt");
    const RenderResult sm = render_or_die(*renderer, *frame, "sm", {.shadow_map_size = 1024});
    EXPECT_EQ(stats_extra(sm.stats, "shadow_map_views"), height > 10.0 ? 1.0 : 6.0);
    const double percent =
        100.0 * static_cast<double>(differing_pixels(sm.mask, rt.mask)) / (kWidth * kHeight);
    std::printf("  point light at height %g: sm 1024 differs from rt in %.3f%% of pixels\n", height,
                percent);
    EXPECT_GT(count_value(rt.mask, kMaskShadowed), 100u);
    EXPECT_LT(percent, 0.5);
  }
}

TEST(ShadowMap, SampleScenesReportedAgainstReference) {
  SHADOWKIT_REQUIRE_GL();
  for (const samples::SceneEntry& entry : samples::scenes()) {
    const geom::Scene scene = entry.make(geom::LightKind::kPoint);
    auto renderer = Renderer::create(*shared_context(), scene);
    ASSERT_TRUE(renderer.ok());
    auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
    ASSERT_TRUE(frame.ok());
    auto rt = renderer->render(*frame, {.method = "rt"});
    auto sm =
        renderer->render(*frame, {.method = "sm", .method_options = {.shadow_map_size = 1024}});
    ASSERT_TRUE(rt.ok() && sm.ok());
    const double percent =
        100.0 * static_cast<double>(differing_pixels(sm->mask, rt->mask)) / (kWidth * kHeight);
    RecordProperty(std::string(entry.name) + "_sm1024_percent", std::to_string(percent));
    std::printf("  %-9s sm 1024: %.3f%% of pixels differ from rt\n", entry.name, percent);
    EXPECT_LT(percent, 10.0) << entry.name;
  }
}

}  // namespace
}  // namespace shadow
