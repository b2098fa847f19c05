// SPDX-License-Identifier: GPL-3.0-or-later
// CC shadow volumes against sv-zfail: culling and clamping may only remove volume parts
// that change no pixel, so the masks must be equal, on every sample scene, camera and light
// kind, along an orbit (the sweep-and-prune's incremental path), and on a scene built so
// that culling has something to cull.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "cc/clamping.hpp"
#include "cc/costs.hpp"
#include "cc/slicing.hpp"
#include "render_test_support.hpp"
#include "samples/scenes.hpp"
#include "shadow/frame.hpp"
#include "shadow/renderer.hpp"
#include "test_meshes.hpp"

namespace shadow {
namespace {

using namespace testing;

// Differences from sv-zfail that rasterization allows: cc draws the same shadow boundaries
// with other triangles (a side ending at a clamping plane instead of at infinity), so a pixel
// whose centre lies within depth rounding of a boundary can flip. Measured on the sample
// scenes: 29 such pixels in 54 frames of 19200. A wrong volume (a culled caster that
// mattered, a crack between pieces, a receiver missing from an interval) shows as a run or a
// patch of wrong pixels in the middle of a uniform region, or as many pixels. One caveat,
// traced on cubes/directional: a single pixel can sit on the outline of one cube's volume
// (its face grazing a receiver within depth rounding, a spurious +-1) while other cubes'
// shadows cover it, so the region looks uniform; whether it flips depends on where the
// volume is cut (merged or split intervals, which the calibrated V > R costs decide), and
// sv-zfail has the same ties with its own triangles. So a frame may hold one isolated such
// pixel, never two, and never two adjacent.
constexpr size_t kBoundaryBudget = 8;  // per frame, about 0.04% of the pixels
constexpr size_t kIsolatedTies = 1;    // per frame: off-boundary pixels, none adjacent

MethodOptions cc_options(bool light_culling = false, CcClamping clamping = CcClamping::kContinuous,
                         int slices = 8) {
  MethodOptions options;
  options.cc_light_culling = light_culling;
  options.cc_clamping = clamping;
  options.cc_slices = slices;
  return options;
}

// off_boundary (render_test_support.hpp) tells these from wrong volumes.
struct Comparison {
  size_t differing = 0;
  size_t off_boundary = 0;
  size_t off_boundary_adjacent = 0;
  Stats cc;
  Stats zfail;
};

// A renderer for `scene` and its first camera and light at the test size; nullopt, with a
// test failure, when either cannot be made.
struct SceneView {
  Renderer renderer;
  Frame frame;
};
std::optional<SceneView> open_view(const geom::Scene& scene) {
  geom::Result<Renderer> renderer = Renderer::create(*shared_context(), scene);
  EXPECT_TRUE(renderer.ok());
  geom::Result<Frame> frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  EXPECT_TRUE(frame.ok());
  if (!renderer.ok() || !frame.ok()) return std::nullopt;
  return SceneView{std::move(renderer.value()), std::move(frame.value())};
}

// cc and sv-zfail on one frame (masks dumped with SHADOWKIT_TEST_OUTPUT when they differ).
Comparison compare_with_zfail(Renderer& renderer, const Frame& frame, const std::string& name,
                              const MethodOptions& options) {
  const RenderResult zfail = render_or_die(renderer, frame, "sv-zfail");
  const RenderResult cc = render_or_die(renderer, frame, "cc", options);
  Comparison out;
  out.differing = differing_pixels(cc.mask, zfail.mask);
  if (out.differing != 0) {
    const OffBoundary off =
        off_boundary(cc.mask, zfail.mask, render_or_die(renderer, frame, "rt").mask);
    out.off_boundary = off.pixels;
    out.off_boundary_adjacent = off.adjacent;
  }
  if (out.differing != 0) dump_masks(name + "_cc_vs_zfail", cc.mask, zfail.mask);
  out.cc = cc.stats;
  out.zfail = zfail.stats;
  return out;
}

Comparison compare_with_zfail(Renderer& renderer, const Frame& frame, const std::string& name,
                              bool light_culling = false,
                              CcClamping clamping = CcClamping::kContinuous, int slices = 8) {
  return compare_with_zfail(renderer, frame, name, cc_options(light_culling, clamping, slices));
}

// The conservative default must stay within the rasterization budget.
void expect_close(const Comparison& c, const std::string& name) {
  EXPECT_LE(c.off_boundary, kIsolatedTies)
      << name << ": cc differs from sv-zfail and rt inside a uniform region";
  EXPECT_EQ(c.off_boundary_adjacent, 0u) << name << ": a patch of wrong pixels in a uniform region";
  EXPECT_LE(c.differing, kBoundaryBudget) << name;
}

class CcVolumeLights : public ::testing::TestWithParam<geom::LightKind> {};

TEST_P(CcVolumeLights, EverySampleSceneAndCameraMatchesZFail) {
  SHADOWKIT_REQUIRE_GL();
  size_t total = 0, total_light_culling = 0, off_light_culling = 0;
  for_each_sample_view(GetParam(), [&](const std::string&, Renderer& renderer, const Frame& frame,
                                       const std::string& name) {
    const Comparison c = compare_with_zfail(renderer, frame, name);
    const Comparison l = compare_with_zfail(renderer, frame, name + "_light", true);
    std::printf(
        "  %-34s differing %zu (off boundary %zu); --cc-light-culling %zu (%zu); "
        "casters %g culled %g (%g) clamped %g standard %g, intervals/caster %.2f\n",
        name.c_str(), c.differing, c.off_boundary, l.differing, l.off_boundary,
        stats_extra(c.cc, "casters_total"), stats_extra(c.cc, "casters_culled"),
        stats_extra(l.cc, "casters_culled"), stats_extra(c.cc, "casters_clamped"),
        stats_extra(c.cc, "casters_standard"), stats_extra(c.cc, "intervals_per_caster"));
    expect_close(c, name);
    // Light-view culling may miss sub-texel gaps (a few pixels on the cube lattice).
    EXPECT_LE(l.differing, 2 * kBoundaryBudget) << name;
    total += c.differing;
    total_light_culling += l.differing;
    off_light_culling += l.off_boundary;
  });
  std::printf("  total differing pixels: %zu; with --cc-light-culling %zu (%zu off boundary)\n",
              total, total_light_culling, off_light_culling);
  RecordProperty("differing_pixels", std::to_string(total));
  RecordProperty("differing_pixels_light_culling", std::to_string(total_light_culling));
}

// Discrete clamping (conservative, §3.2.3), alone and within the continuous intervals: the
// same budget as the continuous default, on every scene, camera and light kind.
TEST_P(CcVolumeLights, DiscreteClampingMatchesZFail) {
  SHADOWKIT_REQUIRE_GL();
  size_t total[2] = {0, 0};
  double plane_ends = 0.0;
  for_each_sample_view(GetParam(), [&](const std::string&, Renderer& renderer, const Frame& frame,
                                       const std::string& name) {
    const Comparison d =
        compare_with_zfail(renderer, frame, name + "_discrete", false, CcClamping::kDiscrete);
    const Comparison b =
        compare_with_zfail(renderer, frame, name + "_both", false, CcClamping::kBoth);
    std::printf(
        "  %-34s discrete differing %zu (off boundary %zu), slices occupied/caster %.2f, "
        "culled %g; both %zu (%zu); fragments %llu / %llu vs sv-zfail %llu\n",
        name.c_str(), d.differing, d.off_boundary, stats_extra(d.cc, "slices_occupied_per_caster"),
        stats_extra(d.cc, "casters_culled_slices"), b.differing, b.off_boundary,
        static_cast<unsigned long long>(d.cc.sv_fragments),
        static_cast<unsigned long long>(b.cc.sv_fragments),
        static_cast<unsigned long long>(d.zfail.sv_fragments));
    expect_close(d, name + " discrete");
    expect_close(b, name + " both");
    EXPECT_EQ(stats_extra(d.cc, "slices"), 8.0);
    total[0] += d.differing;
    total[1] += b.differing;
    plane_ends += stats_extra(d.cc, "plane_ends") + stats_extra(b.cc, "plane_ends");
  });
  std::printf("  total differing pixels: discrete %zu, both %zu\n", total[0], total[1]);
  // Some volume ends do lie on slicing planes (uncapped), or the test tests nothing new.
  EXPECT_GT(plane_ends, 0.0);
  RecordProperty("differing_pixels_discrete", std::to_string(total[0]));
  RecordProperty("differing_pixels_both", std::to_string(total[1]));
}

// The z-pass group (volumes the eye and its near plane are outside of, counted in front of
// the surface, without their near caps on the lit faces and their caps at infinity) against
// every volume counted z-fail: the same winding numbers, so the same masks, with fewer
// triangles wherever a volume went z-pass. The sample cameras include views from inside
// shadows, whose volumes must stay z-fail (else the masks would differ there).
TEST_P(CcVolumeLights, ZPassGroupCountsAsZFail) {
  SHADOWKIT_REQUIRE_GL();
  size_t differing = 0;
  double zpass_casters = 0.0, views_all_zpass = 0.0, views_mixed = 0.0;
  uint64_t triangles[2] = {0, 0};  // mixed, all z-fail
  for_each_sample_view(GetParam(), [&](const std::string&, Renderer& renderer, const Frame& frame,
                                       const std::string& name) {
    for (CcClamping clamping : {CcClamping::kContinuous, CcClamping::kDiscrete}) {
      MethodOptions zfail = cc_options(false, clamping);
      zfail.cc_zfail = true;
      const RenderResult mixed = render_or_die(renderer, frame, "cc", cc_options(false, clamping));
      const RenderResult plain = render_or_die(renderer, frame, "cc", zfail);
      const size_t d = differing_pixels(mixed.mask, plain.mask);
      if (d != 0) dump_masks(name + "_zpass_vs_zfail", mixed.mask, plain.mask);
      const double casters = stats_extra(mixed.stats, "casters_zpass");
      const double clamped = stats_extra(mixed.stats, "casters_clamped");
      std::printf(
          "  %-34s %d: z-pass casters %g of %g clamped, triangles %llu vs %llu, "
          "differing %zu\n",
          name.c_str(), static_cast<int>(clamping), casters, clamped,
          static_cast<unsigned long long>(mixed.stats.volume_triangles),
          static_cast<unsigned long long>(plain.stats.volume_triangles), d);
      EXPECT_LE(d, kIsolatedTies) << name;
      EXPECT_EQ(stats_extra(plain.stats, "casters_zpass"), 0.0);
      // Never more; fewer when a z-pass volume had a cap on its lit faces or at infinity
      // (not when both its ends lie on planes).
      EXPECT_LE(mixed.stats.volume_triangles, plain.stats.volume_triangles) << name;
      EXPECT_LE(mixed.stats.fill_pixels, plain.stats.fill_pixels) << name;
      if (casters == 0.0) {
        EXPECT_EQ(mixed.stats.volume_triangles, plain.stats.volume_triangles) << name;
      }
      triangles[0] += mixed.stats.volume_triangles;
      triangles[1] += plain.stats.volume_triangles;
      differing += d;
      zpass_casters += casters;
      views_all_zpass += casters > 0.0 && casters == clamped;
      views_mixed += casters > 0.0 && casters < clamped;
    }
  });
  std::printf(
      "  z-pass casters %g; views all z-pass %g, mixed %g; triangles %llu vs %llu; differing "
      "pixels %zu\n",
      zpass_casters, views_all_zpass, views_mixed, static_cast<unsigned long long>(triangles[0]),
      static_cast<unsigned long long>(triangles[1]), differing);
  // Some views draw z-pass volumes, some with z-fail ones beside them, and they save.
  EXPECT_GT(views_all_zpass, 0.0);
  EXPECT_GT(views_mixed, 0.0);
  EXPECT_LT(triangles[0], 0.9 * triangles[1]);
  RecordProperty("differing_pixels_zpass", std::to_string(differing));
}

INSTANTIATE_TEST_SUITE_P(AllKinds, CcVolumeLights, every_light_kind(), LightKindName());

// The same Renderer (so the same cc method object and its sweep-and-prune) over frames whose
// camera and light move a little: the incremental overlap path must stay exact.
TEST(CcVolume, OrbitStaysEqualToZFail) {
  SHADOWKIT_REQUIRE_GL();
  for (const char* scene_name : {"robots", "cubes"}) {
    SCOPED_TRACE(scene_name);
    const samples::SceneEntry* entry = samples::find_scene(scene_name);
    ASSERT_NE(entry, nullptr);
    const geom::Scene scene = entry->make(std::nullopt);
    auto renderer = Renderer::create(*shared_context(), scene);
    ASSERT_TRUE(renderer.ok());
    auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
    ASSERT_TRUE(frame.ok());
    const glm::dvec3 centre = geom::world_bounds(scene).center();
    const glm::dmat4 start_camera = frame->camera.world_from_camera;
    const glm::dvec3 start_light = frame->light.position;
    double swaps = 0.0;
    for (int step = 0; step < 5; ++step) {
      SCOPED_TRACE(step);
      const glm::dmat4 turn = glm::translate(glm::dmat4(1.0), centre) *
                              glm::rotate(glm::dmat4(1.0), 0.06 * step, glm::dvec3(0, 1, 0)) *
                              glm::translate(glm::dmat4(1.0), -centre);
      frame->camera.world_from_camera = turn * start_camera;
      frame->light.position = start_light + glm::dvec3(0.15 * step, 0.0, -0.1 * step);
      const std::string name = std::string(scene_name) + "_orbit" + std::to_string(step);
      const Comparison c = compare_with_zfail(*renderer, *frame, name);
      expect_close(c, name);
      if (step > 0) swaps += stats_extra(c.cc, "sap_swaps");
    }
    // The light moved, so the light-space boxes moved: the incremental sort did work.
    EXPECT_GT(swaps, 0.0);
  }
}

// The volumes are kept while the light and the view stay (cc::Pipeline::build): the same
// frame again gives the same mask and extras with no CPU time spent, and a frame that moves
// only the camera, or only the light, gives what a new renderer gives for it.
TEST(CcVolume, KeptVolumesServeOnlyTheirOwnView) {
  SHADOWKIT_REQUIRE_GL();
  const samples::SceneEntry* entry = samples::find_scene("cubes");
  ASSERT_NE(entry, nullptr);
  const geom::Scene scene = entry->make(std::nullopt);
  std::optional<SceneView> view = open_view(scene);
  ASSERT_TRUE(view);
  Renderer& renderer = view->renderer;
  const Frame& frame = view->frame;
  render_or_die(renderer, frame, "cc", cc_options());  // measures the costs where none are stored
  const RenderResult first = render_or_die(renderer, frame, "cc", cc_options());
  const RenderResult again = render_or_die(renderer, frame, "cc", cc_options());
  EXPECT_EQ(differing_pixels(first.mask, again.mask), 0u);
  EXPECT_EQ(again.stats.extra, first.stats.extra);
  for (const auto& [phase, ms] : again.stats.cpu_ms) {
    if (phase.rfind("cc_", 0) == 0) {
      EXPECT_EQ(ms, 0.0) << phase;
    }
  }
  Frame moved_camera = frame;
  moved_camera.camera.world_from_camera =
      glm::rotate(glm::dmat4(1.0), 0.3, glm::dvec3(0, 1, 0)) * frame.camera.world_from_camera;
  Frame moved_light = frame;
  moved_light.light.position += glm::dvec3(1.5, 0.0, -1.0);
  for (const Frame* moved : {&moved_camera, &moved_light}) {
    const RenderResult kept = render_or_die(renderer, *moved, "cc", cc_options());
    std::optional<SceneView> fresh_view = open_view(scene);
    ASSERT_TRUE(fresh_view);
    const RenderResult fresh = render_or_die(fresh_view->renderer, *moved, "cc", cc_options());
    EXPECT_EQ(differing_pixels(kept.mask, fresh.mask), 0u);
    EXPECT_GT(differing_pixels(kept.mask, first.mask), 100u);
  }
}

// §3.4 with six frusta: the robots' point light hangs inside the room, so one frustum
// around the scene leaves every blocker behind its plane with a standard volume; in the
// cube faces every blocker lies wholly in front of one, so all are clamped (or culled), the
// mask stays equal to sv-zfail's, and the volumes draw fewer fragments.
TEST(CcVolume, PointLightInsideTheSceneClampsInCubeFaces) {
  SHADOWKIT_REQUIRE_GL();
  const samples::SceneEntry* entry = samples::find_scene("robots");
  ASSERT_NE(entry, nullptr);
  const geom::Scene scene = entry->make(geom::LightKind::kPoint);
  const geom::Bounds bounds = geom::world_bounds(scene);
  ASSERT_GT(scene.lights.front().position.y, bounds.min.y);
  ASSERT_LT(scene.lights.front().position.y, bounds.max.y);  // inside the region
  auto view = open_view(scene);
  ASSERT_TRUE(view);
  const Comparison c = compare_with_zfail(view->renderer, view->frame, "robots_faces");
  expect_close(c, "robots_faces");
  EXPECT_EQ(stats_extra(c.cc, "casters_standard"), 0.0);
  EXPECT_GT(stats_extra(c.cc, "casters_clamped"), 0.0);
  EXPECT_LT(c.cc.sv_fragments, c.zfail.sv_fragments);
  std::printf(
      "  robots point light: casters clamped %g, standard %g; fragments %llu vs sv-zfail %llu\n",
      stats_extra(c.cc, "casters_clamped"), stats_extra(c.cc, "casters_standard"),
      static_cast<unsigned long long>(c.cc.sv_fragments),
      static_cast<unsigned long long>(c.zfail.sv_fragments));
}

// With the light inside a blocker, every clamping gives sv-zfail's mask, in which nothing
// is lit and the view holds shadow, through standard volumes.
void expect_all_in_shadow(const geom::Scene& scene, const std::string& name) {
  auto view = open_view(scene);
  ASSERT_TRUE(view);
  for (CcClamping clamping : {CcClamping::kContinuous, CcClamping::kDiscrete, CcClamping::kBoth}) {
    const Comparison c = compare_with_zfail(view->renderer, view->frame, name, false, clamping);
    EXPECT_EQ(c.differing, 0u) << name << " " << static_cast<int>(clamping);
    EXPECT_EQ(c.zfail.counts.lit, 0u) << name;
    EXPECT_GT(c.zfail.counts.shadowed, 1000u) << name;
    EXPECT_GE(stats_extra(c.cc, "casters_standard"), 1.0) << name;
  }
}

// A point light inside a cube of the lattice: that blocker has no light-facing face, so it
// keeps the light in and everything outside it is in shadow. Its volume is sv-zfail's far
// cap alone (every face at infinity); a volume built from light-facing faces would be empty.
TEST(CcVolume, PointLightInsideABlockerShadowsEverythingOutside) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene = samples::find_scene("cubes")->make(geom::LightKind::kPoint);
  const auto cube =
      std::find_if(scene.instances.begin(), scene.instances.end(),
                   [](const geom::Instance& i) { return i.name.starts_with("cube"); });
  ASSERT_NE(cube, scene.instances.end());
  // Off the centre (a corner of the lattice cell would be outside the rotated cube).
  scene.lights.front().position =
      glm::dvec3(cube->world_from_object[3]) + glm::dvec3(0.03, 0.05, -0.02);
  expect_all_in_shadow(scene, "light_in_cube");
}

// A point light inside a ring's tube: the far side of the ring faces the light from inside
// (lit faces), yet everything outside the ring is in shadow. Only the ring's winding number
// about the light tells (no face count does); its leaves then keep standard volumes closed by
// every face at infinity.
TEST(CcVolume, PointLightInsideARingShadowsEverythingOutside) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene;
  add_mesh(scene, box_mesh("floor", {-8, -0.2, -8}, {8, 0, 8}));
  add_mesh(scene,
           geom::test::transformed(geom::test::make_torus(48, 16, 2.0, 0.5), 1.0, {0.0, 3.0, 0.0}));
  geom::Light light;
  light.name = "inside";
  light.kind = geom::LightKind::kPoint;
  light.position = glm::dvec3(2.05, 3.02, 0.03);
  scene.lights.push_back(light);
  scene.cameras.push_back(look_at("front", {1.0, 5.0, 12.0}, {0.0, 1.5, 0.0}));
  expect_all_in_shadow(scene, "light_in_ring");
}

