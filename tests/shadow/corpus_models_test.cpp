// SPDX-License-Identifier: GPL-3.0-or-later
// Public glTF sample models (the corpus's gltf/ folder, nobody here wrote them: open CAD
// parts, props, non-manifold and inconsistently oriented surfaces) on a ground, with every
// light kind: every method's mask against the ray-traced reference.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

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

// Each case's model (when its file is found) on a ground under a light of the case's kind.
class CorpusModel : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    SHADOWKIT_REQUIRE_GL();
    const Case& c = GetParam();
    const fs::path file = model_file(c.model);
    if (file.empty()) {
      SHADOWKIT_SKIP("corpus model " << c.model << " not found (set SHADOWKIT_CORPUS)");
    }
    geom::Result<geom::Scene> loaded = geom::load(file);
    ASSERT_TRUE(loaded.ok()) << loaded.error().to_string();
    scene_ = std::move(loaded.value());
    model_ = geom::world_bounds(scene_);
    scene_.cameras.clear();
    scene_.lights = {light_over(model_, c.kind)};
    geom::add_ground(scene_);
  }

  geom::Scene scene_;
  geom::Bounds model_;  // the model's, without its ground
};

TEST_P(CorpusModel, EveryMethodMatchesTheReference) {
  const Case& c = GetParam();
  // The camera frames the model (not its ground): its shadow falls beside it.
  const glm::dvec3 centre = model_.center();
  auto renderer = Renderer::create(*shared_context(), scene_);
  ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
  auto frame = make_frame(
      scene_, {.width = kWidth,
               .height = kHeight,
               .camera_position = centre + model_.diagonal() * glm::dvec3(-0.5, 0.45, 0.75),
               .look_at = centre - glm::dvec3(0.0, 0.25 * model_.diagonal(), 0.0)});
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

// The model lifted off its ground by half its size, the camera under it in its shadow,
// looking down at the ground: the eye inside the shadow volumes, where only the z-fail
// methods hold.
TEST_P(CorpusModel, CameraInsideTheShadowMatchesTheReference) {
  const Case& c = GetParam();
  const double lift = 0.5 * model_.diagonal();
  for (geom::Instance& instance : scene_.instances) {
    if (instance.name.rfind("ground", 0) == 0) continue;
    instance.world_from_object =
        glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, lift, 0.0)) * instance.world_from_object;
  }
  auto renderer = Renderer::create(*shared_context(), scene_);
  ASSERT_TRUE(renderer.ok()) << renderer.error().to_string();
  // The eye on the light's ray through a point of the lifted model, a quarter of the lift
  // above the ground: through its bounds' centre, or where that is air (a lantern on its
  // pole), through its vertices' mean.
  const geom::Light& light = scene_.lights[0];
  glm::dvec3 mean(0.0);
  size_t vertices = 0;
  for (const geom::Mesh& mesh : scene_.meshes) {
    if (mesh.name.rfind("ground", 0) == 0) continue;
    for (const glm::dvec3& p : mesh.positions) mean += p;
    vertices += mesh.positions.size();
  }
  const glm::dvec3 up(0.0, lift, 0.0);
  std::optional<Frame> frame;
  std::optional<RenderResult> rt;
  for (const glm::dvec3& through : {model_.center() + up, mean / double(vertices) + up}) {
    const glm::dvec3 down = c.kind == geom::LightKind::kDirectional
                                ? glm::normalize(light.direction)
                                : glm::normalize(through - light.position);
    const double height = through.y - (model_.min.y + 0.25 * lift);
    const glm::dvec3 eye = through + down * (height / -down.y);
    auto made = make_frame(scene_, {.width = kWidth,
                                    .height = kHeight,
                                    .camera_position = eye,
                                    .look_at = eye + glm::dvec3(0.5, -1.0, 0.3)});
    ASSERT_TRUE(made.ok()) << made.error().message;
    frame = *made;
    rt = testing::render_or_die(*renderer, *frame, "rt");
    if (count_value(rt->mask, kMaskShadowed) > 30u) break;
  }
  ASSERT_GT(count_value(rt->mask, kMaskShadowed), 30u) << "the eye sees no shadow around it";
  const size_t budget = static_cast<size_t>(kBudget * kWidth * kHeight);
  for (const char* method : {"sv-zfail", "cc", "cc-hybrid", "izb"}) {
    SCOPED_TRACE(method);
    const RenderResult r = testing::render_or_die(*renderer, *frame, method);
    EXPECT_LE(differing_pixels(r.mask, rt->mask), budget);
  }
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
