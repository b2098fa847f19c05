// SPDX-License-Identifier: GPL-3.0-or-later
// Files made by an attacker or a careless user: URIs that name files outside the scene,
// FIFOs, declared sizes far beyond the data, JSON nested to overflow a recursive parser,
// counts no file can hold. Each load must end quickly with a one-line Error naming the
// file (or succeed where nothing was wrong), and never read what it must not.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "geom/io.hpp"
#include "geom/prepared.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using testing_support::TempDirTest;
using testing_support::write_file;

// One triangle's 36 bytes of positions and 6 of indices, padded to 44.
std::string triangle_bytes() {
  std::string bin;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) {
    bin.append(reinterpret_cast<const char*>(&v), 4);
  }
  for (uint16_t i : {0, 1, 2, 0}) bin.append(reinterpret_cast<const char*>(&i), 2);
  return bin;
}

// A one-triangle scene whose buffer is `buffer_json` and whose only image (when given) has
// the URI `image_uri`; `extras` goes into the asset object.
std::string scene_json(const std::string& buffer_json, const std::string& image_uri = "",
                       const std::string& extras = "{}") {
  std::string images;
  if (!image_uri.empty()) images = R"("images": [{"uri": ")" + image_uri + R"("}],)";
  return R"({"asset": {"version": "2.0", "extras": )" + extras + R"(},
  "buffers": [)" +
         buffer_json + R"(], )" + images + R"(
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                  {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
    {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
}

std::string external_buffer(const std::string& uri, size_t byte_length = 44) {
  return R"({"byteLength": )" + std::to_string(byte_length) + R"(, "uri": ")" + uri + R"("})";
}

// A GLB container of `json` and `bin`.
std::string glb(std::string json, const std::string& bin) {
  while (json.size() % 4 != 0) json += ' ';
  std::string out;
  auto u32 = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  u32(0x46546C67);
  u32(2);
  u32(static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  u32(static_cast<uint32_t>(json.size()));
  u32(0x4E4F534A);
  out += json;
  u32(static_cast<uint32_t>(bin.size()));
  u32(0x004E4942);
  out += bin;
  return out;
}

// `levels` nested arrays: [[[ ... ]]].
std::string nested(size_t levels) {
  return std::string(levels, '[') + std::string(levels, ']');
}

class HostileInput : public TempDirTest {
 protected:
  // The scene goes into a folder of its own, so that ../ has something to reach.
  void SetUp() override {
    TempDirTest::SetUp();
    fs::create_directories(dir_ / "scene");
    write("secret.bin", triangle_bytes());  // outside the scene's folder
  }
  fs::path scene(const std::string& name, const std::string& text) const {
    write_file(dir_ / "scene" / name, text);
    return dir_ / "scene" / name;
  }
};

// The load fails with one line naming the file, and says `why`.
void expect_refused(const geom::Result<geom::Scene>& loaded, const fs::path& file,
                    const std::string& why) {
  ASSERT_FALSE(loaded.ok()) << file;
  const std::string line = loaded.error().to_string();
  EXPECT_EQ(loaded.error().file, file.string());
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  EXPECT_NE(line.find(why), std::string::npos) << line;
}

TEST_F(HostileInput, BufferInsideTheSceneFolderLoads) {
  write_file(dir_ / "scene" / "tri.bin", triangle_bytes());
  fs::create_directories(dir_ / "scene" / "data");
  write_file(dir_ / "scene" / "data" / "tri 2.bin", triangle_bytes());
  for (const char* uri : {"tri.bin", "./tri.bin", "data/../tri.bin", "data/tri%202.bin"}) {
    const geom::Result<geom::Scene> loaded =
        geom::load(scene("ok.gltf", scene_json(external_buffer(uri))));
    ASSERT_TRUE(loaded.ok()) << uri << ": " << loaded.error().to_string();
    EXPECT_EQ(loaded->meshes[0].positions[1], glm::dvec3(1, 0, 0)) << uri;
  }
}

// Materials whose base colour cannot be read (an index past the file's arrays, a factor
// outside [0, 1], which rt and dsm would multiply into the light) are refused by name.
TEST_F(HostileInput, MaterialsThatNameNothingOrOverflowAreRefused) {
  write_file(dir_ / "scene" / "tri.bin", triangle_bytes());
  const std::string base = scene_json(external_buffer("tri.bin"));
  auto with = [&](const std::string& materials) {
    std::string text = base;
    text.replace(text.find(R"("meshes": [)"), 0, materials + ", ");
    return scene("material.gltf", text);
  };
  const std::pair<std::string, std::string> cases[] = {
      {R"("materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 99}}}])",
       "baseColorTexture 99 out of range (0 textures)"},
      {R"("materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
          "textures": [{"source": 5}])",
       "texture 0 names image 5 out of range"},
      {R"("materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, -5]}}])",
       "baseColorFactor outside [0, 1]"}};
  for (const auto& [materials, why] : cases) {
    SCOPED_TRACE(materials);
    const fs::path file = with(materials);
    expect_refused(geom::load(file), file, "material 0: " + why);
  }
  const fs::path fine =
      with(R"("materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0, 0.25]}}])");
  ASSERT_TRUE(geom::load(fine).ok());
}

