// SPDX-License-Identifier: GPL-3.0-or-later
// Every corpus file loads or fails with a clean one-line error naming it; and the facts
// about the odd files that are certain from reading them (head/xxd), asserted exactly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "geom/io.hpp"
#include "support/cli_runner.hpp"
#include "support/skip.hpp"

namespace fs = std::filesystem;

namespace {

using testing_support::corpus_dir;

#define REQUIRE_CORPUS(dir)                         \
  const std::optional<fs::path> dir = corpus_dir(); \
  if (!dir) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)")

geom::Result<geom::Scene> load_rel(const fs::path& dir, const std::string& rel) {
  return geom::load(dir / rel);
}

size_t total_faces(const geom::Scene& s) {
  size_t n = 0;
  for (const auto& m : s.meshes) n += m.face_count();
  return n;
}

// Files whose content is broken in a way a reader must refuse (see each one's note).
const std::set<std::string> kMustFail = {
    "trimesh/empty.obj",                     // a comment only
    "trimesh/empty.ply",                     // 0 vertices, 0 faces
    "trimesh/empty.stl",                     // solid/endsolid, no facets
    "trimesh/emptyIO/obj_empty.obj",         // comments only
    "trimesh/emptyIO/obj_points.obj",        // vertices only
    "trimesh/emptyIO/obj_wireframe.obj",     // 'l' lines only: no faces
    "trimesh/emptyIO/ply_empty_ascii.ply",   //
    "trimesh/emptyIO/ply_empty_bin.ply",     //
    "trimesh/emptyIO/ply_empty_header.ply",  // no elements at all
    "trimesh/emptyIO/ply_points_ascii.ply",  // face count 0
    "trimesh/emptyIO/ply_points_bin.ply",    //
    "trimesh/emptyIO/stl_empty_ascii.stl",   //
    "trimesh/emptyIO/stl_empty_bin.stl",     // 84 bytes, count 0
    "trimesh/empty_nodes.glb",               // nodes without meshes
    "trimesh/face_in_group_name.obj",        // one vertex; the 'f' is inside a group name
    "trimesh/notenoughindices.obj",          // "f 1// 2//": a 2-vertex face
    "trimesh/points_ascii.ply",              // no face element
    "trimesh/points_ascii_with_lists.ply",   // lists, but in a point_list element
    "trimesh/points_bin.ply",                //
    "trimesh/points_emptyascii.ply",         //
    "trimesh/points_emptyface.ply",          //
    "trimesh/fuze_ascii.ply",                // 10 values per face where the header declares 4
};