// A point light 0.003 off a face plane of one of the cubes (random view seed 233): that face
// subtends almost a hemisphere, and its cap at infinity, of nearly coplanar directions,
// used to be clipped into pieces past the far plane (sv-zfail 1,484 and cc 2,443 pixels of
// 19,200 wrong). With depth clamping both follow the ray tracer.
TEST(CcVolume, LightGrazingAFaceKeepsItsCapAtInfinity) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene = samples::find_scene("cubes")->make(geom::LightKind::kPoint);
  scene.lights.front().position = {3.4668068051658127, 2.161365976581224, 2.8363390499282732};
  geom::Camera camera;
  camera.name = "seed_233";
  camera.yfov = 0.8;
  camera.znear = 0.05;
  const double m[16] = {-0.32682053137502076, 0.0,
                        -0.945086419472711,   0.0,
                        -0.33310929878150686, 0.9358252298955494,
                        0.11519259592627774,  0.0,
                        0.8844357157742114,   0.35246437988957396,
                        -0.30584689890861444, 0.0,
                        12.836363077843137,   7.737237990269253,
                        -7.297343086572839,   1.0};
  for (int k = 0; k < 16; ++k) camera.world_from_camera[k / 4][k % 4] = m[k];
  scene.cameras.insert(scene.cameras.begin(), camera);
  auto view = open_view(scene);
  ASSERT_TRUE(view);
  const Mask truth = render_or_die(view->renderer, view->frame, "rt").mask;
  ASSERT_GT(count_value(truth, kMaskShadowed), truth.pixels.size() / 4);
  for (const char* method : {"sv-zfail", "cc"}) {
    const Mask mask = render_or_die(view->renderer, view->frame, method).mask;
    EXPECT_LE(differing_pixels(mask, truth), kBoundaryBudget) << method;
  }
}

