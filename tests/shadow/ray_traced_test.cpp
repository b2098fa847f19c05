// SPDX-License-Identifier: GPL-3.0-or-later
// The Embree reference: analytic pixels of a cube over a floor for every light kind, the
// image conventions of trace_primary, and the sample scenes end to end.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "geom/ground.hpp"
#include "geom/scene.hpp"
#include "render_test_support.hpp"
#include "samples/scenes.hpp"
#include "shadow/frame.hpp"
#include "shadow/ray_traced.hpp"
#include "shadow/renderer.hpp"

namespace {

// An axis-aligned closed box, outward.
geom::Mesh box(const glm::dvec3& lo, const glm::dvec3& hi, const std::string& name) {
  geom::Mesh mesh;
  mesh.name = name;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        mesh.positions.emplace_back(i ? hi.x : lo.x, j ? hi.y : lo.y, k ? hi.z : lo.z);
  mesh.indices = {0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5, 0, 1, 5, 0, 5, 4,
                  2, 6, 7, 2, 7, 3, 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6};
  return mesh;
}

// A floor slab (top at y = 0) and a unit cube floating with its bottom at y = 1.
geom::Scene cube_over_floor() {
  geom::Scene scene;
  scene.meshes.push_back(box({-5, -0.1, -5}, {5, 0, 5}, "floor"));
  scene.meshes.push_back(box({-0.5, 1, -0.5}, {0.5, 2, 0.5}, "cube"));
  scene.instances.push_back({.name = "floor", .mesh = 0});
  scene.instances.push_back({.name = "cube", .mesh = 1});
  return scene;
}

geom::Light light_of(geom::LightKind kind) {
  geom::Light light;
  light.kind = kind;
  light.position = {0.0, 5.0, 0.0};
  light.direction = {0.0, -1.0, 0.0};
  light.outer_cone = 0.3;
  light.inner_cone = 0.2;
  return light;
}

struct Probe {
  glm::vec3 position;
  glm::vec3 normal;
  uint8_t expected;
  const char* what;
};

shadow::SurfaceBuffer surface_of(const std::vector<Probe>& probes) {
  shadow::SurfaceBuffer surface{.width = static_cast<int>(probes.size()), .height = 1};
  for (const Probe& p : probes) {
    surface.covered.push_back(1);
    surface.position.push_back(p.position);
    surface.normal.push_back(p.normal);
  }
  return surface;
}

void expect_probes(const geom::Scene& scene, const geom::Light& light,
                   const std::vector<Probe>& probes) {
  const shadow::Mask mask = shadow::trace_shadow_mask(scene, light, surface_of(probes));
  ASSERT_EQ(mask.pixels.size(), probes.size());
  for (size_t i = 0; i < probes.size(); ++i) {
    EXPECT_EQ(int(mask.pixels[i]), int(probes[i].expected)) << probes[i].what;
  }
}

const glm::vec3 kUp(0, 1, 0), kDown(0, -1, 0), kPlusX(1, 0, 0);

TEST(RayTracedMask, PointLight) {
  expect_probes(cube_over_floor(), light_of(geom::LightKind::kPoint),
                {{{0, 0, 0}, kUp, shadow::kMaskShadowed, "floor under the cube"},
                 {{0.3f, 0, -0.2f}, kUp, shadow::kMaskShadowed, "floor under the cube, off centre"},
                 {{4, 0, 4}, kUp, shadow::kMaskLit, "floor far away"},
                 {{0, 2, 0}, kUp, shadow::kMaskLit, "cube top"},
                 {{0, 1, 0}, kDown, shadow::kMaskFacingAway, "cube bottom"},
                 {{0.5f, 1.5f, 0}, kPlusX, shadow::kMaskFacingAway, "cube side, light above it"},
                 // The light is at y = 5, so the far floor corner sees it at a grazing angle
                 // but lit; a point just outside the cube's umbra (x = 0.5 * 5/3) is lit.
                 {{0.9f, 0, 0}, kUp, shadow::kMaskLit, "floor just outside the umbra"},
                 {{0.75f, 0, 0}, kUp, shadow::kMaskShadowed, "floor just inside the umbra"}});
}

TEST(RayTracedMask, SpotLightCone) {
  // Outer cone 0.3 rad from straight down: radius 5 * tan(0.3) = 1.55 on the floor.
  expect_probes(cube_over_floor(), light_of(geom::LightKind::kSpot),
                {{{0, 0, 0}, kUp, shadow::kMaskShadowed, "floor under the cube"},
                 {{1.2f, 0, 0}, kUp, shadow::kMaskLit, "floor inside the cone, beside the shadow"},
                 {{1.7f, 0, 0}, kUp, shadow::kMaskFacingAway, "floor just outside the cone"},
                 {{4, 0, 4}, kUp, shadow::kMaskFacingAway, "floor far outside the cone"},
                 {{0, 1, 0}, kDown, shadow::kMaskFacingAway, "cube bottom"}});
}

TEST(RayTracedMask, DirectionalLight) {
  geom::Light sun = light_of(geom::LightKind::kDirectional);
  sun.direction = glm::normalize(glm::dvec3(1.0, -2.0, 0.0));
  // The cube's shadow on the floor is the footprint shifted by +x 0.5 * y: x in [0, 1.5].
  expect_probes(cube_over_floor(), sun,
                {{{0.75f, 0, 0}, kUp, shadow::kMaskShadowed, "centre of the sheared shadow"},
                 {{-0.7f, 0, 0}, kUp, shadow::kMaskLit, "floor on the light side of the cube"},
                 {{1.7f, 0, 0}, kUp, shadow::kMaskLit, "floor beyond the shadow"},
                 {{-0.5f, 1.5f, 0}, -kPlusX, shadow::kMaskLit, "cube side facing the sun"},
                 {{0.5f, 1.5f, 0}, kPlusX, shadow::kMaskFacingAway, "cube side facing away"},
                 {{4, 0, 4}, kUp, shadow::kMaskLit, "far floor: no range for a sun"}});
}

TEST(RayTracedMask, UncoveredPixelsAreBackground) {
  shadow::SurfaceBuffer surface = surface_of({{{0, 0, 0}, kUp, 0, ""}, {{4, 0, 4}, kUp, 0, ""}});
  surface.covered[0] = 0;
  const shadow::Mask mask =
      shadow::trace_shadow_mask(cube_over_floor(), light_of(geom::LightKind::kPoint), surface);
  EXPECT_EQ(mask.pixels[0], shadow::kMaskBackground);
  EXPECT_EQ(mask.pixels[1], shadow::kMaskLit);
}

// A camera at `eye` looking at `target`, +Y up unless the view is vertical.
geom::Camera camera_at(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up) {
  geom::Camera camera;
  camera.world_from_camera = glm::inverse(glm::lookAt(eye, target, up));
  camera.yfov = 0.9;
  camera.znear = 0.05;
  return camera;
}

// The pixel whose centre sees world point p (centres at x + 0.5, y + 0.5, row 0 at the top),
// nullopt when outside.
std::optional<std::array<int, 2>> pixel_of(const geom::Camera& camera, const glm::dvec3& p, int w,
                                           int h) {
  const glm::dvec3 c(glm::inverse(camera.world_from_camera) * glm::dvec4(p, 1.0));
  if (c.z >= 0.0) return std::nullopt;
  const double t = std::tan(camera.yfov * 0.5);
  const double aspect = camera.aspect.value_or(double(w) / h);
  const double ndc_x = c.x / (-c.z * t * aspect), ndc_y = c.y / (-c.z * t);
  const int x = static_cast<int>(std::floor((ndc_x + 1.0) * 0.5 * w));
  const int y = static_cast<int>(std::floor((1.0 - ndc_y) * 0.5 * h));
  if (x < 0 || y < 0 || x >= w || y >= h) return std::nullopt;
  return std::array<int, 2>{x, y};
}

TEST(TracePrimary, ImageConventions) {
  // Camera on +Z looking down -Z with +Y up: world +X is image right, +Y is image top.
  geom::Scene scene;
  scene.meshes.push_back(box({1.5, 0.5, -0.5}, {2.5, 1.5, 0.5}, "box"));
  scene.instances.push_back({.mesh = 0});
  const geom::Camera camera = camera_at({0, 0, 10}, {0, 0, 0}, {0, 1, 0});
  const int w = 64, h = 48;
  const shadow::SurfaceBuffer s = shadow::trace_primary(scene, camera, w, h);
  ASSERT_EQ(s.covered.size(), size_t(w) * h);
  size_t covered = 0, front = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      if (!s.covered[i]) continue;
      ++covered;
      EXPECT_GT(x, w / 2);
      EXPECT_LT(y, h / 2);
      // The eye sees the front face (z = 0.5) and, the box being up and right of the
      // axis, its left (x = 1.5) and bottom (y = 0.5) faces (a ray through an edge may
      // report the face behind it); normals face the eye.
      const glm::vec3 p = s.position[i], n = s.normal[i];
      EXPECT_TRUE(p.x > 1.5f - 1e-4f && p.x < 2.5f + 1e-4f && p.y > 0.5f - 1e-4f &&
                  p.y < 1.5f + 1e-4f && std::abs(p.z) < 0.5f + 1e-4f)
          << x << "," << y;
      EXPECT_GE(glm::dot(n, glm::vec3(0, 0, 10) - p), 0.0f);
      front += std::abs(p.z - 0.5f) < 1e-4f && n.z > 0.9999f;
    }
  }
  // At depth 9.5 one unit is h / (2 * 9.5 * tan(0.45)) = 5.2 pixels: the front face is
  // about 27 pixels, the side faces add a few.
  EXPECT_GT(covered, 15u);
  EXPECT_LT(covered, 60u);
  EXPECT_GT(front, covered / 2);
  // The pixel whose centre projects from the face's centre is covered and hits it there.
  const auto centre = pixel_of(camera, {2.0, 1.0, 0.5}, w, h);
  ASSERT_TRUE(centre.has_value());
  const size_t i = size_t((*centre)[1]) * w + (*centre)[0];
  ASSERT_TRUE(s.covered[i]);
  EXPECT_NEAR(s.position[i].x, 2.0f, 0.2f);
  EXPECT_NEAR(s.position[i].y, 1.0f, 0.2f);
}

