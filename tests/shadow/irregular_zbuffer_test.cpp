// SPDX-License-Identifier: GPL-3.0-or-later
// The irregular z-buffer (izb): the grid of lists and its hash (Johnson et al. 2005, §5)
// against brute force, conservative rasterization, the masks against the Embree reference
// on every sample scene and light kind, the two back ends against each other, and the
// Table 1 statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "izb/grid.hpp"
#include "render_test_support.hpp"
#include "samples/scenes.hpp"
#include "shadow/frame.hpp"
#include "shadow/renderer.hpp"
#include "shadow/stats.hpp"

namespace shadow {
namespace {

using namespace testing;
constexpr double kBudget = 0.0005;  // at most 0.05% of pixels may differ from rt

// A directional light straight down whose orthographic view maps world x, z in [-1, 1] onto
// the light's image plane.
izb::Light overhead_light() {
  izb::Light light;
  light.light = glm::vec4(0.0f, 1.0f, 0.0f, 0.0f);
  light.reference = 10.0f;
  light.clip_from_world.push_back(
      glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, -10.0f, 10.0f) *
      glm::lookAt(glm::vec3(0, 5, 0), glm::vec3(0), glm::vec3(0, 0, -1)));
  return light;
}

TEST(IzbGrid, HashPreservesAlignedTilesAndIsABijectionPerBlock) {
  const int logical = 96, physical = 32;
  for (int bj = 0; bj < logical / physical; ++bj) {
    for (int bi = 0; bi < logical / physical; ++bi) {
      std::set<uint32_t> block;
      for (int tj = 0; tj < physical; tj += izb::kTile) {
        for (int ti = 0; ti < physical; ti += izb::kTile) {
          std::set<uint32_t> tiles, cells;
          for (int y = 0; y < izb::kTile; ++y) {
            for (int x = 0; x < izb::kTile; ++x) {
              const int li = bi * physical + ti + x, lj = bj * physical + tj + y;
              const uint32_t c = izb::tiled_index(izb::physical_coords(li, lj, physical), physical);
              tiles.insert(c / (izb::kTile * izb::kTile));
              cells.insert(c);
              block.insert(c);
            }
          }
          EXPECT_EQ(tiles.size(), 1u) << "a logical tile split across physical tiles";
          EXPECT_EQ(cells.size(), static_cast<size_t>(izb::kTile * izb::kTile));
        }
      }
      EXPECT_EQ(block.size(), static_cast<size_t>(physical * physical));
    }
  }
  // Neighbouring blocks are shifted, so a cell and its neighbour one block over do not meet.
  EXPECT_NE(izb::physical_coords(3, 5, physical), izb::physical_coords(3 + physical, 5, physical));
  EXPECT_NE(izb::physical_coords(3, 5, physical), izb::physical_coords(3, 5 + physical, physical));
}

TEST(IzbGrid, ListsHoldExactlyTheBruteForceBuckets) {
  const izb::Light light = overhead_light();
  const izb::GridSize size{.logical = 64, .physical = 16};
  const int w = 40, h = 30;
  std::mt19937 random(5);
  std::uniform_real_distribution<float> coordinate(-1.0f, 1.0f);
  std::vector<glm::vec4> position(w * h), normal(w * h, glm::vec4(0, 1, 0, 0));
  for (size_t i = 0; i < position.size(); ++i) {
    // Clustered points (a dense corner) and a few uncovered and back-facing pixels.
    const float s = i % 3 == 0 ? 0.1f : 1.0f;
    position[i] = glm::vec4(coordinate(random) * s, 0.0f, coordinate(random) * s, 1.0f);
    if (i % 17 == 0) position[i].w = 0.0f;
    if (i % 23 == 0) normal[i] = glm::vec4(0, -1, 0, 0);
  }
  izb::Grid grid;
  grid.reset(w, h, size, 1);
  izb::construct(light, position, normal, grid);
  grid.count_cells();

  std::vector<std::vector<uint32_t>> expected(grid.physical_cells());
  size_t sample_count = 0;
  std::set<uint32_t> cells;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t g = static_cast<size_t>(y) * w + x;
      const uint32_t i = grid.sample_index(x, y);
      EXPECT_EQ(grid.sample_pixel(i), glm::ivec2(x, y));
      izb::Sample s;
      const bool is_sample =
          position[g].w != 0.0f &&
          izb::make_sample(light, size, glm::vec3(position[g]), glm::vec3(normal[g]), s);
      EXPECT_EQ(is_sample, grid.samples[i].cell != izb::kEmpty) << x << "," << y;
      if (!is_sample) continue;
      EXPECT_EQ(s.cell, grid.samples[i].cell);
      const int li = static_cast<int>(s.cell) % size.logical;
      const int lj = static_cast<int>(s.cell) / size.logical;
      expected[izb::tiled_index(izb::physical_coords(li, lj, size.physical), size.physical)]
          .push_back(i);
      cells.insert(s.cell);
      ++sample_count;
    }
  }
  for (auto& bucket : expected) std::sort(bucket.begin(), bucket.end());
  ASSERT_GT(sample_count, position.size() / 2);
  size_t listed = 0;
  for (uint32_t c = 0; c < grid.physical_cells(); ++c) {
    std::vector<uint32_t> list;
    for (uint32_t s = grid.head[c]; s != izb::kEmpty; s = grid.next[s]) list.push_back(s);
    std::sort(list.begin(), list.end());
    EXPECT_EQ(list, expected[c]) << "physical cell " << c;
    listed += list.size();
  }
  EXPECT_EQ(listed, sample_count);
  EXPECT_EQ(grid.stats[0].samples, sample_count);
  EXPECT_EQ(grid.stats[0].logical_cells_used, cells.size());
  for (int lj = 0; lj < size.logical; ++lj) {
    for (int li = 0; li < size.logical; ++li) {
      EXPECT_EQ(grid.cell_used(0, li, lj), cells.count(lj * size.logical + li) == 1);
    }
  }
}

