// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit bench: times several shadow methods on one frame of a scene, each method that
// reads the shadow-map size once per size, and measures every configuration's error against
// the ray-traced reference. Prints a table (or JSON) and writes bench.json plus the two plots
// of Chan & Durand 2004: Figure 11 (overdraw and silhouette pixels per shadow-map resolution)
// and Figure 12 (time per pass, stacked, per method). With --orbit N it instead moves camera and
// light along a path for N frames and plots Figures 7 and 9 of Lloyd et al. 2004 (fill and
// shadow-volume time per frame for sv-zpass, sv-zfail and the cc clampings; time per slices).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "bench_frames.hpp"
#include "cli_util.hpp"
#include "command.hpp"
#include "geom/io.hpp"
#include "geom/scene.hpp"
#include "method_flags.hpp"
#include "plot.hpp"
#include "report.hpp"
#include "shadow/context.hpp"
#include "shadow/frame.hpp"
#include "shadow/image.hpp"
#include "shadow/method.hpp"
#include "shadow/renderer.hpp"
#include "shadow/stats.hpp"
#include "view_flags.hpp"

namespace tools {
namespace {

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
  MethodFlags method_flags;
  FrameLoopFlags frame_loop;
};

// One configuration: a method, and the shadow-map size for methods that read it.
struct RunSpec {
  std::string method;
  std::optional<int> shadow_map;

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

int fail(const std::string& message) {
  std::fprintf(stderr, "shadowkit bench: %s\n", message.c_str());
  return kExitBadInput;
}

geom::Error usage(std::string message) {
  return geom::Error{.code = geom::ErrorCode::kUsage, .message = std::move(message)};
}

// Methods whose result depends on MethodOptions::shadow_map_size (the registry says).
bool uses_shadow_map(std::string_view method) {
  const shadow::MethodEntry* entry = shadow::find_method(method);
  return entry != nullptr && entry->reads_shadow_map;
}

// ---- Options ----

geom::Result<std::vector<std::string>> parse_methods(const std::string& text) {
  std::vector<std::string> names;
  for (const std::string& name : split_list(text)) {
    if (shadow::find_method(name) == nullptr) {
      return usage("--methods: unknown method '" + name + "' (methods: " + shadow::method_names() +
                   ")");
    }
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  if (names.empty()) return usage("--methods: expected a list such as sm,sv-zfail");
  return names;
}

// Sorted and without repeats: the sizes are the x axis of Figure 11.
geom::Result<std::vector<int>> parse_shadow_maps(const std::string& text) {
  std::vector<int> sizes;
  for (const std::string& item : split_list(text)) {
    const std::optional<int> size = parse_int(item);
    if (!size || *size < 16 || *size > 16384) {
      return usage("--shadow-map: expected sizes from 16 to 16384 texels, got '" + item + "'");
    }
    sizes.push_back(*size);
  }
  if (sizes.empty()) return usage("--shadow-map: expected a list such as 256,512,1024");
  std::sort(sizes.begin(), sizes.end());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  return sizes;
}

std::vector<RunSpec> plan_runs(const std::vector<std::string>& methods,
                               const std::vector<int>& sizes) {
  std::vector<RunSpec> runs;
  for (const std::string& method : methods) {
    if (!uses_shadow_map(method)) {
      runs.push_back({method, std::nullopt});
      continue;
    }
    for (int size : sizes) runs.push_back({method, size});
  }
  return runs;
}

// ---- Measuring ----

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  if (values.size() % 2 == 1) return values[mid];
  const double upper = values[mid];
  return (upper + *std::max_element(values.begin(), values.begin() + mid)) / 2.0;
}

// Median per pass name over the frames, in the order the passes first appear.
Timings median_passes(const std::vector<shadow::Stats>& frames, Timings shadow::Stats::*member) {
  std::vector<std::pair<std::string, std::vector<double>>> samples;
  for (const shadow::Stats& frame : frames) {
    for (const auto& pass : frame.*member) {
      // A structured binding here would be captured below, which clang 14 cannot do.
      const std::string& name = pass.first;
      auto it = std::find_if(samples.begin(), samples.end(),
                             [&](const auto& entry) { return entry.first == name; });
      if (it == samples.end()) it = samples.insert(samples.end(), {name, {}});
      it->second.push_back(pass.second);
    }
  }
  Timings medians;
  for (auto& [name, values] : samples) medians.emplace_back(name, median(std::move(values)));
  return medians;
}

shadow::RenderOptions render_options(const RunSpec& spec, const MethodFlags& flags,
                                     bool count_fragments) {
  shadow::RenderOptions options;
  options.method = spec.method;
  apply_method_flags(flags, options.method_options);
  if (spec.shadow_map) options.method_options.shadow_map_size = *spec.shadow_map;
  options.method_options.count_fragments = count_fragments;
  return options;
}

// RMS over the RGB samples of two same-sized images, in 0..1.
double image_l2(const shadow::Image& a, const shadow::Image& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels)
    return std::numeric_limits<double>::quiet_NaN();
  const int colour_channels = std::min(a.channels, 3);
  double sum = 0.0;
  size_t count = 0;
  for (size_t i = 0; i < a.pixels.size(); i += a.channels) {
    for (int c = 0; c < colour_channels; ++c) {
      const double d = (a.pixels[i + c] - b.pixels[i + c]) / 255.0;
      sum += d * d;
      ++count;
    }
  }
  return count ? std::sqrt(sum / count) : 0.0;
}

geom::Status compare_with_reference(const shadow::RenderResult& frame,
                                    const shadow::RenderResult& reference, RunResult& run) {
  geom::Result<shadow::Comparison> masks =
      shadow::compare(shadow::to_image(frame.mask), shadow::to_image(reference.mask));
  if (!masks) return masks.error();
  run.differing_pixels = masks->differing_count;
  run.differing_fraction =
      masks->pixel_count ? static_cast<double>(masks->differing_count) / masks->pixel_count : 0.0;
  run.image_l2 = image_l2(frame.image, reference.image);
  return {};
}

// One untimed warm-up frame (llvmpipe compiles shaders at their first draw), then `frames`
// timed ones. Only the last frame runs the (untimed) counting passes: its counters are the
// ones reported, and they do not change between frames of one view.
geom::Result<RunResult> measure(shadow::Renderer& renderer, const shadow::Frame& frame,
                                const RunSpec& spec, const MethodFlags& flags, int frames,
                                const shadow::RenderResult& reference) {
  geom::Result<shadow::RenderResult> warmup =
      renderer.render(frame, render_options(spec, flags, false));
  if (!warmup) return warmup.error();
  std::vector<shadow::Stats> timed;
  std::optional<shadow::RenderResult> last;
  for (int i = 0; i < frames; ++i) {
    geom::Result<shadow::RenderResult> result =
        renderer.render(frame, render_options(spec, flags, i + 1 == frames));
    if (!result) return result.error();
    timed.push_back(result->stats);
    if (i + 1 == frames) last = std::move(result.value());
  }
  RunResult run{.spec = spec, .stats = last->stats};
  run.gpu_ms = median_passes(timed, &shadow::Stats::gpu_ms);
  run.cpu_ms = median_passes(timed, &shadow::Stats::cpu_ms);
  std::vector<double> totals;
  for (const shadow::Stats& stats : timed) totals.push_back(stats.gpu_total_ms());
  run.gpu_total_ms = median(std::move(totals));
  geom::Status compared = compare_with_reference(*last, reference, run);
  if (!compared) return compared.error();
  return run;
}

// ---- Reporting ----

std::optional<double> extra(const shadow::Stats& stats, std::string_view key) {
  for (const auto& [name, value] : stats.extra) {
    if (name == key) return value;
  }
  return std::nullopt;
}

Json number_or_null(std::optional<double> value) {
  return value && std::isfinite(*value) ? Json(*value) : Json(nullptr);
}

Json timings_json(const Timings& timings, std::optional<double> total) {
  Json j = Json::object();
  for (const auto& [name, ms] : timings) j[name] = ms;
  if (total) j["total"] = *total;
  return j;
}

Json run_json(const RunResult& run) {
  const shadow::Stats& s = run.stats;
  Json j;
  j["method"] = run.spec.method;
  j["shadow_map"] = run.spec.shadow_map ? Json(*run.spec.shadow_map) : Json(nullptr);
  j["gpu_ms"] = timings_json(run.gpu_ms, run.gpu_total_ms);
  j["cpu_ms"] = timings_json(run.cpu_ms, std::nullopt);
  j["sv_fragments"] = s.sv_fragments;
  j["overdraw"] = s.overdraw();
  j["stencil_updates"] = s.stencil_updates;
  j["fill_pixels"] = s.fill_pixels;
  j["silhouette_pixels"] = number_or_null(extra(s, "silhouette_pixels"));
  j["silhouette_fraction"] = number_or_null(extra(s, "silhouette_fraction"));
  j["zfail_overdraw"] = number_or_null(extra(s, "zfail_overdraw"));
  j["differing_pixels"] = run.differing_pixels;
  j["differing_fraction"] = run.differing_fraction;
  j["image_l2"] = number_or_null(run.image_l2);
  return j;
}

Json bench_json(const BenchResult& bench) {
  Json j;
  j["scene"] = bench.scene;
  j["width"] = bench.width;
  j["height"] = bench.height;
  j["renderer"] = bench.renderer;
  j["frames"] = bench.frames;
  j["runs"] = Json::array();
  for (const RunResult& run : bench.runs) j["runs"].push_back(run_json(run));
  return j;
}

std::string frames_text(int frames) {
  return std::to_string(frames) + (frames == 1 ? " frame" : " frames");
}

// Every GPU pass name over all runs, in the order they first appear.
std::vector<std::string> pass_names(const BenchResult& bench) {
  std::vector<std::string> names;
  for (const RunResult& run : bench.runs) {
    for (const auto& [name, ms] : run.gpu_ms) {
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }
  return names;
}

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

std::optional<double> pass_ms(const RunResult& run, const std::string& pass) {
  for (const auto& [name, ms] : run.gpu_ms) {
    if (name == pass) return ms;
  }
  return std::nullopt;
}

std::vector<std::string> table_row(const RunResult& run, const std::vector<std::string>& passes) {
  std::vector<std::string> row = {run.spec.method,
                                  run.spec.shadow_map ? std::to_string(*run.spec.shadow_map) : "-",
                                  format("%.2f", run.gpu_total_ms)};
  for (const std::string& pass : passes) {
    const std::optional<double> ms = pass_ms(run, pass);
    row.push_back(ms ? format("%.2f", *ms) : "-");
  }
  const std::optional<double> silhouette = extra(run.stats, "silhouette_fraction");
  row.push_back(run.stats.sv_fragments > 0 ? format("%.2f", run.stats.overdraw()) : "-");
  row.push_back(silhouette ? format("%.2f", 100.0 * *silhouette) : "-");
  row.push_back(format("%.3f", 100.0 * run.differing_fraction));
  return row;
}

// The first column left-aligned, the others (numbers) right-aligned, two spaces apart.
void print_rows(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> widths;
  for (const auto& row : rows) {
    widths.resize(std::max(widths.size(), row.size()), 0);
    for (size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  for (const auto& row : rows) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) {
      const std::string pad(widths[c] - row[c].size(), ' ');
      line += c == 0 ? row[c] + pad : "  " + pad + row[c];
    }
    std::printf("%s\n", line.c_str());
  }
}

void print_table(const BenchResult& bench) {
  const std::vector<std::string> passes = pass_names(bench);
  std::vector<std::string> header = {"method", "shadow map", "total ms"};
  for (const std::string& pass : passes) header.push_back(pass + " ms");
  for (const char* column : {"overdraw", "silhouette %", "differ % vs rt"})
    header.push_back(column);
  std::vector<std::vector<std::string>> rows = {header};
  for (const RunResult& run : bench.runs) rows.push_back(table_row(run, passes));
  std::printf("%s  %dx%d  %s  median of %s, GPU ms\n", bench.scene.c_str(), bench.width,
              bench.height, bench.renderer.c_str(), frames_text(bench.frames).c_str());
  print_rows(rows);
}

// ---- Figures ----

std::vector<const RunResult*> runs_of(const BenchResult& bench, std::string_view method) {
  std::vector<const RunResult*> runs;
  for (const RunResult& run : bench.runs) {
    if (run.spec.method == method) runs.push_back(&run);
  }
  return runs;
}

// sv-zfail's overdraw does not depend on the shadow map: a flat line over the sizes, from
// its own run, else from what hybrid reports plain z-fail would have cost.
std::optional<plot::Series> zfail_series(const BenchResult& bench,
                                         const std::vector<const RunResult*>& hybrid) {
  plot::Series series{.name = "sv-zfail overdraw", .dashed = true};
  if (const auto zfail = runs_of(bench, "sv-zfail"); !zfail.empty()) {
    series.points.emplace_back(bench.shadow_maps.front(), zfail.front()->stats.overdraw());
    if (bench.shadow_maps.size() > 1) {
      series.points.emplace_back(bench.shadow_maps.back(), zfail.front()->stats.overdraw());
    }
    return series;
  }
  for (const RunResult* run : hybrid) {
    if (const auto overdraw = extra(run->stats, "zfail_overdraw")) {
      series.points.emplace_back(*run->spec.shadow_map, *overdraw);
    }
  }
  if (series.points.empty()) return std::nullopt;
  return series;
}

plot::LineChart overdraw_chart(const BenchResult& bench) {
  plot::LineChart chart{.title = "Fig. 11: overdraw per shadow-map resolution",
                        .x = {.label = "shadow-map resolution (texels per side)", .log2 = true},
                        .y = {.label = "overdraw (fragments / pixel)"}};
  const std::vector<const RunResult*> hybrid = runs_of(bench, "hybrid");
  plot::Series hybrid_overdraw{.name = "hybrid overdraw"};
  plot::Series silhouette{.name = "silhouette pixels %", .right_axis = true};
  for (const RunResult* run : hybrid) {
    const double size = *run->spec.shadow_map;
    hybrid_overdraw.points.emplace_back(size, run->stats.overdraw());
    if (const auto fraction = extra(run->stats, "silhouette_fraction")) {
      silhouette.points.emplace_back(size, 100.0 * *fraction);
    }
  }
  // Fixed colours per meaning, so figures of different runs read alike.
  if (!hybrid.empty()) {
    hybrid_overdraw.color = plot::palette_color(0);
    chart.series.push_back(std::move(hybrid_overdraw));
  }
  const std::optional<plot::Series> zfail = zfail_series(bench, hybrid);
  if (zfail) {
    chart.series.push_back(*zfail);
    chart.series.back().color = plot::palette_color(1);
  }
  if (!silhouette.points.empty()) {
    silhouette.color = plot::palette_color(2);
    chart.series.push_back(std::move(silhouette));
    chart.y_right = plot::Axis{.label = "silhouette pixels (% of image)"};
  }
  if (hybrid.empty()) {
    chart.title += zfail ? " (no hybrid run: sv-zfail only)" : " (no hybrid or sv-zfail run)";
  }
  return chart;
}

// Fig. 8 of the irregular z-buffer paper: error against the rt reference per number of light
// samples: a map's texels (times its views) for sm and the hybrids, the eye's visible points
// for izb. Differing mask pixels on the left axis, the RMS image error (dashed) on the right.
plot::LineChart error_chart(const BenchResult& bench) {
  plot::LineChart chart{.title = "Fig. 8: error against rt per shadow-map samples",
                        .x = {.label = "shadow-map samples", .log2 = true},
                        .y = {.label = "differing pixels (%)"},
                        .y_right = plot::Axis{.label = "RMS image error"}};
  int colour = 0;
  for (const char* method : {"sm", "hybrid", "cc-hybrid", "izb"}) {
    plot::Series differing{.name = std::string(method) + " differing"};
    plot::Series l2{.name = std::string(method) + " RMS", .right_axis = true, .dashed = true};
    for (const RunResult* run : runs_of(bench, method)) {
      std::optional<double> samples;
      if (run->spec.shadow_map) {
        const double side = *run->spec.shadow_map;
        samples = side * side * bench.map_views;
      } else {
        samples = extra(run->stats, "izb_samples");
      }
      if (!samples || *samples <= 0.0) continue;
      differing.points.emplace_back(*samples, 100.0 * run->differing_fraction);
      l2.points.emplace_back(*samples, run->image_l2);
    }
    if (differing.points.empty()) continue;
    differing.color = l2.color = plot::palette_color(colour++);
    chart.series.push_back(std::move(differing));
    chart.series.push_back(std::move(l2));
  }
  if (chart.series.empty()) chart.title += " (no sm, hybrid or izb run)";
  return chart;
}

plot::StackedBarChart passes_chart(const BenchResult& bench) {
  plot::StackedBarChart chart{
      .title = "Fig. 12: GPU time per pass, median of " + frames_text(bench.frames) + ", " +
               std::to_string(bench.width) + "x" + std::to_string(bench.height),
      .y_label = "GPU ms"};
  for (const RunResult& run : bench.runs) {
    chart.bars.push_back(
        {.label = run.spec.label(), .segments = run.gpu_ms, .total = run.gpu_total_ms});
  }
  return chart;
}

// ---- The command ----

geom::Status write_json(const std::string& json, const fs::path& dir) {
  std::string why;
  const fs::path json_path = dir / "bench.json";
  if (!write_text(json_path.string(), json + "\n", why)) {
    return geom::Error{.code = geom::ErrorCode::kIo, .message = json_path.string() + ": " + why};
  }
  return {};
}

geom::Status write_outputs(const BenchResult& bench, const std::string& json, const fs::path& dir) {
  if (geom::Status written = write_json(json, dir); !written) return written;
  geom::Status written =
      shadow::write_png(plot::draw(overdraw_chart(bench)), dir / "fig11_overdraw.png");
  if (!written) return written;
  written = shadow::write_png(plot::draw(error_chart(bench)), dir / "fig8_error.png");
  if (!written) return written;
  return shadow::write_png(plot::draw(passes_chart(bench)), dir / "fig12_passes.png");
}

// Made before any rendering, so a bad --out fails in a moment, not after the benchmark.
geom::Status make_out_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    return geom::Error{.code = geom::ErrorCode::kIo,
                       .message = "--out " + dir.string() + ": cannot create the directory" +
                                  (ec ? " (" + ec.message() + ")" : "")};
  }
  return {};
}