TEST(TracePrimary, NearPlaneSkipsCloseGeometry) {
  geom::Scene scene;
  scene.meshes.push_back(box({-1, -1, -1}, {1, 1, 1}, "box"));
  scene.instances.push_back({.mesh = 0});
  geom::Camera camera = camera_at({0, 0, 1.5}, {0, 0, 0}, {0, 1, 0});
  const shadow::SurfaceBuffer near = shadow::trace_primary(scene, camera, 8, 8);
  EXPECT_TRUE(near.covered[4 * 8 + 4]);
  EXPECT_NEAR(near.position[4 * 8 + 4].z, 1.0f, 1e-4f);
  camera.znear = 1.0;  // the front face at depth 0.5 is clipped; the back face inside shows
  const shadow::SurfaceBuffer clipped = shadow::trace_primary(scene, camera, 8, 8);
  ASSERT_TRUE(clipped.covered[4 * 8 + 4]);
  EXPECT_NEAR(clipped.position[4 * 8 + 4].z, -1.0f, 1e-4f);
}

struct Counts {
  size_t background = 0, facing_away = 0, shadowed = 0, lit = 0;
};
Counts count(const shadow::Mask& mask) {
  Counts c;
  for (uint8_t v : mask.pixels) {
    c.background += v == shadow::kMaskBackground;
    c.facing_away += v == shadow::kMaskFacingAway;
    c.shadowed += v == shadow::kMaskShadowed;
    c.lit += v == shadow::kMaskLit;
  }
  return c;
}

