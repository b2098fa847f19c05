// SPDX-License-Identifier: GPL-3.0-or-later
// Shared by the renderer tests: a headless context (or a skip), tiny hand-built scenes, and
// mask comparison.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "shadow/image.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "../support/skip.hpp"
#include "geom/scene.hpp"
#include "samples/scenes.hpp"
#include "shadow/context.hpp"
#include "shadow/mask.hpp"
#include "shadow/ray_traced.hpp"
#include "shadow/renderer.hpp"

namespace shadow::testing {

// The frame size of the renderer tests: small enough to be quick, large enough that a wrong
// shadow shows in many pixels.
constexpr int kWidth = 160;
constexpr int kHeight = 120;

// "point", "spot" or "directional": for parameterised test names and failure messages.
inline const char* kind_name(geom::LightKind kind) {
  return geom::light_kind_name(kind);
}

// Every light kind as the values of a parameterised suite, named by kind_name:
// INSTANTIATE_TEST_SUITE_P(AllKinds, Suite, every_light_kind(), LightKindName()).
inline auto every_light_kind() {
  return ::testing::Values(geom::LightKind::kPoint, geom::LightKind::kSpot,
                           geom::LightKind::kDirectional);
}
struct LightKindName {
  std::string operator()(const ::testing::TestParamInfo<geom::LightKind>& info) const {
    return kind_name(info.param);
  }
};

// One context for the whole test program; nullptr (with the reason) when none can be made.
inline Context* shared_context(std::string* why = nullptr) {
  static std::optional<geom::Result<Context>> context;
  if (!context) context.emplace(Context::create());
  if (!context->ok()) {
    if (why) *why = context->error().to_string();
    return nullptr;
  }
  return &context->value();
}

#define SHADOWKIT_REQUIRE_GL()                                      \
  do {                                                              \
    std::string why_no_gl;                                          \
    if (::shadow::testing::shared_context(&why_no_gl) == nullptr) { \
      SHADOWKIT_SKIP("no headless GL context: " << why_no_gl);      \
    }                                                               \
  } while (0)

// An axis-aligned box, outward, as its own mesh (8 shared vertices, 12 triangles).
inline geom::Mesh box_mesh(const std::string& name, glm::dvec3 lo, glm::dvec3 hi) {
  geom::Mesh m;
  m.name = name;
  for (int i = 0; i < 8; ++i) {
    m.positions.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  }
  // Counter-clockwise seen from outside.
  m.indices = {0, 2, 3, 0, 3, 1,   // -z
               4, 5, 7, 4, 7, 6,   // +z
               0, 1, 5, 0, 5, 4,   // -y
               2, 6, 7, 2, 7, 3,   // +y
               0, 4, 6, 0, 6, 2,   // -x
               1, 3, 7, 1, 7, 5};  // +x
  return m;
}

inline void add_mesh(geom::Scene& scene, geom::Mesh mesh, glm::dmat4 world = glm::dmat4(1.0)) {
  scene.instances.push_back({mesh.name, static_cast<uint32_t>(scene.meshes.size()), world});
  scene.meshes.push_back(std::move(mesh));
}

inline geom::Camera look_at(const std::string& name, glm::dvec3 eye, glm::dvec3 target,
                            double znear = 0.05) {
  geom::Camera camera;
  camera.name = name;
  camera.world_from_camera = glm::inverse(glm::lookAt(eye, target, glm::dvec3(0, 1, 0)));
  camera.yfov = 0.9;
  camera.znear = znear;
  return camera;
}

// A unit cube floating over a closed floor slab (top face y = 0), a second, rotated box,
// and one light of the given kind above them.
inline geom::Scene cube_over_floor(geom::LightKind kind) {
  geom::Scene scene;
  add_mesh(scene, box_mesh("floor", {-6, -0.2, -6}, {6, 0, 6}));
  add_mesh(scene, box_mesh("cube", {-0.5, 1.0, -0.5}, {0.5, 2.0, 0.5}));
  add_mesh(scene, box_mesh("post", {-0.2, 0.0, -0.2}, {0.2, 1.2, 0.2}),
           glm::translate(glm::dmat4(1.0), glm::dvec3(1.8, 0.0, 0.9)) *
               glm::rotate(glm::dmat4(1.0), 0.6, glm::dvec3(0, 1, 0)));
  geom::Light light;
  light.name = "key";
  light.kind = kind;
  light.position = {0.7, 5.0, 0.9};
  light.direction = glm::normalize(glm::dvec3(-0.25, -1.0, -0.2));
  light.outer_cone = 0.9;
  light.inner_cone = 0.7;
  scene.lights.push_back(light);
  scene.cameras.push_back(look_at("overview", {4.5, 4.0, 6.0}, {0.0, 0.5, 0.0}));
  // Under the cube, looking down at the floor in its shadow: the eye is inside the volume.
  scene.cameras.push_back(look_at("inside_shadow", {0.05, 0.6, 0.1}, {-0.5, 0.0, -0.4}, 0.02));
  return scene;
}

// Pixels whose mask values differ.
inline size_t differing_pixels(const Mask& a, const Mask& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  size_t n = 0;
  for (size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i)
    n += a.pixels[i] != b.pixels[i];
  return n;
}

// With SHADOWKIT_TEST_OUTPUT set, writes both masks and their diff there (for a failing case).
inline void dump_masks(const std::string& name, const Mask& a, const Mask& b) {
  const char* dir = std::getenv("SHADOWKIT_TEST_OUTPUT");
  if (dir == nullptr) return;
  const std::string base = std::string(dir) + "/" + name;
  (void)write_png(a, base + "_a.png");
  (void)write_png(b, base + "_b.png");
  auto diff = compare(to_image(a), to_image(b));
  if (diff.ok()) (void)write_png(diff->diff, base + "_diff.png");
}

// One frame, or a test failure naming the method and the error (and an empty result).
inline RenderResult render_or_die(Renderer& renderer, const Frame& frame, const std::string& method,
                                  const MethodOptions& options = {}) {
  geom::Result<RenderResult> result =
      renderer.render(frame, {.method = method, .method_options = options});
  EXPECT_TRUE(result.ok()) << method << ": " << (result.ok() ? "" : result.error().to_string());
  if (!result.ok()) return {};
  return std::move(result.value());
}

// A method's own number from Stats::extra, or a test failure.
inline double stats_extra(const Stats& stats, const std::string& key) {
  for (const auto& [name, value] : stats.extra) {
    if (name == key) return value;
  }
  ADD_FAILURE() << "no stats key " << key;
  return -1.0;
}

// Every sample scene made with `kind`, uploaded once, and each of its cameras (or only the
// one named `only_camera`) at the test size: visit(scene_name, renderer, frame, view_name),
// view_name "scene_kind_camera". Failures carry the scene and camera.
template <class Visit>
void for_each_sample_view(geom::LightKind kind, Visit visit, const std::string& only_camera = {}) {
  for (const samples::SceneEntry& entry : samples::scenes()) {
    SCOPED_TRACE(std::string(entry.name) + "/" + kind_name(kind));
    const geom::Scene scene = entry.make(kind);
    auto renderer = Renderer::create(*shared_context(), scene);
    ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
    for (const geom::Camera& camera : scene.cameras) {
      if (!only_camera.empty() && camera.name != only_camera) continue;
      SCOPED_TRACE(camera.name);
      auto frame = make_frame(scene, {.width = kWidth, .height = kHeight, .camera = camera.name});
      ASSERT_TRUE(frame.ok());
      const std::string view = std::string(entry.name) + "_" + kind_name(kind) + "_" + camera.name;
      visit(std::string(entry.name), *renderer, *frame, view);
    }
  }
}

// Every `keys` entry (a quoted JSON key, e.g. "\"fill_pixels\"") appears in `json`.
inline void expect_json_keys(const std::string& json, std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " missing in " << json;
  }
}