void print_warnings(const std::string& scene, const std::vector<std::string>& warnings) {
  for (const std::string& warning : warnings) {
    std::fprintf(stderr, "shadowkit bench: %s: warning: %s\n", scene.c_str(), warning.c_str());
  }
}

void print_log(shadow::Context& context) {
  for (const std::string& line : context.take_log()) {
    std::fprintf(stderr, "shadowkit bench: %s\n", line.c_str());
  }
}

void print_progress(size_t index, size_t count, const std::string& label) {
  if (progress_enabled()) {
    std::fprintf(stderr, "shadowkit bench: [%zu/%zu] %s\n", index + 1, count, label.c_str());
  }
}

// ---- Orbit: Figures 7 and 9 of Lloyd et al. 2004 ----

// The path of --orbit: view `i` of `count` turns the camera about the vertical (+Y) axis
// through `centre` by 360 degrees * i / count (its whole world_from_camera, so the look
// direction turns with the position), and the light (position and direction) by a quarter of
// that, 90 degrees * i / count. Successive views differ a little: temporal coherence matters.
shadow::Frame orbit_frame(const shadow::Frame& first, const glm::dvec3& centre, int i, int count) {
  const auto about_vertical = [&](double degrees) {
    const glm::dmat4 rotation =
        glm::rotate(glm::dmat4(1.0), glm::radians(degrees), glm::dvec3(0.0, 1.0, 0.0));
    return glm::translate(glm::dmat4(1.0), centre) * rotation *
           glm::translate(glm::dmat4(1.0), -centre);
  };
  shadow::Frame frame = first;
  frame.camera.world_from_camera =
      about_vertical(360.0 * i / count) * first.camera.world_from_camera;
  const glm::dmat4 light = about_vertical(90.0 * i / count);
  frame.light.position = glm::dvec3(light * glm::dvec4(first.light.position, 1.0));
  frame.light.direction =
      glm::normalize(glm::dvec3(light * glm::dvec4(first.light.direction, 0.0)));
  return frame;
}