// The refined bounds (receiver-box ends, front planes, convex blockers, planar tiles facing
// away) against the paper's alone (--cc-paper-bounds): both within the budget of sv-zfail
// (ties judged by rt), less fill on the room scene (its floor's volume reaches no receiver:
// everything stands on it; its walls' only the floor under them).
TEST(CcVolume, RefinedBoundsCutFill) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = samples::find_scene("robots")->make(std::nullopt);
  auto view = open_view(scene);
  ASSERT_TRUE(view);
  for (CcClamping clamping : {CcClamping::kContinuous, CcClamping::kDiscrete, CcClamping::kBoth}) {
    MethodOptions paper = cc_options(false, clamping);
    paper.cc_refined_bounds = false;
    const std::string name = "robots_refined_" + std::to_string(static_cast<int>(clamping));
    const Comparison ends =
        compare_with_zfail(view->renderer, view->frame, name, cc_options(false, clamping));
    const Comparison plain =
        compare_with_zfail(view->renderer, view->frame, name + "_paper", paper);
    std::printf(
        "  robots %d: fill %llu refined (%g box ends, %g casters culled unseen), %llu paper's; "
        "differing from sv-zfail %zu / %zu\n",
        static_cast<int>(clamping), static_cast<unsigned long long>(ends.cc.fill_pixels),
        stats_extra(ends.cc, "box_ends"), stats_extra(ends.cc, "casters_culled_unseen"),
        static_cast<unsigned long long>(plain.cc.fill_pixels), ends.differing, plain.differing);
    expect_close(ends, name);
    expect_close(plain, name + "_paper");
    EXPECT_GT(stats_extra(ends.cc, "box_ends"), 0.0);
    EXPECT_EQ(stats_extra(plain.cc, "box_ends"), 0.0);
    EXPECT_LT(ends.cc.fill_pixels, 0.9 * plain.cc.fill_pixels);
  }
}

