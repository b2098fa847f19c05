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

// Each view of the map draws only the casters it can see, and a view with none keeps the
// clear it still holds. A receiver that casts nothing (Casters::kValid: an open sheet) can
// lie in such a view: a spot light before the cube shadows the sheet behind it; moved
// between the cube and the sheet, its view holds no caster, and must be clear again. Every
// frame gives the mask a new renderer gives.
// A cube at x = 3 and an open sheet at x = 10 facing it, a light of `kind` at the origin
// shining along +x, a camera on both.
geom::Scene cube_and_sheet(geom::LightKind kind) {
  geom::Scene scene;
  add_mesh(scene, box_mesh("cube", {2.5, -0.5, -0.5}, {3.5, 0.5, 0.5}));
  geom::Mesh sheet;
  sheet.name = "sheet";
  sheet.positions = {{10, -4, -4}, {10, -4, 4}, {10, 4, 4}, {10, 4, -4}};
  sheet.indices = {0, 1, 2, 0, 2, 3};
  add_mesh(scene, sheet);
  geom::Light light;
  light.kind = kind;
  light.direction = {1.0, 0.0, 0.0};
  light.outer_cone = 0.6;
  light.inner_cone = 0.5;
  scene.lights.push_back(light);
  scene.cameras.push_back(look_at("view", {4.0, 1.0, 6.0}, {10.0, 0.0, 0.0}));
  return scene;
}

// A point light between the cube and a receiver that casts nothing (Casters::kValid): its
// one map looks at the cube, away from the sheet, which lies behind the map's light and is
// lit, as rt has it.
TEST(ShadowMap, APointLightsOneMapLightsWhatLiesBehindIt) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene = cube_and_sheet(geom::LightKind::kPoint);
  scene.lights[0].position = {6.0, 0.0, 0.0};
  auto renderer = Renderer::create(*shared_context(), scene, Casters::kValid);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult sm = render_or_die(*renderer, *frame, "sm", {.shadow_map_size = 512});
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  EXPECT_EQ(stats_extra(sm.stats, "shadow_map_views"), 1.0);
  EXPECT_EQ(count_value(rt.mask, kMaskShadowed), 0u);
  EXPECT_EQ(count_value(sm.mask, kMaskShadowed), 0u);
  EXPECT_GT(count_value(sm.mask, kMaskLit), 1000u);
}

TEST(ShadowMap, ViewsThatSeeNoCasterAreClear) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_and_sheet(geom::LightKind::kSpot);
  auto renderer = Renderer::create(*shared_context(), scene, Casters::kValid);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  size_t shadowed[2] = {0, 0};
  for (int step = 0; step < 4; ++step) {
    SCOPED_TRACE(step);
    frame->light.position = step % 2 == 0 ? glm::dvec3(0.0, 0.0, 0.0) : glm::dvec3(6.0, 0.0, 0.0);
    const RenderResult kept = render_or_die(*renderer, *frame, "sm", {.shadow_map_size = 512});
    auto fresh = Renderer::create(*shared_context(), scene, Casters::kValid);
    ASSERT_TRUE(fresh.ok());
    const RenderResult once = render_or_die(*fresh, *frame, "sm", {.shadow_map_size = 512});
    EXPECT_EQ(differing_pixels(kept.mask, once.mask), 0u);
    shadowed[step % 2] = count_value(kept.mask, kMaskShadowed);
  }
  EXPECT_GT(shadowed[0], 100u);  // the cube's shadow on the sheet
  EXPECT_EQ(shadowed[1], 0u);    // the light between them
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