struct OrbitMethod {
  std::string label;
  std::string method;
  std::optional<shadow::CcClamping> clamping;  // for cc
};

const std::vector<OrbitMethod>& orbit_methods() {
  static const std::vector<OrbitMethod> kMethods = {
      {"sv-zpass", "sv-zpass", std::nullopt},
      {"sv-zfail", "sv-zfail", std::nullopt},
      {"cc-continuous", "cc", shadow::CcClamping::kContinuous},
      {"cc-discrete", "cc", shadow::CcClamping::kDiscrete},
      {"cc-both", "cc", shadow::CcClamping::kBoth}};
  return kMethods;
}

struct OrbitSample {
  uint64_t fill_pixels = 0;
  double sv_ms = 0.0;  // the shadow-volume passes' GPU ms
  double total_ms = 0.0;
  double cpu_ms = 0.0;
};

struct OrbitRun {
  std::string label;
  std::vector<OrbitSample> frames;
  double mean_fill_pixels = 0.0;
  double mean_sv_ms = 0.0;
};

struct SliceRun {
  int slices = 0;
  double sv_ms = 0.0;  // stencil_volumes + cc_slice_queries, median over --frames
  double total_ms = 0.0;
};

struct OrbitResult {
  std::vector<OrbitRun> runs;
  std::vector<SliceRun> slices;
};

