#include "cap/microtubules.h"

#include "core/parallel.h"
#include "core/random.h"
#include "dynamics/trace_csv.h"
#include "lattice/lattice_place.h"

#include <cmath>

namespace tubule {

namespace {
constexpr std::uint64_t kDynamicsObject = 0x44594E41u;  // "DYNA": object id of the length histories
constexpr double kGoldenAngle = 2.39996322972865332;   // Fibonacci sphere (Gonzalez 2010)
}  // namespace

LengthTrack build_length_track(const DynamicsParams& p, std::int64_t mt, double max_length_um, double duration_s,
                               std::uint64_t seed, const std::filesystem::path& scene_dir) {
  switch (p.source) {
    case LengthSource::Stochastic: {
      RandomStream rng(seed, kDynamicsObject, static_cast<std::uint64_t>(mt), Purpose::Dynamics);
      return LengthTrack::from_trace(simulate_instability(p.instability(max_length_um), duration_s + 1.0, rng));
    }
    case LengthSource::Measured: {
      std::filesystem::path path = p.trace_csv;
      if (path.is_relative()) path = scene_dir / path;
      LengthTrace trace = read_length_trace_csv(path);
      for (auto& q : trace.points) q.length_um = std::min(q.length_um, max_length_um);
      return LengthTrack::from_points(trace.points, p.trace_interp, 1e-6);
    }
    case LengthSource::Keyframes:
      if (p.length_um.animated()) return LengthTrack::from_track(p.length_um.track);
      return LengthTrack::constant(std::min(p.length_um.value, max_length_um));
  }
  return {};
}

CapModel build_microtubules(const MicrotubulesParams& p, double duration_s, std::uint64_t seed,
                            const std::filesystem::path& scene_dir) {
  CapModel model;
  model.params = p.cap;
  auto n = static_cast<std::size_t>(p.count);
  model.microtubules.resize(n);
  double length_nm = p.fiber_length_um * 1000.0;
  LatticeGeometry geometry = derive_lattice(p.lattice);
  // Tracks first (a bad CSV is reported once, before any work).
  std::vector<LengthTrack> tracks(n);
  for (std::size_t k = 0; k < n; ++k)
    tracks[k] = build_length_track(p.dynamics, static_cast<std::int64_t>(k), p.fiber_length_um, duration_s, seed, scene_dir);
  for (std::size_t k = 0; k < n; ++k) {
    DVec3 start, dir;
    if (p.layout == MicrotubuleLayout::Line) {
      start = {40.0 * (static_cast<double>(k) - 0.5 * static_cast<double>(n - 1)), 0.0, 0.0};
      dir = {0, 0, 1};
    } else {
      double z = 1.0 - (2.0 * static_cast<double>(k) + 1.0) / static_cast<double>(n);
      double r = std::sqrt(std::max(0.0, 1.0 - z * z)), phi = kGoldenAngle * static_cast<double>(k);
      dir = {r * std::cos(phi), r * std::sin(phi), z};
      start = p.centrosome_radius_um * 1000.0 * dir;
    }
    Fiber fiber = Fiber::straight(start, dir, length_nm);
    fiber.id = static_cast<std::int64_t>(k);
    FiberMotion motion;
    motion.amplitude_nm = p.motion_amplitude_nm;
    motion.frequency_per_um = p.motion_frequency_per_um;
    motion.frequency_per_s = p.motion_frequency_per_s;
    motion.anchor_length_um = std::min(2.0, 0.25 * p.fiber_length_um);
    motion.key = stream_key(seed, kDynamicsObject, k, Purpose::FiberMotion);
    fiber.set_motion(motion);
    MicrotubuleLattice lattice(geometry, length_nm);
    LatticeNoise noise = LatticeNoise::for_microtubule(p.lattice, seed, k);
    model.microtubules[k] = build_cap_microtubule(static_cast<std::int32_t>(k), std::move(fiber), std::move(lattice),
                                                  noise, std::move(tracks[k]), p.cap, seed);
  }
  return model;
}

}  // namespace tubule
