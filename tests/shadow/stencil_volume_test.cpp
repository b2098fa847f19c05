// SPDX-License-Identifier: GPL-3.0-or-later
// Stencil shadow volumes against the Embree reference: hand-built scenes, every light kind,
// the eye inside a shadow volume, and every sample scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <glm/geometric.hpp>

#include "render_test_support.hpp"
#include "samples/scenes.hpp"
#include "shadow/frame.hpp"
#include "shadow/ray_traced.hpp"
#include "shadow/renderer.hpp"

namespace shadow {
namespace {

// shadow::testing (render_test_support.hpp): the frame size, scenes, mask comparison.
using namespace testing;
constexpr double kBudget = 0.001;  // at most 0.1% of pixels may differ from rt

// Whether the eye or a corner of the near-plane rectangle is in shadow (rt rays from there):
// z-pass is only expected to be right when none is.
bool near_plane_in_shadow(const geom::Scene& scene, const Frame& frame) {
  const glm::dmat4& m = frame.camera.world_from_camera;
  const double zn = frame.camera.znear;
  const double ty = std::tan(frame.camera.yfov * 0.5) * zn;
  const double tx = ty * frame.width / frame.height;
  SurfaceBuffer points;
  points.width = 5;
  points.height = 1;
  for (glm::dvec3 c : {glm::dvec3(0, 0, 0), glm::dvec3(-tx, -ty, -zn), glm::dvec3(tx, -ty, -zn),
                       glm::dvec3(-tx, ty, -zn), glm::dvec3(tx, ty, -zn)}) {
    const glm::dvec3 p(m * glm::dvec4(c, 1.0));
    const glm::dvec4 l = light_homogeneous(frame.light);
    points.covered.push_back(1);
    points.position.emplace_back(p);
    points.normal.emplace_back(glm::normalize(glm::dvec3(l) - l.w * p));
  }
  const Mask mask = trace_shadow_mask(scene, frame.light, points);
  return count_value(mask, kMaskShadowed) > 0;
}

class StencilVolumeLights : public ::testing::TestWithParam<geom::LightKind> {};

TEST_P(StencilVolumeLights, MatchesRayTracedReference) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(GetParam());
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
  EXPECT_EQ(renderer->blocker_count(), 3u);
  EXPECT_TRUE(renderer->warnings().empty());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  // The test can fail: the reference must show a real shadow and real light.
  ASSERT_GT(count_value(rt.mask, kMaskShadowed), 100u);
  ASSERT_GT(count_value(rt.mask, kMaskLit), 200u);
  for (const char* method : {"sv-zfail", "sv-zpass"}) {
    SCOPED_TRACE(method);
    const RenderResult sv = render_or_die(*renderer, *frame, method);
    const size_t differing = differing_pixels(sv.mask, rt.mask);
    EXPECT_LE(differing, static_cast<size_t>(kBudget * kWidth * kHeight))
        << kind_name(GetParam()) << ": " << differing << " pixels differ from rt";
    EXPECT_GT(sv.stats.sv_fragments, 0u);
    EXPECT_EQ(sv.stats.fill_pixels, sv.stats.sv_fragments);  // the paper's fill
    EXPECT_GE(sv.stats.fill_pixels, sv.stats.covered_pixels);
    EXPECT_GT(sv.stats.covered_pixels, 0u);
    EXPECT_GT(sv.stats.stencil_updates, 0u);
    EXPECT_EQ(sv.stats.counts.shadowed, count_value(sv.mask, kMaskShadowed));
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, StencilVolumeLights, every_light_kind(), LightKindName());

// Everitt-Kilgard's point: z-fail counts behind the surface, so a near plane inside a
// volume does not matter. z-pass misses the entry face there; this documents that it does.
TEST(StencilVolume, ZFailCorrectWithEyeInsideShadowZPassIsNot) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(geom::LightKind::kPoint);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight, .camera = "inside_shadow"});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  ASSERT_GT(count_value(rt.mask, kMaskShadowed), 500u);
  const RenderResult zfail = render_or_die(*renderer, *frame, "sv-zfail");
  const RenderResult zpass = render_or_die(*renderer, *frame, "sv-zpass");
  EXPECT_LE(differing_pixels(zfail.mask, rt.mask), static_cast<size_t>(kBudget * kWidth * kHeight));
  EXPECT_GT(differing_pixels(zpass.mask, rt.mask), static_cast<size_t>(0.05 * kWidth * kHeight))
      << "z-pass was expected to fail with the eye inside a shadow volume";
}

