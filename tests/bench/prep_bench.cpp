// SPDX-License-Identifier: GPL-3.0-or-later
// Precomputation for shadow volumes, each against a baseline in the same run:
// - edge adjacency (triangles/s) on closed tori of 1M and 4M triangles, in grid vertex order
//   and with shuffled vertex ids (no locality), against a std::unordered_map of edges;
// - silhouette extraction and infinite shadow-volume geometry per light on 1M triangles;
// - k-d subdivision of 1M triangles (median and SAH, leaves of 4096) against Embree's
//   rtcCommitScene with RTC_BUILD_QUALITY_MEDIUM on the same triangles.
// Compare the rows' times directly: same machine, same process, same meshes. "Time" is wall
// time, "CPU" the whole process's CPU time (all threads): on a loaded shared machine the
// latter is the steadier of the two.
#include <embree3/rtcore.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <unordered_map>

#include <benchmark/benchmark.h>

#include "../geom/prep_test_meshes.hpp"
#include "geom/adjacency.hpp"
#include "geom/kd_split.hpp"
#include "geom/shadow_volume.hpp"
#include "geom/silhouette.hpp"

namespace {

// Torus with 2 * nu * nv triangles; nu = 2 nv keeps the triangles near-equilateral.
const geom::Mesh& torus_of(int64_t triangles, bool shuffled) {
  static std::unordered_map<int64_t, geom::Mesh> cache;
  const int64_t key = triangles * 2 + (shuffled ? 1 : 0);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const uint32_t nv = uint32_t(std::lround(std::sqrt(double(triangles) / 4.0)));
  geom::Mesh m = prep_test::torus(2 * nv, nv);
  if (shuffled) {
    std::vector<uint32_t> perm(m.vertex_count());
    std::iota(perm.begin(), perm.end(), 0u);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(1));
    std::vector<glm::dvec3> positions(m.vertex_count());
    for (size_t v = 0; v < perm.size(); ++v) positions[perm[v]] = m.positions[v];
    m.positions = std::move(positions);
    for (uint32_t& i : m.indices) i = perm[i];
  }
  return cache.emplace(key, std::move(m)).first->second;
}

const geom::EdgeAdjacency& adjacency_of(const geom::Mesh& m) {
  static std::unordered_map<const geom::Mesh*, geom::EdgeAdjacency> cache;
  auto it = cache.find(&m);
  if (it != cache.end()) return it->second;
  return cache.emplace(&m, std::move(geom::build_edge_adjacency(m).value())).first->second;
}