TEST(IzbGrid, ConservativeRasterCoversEveryCellATriangleTouches) {
  const izb::Light light = overhead_light();
  const int logical = 32;
  // An exact case in cell units (world x = cell * 2 / 32 - 1; world z runs against cell y).
  auto world = [&](float cx, float cy) {
    return glm::vec3(cx * 2.0f / logical - 1.0f, 0.5f, 1.0f - cy * 2.0f / logical);
  };
  const glm::vec3 corner[3] = {world(0.5f, 0.5f), world(2.5f, 0.5f), world(0.5f, 2.5f)};
  const izb::Footprint f = izb::footprint(light, 0, logical, corner);
  ASSERT_EQ(f.vertex_count, 3);
  for (glm::ivec2 c : {glm::ivec2(0, 0), glm::ivec2(1, 0), glm::ivec2(2, 0), glm::ivec2(0, 1),
                       glm::ivec2(1, 1), glm::ivec2(0, 2), glm::ivec2(2, 1), glm::ivec2(1, 2)}) {
    EXPECT_TRUE(izb::covers(f, c.x, c.y)) << c.x << "," << c.y;
  }
  for (glm::ivec2 c : {glm::ivec2(2, 2), glm::ivec2(3, 0), glm::ivec2(0, 3)}) {
    EXPECT_FALSE(izb::covers(f, c.x, c.y)) << c.x << "," << c.y;  // centre test would miss more
  }
  // Random triangles: every cell a dense set of interior points lands in is covered.
  std::mt19937 random(11);
  std::uniform_real_distribution<float> coordinate(-1.2f, 1.2f);
  for (int t = 0; t < 200; ++t) {
    glm::vec3 v[3];
    for (glm::vec3& p : v)
      p = glm::vec3(coordinate(random), coordinate(random), coordinate(random));
    const izb::Footprint fp = izb::footprint(light, 0, logical, v);
    size_t covered = 0;
    for (int lj = 0; lj < logical; ++lj) {
      for (int li = 0; li < logical; ++li) covered += izb::covers(fp, li, lj);
    }
    std::set<std::pair<int, int>> touched;
    const int steps = 120;
    for (int a = 0; a <= steps; ++a) {
      for (int b = 0; a + b <= steps; ++b) {
        const float u = static_cast<float>(a) / steps, w = static_cast<float>(b) / steps;
        const glm::vec3 p = v[0] + u * (v[1] - v[0]) + w * (v[2] - v[0]);
        const glm::vec4 clip = light.clip_from_world[0] * glm::vec4(p, 1.0f);
        const int li = static_cast<int>(std::floor((clip.x * 0.5f + 0.5f) * logical));
        const int lj = static_cast<int>(std::floor((clip.y * 0.5f + 0.5f) * logical));
        if (li < 0 || lj < 0 || li >= logical || lj >= logical) continue;
        touched.insert({li, lj});
        EXPECT_TRUE(li >= fp.cells.x && li <= fp.cells.z && lj >= fp.cells.y && lj <= fp.cells.w);
        EXPECT_TRUE(izb::covers(fp, li, lj))
            << "triangle " << t << " misses cell " << li << "," << lj;
      }
    }
    EXPECT_GE(covered, touched.size());
  }
}

