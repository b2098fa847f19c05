// SPDX-License-Identifier: GPL-3.0-or-later
// `shadowkit render` reads what `shadowkit prep` wrote: a prepared file renders the same
// mask as its source, and the verdicts (a repaired mesh included) come from the file.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include "geom/mesh.hpp"
#include "geom/scene_writer.hpp"
#include "shadow/context.hpp"
#include "support/cli_runner.hpp"
#include "support/obj_texts.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"
#include "test_meshes.hpp"

namespace {

using testing_support::CliResult;
using testing_support::run_cli;

class RenderPreparedCli : public testing_support::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    const geom::Result<shadow::Context> context = shadow::Context::create();
    if (!context) SHADOWKIT_SKIP("no headless GL context: " << context.error().to_string());
  }

  // `render` with the view every run of a test shares; returns the stats JSON.
  nlohmann::json render(const std::string& scene, const std::string& method,
                        const std::string& mask) {
    const CliResult r = run_cli({"render", scene, "-m", method, "--size", "160x120", "--ground",
                                 "--light-pos", "2,4,3", "--camera-pos", "-2,2.5,3.5", "--look-at",
                                 "0.5,0,0.5", "--mask", mask, "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }

  // Pixels in which two masks differ (`compare` prints "N of 19200 pixels differ ...").
  static int differing_pixels(const std::string& a, const std::string& b) {
    const CliResult r = run_cli({"compare", a, b});
    EXPECT_NE(r.out.find(" of 19200 pixels differ"), std::string::npos) << r.out << r.err;
    return std::stoi(r.out);
  }

  static void expect_same_pixels(const std::string& a, const std::string& b) {
    EXPECT_EQ(differing_pixels(a, b), 0) << a << " against " << b;
  }
};

TEST_F(RenderPreparedCli, APreparedCorpusModelRendersTheMaskOfItsSource) {
  const std::optional<std::filesystem::path> corpus = testing_support::corpus_dir();
  if (!corpus) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  const std::string source = (*corpus / "gltf" / "Duck" / "Duck.gltf").string();
  const std::string prepared = path("duck.glb");
  const CliResult prep = run_cli({"prep", source, "-o", prepared});
  ASSERT_EQ(prep.exit_code, 0) << prep.err;
  for (const char* method : {"sv-zfail", "rt"}) {
    SCOPED_TRACE(method);
    const nlohmann::json raw = render(source, method, path("raw.png"));
    const nlohmann::json from_prep = render(prepared, method, path("prepared.png"));
    expect_same_pixels(path("raw.png"), path("prepared.png"));
    EXPECT_GT(from_prep["counts"]["shadowed"].get<int>(), 100);
    ASSERT_TRUE(from_prep["casters"].is_array());
    EXPECT_EQ(from_prep["casters"], raw["casters"]);  // prep's verdicts are the renderer's
  }
}

TEST_F(RenderPreparedCli, WhatPrepRepairedRendersRepaired) {
  const std::string open = write("open.obj", testing_support::kOpenCubeObj);
  const std::string prepared = path("open.glb");
  const CliResult prep = run_cli({"prep", open, "--repair", "-o", prepared});
  ASSERT_EQ(prep.exit_code, 0) << prep.err;
  const nlohmann::json raw = render(open, "sv-zfail", path("raw.png"));
  const nlohmann::json repaired = render(prepared, "sv-zfail", path("repaired.png"));
  ASSERT_EQ(raw["casters"].size(), 2u);  // the mesh and the ground
  EXPECT_EQ(raw["casters"][0]["path"], "soup");
  EXPECT_EQ(repaired["casters"][0]["path"], "silhouette");
  EXPECT_EQ(repaired["casters"][1]["name"], "ground");
  EXPECT_GT(repaired["counts"]["shadowed"].get<int>(), 100);
}

// A torus placed twice, once mirrored, and a cube with a stray sheet (a mesh that is no
// blocker but whose closed part casts by its silhouette).
geom::Scene mirrored_and_mixed() {
  geom::Mesh mixed = geom::test::make_cube();
  geom::append_mesh(mixed, geom::test::transformed(geom::test::make_grid_sheet(1), 0.8,
                                                   glm::dvec3(0.1, 0.1, 1.6)));
  mixed.name = "mixed";
  geom::Mesh torus = geom::test::make_torus(24, 12);
  torus.name = "torus";
  const glm::dmat4 lift = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.7, 0.0));
  geom::Scene scene;
  scene.meshes = {torus, mixed};
  scene.instances = {
      {"torus", 0, glm::scale(lift, glm::dvec3(0.5))},
      {"mirrored", 0,
       glm::scale(glm::translate(lift, glm::dvec3(1.4, 0.0, 0.2)), glm::dvec3(-0.5, 0.5, 0.5))},
      {"mixed", 1,
       glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(-0.2, 0.0, 1.0)), glm::dvec3(0.5))}};
  return scene;
}

