// SPDX-License-Identifier: GPL-3.0-or-later
// The headless context and the shared frame machinery.
#include <algorithm>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "gpu_scene.hpp"
#include "render_test_support.hpp"
#include "shadow/frame.hpp"
#include "shadow/frame_times.hpp"
#include "shadow/method.hpp"
#include "test_meshes.hpp"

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

// Views no image can come from are errors that say which number is wrong, not a silent
// default (znear 0 used to become 0.01 without a word).
TEST(Frame, DegenerateViewsAreErrors) {
  const geom::Scene good = testing::cube_over_floor(geom::LightKind::kPoint);
  auto error_of = [](const geom::Scene& scene) {
    auto frame = make_frame(scene, {.width = 64, .height = 48});
    return frame.ok() ? std::string() : frame.error().message;
  };
  EXPECT_EQ(error_of(good), "");
  geom::Scene s = good;
  s.cameras[0].yfov = 0.0;
  EXPECT_NE(error_of(s).find("yfov 0 is not an angle"), std::string::npos) << error_of(s);
  s = good;
  s.cameras[0].yfov = 3.5;
  EXPECT_NE(error_of(s).find("yfov 3.5"), std::string::npos) << error_of(s);
  for (double znear : {0.0, -1.0}) {
    s = good;
    s.cameras[0].znear = znear;
    EXPECT_NE(error_of(s).find("znear"), std::string::npos) << znear;
  }
  s = good;
  s.cameras[0].aspect = -2.0;
  EXPECT_NE(error_of(s).find("aspect ratio -2"), std::string::npos) << error_of(s);
  // Finite in double, infinite in the float the renderer draws in.
  s = good;
  s.meshes[1].positions[0].x = 1e39;
  EXPECT_NE(error_of(s).find("beyond the float range"), std::string::npos) << error_of(s);
  s = good;
  s.lights[0].position.y = 1e39;
  EXPECT_NE(error_of(s).find("light 'key'"), std::string::npos) << error_of(s);
}

TEST(Frame, IllDefinedShadowsAreWarned) {
  geom::Scene scene = testing::cube_over_floor(geom::LightKind::kPoint);
  auto warnings_of = [](const geom::Scene& s) {
    std::string all;
    for (const std::string& w : frame_warnings(s, *make_frame(s, {}))) all += w + "\n";
    return all;
  };
  EXPECT_EQ(warnings_of(scene), "");
  // The light on the cube's top face.
  scene.lights[0].position = {0.1, 2.0, 0.2};
  EXPECT_NE(warnings_of(scene).find("on the surface of 'cube'"), std::string::npos)
      << warnings_of(scene);
  // A closed outward box around both the eye and the light: a "solid room".
  geom::Scene room = testing::cube_over_floor(geom::LightKind::kPoint);
  testing::add_mesh(room, testing::box_mesh("room", {-20, -20, -20}, {20, 20, 20}));
  EXPECT_NE(warnings_of(room).find("inside the closed solid 'room'"), std::string::npos)
      << warnings_of(room);
  // A directional light has no position to be anywhere.
  room.lights[0].kind = geom::LightKind::kDirectional;
  EXPECT_EQ(warnings_of(room), "");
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

// The timed frame loop draws every method's frame without reading it back; what render()
// returns before and after it, mask and counters, is the same.
TEST(Renderer, TimedFramesLeaveEveryMethodsMaskAndStatsAlone) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = testing::cube_over_floor(geom::LightKind::kPoint);
  auto renderer = Renderer::create(*testing::shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = 40, .height = 30});
  ASSERT_TRUE(frame.ok());
  std::vector<std::string> names = {std::string(kNoShadows)};
  for (const MethodEntry& entry : methods()) names.emplace_back(entry.name);
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const RenderOptions options{.method = name, .method_options = {.shadow_map_size = 256}};
    auto before = renderer->render(*frame, options);
    ASSERT_TRUE(before.ok()) << before.error().to_string();
    auto times = renderer->time_frames(*frame, options, {.frames = 3, .warmup = 1});
    ASSERT_TRUE(times.ok()) << times.error().to_string();
    ASSERT_EQ(times->frame_ms.size(), 3u);
    for (double ms : times->frame_ms) EXPECT_GT(ms, 0.0);
    EXPECT_LE(times->median(), times->p90());
    auto after = renderer->render(*frame, options);
    ASSERT_TRUE(after.ok()) << after.error().to_string();
    EXPECT_EQ(after->mask.pixels, before->mask.pixels);
    EXPECT_EQ(after->stats.sv_fragments, before->stats.sv_fragments);
    EXPECT_EQ(after->stats.stencil_updates, before->stats.stencil_updates);
    EXPECT_EQ(after->stats.counts.lit, before->stats.counts.lit);
    EXPECT_EQ(after->stats.counts.shadowed, before->stats.counts.shadowed);
  }
}

