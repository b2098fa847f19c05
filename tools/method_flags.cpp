// SPDX-License-Identifier: GPL-3.0-or-later
#include "method_flags.hpp"

#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

namespace tools {

namespace {

// An enum option as its names: parsed by name (anything else is refused with the list),
// shown as TEXT:{a,b,c}=default.
template <typename Enum>
CLI::Option* add_named(CLI::App& app, const std::string& flag, Enum& value,
                       std::vector<std::pair<std::string, Enum>> names, const std::string& help) {
  std::vector<std::string> shown;
  std::string current;
  for (const auto& [name, v] : names) {
    shown.push_back(name);
    if (v == value) current = name;
  }
  auto set = [&value, names](const std::string& given) {
    for (const auto& [name, v] : names) {
      if (name == given) value = v;
    }
  };
  return app.add_option_function<std::string>(flag, set, help)
      ->check(CLI::IsMember(shown))
      ->default_str(current);
}

}  // namespace

void add_method_flags(CLI::App& app, shadow::MethodOptions& options) {
  using shadow::CcClamping;
  using shadow::HybridMask;
  using shadow::IzbBackend;
  app.add_flag("--pcf", options.pcf, "Percentage-closer filtering for sm (3x3)");
  app.add_flag_function(
      "--hybrid-plain", [&options](int64_t) { options.hybrid_conservative = false; },
      "hybrid: classify with the plain shadow map only, as in the paper (fewer "
      "silhouette pixels; blockers thinner than a texel can be missed)");
  app.add_flag("--hybrid-gaps", options.hybrid_gaps,
               "hybrid: also leave light gaps thinner than a texel to the volumes (\"shadowed\" "
               "only where blockers cover a texel wholly): exact on lattices, but many more "
               "silhouette pixels");
  add_named(app, "--hybrid-mask", options.hybrid_mask,
            {{"auto", HybridMask::kAuto},
             {"compute", HybridMask::kCompute},
             {"stencil", HybridMask::kStencil}},
            "hybrid: how the volumes are confined to silhouette pixels: compute (test "
            "them there in compute passes), stencil (GL rasterizer under a stencil "
            "mask, plus the depth-bounds test where the driver has it), auto (stencil)");
  add_named(app, "--izb-backend", options.izb_backend,
            {{"gl", IzbBackend::kGl}, {"cpu", IzbBackend::kCpu}},
            "Where izb runs: gl (compute shaders) or cpu (TBB)");
  app.add_option("--izb-logical", options.izb_logical,
                 "izb logical grid cells per side (0: automatic from the image size)")
      ->check(CLI::Range(0, 8192))
      ->capture_default_str();
  app.add_option("--izb-physical", options.izb_physical,
                 "izb physical grid (list heads) per side (0: half the logical grid)")
      ->check(CLI::Range(0, 8192))
      ->capture_default_str();
  app.add_flag("--cc-light-culling", options.cc_light_culling,
               "cc: also cull casters hidden from the light (light-view occlusion queries; "
               "may miss sub-texel gaps)");
  add_named(app, "--cc", options.cc_clamping,
            {{"continuous", CcClamping::kContinuous},
             {"discrete", CcClamping::kDiscrete},
             {"both", CcClamping::kBoth}},
            "cc: clamping of the volumes: continuous (receivers' boxes), discrete "
            "(slicing planes through the eye, conservative), both (discrete within the "
            "continuous intervals)");
  app.add_option("--cc-leaf-triangles", options.cc_leaf_triangles,
                 "cc: triangles per k-d sub-object, the casters culled and clamped one by one "
                 "(smaller: tighter boxes, more volumes)")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  app.add_flag_function(
      "--cc-paper-bounds", [&options](int64_t) { options.cc_refined_bounds = false; },
      "cc: receivers in a volume by light-view rectangles and depths alone, volumes "
      "ending at constant light depths and slicing planes alone, as in the paper (by "
      "default also: no receiver for the volumes of its own convex blocker, nor for a "
      "small caster's when in front of all its light-facing planes; planar receivers "
      "count only where their plane can be seen and lit, less what convex blockers "
      "cover; volumes may end on a face of their receivers' box)");
  app.add_flag("--cc-zfail", options.cc_zfail,
               "cc: count every volume z-fail (by default the volumes of blockers that neither "
               "the eye nor its near plane can lie in are counted z-pass, without their near "
               "caps on the casters' lit faces and their caps at infinity: fewer triangles, "
               "the same mask)");
  app.add_option("--slices", options.cc_slices, "cc: slices of the discrete clamping")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--asm-memory", options.asm_memory_mb,
                 "asm: the tile cache's cap in MB (MiB) of 32-bit depth, 32x32 tiles of 4 KiB "
                 "each (0: the memory of sm's map at --shadow-map, 16 for one 2048x2048 map, "
                 "96 for a point light's 2048 cube)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            char* end = nullptr;
            const double mb = std::strtod(text.c_str(), &end);
            // Not a number: CLI11's conversion says so.
            return end == text.c_str() || mb == 0.0 || (mb >= 0.25 && mb <= 65536.0)
                       ? std::string()
                       : "0 (the shadow map's memory) or from 0.25 to 65536 MB, not " + text;
          },
          "0 or [0.25, 65536]"))
      ->capture_default_str();
  app.add_option("--asm-steps", options.asm_refine_steps,
                 "asm: refinement rounds per frame, one tree level each (0: until no pixel asks "
                 "for more or the cap is reached)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  app.add_option("--asm-texels-per-pixel", options.asm_texels_per_pixel,
                 "asm: texels a tile must have across a pixel's footprint before the pixel stops "
                 "asking for a finer one (the paper's rule: 1)")
      ->check(CLI::Range(0.125, 64.0))
      ->capture_default_str();
  app.add_option("--asm-boundary-texels", options.asm_boundary_texels,
                 "asm: texels per side a shadow boundary gets at least, whatever the pixels' "
                 "footprints, once their needs are met within the cap (0: footprints alone, "
                 "as in the paper)")
      ->check(CLI::Range(0.0, 32768.0))
      ->capture_default_str();
  app.add_option("--dsm-size", options.dsm_size,
                 "dsm: deep shadow map texels per side (per cube face for point lights); each "
                 "texel costs --dsm-samples squared light rays on the CPU")
      ->check(CLI::Range(16, 4096))
      ->capture_default_str();
  app.add_option("--dsm-samples", options.dsm_samples,
                 "dsm: samples per texel side: that many squared light rays per texel (one per "
                 "column, rows by the golden ratio), averaged into its visibility function")
      ->check(CLI::Range(1, 32))
      ->capture_default_str();
  app.add_option("--dsm-error", options.dsm_error,
                 "dsm: the compression's error bound on each texel's transmittance (Lokovic and "
                 "Veach's E; 0 keeps every step)")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
}

}  // namespace tools
