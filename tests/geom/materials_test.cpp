// SPDX-License-Identifier: GPL-3.0-or-later
// Materials, textures, normals and uvs: what the glTF reader takes from real models, what
// the scene writer and prep keep of them, and that prep neither blows up nor breaks a file.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "geom/io.hpp"
#include "geom/prepared.hpp"
#include "geom/scene_writer.hpp"
#include "geom/weld.hpp"
#include "gltf_validator.hpp"
#include "support/cli_runner.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using testing_support::corpus_dir;

std::optional<fs::path> model(const std::string& name) {
  const std::optional<fs::path> dir = corpus_dir();
  if (!dir) return std::nullopt;
  return *dir / "gltf" / name / (name + ".gltf");
}

#define REQUIRE_MODEL(var, name)                                       \
  const std::optional<fs::path> var = model(name);                     \
  if (!var) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)"); \
  ASSERT_TRUE(fs::exists(*var)) << *var

geom::Scene load_or_die(const fs::path& path, geom::ImageData images) {
  geom::Result<geom::Scene> scene = geom::load(path, {.images = images});
  EXPECT_TRUE(scene.ok()) << (scene.ok() ? "" : scene.error().to_string());
  return scene.ok() ? std::move(scene).value() : geom::Scene{};
}

// The mean colour of an RGBA8 image.
glm::dvec3 mean_rgb(const geom::Image& image) {
  glm::dvec3 sum(0.0);
  const size_t pixels = image.rgba.size() / 4;
  for (size_t i = 0; i < pixels; ++i) {
    sum += glm::dvec3(image.rgba[4 * i], image.rgba[4 * i + 1], image.rgba[4 * i + 2]);
  }
  return pixels ? sum / (255.0 * static_cast<double>(pixels)) : sum;
}

size_t total_bytes(const fs::path& folder) {
  size_t bytes = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".md") bytes += fs::file_size(entry.path());
  }
  return bytes;
}

