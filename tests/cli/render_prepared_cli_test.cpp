// SPDX-License-Identifier: GPL-3.0-or-later
// `shadowkit render` reads what `shadowkit prep` wrote: a prepared file renders the same
// mask as its source, and the verdicts (a repaired mesh included) come from the file.
#include <string>
#include <vector>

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

class RenderPreparedCli : public testing_support::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    const geom::Result<shadow::Context> context = shadow::Context::create();
    if (!context) SHADOWKIT_SKIP("no headless GL context: " << context.error().to_string());
  }

  // `render` with the view every run of a test shares; returns the stats JSON.
  nlohmann::json render(const std::string& scene, const std::string& method,
                        const std::string& mask) {
    const CliResult r = run_cli({"render", scene, "-m", method, "--size", "160x120", "--ground",
                                 "--light-pos", "2,4,3", "--camera-pos", "-2,2.5,3.5", "--look-at",
                                 "0.5,0,0.5", "--mask", mask, "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }

  static void expect_same_pixels(const std::string& a, const std::string& b) {
    const CliResult r = run_cli({"compare", a, b});
    EXPECT_EQ(r.out.rfind("0 of 19200 pixels differ", 0), 0u) << r.out << r.err;
  }
};

TEST_F(RenderPreparedCli, APreparedCorpusModelRendersTheMaskOfItsSource) {
  const std::optional<std::filesystem::path> corpus = testing_support::corpus_dir();
  if (!corpus) SHADOWKIT_SKIP("corpus not found (set SHADOWKIT_CORPUS)");
  const std::string source = (*corpus / "gltf" / "Duck" / "Duck.gltf").string();
  const std::string prepared = path("duck.glb");
  const CliResult prep = run_cli({"prep", source, "-o", prepared});
  ASSERT_EQ(prep.exit_code, 0) << prep.err;
  for (const char* method : {"sv-zfail", "rt"}) {
    SCOPED_TRACE(method);
    const nlohmann::json raw = render(source, method, path("raw.png"));
    const nlohmann::json from_prep = render(prepared, method, path("prepared.png"));
    expect_same_pixels(path("raw.png"), path("prepared.png"));
    EXPECT_GT(from_prep["counts"]["shadowed"].get<int>(), 100);
    ASSERT_TRUE(from_prep["casters"].is_array());
    EXPECT_EQ(from_prep["casters"], raw["casters"]);  // prep's verdicts are the renderer's
  }
}

TEST_F(RenderPreparedCli, WhatPrepRepairedRendersRepaired) {
  const std::string open = write("open.obj", testing_support::kOpenCubeObj);
  const std::string prepared = path("open.glb");
  const CliResult prep = run_cli({"prep", open, "--repair", "-o", prepared});
  ASSERT_EQ(prep.exit_code, 0) << prep.err;
  const nlohmann::json raw = render(open, "sv-zfail", path("raw.png"));
  const nlohmann::json repaired = render(prepared, "sv-zfail", path("repaired.png"));
  ASSERT_EQ(raw["casters"].size(), 2u);  // the mesh and the ground
  EXPECT_EQ(raw["casters"][0]["path"], "soup");
  EXPECT_EQ(repaired["casters"][0]["path"], "silhouette");
  EXPECT_EQ(repaired["casters"][1]["name"], "ground");
  EXPECT_GT(repaired["counts"]["shadowed"].get<int>(), 100);
}

}  // namespace
