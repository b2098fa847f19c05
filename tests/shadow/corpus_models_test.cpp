// SPDX-License-Identifier: GPL-3.0-or-later
// Public glTF sample models (the corpus's gltf/ folder, nobody here wrote them: open CAD
// parts, props, non-manifold and inconsistently oriented surfaces) on a ground, with every
// light kind: every method's mask against the ray-traced reference.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "geom/ground.hpp"
#include "geom/io.hpp"
#include "render_test_support.hpp"
#include "support/cli_runner.hpp"

namespace fs = std::filesystem;

namespace shadow {
namespace {

using testing::count_value;
using testing::differing_pixels;
using testing::shared_context;

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr double kBudget = 0.001;  // the volume methods and izb: at most 0.1% of pixels

const char* const kModels[] = {"2CylinderEngine",  "Avocado", "BoxTextured",
                               "CesiumMilkTruck",  "Duck",    "FlightHelmet",
                               "Lantern",          "Monster", "OrientationTest",
                               "ReciprocatingSaw", "Suzanne", "TwoSidedPlane"};

// The model's .gltf or .glb, or an empty path when its folder holds none.
fs::path model_file(const std::string& model) {
  const std::optional<fs::path> corpus = testing_support::corpus_dir();
  if (!corpus) return {};
  for (const char* ext : {".gltf", ".glb"}) {
    const fs::path file = *corpus / "gltf" / model / (model + ext);
    if (fs::is_regular_file(file)) return file;
  }
  return {};
}

// A light of `kind` above the model, off to one side, that sees all of it.
geom::Light light_over(const geom::Bounds& bounds, geom::LightKind kind) {
  const glm::dvec3 centre = 0.5 * (bounds.min + bounds.max);
  const double diagonal = bounds.diagonal();
  geom::Light light;
  light.name = "test";
  light.kind = kind;
  light.position = centre + diagonal * glm::dvec3(0.35, 0.9, 0.45);
  light.direction = glm::normalize(centre - light.position);
  light.outer_cone = 0.6;
  return light;
}

struct Case {
  std::string model;
  geom::LightKind kind;
};

class CorpusModel : public ::testing::TestWithParam<Case> {};

TEST_P(CorpusModel, EveryMethodMatchesTheReference) {
  SHADOWKIT_REQUIRE_GL();
  const Case& c = GetParam();
  const fs::path file = model_file(c.model);
  if (file.empty())
    SHADOWKIT_SKIP("corpus model " << c.model << " not found (set SHADOWKIT_CORPUS)");
  geom::Result<geom::Scene> scene = geom::load(file);
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  // The camera and the light frame the model (not its ground): its shadow falls beside it.
  const geom::Bounds model = geom::world_bounds(*scene);
  const glm::dvec3 centre = model.center();
  scene->cameras.clear();
  scene->lights = {light_over(model, c.kind)};
  geom::add_ground(*scene);
  auto renderer = Renderer::create(*shared_context(), *scene);
  ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
  auto frame = make_frame(
      *scene, {.width = kWidth,
               .height = kHeight,
               .camera_position = centre + model.diagonal() * glm::dvec3(-0.5, 0.45, 0.75),
               .look_at = centre - glm::dvec3(0.0, 0.25 * model.diagonal(), 0.0)});
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  const RenderResult rt = testing::render_or_die(*renderer, *frame, "rt");
  ASSERT_GT(count_value(rt.mask, kMaskShadowed), 30u) << "the view shows no shadow to compare";
  const size_t budget = static_cast<size_t>(kBudget * kWidth * kHeight);
  for (const char* method : {"sv-zpass", "sv-zfail", "cc", "cc-hybrid", "izb"}) {
    SCOPED_TRACE(method);
    const RenderResult r = testing::render_or_die(*renderer, *frame, method);
    EXPECT_LE(differing_pixels(r.mask, rt.mask), budget);
  }
  RenderOptions gaps{.method = "hybrid"};
  gaps.method_options.hybrid_gaps = true;
  auto with_gaps = renderer->render(*frame, gaps);
  ASSERT_TRUE(with_gaps.ok()) << with_gaps.error().to_string();
  EXPECT_LE(differing_pixels(with_gaps->mask, rt.mask), budget) << "hybrid --hybrid-gaps";
  // Reported, not held to the budget: the plain hybrid (thin blockers between texel centres,
  // the paper's Figure 9) and shadow maps per size.
  std::printf("[ report ] %s %s: hybrid %zu", c.model.c_str(), testing::kind_name(c.kind),
              differing_pixels(testing::render_or_die(*renderer, *frame, "hybrid").mask, rt.mask));
  for (int size : {512, 2048}) {
    RenderOptions sm{.method = "sm"};
    sm.method_options.shadow_map_size = size;
    auto r = renderer->render(*frame, sm);
    ASSERT_TRUE(r.ok()) << r.error().to_string();
    std::printf(", sm %d %zu", size, differing_pixels(r->mask, rt.mask));
  }
  std::printf(" of %d pixels differ from rt\n", kWidth * kHeight);
}

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (const char* model : kModels) {
    for (geom::LightKind kind :
         {geom::LightKind::kPoint, geom::LightKind::kSpot, geom::LightKind::kDirectional}) {
      out.push_back({model, kind});
    }
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Gltf, CorpusModel, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.model + "_" + testing::kind_name(info.param.kind);
                         });

}  // namespace
}  // namespace shadow
