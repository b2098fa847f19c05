// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit render: one frame of a scene with one shadow method, headless. Writes the shaded
// image, the mask and the stats JSON, and prints a readable summary (or JSON with --json).
#include <cstdio>
#include <memory>
#include <string>

#include "cli_util.hpp"
#include "command.hpp"
#include "geom/files.hpp"
#include "geom/io.hpp"
#include "method_flags.hpp"
#include "shadow/context.hpp"
#include "shadow/frame.hpp"
#include "shadow/image.hpp"
#include "shadow/method.hpp"
#include "shadow/renderer.hpp"
#include "shadow/stats.hpp"
#include "view_flags.hpp"

namespace tools {
namespace {

struct RenderArgs {
  std::string scene;
  std::string method = "sv-zfail";
  std::string image;
  std::string mask;
  std::string visibility;
  std::string stats;
  std::string size = "1024x768";
  ViewFlags view;
  std::string viz;
  int shadow_map = 2048;
  shadow::MethodOptions method_options;  // what --pcf, --hybrid-*, ... set
  bool json = false;
  bool no_warmup = false;
};

int fail(const std::string& message) {
  std::fprintf(stderr, "shadowkit render: %s\n", message.c_str());
  return kExitBadInput;
}

int run_render(const RenderArgs& args) {
  int width = 0, height = 0;
  if (!parse_size(args.size, width, height)) {
    return fail("--size: expected WxH (e.g. 1024x768), got '" + args.size + "'");
  }
  if (shadow::find_method(args.method) == nullptr) {
    return fail("unknown method '" + args.method + "' (methods: " + shadow::method_names() + ")");
  }
  if (args.shadow_map < 16 || args.shadow_map > 16384) {
    return fail("--shadow-map: expected 16 to 16384 texels, got " +
                std::to_string(args.shadow_map));
  }
  geom::Result<shadow::FrameOptions> frame_options = tools::frame_options(args.view, width, height);
  if (!frame_options) return fail(frame_options.error().message);
  if (auto refused = refuse_outputs(args.scene, {{"-o", args.image},
                                                 {"--mask", args.mask},
                                                 {"--visibility", args.visibility},
                                                 {"--stats", args.stats}})) {
    return fail(*refused);
  }
  geom::Result<geom::PreparedScene> input = load_render_scene(args.scene);
  if (!input) return fail(input.error().to_string());
  geom::Scene& scene = input->scene;
  for (const std::string& warning : scene.warnings) {
    std::fprintf(stderr, "shadowkit render: %s: warning: %s\n", args.scene.c_str(),
                 warning.c_str());
  }
  apply_scene_flags(args.view, scene);
  geom::Result<shadow::Frame> frame = shadow::make_frame(scene, *frame_options);
  if (!frame) return fail(args.scene + ": " + frame.error().message);
  for (const std::string& warning : shadow::frame_warnings(scene, *frame)) {
    std::fprintf(stderr, "shadowkit render: %s: warning: %s\n", args.scene.c_str(),
                 warning.c_str());
  }

  geom::Result<shadow::Context> context = shadow::Context::create();
  if (!context) return fail(context.error().to_string());
  geom::Result<shadow::Renderer> renderer =
      shadow::Renderer::create(*context, *input, casters(args.view));
  if (!renderer) return fail(args.scene + ": " + renderer.error().message);
  for (const std::string& warning : renderer->warnings()) {
    std::fprintf(stderr, "shadowkit render: %s: warning: %s\n", args.scene.c_str(),
                 warning.c_str());
  }
  shadow::RenderOptions options;
  options.method = args.method;
  options.method_options = args.method_options;
  options.method_options.shadow_map_size = args.shadow_map;
  if (args.viz == "overdraw") options.method_options.viz = shadow::Viz::kOverdraw;
  if (args.viz == "volumes") options.method_options.viz = shadow::Viz::kVolumes;
  if (args.viz == "silhouette") options.method_options.viz = shadow::Viz::kSilhouette;
  if (args.viz == "samples") options.method_options.viz = shadow::Viz::kSamples;
  if (args.viz == "tiles") options.method_options.viz = shadow::Viz::kTiles;
  if (args.viz == "visibility") options.method_options.viz = shadow::Viz::kVisibility;
  // llvmpipe compiles shaders at their first draw, inside the timed passes: one untimed
  // warm-up frame first, so the reported times are the steady state.
  if (!args.no_warmup) {
    shadow::RenderOptions warmup = options;
    warmup.method_options.count_fragments = false;
    warmup.method_options.viz = shadow::Viz::kNone;
    (void)renderer->render(*frame, warmup);
  }
  geom::Result<shadow::RenderResult> result = renderer->render(*frame, options);
  for (const std::string& line : context->take_log()) {
    std::fprintf(stderr, "shadowkit render: %s\n", line.c_str());
  }
  if (!result) return fail(result.error().to_string());
  if (result->stats.counts.background ==
      static_cast<uint64_t>(frame->width) * static_cast<uint64_t>(frame->height)) {
    std::fprintf(stderr,
                 "shadowkit render: %s: warning: the camera sees no geometry (every pixel is "
                 "background): check --camera, --camera-pos or the scene's camera\n",
                 args.scene.c_str());
  }
  if (args.viz == "samples" && args.method != "izb") {
    std::fprintf(stderr,
                 "shadowkit render: warning: --viz samples shows izb's light-view samples; "
                 "'%s' has none\n",
                 args.method.c_str());
  } else if (args.viz == "tiles" && args.method != "asm") {
    std::fprintf(stderr,
                 "shadowkit render: warning: --viz tiles shows asm's shadow-map tiles; '%s' has "
                 "none\n",
                 args.method.c_str());
  } else if (args.viz == "silhouette" && args.method.find("hybrid") == std::string::npos) {
    std::fprintf(stderr,
                 "shadowkit render: warning: --viz silhouette shows the hybrid's pixel classes; "
                 "'%s' has none\n",
                 args.method.c_str());
  } else if ((args.viz == "overdraw" || args.viz == "volumes") &&
             args.method.rfind("sv-", 0) != 0 && args.method.find("hybrid") == std::string::npos &&
             args.method.rfind("cc", 0) != 0) {
    std::fprintf(stderr,
                 "shadowkit render: warning: --viz %s shows shadow volumes; '%s' has none\n",
                 args.viz.c_str(), args.method.c_str());
  }

  // All outputs or none: a failure with the last one leaves no earlier one behind.
  const std::string json = shadow::to_json(result->stats);
  geom::StagedFiles outputs;
  auto stage_png = [&outputs](const shadow::Image& image, const std::string& path) {
    if (path.empty()) return geom::Status{};
    geom::Result<std::string> png = shadow::encode_png(image);
    if (!png) return geom::Status{png.error()};
    return outputs.add(path, *png);
  };
  geom::Status staged = stage_png(result->image, args.image);
  if (staged) staged = stage_png(shadow::to_image(result->mask), args.mask);
  if (staged) staged = stage_png(shadow::to_image(result->visibility), args.visibility);
  if (staged && !args.stats.empty()) staged = outputs.add(args.stats, json + "\n");
  if (staged) staged = outputs.commit();
  if (!staged) return fail(staged.error().to_string());
  if (args.json) {
    std::printf("%s\n", json.c_str());
  } else {
    std::printf("%s (%s, %s)\n%s", args.scene.c_str(), context->info().renderer.c_str(),
                context->info().platform.c_str(), shadow::summary(result->stats).c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> setup_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  app.footer("Methods: " + shadow::method_names() +
             "\nThe first camera and the first light are the defaults; a scene without them "
             "gets a camera and a point light that frame its bounds (with --ground, the ground's "
             "too); --camera-pos, --look-at and --light-pos, --light-dir, --light-kind then "
             "override the chosen camera and light.\nExamples:\n"
             "  shadowkit render cage.gltf --method sv-zfail -o cage.png --mask cage_mask.png "
             "--stats cage.json\n"
             "  shadowkit render duck.obj --ground --light-kind directional --light-dir 1,-2,0.5 "
             "--camera-pos 2,3,4 --look-at 0.5,0,0.5 -o duck.png");
  app.add_option("scene", args->scene,
                 "Scene or mesh file (.gltf/.glb, prepared .glb too, "
                 ".obj/.ply/.off/.stl)")
      ->required();
  app.add_option("--method,-m", args->method, "Shadow method: " + shadow::method_names())
      ->capture_default_str();
  app.add_option("-o,--output", args->image, "Write the shaded image (PNG)");
  app.add_option("--mask", args->mask, "Write the shadow mask (8-bit PNG: 0/64/128/255)");
  app.add_option("--visibility", args->visibility,
                 "Write the light's visibility per pixel (8-bit grey PNG, 255 lit, 0 shadowed or "
                 "facing away or background; fractions behind semi-transparent casters for rt "
                 "and dsm); the mask thresholds it at 0.5");
  app.add_option("--stats", args->stats, "Write the stats JSON");
  app.add_option("--size", args->size, "Image size WxH")->capture_default_str();
  add_view_flags(app, args->view);
  app.add_option(
         "--viz", args->viz,
         "Picture instead of the shaded image: overdraw (heat map "
         "of shadow-volume fragments), volumes (translucent), silhouette (hybrid: "
         "shadow map shadowed red / lit blue, volumes shadowed black / lit green), samples (izb: "
         "the samples' density in the light view, coloured by eye-view tile), tiles (asm: the "
         "level of the shadow-map tile each pixel looked up, coarse blue to fine red, darker "
         "where shadowed, tile edges black), visibility (the light's visibility in grey: dsm's "
         "deep "
         "shadow map lookups, rt's transmittance)")
      ->check(
          CLI::IsMember({"overdraw", "volumes", "silhouette", "samples", "tiles", "visibility"}));
  app.add_option("--shadow-map", args->shadow_map, "Shadow-map resolution (texels per side)")
      ->capture_default_str();
  add_method_flags(app, args->method_options);
  app.add_flag("--no-warmup", args->no_warmup,
               "Skip the untimed warm-up frame (times then include shader compilation)");
  app.add_flag("--json", args->json, "Print the stats as JSON instead of the summary");
  return [args] { return run_render(*args); };
}

}  // namespace tools
