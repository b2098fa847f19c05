// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/scene_writer.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "geom/io.hpp"
#include "gltf_validator.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

geom::Mesh tetrahedron() {
  geom::Mesh m;
  m.name = "tetra";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}

geom::Mesh cube() {
  geom::Mesh m;
  m.name = "cube";
  for (int i = 0; i < 8; ++i) m.positions.push_back({i & 1, (i >> 1) & 1, (i >> 2) & 1});
  m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
               2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return m;
}

geom::Scene sample_scene() {
  geom::Scene s;
  s.meshes = {tetrahedron(), cube()};
  // Positions that a float cannot hold exactly: the writer rounds them.
  s.meshes[1].positions[7] = {1.0000000001, 1.0, 1.0 / 3.0};
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(1, 2, 3));
  m = glm::rotate(m, 0.7, glm::normalize(glm::dvec3(1, 1, 0)));
  m = glm::scale(m, glm::dvec3(2, 2, 2));
  s.instances = {{"plain", 0, glm::dmat4(1.0)},
                 {"moved", 1, m},
                 {"mirrored", 1, glm::scale(glm::dmat4(1.0), glm::dvec3(-1, 1, 1))}};
  geom::Light point;
  point.name = "bulb";
  point.kind = geom::LightKind::kPoint;
  point.position = {0, 5, 0};
  point.intensity = 10;
  point.range = 20;
  geom::Light spot;
  spot.name = "spot";
  spot.kind = geom::LightKind::kSpot;
  spot.position = {3, 3, 3};
  spot.direction = glm::normalize(glm::dvec3(-1, -1, -1));
  spot.inner_cone = 0.2;
  spot.outer_cone = 0.5;
  geom::Light sun;
  sun.name = "sun";
  sun.kind = geom::LightKind::kDirectional;
  sun.direction = {0, 0, 1};  // the half-turn case
  sun.color = {1, 0.9, 0.8};
  s.lights = {point, spot, sun};
  geom::Camera cam;
  cam.name = "view";
  cam.world_from_camera =
      glm::inverse(glm::lookAt(glm::dvec3(4, 3, 5), glm::dvec3(0, 0, 0), glm::dvec3(0, 1, 0)));
  cam.yfov = 0.9;
  cam.znear = 0.1;
  cam.zfar = 100;
  cam.aspect = 1.5;
  s.cameras = {cam};
  return s;
}

// `name` in one temporary directory for this test program, removed at exit.
fs::path temp_path(const std::string& name) {
  static const testing_support::TempDir dir("scene_writer");
  return dir.path() / name;
}

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

void expect_same_scene(const geom::Scene& in, const geom::Scene& out) {
  ASSERT_EQ(out.meshes.size(), in.meshes.size());
  for (size_t m = 0; m < in.meshes.size(); ++m) {
    SCOPED_TRACE(in.meshes[m].name);
    EXPECT_EQ(out.meshes[m].name, in.meshes[m].name);
    EXPECT_EQ(out.meshes[m].indices, in.meshes[m].indices);
    ASSERT_EQ(out.meshes[m].positions.size(), in.meshes[m].positions.size());
    for (size_t v = 0; v < in.meshes[m].positions.size(); ++v) {
      for (int k = 0; k < 3; ++k) {
        // Exactly the float the writer rounded to.
        EXPECT_EQ(out.meshes[m].positions[v][k],
                  static_cast<double>(static_cast<float>(in.meshes[m].positions[v][k])));
      }
    }
  }
  ASSERT_EQ(out.instances.size(), in.instances.size());
  for (size_t i = 0; i < in.instances.size(); ++i) {
    EXPECT_EQ(out.instances[i].name, in.instances[i].name);
    EXPECT_EQ(out.instances[i].mesh, in.instances[i].mesh);
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) {
        EXPECT_NEAR(out.instances[i].world_from_object[c][r],
                    in.instances[i].world_from_object[c][r], 1e-12);
      }
    }
  }
  ASSERT_EQ(out.lights.size(), in.lights.size());
  for (size_t l = 0; l < in.lights.size(); ++l) {
    const geom::Light& a = in.lights[l];
    const geom::Light& b = out.lights[l];
    SCOPED_TRACE(a.name);
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.kind, a.kind);
    if (a.kind != geom::LightKind::kDirectional) expect_near(b.position, a.position, 1e-12);
    if (a.kind != geom::LightKind::kPoint) expect_near(b.direction, a.direction, 1e-9);
    expect_near(b.color, a.color, 1e-12);
    EXPECT_NEAR(b.intensity, a.intensity, 1e-12);
    EXPECT_NEAR(b.range, a.range, 1e-12);
    if (a.kind == geom::LightKind::kSpot) {
      EXPECT_NEAR(b.inner_cone, a.inner_cone, 1e-12);
      EXPECT_NEAR(b.outer_cone, a.outer_cone, 1e-12);
    }
  }
  ASSERT_EQ(out.cameras.size(), in.cameras.size());
  for (size_t c = 0; c < in.cameras.size(); ++c) {
    EXPECT_NEAR(out.cameras[c].yfov, in.cameras[c].yfov, 1e-12);
    EXPECT_NEAR(out.cameras[c].znear, in.cameras[c].znear, 1e-12);
    EXPECT_NEAR(out.cameras[c].zfar, in.cameras[c].zfar, 1e-12);
    ASSERT_TRUE(out.cameras[c].aspect.has_value());
    EXPECT_NEAR(*out.cameras[c].aspect, *in.cameras[c].aspect, 1e-12);
    for (int i = 0; i < 4; ++i) {
      for (int r = 0; r < 4; ++r) {
        EXPECT_NEAR(out.cameras[c].world_from_camera[i][r], in.cameras[c].world_from_camera[i][r],
                    1e-9);
      }
    }
  }
}

