// SPDX-License-Identifier: GPL-3.0-or-later
// Sweep-and-prune per-frame update: geom::SweepAndPrune against Bullet's btAxisSweep3,
// bt32BitAxisSweep3 and btDbvtBroadphase on the same moving boxes, in the same run.
//
// Scene: N squares in the unit square of side 1/sqrt(N) (each overlaps about four others),
// each moving 0.1% of the world per frame along its own fixed direction, bouncing off the
// walls. Bullet gets the same rectangles as 3-D boxes with one shared z extent (the light's
// image plane is 2-D; a shared z costs Bullet's third axis no swaps). One iteration = one
// frame: every box updated, then the pair set brought up to date (commit() for us;
// setAabb for every proxy then calculateOverlappingPairs for Bullet).
// bt32BitAxisSweep3 at 100K is left out unless --sap_bench_all is given: inserting 100K
// proxies one by one takes minutes (about 181 s on this machine's reference run).
#include <btBulletCollisionCommon.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "geom/sweep_prune.hpp"

namespace {

bool g_all = false;

struct Movers {
  std::vector<float> x, y, vx, vy;
  float half = 0.0f;

  explicit Movers(size_t n) : x(n), y(n), vx(n), vy(n) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    half = 0.5f / std::sqrt(static_cast<float>(n));
    for (size_t i = 0; i < n; ++i) {
      x[i] = half + u(rng) * (1 - 2 * half);
      y[i] = half + u(rng) * (1 - 2 * half);
      const float a = u(rng) * 6.2831853f;
      vx[i] = 0.001f * std::cos(a);
      vy[i] = 0.001f * std::sin(a);
    }
  }
  void step() {
    for (size_t i = 0; i < x.size(); ++i) {
      x[i] += vx[i];
      y[i] += vy[i];
      if (x[i] < half || x[i] > 1 - half) vx[i] = -vx[i];
      if (y[i] < half || y[i] > 1 - half) vy[i] = -vy[i];
    }
  }
  // In a world of size `world`: Bullet is not scale-free (see kWorldFor).
  geom::Rect rect(size_t i, float world = 1.0f) const {
    return {world * (x[i] - half), world * (y[i] - half), world * (x[i] + half),
            world * (y[i] + half)};
  }
};

void BM_Shadowkit(benchmark::State& state) {
  const size_t n = static_cast<size_t>(state.range(0));
  Movers movers(n);
  geom::SweepAndPrune sap;
  std::vector<uint32_t> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = sap.add(movers.rect(i));
  sap.commit();
  size_t swaps = 0;
  for (auto _ : state) {
    movers.step();
    for (size_t i = 0; i < n; ++i) sap.update(ids[i], movers.rect(i));
    sap.commit();
    swaps += sap.last_stats().swaps;
    benchmark::DoNotOptimize(sap.pairs().data());
  }
  state.counters["pairs"] = static_cast<double>(sap.pairs().size());
  state.counters["swaps/frame"] =
      static_cast<double>(swaps) / static_cast<double>(state.iterations());
}

struct BulletWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::vector<btBroadphaseProxy*> proxies;
};

enum class Kind { kAxisSweep3, kAxis32, kDbvt };

// Each Bullet broadphase in the world size where it is fastest here: the axis sweeps in a
// unit world (measured 2.7x slower at size 1000), btDbvtBroadphase at size 1000, since it
// fattens every box by an absolute 0.05 (in a unit world that is more than a box at 10K and
// gives it 15x the true pairs). geom::SweepAndPrune does not care (floats, no margins).
float world_for(Kind kind) {
  return kind == Kind::kDbvt ? 1000.0f : 1.0f;
}

void BM_Bullet(benchmark::State& state, Kind kind) {
  const size_t n = static_cast<size_t>(state.range(0));
  if (kind == Kind::kAxisSweep3 && n > 16000) {
    state.SkipWithError("btAxisSweep3 holds at most 65535 handles (16-bit); see bt32BitAxisSweep3");
    return;
  }
  if (kind == Kind::kAxis32 && n > 50000 && !g_all) {
    state.SkipWithError("one-by-one insertion takes minutes; pass --sap_bench_all");
    return;
  }
  Movers movers(n);
  BulletWorld world;
  const float w = world_for(kind);
  const btVector3 lo(-0.1f * w, -0.1f * w, -0.1f * w), hi(1.1f * w, 1.1f * w, 1.1f * w);
  const unsigned short max_handles16 = static_cast<unsigned short>(std::min<size_t>(n + 2, 65534));
  switch (kind) {
    case Kind::kAxisSweep3:
      world.broadphase = std::make_unique<btAxisSweep3>(lo, hi, max_handles16);
      break;
    case Kind::kAxis32:
      world.broadphase = std::make_unique<bt32BitAxisSweep3>(lo, hi, static_cast<unsigned>(n + 2));
      break;
    case Kind::kDbvt:
      world.broadphase = std::make_unique<btDbvtBroadphase>();
      break;
  }
  world.proxies.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const geom::Rect r = movers.rect(i, w);
    world.proxies[i] = world.broadphase->createProxy(
        btVector3(r.min_x, r.min_y, 0.4f * w), btVector3(r.max_x, r.max_y, 0.6f * w), 0, nullptr,
        btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter, &world.dispatcher);
  }
  world.broadphase->calculateOverlappingPairs(&world.dispatcher);
  for (auto _ : state) {
    movers.step();
    for (size_t i = 0; i < n; ++i) {
      const geom::Rect r = movers.rect(i, w);
      world.broadphase->setAabb(world.proxies[i], btVector3(r.min_x, r.min_y, 0.4f * w),
                                btVector3(r.max_x, r.max_y, 0.6f * w), &world.dispatcher);
    }
    world.broadphase->calculateOverlappingPairs(&world.dispatcher);
  }
  state.counters["pairs"] =
      static_cast<double>(world.broadphase->getOverlappingPairCache()->getNumOverlappingPairs());
  for (btBroadphaseProxy* p : world.proxies) world.broadphase->destroyProxy(p, &world.dispatcher);
}

// Batch insertion of N boxes (one commit), which must not be quadratic.
void BM_ShadowkitInsert(benchmark::State& state) {
  const size_t n = static_cast<size_t>(state.range(0));
  Movers movers(n);
  for (auto _ : state) {
    geom::SweepAndPrune sap;
    for (size_t i = 0; i < n; ++i) sap.add(movers.rect(i));
    sap.commit();
    benchmark::DoNotOptimize(sap.pairs().data());
  }
}

void sizes(benchmark::internal::Benchmark* b) {
  b->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Shadowkit)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Bullet, btAxisSweep3, Kind::kAxisSweep3)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Bullet, bt32BitAxisSweep3, Kind::kAxis32)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Bullet, btDbvtBroadphase, Kind::kDbvt)->Apply(sizes);
BENCHMARK(BM_ShadowkitInsert)->Apply(sizes);

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--sap_bench_all") == 0) {
      g_all = true;
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
