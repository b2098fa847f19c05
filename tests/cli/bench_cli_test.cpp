// SPDX-License-Identifier: GPL-3.0-or-later
// `shadowkit bench` as a script sees it: the JSON interface, the files it writes, exit codes
// and one-line errors. One real benchmark run (tiny image, one frame) is shared by the cases
// that read its output.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "shadow/context.hpp"
#include "shadow/image.hpp"
#include "shadow/method.hpp"
#include "support/cli_runner.hpp"
#include "support/skip.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing_support::CliResult;
using testing_support::lines_of;
using testing_support::run_cli;

const testing_support::TempDir& dir() {
  static const testing_support::TempDir kDir("bench-cli");
  return kDir;
}

std::string path(const std::string& name) {
  return (dir().path() / name).string();
}

// The cubes scene, written once by the real CLI.
const std::string& scene() {
  static const std::string kScene = [] {
    const std::string file = path("cubes.gltf");
    const CliResult r = run_cli({"scene", "cubes", "-o", file});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return file;
  }();
  return kScene;
}

// sm at two sizes and sv-zfail, 96x72, one timed frame, --json, into out/.
const CliResult& bench_run() {
  static const CliResult kRun =
      run_cli({"bench", scene(), "--size", "96x72", "--frames", "1", "--methods", "sm,sv-zfail",
               "--shadow-map", "128,64", "--out", path("out"), "--json"});
  return kRun;
}

// bench's one line on stderr when no Python with matplotlib could draw the figures.
bool figures_not_drawn(const CliResult& r) {
  return r.err.find("figures not drawn") != std::string::npos;
}

// A figure as plot_bench.py draws it: a PNG of 900x540 pixels that is not blank.
void expect_figure(const fs::path& file) {
  SCOPED_TRACE(file.string());
  geom::Result<shadow::Image> image = shadow::read_png(file);
  ASSERT_TRUE(image.ok()) << image.error().to_string();
  EXPECT_EQ(image->width, 900);
  EXPECT_EQ(image->height, 540);
  const std::set<uint8_t> values(image->pixels.begin(), image->pixels.end());
  EXPECT_GT(values.size(), 3u) << "a blank image";
}

size_t files_in(const fs::path& folder) {
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++files;
  return files;
}

// Sets an environment variable for the CLI runs of one test, and restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// An executable shell script at `file` with `body` after its #! line.
std::string fake_interpreter(const std::string& file, const std::string& body) {
  testing_support::write_file(file, "#!/bin/sh\n" + body + "\n");
  fs::permissions(file, fs::perms::owner_all);
  return file;
}

class BenchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    static const std::string why_no_gl = [] {
      geom::Result<shadow::Context> context = shadow::Context::create();
      return context ? std::string() : context.error().to_string();
    }();
    if (!why_no_gl.empty()) SHADOWKIT_SKIP("no headless GL context: " << why_no_gl);
  }

  static json doc() {
    const CliResult& r = bench_run();
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out);
  }

  // A run that must fail: non-zero exit, exactly one line on stderr, nothing on stdout.
  static std::string expect_one_line_error(const std::vector<std::string>& args) {
    const CliResult r = run_cli(args);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.signal, 0);
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    return r.err;
  }
};

TEST_F(BenchCli, JsonHeaderDescribesTheFrame) {
  const json d = doc();
  EXPECT_EQ(d["scene"], scene());
  EXPECT_EQ(d["width"], 96);
  EXPECT_EQ(d["height"], 72);
  EXPECT_EQ(d["frames"], 1);
  EXPECT_FALSE(d["renderer"].get<std::string>().empty());
}

TEST_F(BenchCli, SmRunsOncePerShadowMapSizeAndRtIsNotARun) {
  const json runs = doc()["runs"];
  ASSERT_EQ(runs.size(), 3u) << runs.dump(1);
  // Sizes are sorted; sv-zfail does not read the shadow map, so it runs once with null.
  EXPECT_EQ(runs[0]["method"], "sm");
  EXPECT_EQ(runs[0]["shadow_map"], 64);
  EXPECT_EQ(runs[1]["method"], "sm");
  EXPECT_EQ(runs[1]["shadow_map"], 128);
  EXPECT_EQ(runs[2]["method"], "sv-zfail");
  EXPECT_TRUE(runs[2]["shadow_map"].is_null());
}