double sum_of(const Timings& timings, std::initializer_list<std::string_view> names) {
  double sum = 0.0;
  for (const auto& [name, ms] : timings) {
    if (names.size() == 0 || std::find(names.begin(), names.end(), name) != names.end()) sum += ms;
  }
  return sum;
}

shadow::RenderOptions orbit_options(const OrbitMethod& method, const MethodFlags& flags,
                                    bool count_fragments) {
  shadow::RenderOptions options =
      render_options({method.method, std::nullopt}, flags, count_fragments);
  if (method.clamping) options.method_options.cc_clamping = *method.clamping;
  return options;
}

// One view of one method on its renderer's method object: `frames` timed renders (the first
// moves it there, the last counts the fill). GPU times are the median of the frames (one
// frame of llvmpipe swings by up to 1.5x), the CPU time is the first frame's (the one that
// moved, where temporal coherence is measured), the fill the last's (it does not change
// between frames of one view).
geom::Result<OrbitSample> measure_view(shadow::Renderer& renderer, const shadow::Frame& view,
                                       const OrbitMethod& method, const MethodFlags& flags,
                                       int frames) {
  std::vector<double> sv, total;
  OrbitSample sample;
  for (int i = 0; i < frames; ++i) {
    geom::Result<shadow::RenderResult> result =
        renderer.render(view, orbit_options(method, flags, i + 1 == frames));
    if (!result) return result.error();
    const shadow::Stats& s = result->stats;
    sv.push_back(sum_of(s.gpu_ms, {"stencil_volumes"}));
    total.push_back(s.gpu_total_ms());
    if (i == 0) sample.cpu_ms = sum_of(s.cpu_ms, {});
    sample.fill_pixels = s.fill_pixels;
  }
  sample.sv_ms = median(std::move(sv));
  sample.total_ms = median(std::move(total));
  return sample;
}

