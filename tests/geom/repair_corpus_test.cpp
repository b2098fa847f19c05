// SPDX-License-Identifier: GPL-3.0-or-later
// geom::repair on broken real meshes from the shared corpus: the bunny must come out a valid
// blocker with its shape kept, and every broken mesh of the list is repaired without a crash,
// with the shape kept whenever the result is called valid. Prints the table of results.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "geom/io.hpp"
#include "geom/repair.hpp"
#include "geom/validate.hpp"
#include "support/cli_runner.hpp"
#include "support/skip.hpp"

namespace {

namespace fs = std::filesystem;

// Broken meshes a user would bring to repair (open, soups, non-manifold, multi-body, holes).
const char* const kBrokenMeshes[] = {
    "common3d/stanford-bunny.obj",   "common3d/teapot.obj",    "common3d/suzanne.obj",
    "common3d/nefertiti.obj",        "trimesh/soup.stl",       "trimesh/busted.STL",
    "trimesh/plate_holes.STL",       "trimesh/wallhole.obj",   "trimesh/tube.obj",
    "trimesh/multibody.stl",         "trimesh/shared.STL",     "trimesh/featuretype.STL",
    "trimesh/joined_tetrahedra.obj", "trimesh/not_convex.obj", "trimesh/two_objects.obj",
    "trimesh/fixed_top.ply",         "trimesh/rabbit.obj",     "trimesh/1002_tray_bottom.STL",
    "common3d/beetle-alt.obj",
};

fs::path corpus_or_skip() {
  const std::optional<fs::path> dir = testing_support::corpus_dir();
  return dir ? *dir : fs::path();
}

TEST(RepairCorpus, StanfordBunnyBecomesAValidBlockerWithItsShapeKept) {
  const fs::path dir = corpus_or_skip();
  if (dir.empty()) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  geom::Result<geom::Scene> scene = geom::load(dir / "common3d/stanford-bunny.obj");
  ASSERT_TRUE(scene.ok()) << scene.error().to_string();
  ASSERT_EQ(scene->meshes.size(), 1u);
  const geom::Mesh& bunny = scene->meshes[0];
  const geom::ValidationReport before = geom::validate(bunny);
  ASSERT_GT(before.boundary_loop_count, 0u);  // the holes in its base
  const geom::RepairResult r = geom::repair(bunny);
  EXPECT_TRUE(r.valid_blocker) << r.reason;
  EXPECT_TRUE(geom::validate(r.mesh).valid_blocker);
  EXPECT_LE(r.bounds_change, 0.01);
  size_t filled = 0;
  for (const geom::RepairStep& s : r.steps) {
    if (s.step == "fill_holes") filled = s.count;
  }
  EXPECT_EQ(filled, before.boundary_loop_count);
}

// Repairs the one mesh of `file`, expecting a valid blocker within 1% of its box; returns
// the count of repair step `step` (0 when unreported, or when loading failed).
size_t repair_expecting_valid(const fs::path& file, const std::string& step) {
  geom::Result<geom::Scene> scene = geom::load(file);
  EXPECT_TRUE(scene.ok()) << (scene.ok() ? "" : scene.error().to_string());
  if (!scene.ok() || scene->meshes.size() != 1) return 0;
  EXPECT_FALSE(geom::validate(scene->meshes[0]).valid_blocker);
  // A budget no loaded machine runs out of: what is tested is the outcome, not the speed.
  const geom::RepairResult r = geom::repair(scene->meshes[0], {.self_intersection_budget_s = 120});
  EXPECT_TRUE(r.valid_blocker) << r.reason;
  EXPECT_TRUE(geom::validate(r.mesh).valid_blocker);
  EXPECT_LE(r.bounds_change, 0.01);
  for (const geom::RepairStep& s : r.steps) {
    if (s.step == step) return s.count;
  }
  return 0;
}

// Self-intersection removal leaves lone triangles behind on these two (one on suzanne, two
// on beast): they must go as debris, not leave the result an open sheet.
TEST(RepairCorpus, DebrisOfSelfIntersectionRemovalIsDropped) {
  const fs::path dir = corpus_or_skip();
  if (dir.empty()) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  for (const char* name : {"common3d/suzanne.obj", "common3d/beast.obj"}) {
    SCOPED_TRACE(name);
    if (fs::exists(dir / name)) {
      EXPECT_GT(repair_expecting_valid(dir / name, "remove_debris"), 0u);
    }
  }
}

// Unconstrained self-intersection removal leaves 26 crossing pairs on trimesh's bunny.ply and
// cuts the cow's muzzle away (the box moves 5.7%); redone with the refills held near the
// surface (and, on the cow, autorefinement resolving what that leaves), both settle.
TEST(RepairCorpus, EnvelopedRemovalSettlesWhatFreeRemovalLeaves) {
  const fs::path dir = corpus_or_skip();
  if (dir.empty()) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  for (const char* name : {"trimesh/bunny.ply", "common3d/cow.obj"}) {
    SCOPED_TRACE(name);
    if (fs::exists(dir / name)) {
      EXPECT_EQ(repair_expecting_valid(dir / name, "remove_self_intersections_enveloped"), 1u);
    }
  }
}

TEST(RepairCorpus, BrokenMeshesAreRepairedWithoutCrashAndKeepTheirShape) {
  const fs::path dir = corpus_or_skip();
  if (dir.empty()) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  std::printf("%-32s %-7s %-7s %9s %8s  %s\n", "file", "before", "after", "bbox %", "time s",
              "reason");
  size_t meshes = 0, valid_before = 0, valid_after = 0;
  for (const char* name : kBrokenMeshes) {
    SCOPED_TRACE(name);
    geom::Result<geom::Scene> scene = geom::load(dir / name);
    ASSERT_TRUE(scene.ok()) << scene.error().to_string();
    for (const geom::Mesh& mesh : scene->meshes) {
      const auto start = std::chrono::steady_clock::now();
      const geom::RepairResult r = geom::repair(mesh);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const bool before = geom::validate(mesh).valid_blocker;
      ++meshes;
      valid_before += before ? 1 : 0;
      valid_after += r.valid_blocker ? 1 : 0;
      std::printf("%-32s %-7s %-7s %9.4f %8.2f  %s\n", name, before ? "valid" : "broken",
                  r.valid_blocker ? "valid" : "NOT", 100.0 * r.bounds_change, seconds,
                  r.reason.substr(0, 90).c_str());
      EXPECT_EQ(r.valid_blocker, r.report.valid_blocker && r.bounds_change <= 0.01);
      if (r.valid_blocker) {
        EXPECT_LE(r.bounds_change, 0.01);
        EXPECT_TRUE(r.reason.empty());
      } else {
        EXPECT_FALSE(r.reason.empty());
      }
    }
  }
  std::printf("%zu meshes: %zu valid before, %zu valid after repair\n", meshes, valid_before,
              valid_after);
  EXPECT_GE(valid_after, valid_before);
}

}  // namespace
