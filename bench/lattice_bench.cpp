// The lattice generator (src/lattice): dimer slots laid per second per core, rest transforms per
// second, world placement along a curved fiber into a Frame, and the cell-scale case of 300
// microtubules x 30 um (about 14.4 million dimers) with its peak memory.
// Run: tubule_bench --benchmark_filter=Lattice
#include "lattice/lattice_place.h"
#include "core/parallel.h"

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <cmath>
#include <vector>

namespace tubule {
namespace {

LatticeSpec spec13() {
  LatticeSpec s;
  s.noise_amplitude_nm = 0.0;
  return s;
}

// A gently curved 30 um fiber (a wide arc with a slight out-of-plane wave).
Fiber curved_fiber(double length_nm, int salt = 0) {
  std::vector<DVec3> pts;
  const double r = 20000.0;
  for (int k = 0; k <= 30; ++k) {
    double s = length_nm * k / 30.0;
    double a = s / r + 0.1 * salt;
    pts.emplace_back(r * std::sin(a), r * (1.0 - std::cos(a)), 300.0 * std::sin(s / 3000.0 + salt));
  }
  return Fiber::through_points(pts);
}

// User + system CPU seconds of the whole process (all threads) so far.
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& v) { return static_cast<double>(v.tv_sec) + 1e-6 * static_cast<double>(v.tv_usec); };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

// Building the slots of one 30 um 13_3 microtubule (s, pf, row per dimer): the generator's output.
void BM_LatticeSlots(benchmark::State& state) {
  LatticeGeometry g = derive_lattice(spec13());
  std::size_t n = 0;
  for (auto _ : state) {
    MicrotubuleLattice lat(g, 30000.0);
    n = lat.size();
    benchmark::DoNotOptimize(lat.s_nm().data());
  }
  state.counters["dimers/s"] = benchmark::Counter(static_cast<double>(n) * state.iterations(), benchmark::Counter::kIsRate);
}

// Rest transforms of alpha and beta relative to the fiber frame (what the cap generator evaluates).
void BM_LatticeRestTransforms(benchmark::State& state) {
  LatticeSpec spec = spec13();
  spec.protofilaments = state.range(0);
  MicrotubuleLattice lat(derive_lattice(spec), 30000.0);
  for (auto _ : state) {
    float acc = 0.0f;
    for (std::size_t k = 0; k < lat.size(); ++k) {
      DimerRest d = lat.rest(k);
      acc += d.alpha.position.x + d.beta.rotation.w;
    }
    benchmark::DoNotOptimize(acc);
  }
  state.counters["dimers/s"] =
      benchmark::Counter(static_cast<double>(lat.size()) * state.iterations(), benchmark::Counter::kIsRate);
}

// World transforms of every monomer along a curved fiber, written into a Frame (each monomer samples
// the fiber frame at its own arc length), with and without the bending noise.
void BM_LatticePlace(benchmark::State& state) {
  ThreadLimit limit(static_cast<int>(state.range(0)));
  LatticeSpec spec = spec13();
  spec.noise_amplitude_nm = state.range(1) ? 4.0 : 0.0;
  Fiber fiber = curved_fiber(30000.0);
  MicrotubuleLattice lat(derive_lattice(spec), fiber.length_nm());
  LatticeNoise noise = LatticeNoise::for_microtubule(spec, 1, 0);
  Frame f;
  f.resize(2 * lat.size());
  for (auto _ : state) {
    place_lattice(lat, fiber, noise, 0, f, 0);
    benchmark::DoNotOptimize(f.px.data());
  }
  state.counters["dimers/s"] =
      benchmark::Counter(static_cast<double>(lat.size()) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["threads"] = static_cast<double>(state.range(0));
}

// 300 microtubules x 30 um: lay every slot (range(0) = 0) or lay and place every monomer into one
// Frame (range(0) = 1). Reports dimers, slot storage and the process's peak resident memory.
void BM_LatticeLay300x30um(benchmark::State& state) {
  const bool place = state.range(0) != 0;
  LatticeSpec spec = spec13();
  LatticeGeometry g = derive_lattice(spec);
  std::vector<Fiber> fibers;
  for (int m = 0; m < 300; ++m) fibers.push_back(curved_fiber(30000.0, m));
  std::size_t dimers = 0, slot_bytes = 0;
  double cpu_s = 0.0;
  for (auto _ : state) {
    double cpu0 = process_cpu_s();
    std::vector<MicrotubuleLattice> lattices(fibers.size());
    parallel_for(fibers.size(), 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t m = b; m < e; ++m) lattices[m] = MicrotubuleLattice(g, fibers[m].length_nm());
    });
    dimers = 0;
    for (const auto& l : lattices) dimers += l.size();
    slot_bytes = dimers * (sizeof(float) + sizeof(std::int32_t) + sizeof(std::uint8_t));
    if (place) {
      Frame f;
      f.resize(2 * dimers);
      std::size_t first = 0;
      for (std::size_t m = 0; m < lattices.size(); ++m) {
        LatticeNoise noise = LatticeNoise::for_microtubule(spec, 1, m);
        place_lattice(lattices[m], fibers[m], noise, static_cast<std::int32_t>(m), f, first);
        first += 2 * lattices[m].size();
      }
      benchmark::DoNotOptimize(f.px.data());
    }
    benchmark::DoNotOptimize(lattices.data());
    cpu_s += process_cpu_s() - cpu0;
  }
  state.counters["dimers"] = static_cast<double>(dimers);
  state.counters["dimers/s"] = benchmark::Counter(static_cast<double>(dimers) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["cpu_s"] = cpu_s;  // all threads: dimers / cpu_s is the rate per core
  state.counters["dimers_per_cpu_s"] = static_cast<double>(dimers) * state.iterations() / cpu_s;
  state.counters["slot_MB"] = static_cast<double>(slot_bytes) / 1e6;
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

BENCHMARK(BM_LatticeSlots)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LatticeRestTransforms)->Arg(13)->Arg(14)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LatticePlace)->Args({1, 0})->Args({2, 0})->Args({1, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LatticeLay300x30um)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace tubule