// Pixels where `a` differs from `reference` and from the ray-traced `truth`, and the
// reference's 3x3 neighbourhood is uniform: not explained by a boundary. A pixel where `a`
// agrees with the ray tracer is a feature below the pixel's size (a gap between shadows
// narrower than a pixel, as in the cubes' lattice) that the reference's triangles round
// the other way, not a wrong volume. With truth = reference: the differences off boundaries.
struct OffBoundary {
  size_t pixels = 0;
  size_t adjacent = 0;  // of them, those with another differing pixel beside them
};
inline OffBoundary off_boundary(const Mask& a, const Mask& reference, const Mask& truth) {
  OffBoundary n;
  const int w = reference.width, h = reference.height;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const uint8_t v = reference.pixels[i];
      if (a.pixels[i] == v || a.pixels[i] == truth.pixels[i]) continue;
      bool uniform = true;
      for (int yy = std::max(0, y - 1); yy <= std::min(h - 1, y + 1); ++yy) {
        for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1); ++xx) {
          uniform = uniform && reference.pixels[static_cast<size_t>(yy) * w + xx] == v;
        }
      }
      if (!uniform) continue;
      ++n.pixels;
      bool alone = true;
      for (int yy = std::max(0, y - 1); yy <= std::min(h - 1, y + 1); ++yy) {
        for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1); ++xx) {
          const size_t j = static_cast<size_t>(yy) * w + xx;
          alone = alone && (j == i || a.pixels[j] == reference.pixels[j]);
        }
      }
      n.adjacent += !alone;
    }
  }
  return n;
}

// `scene` with everything (instances, lights, cameras) moved by `offset`: the same images,
// with the coordinates' rounding of somewhere else.
inline geom::Scene translated(geom::Scene scene, const glm::dvec3& offset) {
  const glm::dmat4 move = glm::translate(glm::dmat4(1.0), offset);
  for (geom::Instance& instance : scene.instances) {
    instance.world_from_object = move * instance.world_from_object;
  }
  for (geom::Light& light : scene.lights) light.position += offset;
  for (geom::Camera& camera : scene.cameras) {
    camera.world_from_camera = move * camera.world_from_camera;
  }
  return scene;
}

// Pixels whose rasterized visible surface (the G-buffer every method shares, `rt` included)
// is not what Embree's primary ray through the pixel's centre hits: covered on one side
// only, or a point farther than `tolerance` of its distance from the eye from the ray's hit.
// On an outline a pixel centre within rounding of an edge may go either way.
inline size_t primary_mismatches(const geom::Scene& scene, const Frame& frame,
                                 const SurfaceBuffer& raster, double tolerance = 1e-3) {
  const SurfaceBuffer rays = trace_primary(scene, frame.camera, frame.width, frame.height);
  const glm::dvec3 eye(frame.camera.world_from_camera[3]);
  size_t n = 0;
  for (size_t i = 0; i < rays.covered.size(); ++i) {
    if (rays.covered[i] != raster.covered[i]) {
      ++n;
    } else if (rays.covered[i]) {
      const glm::dvec3 hit(rays.position[i]);
      n += glm::distance(hit, glm::dvec3(raster.position[i])) > tolerance * glm::distance(hit, eye);
    }
  }
  return n;
}

inline size_t count_value(const Mask& m, uint8_t value) {
  size_t n = 0;
  for (uint8_t v : m.pixels) n += v == value;
  return n;
}

}  // namespace shadow::testing
