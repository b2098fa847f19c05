// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit bench's whole frames: each configuration's frame timed as an application's frame
// loop pays for it (shadow::Renderer::time_frames: wall clock, no read-back, no counting pass,
// no pass timer), the frame without shadows first as the baseline. --profile adds per-pass
// times and --stats the counters, each from frames of their own that are not timed as whole
// frames, so that neither changes what frame_ms measures.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "geom/error.hpp"
#include "shadow/frame.hpp"
#include "shadow/frame_times.hpp"
#include "shadow/renderer.hpp"
#include "shadow/stats.hpp"

namespace tools {

struct FrameLoopFlags {
  bool profile = false;  // --profile: per-pass times of separate, pass-timed frames
  bool stats = false;    // --stats: the counters of one untimed frame
};

// Whether bench runs `method` once per --shadow-map size: the methods whose result depends
// on MethodOptions::shadow_map_size (the registry says), and asm, with that map's memory
// (Figure 8's error against memory).
bool runs_per_map_size(std::string_view method);

void add_frame_loop_flags(CLI::App& app, FrameLoopFlags& flags);

struct FrameLoopResult {
  shadow::RenderOptions options;
  shadow::FrameTimes times;
  std::vector<std::pair<std::string, double>> pass_ms;  // medians, with --profile
  std::optional<shadow::Stats> stats;                   // with --stats
};

// The frame without shadows, then every configuration in turn: `warmup` untimed frames and
// `frames` timed ones each.
geom::Result<std::vector<FrameLoopResult>> time_frame_loops(
    shadow::Renderer& renderer, const shadow::Frame& frame,
    const std::vector<shadow::RenderOptions>& configs, const shadow::FrameLoop& loop,
    const FrameLoopFlags& flags);

// The JSON array "methods": per entry "name" (the method, or "none"), "shadow_map" (null for
// methods that do not read it), "frames", "warmup", "frame_ms": {"median", "p90"}, and with
// --profile "pass_ms": {PASS: median ms, ..., "total"}, with --stats "stats" (shadow::to_json).
nlohmann::ordered_json frame_loops_json(const std::vector<FrameLoopResult>& results,
                                        const shadow::FrameLoop& loop);

// The table of whole-frame times for a terminal.
void print_frame_loops(const std::vector<FrameLoopResult>& results, const shadow::FrameLoop& loop);

}  // namespace tools