// `error` with the method's label in front of its message.
geom::Error labelled(const std::string& label, geom::Error error) {
  error.message = label + ": " + error.message;
  return error;
}

// Every method along the path, on one renderer (which keeps one method object per
// configuration, so cc keeps its own sweep-and-prune state from view to view): one untimed
// warm-up each on the first view, then view by view every method in turn, so that a slow
// spell of the machine weighs on all methods of a view alike and the ratios stay fair.
geom::Result<std::vector<OrbitRun>> measure_orbit(shadow::Renderer& renderer,
                                                  const std::vector<shadow::Frame>& views,
                                                  std::span<const OrbitMethod> methods,
                                                  const MethodFlags& flags, int frames,
                                                  shadow::Context& context, size_t steps) {
  std::vector<OrbitRun> runs;
  for (const OrbitMethod& method : methods) {
    geom::Result<shadow::RenderResult> warmup =
        renderer.render(views.front(), orbit_options(method, flags, false));
    if (!warmup) return labelled(method.label, warmup.error());
    runs.push_back({.label = method.label});
  }
  for (size_t v = 0; v < views.size(); ++v) {
    print_progress(v, steps, "view " + std::to_string(v + 1) + ", every method");
    for (size_t m = 0; m < methods.size(); ++m) {
      geom::Result<OrbitSample> sample =
          measure_view(renderer, views[v], methods[m], flags, frames);
      print_log(context);
      if (!sample) return labelled(methods[m].label, sample.error());
      runs[m].frames.push_back(*sample);
      runs[m].mean_fill_pixels += static_cast<double>(sample->fill_pixels) / views.size();
      runs[m].mean_sv_ms += sample->sv_ms / views.size();
    }
  }
  return runs;
}

