// A scene's dynamic microtubules ([microtubules]): how many, laid out how (one along +z, or an aster of
// straight fibers from a centrosome), each with its lattice (LatticeSpec defaults: 13_3 with a seam),
// its length over time (DynamicsParams) and the cap generator's parameters (CapParams). Building reads
// a measured trace CSV (paths relative to the scene file) and simulates each stochastic history from
// its own stream (seed, microtubule), so every microtubule has its own history and the result does not
// depend on threads.
//
// Until the fiber network ([fibers], fiber/network.h) feeds microtubules, the layout here makes the
// straight fibers itself; the lattice noise and fiber motion keys are those of the lattice and fiber
// layers.
#pragma once

#include "cap/cap.h"
#include "dynamics/dynamics_params.h"
#include "lattice/lattice_spec.h"

#include <filesystem>
#include <string>
#include <vector>

namespace tubule {

enum class MicrotubuleLayout {
  Line,   // along +z from the origin; several are placed side by side along x, 40 nm apart
  Aster,  // from a centrosome at the origin, directions on a Fibonacci sphere
};

struct MicrotubulesParams {
  std::int64_t count = 1;
  MicrotubuleLayout layout = MicrotubuleLayout::Line;
  double fiber_length_um = 2.0;      // every fiber's length: the longest a microtubule can grow
  double centrosome_radius_um = 0.25;  // aster: fibers start this far from the centre
  Param motion_amplitude_nm = 0.0;   // fiber motion (fiber.h FiberMotion), 0 = at rest
  double motion_frequency_per_um = 0.25;
  double motion_frequency_per_s = 0.5;
  LatticeSpec lattice;
  DynamicsParams dynamics;
  CapParams cap;
  bool operator==(const MicrotubulesParams&) const = default;
};

// The length track of microtubule `mt` (trace CSV resolved against `scene_dir`); throws InputError for a
// bad trace.
LengthTrack build_length_track(const DynamicsParams& p, std::int64_t mt, double max_length_um, double duration_s,
                               std::uint64_t seed, const std::filesystem::path& scene_dir);

CapModel build_microtubules(const MicrotubulesParams& p, double duration_s, std::uint64_t seed,
                            const std::filesystem::path& scene_dir);

}  // namespace tubule
