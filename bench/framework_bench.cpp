// Batch evaluation of the section-3 framework (Eq. 5): instances per second, on one core and on all.
// Uses the Fig. 2 assembly with its most expensive path (pillar IDTF, Brownian scatter, rotating sphere).
#include "assembly/assembly.h"
#include "core/parallel.h"

#include <benchmark/benchmark.h>

namespace tubule {
namespace {

AssemblyParams dynamic_pillar(std::int64_t count, bool pillar) {
  AssemblyParams p;
  p.count = count;
  ScatterStateParams scatter;
  scatter.brownian_nm = 12.0;
  scatter.brownian_hz = 3.0;
  scatter.tumble_deg = 40.0;
  SphereStateParams sphere;
  sphere.spin_deg_per_s = 45.0;
  p.states = {scatter, sphere};
  TransitionParams tr;
  tr.start_s = 0.2;
  tr.end_s = 3.8;
  tr.travel_s = 1.2;
  tr.order = StagingOrder::BottomUp;
  tr.path = pillar ? TransitionPath::Pillar : TransitionPath::Straight;
  p.transitions = {tr};
  return p;
}

void run(benchmark::State& state, bool pillar) {
  ThreadLimit limit(static_cast<int>(state.range(1)));
  AssemblyModel model = build_assembly(dynamic_pillar(state.range(0), pillar), 1);
  Frame frame;
  double t = 2.0;  // mid-transition: every code path is live
  for (auto _ : state) {
    evaluate_assembly(model, t, frame);
    benchmark::DoNotOptimize(frame.px.data());
    t += 1e-3;
  }
  state.counters["instances/s"] =
      benchmark::Counter(static_cast<double>(state.range(0)) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["threads"] = static_cast<double>(state.range(1));
}

void BM_FrameworkPillarDynamic(benchmark::State& state) { run(state, true); }
void BM_FrameworkStraightDynamic(benchmark::State& state) { run(state, false); }

BENCHMARK(BM_FrameworkPillarDynamic)->Args({1000000, 1})->Args({1000000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FrameworkStraightDynamic)->Args({1000000, 1})->Args({1000000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace tubule

BENCHMARK_MAIN();