// A near plane of 1e-4: with the standard projection and a 24-bit depth buffer the cage's
// overview (some 9 units away) fell into depth steps of centimetres, the G-buffer kept
// whichever face came first (3,193 of 19,200 pixels not what Embree's primary rays hit) and
// sv-zfail's caps tied with it (2,369 pixels from rt, which shoots from the same G-buffer).
// The reversed float depth keeps both right, as at the usual near plane.
TEST(StencilVolume, TinyNearPlaneKeepsVisibilityAndShadows) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene = samples::find_scene("cage")->make(geom::LightKind::kPoint);
  for (geom::Camera& camera : scene.cameras) camera.znear = 1e-4;
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  auto rt = renderer->render(*frame, {.method = "rt", .keep_surface = true});
  ASSERT_TRUE(rt.ok() && rt->surface.has_value());
  ASSERT_GT(count_value(rt->mask, kMaskShadowed), 1000u);
  EXPECT_LE(primary_mismatches(scene, *frame, *rt->surface),
            static_cast<size_t>(kBudget * kWidth * kHeight));
  const RenderResult zfail = render_or_die(*renderer, *frame, "sv-zfail");
  EXPECT_LE(differing_pixels(zfail.mask, rt->mask),
            static_cast<size_t>(kBudget * kWidth * kHeight));
  EXPECT_EQ(off_boundary(zfail.mask, rt->mask, rt->mask).pixels, 0u);
}

// 300 thin slabs stacked 3 units over a floor, a sun straight above, the eye low beside the
// stack, looking under it: the floor's shadow is counted through 64, 128, 192, 256 and 300
// slabs (square rings of slabs, the smaller ones higher), so an 8-bit stencil count wraps to
// 0 in the ring of 256 and the hybrid's 6-bit count in every ring but the centre.
geom::Scene stacked_slabs() {
  geom::Scene scene;
  add_mesh(scene, box_mesh("floor", {-8, -0.2, -8}, {8, 0, 8}));
  constexpr double kHalfSizes[] = {2.0, 1.6, 1.2, 0.8, 0.4};  // 64 slabs each, 44 the last
  for (int i = 0; i < 300; ++i) {
    const double s = kHalfSizes[i / 64], y = 3.0 + 0.002 * i;
    add_mesh(scene, box_mesh("slab" + std::to_string(i), {-s, y, -s}, {s, y + 0.001, s}));
  }
  geom::Light sun;
  sun.kind = geom::LightKind::kDirectional;
  sun.direction = {0.0, -1.0, 0.0};
  scene.lights.push_back(sun);
  scene.cameras.push_back(look_at("under", {0.3, 1.0, 4.2}, {0.0, 0.2, 0.0}));
  return scene;
}

TEST(StencilVolume, CountsPastTheStencilsRange) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = stacked_slabs();
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  dump_masks("slabs_rt", rt.mask, rt.mask);
  ASSERT_GT(count_value(rt.mask, kMaskShadowed), 2000u);
  // cc-hybrid counts as the hybrid does, its volumes built as cc's: cc's clamping of 300
  // casters each receiving the others' shadows takes seconds, once is enough.
  for (const char* method : {"sv-zfail", "sv-zpass", "hybrid", "cc", "sm", "izb"}) {
    SCOPED_TRACE(method);
    const RenderResult r = render_or_die(*renderer, *frame, method);
    dump_masks(std::string("slabs_") + method, r.mask, rt.mask);
    EXPECT_EQ(off_boundary(r.mask, rt.mask, rt.mask).pixels, 0u);
    EXPECT_LE(differing_pixels(r.mask, rt.mask), static_cast<size_t>(kBudget * kWidth * kHeight));
  }
}

