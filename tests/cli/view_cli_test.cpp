// SPDX-License-Identifier: GPL-3.0-or-later
// The view flags of `shadowkit render` and `shadowkit bench` as a user sees them: --ground
// gives a lone object something to cast its shadow on, --camera-pos / --look-at and
// --light-* place the view, and bad values are one-line errors naming the flag (exit 2).
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "shadow/context.hpp"
#include "shadow/image.hpp"
#include "support/cli_runner.hpp"
#include "support/obj_texts.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"

namespace {

using testing_support::CliResult;
using testing_support::lines_of;
using testing_support::run_cli;

class ViewCli : public testing_support::TempDirTest {
 protected:
  // The unit cube [0, 1]^3 as an OBJ: no camera, no light, nothing under it.
  std::string cube() const { return write("cube.obj", testing_support::kCubeObj); }

  static void require_gl() {
    static const std::string why_no_gl = [] {
      geom::Result<shadow::Context> context = shadow::Context::create();
      return context ? std::string() : context.error().to_string();
    }();
    if (!why_no_gl.empty()) SHADOWKIT_SKIP("no headless GL context: " << why_no_gl);
  }

  // A run that must fail with bad usage: exit 2, one line on stderr, nothing on stdout.
  static std::string expect_usage_error(const std::vector<std::string>& args) {
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.signal, 0);
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    return r.err;
  }
};

// Mask pixels of each class, from the written PNG (0, 64, 128, 255).
struct MaskCounts {
  size_t background = 0, facing_away = 0, shadowed = 0, lit = 0;
};

MaskCounts count_mask(const std::string& file) {
  MaskCounts counts;
  geom::Result<shadow::Image> mask = shadow::read_png(file);
  EXPECT_TRUE(mask.ok()) << (mask ? "" : mask.error().to_string());
  if (!mask) return counts;
  for (uint8_t v : mask->pixels) {
    counts.background += v == 0;
    counts.facing_away += v == 64;
    counts.shadowed += v == 128;
    counts.lit += v == 255;
  }
  return counts;
}

// A sun from above, behind the camera's right shoulder, so the cube's shadow falls in view.
const std::vector<std::string> kView = {"--size",      "160x120",  "--light-kind", "directional",
                                        "--light-dir", "1,-2,0.5", "--camera-pos", "2,3,4",
                                        "--look-at",   "0.5,0,0.5"};

TEST_F(ViewCli, GroundReceivesTheShadowOfALoneObject) {
  require_gl();
  const std::string obj = cube();
  for (const char* method : {"sv-zfail", "rt"}) {
    SCOPED_TRACE(method);
    auto render = [&](bool ground, const std::string& mask) {
      std::vector<std::string> args = {"render", obj,        "--method", method,
                                       "--mask", path(mask), "--json"};
      args.insert(args.end(), kView.begin(), kView.end());
      if (ground) args.push_back("--ground");
      const CliResult r = run_cli(args);
      EXPECT_EQ(r.exit_code, 0) << r.err;
      return nlohmann::json::parse(r.out.empty() ? "{}" : r.out);
    };
    const nlohmann::json with = render(true, "ground.png");
    const nlohmann::json without = render(false, "bare.png");
    const MaskCounts ground = count_mask(path("ground.png"));
    const MaskCounts bare = count_mask(path("bare.png"));
    // A lone convex cube shadows nothing of itself: only the ground catches its shadow.
    EXPECT_EQ(bare.shadowed, 0u);
    EXPECT_GT(ground.shadowed, 100u);
    EXPECT_NE(ground.shadowed, bare.shadowed);
    EXPECT_LT(ground.background, bare.background);  // the floor fills the view around it
    EXPECT_EQ(with["counts"]["shadowed"].get<size_t>(), ground.shadowed);
    EXPECT_EQ(without["counts"]["shadowed"].get<size_t>(), bare.shadowed);
  }
}

