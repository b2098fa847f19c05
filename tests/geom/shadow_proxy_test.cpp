// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/shadow_proxy.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "geom/io.hpp"
#include "geom/prepared.hpp"
#include "geom/validate.hpp"
#include "geom/winding_number.hpp"
#include "support/cli_runner.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"
#include "test_meshes.hpp"

namespace {

// What prepare() hands a proxy: float positions, welded.
geom::Mesh as_float(geom::Mesh mesh) {
  geom::round_to_float(mesh);
  return mesh;
}

TEST(ShadowProxy, ATorusGetsALighterValidBlockerInsideIt) {
  const geom::Mesh torus = as_float(geom::test::make_torus(96, 48));
  ASSERT_TRUE(geom::validate(torus).valid_blocker);
  const geom::Result<geom::ShadowProxy> proxy =
      geom::make_shadow_proxy(torus, {.face_ratio = 0.2, .max_deviation = 0.01});
  ASSERT_TRUE(proxy.ok()) << proxy.error().to_string();
  const geom::Mesh& m = proxy->mesh;
  EXPECT_LE(m.face_count(), torus.face_count() * 3 / 4);
  EXPECT_GE(m.face_count(), 100u);
  EXPECT_TRUE(geom::validate(m).valid_blocker);
  EXPECT_GT(proxy->deviation, 0.0);
  EXPECT_LE(proxy->deviation, 0.01);
  EXPECT_EQ(proxy->adjacency.face_count(), m.face_count());
  ASSERT_EQ(proxy->pieces.faces.size(), 1u);
  EXPECT_EQ(proxy->pieces.convex[0], 0);  // a torus is not convex
  for (const glm::dvec3& p : m.positions) {
    EXPECT_EQ(p, geom::to_float(p));
    EXPECT_GT(geom::winding_number(torus, p), 0.5) << "a proxy vertex outside the torus";
  }
}

// Real scanned and modelled shapes have thin parts (legs, ears, fins) that a proxy pushed
// inside along its normals would drive through themselves; there the blocker's own surface
// is kept.
class CorpusProxy : public testing::TestWithParam<const char*> {};

TEST_P(CorpusProxy, IsALighterValidBlockerInsideTheBlocker) {
  const std::optional<std::filesystem::path> dir = testing_support::corpus_dir();
  if (!dir) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  const std::filesystem::path path = *dir / "common3d" / GetParam();
  geom::Result<geom::Scene> scene = geom::load(path);
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  ASSERT_EQ(scene->meshes.size(), 1u);
  const geom::Mesh blocker = as_float(scene->meshes[0]);
  ASSERT_TRUE(geom::validate(blocker).valid_blocker) << path;
  const geom::Result<geom::ShadowProxy> proxy = geom::make_shadow_proxy(blocker);
  ASSERT_TRUE(proxy.ok()) << proxy.error().to_string();
  const geom::Mesh& m = proxy->mesh;
  EXPECT_LE(m.face_count(), blocker.face_count() * 3 / 4);
  EXPECT_TRUE(geom::validate(m).valid_blocker);
  EXPECT_GT(proxy->deviation, 0.0);
  EXPECT_LE(proxy->deviation, 0.01);
  size_t outside = 0;
  for (const glm::dvec3& p : m.positions) outside += geom::winding_number(blocker, p) < 0.5;
  EXPECT_EQ(outside, 0u) << "proxy vertices outside the blocker";
}

INSTANTIATE_TEST_SUITE_P(Corpus, CorpusProxy, testing::Values("spot.obj", "rocker-arm.obj"),
                         [](const testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find_first_of("-."));
                         });

TEST(ShadowProxy, SmallBlockersAndTightBoundsGetNone) {
  const geom::Result<geom::ShadowProxy> cube = geom::make_shadow_proxy(geom::test::make_cube());
  ASSERT_FALSE(cube.ok());
  EXPECT_NE(cube.error().message.find("too few"), std::string::npos) << cube.error().message;
  // A bound far below the torus's facets leaves nothing to collapse.
  const geom::Result<geom::ShadowProxy> tight = geom::make_shadow_proxy(
      as_float(geom::test::make_torus(32, 16)), {.face_ratio = 0.1, .max_deviation = 1e-6});
  ASSERT_FALSE(tight.ok());
  EXPECT_NE(tight.error().message.find("no shadow proxy"), std::string::npos);
}

TEST(ShadowProxy, PreparedWithTheSceneAndReadBackExactly) {
  geom::Scene scene;
  scene.meshes = {geom::test::make_torus(64, 32), geom::test::make_cube()};
  scene.instances = {{"torus", 0, glm::dmat4(1.0)}, {"cube", 1, glm::dmat4(1.0)}};
  geom::PrepareOptions options;
  options.proxy = geom::ProxyOptions{};
  geom::Result<geom::PreparedScene> in = geom::prepare(scene, options);
  ASSERT_TRUE(in.ok()) << in.error().to_string();
  ASSERT_TRUE(in->meshes[0].proxy.has_value()) << in->meshes[0].proxy_reason;
  EXPECT_FALSE(in->meshes[1].proxy.has_value());
  EXPECT_FALSE(in->meshes[1].proxy_reason.empty());
  const testing_support::TempDir dir("proxy");
  const std::filesystem::path path = dir.path() / "proxy.glb";
  ASSERT_TRUE(geom::write_prepared(*in, path).ok());
  geom::Result<geom::PreparedScene> out = geom::read_prepared(path);
  ASSERT_TRUE(out.ok()) << out.error().to_string();
  ASSERT_TRUE(out->meshes[0].proxy.has_value());
  const geom::ShadowProxy& a = *in->meshes[0].proxy;
  const geom::ShadowProxy& b = *out->meshes[0].proxy;
  EXPECT_EQ(b.mesh.positions, a.mesh.positions);
  EXPECT_EQ(b.mesh.indices, a.mesh.indices);
  EXPECT_EQ(b.adjacency.face_edges, a.adjacency.face_edges);
  EXPECT_EQ(b.pieces.faces.faces, a.pieces.faces.faces);
  EXPECT_EQ(b.deviation, a.deviation);
  EXPECT_EQ(out->meshes[1].proxy_reason, in->meshes[1].proxy_reason);
}

}  // namespace