TEST(RayTracedMask, CubeSceneCountsForEveryLightKind) {
  const geom::Scene scene = cube_over_floor();
  // Oblique view from above.
  const geom::Camera camera = camera_at({3, 6, 5}, {0, 0.5, 0}, {0, 1, 0});
  const int w = 96, h = 72;
  const shadow::SurfaceBuffer surface = shadow::trace_primary(scene, camera, w, h);
  for (geom::LightKind kind :
       {geom::LightKind::kPoint, geom::LightKind::kSpot, geom::LightKind::kDirectional}) {
    geom::Light light = light_of(kind);
    if (kind == geom::LightKind::kDirectional)
      light.direction = glm::normalize(glm::dvec3(1, -2, 0));
    const shadow::Mask a = shadow::trace_shadow_mask(scene, light, surface);
    const shadow::Mask b = shadow::trace_shadow_mask(scene, light, surface);
    EXPECT_EQ(a.pixels, b.pixels) << "not deterministic";
    const Counts c = count(a);
    EXPECT_EQ(c.background + c.facing_away + c.shadowed + c.lit, size_t(w) * h);
    EXPECT_GT(c.shadowed, 20u) << int(kind);
    EXPECT_GT(c.lit, 100u) << int(kind);
    EXPECT_GT(c.facing_away, 10u) << int(kind);  // cube sides (and the spot's outside)
    // Every uncovered pixel is background and nothing else is.
    for (size_t i = 0; i < a.pixels.size(); ++i) {
      EXPECT_EQ(a.pixels[i] == shadow::kMaskBackground, !surface.covered[i]);
    }
  }
}