// The camera flags move the view: the cube seen from the other side fills other pixels.
TEST_F(ViewCli, CameraFlagsMoveTheView) {
  require_gl();
  const std::string obj = cube();
  auto mask_of = [&](const std::vector<std::string>& view, const std::string& name) {
    std::vector<std::string> args = {"render", obj, "--size", "64x48", "--mask", path(name)};
    args.insert(args.end(), view.begin(), view.end());
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("sees no geometry"), std::string::npos) << r.err;
    geom::Result<shadow::Image> image = shadow::read_png(path(name));
    return image ? image->pixels : std::vector<uint8_t>{};
  };
  const auto framed = mask_of({}, "framed.png");
  const auto front = mask_of({"--camera-pos", "0.5,0.5,4"}, "front.png");
  const auto turned = mask_of({"--camera-pos", "0.5,0.5,4", "--look-at", "3,0.5,0.5"}, "t.png");
  EXPECT_NE(framed, front);
  EXPECT_NE(front, turned);
  // Looking straight down is a view too (+Y cannot be its up).
  EXPECT_EQ(run_cli({"render", obj, "--size", "32x24", "--camera-pos", "0.5,5,0.5", "--look-at",
                     "0.5,0,0.5"})
                .exit_code,
            0);
}

TEST_F(ViewCli, BadTriplesAreOneLineErrorsNamingTheFlag) {
  const std::string obj = cube();
  const char* bad[] = {"1,2",     "a,b,c", "nan,0,0", "1,2,3,",  "1,,2",    "inf,0,0", "1e999,0,0",
                       "1,2,3,4", "",      "1;2;3",   "0x1,2,3", "+-1,2,3", "1 2,3,4"};
  for (const char* command : {"render", "bench"}) {
    for (const char* flag : {"--camera-pos", "--look-at", "--light-pos", "--light-dir"}) {
      for (const char* text : bad) {
        SCOPED_TRACE(std::string(command) + " " + flag + " '" + text + "'");
        std::vector<std::string> args = {command, obj, flag, text};
        if (std::string(command) == "bench") args.insert(args.end(), {"--out", path("out")});
        const std::string err = expect_usage_error(args);
        EXPECT_NE(err.find(flag), std::string::npos) << err;
      }
    }
  }
  // Nothing was written: bench's output folder is made only after the flags are read.
  EXPECT_FALSE(std::filesystem::exists(path("out")));
  EXPECT_NE(expect_usage_error({"render", obj, "--light-dir", "0,-0,0"}).find("--light-dir"),
            std::string::npos);
  EXPECT_NE(expect_usage_error({"render", obj, "--light-kind", "area"}).find("--light-kind"),
            std::string::npos);
  // Spaces around the numbers and a leading '+' are fine.
  const CliResult spaced = run_cli(
      {"render", obj, "--size", "16x12", "--camera-pos", " 3, +2 ,4", "--look-at", "0,0,0"});
  EXPECT_NE(spaced.exit_code, 2) << spaced.err;
}

TEST_F(ViewCli, CombinationsALightHasNoUseForAreErrors) {
  const std::string obj = cube();
  auto error_of = [&](std::vector<std::string> flags) {
    std::vector<std::string> args = {"render", obj, "--size", "16x12"};
    args.insert(args.end(), flags.begin(), flags.end());
    return expect_usage_error(args);
  };
  // The framing light of an OBJ is a point light.
  EXPECT_NE(error_of({"--light-dir", "0,-1,0"}).find("(point) shines every way"),
            std::string::npos);
  EXPECT_NE(error_of({"--light-kind", "directional", "--light-pos", "1,5,1"})
                .find("a directional light has no position"),
            std::string::npos);
  EXPECT_NE(error_of({"--light-kind", "point", "--light-dir", "0,-1,0"}).find("shines every way"),
            std::string::npos);
  EXPECT_NE(error_of({"--camera-pos", "1,5,1", "--look-at", "1,5,1"}).find("no direction"),
            std::string::npos);
  EXPECT_NE(error_of({"--camera-pos", "1e39,0,0"}).find("beyond the float range"),
            std::string::npos);
}

TEST_F(ViewCli, HelpTeachesEveryFlag) {
  for (const char* command : {"render", "bench"}) {
    const CliResult r = run_cli({command, "--help"});
    EXPECT_EQ(r.exit_code, 0);
    for (const char* flag : {"--ground", "--camera-pos", "--look-at", "--light-pos", "--light-dir",
                             "--light-kind", "--camera ", "--light "}) {
      EXPECT_NE(r.out.find(flag), std::string::npos) << command << " " << flag;
    }
  }
  const CliResult render = run_cli({"render", "--help"});
  EXPECT_NE(render.out.find("--ground --light-kind directional --light-dir"), std::string::npos)
      << render.out;
}

}  // namespace