// Figure 9: cc with discrete clamping on the first view per number of slices, the median of
// `frames` timed frames after one warm-up.
geom::Result<SliceRun> measure_slices(shadow::Renderer& renderer, const shadow::Frame& view,
                                      int slices, const MethodFlags& flags, int frames) {
  MethodFlags sliced = flags;
  sliced.cc_slices = slices;
  const OrbitMethod method{"cc-discrete", "cc", shadow::CcClamping::kDiscrete};
  std::vector<double> sv, total;
  for (int i = 0; i <= frames; ++i) {
    geom::Result<shadow::RenderResult> result =
        renderer.render(view, orbit_options(method, sliced, false));
    if (!result) return result.error();
    if (i == 0) continue;  // the warm-up
    sv.push_back(sum_of(result->stats.gpu_ms, {"stencil_volumes", "cc_slice_queries"}));
    total.push_back(result->stats.gpu_total_ms());
  }
  return SliceRun{.slices = slices, .sv_ms = median(std::move(sv)), .total_ms = median(total)};
}

Json orbit_json(const OrbitResult& orbit, int frames) {
  Json j;
  j["frames"] = frames;
  j["runs"] = Json::array();
  for (const OrbitRun& run : orbit.runs) {
    Json r;
    r["method"] = run.label;
    r["frames"] = Json::array();
    for (const OrbitSample& f : run.frames) {
      r["frames"].push_back({{"fill_pixels", f.fill_pixels},
                             {"sv_ms", f.sv_ms},
                             {"total_ms", f.total_ms},
                             {"cpu_ms", f.cpu_ms}});
    }
    r["mean_fill_pixels"] = run.mean_fill_pixels;
    r["mean_sv_ms"] = run.mean_sv_ms;
    j["runs"].push_back(std::move(r));
  }
  j["slices"] = Json::array();
  for (const SliceRun& s : orbit.slices) {
    j["slices"].push_back({{"slices", s.slices}, {"sv_ms", s.sv_ms}, {"total_ms", s.total_ms}});
  }
  return j;
}

std::string ratio_text(double value, double reference) {
  return reference > 0.0 ? format("%.3f", value / reference) : "-";
}

// bench.frames: the timed frames per slice count; `views`: the orbit's frames.
void print_orbit_table(const BenchResult& bench, const OrbitResult& orbit, int views) {
  const auto zfail = std::find_if(orbit.runs.begin(), orbit.runs.end(),
                                  [](const OrbitRun& run) { return run.label == "sv-zfail"; });
  std::printf("%s  %dx%d  %s  orbit of %s, mean per view of the median of %s, GPU ms\n",
              bench.scene.c_str(), bench.width, bench.height, bench.renderer.c_str(),
              frames_text(views).c_str(), frames_text(bench.frames).c_str());
  std::vector<std::vector<std::string>> rows = {
      {"method", "fill", "sv ms", "fill / sv-zfail", "sv ms / sv-zfail"}};
  for (const OrbitRun& run : orbit.runs) {
    rows.push_back({run.label, format("%.0f", run.mean_fill_pixels), format("%.3f", run.mean_sv_ms),
                    ratio_text(run.mean_fill_pixels, zfail->mean_fill_pixels),
                    ratio_text(run.mean_sv_ms, zfail->mean_sv_ms)});
  }
  print_rows(rows);
  std::printf("cc-discrete on the first view, median of %s, GPU ms\n",
              frames_text(bench.frames).c_str());
  rows = {{"slices", "sv ms", "total ms"}};
  for (const SliceRun& s : orbit.slices) {
    rows.push_back({std::to_string(s.slices), format("%.3f", s.sv_ms), format("%.3f", s.total_ms)});
  }
  print_rows(rows);
}

// Fig. 7: one line per method over the frames, of fill pixels or of shadow-volume ms.
plot::LineChart orbit_chart(const OrbitResult& orbit, bool fill) {
  plot::LineChart chart{.title = fill ? "Fig. 7: shadow-volume fill per frame"
                                      : "Fig. 7: shadow-volume time per frame",
                        .x = {.label = "frame"},
                        .y = {.label = fill ? "fill (volume fragments)" : "shadow-volume GPU ms"}};
  for (size_t m = 0; m < orbit.runs.size(); ++m) {
    plot::Series series{.name = orbit.runs[m].label, .color = plot::palette_color(m)};
    for (size_t i = 0; i < orbit.runs[m].frames.size(); ++i) {
      const OrbitSample& f = orbit.runs[m].frames[i];
      series.points.emplace_back(static_cast<double>(i),
                                 fill ? static_cast<double>(f.fill_pixels) : f.sv_ms);
    }
    chart.series.push_back(std::move(series));
  }
  return chart;
}

