// Fiber generator benchmarks (docs/performance.md, "Fiber generator"): generating the example aster
// and a 300-fiber x 30 um network, and the cost of sampling a fiber (the lattice's hot path).
#include "core/parallel.h"
#include "fiber/network.h"
#include "model/model.h"
#include "scene/scene_io.h"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace tubule {
namespace {

// Arg: worker threads (1: the CPU time is then the whole work; 2: the 2-core machine).
void BM_AsterScene(benchmark::State& state) {
  ThreadLimit limit(static_cast<int>(state.range(0)));
  Scene scene = read_scene_file(std::filesystem::path(TUBULE_SOURCE_DIR) / "scenes/aster.toml").scene;
  Compartment cell = make_compartment(scene.cell->compartment, {});
  std::size_t fibers = 0;
  for (auto _ : state) {
    FiberNetwork net = build_fiber_network(*scene.fibers, cell, static_cast<std::uint64_t>(scene.scene.seed));
    fibers = net.fibers.size();
    benchmark::DoNotOptimize(net.fibers.data());
  }
  state.counters["fibers"] = static_cast<double>(fibers);
}
BENCHMARK(BM_AsterScene)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Network300x30um(benchmark::State& state) {
  ThreadLimit limit(static_cast<int>(state.range(0)));
  FiberNetworkParams p;
  p.count = 300;
  p.max_length_um = 30.0;
  p.persistence_length_um = 30.0;
  p.step_um = 0.5;
  p.origin = CentrosomeParams{-8.0, 0.0, 0.0, 0.25};
  // A 60 x 40 x 12 um cell with a nucleus: room for 30 um fibers, with walls to deflect them.
  Compartment cell(Compartment::Shell{{DVec3(0.0), DVec3(30e3, 20e3, 6e3)}, {DVec3(6e3, 0, 0), DVec3(7e3, 6e3, 4e3)}});
  for (auto _ : state) {
    FiberNetwork net = build_fiber_network(p, cell, 1);
    benchmark::DoNotOptimize(net.fibers.data());
  }
  state.counters["fiber_um"] = 300.0 * 30.0;
}
BENCHMARK(BM_Network300x30um)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

Fiber bench_fiber(bool moving) {
  FiberNetworkParams p;
  p.count = 1;
  p.max_length_um = 30.0;
  if (moving) p.motion.amplitude_um = 0.3;
  Fiber f = build_fiber_network(p, Compartment(), 9).fibers.at(0);
  return f;
}

// One sample per iteration at a pseudo-random arc length (as the lattice visits rows).
void BM_FiberSample(benchmark::State& state) {
  Fiber f = bench_fiber(false);
  double s = 0.0, step = 8.1 * 13.0 + 0.37;
  for (auto _ : state) {
    s += step;
    if (s > f.length_nm()) s -= f.length_nm();
    benchmark::DoNotOptimize(f.sample(s));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FiberSample);

void BM_FiberSampleMoving(benchmark::State& state) {
  Fiber f = bench_fiber(true);
  double s = 0.0, step = 8.1 * 13.0 + 0.37;
  for (auto _ : state) {
    s += step;
    if (s > f.length_nm()) s -= f.length_nm();
    benchmark::DoNotOptimize(f.sample(s, 1.7));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FiberSampleMoving);

// Posing a 30 um fiber at one time (the noise once per table node), then sampling it is BM_FiberSample.
void BM_FiberPosed(benchmark::State& state) {
  Fiber f = bench_fiber(true);
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 30.0;
    Fiber p = f.posed(t);
    benchmark::DoNotOptimize(p.table_size());
  }
}
BENCHMARK(BM_FiberPosed)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tubule