// The lean frame of the methods that read no surface target (shaded forward in one pass, or lit
// first and then in shadow where volumes are counted) gives the mask of the full G-buffer and
// its full-screen shading, which a frame that returns the surface still draws; the image to
// within a rounding.
TEST(Renderer, ForwardFramesGiveTheFullGBuffersMask) {
  SHADOWKIT_REQUIRE_GL();
  for (const geom::LightKind kind :
       {geom::LightKind::kPoint, geom::LightKind::kSpot, geom::LightKind::kDirectional}) {
    const geom::Scene scene = testing::cube_over_floor(kind);
    auto renderer = Renderer::create(*testing::shared_context(), scene);
    ASSERT_TRUE(renderer.ok());
    auto frame = make_frame(scene, {.width = 64, .height = 48});
    ASSERT_TRUE(frame.ok());
    for (const char* name : {"none", "sm", "sv-zpass", "sv-zfail", "cc"}) {
      SCOPED_TRACE(std::string(name) + ", light kind " + std::to_string(static_cast<int>(kind)));
      RenderOptions options{.method = name, .method_options = {.shadow_map_size = 512}};
      auto forward = renderer->render(*frame, options);
      ASSERT_TRUE(forward.ok()) << forward.error().to_string();
      options.keep_surface = true;
      auto full = renderer->render(*frame, options);
      ASSERT_TRUE(full.ok()) << full.error().to_string();
      EXPECT_EQ(forward->mask.pixels, full->mask.pixels);
      ASSERT_EQ(forward->image.pixels.size(), full->image.pixels.size());
      size_t differing = 0;
      for (size_t i = 0; i < full->image.pixels.size(); ++i) {
        const int d = forward->image.pixels[i] - full->image.pixels[i];
        EXPECT_LE(std::abs(d), 1) << "sample " << i;
        differing += d != 0 ? 1 : 0;
      }
      EXPECT_LE(differing, full->image.pixels.size() / 100);
      EXPECT_GT(forward->stats.counts.lit, 0u);
    }
  }
}

// The frames that cull a valid blocker's back faces (GpuScene::draw_all) still draw them where
// the eye sees them: from inside the blocker, and where the near plane cuts it open. The
// frames that count volumes draw both sides everywhere, so their background is the truth.
TEST(Renderer, BackFacesAreDrawnWhereTheEyeSeesThem) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene = testing::cube_over_floor(geom::LightKind::kPoint);
  scene.cameras.clear();
  // Inside the cube: its walls fill the view.
  scene.cameras.push_back(testing::look_at("inside", {0.0, 1.5, 0.0}, {1.0, 1.3, 0.2}));
  // 0.05 off its +x face with a near plane 0.2 away: the plane cuts the cube open.
  scene.cameras.push_back(testing::look_at("cut", {0.55, 1.5, 0.1}, {-1.0, 1.4, 0.0}, 0.2));
  // Far outside: the back faces are culled, and the mask is the one of both sides.
  scene.cameras.push_back(testing::look_at("outside", {4.5, 4.0, 6.0}, {0.0, 0.5, 0.0}));
  auto renderer = Renderer::create(*testing::shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  for (const char* camera : {"inside", "cut", "outside"}) {
    SCOPED_TRACE(camera);
    auto frame = make_frame(scene, {.width = 64, .height = 48, .camera = camera});
    ASSERT_TRUE(frame.ok());
    const RenderResult both_sides = testing::render_or_die(*renderer, *frame, "sv-zfail");
    for (const char* method : {"none", "sm"}) {
      SCOPED_TRACE(method);
      const RenderResult culled = testing::render_or_die(*renderer, *frame, method);
      EXPECT_EQ(culled.stats.counts.background, both_sides.stats.counts.background);
      if (std::string(camera) == "inside") {
        EXPECT_EQ(culled.stats.counts.background, 0u);
      }
    }
  }
}

