// SPDX-License-Identifier: GPL-3.0-or-later
// A shadow method: one small interface, one file per method in src/methods/, one table.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "geom/error.hpp"
#include "shadow/stats.hpp"

namespace shadow {

// Renderer internals a method works on (src/gpu_scene.hpp, src/frame_context.hpp): the
// uploaded scene with its blockers, and one frame's G-buffer, matrices and pass timer.
class GpuScene;
class FrameContext;

enum class Viz {
  kNone,
  kOverdraw,  // heat map of shadow-volume fragments per pixel (Chan-Durand Fig. 10a)
  kVolumes,   // the shadow volumes drawn translucent over the shaded image
};

// Options every method receives; a method reads the ones that concern it.
struct MethodOptions {
  int shadow_map_size = 2048;   // texels per side (per cube face for point lights)
  bool pcf = false;             // 3x3 percentage-closer filtering (the mask thresholds at 0.5)
  float bias_slope = 2.0f;      // glPolygonOffset factor while drawing the shadow map
  float bias_units = 4.0f;      // glPolygonOffset units
  bool count_fragments = true;  // run the untimed counting passes for sv_fragments & co.
  Viz viz = Viz::kNone;
};

// Dispatch happens once per frame, so a virtual interface is plenty (STYLE.md point 4).
class Method {
 public:
  virtual ~Method() = default;
  // Once per scene, before any frame: build what the method keeps (programs, buffers).
  // Errors: a shader that does not compile on this driver, a missing GL feature.
  virtual geom::Status prepare(const GpuScene& scene) = 0;
  // One frame. The renderer has drawn the G-buffer (depth, stencil cleared to 0); the
  // method decides visibility and calls ctx.resolve(...) exactly once, which writes the
  // shaded image and the mask. It adds its passes' timings and counters to `stats`.
  virtual geom::Status render(FrameContext& ctx, Stats& stats) = 0;
};

// One row of the method table (src/methods/registry.cpp). The CLI's --method, its help,
// the tests and the benchmarks iterate methods().
struct MethodEntry {
  const char* name;     // "sm", "sv-zpass", "sv-zfail", "rt", ...
  const char* summary;  // one line
  std::unique_ptr<Method> (*create)(const MethodOptions& options);
};

std::span<const MethodEntry> methods();

// The entry called `name`, or nullptr.
const MethodEntry* find_method(std::string_view name);

// "sm, sv-zpass, sv-zfail, rt": for help texts and unknown-name errors.
std::string method_names();

}  // namespace shadow