// One blocker of two parts far apart along a low light (one mesh, a k-d leaf each), both on
// the floor: the near part's rays reach the floor before the far part's volume starts, yet
// every leaf's last interval may end on the floor (a face of the receivers' box), as only
// the cuts on a ray itself (the intervals of the leaves holding its vertex) must lie before
// the face. The mask stays exact; the floor end cuts the fill.
TEST(CcVolume, ReceiverFaceEndsLeavesWhoseOwnRaysCrossItLate) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene;
  add_mesh(scene, box_mesh("floor", {-20, -0.2, -20}, {20, 0, 20}));
  geom::Mesh pair = box_mesh("pair", {-3, 0, -0.5}, {-2, 1, 0.5});
  const geom::Mesh far = box_mesh("far", {1, 0, -0.5}, {2, 2, 0.5});
  const uint32_t first = static_cast<uint32_t>(pair.positions.size());
  pair.positions.insert(pair.positions.end(), far.positions.begin(), far.positions.end());
  for (uint32_t i : far.indices) pair.indices.push_back(first + i);
  add_mesh(scene, pair);
  geom::Light light;
  light.name = "low";
  light.kind = geom::LightKind::kDirectional;
  light.direction = glm::normalize(glm::dvec3(1.0, -0.35, 0.1));
  scene.lights.push_back(light);
  scene.cameras.push_back(look_at("front", {-2.0, 5.0, 9.0}, {1.5, 0.0, 0.0}));
  auto view = open_view(scene);
  ASSERT_TRUE(view);
  MethodOptions options = cc_options();
  options.cc_leaf_triangles = 12;
  MethodOptions paper = options;
  paper.cc_refined_bounds = false;
  const Comparison ends = compare_with_zfail(view->renderer, view->frame, "two_parts", options);
  const Comparison plain =
      compare_with_zfail(view->renderer, view->frame, "two_parts_paper", paper);
  std::printf("  two parts: fill %llu with box ends (%g, of %g casters clamped), %llu paper's\n",
              static_cast<unsigned long long>(ends.cc.fill_pixels),
              stats_extra(ends.cc, "box_ends"), stats_extra(ends.cc, "casters_clamped"),
              static_cast<unsigned long long>(plain.cc.fill_pixels));
  ASSERT_GT(ends.zfail.counts.shadowed, 100u);
  EXPECT_EQ(ends.differing, 0u);
  EXPECT_EQ(plain.differing, 0u);
  // Both leaves of the pair end on the floor (with every cut of the blocker before the face,
  // neither did: fill 22,152).
  EXPECT_EQ(stats_extra(ends.cc, "box_ends"), 2.0);
  EXPECT_LT(ends.cc.fill_pixels, 0.9 * plain.cc.fill_pixels);
  // Their far caps lie just under the floor's top face, inside the floor slab: behind every
  // visible point, so the z-pass group leaves them out (the paper's bounds end elsewhere).
  EXPECT_EQ(stats_extra(ends.cc, "caps_buried"), 2.0);
  EXPECT_EQ(stats_extra(plain.cc, "caps_buried"), 0.0);
}

