// SPDX-License-Identifier: GPL-3.0-or-later
// Validation speed. Topology (weld + everything but self-intersections) on generated tori of
// 1M and 4M triangles and on the largest corpus meshes, reported as triangles/s on one core;
// our exact self-intersection count against CGAL's PMP::does_self_intersect() on a
// Surface_mesh built from the same welded mesh, reported as a ratio at the end of the run.
// The CGAL baseline needs a mesh CGAL accepts as a polygon mesh; others show only ours.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <benchmark/benchmark.h>

#include "cgal/self_intersections.hpp"
#include "geom/io.hpp"
#include "geom/validate.hpp"
#include "geom/weld.hpp"
#include "test_meshes.hpp"

namespace {

namespace fs = std::filesystem;
namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

std::optional<fs::path> corpus_dir() {
  if (const char* env = std::getenv("SHADOWKIT_CORPUS"); env && *env) return fs::path(env);
  const fs::path beside = fs::path(SHADOWKIT_SOURCE_DIR) / ".." / "shared" / "corpus";
  if (fs::is_directory(beside)) return beside;
  return std::nullopt;
}

struct BenchMesh {
  std::string name;
  geom::Mesh raw;                     // as loaded: what the topology benchmark sees
  geom::Mesh welded;                  // what both self-intersection tests see
  std::vector<uint8_t> degenerate;    // left out of ours, as validate() does
  std::unique_ptr<SurfaceMesh> cgal;  // null when CGAL would not take the soup
};

std::unique_ptr<SurfaceMesh> to_surface_mesh(const geom::Mesh& mesh) {
  std::vector<Kernel::Point_3> points;
  points.reserve(mesh.positions.size());
  for (const glm::dvec3& p : mesh.positions) points.emplace_back(p.x, p.y, p.z);
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(mesh.face_count());
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    faces.push_back({mesh.indices[3 * f], mesh.indices[3 * f + 1], mesh.indices[3 * f + 2]});
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces)) return nullptr;
  auto sm = std::make_unique<SurfaceMesh>();
  PMP::polygon_soup_to_polygon_mesh(points, faces, *sm);
  return sm;
}

BenchMesh make_bench_mesh(std::string name, const geom::Mesh& mesh) {
  BenchMesh b;
  b.name = std::move(name);
  b.raw = mesh;
  b.welded = geom::weld(mesh).mesh;
  // Degenerate faces as validate() finds them (repeated index or exactly collinear corners):
  // ours leaves them out; CGAL's test stops at the first one, so those meshes get no baseline.
  b.degenerate.assign(b.welded.face_count(), 0);
  bool any = false;
  for (size_t f = 0; f < b.welded.face_count(); ++f) {
    const uint32_t* v = &b.welded.indices[3 * f];
    const glm::dvec3 &p = b.welded.positions[v[0]], &q = b.welded.positions[v[1]],
                     &r = b.welded.positions[v[2]];
    b.degenerate[f] =
        v[0] == v[1] || v[1] == v[2] || v[0] == v[2] ||
        CGAL::collinear(Kernel::Point_3(p.x, p.y, p.z), Kernel::Point_3(q.x, q.y, q.z),
                        Kernel::Point_3(r.x, r.y, r.z));
    any = any || b.degenerate[f];
  }
  if (!any) b.cgal = to_surface_mesh(b.welded);
  return b;
}

std::vector<std::unique_ptr<BenchMesh>>& meshes() {
  static std::vector<std::unique_ptr<BenchMesh>> all;
  return all;
}

// Real times of the last run per benchmark name, for the ratios printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration)
        times_[run.benchmark_name()] = run.GetAdjustedRealTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf(
        "\nself-intersection time, ours / CGAL does_self_intersect (same mesh, same run):\n");
    for (const auto& [name, cgal] : times_) {
      const std::string prefix = "BM_CgalDoesSelfIntersect/";
      if (name.rfind(prefix, 0) != 0) continue;
      const std::string mesh = name.substr(prefix.size());
      for (const char* ours : {"BM_OursSelfIntersections/", "BM_OursSelfIntersectionsParallel/"}) {
        auto it = times_.find(ours + mesh);
        if (it != times_.end()) {
          std::printf("  %-40s %-34s %.3f\n", mesh.c_str(), ours, it->second / cgal);
        }
      }
    }
  }

 private:
  std::map<std::string, double> times_;
};