// The one-pass frames draw nearest first, so that what the eye sees hides what lies behind it
// before that is shaded: the nearer of two cubes first, the floor they stand on last, though
// the eye is nearer the floor than either cube.
TEST(DrawOrder, NearestFirstAndTheFloorAfterWhatStandsOnIt) {
  const std::vector<geom::Bounds> boxes{
      {.min = {-10.0, -0.1, -10.0}, .max = {10.0, 0.0, 10.0}},  // floor
      {.min = {5.0, 0.0, 5.0}, .max = {6.0, 1.0, 6.0}},         // far cube
      {.min = {0.0, 0.0, 0.0}, .max = {1.0, 1.0, 1.0}},         // near cube
  };
  EXPECT_EQ(nearest_first(boxes, {0.0, 5.0, -8.0}), (std::vector<size_t>{2, 1, 0}));
  // Seen from the far side, the cubes swap; the floor stays last.
  EXPECT_EQ(nearest_first(boxes, {8.0, 5.0, 8.0}), (std::vector<size_t>{1, 2, 0}));
}

// The eye passes skip a draw whose box lies wholly outside one of the view's side planes:
// behind the eye, or off to one side; a box across the view, or partly in it, is drawn.
TEST(ViewCulling, OnlyBoxesWhollyOutsideTheViewAreSkipped) {
  geom::Scene scene = testing::cube_over_floor(geom::LightKind::kPoint);
  scene.cameras = {testing::look_at("ahead", {0.0, 1.0, 5.0}, {0.0, 1.0, 0.0})};
  auto frame = make_frame(scene, {.width = 64, .height = 48});
  ASSERT_TRUE(frame.ok());
  const std::array<glm::dvec4, 4> sides = view_sides(clip_from_world(*frame));
  auto box = [](glm::dvec3 min, glm::dvec3 max) { return geom::Bounds{.min = min, .max = max}; };
  EXPECT_FALSE(outside_view(box({-0.5, 0.5, -0.5}, {0.5, 1.5, 0.5}), sides));    // ahead
  EXPECT_TRUE(outside_view(box({-0.5, 0.5, 6.0}, {0.5, 1.5, 7.0}), sides));      // behind
  EXPECT_TRUE(outside_view(box({50.0, 0.5, -1.0}, {51.0, 1.5, 0.0}), sides));    // right
  EXPECT_TRUE(outside_view(box({-0.5, 40.0, -1.0}, {0.5, 41.0, 0.0}), sides));   // above
  EXPECT_FALSE(outside_view(box({-50.0, 0.5, -1.0}, {50.0, 1.5, 0.0}), sides));  // across
  EXPECT_FALSE(outside_view(box({-0.5, -0.5, 4.0}, {0.5, 2.5, 6.0}), sides));    // holds the eye
  EXPECT_FALSE(outside_view(box({2.0, 0.5, -1.0}, {50.0, 1.5, 0.0}), sides));    // partly in
}

std::vector<FacingTriangle> facing_triangles(const geom::Mesh& mesh) {
  std::vector<FacingTriangle> out;
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const uint32_t* v = &mesh.indices[3 * f];
    const glm::dvec3 a = mesh.positions[v[0]], b = mesh.positions[v[1]], c = mesh.positions[v[2]];
    out.push_back({.normal = glm::vec3(glm::normalize(glm::cross(b - a, c - a))),
                   .corner = glm::vec3(a),
                   .corners = {v[0], v[1], v[2]}});
  }
  return out;
}

