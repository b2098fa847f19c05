// SPDX-License-Identifier: GPL-3.0-or-later
// Adjacency, silhouettes, shadow volumes and k-d sub-objects on real corpus meshes with
// random lights. Meshes the validator does not call closed manifolds must be refused by the
// adjacency builder with an error; the rest go through the whole chain.
#include <filesystem>
#include <map>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "geom/adjacency.hpp"
#include "geom/io.hpp"
#include "geom/kd_split.hpp"
#include "geom/shadow_volume.hpp"
#include "geom/silhouette.hpp"
#include "geom/validate.hpp"
#include "geom/weld.hpp"
#include "prep_test_meshes.hpp"
#include "support/cli_runner.hpp"
#include "support/skip.hpp"

namespace {

namespace fs = std::filesystem;

using testing_support::corpus_dir;

std::vector<std::vector<uint32_t>> all_lists(const geom::VolumeGeometry& v) {
  return {v.side_indices, v.front_cap_indices, v.back_cap_indices};
}

// spot is a closed oriented manifold (the corpus README says so); the others are whatever
// the validator says they are.
const char* const kFiles[] = {
    "common3d/spot.obj",       "common3d/cow.obj",         "common3d/fandisk.obj",
    "common3d/rocker-arm.obj", "common3d/homer.obj",       "common3d/beetle.obj",
    "common3d/alligator.obj",  "common3d/cheburashka.obj", "common3d/woody.obj",
    "common3d/suzanne.obj",    "common3d/teapot.obj",      "trimesh/ballA.off",
    "common3d/horse.ply",      "common3d/beast.obj",       "common3d/stanford-bunny.obj",
};

TEST(PrepCorpus, SilhouettesAreLoopsAndVolumesClose) {
  const std::optional<fs::path> dir = corpus_dir();
  if (!dir) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  size_t blockers = 0;
  std::mt19937 rng(2024);
  for (const char* file : kFiles) {
    SCOPED_TRACE(file);
    const fs::path path = *dir / file;
    auto scene = geom::load(path);
    // Every listed file is a mesh the test must see: a missing or unreadable one fails.
    if (!scene.ok() || scene->meshes.empty()) {
      ADD_FAILURE() << (scene.ok() ? "no mesh" : scene.error().to_string());
      continue;
    }
    const geom::Mesh mesh = geom::weld(scene->meshes[0]).mesh;
    const geom::ValidationReport report = geom::validate(mesh, {.self_intersections = false});
    auto adj = geom::build_edge_adjacency(mesh);
    const bool edge_manifold_oriented = report.face_count > 0 && report.boundary_edge_count == 0 &&
                                        report.nonmanifold_edge_count == 0 &&
                                        report.orientation_consistent;
    if (std::string(file) == "common3d/spot.obj") {
      EXPECT_TRUE(adj.ok()) << adj.error().to_string();
    }
    if (!adj.ok()) {
      // Refused: the validator must agree that it is not a blocker, and the error names an edge.
      EXPECT_FALSE(report.valid_blocker) << adj.error().to_string();
      EXPECT_EQ(adj.error().code, geom::ErrorCode::kInvalidMesh);
      EXPECT_FALSE(adj.error().location.empty());
      continue;
    }
    if (report.degenerate_face_count == 0) {
      EXPECT_TRUE(edge_manifold_oriented);
    }
    ++blockers;
    const geom::Bounds b = geom::compute_bounds(mesh);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 6; ++trial) {
      glm::dvec3 dir3(u(rng), u(rng), u(rng));
      if (glm::length(dir3) < 1e-3) dir3 = {0, 1, 0};
      dir3 = glm::normalize(dir3);
      const glm::dvec4 light = trial % 2 == 0
                                   ? glm::dvec4(b.center() + 2.0 * b.diagonal() * dir3, 1.0)
                                   : glm::dvec4(dir3, 0.0);
      const auto s = geom::find_silhouette(mesh, *adj, light);
      std::map<uint32_t, int> degree, balance;
      for (const auto& e : s.edges) {
        ++degree[e.v0];
        ++degree[e.v1];
        ++balance[e.v0];
        --balance[e.v1];
      }
      for (const auto& [v, d] : degree) EXPECT_EQ(d % 2, 0) << "vertex " << v << " trial " << trial;
      for (const auto& [v, d] : balance) EXPECT_EQ(d, 0) << "vertex " << v << " trial " << trial;
      const auto v = geom::build_shadow_volume(mesh, *adj, s, light);
      EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u)
          << "trial " << trial;
    }
    // Sub-objects: each sub-object's own volume is closed too.
    const auto split = geom::kd_split(mesh, *adj, {.max_leaf_triangles = 2000});
    const glm::dvec4 light(b.center() + 3.0 * b.diagonal() * glm::dvec3(0.3, 0.9, 0.2), 1.0);
    const auto flags = geom::classify_faces(mesh, light);
    for (uint32_t so = 0; so < split.sub_objects.size(); ++so) {
      const auto s = geom::find_sub_object_silhouette(*adj, split, so, flags);
      const auto v = geom::build_shadow_volume(mesh, *adj, s, light);
      EXPECT_EQ(prep_test::unmatched_directed_edges(v.positions, all_lists(v)), 0u)
          << "sub-object " << so;
    }
  }
  if (blockers == 0) SHADOWKIT_SKIP("no corpus mesh loaded as a blocker (readers not available?)");
}

}  // namespace