TEST_F(RenderPreparedCli, MirroredInstancesAndClosedPartsCastFromTheFile) {
  const std::string source = path("scene.gltf");
  ASSERT_TRUE(geom::save_scene(mirrored_and_mixed(), source).ok());
  const std::string prepared = path("scene.glb");
  // Leaves smaller than the torus, so that cc takes the file's k-d split of many leaves.
  const CliResult prep = run_cli({"prep", source, "--leaf-triangles", "32", "-o", prepared});
  ASSERT_EQ(prep.exit_code, 0) << prep.err;
  const nlohmann::json reference = render(prepared, "rt", path("rt.png"));
  ASSERT_GT(reference["counts"]["shadowed"].get<int>(), 500);
  for (const char* method : {"sv-zfail", "cc"}) {
    SCOPED_TRACE(method);
    const nlohmann::json stats = render(prepared, method, path("prepared.png"));
    EXPECT_LE(differing_pixels(path("prepared.png"), path("rt.png")), 19);  // 0.1%
    ASSERT_EQ(stats["casters"].size(), 4u);
    EXPECT_EQ(stats["casters"][0]["path"], "silhouette");
    EXPECT_EQ(stats["casters"][1]["path"], "silhouette");
    EXPECT_EQ(stats["casters"][2]["path"], "mixed");
    EXPECT_EQ(stats["casters"][2]["silhouette_faces"], 12);
    render(source, method, path("raw.png"));
    expect_same_pixels(path("raw.png"), path("prepared.png"));
  }
}

TEST_F(RenderPreparedCli, AShadowProxyCastsInItsBlockersPlace) {
  geom::Mesh torus = geom::test::make_torus(96, 48);
  torus.name = "torus";
  geom::Scene scene;
  scene.meshes = {torus};
  scene.instances = {
      {"torus", 0,
       glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(0.5, 0.6, 0.5)), glm::dvec3(0.6))}};
  const std::string source = path("torus.gltf");
  ASSERT_TRUE(geom::save_scene(scene, source).ok());
  const std::string plain = path("plain.glb"), proxied = path("proxied.glb");
  ASSERT_EQ(run_cli({"prep", source, "-o", plain}).exit_code, 0);
  const CliResult prep = run_cli({"prep", source, "--proxy", "-o", proxied});
  ASSERT_EQ(prep.exit_code, 0) << prep.err;
  EXPECT_NE(prep.out.find("shadow proxy of"), std::string::npos) << prep.out;
  render(plain, "rt", path("rt-plain.png"));
  render(proxied, "rt", path("rt.png"));
  // The proxy's shadow is the torus's, up to the deviation.
  EXPECT_LE(differing_pixels(path("rt.png"), path("rt-plain.png")), 192);  // 1%
  for (const char* method : {"sv-zfail", "cc"}) {
    SCOPED_TRACE(method);
    const nlohmann::json stats = render(proxied, method, path("proxy.png"));
    EXPECT_LE(differing_pixels(path("proxy.png"), path("rt.png")), 19);  // 0.1%
    ASSERT_EQ(stats["casters"].size(), 2u);
    EXPECT_NE(stats["casters"][0]["why"].get<std::string>().find("shadow proxy"),
              std::string::npos);
    EXPECT_LT(stats["casters"][0]["silhouette_faces"].get<size_t>(), 96u * 48 * 2 * 3 / 4);
  }
}

}  // namespace