// A cube under a roof slab (in the roof's shadow, so invisible from the light) and a cube
// whose shadow falls where the camera cannot see: both culled, the mask still exact.
TEST(CcVolume, CullsHiddenAndUnseenCastersExactly) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene;
  add_mesh(scene, box_mesh("floor", {-20, -0.2, -20}, {20, 0, 20}));
  add_mesh(scene, box_mesh("roof", {-2.5, 3.0, -2.5}, {2.5, 3.2, 2.5}));
  add_mesh(scene, box_mesh("under_roof", {-0.5, 1.0, -0.5}, {0.5, 2.0, 0.5}));
  add_mesh(scene, box_mesh("behind_camera", {-0.5, 1.0, 14.0}, {0.5, 2.0, 15.0}));
  geom::Light light;
  light.name = "key";
  light.kind = geom::LightKind::kDirectional;
  light.direction = glm::normalize(glm::dvec3(0.1, -1.0, 0.05));
  scene.lights.push_back(light);
  scene.cameras.push_back(look_at("front", {0.0, 6.0, 9.0}, {0.0, 0.0, 0.0}));
  auto view = open_view(scene);
  ASSERT_TRUE(view);
  // Default: the caster behind the camera shadows only floor the eye cannot see.
  const Comparison c = compare_with_zfail(view->renderer, view->frame, "culling");
  ASSERT_GT(c.zfail.counts.shadowed, 100u);  // the roof's shadow is in view
  EXPECT_EQ(c.differing, 0u);
  EXPECT_GE(stats_extra(c.cc, "casters_culled_unseen"), 1.0);
  // With light-view culling the cube under the roof, hidden from the light, goes too.
  const Comparison l = compare_with_zfail(view->renderer, view->frame, "culling_light", true);
  EXPECT_EQ(l.differing, 0u);
  EXPECT_GE(stats_extra(l.cc, "casters_culled"), 2.0);
  EXPECT_GE(stats_extra(l.cc, "casters_culled_light"), 1.0);
  EXPECT_LT(l.cc.sv_fragments, c.cc.sv_fragments);
}