// The frames that count volumes draw a valid blocker's back faces only at the eye's
// silhouette: every back face that shares a corner with a front face (those that could round
// nearer than it), and no other.
TEST(SilhouetteBackFaces, TheBackFacesBesideTheFrontOnesAndNoOthers) {
  for (const glm::dvec3 eye : {glm::dvec3(6.0, 2.0, 1.0), glm::dvec3(-0.5, 7.0, -3.0)}) {
    const geom::Mesh torus = geom::test::make_torus(48, 24);
    const std::vector<FacingTriangle> triangles = facing_triangles(torus);
    const std::vector<uint32_t> rim =
        silhouette_back_faces(triangles, static_cast<uint32_t>(torus.vertex_count()), eye);
    auto front = [&](size_t t) {
      return glm::dot(glm::dvec3(triangles[t].normal), eye - glm::dvec3(triangles[t].corner)) > 0.0;
    };
    std::vector<uint8_t> beside_front(torus.vertex_count(), 0);
    size_t back_faces = 0;
    for (size_t t = 0; t < triangles.size(); ++t) {
      if (!front(t)) ++back_faces;
      if (front(t)) {
        for (uint32_t c : triangles[t].corners) beside_front[c] = 1;
      }
    }
    std::vector<uint32_t> expected;
    for (size_t t = 0; t < triangles.size(); ++t) {
      const auto& c = triangles[t].corners;
      if (!front(t) && (beside_front[c[0]] || beside_front[c[1]] || beside_front[c[2]])) {
        expected.push_back(static_cast<uint32_t>(t));
      }
    }
    // The tolerance for edge-on faces may add a few; it drops none.
    for (uint32_t t : expected) {
      EXPECT_NE(std::find(rim.begin(), rim.end(), t), rim.end()) << "back face " << t;
    }
    EXPECT_LE(rim.size(), expected.size() + expected.size() / 10);
    EXPECT_GT(rim.size(), 0u);
    EXPECT_LT(rim.size(), back_faces / 3);  // most back faces are not at the silhouette
  }
  // A cube: each back face touches a front one.
  const geom::Mesh cube = geom::test::make_cube();
  const std::vector<uint32_t> rim = silhouette_back_faces(
      facing_triangles(cube), static_cast<uint32_t>(cube.vertex_count()), {3.0, 2.5, 4.0});
  EXPECT_EQ(rim.size(), 6u);
}

TEST(Renderer, NoShadowsLightsEverySurfaceThatFacesTheLight) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = testing::cube_over_floor(geom::LightKind::kPoint);
  auto renderer = Renderer::create(*testing::shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = 40, .height = 30});
  ASSERT_TRUE(frame.ok());
  auto none = renderer->render(*frame, {.method = std::string(kNoShadows)});
  ASSERT_TRUE(none.ok()) << none.error().to_string();
  EXPECT_EQ(none->stats.method, "none");
  EXPECT_EQ(none->stats.counts.shadowed, 0u);
  EXPECT_GT(none->stats.counts.lit, 0u);
  auto zfail = renderer->render(*frame, {.method = "sv-zfail"});
  ASSERT_TRUE(zfail.ok());
  EXPECT_EQ(none->stats.counts.lit, zfail->stats.counts.lit + zfail->stats.counts.shadowed);
}

TEST(FrameTimes, MedianAndP90AsThePeerProgramsCount) {
  EXPECT_EQ(FrameTimes{}.median(), 0.0);
  EXPECT_EQ(FrameTimes{}.p90(), 0.0);
  const FrameTimes odd{.frame_ms = {5, 1, 3}};
  EXPECT_EQ(odd.median(), 3.0);
  EXPECT_EQ(odd.p90(), 5.0);
  FrameTimes ten;
  for (int i = 10; i >= 1; --i) ten.frame_ms.push_back(i);
  EXPECT_EQ(ten.median(), 5.5);
  EXPECT_EQ(ten.p90(), 10.0);  // index floor(0.9 * 10) = 9 of the sorted frames
}

}  // namespace
}  // namespace shadow