TEST(MaterialsRead, DuckHasTextureNormalsAndUvs) {
  REQUIRE_MODEL(path, "Duck");
  const geom::Scene scene = load_or_die(*path, geom::ImageData::kDecoded);
  ASSERT_EQ(scene.meshes.size(), 1u);
  const geom::Mesh& mesh = scene.meshes[0];
  ASSERT_EQ(mesh.normals.size(), mesh.indices.size());
  ASSERT_EQ(mesh.uvs.size(), mesh.indices.size());
  ASSERT_EQ(mesh.face_materials.size(), mesh.face_count());
  for (const glm::vec3& n : mesh.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
  for (uint32_t m : mesh.face_materials) ASSERT_EQ(m, 0u);
  ASSERT_EQ(scene.materials.size(), 1u);
  const geom::Material& material = scene.materials[0];
  EXPECT_EQ(material.name, "blinn3-fx");
  EXPECT_EQ(material.metallic_factor, 0.0);
  ASSERT_TRUE(material.base_color_texture.present());
  EXPECT_EQ(material.base_color_texture.sampler.min_filter, 9986);
  EXPECT_EQ(material.base_color_texture.sampler.mag_filter, 9729);
  const geom::Image& image = scene.images[material.base_color_texture.image];
  EXPECT_EQ(image.uri, "DuckCM.png");
  EXPECT_EQ(image.mime_type, "image/png");
  ASSERT_GT(image.width, 0);
  ASSERT_EQ(image.rgba.size(), size_t(image.width) * size_t(image.height) * 4);
  // A yellow duck: much red and green, little blue.
  const glm::dvec3 mean = mean_rgb(image);
  EXPECT_GT(mean.r, 0.5);
  EXPECT_GT(mean.g, 0.4);
  EXPECT_LT(mean.b, 0.25);
  EXPECT_TRUE(scene.warnings.empty());
}

TEST(MaterialsRead, GeometryOnlyLoadOpensNoImage) {
  REQUIRE_MODEL(path, "Duck");
  const geom::Scene scene = load_or_die(*path, geom::ImageData::kNone);
  ASSERT_EQ(scene.materials.size(), 1u);
  ASSERT_EQ(scene.images.size(), 1u);
  EXPECT_TRUE(scene.images[0].encoded.empty());
  EXPECT_TRUE(scene.images[0].rgba.empty());
  const geom::Scene encoded = load_or_die(*path, geom::ImageData::kEncoded);
  EXPECT_FALSE(encoded.images[0].encoded.empty());
  EXPECT_TRUE(encoded.images[0].rgba.empty());
  EXPECT_GT(encoded.images[0].width, 0);
}

TEST(MaterialsRead, BoxTexturedSamplerAndSeams) {
  REQUIRE_MODEL(path, "BoxTextured");
  const geom::Scene scene = load_or_die(*path, geom::ImageData::kDecoded);
  ASSERT_EQ(scene.meshes.size(), 1u);
  const geom::Mesh& mesh = scene.meshes[0];
  EXPECT_EQ(mesh.vertex_count(), 24u);  // split at the cube's edges, as the file stores it
  EXPECT_TRUE(mesh.has_normals());
  EXPECT_TRUE(mesh.has_uvs());
  ASSERT_EQ(scene.materials.size(), 1u);
  const geom::TextureRef& texture = scene.materials[0].base_color_texture;
  ASSERT_TRUE(texture.present());
  EXPECT_EQ(texture.sampler.wrap_s, 10497);
  EXPECT_EQ(texture.sampler.wrap_t, 10497);
  EXPECT_FALSE(scene.images[texture.image].rgba.empty());
  // Welding positions keeps every corner's attributes.
  const geom::WeldResult welded = geom::weld(mesh);
  EXPECT_EQ(welded.mesh.vertex_count(), 8u);
  EXPECT_EQ(welded.mesh.uvs, mesh.uvs);
  EXPECT_EQ(welded.mesh.normals, mesh.normals);
}

TEST(MaterialsRead, BaseColorFactorOnly) {
  REQUIRE_MODEL(path, "2CylinderEngine");
  const geom::Scene scene = load_or_die(*path, geom::ImageData::kDecoded);
  ASSERT_EQ(scene.materials.size(), 34u);
  EXPECT_TRUE(scene.images.empty());
  const geom::Material& first = scene.materials[0];
  EXPECT_EQ(first.name, "Material_20");
  EXPECT_NEAR(first.base_color_factor.r, 0.85, 1e-6);
  EXPECT_EQ(first.base_color_factor.a, 1.0);
  EXPECT_FALSE(first.base_color_texture.present());
  for (const geom::Mesh& mesh : scene.meshes) {
    EXPECT_TRUE(mesh.has_normals()) << mesh.name;
    EXPECT_FALSE(mesh.has_uvs()) << mesh.name;
    EXPECT_EQ(mesh.face_materials.size(), mesh.face_count()) << mesh.name;
  }
}

class MaterialsFiles : public testing_support::TempDirTest {};

// A texture that is not there warns, naming it, and the scene still loads.
TEST_F(MaterialsFiles, MissingTextureWarnsAndFallsBack) {
  REQUIRE_MODEL(path, "Duck");
  fs::copy_file(*path, dir_ / "Duck.gltf");
  fs::copy_file(path->parent_path() / "Duck0.bin", dir_ / "Duck0.bin");
  const geom::Scene scene = load_or_die(dir_ / "Duck.gltf", geom::ImageData::kDecoded);
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_TRUE(scene.images[0].rgba.empty());
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("DuckCM.png"), std::string::npos) << scene.warnings[0];
  // A file that is not an image is the same warning.
  std::ofstream(dir_ / "DuckCM.png") << "not a png";
  const geom::Scene broken = load_or_die(dir_ / "Duck.gltf", geom::ImageData::kDecoded);
  ASSERT_EQ(broken.warnings.size(), 1u);
  EXPECT_NE(broken.warnings[0].find("not a PNG or JPEG"), std::string::npos);
}

