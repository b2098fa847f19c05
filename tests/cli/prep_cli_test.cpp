// SPDX-License-Identifier: GPL-3.0-or-later
// `shadowkit prep` and `shadowkit info` as a user and a script see them: the prepared file,
// the not-a-blocker warning, one-line errors with exit 2, and the JSON summaries.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_runner.hpp"
#include "support/obj_texts.hpp"
#include "support/temp_dir.hpp"

namespace {

using testing_support::CliResult;
using testing_support::run_cli;
namespace fs = std::filesystem;

// A closed unit cube, and the same cube with one triangle missing.
const char* kCube = testing_support::kCubeObj;
const char* kOpenCube = testing_support::kOpenCubeObj;

// Each test gets its own empty directory dir_, with path() and write().
using PrepCli = testing_support::TempDirTest;

TEST_F(PrepCli, PreparesABlockerAndInfoReadsItBack) {
  const std::string in = write("cube.obj", kCube);
  const std::string out = path("cube.prepared.glb");
  CliResult r = run_cli({"prep", in, "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("1 blocker"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(out));
  CliResult info = run_cli({"info", out});
  ASSERT_EQ(info.exit_code, 0) << info.out << info.err;
  EXPECT_NE(info.out.find("checksum"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("18 edges"), std::string::npos) << info.out;
  CliResult json = run_cli({"info", "--json", out});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json doc = nlohmann::json::parse(json.out);
  EXPECT_EQ(doc["version"], 3);  // geom::kPreparedVersion
  EXPECT_EQ(doc["checksum_ok"], true);
  ASSERT_EQ(doc["meshes"].size(), 1u);
  EXPECT_EQ(doc["meshes"][0]["blocker"], true);
  EXPECT_EQ(doc["meshes"][0]["edges"], 18);
  EXPECT_EQ(doc["meshes"][0]["triangles"], 12);
  EXPECT_GE(doc["hierarchy"]["depth"].get<int>(), 1);
}

TEST_F(PrepCli, ReceiverOnlyMeshIsNamedAndRepairFixesIt) {
  const std::string in = write("open.obj", kOpenCube);
  CliResult r = run_cli({"prep", in, "-o", path("open.glb"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("is not a valid blocker"), std::string::npos) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["receivers_only"], 1);
  ASSERT_EQ(doc["receiver_only_meshes"].size(), 1u);
  CliResult fixed = run_cli({"prep", "--repair", in, "-o", path("fixed.glb"), "--json"});
  ASSERT_EQ(fixed.exit_code, 0) << fixed.out << fixed.err;
  EXPECT_EQ(nlohmann::json::parse(fixed.out)["blockers"], 1) << fixed.out << fixed.err;
}

// prep X -o X used to replace the scene with its prepared self.
TEST_F(PrepCli, NeverWritesOverItsInput) {
  const std::string in = write("cube.obj", kCube);
  ASSERT_EQ(run_cli({"prep", in, "-o", path("cube.glb")}).exit_code, 0);
  const std::string before = testing_support::read_file(path("cube.glb"));
  const CliResult r = run_cli({"prep", path("cube.glb"), "-o", dir_.string() + "/./cube.glb"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("refusing to write -o over the input"), std::string::npos) << r.err;
  EXPECT_EQ(testing_support::read_file(path("cube.glb")), before);
}

TEST_F(PrepCli, BadInputIsOneLineAndExitTwo) {
  const std::string missing = path("missing.obj");
  CliResult r = run_cli({"prep", missing, "-o", path("x.glb")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(testing_support::lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("x.glb")));

  const std::string in = write("cube.obj", kCube);
  r = run_cli({"prep", in, "-o", path("x.gltf")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(testing_support::lines_of(r.err).size(), 1u) << r.err;

  // info on a file that is not a prepared scene, and on one edited after prep.
  const std::string garbage = write("garbage.glb", "this is not a glb file at all");
  r = run_cli({"info", garbage});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(testing_support::lines_of(r.err).size(), 1u) << r.err;
  const std::string out = path("cube.glb");
  ASSERT_EQ(run_cli({"prep", in, "-o", out}).exit_code, 0);
  std::string bytes = testing_support::read_file(out);
  bytes[bytes.size() - 5] ^= 0x21;
  testing_support::write_file(out, bytes);
  r = run_cli({"info", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("checksum"), std::string::npos) << r.err;
}

}  // namespace