// Self-shadowing acne would show as shadowed floor pixels: the offset must prevent it.
Counts flat_floor_counts(const glm::dvec3& offset, const shadow::RayTraceOptions& options) {
  geom::Scene scene;
  scene.meshes.push_back(box({-50, -1, -50}, {50, 0, 50}, "floor"));
  scene.instances.push_back({.mesh = 0});
  scene.cameras.push_back(camera_at({0, 3, 20}, {0, 0, 0}, {0, 1, 0}));
  scene = shadow::testing::translated(scene, offset);
  const shadow::SurfaceBuffer surface = shadow::trace_primary(scene, scene.cameras[0], 80, 60);
  geom::Light sun = light_of(geom::LightKind::kDirectional);
  sun.direction = glm::normalize(glm::dvec3(0.3, -1.0, 0.2));
  return count(shadow::trace_shadow_mask(scene, sun, surface, options));
}

TEST(RayTracedMask, FlatFloorDoesNotShadowItself) {
  const Counts c = flat_floor_counts(glm::dvec3(0.0), {});
  EXPECT_EQ(c.shadowed, 0u);
  EXPECT_GT(c.lit, 1000u);
}

// 10,000 from the origin a float's ULP is 0.001, ten times the `rt` method's offset of 1e-6
// of the diagonal: the offset counted in ULPs keeps the floor lit (it was 2,960 of 4,800
// pixels shadowed, none lit).
TEST(RayTracedMask, FlatFloorFarFromTheOriginDoesNotShadowItself) {
  for (const glm::dvec3 offset : {glm::dvec3(0.0), glm::dvec3(1e4), glm::dvec3(-3e4, 2e4, 1e5)}) {
    SCOPED_TRACE(offset.x);
    const Counts c = flat_floor_counts(offset, {.offset_scale = 1e-6});
    EXPECT_EQ(c.shadowed, 0u);
    EXPECT_GT(c.lit, 1000u);
  }
}

TEST(RayTracedMask, SampleScenesRenderAndTheirInsideShadowEyeIsInShadow) {
  for (const samples::SceneEntry& entry : samples::scenes()) {
    for (geom::LightKind kind :
         {geom::LightKind::kPoint, geom::LightKind::kSpot, geom::LightKind::kDirectional}) {
      SCOPED_TRACE(std::string(entry.name) + " light " + std::to_string(int(kind)));
      const geom::Scene scene = entry.make(kind);
      const geom::Light& light = scene.lights.at(0);
      const shadow::SurfaceBuffer surface =
          shadow::trace_primary(scene, scene.cameras.at(0), 64, 48);
      const Counts c = count(shadow::trace_shadow_mask(scene, light, surface));
      EXPECT_GT(c.shadowed, 0u);
      EXPECT_GT(c.lit, 0u);
      // The inside_shadow eye: a probe there, facing the light, is occluded.
      const geom::Camera& inside = scene.cameras.at(2);
      ASSERT_EQ(inside.name, "inside_shadow");
      const glm::vec3 eye(inside.world_from_camera[3]);
      const glm::vec3 to_light = kind == geom::LightKind::kDirectional
                                     ? glm::vec3(-light.direction)
                                     : glm::normalize(glm::vec3(light.position) - eye);
      // Not facing away, inside the cone when a spot.
      if (kind == geom::LightKind::kSpot) {
        EXPECT_GT(glm::dot(-to_light, glm::vec3(light.direction)), std::cos(light.outer_cone));
      }
      const shadow::Mask eye_mask =
          shadow::trace_shadow_mask(scene, light, surface_of({{eye, to_light, 0, ""}}));
      EXPECT_EQ(int(eye_mask.pixels[0]), int(shadow::kMaskShadowed));
    }
  }
}