// The paper's corridor: volumes of the trusses cross mostly empty space, so clamping must
// cut the fill.
TEST(CcVolume, CorridorFillBelowZFail) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = samples::find_scene("corridor")->make(std::nullopt);
  auto view = open_view(scene);
  ASSERT_TRUE(view);
  const Comparison c = compare_with_zfail(view->renderer, view->frame, "corridor_fill");
  expect_close(c, "corridor_fill");
  std::printf("  corridor: fill %llu vs %llu, covering %llu vs %llu pixels (cc vs sv-zfail)\n",
              static_cast<unsigned long long>(c.cc.fill_pixels),
              static_cast<unsigned long long>(c.zfail.fill_pixels),
              static_cast<unsigned long long>(c.cc.covered_pixels),
              static_cast<unsigned long long>(c.zfail.covered_pixels));
  EXPECT_GT(c.cc.fill_pixels, 0u);
  EXPECT_LT(c.cc.fill_pixels, c.zfail.fill_pixels);
  EXPECT_EQ(c.cc.fill_pixels, c.cc.sv_fragments);
  EXPECT_LE(c.cc.covered_pixels, c.zfail.covered_pixels);
}

// v and r are measured once per GL renderer and stored: a second Renderer (a later run)
// clamps with the stored numbers from its first frame; a broken file is measured anew and
// rewritten, never an error.
TEST(CcVolume, CostsAreMeasuredOnceAndStored) {
  SHADOWKIT_REQUIRE_GL();
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("shadowkit-cc-costs-test-" +
       std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + ".json");
  std::filesystem::remove(file);
  const char* before = std::getenv("SHADOWKIT_CC_COSTS");
  const std::string saved = before != nullptr ? before : "";
  ::setenv("SHADOWKIT_CC_COSTS", file.c_str(), 1);
  const geom::Scene scene = samples::find_scene("cubes")->make(std::nullopt);
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  auto run = [&] {
    auto renderer = Renderer::create(*shared_context(), scene);
    EXPECT_TRUE(renderer.ok());
    return render_or_die(*renderer, *frame, "cc").stats;
  };
  const Stats first = run();
  EXPECT_EQ(stats_extra(first, "cc_costs_stored"), 0.0);
  ASSERT_TRUE(std::filesystem::exists(file));
  const std::optional<cc::VolumeCosts> stored =
      cc::load_volume_costs(reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  ASSERT_TRUE(stored.has_value());
  EXPECT_NEAR(stored->vertex_ms * 1e6, stats_extra(first, "cc_vertex_cost_ns"), 1e-9);
  const Stats second = run();
  EXPECT_EQ(stats_extra(second, "cc_costs_stored"), 1.0);
  for (const char* key : {"cc_vertex_cost_ns", "cc_raster_cost_ns"}) {
    EXPECT_NEAR(stats_extra(second, key), stats_extra(first, key), 1e-9 * stats_extra(first, key))
        << key;  // through the file's decimal digits
  }
  std::ofstream(file) << "{ not json";
  const Stats third = run();
  EXPECT_EQ(stats_extra(third, "cc_costs_stored"), 0.0);
  EXPECT_TRUE(cc::load_volume_costs(reinterpret_cast<const char*>(glGetString(GL_RENDERER))));
  std::filesystem::remove(file);
  if (before != nullptr) {
    ::setenv("SHADOWKIT_CC_COSTS", saved.c_str(), 1);
  } else {
    ::unsetenv("SHADOWKIT_CC_COSTS");
  }
}

TEST(CcVolume, StatsJsonHasTheCcKeys) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(geom::LightKind::kSpot);
  auto view = open_view(scene);
  ASSERT_TRUE(view);
  const RenderResult cc = render_or_die(view->renderer, view->frame, "cc");
  const std::string json = to_json(cc.stats);
  expect_json_keys(json, {"\"fill_pixels\"", "\"stencil_updates\"", "\"casters_culled\"",
                          "\"intervals_per_caster\"", "\"cc_culling\"", "\"cc_clamping\"",
                          "\"stencil_volumes\"", "\"cc_eye_queries\""});
}

