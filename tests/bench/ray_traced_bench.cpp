// SPDX-License-Identifier: GPL-3.0-or-later
// The Embree reference on the sample scenes at 1024x768 (overview camera, the scene's own
// light): primary rays (trace_primary) against shadow rays (trace_shadow_mask), each
// including its BVH build (measured alone as build/SCENE). The primary pass is the
// baseline: the shadow pass's time per scene is reported next to it, so the ratio is what
// to read across machines.
#include <string>

#include <benchmark/benchmark.h>

#include "samples/scenes.hpp"
#include "shadow/ray_traced.hpp"

namespace {

constexpr int kWidth = 1024, kHeight = 768;

void primary(benchmark::State& state, const samples::SceneEntry* entry) {
  const geom::Scene scene = entry->make(std::nullopt);
  for (auto _ : state) {
    shadow::SurfaceBuffer surface = shadow::trace_primary(scene, scene.cameras[0], kWidth, kHeight);
    benchmark::DoNotOptimize(surface.covered.data());
  }
}

// The BVH build alone (one primary ray): what both passes pay before tracing.
void build(benchmark::State& state, const samples::SceneEntry* entry) {
  const geom::Scene scene = entry->make(std::nullopt);
  for (auto _ : state) {
    shadow::SurfaceBuffer surface = shadow::trace_primary(scene, scene.cameras[0], 1, 1);
    benchmark::DoNotOptimize(surface.covered.data());
  }
}

void shadow_mask(benchmark::State& state, const samples::SceneEntry* entry) {
  const geom::Scene scene = entry->make(std::nullopt);
  const shadow::SurfaceBuffer surface =
      shadow::trace_primary(scene, scene.cameras[0], kWidth, kHeight);
  size_t shadowed = 0;
  for (auto _ : state) {
    shadow::Mask mask = shadow::trace_shadow_mask(scene, scene.lights[0], surface);
    shadowed = 0;
    for (uint8_t v : mask.pixels) shadowed += v == shadow::kMaskShadowed;
    benchmark::DoNotOptimize(mask.pixels.data());
  }
  state.counters["shadowed_pixels"] = static_cast<double>(shadowed);
}

const bool kRegistered = [] {
  for (const samples::SceneEntry& entry : samples::scenes()) {
    benchmark::RegisterBenchmark((std::string("build/") + entry.name).c_str(), build, &entry)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark((std::string("primary/") + entry.name).c_str(), primary, &entry)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark((std::string("shadow/") + entry.name).c_str(), shadow_mask, &entry)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
