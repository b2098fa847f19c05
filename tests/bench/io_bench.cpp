// SPDX-License-Identifier: GPL-3.0-or-later
// geom::load against CGAL::IO::read_polygon_soup on the same files: the largest corpus
// meshes and a generated 1M-triangle mesh written as OBJ, binary PLY and binary STL.
// Prints, after the runs, the ratio CGAL time / geom time per file (> 1: we are faster).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include "geom/io.hpp"

namespace fs = std::filesystem;

namespace {

fs::path corpus_dir() {
  if (const char* env = std::getenv("SHADOWKIT_CORPUS"); env && *env) return env;
  return fs::path(SHADOWKIT_SOURCE_DIR) / ".." / "shared" / "corpus";
}

// A wavy 708 x 708 grid: 1,000,000+ triangles with non-trivial double coordinates.
geom::Mesh generated_mesh() {
  constexpr uint32_t n = 708;
  geom::Mesh m;
  m.name = "grid";
  for (uint32_t j = 0; j <= n; ++j) {
    for (uint32_t i = 0; i <= n; ++i) {
      const double x = i / double(n), y = j / double(n);
      m.positions.push_back({x, y, 0.05 * std::sin(17.0 * x) * std::cos(13.0 * y)});
    }
  }
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  }
  return m;
}

// CPU time per iteration: on a shared, loaded machine wall time mostly measures the queue.
struct Times {
  double geom = 0, cgal = 0;
};
std::map<std::string, Times> g_times;

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const std::string name = r.benchmark_name();
      const double t = r.GetAdjustedCPUTime();
      const auto slash = name.find('/', 5);
      const std::string file = name.substr(slash + 1);
      (name.rfind("load/geom/", 0) == 0 ? g_times[file].geom : g_times[file].cgal) = t;
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

void bench_geom(benchmark::State& state, const fs::path& path) {
  size_t faces = 0;
  for (auto _ : state) {
    auto scene = geom::load(path);
    if (!scene.ok()) {
      state.SkipWithError(scene.error().to_string().c_str());
      return;
    }
    faces = scene->meshes[0].face_count();
    benchmark::DoNotOptimize(scene->meshes[0].indices.data());
  }
  state.counters["faces"] = static_cast<double>(faces);
  state.counters["faces/s"] =
      benchmark::Counter(static_cast<double>(faces), benchmark::Counter::kIsIterationInvariantRate);
}

void bench_cgal(benchmark::State& state, const fs::path& path) {
  size_t faces = 0;
  for (auto _ : state) {
    std::vector<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3> points;
    std::vector<std::vector<std::size_t>> polygons;
    if (!CGAL::IO::read_polygon_soup(path.string(), points, polygons)) {
      state.SkipWithError("CGAL::IO::read_polygon_soup failed");
      return;
    }
    faces = polygons.size();
    benchmark::DoNotOptimize(polygons.data());
  }
  state.counters["polygons"] = static_cast<double>(faces);
  state.counters["polygons/s"] =
      benchmark::Counter(static_cast<double>(faces), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path corpus = corpus_dir();
  std::vector<fs::path> files;
  for (const char* rel :
       {"common3d/ogre.obj", "common3d/beast.obj", "common3d/nefertiti.obj", "common3d/horse.ply",
        "trimesh/counter.unitsmm.STL", "trimesh/ADIS16480.STL"}) {
    if (fs::exists(corpus / rel)) files.push_back(corpus / rel);
  }
  const fs::path tmp = fs::temp_directory_path() / "shadowkit_bench_io";
  fs::create_directories(tmp);
  const geom::Mesh grid = generated_mesh();
  for (const char* name : {"grid1M.obj", "grid1M.ply", "grid1M.stl"}) {
    const geom::Status s = geom::save_mesh(grid, tmp / name);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.error().to_string().c_str());
      return 1;
    }
    files.push_back(tmp / name);
  }
  for (const fs::path& f : files) {
    const std::string label = f.filename().string();
    benchmark::RegisterBenchmark(("load/geom/" + label).c_str(), bench_geom, f)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("load/cgal/" + label).c_str(), bench_cgal, f)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf(
      "\nCGAL read_polygon_soup CPU time / geom::load CPU time (> 1: geom::load is faster):\n");
  for (const auto& [file, t] : g_times) {
    if (t.geom > 0 && t.cgal > 0)
      std::printf("  %-28s %7.2fx  (geom %.1f ms, CGAL %.1f ms CPU)\n", file.c_str(),
                  t.cgal / t.geom, t.geom, t.cgal);
  }
  fs::remove_all(tmp);
  benchmark::Shutdown();
  return 0;
}
