// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit bench on one view: times several shadow methods on one frame of a scene, each
// method that reads the shadow-map size once per size, and measures every configuration's
// error against the ray-traced reference. Prints a table (or JSON), writes bench.json, and has
// plot_bench.py (matplotlib) draw from it the error per shadow-map samples (after Figure 8 of
// the irregular z-buffer paper) and two plots of Chan & Durand 2004: Figure 11 (overdraw and
// silhouette pixels per shadow-map resolution) and Figure 12 (time per pass, stacked, per
// method).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "shadow/image.hpp"
#include "shadow/method.hpp"

namespace tools::bench {
namespace {

std::vector<RunSpec> plan_runs(const std::vector<std::string>& methods,
                               const std::vector<int>& sizes, int map_views) {
  std::vector<RunSpec> runs;
  for (const std::string& method : methods) {
    if (!runs_per_map_size(method)) {
      runs.push_back({method, std::nullopt});
      continue;
    }
    for (int size : sizes) runs.push_back({method, size, map_views});
  }
  return runs;
}

// ---- Measuring ----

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

// One untimed warm-up frame (llvmpipe compiles shaders at their first draw), then `frames`
// timed ones. Only the last frame runs the (untimed) counting passes: its counters are the
// ones reported, and they do not change between frames of one view.
geom::Result<RunResult> measure(shadow::Renderer& renderer, const shadow::Frame& frame,
                                const RunSpec& spec, const shadow::MethodOptions& flags, int frames,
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
  j["izb_samples"] = number_or_null(extra(s, "izb_samples"));  // izb's light samples
  j["asm_texels"] = number_or_null(extra(s, "asm_texels"));    // asm's texels in its tiles
  j["asm_memory_mb"] = number_or_null(extra(s, "asm_memory_mb"));
  return j;
}

// The figures read shadow_maps (the x range of sv-zfail's flat overdraw line) and map_views
// (a map's samples are its texels times its views).
Json bench_json(const BenchResult& bench) {
  Json j = header_json(bench);
  j["shadow_maps"] = bench.shadow_maps;
  j["map_views"] = bench.map_views;
  j["runs"] = Json::array();
  for (const RunResult& run : bench.runs) j["runs"].push_back(run_json(run));
  return j;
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

}  // namespace

int run_view(const BenchArgs& args, const std::vector<std::string>& methods,
             const std::vector<int>& sizes, shadow::Context& context, shadow::Renderer& renderer,
             const shadow::Frame& frame, const fs::path& out) {
  geom::Result<shadow::RenderResult> reference =
      renderer.render(frame, render_options({"rt", std::nullopt}, args.method_options, false));
  if (!reference) return fail("rt reference: " + reference.error().to_string());
  BenchResult bench{.scene = args.scene,
                    .width = frame.width,
                    .height = frame.height,
                    .renderer = context.info().renderer,
                    .frames = args.frames,
                    .shadow_maps = sizes,
                    .map_views = frame.light.kind == geom::LightKind::kPoint ? 6 : 1};
  const std::vector<RunSpec> plan = plan_runs(methods, sizes, bench.map_views);
  for (size_t i = 0; i < plan.size(); ++i) {
    print_progress(i, plan.size(), plan[i].label());
    geom::Result<RunResult> run =
        measure(renderer, frame, plan[i], args.method_options, args.frames, *reference);
    print_log(context);
    if (!run) return fail(plan[i].label() + ": " + run.error().to_string());
    bench.runs.push_back(std::move(run.value()));
  }

  // Whole frames, after the per-pass phase so that its counting passes stay out of them.
  std::vector<shadow::RenderOptions> configs;
  for (const RunSpec& spec : plan)
    configs.push_back(render_options(spec, args.method_options, false));
  const shadow::FrameLoop loop{.frames = args.frames};
  auto loops = time_frame_loops(renderer, frame, configs, loop, args.frame_loop);
  print_log(context);
  if (!loops) return fail(loops.error().to_string());
  Json j = bench_json(bench);
  j["methods"] = frame_loops_json(*loops, loop);
  return write_and_report(j.dump(2), out, args.json,
                          {"fig8_error.png", "fig11_overdraw.png", "fig12_passes.png"}, [&] {
                            print_table(bench);
                            print_frame_loops(*loops, loop);
                          });
}

}  // namespace tools::bench