// The same stack as open sheets, one soup mesh of 300 squares (each two triangles, facing
// up and down alternately): the count bound must see that 300 soup triangles stack up (the
// winding number of their sides), so that the count is wide and no ring wraps to lit.
TEST(StencilVolume, SoupCountsPastTheStencilsRange) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene = stacked_slabs();
  geom::Mesh sheets;
  sheets.name = "sheets";
  for (uint32_t i = 1; i < scene.meshes.size(); ++i) {
    const geom::Bounds b = geom::compute_bounds(scene.meshes[i]);
    const uint32_t v = static_cast<uint32_t>(sheets.positions.size());
    for (int k = 0; k < 4; ++k) {
      sheets.positions.push_back({k & 1 ? b.max.x : b.min.x, b.min.y, k & 2 ? b.max.z : b.min.z});
    }
    if (i % 2 == 0) {
      sheets.indices.insert(sheets.indices.end(), {v, v + 2, v + 3, v, v + 3, v + 1});
    } else {
      sheets.indices.insert(sheets.indices.end(), {v, v + 1, v + 3, v, v + 3, v + 2});
    }
  }
  scene.meshes.resize(1);
  scene.instances.resize(1);
  add_mesh(scene, sheets);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  ASSERT_EQ(renderer->caster_paths()[1].path, "soup");
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  ASSERT_GT(count_value(rt.mask, kMaskShadowed), 2000u);
  for (const char* method : {"sv-zfail", "sv-zpass", "cc"}) {
    SCOPED_TRACE(method);
    const RenderResult r = render_or_die(*renderer, *frame, method);
    double bound = 0.0;
    for (const auto& [name, value] : r.stats.extra) {
      if (name == "volume_count_bound") bound = value;
    }
    EXPECT_GE(bound, 300.0);
    EXPECT_EQ(off_boundary(r.mask, rt.mask, rt.mask).pixels, 0u);
    EXPECT_LE(differing_pixels(r.mask, rt.mask), static_cast<size_t>(kBudget * kWidth * kHeight));
  }
}

// A mesh that is not a closed manifold casts as a triangle soup, as rt sees it; with
// Casters::kValid it receives only, with one warning naming it.
geom::Scene scene_with_open_box() {
  geom::Scene scene = cube_over_floor(geom::LightKind::kPoint);
  geom::Mesh open = testing::box_mesh("open_box", {-0.4, 2.4, -0.4}, {0.4, 2.8, 0.4});
  open.indices.resize(open.indices.size() - 6);  // drop the +x side: two boundary loops
  testing::add_mesh(scene, open);
  return scene;
}

TEST(StencilVolume, OpenMeshCastsAsATriangleSoup) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = scene_with_open_box();
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  EXPECT_EQ(renderer->blocker_count(), 3u);
  EXPECT_TRUE(renderer->warnings().empty());
  ASSERT_EQ(renderer->caster_paths().size(), 4u);
  EXPECT_EQ(renderer->caster_paths()[3].name, "open_box");
  EXPECT_EQ(renderer->caster_paths()[3].path, "soup");
  EXPECT_NE(renderer->caster_paths()[3].why.find("boundary loop"), std::string::npos);
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  auto valid_only = Renderer::create(*shared_context(), scene, Casters::kValid);
  ASSERT_TRUE(valid_only.ok());
  const RenderResult rt_valid = render_or_die(*valid_only, *frame, "rt");
  // The open box's own shadow: more shadow than without it.
  EXPECT_GT(count_value(rt.mask, kMaskShadowed), count_value(rt_valid.mask, kMaskShadowed) + 100);
  for (const char* method : {"sv-zfail", "sv-zpass", "hybrid", "cc", "cc-hybrid", "izb"}) {
    SCOPED_TRACE(method);
    const RenderResult r = render_or_die(*renderer, *frame, method);
    EXPECT_LE(differing_pixels(r.mask, rt.mask), static_cast<size_t>(kBudget * kWidth * kHeight));
  }
  const std::string json = to_json(render_or_die(*renderer, *frame, "sv-zfail").stats);
  EXPECT_NE(json.find("\"path\": \"soup\""), std::string::npos) << json;
}