// rasterize() walks each row's covered span instead of testing every cell: the span must be
// exactly the cells covers() accepts, for every row, also for thin, huge and clipped
// triangles (points behind the light are clipped by footprint()).
TEST(IzbGrid, CoveredSpanIsExactlyTheCoveredCellsOfEachRow) {
  const izb::Light light = overhead_light();
  const int logical = 64;
  std::mt19937 random(23);
  std::uniform_real_distribution<float> coordinate(-1.3f, 1.3f), small(-0.02f, 0.02f);
  size_t rows = 0, cells = 0;
  for (int t = 0; t < 600; ++t) {
    glm::vec3 v[3];
    for (glm::vec3& p : v)
      p = glm::vec3(coordinate(random), coordinate(random), coordinate(random));
    if (t % 3 == 1) v[2] = v[0] + glm::vec3(small(random), 0.1f, small(random));  // sliver
    if (t % 3 == 2) v[1].x = v[0].x;  // an edge along a grid axis
    const izb::Footprint f = izb::footprint(light, 0, logical, v);
    for (int lj = -1; lj <= logical; ++lj) {
      for (int x0 : {0, 5}) {
        const int x1 = logical - 1 - x0;
        const glm::ivec2 span = izb::covered_span(f, lj, x0, x1);
        for (int li = x0; li <= x1; ++li) {
          const bool in_span = li >= span.x && li <= span.y;
          ASSERT_EQ(in_span, izb::covers(f, li, lj))
              << "triangle " << t << " cell " << li << "," << lj;
          cells += in_span;
        }
        rows += span.x <= span.y;
      }
    }
  }
  EXPECT_GT(rows, 1000u);
  EXPECT_GT(cells, 10000u);
}

class IzbLights : public ::testing::TestWithParam<geom::LightKind> {};