TEST_F(HostileInput, AbsoluteUrisAndSchemesAreRefused) {
  expect_refused(geom::load(scene("abs.gltf", scene_json(external_buffer("/etc/passwd")))),
                 dir_ / "scene" / "abs.gltf", "absolute path");
  expect_refused(geom::load(scene("enc.gltf", scene_json(external_buffer("%2Fetc%2Fpasswd")))),
                 dir_ / "scene" / "enc.gltf", "absolute path");
  expect_refused(geom::load(scene("file.gltf", scene_json(external_buffer("file:///etc/passwd")))),
                 dir_ / "scene" / "file.gltf", "scheme");
  expect_refused(geom::load(scene("http.gltf", scene_json(external_buffer("http://x/y.bin")))),
                 dir_ / "scene" / "http.gltf", "scheme");
}

TEST_F(HostileInput, EscapesByDotDotAreRefusedWithoutSayingWhatIsThere) {
  const auto there = geom::load(scene("a.gltf", scene_json(external_buffer("../secret.bin"))));
  const auto missing = geom::load(scene("b.gltf", scene_json(external_buffer("../nothing.bin"))));
  expect_refused(there, dir_ / "scene" / "a.gltf", "leaves the scene's folder");
  expect_refused(missing, dir_ / "scene" / "b.gltf", "leaves the scene's folder");
  // The same words whether or not the file exists (only the URI differs).
  std::string a = there.error().message, b = missing.error().message;
  a.replace(a.find("secret"), 6, "X");
  b.replace(b.find("nothing"), 7, "X");
  EXPECT_EQ(a, b);
  expect_refused(geom::load(scene("c.gltf", scene_json(external_buffer("data/../../secret.bin")))),
                 dir_ / "scene" / "c.gltf", "leaves the scene's folder");
  expect_refused(geom::load(scene("d.gltf", scene_json(external_buffer("%2e%2e/secret.bin")))),
                 dir_ / "scene" / "d.gltf", "leaves the scene's folder");
}

TEST_F(HostileInput, SymlinksOutOfTheFolderAreRefused) {
  fs::create_symlink(dir_ / "secret.bin", dir_ / "scene" / "link.bin");
  expect_refused(geom::load(scene("link.gltf", scene_json(external_buffer("link.bin")))),
                 dir_ / "scene" / "link.gltf", "symlink");
  fs::create_directory_symlink(dir_, dir_ / "scene" / "up");
  expect_refused(geom::load(scene("up.gltf", scene_json(external_buffer("up/secret.bin")))),
                 dir_ / "scene" / "up.gltf", "symlink");
}

