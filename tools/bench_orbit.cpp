// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit bench --orbit N: moves camera and light along a path for N frames, for Figures 7
// and 9 of Lloyd et al. 2004 (fill and shadow-volume time per frame for sv-zpass, sv-zfail
// and the cc clampings; time per slices), drawn by plot_bench.py from bench.json; and, on
// the path's first view held still, adaptive shadow maps refining over the frames.
#include <algorithm>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "bench_common.hpp"
#include "shadow/method.hpp"

namespace tools::bench {
namespace {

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

// One frame of asm refining a still view: its error against rt and its tile cache.
struct AsmStep {
  double differing_fraction = 0.0;
  double tiles = 0.0;
  double memory_mb = 0.0;
  bool converged = false;  // no pixel asks for a finer tile
  bool capped = false;     // the cache is full: refining more would evict
};

struct OrbitResult {
  std::vector<OrbitRun> runs;
  std::vector<SliceRun> slices;
  std::vector<AsmStep> asm_steps;
};

double sum_of(const Timings& timings, std::initializer_list<std::string_view> names) {
  double sum = 0.0;
  for (const auto& [name, ms] : timings) {
    if (names.size() == 0 || std::find(names.begin(), names.end(), name) != names.end()) sum += ms;
  }
  return sum;
}

shadow::RenderOptions orbit_options(const OrbitMethod& method, const shadow::MethodOptions& flags,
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
                                       const OrbitMethod& method,
                                       const shadow::MethodOptions& flags, int frames) {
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
                                                  const shadow::MethodOptions& flags, int frames,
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
                                      int slices, const shadow::MethodOptions& flags, int frames) {
  shadow::MethodOptions sliced = flags;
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

// Adaptive shadow maps' progressive refinement (Fernando et al. 2001): on `view` held still,
// one tree level per frame (--asm-steps 1) within --asm-memory, frame after frame until no
// pixel asks for more or the cache is full, each frame's mask against rt's.
geom::Result<std::vector<AsmStep>> measure_asm_steps(shadow::Renderer& renderer,
                                                     const shadow::Frame& view,
                                                     const shadow::MethodOptions& flags) {
  constexpr int kMostFrames = 16;  // ten levels, and rounds the cache cuts short
  geom::Result<shadow::RenderResult> reference =
      renderer.render(view, render_options({"rt", std::nullopt}, flags, false));
  if (!reference) return reference.error();
  shadow::MethodOptions stepped = flags;
  stepped.asm_refine_steps = 1;
  std::vector<AsmStep> steps;
  for (int frame = 0; frame < kMostFrames; ++frame) {
    geom::Result<shadow::RenderResult> result =
        renderer.render(view, render_options({"asm", std::nullopt}, stepped, false));
    if (!result) return result.error();
    RunResult compared;
    geom::Status status = compare_with_reference(*result, *reference, compared);
    if (!status) return status.error();
    const shadow::Stats& s = result->stats;
    steps.push_back({.differing_fraction = compared.differing_fraction,
                     .tiles = extra(s, "asm_tiles").value_or(0.0),
                     .memory_mb = extra(s, "asm_memory_mb").value_or(0.0),
                     .converged = extra(s, "asm_converged").value_or(0.0) > 0.0,
                     .capped = extra(s, "asm_capped").value_or(0.0) > 0.0});
    if (steps.back().converged || steps.back().capped) break;
  }
  return steps;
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
  j["asm_progressive"] = Json::array();
  for (const AsmStep& s : orbit.asm_steps) {
    j["asm_progressive"].push_back({{"differing_fraction", s.differing_fraction},
                                    {"asm_tiles", s.tiles},
                                    {"asm_memory_mb", s.memory_mb},
                                    {"converged", s.converged},
                                    {"capped", s.capped}});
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
  std::printf("asm on the first view held still, one level per frame\n");
  rows = {{"frame", "differ % vs rt", "tiles", "memory MB", "state"}};
  for (size_t i = 0; i < orbit.asm_steps.size(); ++i) {
    const AsmStep& s = orbit.asm_steps[i];
    rows.push_back({std::to_string(i + 1), format("%.3f", 100.0 * s.differing_fraction),
                    format("%.0f", s.tiles), format("%.2f", s.memory_mb),
                    s.capped      ? "cap reached"
                    : s.converged ? "converged"
                                  : "refining"});
  }
  print_rows(rows);
}

}  // namespace

int run_orbit(const BenchArgs& args, shadow::Context& context, shadow::Renderer& renderer,
              const shadow::Frame& first, const glm::dvec3& centre, const fs::path& out) {
  std::vector<shadow::Frame> views;
  for (int i = 0; i < *args.orbit; ++i) views.push_back(orbit_frame(first, centre, i, *args.orbit));
  const std::vector<int> slice_counts = {1, 2, 4, 8, 16, 32};
  const size_t steps = views.size() + slice_counts.size() + 1;
  OrbitResult orbit;
  geom::Result<std::vector<OrbitRun>> runs = measure_orbit(
      renderer, views, orbit_methods(), args.method_options, args.frames, context, steps);
  if (!runs) return fail(runs.error().to_string());
  orbit.runs = std::move(runs.value());
  for (int slices : slice_counts) {
    print_progress(views.size() + orbit.slices.size(), steps,
                   "cc-discrete, " + std::to_string(slices) + " slices");
    geom::Result<SliceRun> run =
        measure_slices(renderer, views.front(), slices, args.method_options, args.frames);
    print_log(context);
    if (!run)
      return fail("cc-discrete, " + std::to_string(slices) + " slices: " + run.error().to_string());
    orbit.slices.push_back(run.value());
  }
  print_progress(steps - 1, steps, "asm refining the first view");
  geom::Result<std::vector<AsmStep>> asm_steps =
      measure_asm_steps(renderer, views.front(), args.method_options);
  print_log(context);
  if (!asm_steps) return fail("asm: " + asm_steps.error().to_string());
  orbit.asm_steps = std::move(asm_steps.value());

  const BenchResult bench{.scene = args.scene,
                          .width = first.width,
                          .height = first.height,
                          .renderer = context.info().renderer,
                          .frames = args.frames};
  Json j = header_json(bench);
  j["orbit"] = orbit_json(orbit, *args.orbit);
  return write_and_report(
      j.dump(2), out, args.json,
      {"fig7_fill.png", "fig7_time.png", "fig9_slices.png", "asm_progressive.png"},
      [&] { print_orbit_table(bench, orbit, *args.orbit); });
}

}  // namespace tools::bench
