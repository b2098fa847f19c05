// SPDX-License-Identifier: GPL-3.0-or-later
#include "bench_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "bench_figures.hpp"
#include "cli_util.hpp"
#include "command.hpp"
#include "report.hpp"
#include "shadow/mask.hpp"

namespace tools::bench {
namespace {

geom::Status write_json(const std::string& json, const fs::path& dir) {
  std::string why;
  const fs::path json_path = dir / "bench.json";
  if (!write_text(json_path.string(), json + "\n", why)) {
    return geom::Error{.code = geom::ErrorCode::kIo, .message = json_path.string() + ": " + why};
  }
  return {};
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

}  // namespace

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

int fail(const std::string& message) {
  std::fprintf(stderr, "shadowkit bench: %s\n", message.c_str());
  return kExitBadInput;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  if (values.size() % 2 == 1) return values[mid];
  const double upper = values[mid];
  return (upper + *std::max_element(values.begin(), values.begin() + mid)) / 2.0;
}

shadow::RenderOptions render_options(const RunSpec& spec, const shadow::MethodOptions& flags,
                                     bool count_fragments) {
  shadow::RenderOptions options;
  options.method = spec.method;
  options.method_options = flags;
  if (spec.shadow_map) options.method_options.shadow_map_size = *spec.shadow_map;
  if (spec.shadow_map && spec.method == "asm") {
    const double texels = double(*spec.shadow_map) * *spec.shadow_map * spec.map_views;
    options.method_options.asm_memory_mb = texels * sizeof(float) / (1024.0 * 1024.0);
  }
  options.method_options.count_fragments = count_fragments;
  return options;
}

Json header_json(const BenchResult& bench) {
  Json j;
  j["scene"] = bench.scene;
  j["width"] = bench.width;
  j["height"] = bench.height;
  j["renderer"] = bench.renderer;
  j["frames"] = bench.frames;
  return j;
}

std::string frames_text(int frames) {
  return std::to_string(frames) + (frames == 1 ? " frame" : " frames");
}

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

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

int write_and_report(const std::string& json, const fs::path& out, bool print_json,
                     const std::vector<std::string>& figures,
                     const std::function<void()>& print_table) {
  if (geom::Status written = write_json(json, out); !written) {
    return fail(written.error().to_string());
  }
  const geom::Result<FiguresDrawn> drawn = draw_figures(out / "bench.json");
  if (!drawn) return fail(drawn.error().to_string());
  if (print_json) {
    std::printf("%s\n", json.c_str());
  } else {
    print_table();
    std::string written = "bench.json";
    if (drawn->drawn) {
      written = "{" + written;
      for (const std::string& figure : figures) written += ", " + figure;
      written += "}";
    }
    std::printf("wrote %s/%s\n", out.string().c_str(), written.c_str());
  }
  if (!drawn->drawn) std::fprintf(stderr, "shadowkit bench: %s\n", drawn->why_not.c_str());
  return kExitOk;
}

std::optional<double> extra(const shadow::Stats& stats, std::string_view key) {
  for (const auto& [name, value] : stats.extra) {
    if (name == key) return value;
  }
  return std::nullopt;
}

}  // namespace tools::bench
