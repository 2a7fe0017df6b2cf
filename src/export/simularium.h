// Simularium export: the JSON form of a .simularium trajectory, for the Simularium viewer (Allen
// Institute), which shows simulation trajectories beside their plots. The format is the one the
// viewer's parser reads (simularium-viewer src/simularium/types.ts, VisDataParse.ts) and simulariumio's
// file_format.md describes: trajectoryInfo version 3, spatialData version 1, plotData version 1.
//
// Each frame's `data` is a flat list of agents, each
//   visType, instanceId, type, x, y, z, xrot, yrot, zrot, collision radius, subpoint count, subpoints...
// (types.ts AGENT_OBJECT_KEYS). What is written:
//  - every microtubule with L(t) > 0 as a FIBER agent (visType 1001) at its minus end, its axis (the
//    fiber at the lattice's arc lengths 0..L(t), with the fiber's motion) as subpoints relative to that
//    position, one every fiber_step_nm (and the tip); type `microtubule#growing`, `#shrinking` or
//    `#paused` from its length track; radius = the lattice's outer diameter (the viewer draws a fiber
//    half its collision radius thick);
//  - every tubulin dimer in a cap or the free cloud (the instances the cap generator interpolates) as a
//    SPHERE agent (visType 1000) at the dimer's centre, type `tubulin#GTP` or `tubulin#GDP` from its
//    beta's nucleotide (the E-site; alpha's N-site GTP is never hydrolysed), ids kept across frames by
//    identity (mt, pf, row). The wholly assembled lattice is the fiber: not written dimer by dimer.
// Units: um and s (spatialUnits, timeUnits); time is the scene's; bundleSize = the frames written.
// plotData: each microtubule's length over the frames (scatter, lines; its x axis title contains
// "time", so the viewer draws its playhead on it), a histogram of the lengths at the last frame, and
// the cumulative catastrophes and rescues of all microtubules since the first frame (over time).
// The file is written atomically; its size is estimated first (estimate_simularium), and a file
// larger than max_bytes is refused with the subsampling that fits (check_simularium_fits, which
// write_simularium calls too).
#pragma once

#include "core/math.h"
#include "model/model.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace tubule {

struct SimulariumCamera {  // nm; the viewer's cameraDefault
  Vec3 position{0.0f}, look_at{0.0f}, up{0.0f, 0.0f, 1.0f};
  float fov_y_deg = 40.0f;
};

struct SimulariumOptions {
  std::int64_t first_frame = 0, last_frame = 0;  // inclusive, at the scene's fps
  std::int64_t frame_step = 1;                   // every frame_step-th frame of [first, last]
  double fiber_step_nm = 100.0;                  // spacing of a microtubule's axis points
  std::int64_t tubulin_every = 1;                // keep one in this many cap and free dimers (by identity)
  std::uint64_t max_bytes = 1000000000ull;       // refuse larger files
  std::optional<SimulariumCamera> camera;        // none: the viewer's default
  // Colours: linear RGB in [0, 1] as the renderer uses them, written to typeMapping geometry.color as
  // "#rrggbb" in sRGB (the sRGB transfer, core/colour.h: linear 0.5 is #bc).
  Vec3 growing_colour{0.95f, 0.78f, 0.15f}, shrinking_colour{0.20f, 0.42f, 0.92f}, paused_colour{0.75f, 0.70f, 0.55f};
  Vec3 gtp_colour{0.95f, 0.78f, 0.15f}, gdp_colour{0.20f, 0.42f, 0.92f};
};

struct SimulariumEstimate {
  std::int64_t frames = 0;
  std::uint64_t fiber_agents = 0, fiber_points = 0;  // all frames
  std::uint64_t tubulin_agents = 0;                  // all frames (extrapolated from sampled frames)
  std::uint64_t bytes = 0;                           // an upper estimate (20 per cent over on the Cytosim aster)
  std::uint64_t tubulin_bytes = 0;                   // of which the tubulin agents
  std::string summary() const;
};

// Counts from the length tracks (fibers, every frame) and three evaluated frames (tubulin).
SimulariumEstimate estimate_simularium(const Model& model, const SimulariumOptions& options);
// Throws InputError when the estimate exceeds options.max_bytes, naming the options that fit.
void check_simularium_fits(const SimulariumEstimate& estimate, const SimulariumOptions& options);
// Checks `estimate` (estimate_simularium of the same model and options) and writes `path` atomically.
void write_simularium(const std::filesystem::path& path, const Model& model, const SimulariumOptions& options,
                      const SimulariumEstimate& estimate);

}  // namespace tubule
