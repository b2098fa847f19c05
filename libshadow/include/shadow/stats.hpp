// SPDX-License-Identifier: GPL-3.0-or-later
// What one rendered frame cost and what it produced, as `--stats` writes it (JSON): per-pass
// times, volume fill and overdraw, stencil updates, mask class counts.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace shadow {

// Pixels of each mask class (shadow/mask.hpp values).
struct MaskCounts {
  uint64_t background = 0;
  uint64_t facing_away = 0;
  uint64_t shadowed = 0;
  uint64_t lit = 0;
};

// How one instance casts, for --stats and a user wondering why a frame costs what it does.
struct CasterPath {
  std::string name;  // the instance's name
  // "silhouette", "soup", "mixed" (its closed parts by their silhouettes, the rest as a
  // soup) or "none" (receiver only, with --casters valid)
  std::string path;
  std::string why;  // unless a valid blocker: geom::shadow_meaning's reasons
  size_t silhouette_faces = 0;
  size_t soup_faces = 0;
};

struct Stats {
  std::string method;
  int width = 0;
  int height = 0;
  // GPU milliseconds per pass (timer queries), in pass order; "total" is their sum and is
  // not stored here. Passes that ran on the CPU are in cpu_ms instead.
  std::vector<std::pair<std::string, double>> gpu_ms;
  std::vector<std::pair<std::string, double>> cpu_ms;
  // Shadow-volume counters, 0 for methods without volumes. Measured by separate counting
  // passes over the same volume geometry (untimed), with image atomics per pixel:
  uint64_t sv_fragments = 0;  // volume fragments rasterized, depth test ignored
  // Fill as Lloyd et al. measure it (§4): "the total number of pixels touched when rendering
  // the shadow volumes with the depth test disabled", every touch counted, so it equals
  // sv_fragments; covered_pixels counts each touched pixel once.
  uint64_t fill_pixels = 0;
  uint64_t covered_pixels = 0;
  uint64_t stencil_updates = 0;  // fragments whose stencil op fired (z-pass: depth pass;
                                 // z-fail: depth fail)
  uint64_t volume_triangles = 0;
  MaskCounts counts;
  // Method-specific numbers (e.g. silhouette_pixels, casters_culled), written as JSON numbers.
  std::vector<std::pair<std::string, double>> extra;
  // Per light view (1, or 6 cube faces) name-value tables, written as the JSON array
  // "light_views" of objects when non-empty: the irregular z-buffer's Table 1 rows.
  std::vector<std::vector<std::pair<std::string, double>>> light_views;
  // Per instance, the shadow-volume path it took (written as the JSON array "casters").
  std::vector<CasterPath> casters;

  double overdraw() const {
    const double pixels = static_cast<double>(width) * height;
    return pixels > 0 ? static_cast<double>(sv_fragments) / pixels : 0.0;
  }
  double gpu_total_ms() const {
    double total = 0.0;
    for (const auto& [name, ms] : gpu_ms) total += ms;
    return total;
  }
};

// The stats JSON: {"method", "width", "height", "gpu_ms": {PASS: ms, ..., "total"},
// "cpu_ms": {...}, "sv_fragments", "overdraw", "fill_pixels", "covered_pixels", "stencil_updates",
// "volume_triangles", "counts": {"background", "facing_away", "shadowed", "lit"},
// "light_views": [{...}, ...] (only when non-empty), "casters": [{"name", "path", "why"}, ...]
// (only when non-empty), extras...}.
// `indent` < 0 gives one line.
std::string to_json(const Stats& stats, int indent = 2);

// A few readable lines for a terminal: method, size, per-pass ms, overdraw, mask classes.
std::string summary(const Stats& stats);

}  // namespace shadow
