// SPDX-License-Identifier: GPL-3.0-or-later
// The headless context and the shared frame machinery.
#include <gtest/gtest.h>

#include "render_test_support.hpp"
#include "shadow/frame.hpp"
#include "shadow/method.hpp"

namespace shadow {
namespace {

TEST(Context, Gl45CoreWithTimerQueries) {
  SHADOWKIT_REQUIRE_GL();
  const ContextInfo& info = testing::shared_context()->info();
  EXPECT_FALSE(info.renderer.empty());
  EXPECT_NE(info.version.find("4."), std::string::npos) << info.version;
  EXPECT_TRUE(info.timer_query);
}

TEST(Context, NoPlatformIsAClearError) {
  auto context = Context::create({.try_device_platform = false, .try_surfaceless = false});
  ASSERT_FALSE(context.ok());
  EXPECT_NE(context.error().message.find("headless OpenGL"), std::string::npos);
}

TEST(Registry, NamesAreUniqueAndFindable) {
  EXPECT_GE(methods().size(), 4u);
  for (const MethodEntry& entry : methods()) {
    EXPECT_EQ(find_method(entry.name), &entry);
    EXPECT_NE(method_names().find(entry.name), std::string::npos);
  }
  EXPECT_EQ(find_method("no-such-method"), nullptr);
}

TEST(Frame, UnknownCameraListsTheValidNames) {
  const geom::Scene scene = testing::cube_over_floor(geom::LightKind::kPoint);
  auto frame = make_frame(scene, {.camera = "nope"});
  ASSERT_FALSE(frame.ok());
  EXPECT_NE(frame.error().message.find("'overview'"), std::string::npos);
  EXPECT_TRUE(make_frame(scene, {.camera = "1"}).ok());
}

TEST(Frame, SceneWithoutCameraOrLightIsFramed) {
  geom::Scene scene;
  testing::add_mesh(scene, testing::box_mesh("box", {10, 10, 10}, {12, 11, 13}));
  auto frame = make_frame(scene, {.width = 64, .height = 48});
  ASSERT_TRUE(frame.ok());
  // The box centre is in front of the camera, and the light is above it.
  const glm::dvec4 centre = camera_from_world(*frame) * glm::dvec4(11, 10.5, 11.5, 1);
  EXPECT_LT(centre.z, 0.0);
  EXPECT_GT(frame->light.position.y, 11.0);
}

TEST(Renderer, UnknownMethodListsTheValidOnes) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = testing::cube_over_floor(geom::LightKind::kPoint);
  auto renderer = Renderer::create(*testing::shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = 32, .height = 24});
  ASSERT_TRUE(frame.ok());
  auto result = renderer->render(*frame, {.method = "bogus"});
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("sv-zfail"), std::string::npos);
}

}  // namespace
}  // namespace shadow
