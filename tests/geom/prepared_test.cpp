// SPDX-License-Identifier: GPL-3.0-or-later
#include "geom/prepared.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "gltf/glb.hpp"
#include "gltf_validator.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

// A unit cube with an n x n grid on each face, faces not sharing vertices (prepare welds).
geom::Mesh grid_cube(int n) {
  geom::Mesh m;
  m.name = "grid_cube";
  const glm::dvec3 faces[6][3] = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}};
  for (const auto& f : faces) {
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        m.positions.push_back(f[0] + f[1] * (double(i) / n) + f[2] * (double(j) / n));
      }
    }
    auto at = [&](int i, int j) { return base + static_cast<uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    }
  }
  return m;
}

geom::Mesh sheet() {
  geom::Mesh m;
  m.name = "ground";
  m.positions = {{-5, -1, -5}, {5, -1, -5}, {5, -1, 5}, {-5, -1, 5}};
  m.indices = {0, 2, 1, 0, 3, 2};
  return m;
}

geom::Scene sample_scene() {
  geom::Scene s;
  s.meshes = {grid_cube(8), sheet()};
  s.instances = {{"cube_a", 0, glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0.5, 0))},
                 {"cube_b", 0, glm::scale(glm::dmat4(1.0), glm::dvec3(0.5, 2, 0.5))},
                 {"ground", 1, glm::dmat4(1.0)}};
  geom::Light spot;
  spot.name = "spot";
  spot.kind = geom::LightKind::kSpot;
  spot.position = {0, 8, 0};
  spot.direction = {0, -1, 0};
  spot.outer_cone = 0.6;
  spot.inner_cone = 0.3;
  s.lights = {spot};
  return s;
}

// `name` in one temporary directory for this test program, removed at exit.
fs::path temp_path(const std::string& name) {
  static const testing_support::TempDir dir("prepared");
  return dir.path() / name;
}

bool same_bounds(const geom::Bounds& a, const geom::Bounds& b) {
  return a.min == b.min && a.max == b.max;
}

geom::PreparedScene prepared_sample() {
  geom::PrepareOptions options;
  options.kd.max_leaf_triangles = 64;
  geom::Result<geom::PreparedScene> p = geom::prepare(sample_scene(), options);
  EXPECT_TRUE(p.ok()) << p.error().to_string();
  return std::move(p).value();
}

TEST(Prepare, VerdictsAdjacencyAndSubObjects) {
  const geom::PreparedScene p = prepared_sample();
  ASSERT_EQ(p.meshes.size(), 2u);
  EXPECT_TRUE(p.meshes[0].verdict.blocker) << p.meshes[0].verdict.reason;
  EXPECT_FALSE(p.meshes[1].verdict.blocker);
  EXPECT_FALSE(p.meshes[1].verdict.reason.empty());
  // Welded: 6 n^2 + 2 vertices, edges = 3 F / 2.
  EXPECT_EQ(p.scene.meshes[0].vertex_count(), 6u * 64 + 2);
  EXPECT_EQ(p.meshes[0].adjacency.edge_count(), 3u * 768 / 2);
  EXPECT_GT(p.meshes[0].split.sub_objects.size(), 4u);
  EXPECT_FALSE(p.meshes[0].split.shared_edges.empty());
  EXPECT_TRUE(p.meshes[1].adjacency.edges.empty());
  // Two cube instances by sub-object plus the ground, whole.
  EXPECT_EQ(p.hierarchy.items.size(), 2 * p.meshes[0].split.sub_objects.size() + 1);
  EXPECT_FALSE(p.hierarchy.nodes.empty());
}