// Every sample scene and camera: izb (both back ends) against rt, and the back ends against
// each other.
TEST_P(IzbLights, EverySampleSceneMatchesRayTracedReference) {
  SHADOWKIT_REQUIRE_GL();
  const size_t budget = static_cast<size_t>(kBudget * kWidth * kHeight);
  size_t shadowed_total = 0;
  for_each_sample_view(GetParam(), [&](const std::string&, Renderer& renderer, const Frame& frame,
                                       const std::string& view) {
    const RenderResult rt = render_or_die(renderer, frame, "rt");
    const RenderResult cpu =
        render_or_die(renderer, frame, "izb", {.izb_backend = IzbBackend::kCpu});
    const RenderResult gpu =
        render_or_die(renderer, frame, "izb", {.izb_backend = IzbBackend::kGl});
    const size_t cpu_rt = differing_pixels(cpu.mask, rt.mask);
    const size_t gl_rt = differing_pixels(gpu.mask, rt.mask);
    const size_t cpu_gl = differing_pixels(cpu.mask, gpu.mask);
    std::printf("  %-34s shadowed %5zu  cpu/rt %zu  gl/rt %zu  cpu/gl %zu\n", view.c_str(),
                count_value(rt.mask, kMaskShadowed), cpu_rt, gl_rt, cpu_gl);
    EXPECT_LE(cpu_rt, budget);
    EXPECT_LE(gl_rt, budget);
    // Same layout and formulas in float on both sides; only the compilers' rounding of
    // the same expressions may differ, which moves exact ties at most.
    EXPECT_LE(cpu_gl, 2u);
    testing::dump_masks("izb_" + view, cpu.mask, rt.mask);
    shadowed_total += count_value(rt.mask, kMaskShadowed);
  });
  EXPECT_GT(shadowed_total, 1000u);  // the scenes do cast shadows, so the test can fail
}

INSTANTIATE_TEST_SUITE_P(AllKinds, IzbLights, every_light_kind(), LightKindName());

double value(const std::vector<std::pair<std::string, double>>& table, const std::string& key) {
  for (const auto& [name, v] : table) {
    if (name == key) return v;
  }
  ADD_FAILURE() << key << " missing";
  return -1.0;
}

// llvmpipe ends an invocation's loops after 65,535 iterations in all: with one invocation per
// triangle, a roof over half of a 512x512 logical grid lost its far rows on the GL back end,
// and the shadow there read as lit (before the raster jobs: 1,301 of 19,200 pixels off the
// CPU back end, 70,544 grid fragments of 311,915; the corridor at 768x768 with a sun: 7,966
// of 589,824 pixels). The back ends must agree, on the cells rasterized too.
TEST(Izb, BackEndsAgreeWhereOneTriangleCoversMostOfTheGrid) {
  SHADOWKIT_REQUIRE_GL();
  geom::Scene scene = cube_over_floor(geom::LightKind::kDirectional);
  // A roof over half the floor, above the eye: two triangles over half the light's grid.
  add_mesh(scene, box_mesh("roof", {-6, 6, -6}, {0, 6.2, 6}));
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  MethodOptions options{.izb_backend = IzbBackend::kCpu, .izb_logical = 512};
  const RenderResult cpu = render_or_die(*renderer, *frame, "izb", options);
  options.izb_backend = IzbBackend::kGl;
  const RenderResult gpu = render_or_die(*renderer, *frame, "izb", options);
  ASSERT_GT(count_value(cpu.mask, kMaskShadowed), 1000u);
  dump_masks("izb_roof", gpu.mask, cpu.mask);
  EXPECT_LE(differing_pixels(cpu.mask, gpu.mask), 1u);  // 0.01% of 19,200: ties only
  ASSERT_EQ(cpu.stats.light_views.size(), 1u);
  ASSERT_EQ(gpu.stats.light_views.size(), 1u);
  const double cpu_fragments = value(cpu.stats.light_views[0], "grid_fragments");
  EXPECT_GT(cpu_fragments, 65535.0);
  EXPECT_NEAR(value(gpu.stats.light_views[0], "grid_fragments"), cpu_fragments,
              1e-4 * cpu_fragments);
}

