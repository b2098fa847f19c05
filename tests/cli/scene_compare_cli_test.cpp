// SPDX-License-Identifier: GPL-3.0-or-later
// `shadowkit scene` and `shadowkit compare` as a user and a script see them: files written,
// exit codes, JSON, one-line errors.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "geom/io.hpp"
#include "geom/scene_writer.hpp"
#include "shadow/image.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using testing_support::run_cli;

// Each test gets its own empty directory dir_, with path() and write().
using SceneCompareCli = testing_support::TempDirTest;

TEST_F(SceneCompareCli, WritesALoadableSceneWithItsLightAndCameras) {
  const auto r =
      run_cli({"scene", "knot", "-o", path("knot.gltf"), "--light", "directional", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["scene"], "knot");
  EXPECT_EQ(doc["light"], "directional");
  geom::Result<geom::Scene> scene = geom::load(path("knot.gltf"));
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  size_t triangles = 0;
  for (const geom::Instance& instance : scene->instances)
    triangles += scene->meshes[instance.mesh].face_count();
  EXPECT_EQ(triangles, doc["triangles"].get<size_t>());
  ASSERT_EQ(scene->lights.size(), 1u);
  EXPECT_EQ(scene->lights[0].kind, geom::LightKind::kDirectional);
  ASSERT_EQ(scene->cameras.size(), 3u);
  EXPECT_EQ(scene->cameras[2].name, "inside_shadow");
}

TEST_F(SceneCompareCli, UnknownSceneListsTheNames) {
  const auto r = run_cli({"scene", "teapot", "-o", path("x.gltf")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cage"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("x.gltf")));
  EXPECT_EQ(run_cli({"scene", "cage", "-o", path("x.gltf"), "--light", "area"}).exit_code, 2);
  EXPECT_EQ(run_cli({"scene", "cage", "-o", path("missing/dir/x.gltf")}).exit_code, 2);
}

TEST_F(SceneCompareCli, HelpListsEveryScene) {
  const auto r = run_cli({"scene", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* name : {"cubes", "cage", "tree", "corridor", "robots", "knot"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

TEST_F(SceneCompareCli, CompareExitCodesAndDiff) {
  shadow::Image a{
      .width = 4, .height = 2, .channels = 1, .pixels = {0, 64, 128, 255, 0, 64, 128, 255}};
  shadow::Image b = a;
  b.pixels[2] = 255;
  ASSERT_TRUE(shadow::write_png(a, path("a.png")).ok());
  ASSERT_TRUE(shadow::write_png(b, path("b.png")).ok());
  EXPECT_EQ(run_cli({"compare", path("a.png"), path("a.png")}).exit_code, 0);

  const auto r =
      run_cli({"compare", path("a.png"), path("b.png"), "--json", "--diff", path("d.png")});
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["differing"], 1);
  EXPECT_DOUBLE_EQ(doc["percent"].get<double>(), 12.5);
  EXPECT_EQ(doc["b_brighter"], 1);
  geom::Result<shadow::Image> diff = shadow::read_png(path("d.png"));
  ASSERT_TRUE(diff.ok());
  EXPECT_EQ(diff->width, 4);
  EXPECT_EQ(diff->channels, 3);

  EXPECT_EQ(run_cli({"compare", path("a.png"), path("b.png"), "--tolerance", "200"}).exit_code, 0);
  const auto text = run_cli({"compare", path("a.png"), path("b.png")});
  EXPECT_NE(text.out.find("1 of 8 pixels differ"), std::string::npos) << text.out;
}

TEST_F(SceneCompareCli, CompareBadInputIsExitTwo) {
  shadow::Image a{.width = 2, .height = 2, .channels = 1, .pixels = {1, 2, 3, 4}};
  shadow::Image wide{.width = 4, .height = 1, .channels = 1, .pixels = {1, 2, 3, 4}};
  ASSERT_TRUE(shadow::write_png(a, path("a.png")).ok());
  ASSERT_TRUE(shadow::write_png(wide, path("wide.png")).ok());
  testing_support::write_file(dir_ / "junk.png", "not a png at all");
  const auto size = run_cli({"compare", path("a.png"), path("wide.png")});
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_NE(size.err.find("2x2"), std::string::npos) << size.err;
  const auto missing = run_cli({"compare", path("a.png"), path("nothere.png")});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nothere.png"), std::string::npos);
  EXPECT_EQ(run_cli({"compare", path("junk.png"), path("a.png")}).exit_code, 2);
}

// render never writes over its input, nor two outputs over each other.
TEST_F(SceneCompareCli, RenderNeverWritesOverItsInput) {
  ASSERT_EQ(run_cli({"scene", "cubes", "-o", path("cubes.gltf")}).exit_code, 0);
  const std::string before = testing_support::read_file(path("cubes.gltf"));
  const auto over = run_cli(
      {"render", path("cubes.gltf"), "--size", "32x24", "--mask", dir_.string() + "/./cubes.gltf"});
  EXPECT_EQ(over.exit_code, 2);
  EXPECT_NE(over.err.find("refusing to write --mask over the input"), std::string::npos)
      << over.err;
  EXPECT_EQ(testing_support::read_file(path("cubes.gltf")), before);
  const auto twice = run_cli({"render", path("cubes.gltf"), "--size", "32x24", "-o", path("a.png"),
                              "--mask", path("a.png")});
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("-o and --mask name the same file"), std::string::npos) << twice.err;
}

// A failed output leaves none of the others behind.
TEST_F(SceneCompareCli, RenderWritesAllOutputsOrNone) {
  ASSERT_EQ(run_cli({"scene", "cubes", "-o", path("cubes.gltf")}).exit_code, 0);
  const auto r = run_cli({"render", path("cubes.gltf"), "--size", "32x24", "-o", path("img.png"),
                          "--mask", path("mask.png"), "--stats", path("missing/stats.json")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("stats.json"), std::string::npos) << r.err;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename(), "cubes.gltf") << "left behind: " << entry.path();
  }
}

// A camera that sees nothing renders an empty image, and says so.
TEST_F(SceneCompareCli, RenderWarnsWhenTheCameraSeesNothing) {
  geom::Scene scene;
  geom::Mesh box;
  box.name = "box";
  for (int i = 0; i < 8; ++i) box.positions.push_back({i & 1, (i >> 1) & 1, 10 + ((i >> 2) & 1)});
  box.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  scene.meshes.push_back(box);
  scene.instances.push_back({"box", 0, glm::dmat4(1.0)});
  geom::Camera away;  // at the origin looking down -z; the box is at +z
  away.name = "away";
  scene.cameras.push_back(away);
  ASSERT_TRUE(geom::save_scene(scene, path("away.gltf")).ok());
  const auto r = run_cli({"render", path("away.gltf"), "--size", "32x24", "--method", "sm"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the camera sees no geometry"), std::string::npos) << r.err;
}

}  // namespace