TEST(StencilVolume, OpenMeshIsReceiverOnlyWithCastersValid) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = scene_with_open_box();
  auto renderer = Renderer::create(*shared_context(), scene, Casters::kValid);
  ASSERT_TRUE(renderer.ok());
  EXPECT_EQ(renderer->blocker_count(), 3u);
  ASSERT_EQ(renderer->warnings().size(), 1u);
  EXPECT_NE(renderer->warnings()[0].find("open_box"), std::string::npos);
  EXPECT_EQ(renderer->caster_paths()[3].path, "none");
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult rt = render_or_die(*renderer, *frame, "rt");
  const RenderResult zfail = render_or_die(*renderer, *frame, "sv-zfail");
  EXPECT_LE(differing_pixels(zfail.mask, rt.mask), static_cast<size_t>(kBudget * kWidth * kHeight));
}

TEST(StencilVolume, StatsJsonHasTheContractKeys) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(geom::LightKind::kSpot);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  const RenderResult zfail = render_or_die(*renderer, *frame, "sv-zfail");
  const std::string json = to_json(zfail.stats);
  expect_json_keys(json, {"\"method\"", "\"width\"", "\"height\"", "\"gpu_ms\"", "\"total\"",
                          "\"stencil_volumes\"", "\"sv_fragments\"", "\"overdraw\"",
                          "\"fill_pixels\"", "\"stencil_updates\"", "\"counts\"", "\"background\"",
                          "\"facing_away\"", "\"shadowed\"", "\"lit\""});
  EXPECT_DOUBLE_EQ(zfail.stats.overdraw(),
                   static_cast<double>(zfail.stats.sv_fragments) / (kWidth * kHeight));
  const MaskCounts& c = zfail.stats.counts;
  EXPECT_EQ(c.background + c.facing_away + c.shadowed + c.lit,
            static_cast<uint64_t>(kWidth * kHeight));
}

TEST(StencilVolume, EverySampleSceneMatchesRayTracedReference) {
  SHADOWKIT_REQUIRE_GL();
  for (const samples::SceneEntry& entry : samples::scenes()) {
    SCOPED_TRACE(entry.name);
    const geom::Scene scene = entry.make(geom::LightKind::kPoint);
    auto renderer = Renderer::create(*shared_context(), scene);
    ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
    EXPECT_TRUE(renderer->warnings().empty()) << renderer->warnings().front();
    for (const geom::Camera& camera : scene.cameras) {
      SCOPED_TRACE(camera.name);
      auto frame = make_frame(scene, {.width = kWidth, .height = kHeight, .camera = camera.name});
      ASSERT_TRUE(frame.ok());
      const RenderResult rt = render_or_die(*renderer, *frame, "rt");
      const RenderResult zfail = render_or_die(*renderer, *frame, "sv-zfail");
      EXPECT_LE(differing_pixels(zfail.mask, rt.mask),
                static_cast<size_t>(kBudget * kWidth * kHeight));
      testing::dump_masks(std::string(entry.name) + "_" + camera.name + "_zfail", zfail.mask,
                          rt.mask);
      const RenderResult zpass = render_or_die(*renderer, *frame, "sv-zpass");
      const size_t zpass_differing = differing_pixels(zpass.mask, rt.mask);
      RecordProperty(std::string(entry.name) + "_" + camera.name + "_zpass_differing",
                     std::to_string(zpass_differing));
      if (near_plane_in_shadow(scene, *frame)) {
        // The documented z-pass failure; z-fail above had to be right anyway.
        std::printf("  %s/%s: near plane in shadow, z-pass differs at %zu pixels\n", entry.name,
                    camera.name.c_str(), zpass_differing);
      } else {
        EXPECT_LE(zpass_differing, static_cast<size_t>(kBudget * kWidth * kHeight));
        testing::dump_masks(std::string(entry.name) + "_" + camera.name + "_zpass", zpass.mask,
                            rt.mask);
      }
    }
  }
}

}  // namespace
}  // namespace shadow
