// SPDX-License-Identifier: GPL-3.0-or-later
#include "bench_frames.hpp"

#include <algorithm>
#include <cstdio>

#include "report.hpp"
#include "shadow/method.hpp"

namespace tools {
namespace {

using Json = nlohmann::ordered_json;

// The shadow-map size, for the methods whose frame depends on it.
std::optional<int> shadow_map_of(const shadow::RenderOptions& options) {
  if (!runs_per_map_size(options.method)) return std::nullopt;
  return options.method_options.shadow_map_size;
}

std::string label(const shadow::RenderOptions& options) {
  const std::optional<int> size = shadow_map_of(options);
  return size ? options.method + "@" + std::to_string(*size) : options.method;
}

// The median per pass over `frames` pass-timed frames (after the whole-frame loop's warm-up),
// in the order the passes first appear, then "total": the median of the frames' sums.
geom::Result<std::vector<std::pair<std::string, double>>> profile_passes(
    shadow::Renderer& renderer, const shadow::Frame& frame, shadow::RenderOptions options,
    int frames) {
  options.profile = true;
  options.method_options.count_fragments = false;
  std::vector<std::pair<std::string, shadow::FrameTimes>> samples;
  shadow::FrameTimes totals;
  for (int i = 0; i < frames; ++i) {
    geom::Result<shadow::Stats> stats = renderer.draw(frame, options);
    if (!stats) return stats.error();
    for (const auto& [name, ms] : stats->gpu_ms) {
      auto it = std::find_if(samples.begin(), samples.end(),
                             [&pass = name](const auto& entry) { return entry.first == pass; });
      if (it == samples.end()) it = samples.insert(samples.end(), {name, {}});
      it->second.frame_ms.push_back(ms);
    }
    totals.frame_ms.push_back(stats->gpu_total_ms());
  }
  std::vector<std::pair<std::string, double>> medians;
  for (const auto& [name, times] : samples) medians.emplace_back(name, times.median());
  medians.emplace_back("total", totals.median());
  return medians;
}

// Today's counters (volume fill, stencil updates, mask classes) from one frame of their own.
geom::Result<shadow::Stats> count_frame(shadow::Renderer& renderer, const shadow::Frame& frame,
                                        shadow::RenderOptions options) {
  options.profile = false;
  options.method_options.count_fragments = true;
  geom::Result<shadow::RenderResult> result = renderer.render(frame, options);
  if (!result) return result.error();
  return std::move(result->stats);
}

geom::Result<FrameLoopResult> time_config(shadow::Renderer& renderer, const shadow::Frame& frame,
                                          const shadow::RenderOptions& options,
                                          const shadow::FrameLoop& loop,
                                          const FrameLoopFlags& flags) {
  FrameLoopResult result{.options = options};
  geom::Result<shadow::FrameTimes> times = renderer.time_frames(frame, options, loop);
  if (!times) return times.error();
  result.times = std::move(times.value());
  if (flags.profile) {
    auto passes = profile_passes(renderer, frame, options, loop.frames);
    if (!passes) return passes.error();
    result.pass_ms = std::move(passes.value());
  }
  if (flags.stats) {
    geom::Result<shadow::Stats> stats = count_frame(renderer, frame, options);
    if (!stats) return stats.error();
    result.stats = std::move(stats.value());
  }
  return result;
}

Json pass_json(const std::vector<std::pair<std::string, double>>& passes) {
  Json j = Json::object();
  for (const auto& [name, ms] : passes) j[name] = ms;
  return j;
}

}  // namespace

bool runs_per_map_size(std::string_view method) {
  const shadow::MethodEntry* entry = shadow::find_method(method);
  return method == "asm" || (entry != nullptr && entry->reads_shadow_map);
}

void add_frame_loop_flags(CLI::App& app, FrameLoopFlags& flags) {
  app.add_flag("--profile", flags.profile,
               "Also time every pass (median of --frames frames of their own: on a software "
               "rasterizer each pass is bracketed by glFinish, so these frames are not the "
               "whole-frame times), as pass_ms in the JSON's methods");
  app.add_flag("--stats", flags.stats,
               "Also count each configuration's volume fragments, stencil updates and mask "
               "classes in one untimed frame of its own, as stats in the JSON's methods");
}

geom::Result<std::vector<FrameLoopResult>> time_frame_loops(
    shadow::Renderer& renderer, const shadow::Frame& frame,
    const std::vector<shadow::RenderOptions>& configs, const shadow::FrameLoop& loop,
    const FrameLoopFlags& flags) {
  std::vector<shadow::RenderOptions> all;
  all.push_back(configs.empty() ? shadow::RenderOptions{} : configs.front());
  all.front().method = std::string(shadow::kNoShadows);
  all.insert(all.end(), configs.begin(), configs.end());
  std::vector<FrameLoopResult> results;
  for (size_t i = 0; i < all.size(); ++i) {
    if (progress_enabled()) {
      std::fprintf(stderr, "shadowkit bench: [%zu/%zu] whole frames, %s\n", i + 1, all.size(),
                   label(all[i]).c_str());
    }
    geom::Result<FrameLoopResult> result = time_config(renderer, frame, all[i], loop, flags);
    if (!result) {
      return geom::Error{.code = result.error().code,
                         .message = label(all[i]) + ": " + result.error().message};
    }
    results.push_back(std::move(result.value()));
  }
  return results;
}

Json frame_loops_json(const std::vector<FrameLoopResult>& results, const shadow::FrameLoop& loop) {
  Json methods = Json::array();
  for (const FrameLoopResult& r : results) {
    Json j;
    j["name"] = r.options.method;
    const std::optional<int> size = shadow_map_of(r.options);
    j["shadow_map"] = size ? Json(*size) : Json(nullptr);
    j["frames"] = loop.frames;
    j["warmup"] = loop.warmup;
    j["frame_ms"] = {{"median", r.times.median()}, {"p90", r.times.p90()}};
    if (!r.pass_ms.empty()) j["pass_ms"] = pass_json(r.pass_ms);
    if (r.stats) j["stats"] = Json::parse(shadow::to_json(*r.stats, -1));
    methods.push_back(std::move(j));
  }
  return methods;
}

void print_frame_loops(const std::vector<FrameLoopResult>& results, const shadow::FrameLoop& loop) {
  std::printf("whole frames, wall clock (glFinish at frame end), %d frames after %d warm-up\n",
              loop.frames, loop.warmup);
  std::printf("%-12s  %10s  %9s  %9s\n", "method", "shadow map", "median ms", "p90 ms");
  for (const FrameLoopResult& r : results) {
    const std::optional<int> size = shadow_map_of(r.options);
    std::printf("%-12s  %10s  %9.2f  %9.2f\n", r.options.method.c_str(),
                size ? std::to_string(*size).c_str() : "-", r.times.median(), r.times.p90());
    if (r.pass_ms.empty()) continue;
    std::string passes;
    for (const auto& [name, ms] : r.pass_ms) {
      char text[96];
      std::snprintf(text, sizeof text, "%s%s %.2f", passes.empty() ? "" : ", ", name.c_str(), ms);
      passes += text;
    }
    std::printf("  passes (ms, pass-timed frames): %s\n", passes.c_str());
  }
}

}  // namespace tools