TEST_F(HostileInput, FifosAreNeverOpenedAndUnusedImagesNeverRead) {
  ASSERT_EQ(::mkfifo((dir_ / "scene" / "pipe.bin").c_str(), 0600), 0);
  expect_refused(geom::load(scene("fifo.gltf", scene_json(external_buffer("pipe.bin")))),
                 dir_ / "scene" / "fifo.gltf", "not a regular file");
  fs::create_directories(dir_ / "scene" / "sub");
  expect_refused(geom::load(scene("dir.gltf", scene_json(external_buffer("sub")))),
                 dir_ / "scene" / "dir.gltf", "not a regular file");
  // An image naming the FIFO: geometry needs no image, so it is never opened (a read hangs).
  write_file(dir_ / "scene" / "tri.bin", triangle_bytes());
  const auto loaded =
      geom::load(scene("img.gltf", scene_json(external_buffer("tri.bin"), "pipe.bin")));
  EXPECT_TRUE(loaded.ok()) << loaded.error().to_string();
  // Images are held to the same folder rule, read or not.
  expect_refused(
      geom::load(scene("img2.gltf", scene_json(external_buffer("tri.bin"), "/etc/hostname"))),
      dir_ / "scene" / "img2.gltf", "absolute path");
}

TEST_F(HostileInput, DeclaredSizesAreBoundedByTheData) {
  write_file(dir_ / "scene" / "tri.bin", triangle_bytes());
  expect_refused(
      geom::load(scene("big.gltf", scene_json(external_buffer("tri.bin", 1000000000000)))),
      dir_ / "scene" / "big.gltf", "byteLength 1000000000000 is more than its file holds");
  expect_refused(
      geom::load(scene("big_data.gltf", scene_json(R"({"byteLength": 4000000000000, "uri":
                                   "data:application/octet-stream;base64,AAAA"})"))),
      dir_ / "scene" / "big_data.gltf", "more than its data URI holds");
  const std::string big_glb = glb(scene_json(R"({"byteLength": 4000000000})"), triangle_bytes());
  expect_refused(geom::load(scene("big.glb", big_glb)), dir_ / "scene" / "big.glb",
                 "more than the BIN chunk holds");
  // The same scene with the true size loads: the checks refuse only what is wrong.
  const auto ok =
      geom::load(scene("ok.glb", glb(scene_json(R"({"byteLength": 44})"), triangle_bytes())));
  EXPECT_TRUE(ok.ok()) << ok.error().to_string();
}

TEST_F(HostileInput, DeepJsonIsRefusedBeforeAnyParser) {
  write_file(dir_ / "scene" / "tri.bin", triangle_bytes());
  const std::string deep = scene_json(external_buffer("tri.bin"), "", nested(30000));
  expect_refused(geom::load(scene("deep.gltf", deep)), dir_ / "scene" / "deep.gltf",
                 "nested deeper than");
  expect_refused(geom::load(scene("deep.glb", glb(deep, ""))), dir_ / "scene" / "deep.glb",
                 "nested deeper than");
  const auto prepared = geom::read_prepared(scene("deep_prepared.glb", glb(deep, "")));
  ASSERT_FALSE(prepared.ok());
  EXPECT_NE(prepared.error().message.find("nested deeper than"), std::string::npos)
      << prepared.error().to_string();
  // Brackets inside strings do not count; moderate nesting still loads.
  const std::string strings =
      scene_json(external_buffer("tri.bin"), "", R"({"s": ")" + std::string(1000, '[') + R"("})");
  EXPECT_TRUE(geom::load(scene("strings.gltf", strings)).ok());
  EXPECT_TRUE(
      geom::load(scene("some.gltf", scene_json(external_buffer("tri.bin"), "", nested(40)))).ok());
}

TEST_F(HostileInput, PlyElementsWithoutPropertiesHoldNoData) {
  // 214 bytes that declared 2^64-1 property-less items: the reader looped over them.
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement nothing 18446744073709551615\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const geom::Result<geom::Scene> loaded = geom::load(write("nothing.ply", ply));
  ASSERT_TRUE(loaded.ok()) << loaded.error().to_string();
  EXPECT_EQ(loaded->meshes[0].indices.size(), 3u);
}

}  // namespace