// asm runs once per --shadow-map size with the memory of that map (its six cube faces for the
// cubes' point light), for Figure 8's error against memory.
TEST_F(BenchCli, AsmRunsOncePerShadowMapSizeWithItsMemory) {
  const CliResult r = run_cli({"bench", scene(), "--size", "96x72", "--frames", "1", "--methods",
                               "asm", "--shadow-map", "64,128", "--out", path("asm"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = json::parse(r.out);
  ASSERT_EQ(d["runs"].size(), 2u) << d.dump(1);
  ASSERT_EQ(d["map_views"], 6);
  for (size_t i = 0; i < 2; ++i) {
    const json& run = d["runs"][i];
    const int size = i == 0 ? 64 : 128;
    EXPECT_EQ(run["method"], "asm");
    EXPECT_EQ(run["shadow_map"], size);
    ASSERT_TRUE(run["asm_texels"].is_number()) << run.dump();
    EXPECT_GT(run["asm_texels"].get<double>(), 0.0);
    EXPECT_LE(run["asm_texels"].get<double>(), 6.0 * size * size);
    EXPECT_LE(run["asm_memory_mb"].get<double>(), 6.0 * size * size * 4 / (1024.0 * 1024.0));
    EXPECT_EQ(d["methods"][i + 1]["shadow_map"], size) << d["methods"].dump(1);
  }
  EXPECT_TRUE(d["runs"][0]["sv_fragments"].is_number());
}

TEST_F(BenchCli, EveryRunHasTheInterfaceKeysWithSaneValues) {
  // Held by name: a range-for over doc()["runs"] would walk a temporary already destroyed.
  const json runs = doc()["runs"];
  for (const json& run : runs) {
    SCOPED_TRACE(run.dump());
    for (const char* key :
         {"method", "shadow_map", "gpu_ms", "cpu_ms", "sv_fragments", "overdraw", "stencil_updates",
          "fill_pixels", "silhouette_pixels", "silhouette_fraction", "zfail_overdraw",
          "differing_pixels", "differing_fraction", "image_l2"}) {
      EXPECT_TRUE(run.contains(key)) << key;
    }
    EXPECT_GT(run["gpu_ms"]["total"].get<double>(), 0.0);
    EXPECT_TRUE(run["gpu_ms"].contains("gbuffer"));
    const double fraction = run["differing_fraction"].get<double>();
    EXPECT_GE(fraction, 0.0);
    EXPECT_LE(fraction, 1.0);
    EXPECT_NEAR(fraction, run["differing_pixels"].get<double>() / (96.0 * 72.0), 1e-9);
    const double l2 = run["image_l2"].get<double>();
    EXPECT_GE(l2, 0.0);
    EXPECT_LE(l2, 1.0);
    // Neither sm nor sv-zfail reports the hybrid's extras: null, never a made-up 0.
    EXPECT_TRUE(run["silhouette_pixels"].is_null());
    EXPECT_TRUE(run["silhouette_fraction"].is_null());
    EXPECT_TRUE(run["zfail_overdraw"].is_null());
  }
}

TEST_F(BenchCli, VolumeCountersAreSetForSvZfailOnly) {
  const json runs = doc()["runs"];
  ASSERT_EQ(runs.size(), 3u);
  const json& zfail = runs[2];
  EXPECT_GT(zfail["overdraw"].get<double>(), 0.0);
  EXPECT_GT(zfail["sv_fragments"].get<double>(), 0.0);
  EXPECT_NEAR(zfail["overdraw"].get<double>(), zfail["sv_fragments"].get<double>() / (96 * 72),
              1e-9);
  EXPECT_GT(zfail["gpu_ms"]["stencil_volumes"].get<double>(), 0.0);
  EXPECT_EQ(runs[0]["sv_fragments"], 0);
  EXPECT_EQ(runs[0]["overdraw"].get<double>(), 0.0);
}

TEST_F(BenchCli, WritesTheSameJsonAndThePlots) {
  const json d = doc();
  const json file = json::parse(testing_support::read_file(path("out/bench.json")));
  EXPECT_EQ(file, d);
  // What the figures read besides the runs: the sizes asked for, sorted, and the light views
  // per map: six cube faces for the cubes' point light.
  EXPECT_EQ(d["shadow_maps"], json({64, 128}));
  EXPECT_EQ(d["map_views"], 6);
  if (figures_not_drawn(bench_run()))
    SHADOWKIT_SKIP("no Python with matplotlib: " << bench_run().err);
  for (const char* name : {"fig8_error.png", "fig11_overdraw.png", "fig12_passes.png"}) {
    expect_figure(path(std::string("out/") + name));
  }
  // Only the four outputs: the temporaries were renamed, none left behind.
  EXPECT_EQ(files_in(path("out")), 4u);
}

// The figures are optional: without matplotlib bench still succeeds and says how to draw them.
// `python3 -S` has no site packages, so the real script finds no matplotlib.
TEST_F(BenchCli, WithoutMatplotlibTheFiguresAreOneLineOnHowToDrawThem) {
  const ScopedEnv python("SHADOWKIT_PYTHON",
                         fake_interpreter(path("python-without-site"), "exec python3 -S \"$@\""));
  const CliResult r = run_cli({"bench", scene(), "--size", "32x24", "--frames", "1", "--methods",
                               "sv-zfail", "--out", path("nofigures")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(lines_of(r.err).size(), 1u) << r.err;
  for (const std::string& text :
       {std::string("figures not drawn"), std::string("python3-matplotlib"),
        std::string("plot_bench.py ") + path("nofigures/bench.json")}) {
    EXPECT_NE(r.err.find(text), std::string::npos) << text << " in " << r.err;
  }
  EXPECT_NE(r.out.find("wrote " + path("nofigures") + "/bench.json\n"), std::string::npos) << r.out;
  EXPECT_EQ(files_in(path("nofigures")), 1u);
}

// A script that fails is bench's failure, in one line that carries the script's last words.
TEST_F(BenchCli, AFailingPlotScriptIsAOneLineError) {
  const ScopedEnv python("SHADOWKIT_PYTHON", fake_interpreter(path("python-that-fails"),
                                                              "echo 'first' >&2\n"
                                                              "echo 'the last words' >&2\nexit 1"));
  const std::string err =
      expect_one_line_error({"bench", scene(), "--size", "32x24", "--frames", "1", "--methods",
                             "sv-zfail", "--out", path("failing"), "--json"});
  EXPECT_NE(err.find("the last words"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(path("failing/bench.json")));
}

TEST_F(BenchCli, TableListsRtWhenAsked) {
  const CliResult r = run_cli({"bench", scene(), "--size", "64x48", "--frames", "1", "--methods",
                               "sv-zpass,rt", "--out", path("table")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_GE(lines.size(), 4u) << r.out;
  EXPECT_EQ(lines[1].rfind("method", 0), 0u) << r.out;
  EXPECT_NE(lines[1].find("differ % vs rt"), std::string::npos);
  EXPECT_EQ(lines[2].rfind("sv-zpass ", 0), 0u) << r.out;
  EXPECT_EQ(lines[3].rfind("rt ", 0), 0u) << r.out;
  // rt against itself differs nowhere.
  EXPECT_NE(lines[3].find("0.000"), std::string::npos) << lines[3];
  EXPECT_EQ(lines_of(r.err).size(), figures_not_drawn(r) ? 1u : 0u)
      << "progress is for terminals only: " << r.err;
  EXPECT_TRUE(figures_not_drawn(r) || fs::exists(path("table/fig12_passes.png")));
}

TEST_F(BenchCli, UnknownMethodListsTheValidOnes) {
  const std::string err =
      expect_one_line_error({"bench", scene(), "--methods", "sm,teapot", "--out", path("unknown")});
  EXPECT_NE(err.find("teapot"), std::string::npos) << err;
  EXPECT_NE(err.find("sv-zfail"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(path("unknown")));
}

TEST_F(BenchCli, BadShadowMapSizesAreOneLineErrors) {
  for (const char* sizes : {"8", "64,abc", "512px", "99999", ","}) {
    SCOPED_TRACE(sizes);
    const std::string err =
        expect_one_line_error({"bench", scene(), "--shadow-map", sizes, "--out", path("badsize")});
    EXPECT_NE(err.find("--shadow-map"), std::string::npos) << err;
  }
}

TEST_F(BenchCli, UnwritableOutAndBadSceneAreOneLineErrors) {
  testing_support::write_file(path("plain_file"), "x");
  const std::string out =
      expect_one_line_error({"bench", scene(), "--size", "32x24", "--frames", "1", "--methods",
                             "sv-zfail", "--out", path("plain_file/sub")});
  EXPECT_NE(out.find("plain_file"), std::string::npos) << out;
  const std::string missing =
      expect_one_line_error({"bench", path("nothere.gltf"), "--out", path("missing")});
  EXPECT_NE(missing.find("nothere.gltf"), std::string::npos) << missing;
  expect_one_line_error({"bench", scene(), "--size", "big", "--out", path("size")});
}

// --orbit: Figures 7 and 9 of Lloyd et al. 2004 over three views of a moving camera and light.
TEST_F(BenchCli, OrbitTimesTheFiveMethodsPerFrameAndPlotsFigures7And9) {
  const CliResult r = run_cli({"bench", scene(), "--orbit", "3", "--size", "64x48", "--frames", "1",
                               "--out", path("orbit")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines_of(r.err).size(), figures_not_drawn(r) ? 1u : 0u)
      << "progress is for terminals only: " << r.err;
  EXPECT_NE(r.out.find("sv ms / sv-zfail"), std::string::npos) << r.out;
  const json orbit = json::parse(testing_support::read_file(path("orbit/bench.json")))["orbit"];
  EXPECT_EQ(orbit["frames"], 3);
  const json& runs = orbit["runs"];
  ASSERT_EQ(runs.size(), 5u) << orbit.dump(1);
  const std::vector<std::string> methods = {"sv-zpass", "sv-zfail", "cc-continuous", "cc-discrete",
                                            "cc-both"};
  for (size_t m = 0; m < methods.size(); ++m) {
    SCOPED_TRACE(methods[m]);
    EXPECT_EQ(runs[m]["method"], methods[m]);
    ASSERT_EQ(runs[m]["frames"].size(), 3u);
    for (const json& frame : runs[m]["frames"]) {
      for (const char* key : {"fill_pixels", "sv_ms", "total_ms", "cpu_ms"}) {
        EXPECT_TRUE(frame.contains(key)) << key;
      }
      if (methods[m] == "sv-zfail") {
        EXPECT_GT(frame["fill_pixels"].get<double>(), 0.0);
        EXPECT_GT(frame["sv_ms"].get<double>(), 0.0);
      }
    }
    EXPECT_TRUE(runs[m].contains("mean_fill_pixels"));
    EXPECT_TRUE(runs[m].contains("mean_sv_ms"));
  }
  ASSERT_EQ(orbit["slices"].size(), 6u);
  EXPECT_EQ(orbit["slices"][0]["slices"], 1);
  EXPECT_EQ(orbit["slices"][5]["slices"], 32);
  // asm refining the first view, one level a frame, until it converges or fills its cache:
  // its tiles grow and its error falls.
  const json& steps = orbit["asm_progressive"];
  ASSERT_GE(steps.size(), 3u) << orbit.dump(1);
  EXPECT_TRUE(steps.back()["converged"].get<bool>() || steps.back()["capped"].get<bool>() ||
              steps.size() == 16u);
  for (size_t i = 1; i < steps.size(); ++i) {
    EXPECT_GE(steps[i]["asm_tiles"].get<double>(), steps[i - 1]["asm_tiles"].get<double>());
    EXPECT_LE(steps[i]["asm_memory_mb"].get<double>(), 16.0);
  }
  EXPECT_LT(steps.back()["differing_fraction"].get<double>(),
            steps.front()["differing_fraction"].get<double>());
  EXPECT_NE(r.out.find("one level per frame"), std::string::npos) << r.out;
  for (const char* frames : {"0", "1"}) {
    SCOPED_TRACE(frames);
    const std::string err = expect_one_line_error(
        {"bench", scene(), "--orbit", frames, "--size", "32x24", "--out", path("badorbit")});
    EXPECT_NE(err.find("--orbit"), std::string::npos) << err;
  }
  if (figures_not_drawn(r)) SHADOWKIT_SKIP("no Python with matplotlib: " << r.err);
  for (const char* name :
       {"fig7_fill.png", "fig7_time.png", "fig9_slices.png", "asm_progressive.png"}) {
    expect_figure(path(std::string("orbit/") + name));
  }
}

// methods[]: whole frames of every configuration and of the frame without shadows, the
// fixed interface a script reads (name, frame_ms.median, frame_ms.p90). No speed is asserted.
void expect_frame_times(const json& method) {
  SCOPED_TRACE(method.dump());
  ASSERT_TRUE(method.contains("name"));
  const double median = method["frame_ms"]["median"].get<double>();
  const double p90 = method["frame_ms"]["p90"].get<double>();
  EXPECT_TRUE(std::isfinite(median) && std::isfinite(p90));
  EXPECT_GT(median, 0.0);
  EXPECT_LE(median, p90);
}

TEST_F(BenchCli, MethodsTimeWholeFramesOfEveryConfigurationAndOfNoShadows) {
  const json methods = doc()["methods"];
  ASSERT_EQ(methods.size(), 4u) << methods.dump(1);
  EXPECT_EQ(methods[0]["name"], "none");
  EXPECT_EQ(methods[1]["name"], "sm");
  EXPECT_EQ(methods[1]["shadow_map"], 64);
  EXPECT_EQ(methods[2]["shadow_map"], 128);
  EXPECT_EQ(methods[3]["name"], "sv-zfail");
  EXPECT_TRUE(methods[3]["shadow_map"].is_null());
  for (const json& method : methods) {
    expect_frame_times(method);
    EXPECT_EQ(method["frames"], 1);
    // Per-pass times and counters only when asked for.
    EXPECT_FALSE(method.contains("pass_ms"));
    EXPECT_FALSE(method.contains("stats"));
  }
}

// Every method, three frames each; --profile adds per-pass times, --stats today's counters.
TEST_F(BenchCli, ProfileAndStatsAddPassTimesAndCountersPerMethod) {
  std::string all;
  for (const shadow::MethodEntry& entry : shadow::methods()) {
    all += (all.empty() ? "" : ",") + std::string(entry.name);
  }
  const CliResult r =
      run_cli({"bench", scene(), "--size", "48x36", "--frames", "3", "--methods", all,
               "--shadow-map", "64", "--profile", "--stats", "--out", path("frames"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json methods = json::parse(r.out)["methods"];
  ASSERT_EQ(methods.size(), shadow::methods().size() + 1) << methods.dump(1);
  EXPECT_EQ(methods[0]["name"], "none");
  for (size_t i = 0; i < methods.size(); ++i) {
    const json& method = methods[i];
    SCOPED_TRACE(method["name"].get<std::string>());
    if (i > 0) {
      EXPECT_EQ(method["name"], shadow::methods()[i - 1].name);
    }
    expect_frame_times(method);
    EXPECT_EQ(method["frames"], 3);
    EXPECT_GT(method["pass_ms"]["gbuffer"].get<double>(), 0.0);
    EXPECT_GE(method["pass_ms"]["total"].get<double>(), method["pass_ms"]["gbuffer"].get<double>());
    const json& counts = method["stats"]["counts"];
    EXPECT_EQ(counts["background"].get<double>() + counts["facing_away"].get<double>() +
                  counts["shadowed"].get<double>() + counts["lit"].get<double>(),
              48.0 * 36.0);
  }
  const json& zfail = methods[3];
  ASSERT_EQ(zfail["name"], "sv-zfail");
  EXPECT_GT(zfail["pass_ms"]["stencil_volumes"].get<double>(), 0.0);
  EXPECT_GT(zfail["stats"]["sv_fragments"].get<double>(), 0.0);
}

TEST_F(BenchCli, TableEndsWithTheWholeFrames) {
  const CliResult r = run_cli({"bench", scene(), "--size", "32x24", "--frames", "2", "--methods",
                               "sv-zfail", "--out", path("frame-table")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_GE(lines.size(), 5u) << r.out;
  const size_t at = r.out.find("whole frames, wall clock");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nnone ", at), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nsv-zfail ", at), std::string::npos) << r.out;
}

TEST_F(BenchCli, HelpTeachesWithAnExample) {
  const CliResult r = run_cli({"bench", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* text :
       {"--methods", "--shadow-map", "--frames", "--profile", "--stats", "--out", "Example"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
  }
}

}  // namespace
