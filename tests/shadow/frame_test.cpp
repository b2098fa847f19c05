// SPDX-License-Identifier: GPL-3.0-or-later
// make_frame's camera and light overrides: where they land in the Frame, and the
// combinations that are errors. No GL needed.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "render_test_support.hpp"
#include "shadow/frame.hpp"

namespace shadow {
namespace {

constexpr double kEps = 1e-9;

glm::dvec3 eye_of(const Frame& frame) {
  return glm::dvec3(frame.camera.world_from_camera[3]);
}

// The camera's -Z and +Y in world space.
glm::dvec3 forward_of(const Frame& frame) {
  return -glm::dvec3(frame.camera.world_from_camera[2]);
}
glm::dvec3 up_of(const Frame& frame) {
  return glm::dvec3(frame.camera.world_from_camera[1]);
}

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double eps = kEps) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

std::string error_of(const geom::Scene& scene, const FrameOptions& options) {
  auto frame = make_frame(scene, options);
  return frame.ok() ? std::string() : frame.error().message;
}

glm::dvec3 centre_of(const geom::Scene& scene) {
  return geom::world_bounds(scene).center();
}

geom::Scene with_light_kind(geom::LightKind kind) {
  return testing::cube_over_floor(kind);
}

TEST(FrameOverrides, CameraPositionAndLookAtLandInTheFrame) {
  const geom::Scene scene = with_light_kind(geom::LightKind::kPoint);
  auto frame =
      make_frame(scene, {.camera_position = glm::dvec3(3, 2, 1), .look_at = glm::dvec3(0, 1, 0)});
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  expect_near(eye_of(*frame), {3, 2, 1});
  expect_near(forward_of(*frame), glm::normalize(glm::dvec3(-3, -1, -1)));
  EXPECT_GT(up_of(*frame).y, 0.0);
  EXPECT_NEAR(glm::dot(up_of(*frame), forward_of(*frame)), 0.0, kEps);
  // The scene camera's lens stays: 'overview' has yfov 0.9 and znear 0.05.
  EXPECT_EQ(frame->camera.name, "overview");
  EXPECT_DOUBLE_EQ(frame->camera.yfov, 0.9);
  EXPECT_DOUBLE_EQ(frame->camera.znear, 0.05);
  const glm::dvec4 target = camera_from_world(*frame) * glm::dvec4(0, 1, 0, 1);
  EXPECT_NEAR(target.x, 0.0, kEps);
  EXPECT_NEAR(target.y, 0.0, kEps);
  EXPECT_NEAR(target.z, -std::sqrt(11.0), kEps);
}

TEST(FrameOverrides, EitherCameraFlagAloneKeepsTheOtherEnd) {
  const geom::Scene scene = with_light_kind(geom::LightKind::kPoint);
  // A position alone looks at the bounds centre.
  auto moved = make_frame(scene, {.camera_position = glm::dvec3(-4, 3, 2)});
  ASSERT_TRUE(moved.ok()) << moved.error().message;
  expect_near(eye_of(*moved), {-4, 3, 2});
  expect_near(forward_of(*moved), glm::normalize(centre_of(scene) - glm::dvec3(-4, 3, 2)));
  // A target alone keeps the chosen camera's position ('inside_shadow', the second camera).
  auto turned = make_frame(scene, {.camera = "inside_shadow", .look_at = glm::dvec3(1, 0, 1)});
  ASSERT_TRUE(turned.ok()) << turned.error().message;
  expect_near(eye_of(*turned), {0.05, 0.6, 0.1});
  expect_near(forward_of(*turned), glm::normalize(glm::dvec3(0.95, -0.6, 0.9)));
  EXPECT_DOUBLE_EQ(turned->camera.znear, 0.02);
}

TEST(FrameOverrides, TheFramingCameraKeepsItsLens) {
  geom::Scene scene;
  testing::add_mesh(scene, testing::box_mesh("box", {0, 0, 0}, {2, 2, 2}));
  auto framed = make_frame(scene, {});
  auto moved = make_frame(scene, {.camera_position = glm::dvec3(0, 1, 9)});
  ASSERT_TRUE(framed.ok() && moved.ok());
  EXPECT_EQ(moved->camera.name, "framing");
  EXPECT_DOUBLE_EQ(moved->camera.yfov, framed->camera.yfov);
  EXPECT_DOUBLE_EQ(moved->camera.znear, framed->camera.znear);
  expect_near(forward_of(*moved), glm::normalize(glm::dvec3(1, 0, -8)));
}

// Looking straight down or up, +Y cannot be up: a level camera pitched by 90 degrees.
TEST(FrameOverrides, LookingAlongTheVerticalHasAnUp) {
  const geom::Scene scene = with_light_kind(geom::LightKind::kPoint);
  auto down =
      make_frame(scene, {.camera_position = glm::dvec3(0, 10, 0), .look_at = glm::dvec3(0, 0, 0)});
  ASSERT_TRUE(down.ok()) << down.error().message;
  expect_near(forward_of(*down), {0, -1, 0});
  expect_near(up_of(*down), {0, 0, -1});
  auto up =
      make_frame(scene, {.camera_position = glm::dvec3(1, -5, 2), .look_at = glm::dvec3(1, 3, 2)});
  ASSERT_TRUE(up.ok()) << up.error().message;
  expect_near(up_of(*up), {0, 0, 1});
}

TEST(FrameOverrides, LightPositionDirectionAndKindLandInTheFrame) {
  const geom::Scene scene = with_light_kind(geom::LightKind::kPoint);
  auto sun = make_frame(scene, {.light_kind = geom::LightKind::kDirectional,
                                .light_direction = glm::dvec3(0, -2, 0)});
  ASSERT_TRUE(sun.ok()) << sun.error().message;
  EXPECT_EQ(sun->light.kind, geom::LightKind::kDirectional);
  EXPECT_EQ(sun->light.name, "key");
  expect_near(sun->light.direction, {0, -1, 0});

  auto moved = make_frame(scene, {.light_position = glm::dvec3(1, 7, -2)});
  ASSERT_TRUE(moved.ok()) << moved.error().message;
  EXPECT_EQ(moved->light.kind, geom::LightKind::kPoint);
  expect_near(moved->light.position, {1, 7, -2});

  auto spot = make_frame(scene, {.light_kind = geom::LightKind::kSpot,
                                 .light_position = glm::dvec3(1, 7, -2),
                                 .light_direction = glm::dvec3(0, -1, 1)});
  ASSERT_TRUE(spot.ok()) << spot.error().message;
  EXPECT_EQ(spot->light.kind, geom::LightKind::kSpot);
  expect_near(spot->light.position, {1, 7, -2});
  expect_near(spot->light.direction, glm::normalize(glm::dvec3(0, -1, 1)));
}

// What a flag leaves out comes from the chosen light, or aims at the scene.
TEST(FrameOverrides, MissingLightPartsHaveDefaults) {
  const geom::Scene point = with_light_kind(geom::LightKind::kPoint);
  const glm::dvec3 from(0.7, 5.0, 0.9);  // the 'key' light
  // A point light made directional shines from where it was toward the centre.
  auto sun = make_frame(point, {.light_kind = geom::LightKind::kDirectional});
  ASSERT_TRUE(sun.ok()) << sun.error().message;
  expect_near(sun->light.direction, glm::normalize(centre_of(point) - from));
  // A point light made a spot aims at the centre from its position.
  auto spot = make_frame(point, {.light_kind = geom::LightKind::kSpot});
  ASSERT_TRUE(spot.ok()) << spot.error().message;
  expect_near(spot->light.position, from);
  expect_near(spot->light.direction, glm::normalize(centre_of(point) - from));

  // A spot keeps its aim unless it moves; moved, it turns to the centre.
  const geom::Scene spot_scene = with_light_kind(geom::LightKind::kSpot);
  const glm::dvec3 aim = spot_scene.lights[0].direction;
  auto kept = make_frame(spot_scene, {.light_kind = geom::LightKind::kSpot});
  ASSERT_TRUE(kept.ok()) << kept.error().message;
  expect_near(kept->light.direction, aim);
  EXPECT_DOUBLE_EQ(kept->light.outer_cone, 0.9);
  auto turned = make_frame(spot_scene, {.light_position = glm::dvec3(-3, 4, 0)});
  ASSERT_TRUE(turned.ok()) << turned.error().message;
  expect_near(turned->light.direction,
              glm::normalize(centre_of(spot_scene) - glm::dvec3(-3, 4, 0)));

  // A directional light keeps its direction; the framing light (a point) is overridable too.
  const geom::Scene directional = with_light_kind(geom::LightKind::kDirectional);
  auto same = make_frame(directional, {.light_kind = geom::LightKind::kDirectional});
  ASSERT_TRUE(same.ok());
  expect_near(same->light.direction, directional.lights[0].direction);
  geom::Scene bare;
  testing::add_mesh(bare, testing::box_mesh("box", {0, 0, 0}, {1, 1, 1}));
  auto framed_sun = make_frame(bare, {.light_kind = geom::LightKind::kDirectional});
  ASSERT_TRUE(framed_sun.ok()) << framed_sun.error().message;
  EXPECT_LT(framed_sun->light.direction.y, 0.0);  // the framing light is above the box
}

TEST(FrameOverrides, BadCombinationsAreErrors) {
  const geom::Scene scene = with_light_kind(geom::LightKind::kPoint);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto expect_error = [&scene](const FrameOptions& options, const std::string& part,
                               const geom::Scene* in = nullptr) {
    const std::string message = error_of(in ? *in : scene, options);
    EXPECT_NE(message.find(part), std::string::npos)
        << "'" << message << "' lacks '" << part << "'";
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  };
  expect_error({.light_direction = glm::dvec3(0, 0, 0)}, "light direction (0, 0, 0) points");
  expect_error({.light_kind = geom::LightKind::kSpot, .light_direction = glm::dvec3(nan, 0, 0)},
               "light direction (nan, 0, 0) is not finite");
  expect_error({.light_position = glm::dvec3(0, inf, 0)}, "light position (0, inf, 0)");
  expect_error({.light_direction = glm::dvec3(0, -1, 0)},
               "light 'key' (point) shines every way: a light direction needs light kind spot");
  expect_error({.light_kind = geom::LightKind::kPoint, .light_direction = glm::dvec3(0, -1, 0)},
               "a point light shines every way");
  const geom::Scene sun_scene = with_light_kind(geom::LightKind::kDirectional);
  expect_error({.light_position = glm::dvec3(0, 5, 0)}, "light 'key' (directional) has no position",
               &sun_scene);
  expect_error({.light_kind = geom::LightKind::kDirectional, .light_position = glm::dvec3(0, 5, 0)},
               "a directional light has no position");
  expect_error({.camera_position = glm::dvec3(1, 2, 3), .look_at = glm::dvec3(1, 2, 3)},
               "camera position and look-at point are both (1, 2, 3)");
  expect_error({.look_at = glm::dvec3(nan, 0, 0)}, "look-at point (nan, 0, 0) is not finite");
  expect_error({.camera_position = glm::dvec3(-inf, 0, 0)}, "camera position (-inf, 0, 0)");
  // Finite in double, beyond the float the renderer draws in: check_view's own errors.
  expect_error({.camera_position = glm::dvec3(1e39, 0, 0)}, "beyond the float range");
  expect_error({.light_position = glm::dvec3(0, 1e39, 0)}, "light 'key'");
  // A directional light has no position to become a point or spot light at.
  const geom::Scene sun = with_light_kind(geom::LightKind::kDirectional);
  expect_error({.light_kind = geom::LightKind::kPoint},
               "a point light needs a light position: light 'key' (directional) has none", &sun);
  expect_error({.light_kind = geom::LightKind::kSpot, .light_direction = glm::dvec3(0, -1, 0)},
               "a spot light needs a light position", &sun);
  EXPECT_EQ(
      error_of(sun, {.light_kind = geom::LightKind::kPoint, .light_position = glm::dvec3(0, 5, 0)}),
      "");
  // A spot at the centre has nowhere to aim by default.
  expect_error({.light_kind = geom::LightKind::kSpot, .light_position = centre_of(scene)},
               "needs a light direction");
}

}  // namespace
}  // namespace shadow
