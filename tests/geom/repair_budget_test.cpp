// SPDX-License-Identifier: GPL-3.0-or-later
// geom::repair on the corpus meshes that once ran unbounded or lost their shape. Not
// labelled "parse": these repairs take seconds, too long for the sanitizer build.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>

#include "geom/io.hpp"
#include "geom/repair.hpp"
#include "geom/validate.hpp"
#include "support/cli_runner.hpp"
#include "support/skip.hpp"

namespace {

namespace fs = std::filesystem;

long step_count(const geom::RepairResult& r, const std::string& step) {
  for (const geom::RepairStep& s : r.steps) {
    if (s.step == step) return static_cast<long>(s.count);
  }
  return -1;
}

std::optional<geom::Mesh> load_first(const std::string& name) {
  const std::optional<fs::path> dir = testing_support::corpus_dir();
  if (!dir || !fs::exists(*dir / name)) return std::nullopt;
  geom::Result<geom::Scene> scene = geom::load(*dir / name);
  if (!scene.ok() || scene->meshes.empty()) return std::nullopt;
  return scene->meshes.front();
}

// cycloidal.ply has ~80k crossing face pairs: removal used to run for minutes. With a
// small budget it must stop, say so, and still return the (unchanged-shape) mesh.
TEST(RepairBudget, CycloidalStopsAtItsBudgetAndSaysSo) {
  const std::optional<geom::Mesh> mesh = load_first("trimesh/cycloidal.ply");
  if (!mesh) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  const geom::RepairResult r = geom::repair(*mesh, {.self_intersection_budget_s = 0.5});
  EXPECT_FALSE(r.valid_blocker);
  EXPECT_EQ(step_count(r, "remove_self_intersections_stopped"), 1);
  EXPECT_NE(r.reason.find("budget"), std::string::npos) << r.reason;
  EXPECT_LE(r.bounds_change, 0.01);
  EXPECT_GT(r.mesh.face_count(), 0u);
}

}  // namespace