// Fig. 9: cc discrete's time per number of slices.
plot::LineChart slices_chart(const OrbitResult& orbit) {
  plot::LineChart chart{.title = "Fig. 9: cc-discrete time per number of slices",
                        .x = {.label = "slices", .log2 = true},
                        .y = {.label = "GPU ms"}};
  plot::Series sv{.name = "shadow volumes + slice queries", .color = plot::palette_color(0)};
  plot::Series total{.name = "total", .color = plot::palette_color(1), .dashed = true};
  for (const SliceRun& s : orbit.slices) {
    sv.points.emplace_back(s.slices, s.sv_ms);
    total.points.emplace_back(s.slices, s.total_ms);
  }
  chart.series = {std::move(sv), std::move(total)};
  return chart;
}

geom::Status write_orbit_outputs(const OrbitResult& orbit, const std::string& json,
                                 const fs::path& dir) {
  if (geom::Status written = write_json(json, dir); !written) return written;
  geom::Status written =
      shadow::write_png(plot::draw(orbit_chart(orbit, true)), dir / "fig7_fill.png");
  if (!written) return written;
  written = shadow::write_png(plot::draw(orbit_chart(orbit, false)), dir / "fig7_time.png");
  if (!written) return written;
  return shadow::write_png(plot::draw(slices_chart(orbit)), dir / "fig9_slices.png");
}

int run_orbit(const BenchArgs& args, shadow::Context& context, shadow::Renderer& renderer,
              const shadow::Frame& first, const glm::dvec3& centre, const fs::path& out) {
  std::vector<shadow::Frame> views;
  for (int i = 0; i < *args.orbit; ++i) views.push_back(orbit_frame(first, centre, i, *args.orbit));
  const std::vector<int> slice_counts = {1, 2, 4, 8, 16, 32};
  const size_t steps = views.size() + slice_counts.size();
  OrbitResult orbit;
  geom::Result<std::vector<OrbitRun>> runs = measure_orbit(
      renderer, views, orbit_methods(), args.method_flags, args.frames, context, steps);
  if (!runs) return fail(runs.error().to_string());
  orbit.runs = std::move(runs.value());
  for (int slices : slice_counts) {
    print_progress(views.size() + orbit.slices.size(), steps,
                   "cc-discrete, " + std::to_string(slices) + " slices");
    geom::Result<SliceRun> run =
        measure_slices(renderer, views.front(), slices, args.method_flags, args.frames);
    print_log(context);
    if (!run)
      return fail("cc-discrete, " + std::to_string(slices) + " slices: " + run.error().to_string());
    orbit.slices.push_back(run.value());
  }

  const BenchResult bench{.scene = args.scene,
                          .width = first.width,
                          .height = first.height,
                          .renderer = context.info().renderer,
                          .frames = args.frames};
  Json j = bench_json(bench);
  j.erase("runs");
  j["orbit"] = orbit_json(orbit, *args.orbit);
  const std::string json = j.dump(2);
  if (geom::Status written = write_orbit_outputs(orbit, json, out); !written) {
    return fail(written.error().to_string());
  }
  if (args.json) {
    std::printf("%s\n", json.c_str());
  } else {
    print_orbit_table(bench, orbit, *args.orbit);
    std::printf("wrote %s/{bench.json, fig7_fill.png, fig7_time.png, fig9_slices.png}\n",
                out.string().c_str());
  }
  return kExitOk;
}