// Slicing planes hold the eye, face the light, and cut the image into equal strips across
// the light's image direction; a wedge is the half-spaces of its first and last slices.
TEST(CcSlicing, PlanesThroughTheEyeFacingTheLight) {
  const glm::dvec3 eye(1.0, 2.0, 3.0);
  const glm::dmat4 clip = glm::perspective(1.0, 4.0 / 3.0, 0.1, 100.0) *
                          glm::lookAt(eye, eye + glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0));
  const glm::dvec4 light(eye + glm::dvec3(50.0, 0.0, -10.0), 1.0);  // far off to the right
  const cc::Slicing slicing = cc::make_slicing(clip, light, 4);
  ASSERT_EQ(slicing.planes.size(), 5u);
  EXPECT_NEAR(slicing.direction.x, 1.0, 1e-9);
  for (const glm::dvec4& p : slicing.planes) {
    EXPECT_NEAR(glm::dot(p, glm::dvec4(eye, 1.0)), 0.0, 1e-9);
    EXPECT_GT(glm::dot(p, light), 0.0);  // the light lies beyond the image: every plane faces it
  }
  // A point straight ahead lies in slice 1 or 2 of 4 (x = 0 in NDC is their boundary).
  const glm::dvec4 ahead(eye + glm::dvec3(0.1, 0.0, -5.0), 1.0);
  EXPECT_GT(glm::dot(slicing.planes[2], ahead), 0.0);
  EXPECT_LT(glm::dot(slicing.planes[3], ahead), 0.0);
  const std::vector<uint8_t> flags = {0, 0, 1, 0};
  const cc::Wedge wedge = cc::occupied_wedge(slicing, flags);
  ASSERT_EQ(wedge.count, 2);
  EXPECT_GE(glm::dot(wedge.planes[0], ahead), 0.0);
  EXPECT_GE(glm::dot(wedge.planes[1], ahead), 0.0);
  const glm::dvec4 left(eye + glm::dvec3(-3.0, 0.0, -5.0), 1.0);
  EXPECT_LT(glm::dot(wedge.planes[0], left), 0.0);
  EXPECT_EQ(cc::occupied_wedge(slicing, std::vector<uint8_t>{0, 0, 0, 0}).count, 0);
  EXPECT_EQ(cc::occupied_wedge(slicing, std::vector<uint8_t>{1, 1, 1, 1}).count, 0);
}

// Receiver tiles stand for a big object's surface cell by cell: together they cover it, each
// holds only surface, and a thin diagonal strip leaves the cells it misses out.
TEST(CcReceiverTiles, TilesCoverTheSurfaceAndOnlyIt) {
  const geom::Mesh floor = box_mesh("floor", {-6, -0.2, -6}, {6, 0, 6});
  const std::vector<cc::ReceiverTile> tiles = cc::receiver_tiles(floor, 1.0, 64);
  // 12 x 1 x 12 cells, one tile per plane in each: top and bottom in every cell, a side in
  // each border cell.
  EXPECT_EQ(tiles.size(), 144u + 144u + 4u * 12u);
  geom::Bounds all;
  for (const cc::ReceiverTile& tile : tiles) {
    const geom::Bounds& t = tile.bounds;
    ASSERT_TRUE(tile.has_plane);
    for (const glm::dvec3& p : tile.points)
      EXPECT_NEAR(glm::dot(glm::dvec3(tile.plane), p) + tile.plane.w, 0.0, 1e-12);
    // The tile's points are its clipped surface: they span exactly its bounds.
    geom::Bounds spanned;
    for (const glm::dvec3& p : tile.points) spanned.extend(p);
    EXPECT_EQ(spanned.min, t.min);
    EXPECT_EQ(spanned.max, t.max);
    EXPECT_LE(t.max.x - t.min.x, 1.0 + 1e-9);
    EXPECT_LE(t.max.z - t.min.z, 1.0 + 1e-9);
    all.extend(t.min);
    all.extend(t.max);
  }
  EXPECT_EQ(all.min, glm::dvec3(-6, -0.2, -6));
  EXPECT_EQ(all.max, glm::dvec3(6, 0, 6));

  geom::Mesh strip;  // one triangle along the diagonal of a 10 x 10 square
  strip.positions = {{0, 0, 0}, {10, 0, 10}, {10, 0, 9.5}};
  strip.indices = {0, 1, 2};
  const std::vector<cc::ReceiverTile> cells = cc::receiver_tiles(strip, 1.0, 64);
  EXPECT_GE(cells.size(), 10u);
  EXPECT_LT(cells.size(), 30u);  // of the 100 cells of the grid
  for (const cc::ReceiverTile& tile : cells) {
    const geom::Bounds& c = tile.bounds;
    // A tile holds part of the triangle, which lies within 0.5 of the diagonal x = z.
    EXPECT_LT(c.min.x - c.max.z, 1e-9);
    EXPECT_LT(c.min.z - c.max.x, 0.5 + 1e-9);
  }
  // A small object is its own box.
  EXPECT_EQ(cc::receiver_tiles(box_mesh("cube", {0, 0, 0}, {0.5, 0.5, 0.5}), 1.0, 64).size(), 1u);
}

}  // namespace