void expect_same_surfaces(const geom::Scene& a, const geom::Scene& b) {
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (size_t m = 0; m < a.meshes.size(); ++m) {
    SCOPED_TRACE(a.meshes[m].name);
    EXPECT_EQ(a.meshes[m].indices.size(), b.meshes[m].indices.size());
    EXPECT_EQ(a.meshes[m].normals, b.meshes[m].normals);
    EXPECT_EQ(a.meshes[m].uvs, b.meshes[m].uvs);
    EXPECT_EQ(a.meshes[m].face_materials, b.meshes[m].face_materials);
  }
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (size_t i = 0; i < a.materials.size(); ++i) {
    const geom::Material &x = a.materials[i], &y = b.materials[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.base_color_factor, y.base_color_factor);
    EXPECT_EQ(x.metallic_factor, y.metallic_factor);
    EXPECT_EQ(x.double_sided, y.double_sided);
    EXPECT_EQ(x.alpha_mode, y.alpha_mode);
    ASSERT_EQ(x.base_color_texture.present(), y.base_color_texture.present());
    if (!x.base_color_texture.present()) continue;
    EXPECT_EQ(x.base_color_texture.sampler, y.base_color_texture.sampler);
    const geom::Image& xi = a.images[x.base_color_texture.image];
    const geom::Image& yi = b.images[y.base_color_texture.image];
    EXPECT_EQ(xi.width, yi.width);
    EXPECT_EQ(xi.height, yi.height);
    EXPECT_TRUE(xi.rgba == yi.rgba) << "texture pixels differ";
  }
}

TEST_F(MaterialsFiles, SaveSceneRoundTripKeepsSurfaces) {
  for (const char* name : {"Duck", "CesiumMilkTruck", "2CylinderEngine"}) {
    SCOPED_TRACE(name);
    REQUIRE_MODEL(path, name);
    const geom::Scene source = load_or_die(*path, geom::ImageData::kDecoded);
    for (const char* ext : {".glb", ".gltf"}) {
      const fs::path out = dir_ / (std::string(name) + ext);
      const geom::Status saved = geom::save_scene(source, out);
      ASSERT_TRUE(saved.ok()) << saved.error().to_string();
      expect_same_surfaces(source, load_or_die(out, geom::ImageData::kDecoded));
    }
  }
}

// A blocker with uv seams is welded by prep; the file still holds the seams for viewers,
// and read_prepared gives back the welded mesh that adjacency indexes, attributes intact.
TEST_F(MaterialsFiles, PreparedBlockerKeepsSeamsAndWelding) {
  REQUIRE_MODEL(path, "BoxTextured");
  const geom::Scene source = load_or_die(*path, geom::ImageData::kEncoded);
  geom::Result<geom::PreparedScene> prepared = geom::prepare(source);
  ASSERT_TRUE(prepared.ok());
  ASSERT_TRUE(prepared->meshes[0].verdict.blocker) << prepared->meshes[0].verdict.reason;
  EXPECT_EQ(prepared->scene.meshes[0].vertex_count(), 8u);
  const fs::path out = dir_ / "box.glb";
  ASSERT_TRUE(geom::write_prepared(*prepared, out).ok());
  geom::Result<geom::PreparedScene> read = geom::read_prepared(out, {geom::ImageData::kDecoded});
  ASSERT_TRUE(read.ok()) << read.error().to_string();
  const geom::Mesh& a = prepared->scene.meshes[0];
  const geom::Mesh& b = read->scene.meshes[0];
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.uvs, b.uvs);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(read->meshes[0].adjacency.edges.size(), prepared->meshes[0].adjacency.edges.size());
  EXPECT_FALSE(read->scene.images[0].rgba.empty());
  // What a viewer sees is the original's 24 vertices.
  const geom::Scene plain = load_or_die(out, geom::ImageData::kNone);
  EXPECT_EQ(plain.meshes[0].vertex_count(), 24u);
}