// Table 1 per light view: consistent counts on both back ends, one view for spot lights and
// six for point lights, and the samples covering exactly the lit and shadowed pixels.
TEST(Izb, TableOneStatsAreConsistent) {
  SHADOWKIT_REQUIRE_GL();
  for (geom::LightKind kind : {geom::LightKind::kSpot, geom::LightKind::kPoint}) {
    const geom::Scene scene = cube_over_floor(kind);
    auto renderer = Renderer::create(*shared_context(), scene);
    ASSERT_TRUE(renderer.ok());
    auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
    ASSERT_TRUE(frame.ok());
    for (IzbBackend backend : {IzbBackend::kCpu, IzbBackend::kGl}) {
      SCOPED_TRACE(std::string(kind_name(kind)) + (backend == IzbBackend::kGl ? " gl" : " cpu"));
      const RenderResult r = render_or_die(*renderer, *frame, "izb", {.izb_backend = backend});
      ASSERT_EQ(r.stats.light_views.size(), kind == geom::LightKind::kPoint ? 6u : 1u);
      double samples = 0.0, shadowed_tests = 0.0;
      for (const auto& view : r.stats.light_views) {
        const double n = value(view, "samples");
        samples += n;
        // List lengths sum to the sample count.
        EXPECT_NEAR(value(view, "avg_list_length") * value(view, "physical_cells_used"), n,
                    1e-6 * n);
        EXPECT_LE(value(view, "physical_cells_used"), value(view, "logical_cells_used"));
        EXPECT_LE(value(view, "grid_fragments_masked"), value(view, "grid_fragments"));
        EXPECT_LE(value(view, "edge_tests"), value(view, "list_visits"));
        EXPECT_LE(value(view, "sample_tests"), value(view, "edge_tests"));
        EXPECT_LE(value(view, "sample_tests_depth_pass"), value(view, "sample_tests"));
        EXPECT_NEAR(value(view, "depth_complexity") * n, value(view, "sample_tests"), 1e-6 * n + 1);
        EXPECT_LE(value(view, "stencil_width"), value(view, "logical_grid"));
        shadowed_tests += value(view, "sample_tests_depth_pass");
      }
      const MaskCounts& c = r.stats.counts;
      // Every light-facing pixel is a sample (a few grazing ones more: the slack).
      EXPECT_GE(samples, static_cast<double>(c.lit + c.shadowed));
      EXPECT_LE(samples, static_cast<double>(c.lit + c.shadowed) + 0.01 * kWidth * kHeight);
      EXPECT_GE(shadowed_tests, static_cast<double>(c.shadowed));  // each one lowered Znear once
      EXPECT_GT(c.shadowed, 100u);
      const std::string json = to_json(r.stats);
      expect_json_keys(json,
                       {"\"light_views\"", "\"depth_complexity\"", "\"grid_fragments\"",
                        "\"izb_construct_ns_per_point\"", "\"izb_raster_ns_per_triangle_sample\"",
                        "\"izb_construct\"", "\"izb_raster\""});
    }
  }
}

// --viz samples replaces the image by the light-view sample picture; the mask stays.
TEST(Izb, VizSamplesDrawsTheLightViewDensity) {
  SHADOWKIT_REQUIRE_GL();
  const geom::Scene scene = cube_over_floor(geom::LightKind::kSpot);
  auto renderer = Renderer::create(*shared_context(), scene);
  ASSERT_TRUE(renderer.ok());
  auto frame = make_frame(scene, {.width = kWidth, .height = kHeight});
  ASSERT_TRUE(frame.ok());
  for (IzbBackend backend : {IzbBackend::kCpu, IzbBackend::kGl}) {
    const RenderResult shaded = render_or_die(*renderer, *frame, "izb", {.izb_backend = backend});
    const RenderResult viz =
        render_or_die(*renderer, *frame, "izb", {.viz = Viz::kSamples, .izb_backend = backend});
    ASSERT_EQ(viz.image.pixels.size(), shaded.image.pixels.size());
    EXPECT_EQ(differing_pixels(viz.mask, shaded.mask), 0u);
    size_t dots = 0;
    for (size_t i = 0; i < viz.image.pixels.size(); i += 4) dots += viz.image.pixels[i] >= 40;
    EXPECT_GT(dots, 500u);
    EXPECT_NE(viz.image.pixels, shaded.image.pixels);
  }
}

}  // namespace
}  // namespace shadow
