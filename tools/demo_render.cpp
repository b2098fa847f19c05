// SPDX-License-Identifier: GPL-3.0-or-later
#include "demo_render.hpp"

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "geom/io.hpp"
#include "geom/prepared.hpp"
#include "geom/scene_writer.hpp"
#include "samples/scenes.hpp"
#include "shadow/context.hpp"
#include "shadow/image.hpp"
#include "shadow/method.hpp"
#include "shadow/renderer.hpp"

namespace tools {
namespace {

int fail(const geom::Error& error) {
  std::fprintf(stderr, "shadowkit demo: %s\n", error.to_string().c_str());
  return kExitBadInput;
}

struct MethodRow {
  std::string method;
  shadow::Stats stats;
  shadow::Mask mask;
};

}  // namespace

int run_render_demo(const RenderDemoOptions& options) {
  namespace fs = std::filesystem;
  const fs::path scene_path = options.out_dir / "cage.gltf";
  const fs::path prepared_path = options.out_dir / "cage.prepared.glb";

  std::printf("\n5. shadowkit scene cage -o %s\n", scene_path.c_str());
  if (geom::Status s = geom::save_scene(samples::make_cage(), scene_path); !s)
    return fail(s.error());

  std::printf("6. shadowkit prep %s -o %s\n", scene_path.c_str(), prepared_path.c_str());
  geom::Result<geom::Scene> scene = geom::load(scene_path);
  if (!scene) return fail(scene.error());
  geom::Result<geom::PreparedScene> prepared = geom::prepare(*scene);
  if (!prepared) return fail(prepared.error());
  if (geom::Status s = geom::write_prepared(*prepared, prepared_path); !s) return fail(s.error());

  geom::Result<geom::PreparedScene> loaded =
      geom::read_prepared(prepared_path, {.images = geom::ImageData::kDecoded});
  if (!loaded) return fail(loaded.error());
  geom::Result<shadow::Context> context = shadow::Context::create();
  if (!context) return fail(context.error());
  geom::Result<shadow::Renderer> renderer = shadow::Renderer::create(*context, *loaded);
  if (!renderer) return fail(renderer.error());
  for (const std::string& warning : renderer->warnings()) {
    std::printf("   warning: %s\n", warning.c_str());
  }
  geom::Result<shadow::Frame> frame =
      shadow::make_frame(loaded->scene, {.width = options.width, .height = options.height});
  if (!frame) return fail(frame.error());

  std::printf("7. shadowkit render %s --method M for every method, %dx%d -> %s/\n",
              prepared_path.c_str(), options.width, options.height, options.out_dir.c_str());
  std::vector<MethodRow> rows;
  for (const shadow::MethodEntry& entry : shadow::methods()) {
    // The first frame of a method compiles its shaders on llvmpipe: render twice, time the second.
    geom::Result<shadow::RenderResult> result = geom::Error{};
    for (int pass = 0; pass < 2; ++pass) {
      result = renderer->render(*frame, {.method = entry.name});
      if (!result) return fail(result.error());
    }
    const fs::path image_path = options.out_dir / ("cage." + std::string(entry.name) + ".png");
    const fs::path mask_path = options.out_dir / ("cage." + std::string(entry.name) + ".mask.png");
    if (geom::Status s = shadow::write_png(result->image, image_path); !s) return fail(s.error());
    if (geom::Status s = shadow::write_png(result->mask, mask_path); !s) return fail(s.error());
    rows.push_back({entry.name, result->stats, result->mask});
  }

  const MethodRow* reference = nullptr;
  for (const MethodRow& row : rows) {
    if (row.method == "rt") reference = &row;
  }
  std::printf("\n  %-12s %10s %10s %18s\n", "method", "GPU ms", "overdraw", "differing from rt");
  for (const MethodRow& row : rows) {
    std::string differing = "-";
    if (reference != nullptr) {
      geom::Result<shadow::Comparison> c =
          shadow::compare(shadow::to_image(row.mask), shadow::to_image(reference->mask));
      if (!c) return fail(c.error());
      char text[64];
      std::snprintf(text, sizeof text, "%zu (%.3f%%)", c->differing_count, c->differing_percent());
      differing = text;
    }
    std::printf("  %-12s %10.1f %10.2f %18s\n", row.method.c_str(), row.stats.gpu_total_ms(),
                row.stats.overdraw(), differing.c_str());
  }
  std::printf("\n  Images and masks: %s/cage.<method>.png and cage.<method>.mask.png\n",
              options.out_dir.c_str());
  return kExitOk;
}

}  // namespace tools
