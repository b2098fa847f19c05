// SPDX-License-Identifier: GPL-3.0-or-later
// How fast `render` gets to its first frame from a raw glTF and from the same model
// prepared (`shadowkit prep`): reading the file, then Renderer::create (which prepares the
// raw scene in memory: validation, closed parts, adjacency, k-d split, and uploads). The
// raw run is the baseline; read the prepared/raw ratio. The models are the corpus's
// largest ($SHADOWKIT_CORPUS or ../shared/corpus), prepared once into a temporary folder.
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "geom/io.hpp"
#include "geom/prepared.hpp"
#include "shadow/context.hpp"
#include "shadow/renderer.hpp"
#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

const geom::LoadOptions kDecoded{.images = geom::ImageData::kDecoded};

shadow::Context& context() {
  static geom::Result<shadow::Context> made = shadow::Context::create();
  if (!made) std::abort();
  return *made;
}

void raw(benchmark::State& state, fs::path gltf) {
  for (auto _ : state) {
    geom::Result<geom::Scene> scene = geom::load(gltf, kDecoded);
    geom::Result<shadow::Renderer> renderer = shadow::Renderer::create(context(), *scene);
    if (!renderer) state.SkipWithError(renderer.error().to_string().c_str());
    benchmark::DoNotOptimize(renderer->blocker_count());
  }
}

void prepared(benchmark::State& state, fs::path glb) {
  for (auto _ : state) {
    geom::Result<geom::PreparedScene> scene = geom::read_prepared(glb, kDecoded);
    if (!scene) state.SkipWithError(scene.error().to_string().c_str());
    geom::Result<shadow::Renderer> renderer = shadow::Renderer::create(context(), *scene);
    if (!renderer) state.SkipWithError(renderer.error().to_string().c_str());
    benchmark::DoNotOptimize(renderer->blocker_count());
  }
}

// The model prepared into the temporary folder (once per process).
fs::path prepare_once(const fs::path& gltf, const fs::path& dir) {
  const fs::path glb = dir / (gltf.stem().string() + ".prepared.glb");
  geom::Result<geom::Scene> scene = geom::load(gltf, kDecoded);
  if (!scene) std::abort();
  geom::Result<geom::PreparedScene> p = geom::prepare(*scene);
  if (!p || !geom::write_prepared(*p, glb).ok()) std::abort();
  return glb;
}

const bool kRegistered = [] {
  const std::optional<fs::path> corpus = testing_support::corpus_dir();
  if (!corpus) return false;
  const fs::path dir = testing_support::make_temp_dir("startup-bench");
  for (const char* model : {"ReciprocatingSaw", "2CylinderEngine", "FlightHelmet"}) {
    const fs::path gltf = *corpus / "gltf" / model / (std::string(model) + ".gltf");
    if (!fs::exists(gltf)) continue;
    const fs::path glb = prepare_once(gltf, dir);
    benchmark::RegisterBenchmark((std::string("raw/") + model).c_str(), raw, gltf)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark((std::string("prepared/") + model).c_str(), prepared, glb)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