void BM_Adjacency(benchmark::State& state) {
  const geom::Mesh& m = torus_of(state.range(0), state.range(1) != 0);
  for (auto _ : state) {
    auto adj = geom::build_edge_adjacency(m);
    if (!adj.ok()) state.SkipWithError("adjacency failed");
    benchmark::DoNotOptimize(adj->edges.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(m.face_count()));
  state.counters["triangles"] = double(m.face_count());
}

// The baseline the issue quotes (about 2M triangles/s): one hash-map entry per undirected edge.
void BM_AdjacencyHashMapBaseline(benchmark::State& state) {
  const geom::Mesh& m = torus_of(state.range(0), state.range(1) != 0);
  for (auto _ : state) {
    std::unordered_map<uint64_t, uint32_t> first_half;  // (min, max) -> edge id
    first_half.reserve(m.indices.size() / 2);
    std::vector<geom::Edge> edges;
    edges.reserve(m.indices.size() / 2);
    std::vector<uint32_t> face_edges(m.indices.size());
    for (uint32_t h = 0; h < m.indices.size(); ++h) {
      const uint32_t a = m.indices[h], b = m.indices[h % 3 == 2 ? h - 2 : h + 1];
      const uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      auto [it, inserted] = first_half.try_emplace(key, uint32_t(edges.size()));
      if (inserted)
        edges.push_back({a, b, h / 3, geom::kNoFace});
      else
        edges[it->second].face1 = h / 3;
      face_edges[h] = it->second;
    }
    benchmark::DoNotOptimize(edges.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(m.face_count()));
}

glm::dvec4 bench_light(int i) {
  const double a = 0.37 * i;
  return {3.0 * std::cos(a), 3.0 * std::sin(a), 1.5, 1.0};
}

void BM_Silhouette(benchmark::State& state) {
  const geom::Mesh& m = torus_of(state.range(0), false);
  const geom::EdgeAdjacency& adj = adjacency_of(m);
  int i = 0;
  size_t edges = 0;
  for (auto _ : state) {
    auto s = geom::find_silhouette(m, adj, bench_light(i++));
    edges = s.edges.size();
    benchmark::DoNotOptimize(s.edges.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(m.face_count()));
  state.counters["silhouette_edges"] = double(edges);
}

void BM_ShadowVolume(benchmark::State& state) {
  const geom::Mesh& m = torus_of(state.range(0), false);
  const geom::EdgeAdjacency& adj = adjacency_of(m);
  int i = 0;
  for (auto _ : state) {
    const glm::dvec4 light = bench_light(i++);
    auto s = geom::find_silhouette(m, adj, light);
    auto v = geom::build_shadow_volume(m, adj, s, light);
    benchmark::DoNotOptimize(v.positions.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(m.face_count()));
}

void BM_KdSplit(benchmark::State& state) {
  const geom::Mesh& m = torus_of(state.range(0), false);
  const geom::EdgeAdjacency& adj = adjacency_of(m);
  const auto method =
      state.range(1) == 0 ? geom::KdSplitMethod::kMedian : geom::KdSplitMethod::kSah;
  size_t count = 0;
  for (auto _ : state) {
    auto split = geom::kd_split(m, adj, {.max_leaf_triangles = 4096, .method = method});
    count = split.sub_objects.size();
    benchmark::DoNotOptimize(split.sub_objects.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(m.face_count()));
  state.counters["sub_objects"] = double(count);
}

// The whole prep path for one object: adjacency, then the split.
void BM_AdjacencyPlusKdSplit(benchmark::State& state) {
  const geom::Mesh& m = torus_of(state.range(0), false);
  for (auto _ : state) {
    auto adj = geom::build_edge_adjacency(m);
    auto split = geom::kd_split(m, *adj, {.max_leaf_triangles = 4096});
    benchmark::DoNotOptimize(split.sub_objects.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(m.face_count()));
}

// Embree's BVH build of the same triangles (float vertices, as Embree takes them). The
// buffers are filled outside the timed region; the timed part is rtcCommitScene.
void BM_EmbreeBvhMedium(benchmark::State& state) {
  const geom::Mesh& m = torus_of(state.range(0), false);
  RTCDevice device = rtcNewDevice(nullptr);
  for (auto _ : state) {
    state.PauseTiming();
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_MEDIUM);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), m.vertex_count()));
    for (size_t v = 0; v < m.vertex_count(); ++v)
      for (int c = 0; c < 3; ++c) vertices[3 * v + c] = float(m.positions[v][c]);
    auto* indices = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(uint32_t), m.face_count()));
    std::copy(m.indices.begin(), m.indices.end(), indices);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    state.ResumeTiming();
    rtcCommitScene(scene);
    state.PauseTiming();
    rtcReleaseScene(scene);
    state.ResumeTiming();
  }
  rtcReleaseDevice(device);
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(m.face_count()));
}

constexpr int64_t k1M = 1 << 20;
constexpr int64_t k4M = 4 << 20;

BENCHMARK(BM_Adjacency)
    ->ArgNames({"tris", "shuffled"})
    ->Args({k1M, 0})
    ->Args({k1M, 1})
    ->Args({k4M, 0})
    ->Args({k4M, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_AdjacencyHashMapBaseline)
    ->ArgNames({"tris", "shuffled"})
    ->Args({k1M, 0})
    ->Args({k1M, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_Silhouette)
    ->ArgName("tris")
    ->Arg(k1M)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_ShadowVolume)
    ->ArgName("tris")
    ->Arg(k1M)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_KdSplit)
    ->ArgNames({"tris", "sah"})
    ->Args({k1M, 0})
    ->Args({k1M, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_AdjacencyPlusKdSplit)
    ->ArgName("tris")
    ->Arg(k1M)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_EmbreeBvhMedium)
    ->ArgName("tris")
    ->Arg(k1M)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