TEST(Prepare, WriteThenReadRestoresEveryArray) {
  const geom::PreparedScene in = prepared_sample();
  const fs::path path = temp_path("round.glb");
  const geom::Status saved = geom::write_prepared(in, path);
  ASSERT_TRUE(saved.ok()) << saved.error().to_string();
  EXPECT_TRUE(geom::is_prepared_file(path));
  geom::Result<geom::PreparedScene> read = geom::read_prepared(path);
  ASSERT_TRUE(read.ok()) << read.error().to_string();
  const geom::PreparedScene& out = *read;
  EXPECT_EQ(out.version, geom::kPreparedVersion);
  EXPECT_NE(out.checksum, 0u);
  ASSERT_EQ(out.scene.meshes.size(), in.scene.meshes.size());
  ASSERT_EQ(out.meshes.size(), in.meshes.size());
  for (size_t m = 0; m < in.meshes.size(); ++m) {
    SCOPED_TRACE(m);
    EXPECT_EQ(out.scene.meshes[m].positions, in.scene.meshes[m].positions);
    EXPECT_EQ(out.scene.meshes[m].indices, in.scene.meshes[m].indices);
    const geom::PreparedMesh& a = in.meshes[m];
    const geom::PreparedMesh& b = out.meshes[m];
    EXPECT_EQ(b.verdict.blocker, a.verdict.blocker);
    EXPECT_EQ(b.verdict.repaired, a.verdict.repaired);
    EXPECT_EQ(b.verdict.reason, a.verdict.reason);
    EXPECT_TRUE(same_bounds(b.bounds, a.bounds));
    ASSERT_EQ(b.adjacency.edges.size(), a.adjacency.edges.size());
    for (size_t e = 0; e < a.adjacency.edges.size(); ++e) {
      const geom::Edge& x = a.adjacency.edges[e];
      const geom::Edge& y = b.adjacency.edges[e];
      ASSERT_TRUE(x.v0 == y.v0 && x.v1 == y.v1 && x.face0 == y.face0 && x.face1 == y.face1) << e;
    }
    EXPECT_EQ(b.adjacency.face_edges, a.adjacency.face_edges);
    EXPECT_EQ(b.adjacency.open_edges, a.adjacency.open_edges);
    EXPECT_EQ(b.split.triangle_order, a.split.triangle_order);
    EXPECT_EQ(b.split.triangle_sub_object, a.split.triangle_sub_object);
    EXPECT_EQ(b.split.edges, a.split.edges);
    ASSERT_EQ(b.split.sub_objects.size(), a.split.sub_objects.size());
    for (size_t s = 0; s < a.split.sub_objects.size(); ++s) {
      const geom::SubObject& x = a.split.sub_objects[s];
      const geom::SubObject& y = b.split.sub_objects[s];
      EXPECT_TRUE(x.first_triangle == y.first_triangle && x.triangle_count == y.triangle_count &&
                  x.first_edge == y.first_edge && x.edge_count == y.edge_count &&
                  x.first_shared == y.first_shared && x.shared_count == y.shared_count &&
                  same_bounds(x.bounds, y.bounds))
          << s;
    }
    ASSERT_EQ(b.split.nodes.size(), a.split.nodes.size());
    for (size_t k = 0; k < a.split.nodes.size(); ++k) {
      const geom::KdNode& x = a.split.nodes[k];
      const geom::KdNode& y = b.split.nodes[k];
      EXPECT_TRUE(x.axis == y.axis && x.position == y.position && x.left == y.left &&
                  x.right == y.right && same_bounds(x.bounds, y.bounds))
          << k;
    }
    ASSERT_EQ(b.split.shared_edges.size(), a.split.shared_edges.size());
    for (size_t k = 0; k < a.split.shared_edges.size(); ++k) {
      EXPECT_EQ(b.split.shared_edges[k].edge, a.split.shared_edges[k].edge);
      EXPECT_EQ(b.split.shared_edges[k].other, a.split.shared_edges[k].other);
    }
  }
  const geom::Hierarchy& ha = in.hierarchy;
  const geom::Hierarchy& hb = out.hierarchy;
  ASSERT_EQ(hb.items.size(), ha.items.size());
  for (size_t i = 0; i < ha.items.size(); ++i) {
    EXPECT_TRUE(ha.items[i].instance == hb.items[i].instance &&
                ha.items[i].sub_object == hb.items[i].sub_object &&
                same_bounds(ha.items[i].bounds, hb.items[i].bounds))
        << i;
  }
  ASSERT_EQ(hb.nodes.size(), ha.nodes.size());
  for (size_t i = 0; i < ha.nodes.size(); ++i) {
    EXPECT_TRUE(ha.nodes[i].first == hb.nodes[i].first && ha.nodes[i].count == hb.nodes[i].count &&
                same_bounds(ha.nodes[i].bounds, hb.nodes[i].bounds))
        << i;
  }
  EXPECT_EQ(hb.item_order, ha.item_order);
  // Writing what was read gives the same binary buffer and extension: nothing was lost or
  // recomputed. (The light's rotation may differ in the last bit: direction round trip.)
  const fs::path again = temp_path("again.glb");
  ASSERT_TRUE(geom::write_prepared(out, again).ok());
  geom::Result<geom::gltf::Document> d1 = geom::gltf::read_glb(path);
  geom::Result<geom::gltf::Document> d2 = geom::gltf::read_glb(again);
  ASSERT_TRUE(d1.ok() && d2.ok());
  EXPECT_TRUE(d1->bin == d2->bin);
  nlohmann::json e1 = d1->json["extensions"][geom::kPreparedExtension];
  nlohmann::json e2 = d2->json["extensions"][geom::kPreparedExtension];
  e1.erase("checksum");
  e2.erase("checksum");
  EXPECT_EQ(e1, e2);
}