// A wall standing on the floor's edge cuts the floor's top out of the tiles under it (nobody
// outside the wall sees it); without it, those tiles reach under the wall.
TEST(CcReceiverTiles, ConvexBlockersCutWhatTheyCover) {
  const geom::Mesh floor = box_mesh("floor", {-6, -0.2, -6}, {6, 0, 6});
  const geom::Mesh wall = box_mesh("wall", {-6, 0, -6}, {6, 3, -5.5});
  const cc::ConvexSolid solid{
      geom::compute_bounds(wall),
      cc::front_planes(wall, std::vector<uint8_t>(wall.face_count(), 1), 32)};
  ASSERT_EQ(solid.planes.size(), 6u);
  auto top_tiles_under_wall = [](const std::vector<cc::ReceiverTile>& tiles) {
    size_t top = 0, under = 0;
    for (const cc::ReceiverTile& tile : tiles) {
      if (tile.plane.y < 0.5) continue;  // bottom and sides: not covered
      ++top;
      under += tile.bounds.min.z < -5.5;
    }
    return std::pair(top, under);
  };
  const std::vector<cc::ReceiverTile> cut =
      cc::receiver_tiles(floor, 1.0, 64, std::span(&solid, 1), 1e-9);
  EXPECT_EQ(cut.size(), 336u);  // the first row's top tiles keep their part beyond the wall
  EXPECT_EQ(top_tiles_under_wall(cut), (std::pair<size_t, size_t>(144u, 0u)));
  EXPECT_EQ(top_tiles_under_wall(cc::receiver_tiles(floor, 1.0, 64)),
            (std::pair<size_t, size_t>(144u, 12u)));
}

// The front-plane test: a floor slab lit from above has one light-facing plane, its top; a
// box standing on it lies in front (no receiver of the floor's volume), one sunk into it does
// not; items of one convex solid never hold each other.
TEST(CcRoles, FrontPlanesAndConvexSolids) {
  const geom::Mesh floor = box_mesh("floor", {-6, -0.2, -6}, {6, 0, 6});
  std::vector<uint8_t> lit(floor.face_count());
  const glm::dvec3 light(1.0, 5.0, 2.0);
  for (size_t f = 0; f < floor.face_count(); ++f) {
    const glm::dvec3& a = floor.positions[floor.indices[3 * f]];
    const glm::dvec3& b = floor.positions[floor.indices[3 * f + 1]];
    const glm::dvec3& c = floor.positions[floor.indices[3 * f + 2]];
    lit[f] = glm::dot(glm::cross(b - a, c - a), light - a) > 0.0;
  }
  const std::vector<glm::dvec4> planes = cc::front_planes(floor, lit, 8);
  ASSERT_EQ(planes.size(), 1u);  // two coplanar top triangles, one plane
  EXPECT_NEAR(planes[0].y, 1.0, 1e-12);
  EXPECT_NEAR(planes[0].w, 0.0, 1e-12);
  EXPECT_TRUE(cc::front_planes(floor, lit, 0).empty());  // more planes than allowed: none

  const double pad = 0.01;
  auto grown = [&](glm::dvec3 lo, glm::dvec3 hi) {
    geom::Bounds b;
    b.extend(lo - glm::dvec3(pad));
    b.extend(hi + glm::dvec3(pad));
    return b;
  };
  const std::vector<geom::Bounds> world = {
      grown({-6, -0.2, -6}, {6, 0, 6}),    // 0: the floor (caster)
      grown({0, 0, 0}, {1, 1, 1}),         // 1: a box standing on it
      grown({2, -0.1, 2}, {3, 1, 3}),      // 2: a box sunk into it
      grown({-6, -0.2, -6}, {0, -0.2, 0})  // 3: a tile of the floor's own underside
  };
  cc::Roles roles;
  roles.front_planes = planes;
  roles.front_offsets = {0, 1, 1, 1, 1};
  roles.world = world;
  roles.world_pad = pad;
  roles.plane_tolerance = 1e-9;
  EXPECT_FALSE(cc::may_hold(roles, 0, 1));
  EXPECT_TRUE(cc::may_hold(roles, 0, 2));
  EXPECT_TRUE(cc::may_hold(roles, 0, 3));  // behind the top: only convexity rules it out
  roles.solid = {7, cc::Roles::kNoSolid, cc::Roles::kNoSolid, 7};
  EXPECT_FALSE(cc::may_hold(roles, 0, 3));
  EXPECT_TRUE(cc::may_hold(roles, 0, 2));
  EXPECT_TRUE(cc::may_hold(roles, 1, 0));  // no planes known for item 1: no test
}

}  // namespace shadow