void BM_Topology(benchmark::State& state, const geom::Mesh* mesh) {
  for (auto _ : state) {
    geom::ValidationReport report = geom::validate(*mesh, {.self_intersections = false});
    benchmark::DoNotOptimize(report);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * mesh->face_count()));
  state.counters["triangles"] = static_cast<double>(mesh->face_count());
}

void BM_Ours(benchmark::State& state, const BenchMesh* mesh, bool parallel) {
  size_t pairs = 0;
  for (auto _ : state) {
    pairs = geom::detail::count_self_intersections(mesh->welded.positions, mesh->welded.indices,
                                                   mesh->degenerate, 5, parallel)
                .pair_count;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * mesh->welded.face_count()));
  state.counters["pairs"] = static_cast<double>(pairs);
}

void BM_Cgal(benchmark::State& state, const BenchMesh* mesh) {
  bool intersects = false;
  for (auto _ : state) {
    intersects = PMP::does_self_intersect(*mesh->cgal);
    benchmark::DoNotOptimize(intersects);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * mesh->welded.face_count()));
  state.counters["intersects"] = intersects ? 1 : 0;
}

// Our pair count must equal PMP::self_intersections() where CGAL can run at all.
void BM_CheckPairCountsAgree(benchmark::State& state, const BenchMesh* mesh) {
  size_t ours = 0, theirs = 0;
  for (auto _ : state) {
    ours = geom::detail::count_self_intersections(mesh->welded.positions, mesh->welded.indices,
                                                  mesh->degenerate, 0, true)
               .pair_count;
    std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
    PMP::self_intersections<CGAL::Parallel_if_available_tag>(*mesh->cgal,
                                                             std::back_inserter(pairs));
    theirs = pairs.size();
  }
  state.counters["ours"] = static_cast<double>(ours);
  state.counters["cgal"] = static_cast<double>(theirs);
  if (ours != theirs) state.SkipWithError("self-intersection pair counts differ from CGAL's");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);

  static const geom::Mesh torus_1m = geom::test::make_torus(1000, 500);   // 1M triangles
  static const geom::Mesh torus_4m = geom::test::make_torus(2000, 1000);  // 4M triangles
  benchmark::RegisterBenchmark("BM_Topology/torus_1M", BM_Topology, &torus_1m)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_Topology/torus_4M", BM_Topology, &torus_4m)
      ->Unit(benchmark::kMillisecond);

  meshes().push_back(
      std::make_unique<BenchMesh>(make_bench_mesh("torus_1M", geom::test::make_torus(1000, 500))));
  if (const std::optional<fs::path> dir = corpus_dir()) {
    for (const char* file :
         {"common3d/stanford-bunny.obj", "common3d/igea.ply", "common3d/ogre.obj",
          "common3d/nefertiti.obj", "common3d/beast.obj", "common3d/horse.ply"}) {
      geom::Result<geom::Scene> scene = geom::load(*dir / file);
      if (!scene.ok() || scene->meshes.empty()) {
        std::fprintf(stderr, "skipping %s: %s\n", file,
                     scene.ok() ? "no mesh" : scene.error().to_string().c_str());
        continue;
      }
      meshes().push_back(std::make_unique<BenchMesh>(
          make_bench_mesh(fs::path(file).filename().string(), scene->meshes[0])));
    }
  } else {
    std::fprintf(stderr, "corpus not found (set SHADOWKIT_CORPUS): generated meshes only\n");
  }
  for (const auto& mesh : meshes()) {
    const BenchMesh* m = mesh.get();
    if (m->name != "torus_1M") {
      benchmark::RegisterBenchmark(("BM_Topology/" + m->name).c_str(), BM_Topology, &m->raw)
          ->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark(("BM_OursSelfIntersections/" + m->name).c_str(), BM_Ours, m, false)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_OursSelfIntersectionsParallel/" + m->name).c_str(), BM_Ours,
                                 m, true)
        ->Unit(benchmark::kMillisecond);
    if (m->cgal) {
      benchmark::RegisterBenchmark(("BM_CgalDoesSelfIntersect/" + m->name).c_str(), BM_Cgal, m)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_CheckPairCountsAgree/" + m->name).c_str(),
                                   BM_CheckPairCountsAgree, m)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
    } else {
      std::fprintf(stderr, "%s: not a polygon mesh for CGAL, no baseline\n", m->name.c_str());
    }
  }

  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