// Two cubes apart (a blocker of two convex pieces); a cube with a stray triangle and an
// inside-out cube beside a sheet (not blockers: two closed parts, the second turned).
geom::Scene parts_scene() {
  geom::Mesh two = grid_cube(1);
  geom::Mesh far = grid_cube(1);
  for (glm::dvec3& p : far.positions) p += glm::dvec3(3, 0, 0);
  geom::append_mesh(two, far);
  two.name = "two_cubes";
  geom::Mesh mixed = grid_cube(2);
  geom::Mesh inward = grid_cube(1);
  for (glm::dvec3& p : inward.positions) p += glm::dvec3(0, 3, 0);
  for (size_t f = 0; f < inward.face_count(); ++f) {
    std::swap(inward.indices[3 * f + 1], inward.indices[3 * f + 2]);
  }
  geom::append_mesh(mixed, inward);
  geom::append_mesh(mixed, sheet());
  mixed.name = "mixed";
  geom::Scene s;
  s.meshes = {two, mixed};
  s.instances = {{"two", 0, glm::dmat4(1.0)}, {"mixed", 1, glm::dmat4(1.0)}};
  return s;
}

TEST(Prepare, PiecesOfBlockersAndClosedPartsOfOthers) {
  geom::Result<geom::PreparedScene> p = geom::prepare(parts_scene());
  ASSERT_TRUE(p.ok()) << p.error().to_string();
  const geom::PreparedMesh& two = p->meshes[0];
  ASSERT_TRUE(two.verdict.blocker) << two.verdict.reason;
  ASSERT_EQ(two.pieces.faces.size(), 2u);
  EXPECT_EQ(two.pieces.faces[0].size(), 12u);
  EXPECT_EQ(two.pieces.convex, (std::vector<uint8_t>{1, 1}));
  EXPECT_TRUE(two.closed_parts.parts.empty());

  const geom::PreparedMesh& mixed = p->meshes[1];
  ASSERT_FALSE(mixed.verdict.blocker);
  EXPECT_TRUE(mixed.pieces.faces.empty());
  ASSERT_EQ(mixed.closed_parts.parts.size(), 2u);
  EXPECT_EQ(mixed.closed_parts.parts[0].size(), 48u);
  EXPECT_EQ(mixed.closed_parts.parts[1].size(), 12u);
  EXPECT_EQ(mixed.closed_parts.reversed, (std::vector<uint8_t>{0, 1}));
  EXPECT_EQ(mixed.convex_parts, (std::vector<uint8_t>{1, 1}));
  const geom::ClosedParts cut = geom::cut_closed_parts(p->scene.meshes[1], mixed.closed_parts);
  EXPECT_EQ(cut.rest.face_count(), 2u);  // the sheet
}

TEST(Prepare, PiecesClosedPartsAndKdOptionsSurviveTheFile) {
  geom::PrepareOptions options;
  options.kd = {.max_leaf_triangles = 8, .max_depth = 5, .method = geom::KdSplitMethod::kSah};
  geom::Result<geom::PreparedScene> in = geom::prepare(parts_scene(), options);
  ASSERT_TRUE(in.ok()) << in.error().to_string();
  const fs::path path = temp_path("parts.glb");
  ASSERT_TRUE(geom::write_prepared(*in, path).ok());
  geom::Result<geom::PreparedScene> out = geom::read_prepared(path);
  ASSERT_TRUE(out.ok()) << out.error().to_string();
  EXPECT_TRUE(out->kd == options.kd);
  for (size_t m = 0; m < in->meshes.size(); ++m) {
    SCOPED_TRACE(m);
    const geom::PreparedMesh& a = in->meshes[m];
    const geom::PreparedMesh& b = out->meshes[m];
    EXPECT_EQ(b.pieces.faces.first, a.pieces.faces.first);
    EXPECT_EQ(b.pieces.faces.faces, a.pieces.faces.faces);
    EXPECT_EQ(b.pieces.convex, a.pieces.convex);
    EXPECT_EQ(b.closed_parts.parts.first, a.closed_parts.parts.first);
    EXPECT_EQ(b.closed_parts.parts.faces, a.closed_parts.parts.faces);
    EXPECT_EQ(b.closed_parts.reversed, a.closed_parts.reversed);
    EXPECT_EQ(b.convex_parts, a.convex_parts);
  }
}