TEST(IoCorpus, EveryFileLoadsOrFailsCleanly) {
  REQUIRE_CORPUS(dir);
  size_t loaded = 0, failed = 0;
  for (const auto& entry : fs::recursive_directory_iterator(*dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string ext = geom::extension_of(entry.path());
    // Mesh and scene files only: materials, buffers, textures and notes are read (or not)
    // through the files that name them.
    static const std::set<std::string> kMeshFormats = {".obj", ".ply",  ".off",
                                                       ".stl", ".gltf", ".glb"};
    if (!kMeshFormats.count(ext)) continue;
    const std::string rel = fs::relative(entry.path(), *dir).generic_string();
    SCOPED_TRACE(rel);
    auto scene = geom::load(entry.path());
    if (!scene.ok()) {
      ++failed;
      const geom::Error& e = scene.error();
      EXPECT_FALSE(e.message.empty());
      EXPECT_EQ(e.file, entry.path().string());
      EXPECT_NE(e.to_string().find(entry.path().filename().string()), std::string::npos);
      EXPECT_EQ(e.to_string().find('\n'), std::string::npos);
      EXPECT_TRUE(kMustFail.count(rel)) << "unexpected error: " << e.to_string();
      continue;
    }
    ++loaded;
    EXPECT_FALSE(kMustFail.count(rel)) << "should have been refused";
    EXPECT_GT(total_faces(*scene), 0u);
    EXPECT_FALSE(scene->instances.empty());
    for (const auto& m : scene->meshes) {
      ASSERT_EQ(m.indices.size() % 3, 0u);
      for (uint32_t i : m.indices) ASSERT_LT(i, m.vertex_count()) << m.name;
    }
    for (const auto& inst : scene->instances) ASSERT_LT(inst.mesh, scene->meshes.size());
  }
  EXPECT_EQ(failed, kMustFail.size());
  EXPECT_GT(loaded, 100u);
}

TEST(IoCorpus, IgeaStripsBecomeTriangles) {
  REQUIRE_CORPUS(dir);
  auto scene = load_rel(*dir, "common3d/igea.ply");
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  // One strip list of 373830 entries with 35048 restarts (-1); counting the strips' triangles
  // from the bytes independently (a short Python script) gives 268686, none degenerate.
  EXPECT_EQ(scene->meshes[0].vertex_count(), 134345u);
  EXPECT_EQ(scene->meshes[0].face_count(), 268686u);
}

TEST(IoCorpus, HeaderCountsOfBinaryFiles) {
  REQUIRE_CORPUS(dir);
  auto horse = load_rel(*dir, "common3d/horse.ply");
  ASSERT_TRUE(horse.ok()) << horse.error().to_string();
  EXPECT_EQ(horse->meshes[0].vertex_count(), 48485u);
  EXPECT_EQ(horse->meshes[0].face_count(), 96966u);
  // Binary STL whose 80-byte header starts with "solid": detected by its size.
  auto pocket = load_rel(*dir, "trimesh/octagonal_pocket.stl");
  ASSERT_TRUE(pocket.ok()) << pocket.error().to_string();
  EXPECT_EQ(pocket->meshes[0].face_count(), 3262u);
  auto fuze = load_rel(*dir, "trimesh/fuze.ply");
  ASSERT_TRUE(fuze.ok());
  EXPECT_EQ(fuze->meshes[0].vertex_count(), 502u);
  EXPECT_EQ(fuze->meshes[0].face_count(), 1000u);
}

TEST(IoCorpus, MultiSolidAsciiStlIsOneMesh) {
  REQUIRE_CORPUS(dir);
  std::ifstream in(*dir / "trimesh/multibody.stl");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  size_t loops = 0, solids = 0;
  for (size_t i = s.find("endloop"); i != std::string::npos; i = s.find("endloop", i + 1)) ++loops;
  for (size_t i = s.find("endsolid"); i != std::string::npos; i = s.find("endsolid", i + 1))
    ++solids;
  ASSERT_GT(solids, 1u);
  auto scene = load_rel(*dir, "trimesh/multibody.stl");
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  ASSERT_EQ(scene->meshes.size(), 1u);
  EXPECT_EQ(scene->meshes[0].face_count(), loops);
}

TEST(IoCorpus, ObjOddities) {
  REQUIRE_CORPUS(dir);
  // Relative indices: "f -8/-13/-6 -4/-12/-6 -2/-12/-6 -6/-11/-6" after 8 vertices is 1 5 7 3.
  auto neg = load_rel(*dir, "trimesh/negative_indices.obj");
  ASSERT_TRUE(neg.ok()) << neg.error().to_string();
  EXPECT_EQ(neg->meshes[0].vertex_count(), 8u);
  EXPECT_EQ(neg->meshes[0].face_count(), 12u);
  EXPECT_EQ(
      std::vector<uint32_t>(neg->meshes[0].indices.begin(), neg->meshes[0].indices.begin() + 6),
      (std::vector<uint32_t>{0, 4, 6, 0, 6, 2}));

  auto few = load_rel(*dir, "trimesh/notenoughindices.obj");
  ASSERT_FALSE(few.ok());
  EXPECT_EQ(few.error().location, "line 9");  // "f 1// 2//"

  // A face after a group whose name contains " f ": the group line is not a face.
  auto mid = load_rel(*dir, "trimesh/face_in_group_name_mid_file.obj");
  ASSERT_TRUE(mid.ok()) << mid.error().to_string();
  EXPECT_EQ(mid->meshes[0].vertex_count(), 5u);
  EXPECT_EQ(mid->meshes[0].indices, (std::vector<uint32_t>{0, 1, 3, 0, 2, 4}));

  // "nan" in the colour columns is not a coordinate.
  auto nan = load_rel(*dir, "trimesh/nancolor.obj");
  ASSERT_TRUE(nan.ok()) << nan.error().to_string();
  EXPECT_EQ(nan->meshes[0].face_count(), 12u);
}

TEST(IoCorpus, OffVariants) {
  REQUIRE_CORPUS(dir);
  for (const char* rel : {"trimesh/comments.off", "trimesh/whitespace.off"}) {
    SCOPED_TRACE(rel);
    auto scene = load_rel(*dir, rel);
    ASSERT_TRUE(scene.ok()) << scene.error().to_string();
    EXPECT_EQ(scene->meshes[0].vertex_count(), 8u);
    EXPECT_EQ(scene->meshes[0].face_count(), 12u);  // 6 quads
    EXPECT_EQ(scene->meshes[0].positions[1], glm::dvec3(0.0, 1.632993, 1.154701));
  }
}

TEST(IoCorpus, GltfAssets) {
  REQUIRE_CORPUS(dir);
  auto test_scene = load_rel(*dir, "trimesh/TestScene.gltf");  // external TestScene.bin
  ASSERT_TRUE(test_scene.ok()) << test_scene.error().to_string();
  EXPECT_GT(total_faces(*test_scene), 0u);

  auto mode4 = load_rel(*dir, "trimesh/Mesh_PrimitiveMode_04.gltf");  // one 4-vertex strip
  ASSERT_TRUE(mode4.ok()) << mode4.error().to_string();
  ASSERT_EQ(mode4->meshes.size(), 1u);
  EXPECT_EQ(mode4->meshes[0].vertex_count(), 4u);
  EXPECT_EQ(mode4->meshes[0].indices,
            (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));  // glTF 3.7.2.1 order

  auto mode5 = load_rel(*dir, "trimesh/mode5.gltf");
  ASSERT_TRUE(mode5.ok()) << mode5.error().to_string();
  EXPECT_GT(total_faces(*mode5), 0u);
  bool converted = false;
  for (const auto& w : mode5->warnings) converted |= w.find("TRIANGLE_STRIP") != std::string::npos;
  EXPECT_TRUE(converted);

  auto truck = load_rel(*dir, "trimesh/CesiumMilkTruck.glb");
  ASSERT_TRUE(truck.ok()) << truck.error().to_string();
  EXPECT_GT(truck->instances.size(), truck->meshes.size() - 1);  // wheels are instanced twice
}

}  // namespace