class SceneWriterFormat : public ::testing::TestWithParam<const char*> {};

TEST_P(SceneWriterFormat, RoundTripsThroughTheLoader) {
  const geom::Scene in = sample_scene();
  const fs::path path = temp_path(std::string("scene") + GetParam());
  const geom::Status saved = geom::save_scene(in, path);
  ASSERT_TRUE(saved.ok()) << saved.error().to_string();
  geom::Result<geom::Scene> out = geom::load(path);
  ASSERT_TRUE(out.ok()) << out.error().to_string();
  expect_same_scene(in, *out);
}

TEST_P(SceneWriterFormat, PassesTheKhronosValidator) {
  const fs::path path = temp_path(std::string("valid") + GetParam());
  ASSERT_TRUE(geom::save_scene(sample_scene(), path).ok());
  const testing_gltf::ValidatorRun run = testing_gltf::run_gltf_validator(path);
  if (run.skipped) SHADOWKIT_SKIP("glTF-Validator not available (node, npm or the package)");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

INSTANTIATE_TEST_SUITE_P(Formats, SceneWriterFormat, ::testing::Values(".glb", ".gltf"));

TEST(SceneWriter, BadIndexLeavesNoFile) {
  geom::Scene s = sample_scene();
  s.meshes[0].indices[4] = 99;
  const fs::path path = temp_path("bad.glb");
  fs::remove(path);
  const geom::Status saved = geom::save_scene(s, path);
  ASSERT_FALSE(saved.ok());
  EXPECT_EQ(saved.error().code, geom::ErrorCode::kRange);
  EXPECT_NE(saved.error().location.find("face 1"), std::string::npos) << saved.error().to_string();
  EXPECT_FALSE(fs::exists(path));
  for (const auto& entry : fs::directory_iterator(path.parent_path())) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST(SceneWriter, RejectsEmptyMeshShearAndBadCamera) {
  geom::Scene empty = sample_scene();
  empty.meshes[0].indices.clear();
  EXPECT_EQ(geom::save_scene(empty, temp_path("e.glb")).error().code, geom::ErrorCode::kEmpty);
  geom::Scene shear = sample_scene();
  shear.instances[0].world_from_object[1][0] = 0.5;
  EXPECT_EQ(geom::save_scene(shear, temp_path("s.glb")).error().code,
            geom::ErrorCode::kUnsupported);
  geom::Scene cam = sample_scene();
  cam.cameras[0].zfar = 0.05;
  EXPECT_EQ(geom::save_scene(cam, temp_path("c.glb")).error().code, geom::ErrorCode::kRange);
  EXPECT_EQ(geom::save_scene(sample_scene(), temp_path("x.obj")).error().code,
            geom::ErrorCode::kUnsupported);
}

TEST(SceneWriter, GlbHeaderAndChunksAreWellFormed) {
  const fs::path path = temp_path("layout.glb");
  ASSERT_TRUE(geom::save_scene(sample_scene(), path).ok());
  std::ifstream in(path, std::ios::binary);
  std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GE(data.size(), 28u);
  uint32_t header[5];
  std::memcpy(header, data.data(), sizeof(header));
  EXPECT_EQ(header[0], 0x46546C67u);
  EXPECT_EQ(header[1], 2u);
  EXPECT_EQ(header[2], data.size());
  EXPECT_EQ(header[3] % 4, 0u);
  EXPECT_EQ(header[4], 0x4E4F534Au);
  uint32_t bin[2];
  std::memcpy(bin, data.data() + 20 + header[3], sizeof(bin));
  EXPECT_EQ(bin[1], 0x004E4942u);
  EXPECT_EQ(20 + header[3] + 8 + bin[0], data.size());
}

}  // namespace