int run_bench(const BenchArgs& args) {
  int width = 0, height = 0;
  if (!parse_size(args.size, width, height)) {
    return fail("--size: expected WxH (e.g. 1024x768), got '" + args.size + "'");
  }
  if (args.orbit && (*args.orbit < 2 || *args.orbit > 10000)) {
    return fail("--orbit: expected 2 to 10000 frames, got " + std::to_string(*args.orbit));
  }
  geom::Result<shadow::FrameOptions> frame_options = tools::frame_options(args.view, width, height);
  if (!frame_options) return fail(frame_options.error().message);
  geom::Result<std::vector<std::string>> methods = parse_methods(args.methods);
  if (!methods) return fail(methods.error().message);
  geom::Result<std::vector<int>> sizes = parse_shadow_maps(args.shadow_maps);
  if (!sizes) return fail(sizes.error().message);
  geom::Result<geom::PreparedScene> input = load_render_scene(args.scene);
  if (!input) return fail(input.error().to_string());
  geom::Scene& scene = input->scene;
  print_warnings(args.scene, scene.warnings);
  apply_scene_flags(args.view, scene);
  geom::Result<shadow::Frame> frame = shadow::make_frame(scene, *frame_options);
  if (!frame) return fail(args.scene + ": " + frame.error().message);
  const fs::path out = args.out.empty() ? fs::path("bench-" + fs::path(args.scene).stem().string())
                                        : fs::path(args.out);
  if (geom::Status made = make_out_dir(out); !made) return fail(made.error().message);

  geom::Result<shadow::Context> context = shadow::Context::create();
  if (!context) return fail(context.error().to_string());
  geom::Result<shadow::Renderer> renderer =
      shadow::Renderer::create(*context, *input, casters(args.view));
  if (!renderer) return fail(args.scene + ": " + renderer.error().message);
  print_warnings(args.scene, renderer->warnings());
  if (args.orbit) {
    return run_orbit(args, *context, *renderer, *frame, geom::world_bounds(scene).center(), out);
  }

  geom::Result<shadow::RenderResult> reference =
      renderer->render(*frame, render_options({"rt", std::nullopt}, args.method_flags, false));
  if (!reference) return fail("rt reference: " + reference.error().to_string());
  BenchResult bench{.scene = args.scene,
                    .width = width,
                    .height = height,
                    .renderer = context->info().renderer,
                    .frames = args.frames,
                    .shadow_maps = *sizes,
                    .map_views = frame->light.kind == geom::LightKind::kPoint ? 6 : 1};
  const std::vector<RunSpec> plan = plan_runs(*methods, *sizes);
  for (size_t i = 0; i < plan.size(); ++i) {
    print_progress(i, plan.size(), plan[i].label());
    geom::Result<RunResult> run =
        measure(*renderer, *frame, plan[i], args.method_flags, args.frames, *reference);
    print_log(*context);
    if (!run) return fail(plan[i].label() + ": " + run.error().to_string());
    bench.runs.push_back(std::move(run.value()));
  }

  std::vector<shadow::RenderOptions> configs;
  for (const RunSpec& spec : plan)
    configs.push_back(render_options(spec, args.method_flags, false));
  const shadow::FrameLoop loop{.frames = args.frames};
  auto loops = time_frame_loops(*renderer, *frame, configs, loop, args.frame_loop);
  print_log(*context);
  if (!loops) return fail(loops.error().to_string());

  Json j = bench_json(bench);
  j["methods"] = frame_loops_json(*loops, loop);
  const std::string json = j.dump(2);
  if (geom::Status written = write_outputs(bench, json, out); !written) {
    return fail(written.error().to_string());
  }
  if (args.json) {
    std::printf("%s\n", json.c_str());
  } else {
    print_table(bench);
    print_frame_loops(*loops, loop);
    std::printf("wrote %s/{bench.json, fig8_error.png, fig11_overdraw.png, fig12_passes.png}\n",
                out.string().c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> setup_bench(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  app.footer(
      "Methods: " + shadow::method_names() +
      "\nMethods that read the shadow-map size (sm, hybrid, cc-hybrid) run once per "
      "--shadow-map size. Every configuration is also compared with the rt reference of the same "
      "frame "
      "(differing mask pixels, RMS image error).\nTimes are GPU timer queries: the median of "
      "--frames timed frames after one untimed warm-up.\nWhole frames: every configuration, and "
      "the frame without shadows (none), also runs --frames frames in a loop an application "
      "would run (no read-back, no counting pass, one glFinish per frame) after 2 warm-up "
      "frames, timed by the wall clock: the median and p90 of those are the JSON's methods[]."
      "frame_ms.\nExample:\n"
      "  shadowkit scene cage -o cage.gltf\n"
      "  shadowkit bench cage.gltf --methods sm,sv-zfail,hybrid --shadow-map 256,512,1024 "
      "--out bench-cage\n"
      "  (writes bench-cage/bench.json, fig8_error.png, fig11_overdraw.png, fig12_passes.png)\n"
      "  shadowkit bench cage.gltf --orbit 60 --out orbit-cage\n"
      "  (writes orbit-cage/bench.json, fig7_fill.png, fig7_time.png, fig9_slices.png)");
  app.add_option("scene", args->scene,
                 "Scene or mesh file (.gltf/.glb, prepared .glb too, .obj/.ply/.off/.stl)")
      ->required();
  app.add_option("--methods", args->methods, "Comma-separated shadow methods")
      ->capture_default_str();
  app.add_option("--shadow-map", args->shadow_maps,
                 "Comma-separated shadow-map sizes (texels per side, 16 to 16384)")
      ->capture_default_str();
  app.add_option("--size", args->size, "Image size WxH")->capture_default_str();
  add_view_flags(app, args->view);
  app.add_option("--frames", args->frames,
                 "Timed frames per configuration (--orbit: per view), their median reported")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--out", args->out,
                 "Output directory for bench.json and the plots (default: bench-<scene name>)");
  app.add_option("--orbit", args->orbit,
                 "Move camera (a full turn) and light (a quarter turn) about the vertical axis "
                 "through the scene's centre over N frames (2 to 10000), and time sv-zpass, "
                 "sv-zfail and cc (continuous, discrete, both) per frame, then cc discrete per "
                 "number of slices: Figures 7 and 9 of Lloyd et al. 2004 (fig7_fill.png, "
                 "fig7_time.png, fig9_slices.png). --methods and --shadow-map are not used");
  app.add_flag("--json", args->json, "Print the JSON to stdout instead of the table");
  add_method_flags(app, args->method_flags);
  add_frame_loop_flags(app, args->frame_loop);
  return [args] { return run_bench(*args); };
}

}  // namespace tools