TEST(Prepare, AddedMeshesArePreparedLikeTheOthers) {
  geom::Result<geom::PreparedScene> p = geom::prepare(parts_scene());
  ASSERT_TRUE(p.ok());
  p->scene.meshes.push_back(grid_cube(1));
  p->scene.instances.push_back({"added", 2, glm::dmat4(1.0)});
  ASSERT_TRUE(geom::prepare_added_meshes(*p).ok());
  ASSERT_EQ(p->meshes.size(), 3u);
  EXPECT_TRUE(p->meshes[2].verdict.blocker);
  EXPECT_EQ(p->meshes[2].pieces.faces.size(), 1u);
  EXPECT_EQ(p->hierarchy.items.size(), 3u);
}

TEST(Prepare, EditedFileFailsTheChecksum) {
  const fs::path path = temp_path("edited.glb");
  ASSERT_TRUE(geom::write_prepared(prepared_sample(), path).ok());
  std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
  f.seekg(-20, std::ios::end);  // inside the binary buffer (the hierarchy's last array)
  char c;
  f.get(c);
  f.seekp(-20, std::ios::end);
  f.put(static_cast<char>(c ^ 0x5a));
  f.close();
  geom::Result<geom::PreparedScene> read = geom::read_prepared(path);
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("checksum"), std::string::npos) << read.error().to_string();
}

TEST(Prepare, OtherVersionAndPlainGltfAreRefused) {
  const fs::path path = temp_path("versioned.glb");
  ASSERT_TRUE(geom::write_prepared(prepared_sample(), path).ok());
  geom::Result<geom::gltf::Document> doc = geom::gltf::read_glb(path);
  ASSERT_TRUE(doc.ok());
  doc->json["extensions"][geom::kPreparedExtension]["version"] = 99;
  const fs::path future = temp_path("future.glb");
  ASSERT_TRUE(geom::gltf::write_document(std::move(doc).value(), future).ok());
  geom::Result<geom::PreparedScene> read = geom::read_prepared(future);
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.error().code, geom::ErrorCode::kUnsupported);
  EXPECT_NE(read.error().message.find("version 99"), std::string::npos) << read.error().to_string();

  geom::Result<geom::gltf::Document> plain = geom::gltf::build_scene_document(sample_scene(), "");
  ASSERT_TRUE(plain.ok());
  const fs::path raw = temp_path("plain.glb");
  ASSERT_TRUE(geom::gltf::write_document(std::move(plain).value(), raw).ok());
  EXPECT_FALSE(geom::is_prepared_file(raw));
  read = geom::read_prepared(raw);
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("shadowkit prep"), std::string::npos);
}

TEST(Prepare, RepairTurnsAnOpenBoxIntoABlocker) {
  geom::Scene s;
  s.meshes = {grid_cube(2)};
  s.meshes[0].indices.resize(s.meshes[0].indices.size() - 6);  // a hole of two triangles
  s.instances = {{"box", 0, glm::dmat4(1.0)}};
  geom::Result<geom::PreparedScene> plain = geom::prepare(s);
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain->meshes[0].verdict.blocker);
  geom::PrepareOptions options;
  options.repair = true;
  geom::Result<geom::PreparedScene> fixed = geom::prepare(s, options);
  ASSERT_TRUE(fixed.ok());
  EXPECT_TRUE(fixed->meshes[0].verdict.blocker) << fixed->meshes[0].verdict.reason;
  EXPECT_TRUE(fixed->meshes[0].verdict.repaired);
}

TEST(Prepare, PreparedFilePassesTheKhronosValidator) {
  const fs::path path = temp_path("valid.glb");
  ASSERT_TRUE(geom::write_prepared(prepared_sample(), path).ok());
  const testing_gltf::ValidatorRun run = testing_gltf::run_gltf_validator(path);
  if (run.skipped) SHADOWKIT_SKIP("glTF-Validator not available (node, npm or the package)");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

}  // namespace
