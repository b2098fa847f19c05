// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit bench: the options, the scene, its renderer and the view, then one of two modes:
// every method on one view (bench_view.cpp) or camera and light along a path (--orbit,
// bench_orbit.cpp).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "bench_common.hpp"
#include "cli_util.hpp"
#include "command.hpp"
#include "geom/io.hpp"
#include "geom/scene.hpp"
#include "report.hpp"
#include "shadow/method.hpp"

namespace tools {
namespace bench {
namespace {

geom::Error usage(std::string message) {
  return geom::Error{.code = geom::ErrorCode::kUsage, .message = std::move(message)};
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
  return run_view(args, *methods, *sizes, *context, *renderer, *frame, out);
}

}  // namespace
}  // namespace bench

std::function<int()> setup_bench(CLI::App& app) {
  auto args = std::make_shared<bench::BenchArgs>();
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
  add_method_flags(app, args->method_options);
  add_frame_loop_flags(app, args->frame_loop);
  return [args] { return bench::run_bench(*args); };
}

}  // namespace tools
