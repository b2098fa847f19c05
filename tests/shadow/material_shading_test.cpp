// SPDX-License-Identifier: GPL-3.0-or-later
// Shading from materials: the Duck looks yellow (its base colour texture, sRGB), vertex
// normals shade smoothly, a missing texture falls back to the factor, and none of it moves a
// pixel of any method's mask (the facing test keeps the flat geometric normal).
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include <glm/vec3.hpp>

#include "geom/io.hpp"
#include "render_test_support.hpp"
#include "shadow/frame.hpp"
#include "support/cli_runner.hpp"

namespace shadow::testing {
namespace {

namespace fs = std::filesystem;

std::optional<geom::Scene> duck() {
  const std::optional<fs::path> dir = testing_support::corpus_dir();
  if (!dir) return std::nullopt;
  geom::Result<geom::Scene> scene =
      geom::load(*dir / "gltf/Duck/Duck.gltf", {.images = geom::ImageData::kDecoded});
  EXPECT_TRUE(scene.ok()) << (scene.ok() ? "" : scene.error().to_string());
  if (!scene.ok()) return geom::Scene{};
  return std::move(scene).value();
}

#define REQUIRE_DUCK(var)                                              \
  SHADOWKIT_REQUIRE_GL();                                              \
  const std::optional<geom::Scene> var = duck();                       \
  if (!var) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)"); \
  ASSERT_FALSE(var->meshes.empty())

// The mean linear-ish RGB (0..1, as stored) of the pixels the mask says are geometry.
glm::dvec3 mean_covered_colour(const RenderResult& r) {
  glm::dvec3 sum(0.0);
  size_t n = 0;
  for (size_t i = 0; i < r.mask.pixels.size(); ++i) {
    if (r.mask.pixels[i] == 0) continue;
    const uint8_t* p = &r.image.pixels[4 * i];
    sum += glm::dvec3(p[0], p[1], p[2]) / 255.0;
    ++n;
  }
  return n ? sum / static_cast<double>(n) : sum;
}

struct Frames {
  RenderResult textured, plain;
};

// The scene as it was before materials shaded: no materials, normals or uvs.
geom::Scene without_surfaces(geom::Scene scene) {
  scene.materials.clear();
  scene.images.clear();
  for (geom::Mesh& mesh : scene.meshes) geom::drop_surface_attributes(mesh);
  return scene;
}

Frames render_both(const geom::Scene& scene, const std::string& method) {
  Frames out;
  const Context& context = *shared_context();
  geom::Result<Frame> frame = make_frame(scene, {.width = 320, .height = 240});
  EXPECT_TRUE(frame.ok());
  if (!frame.ok()) return out;
  geom::Result<Renderer> textured = Renderer::create(context, scene);
  geom::Result<Renderer> plain = Renderer::create(context, without_surfaces(scene));
  EXPECT_TRUE(textured.ok() && plain.ok());
  if (!textured.ok() || !plain.ok()) return out;
  out.textured = render_or_die(*textured, *frame, method);
  out.plain = render_or_die(*plain, *frame, method);
  return out;
}

TEST(MaterialShading, DuckIsYellowAndItsMaskUnchanged) {
  REQUIRE_DUCK(scene);
  for (const char* method : {"rt", "sv-zfail", "sm", "hybrid"}) {
    SCOPED_TRACE(method);
    const Frames f = render_both(*scene, method);
    ASSERT_FALSE(f.textured.mask.pixels.empty());
    EXPECT_EQ(differing_pixels(f.textured.mask, f.plain.mask), 0u);
    const glm::dvec3 c = mean_covered_colour(f.textured);
    EXPECT_GT(c.r, 1.6 * c.b) << c.r << " " << c.g << " " << c.b;
    EXPECT_GT(c.g, 1.3 * c.b) << c.r << " " << c.g << " " << c.b;
    EXPECT_NE(f.textured.image.pixels, f.plain.image.pixels);
  }
}

// Vertex normals alone (no texture, a white factor): smooth shading differs from flat
// shading, the mask does not.
TEST(MaterialShading, VertexNormalsShadeButDoNotMask) {
  REQUIRE_DUCK(scene);
  geom::Scene normals_only = *scene;
  normals_only.materials[0].base_color_texture = {};
  geom::Scene flat = normals_only;
  flat.meshes[0].normals.clear();
  const Context& context = *shared_context();
  geom::Result<Frame> frame = make_frame(*scene, {.width = 320, .height = 240});
  ASSERT_TRUE(frame.ok());
  geom::Result<Renderer> smooth_renderer = Renderer::create(context, normals_only);
  geom::Result<Renderer> flat_renderer = Renderer::create(context, flat);
  ASSERT_TRUE(smooth_renderer.ok() && flat_renderer.ok());
  const RenderResult smooth = render_or_die(*smooth_renderer, *frame, "sv-zfail");
  const RenderResult faceted = render_or_die(*flat_renderer, *frame, "sv-zfail");
  EXPECT_EQ(differing_pixels(smooth.mask, faceted.mask), 0u);
  EXPECT_NE(smooth.image.pixels, faceted.image.pixels);
  // White factor, no texture: grey, not yellow.
  const glm::dvec3 c = mean_covered_colour(smooth);
  EXPECT_LT(std::abs(c.r - c.b), 0.05) << c.r << " " << c.b;
}

// An image that did not load leaves the material's factor: the frame still renders.
TEST(MaterialShading, MissingTextureFallsBackToFactor) {
  REQUIRE_DUCK(scene);
  geom::Scene missing = *scene;
  missing.images[0].rgba.clear();
  missing.materials[0].base_color_factor = {0.2, 0.4, 0.9, 1.0};
  const Context& context = *shared_context();
  geom::Result<Frame> frame = make_frame(missing, {.width = 320, .height = 240});
  ASSERT_TRUE(frame.ok());
  geom::Result<Renderer> renderer = Renderer::create(context, missing);
  ASSERT_TRUE(renderer.ok());
  const RenderResult r = render_or_die(*renderer, *frame, "sv-zfail");
  const glm::dvec3 c = mean_covered_colour(r);
  EXPECT_GT(c.b, c.r) << c.r << " " << c.b;
}

}  // namespace
}  // namespace shadow::testing
