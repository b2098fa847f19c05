// SPDX-License-Identifier: GPL-3.0-or-later
// `shadowkit render -m asm` as a user runs it: --asm-memory caps the tiles, the stats JSON
// reports them, and --viz tiles writes the tile picture.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "shadow/context.hpp"
#include "support/cli_runner.hpp"
#include "support/obj_texts.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"

namespace {

using testing_support::CliResult;
using testing_support::run_cli;

class AsmCli : public testing_support::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    const geom::Result<shadow::Context> context = shadow::Context::create();
    if (!context) SHADOWKIT_SKIP("no headless GL context: " << context.error().to_string());
  }
};

TEST_F(AsmCli, RenderReportsTheTilesWithinTheCap) {
  const std::string cube = write("cube.obj", testing_support::kCubeObj);
  const CliResult r = run_cli(
      {"render",          cube,        "-m",        "asm",         "--asm-memory", "4",
       "--size",          "160x120",   "--ground",  "--light-pos", "2,4,3",        "--camera-pos",
       "-2,2.5,3.5",      "--look-at", "0.5,0,0.5", "--viz",       "tiles",        "-o",
       path("tiles.png"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json stats = nlohmann::json::parse(r.out);
  for (const char* key : {"asm_tiles", "asm_tiles_level_0", "asm_levels", "asm_memory_mb",
                          "asm_memory_cap_mb", "asm_tiles_rendered", "asm_refine_ms"}) {
    EXPECT_TRUE(stats.contains(key)) << key << " missing in " << r.out;
  }
  EXPECT_EQ(stats["asm_memory_cap_mb"].get<double>(), 4.0);
  EXPECT_LE(stats["asm_memory_mb"].get<double>(), 4.0);
  EXPECT_EQ(stats["asm_tiles_level_0"].get<double>(), 6.0);  // a point light: six faces
  EXPECT_GT(stats["counts"]["shadowed"].get<int>(), 100);
  EXPECT_TRUE(std::filesystem::exists(path("tiles.png")));
}

TEST_F(AsmCli, ACapBelowOneTileIsABadValue) {
  const std::string cube = write("cube.obj", testing_support::kCubeObj);
  const CliResult r = run_cli({"render", cube, "-m", "asm", "--asm-memory", "0.1"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--asm-memory"), std::string::npos) << r.err;
}

}  // namespace
