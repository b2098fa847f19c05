// SPDX-License-Identifier: GPL-3.0-or-later
// Validation of the real meshes in the shared corpus: properties that are certain, and
// every file validated without a crash.
#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geom/io.hpp"
#include "geom/validate.hpp"
#include "support/cli_runner.hpp"
#include "support/skip.hpp"

namespace geom {
namespace {

namespace fs = std::filesystem;

using testing_support::corpus_dir;

// The one mesh of an OBJ/PLY/OFF/STL file, or a skip when the corpus or reader is missing.
std::optional<Mesh> load_single(const std::string& relative, std::string& why) {
  const std::optional<fs::path> dir = corpus_dir();
  if (!dir) {
    why = "corpus not found (set SHADOWKIT_CORPUS)";
    return std::nullopt;
  }
  const fs::path path = *dir / relative;
  if (!fs::exists(path)) {
    why = path.string() + " is not in the corpus";
    return std::nullopt;
  }
  Result<Scene> scene = load(path);
  if (!scene.ok()) {
    ADD_FAILURE() << scene.error().to_string();
    return std::nullopt;
  }
  if (scene->meshes.size() != 1) {
    ADD_FAILURE() << relative << ": expected one mesh, got " << scene->meshes.size();
    return std::nullopt;
  }
  return std::move(scene->meshes[0]);
}

// Internal consistency of any report: the verdict agrees with the problems, counts bound
// each other.
void expect_coherent(const ValidationReport& r) {
  EXPECT_LE(r.degenerate_face_count, r.face_count);
  EXPECT_LE(r.duplicate_face_count, r.face_count);
  EXPECT_LE(r.boundary_edge_count, 3 * r.face_count);
  EXPECT_LE(r.boundary_loop_count, r.boundary_edge_count);
  EXPECT_LE(r.component_count, r.face_count);
  EXPECT_LE(r.merged_vertex_count, r.vertex_count);
  EXPECT_EQ(r.boundary_edge_count == 0, r.boundary_loop_count == 0);
  if (r.outward.has_value()) {
    EXPECT_TRUE(r.closed());
    EXPECT_TRUE(r.orientation_consistent);
    EXPECT_EQ(r.nonmanifold_edge_count, 0u);
  }
  if (r.self_intersecting_pair_count.has_value()) {
    EXPECT_EQ(r.valid_blocker, r.problems.empty());
  }
  for (size_t i = 1; i < r.problems.size(); ++i) {
    EXPECT_LT(r.problems[i - 1].kind, r.problems[i].kind);
  }
  EXPECT_FALSE(shadow_meaning(r).empty());
}

TEST(ValidateCorpus, SpotIsValidBlocker) {
  std::string why;
  const std::optional<Mesh> mesh = load_single("common3d/spot.obj", why);
  if (!mesh) {
    if (!why.empty()) SHADOWKIT_SKIP(why);
    return;
  }
  const ValidationReport r = validate(*mesh);
  expect_coherent(r);
  EXPECT_TRUE(r.valid_blocker) << shadow_meaning(r);
  EXPECT_EQ(r.component_count, 1u);
  EXPECT_EQ(r.outward, true);
  EXPECT_EQ(r.self_intersecting_pair_count, 0u);
  EXPECT_TRUE(is_closed_manifold(*mesh));
}

TEST(ValidateCorpus, StanfordBunnyHasBoundaryLoops) {
  std::string why;
  const std::optional<Mesh> mesh = load_single("common3d/stanford-bunny.obj", why);
  if (!mesh) {
    if (!why.empty()) SHADOWKIT_SKIP(why);
    return;
  }
  const ValidationReport r = validate(*mesh);
  expect_coherent(r);
  EXPECT_GE(r.boundary_loop_count, 1u);
  EXPECT_FALSE(r.valid_blocker);
  EXPECT_FALSE(r.outward.has_value());
  EXPECT_FALSE(is_closed_manifold(*mesh));
  EXPECT_NE(shadow_meaning(r).find("boundary loop"), std::string::npos);
}

TEST(ValidateCorpus, EveryMeshFileValidatesWithoutCrash) {
  const std::optional<fs::path> dir = corpus_dir();
  if (!dir) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  const std::vector<std::string> kMeshExtensions = {".obj", ".ply",  ".off",
                                                    ".stl", ".gltf", ".glb"};
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(*dir)) {
    if (!entry.is_regular_file()) continue;
    if (std::find(kMeshExtensions.begin(), kMeshExtensions.end(), extension_of(entry.path())) !=
        kMeshExtensions.end()) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  size_t loaded = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    Result<Scene> scene = load(file);
    if (!scene.ok()) {
      EXPECT_FALSE(scene.error().message.empty());
      continue;
    }
    ++loaded;
    for (const Mesh& mesh : scene->meshes) {
      SCOPED_TRACE(mesh.name);
      // The self-intersection test is the only super-linear part; keep the sweep fast in
      // the sanitizer build by running it on the smaller meshes only.
      const bool check_intersections = mesh.face_count() <= 100000;
      const ValidationReport r = validate(mesh, {.self_intersections = check_intersections});
      expect_coherent(r);
      const ValidationReport raw = validate(mesh, {.weld = false, .self_intersections = false});
      expect_coherent(raw);
      EXPECT_EQ(raw.merged_vertex_count, 0u);
      // Welding can only join edges: it never adds boundary.
      EXPECT_LE(r.boundary_edge_count, raw.boundary_edge_count);
    }
  }
  if (loaded == 0) SHADOWKIT_SKIP("no corpus file loaded (readers not available?)");
}

}  // namespace
}  // namespace geom
