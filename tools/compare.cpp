// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit compare A.png B.png: how many pixels differ, and where (a diff image).
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "shadow/image.hpp"

namespace tools {
namespace {

struct CompareOptions {
  std::string a, b;
  std::string diff;
  bool json = false;
  bool visibility = false;
  int tolerance = 0;
};

int run_compare(const CompareOptions& opts) {
  geom::Result<shadow::Image> a = shadow::read_png(opts.a);
  if (!a) {
    std::fprintf(stderr, "shadowkit compare: %s\n", a.error().to_string().c_str());
    return kExitBadInput;
  }
  geom::Result<shadow::Image> b = shadow::read_png(opts.b);
  if (!b) {
    std::fprintf(stderr, "shadowkit compare: %s\n", b.error().to_string().c_str());
    return kExitBadInput;
  }
  geom::Result<shadow::Comparison> result = shadow::compare(*a, *b, {.tolerance = opts.tolerance});
  if (!result) {
    std::fprintf(stderr, "shadowkit compare: %s and %s: %s\n", opts.a.c_str(), opts.b.c_str(),
                 result.error().message.c_str());
    return kExitBadInput;
  }
  if (!opts.diff.empty()) {
    const geom::Status written = shadow::write_png(result->diff, opts.diff);
    if (!written) {
      std::fprintf(stderr, "shadowkit compare: %s\n", written.error().to_string().c_str());
      return kExitBadInput;
    }
  }
  // Visibility images (render --visibility): how far the light's fractions are apart.
  std::optional<shadow::VisibilityError> error;
  if (opts.visibility) {
    error = shadow::visibility_error(shadow::to_visibility(*a), shadow::to_visibility(*b));
  }
  if (opts.json) {
    nlohmann::json doc = {{"a", opts.a},
                          {"b", opts.b},
                          {"width", a->width},
                          {"height", a->height},
                          {"pixels", result->pixel_count},
                          {"differing", result->differing_count},
                          {"percent", result->differing_percent()},
                          {"a_brighter", result->a_brighter_count},
                          {"b_brighter", result->b_brighter_count},
                          {"max_difference", result->max_difference},
                          {"tolerance", opts.tolerance}};
    if (!opts.diff.empty()) doc["diff"] = opts.diff;
    if (error) {
      doc["visibility_rms"] = error->rms;
      doc["visibility_max_error"] = error->max;
    }
    std::printf("%s\n", doc.dump(2).c_str());
  } else {
    std::printf(
        "%zu of %zu pixels differ (%.4f%%): %zu brighter in A, %zu brighter in B, largest "
        "difference %d\n",
        result->differing_count, result->pixel_count, result->differing_percent(),
        result->a_brighter_count, result->b_brighter_count, result->max_difference);
    if (error) {
      std::printf("visibility: RMS error %.4f, largest error %.4f\n", error->rms, error->max);
    }
  }
  return result->differing_count == 0 ? kExitOk : kExitInvalid;
}

}  // namespace

std::function<int()> setup_compare(CLI::App& app) {
  auto opts = std::make_shared<CompareOptions>();
  app.description(
      "Compare two PNG images (e.g. two shadow masks) pixel by pixel.\n\n"
      "Images of any channel count compare as RGBA (grey g is g, g, g, 255). A pixel differs\n"
      "when some channel differs by more than the tolerance. The diff image shows A in dim\n"
      "grey, differing pixels red where A is brighter, blue where B is, magenta otherwise.\n\n"
      "Exit codes: 0 identical (within the tolerance), 1 different, 2 unreadable input or\n"
      "different sizes.\n\n"
      "Examples:\n"
      "  shadowkit compare zfail.png rt.png --diff diff.png\n"
      "  shadowkit compare a.png b.png --json --tolerance 2\n"
      "  shadowkit compare dsm_vis.png rt_vis.png --visibility --json");
  app.add_option("a", opts->a, "First image (PNG)")->required();
  app.add_option("b", opts->b, "Second image (PNG)")->required();
  app.add_option("--diff", opts->diff, "Write the diff image here (PNG)");
  app.add_flag("--json", opts->json, "Print the result as JSON");
  app.add_flag("--visibility", opts->visibility,
               "A and B are visibility images (render --visibility): also report the RMS and "
               "the largest difference of their grey values as fractions of 255 (JSON "
               "visibility_rms, visibility_max_error)");
  app.add_option("--tolerance", opts->tolerance, "Largest per-channel difference still equal")
      ->default_val(0)
      ->check(CLI::Range(0, 255));
  return [opts] { return run_compare(*opts); };
}

}  // namespace tools