// Many glTF meshes indexing one shared POSITION accessor: each mesh holds its own vertices
// only, so prep writes each once (it wrote the whole accessor into every mesh).
TEST_F(MaterialsFiles, SharedPositionAccessorIsNotCopiedPerMesh) {
  constexpr int kMeshes = 50;
  std::string bin;
  auto put = [&bin](const void* p, size_t n) { bin.append(static_cast<const char*>(p), n); };
  for (int i = 0; i < kMeshes; ++i) {
    for (int c = 0; c < 8; ++c) {
      const float p[3] = {float(c & 1) + 2.0f * i, float((c >> 1) & 1), float((c >> 2) & 1)};
      put(p, sizeof p);
    }
  }
  const uint32_t faces[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                              2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  const size_t index_offset = bin.size();
  for (int i = 0; i < kMeshes; ++i) {
    for (uint32_t f : faces) {
      const uint32_t v = f + 8u * static_cast<uint32_t>(i);
      put(&v, 4);
    }
  }
  std::ofstream(dir_ / "shared.bin", std::ios::binary) << bin;
  std::string accessors =
      "{\"bufferView\":0,\"componentType\":5126,\"count\":" + std::to_string(8 * kMeshes) +
      ",\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[100,1,1]}";
  std::string meshes, nodes;
  for (int i = 0; i < kMeshes; ++i) {
    accessors += ",{\"bufferView\":1,\"byteOffset\":" + std::to_string(144 * i) +
                 ",\"componentType\":5125,\"count\":36,\"type\":\"SCALAR\"}";
    meshes += std::string(i ? "," : "") + "{\"primitives\":[{\"attributes\":{\"POSITION\":0}," +
              "\"indices\":" + std::to_string(i + 1) + "}]}";
    nodes += std::string(i ? "," : "") + "{\"mesh\":" + std::to_string(i) + "}";
  }
  std::ofstream(dir_ / "shared.gltf")
      << "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"uri\":\"shared.bin\",\"byteLength\":"
      << bin.size() << "}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":" << index_offset
      << "},{\"buffer\":0,\"byteOffset\":" << index_offset
      << ",\"byteLength\":" << bin.size() - index_offset << "}],\"accessors\":[" << accessors
      << "],\"meshes\":[" << meshes << "],\"nodes\":[" << nodes << "]}";
  const geom::Scene scene = load_or_die(dir_ / "shared.gltf", geom::ImageData::kNone);
  ASSERT_EQ(scene.meshes.size(), size_t{kMeshes});
  for (const geom::Mesh& mesh : scene.meshes) EXPECT_EQ(mesh.vertex_count(), 8u);
  geom::Result<geom::PreparedScene> prepared = geom::prepare(scene);
  ASSERT_TRUE(prepared.ok());
  const fs::path out = dir_ / "shared.glb";
  ASSERT_TRUE(geom::write_prepared(*prepared, out).ok());
  const geom::Scene written = load_or_die(out, geom::ImageData::kNone);
  for (const geom::Mesh& mesh : written.meshes) EXPECT_EQ(mesh.vertex_count(), 8u);
}

// prep's output of a corpus model: no blow-up, the glTF validator's zero errors, and the
// same materials, normals, uvs and texture pixels as its source.
TEST_F(MaterialsFiles, PreparedCorpusModelsStaySmallAndValid) {
  for (const char* name : {"Duck", "BoxTextured", "CesiumMilkTruck", "2CylinderEngine"}) {
    SCOPED_TRACE(name);
    REQUIRE_MODEL(path, name);
    const geom::Scene source = load_or_die(*path, geom::ImageData::kEncoded);
    geom::Result<geom::PreparedScene> prepared = geom::prepare(source);
    ASSERT_TRUE(prepared.ok());
    const fs::path out = dir_ / (std::string(name) + ".glb");
    ASSERT_TRUE(geom::write_prepared(*prepared, out).ok());
    const size_t input = total_bytes(path->parent_path());
    EXPECT_LT(fs::file_size(out), 3 * input) << "input " << input << " bytes";
    geom::Result<geom::PreparedScene> read = geom::read_prepared(out, {geom::ImageData::kDecoded});
    ASSERT_TRUE(read.ok()) << read.error().to_string();
    expect_same_surfaces(load_or_die(*path, geom::ImageData::kDecoded), read->scene);
    const testing_gltf::ValidatorRun run = testing_gltf::run_gltf_validator(out);
    if (run.skipped) SHADOWKIT_SKIP("node or npm not installed");
    EXPECT_EQ(run.exit_code, 0) << run.output;
  }
}

}  // namespace
