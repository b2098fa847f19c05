// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to `shadowkit bench`: its options, its results, and what its two modes share
// (bench_view.cpp: every method on one view; bench_orbit.cpp: --orbit) for measuring and
// reporting. bench.cpp reads the options, sets up the renderer and runs one mode.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "bench_frames.hpp"
#include "method_flags.hpp"
#include "shadow/context.hpp"
#include "shadow/frame.hpp"
#include "shadow/renderer.hpp"
#include "shadow/stats.hpp"
#include "view_flags.hpp"

namespace tools::bench {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Timings = std::vector<std::pair<std::string, double>>;

struct BenchArgs {
  std::string scene;
  std::string methods = "sm,sv-zfail,hybrid";
  std::string shadow_maps = "256,512,1024";
  std::string size = "1024x768";
  ViewFlags view;
  int frames = 5;
  std::optional<int> orbit;  // --orbit N: N views along orbit_frame's path
  std::string out;
  bool json = false;
  shadow::MethodOptions method_options;  // what --pcf, --hybrid-*, ... set
  FrameLoopFlags frame_loop;
};

// One configuration: a method, and the shadow-map size for methods that read it. For asm,
// whose tiles have no one size, shadow_map names the memory of such a map: size x size
// 32-bit texels per light view, map_views views (six cube faces for a point light).
struct RunSpec {
  std::string method;
  std::optional<int> shadow_map;
  int map_views = 1;

  std::string label() const {
    return shadow_map ? method + "@" + std::to_string(*shadow_map) : method;
  }
};

struct RunResult {
  RunSpec spec;
  Timings gpu_ms;             // median per pass over the timed frames, in pass order
  double gpu_total_ms = 0.0;  // median of the frames' totals (not the sum of the medians)
  Timings cpu_ms;
  shadow::Stats stats;            // the last timed frame's counters
  uint64_t differing_pixels = 0;  // mask pixels that differ from rt's
  double differing_fraction = 0.0;
  double image_l2 = 0.0;  // RMS of the RGB difference from rt's image, 0..1
};

struct BenchResult {
  std::string scene;
  int width = 0, height = 0;
  std::string renderer;
  int frames = 0;
  std::vector<int> shadow_maps;
  int map_views = 1;  // light views per shadow map: 6 cube faces for a point light
  std::vector<RunResult> runs;
};

// The mode of one view: every method of --methods (per --shadow-map size where it reads one)
// against the rt reference. `frame` is the view, `out` the made output folder.
int run_view(const BenchArgs& args, const std::vector<std::string>& methods,
             const std::vector<int>& sizes, shadow::Context& context, shadow::Renderer& renderer,
             const shadow::Frame& frame, const fs::path& out);

// --orbit: camera and light along a path around `centre`, from the view `first`.
int run_orbit(const BenchArgs& args, shadow::Context& context, shadow::Renderer& renderer,
              const shadow::Frame& first, const glm::dvec3& centre, const fs::path& out);

// ---- Shared by the modes (bench_common.cpp) ----

// Prints "shadowkit bench: MESSAGE" to stderr; returns the exit code of bad input.
int fail(const std::string& message);

// Of an even count, the mean of the middle two; 0 for none.
double median(std::vector<double> values);

// The method flags of the command line, with the run's method and shadow-map size (for asm:
// its memory cap).
shadow::RenderOptions render_options(const RunSpec& spec, const shadow::MethodOptions& flags,
                                     bool count_fragments);

// The counter `key` of stats.extra, if the method reported it.
std::optional<double> extra(const shadow::Stats& stats, std::string_view key);

// The mask's differing pixels (and their fraction) and the image's RMS error against the rt
// reference's, into `run`.
geom::Status compare_with_reference(const shadow::RenderResult& frame,
                                    const shadow::RenderResult& reference, RunResult& run);

// What every bench.json starts with: the frame and how it was timed.
Json header_json(const BenchResult& bench);

std::string frames_text(int frames);                    // "1 frame", "5 frames"
std::string format(const char* pattern, double value);  // one number, printf-style
// The first column left-aligned, the others (numbers) right-aligned, two spaces apart.
void print_rows(const std::vector<std::vector<std::string>>& rows);
// The GL context's messages, to stderr.
void print_log(shadow::Context& context);
// "[3/8] label" on stderr, on a terminal only.
void print_progress(size_t index, size_t count, const std::string& label);

// Writes bench.json into `out` and has the plotting script draw `figures` beside it; then
// prints the JSON (--json) or the table and what was written, and, when the figures could
// not be drawn, one line on how to draw them.
int write_and_report(const std::string& json, const fs::path& out, bool print_json,
                     const std::vector<std::string>& figures,
                     const std::function<void()>& print_table);

}  // namespace tools::bench