// The `rt` method shoots its rays from the G-buffer's float positions, rounded to the
// coordinates' ULPs: a scene 10,000 from the origin has the shadows it has at the origin, up
// to pixels on a boundary, and no acne on its lit faces.
shadow::Mask rt_mask(const geom::Scene& scene) {
  auto renderer = shadow::Renderer::create(*shadow::testing::shared_context(), scene);
  EXPECT_TRUE(renderer.ok());
  auto frame = shadow::make_frame(
      scene, {.width = shadow::testing::kWidth, .height = shadow::testing::kHeight});
  EXPECT_TRUE(frame.ok());
  return shadow::testing::render_or_die(*renderer, *frame, "rt").mask;
}

// Measured before the offset in ULPs: 7,383 (cube over floor) and 5,402 (knot) pixels of
// 19,200 differed off the shadows' boundaries, the lit faces covered in acne; after: none.
TEST(RayTracedMethod, FarFromTheOriginMatchesTheOrigin) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene over_floor = shadow::testing::cube_over_floor(geom::LightKind::kPoint);
  const geom::Scene knot = samples::find_scene("knot")->make(std::nullopt);
  for (const geom::Scene* scene : {&over_floor, &knot}) {
    const shadow::Mask here = rt_mask(*scene);
    const shadow::Mask there = rt_mask(shadow::testing::translated(*scene, glm::dvec3(1e4)));
    shadow::testing::dump_masks("rt_far_from_origin", there, here);
    const size_t lit = shadow::testing::count_value(here, shadow::kMaskLit);
    ASSERT_GT(lit, 5000u);
    ASSERT_GT(shadow::testing::count_value(here, shadow::kMaskShadowed), 200u);
    EXPECT_EQ(shadow::testing::off_boundary(there, here, here).pixels, 0u);
    EXPECT_LE(shadow::testing::differing_pixels(there, here), lit / 100);
  }
}

// A box of 10.7 on the ground, framed by the default camera and point light (the bounds of
// the corpus's OrientationTest with --ground): the ground's side toward the eye is a strip 3
// pixels high at 1280x1024, lit at 2 degrees, and its G-buffer positions stray from its
// plane by more than the shadow ray's offset, into the ground. 502 pixels were shadowed by
// the ground's own top; sv-zfail, exact on the rasterized surface, finds them lit.
TEST(RayTracedMethod, TheFarSlantedSideOfALargeTriangleIsNotShadowedByItsOwnBlocker) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene;
  scene.meshes.push_back(box(glm::dvec3(-5.33065128, -5.33065118, -5.33065128),
                             glm::dvec3(5.33065128, 5.33065131, 5.33065128), "box"));
  scene.instances.push_back({"box", 0, glm::dmat4(1.0)});
  geom::add_ground(scene);
  auto renderer = shadow::Renderer::create(*shadow::testing::shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = shadow::make_frame(scene, {.width = 1280, .height = 1024});
  ASSERT_TRUE(frame.ok());
  const shadow::Mask rt = shadow::testing::render_or_die(*renderer, *frame, "rt").mask;
  const shadow::Mask zfail = shadow::testing::render_or_die(*renderer, *frame, "sv-zfail").mask;
  shadow::testing::dump_masks("rt_slanted_side", rt, zfail);
  ASSERT_GT(shadow::testing::count_value(zfail, shadow::kMaskShadowed), 10000u);
  std::printf("  rt and sv-zfail differ in %zu pixels\n",
              shadow::testing::differing_pixels(rt, zfail));
  EXPECT_LE(shadow::testing::differing_pixels(rt, zfail), 20u);
}

}  // namespace
