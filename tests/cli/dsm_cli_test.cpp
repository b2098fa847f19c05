// SPDX-License-Identifier: GPL-3.0-or-later
// `shadowkit scene foliage`, `render -m dsm|rt --visibility`, `compare --visibility` as a
// user runs them: the scene keeps its alpha through glTF, the visibility images compare with
// RMS and largest error, --viz visibility writes a picture, bad values are refused.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "shadow/context.hpp"
#include "support/cli_runner.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"

namespace {

using testing_support::CliResult;
using testing_support::run_cli;

class DsmCli : public testing_support::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    const geom::Result<shadow::Context> context = shadow::Context::create();
    if (!context) SHADOWKIT_SKIP("no headless GL context: " << context.error().to_string());
  }
};

TEST_F(DsmCli, FoliageVisibilityOfDsmComparesWithRt) {
  const std::string scene = path("foliage.gltf");
  ASSERT_EQ(run_cli({"scene", "foliage", "-o", scene}).exit_code, 0);
  const CliResult rt = run_cli({"render", scene, "-m", "rt", "--size", "160x120", "--visibility",
                                path("rt.png"), "--mask", path("rt_mask.png")});
  ASSERT_EQ(rt.exit_code, 0) << rt.err;
  const CliResult dsm =
      run_cli({"render", scene, "-m", "dsm", "--size", "160x120", "--dsm-size", "128",
               "--dsm-samples", "4", "--dsm-error", "0.02", "--visibility", path("dsm.png"),
               "--viz", "visibility", "-o", path("viz.png"), "--json"});
  ASSERT_EQ(dsm.exit_code, 0) << dsm.err;
  const nlohmann::json stats = nlohmann::json::parse(dsm.out);
  EXPECT_EQ(stats["dsm_size"].get<double>(), 128.0);
  EXPECT_EQ(stats["dsm_samples"].get<double>(), 16.0);
  EXPECT_GT(stats["dsm_vertices_mean"].get<double>(), 1.0);
  EXPECT_TRUE(std::filesystem::exists(path("viz.png")));

  const CliResult compared =
      run_cli({"compare", path("dsm.png"), path("rt.png"), "--visibility", "--json"});
  ASSERT_NE(compared.exit_code, 2) << compared.err;
  const nlohmann::json doc = nlohmann::json::parse(compared.out);
  EXPECT_GT(doc["visibility_rms"].get<double>(), 0.0);
  EXPECT_LT(doc["visibility_rms"].get<double>(), 0.1);
  EXPECT_LE(doc["visibility_rms"].get<double>(), doc["visibility_max_error"].get<double>());
  EXPECT_TRUE(doc.contains("differing"));  // the image comparison's keys stay
  const CliResult self = run_cli({"compare", path("rt.png"), path("rt.png"), "--visibility"});
  EXPECT_EQ(self.exit_code, 0) << self.err;
  EXPECT_NE(self.out.find("RMS error 0.0000, largest error 0.0000"), std::string::npos) << self.out;
}

TEST_F(DsmCli, BadDsmValuesAreRefused) {
  const std::string scene = path("foliage.gltf");
  ASSERT_EQ(run_cli({"scene", "foliage", "-o", scene}).exit_code, 0);
  for (const auto& [flag, value] :
       {std::pair{"--dsm-size", "8"}, {"--dsm-samples", "0"}, {"--dsm-error", "-1"}}) {
    const CliResult r = run_cli({"render", scene, "-m", "dsm", flag, value});
    EXPECT_EQ(r.exit_code, 2) << flag;
    EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
  }
}

}  // namespace
