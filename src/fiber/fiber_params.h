// Scene parameters of the cellular scale (paper section 5.1): the compartment the microtubules grow
// in ([cell]) and the random-walk fiber network ([fibers]). Plain values with their defaults and units;
// the schema (keys, ranges, docs) is in scene/describe_fiber.h, the generator in fiber/network.h.
// Positions and lengths are micrometres here (scene keys end in _um); the generator works in nm.
#pragma once

#include "anim/track.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace tubule {

// ---- compartments ([cell.compartment], one table with a `kind`) ----

// No boundary at all (for statistics and tests).
struct UnboundedParams {
  static constexpr std::string_view kind = "unbounded";
  bool operator==(const UnboundedParams&) const = default;
};

struct BoxParams {
  static constexpr std::string_view kind = "box";
  double center_x_um = 0.0, center_y_um = 0.0, center_z_um = 0.0;
  double size_x_um = 30.0, size_y_um = 30.0, size_z_um = 10.0;  // full edge lengths
  bool operator==(const BoxParams&) const = default;
};

struct SphereParams {
  static constexpr std::string_view kind = "sphere";
  double center_x_um = 0.0, center_y_um = 0.0, center_z_um = 0.0;
  double radius_um = 10.0;
  bool operator==(const SphereParams&) const = default;
};

// Axis-aligned ellipsoid with semi-axes radius_*.
struct EllipsoidParams {
  static constexpr std::string_view kind = "ellipsoid";
  double center_x_um = 0.0, center_y_um = 0.0, center_z_um = 0.0;
  double radius_x_um = 15.0, radius_y_um = 10.0, radius_z_um = 5.0;
  bool operator==(const EllipsoidParams&) const = default;
};

// A cell: the space inside an outer ellipsoid (the cell membrane) and outside an inner one (the
// nucleus, which microtubules do not enter). Default sizes: a flattened animal cell ~30 x 20 um
// with a ~10 um nucleus (textbook orders of magnitude, not a measurement).
struct CellNucleusParams {
  static constexpr std::string_view kind = "cell";
  double center_x_um = 0.0, center_y_um = 0.0, center_z_um = 0.0;
  double radius_x_um = 15.0, radius_y_um = 10.0, radius_z_um = 5.0;
  double nucleus_center_x_um = 4.0, nucleus_center_y_um = 0.0, nucleus_center_z_um = 0.0;
  double nucleus_radius_x_um = 5.0, nucleus_radius_y_um = 4.0, nucleus_radius_z_um = 3.0;
  bool operator==(const CellNucleusParams&) const = default;
};

enum class MaskFormat { Tiff, Raw };

// A binary voxel mask (non-zero = inside), e.g. a segmentation of a microscope stack. `path` is
// relative to the scene file's directory. TIFF: a multi-page stack (one page per z slice, 8 or 16 bit
// grey, or 1 bit), its size read from the file. Raw: one byte per voxel, x fastest, then y, then z.
// A size given here (non-zero) must agree with the file.
struct MaskParams {
  static constexpr std::string_view kind = "mask";
  std::string path;
  MaskFormat format = MaskFormat::Tiff;
  std::int64_t size_x = 0, size_y = 0, size_z = 0;  // voxels; 0 = from the TIFF (required for raw)
  std::int64_t label = 0;  // 0: binary, any non-zero voxel inside; else a label image's voxels of this value
  double voxel_x_um = 0.5, voxel_y_um = 0.5, voxel_z_um = 0.5;
  double origin_x_um = 0.0, origin_y_um = 0.0, origin_z_um = 0.0;  // world position of the corner of voxel (0,0,0)
  bool operator==(const MaskParams&) const = default;
};

using CompartmentParams = std::variant<UnboundedParams, BoxParams, SphereParams, EllipsoidParams, CellNucleusParams, MaskParams>;

struct CellParams {
  CompartmentParams compartment = CellNucleusParams{};
  bool operator==(const CellParams&) const = default;
};

// ---- origins ([fibers.origin], one table with a `kind`) ----

// One centrosome: fibers start on a small sphere around it, pointing radially outwards in uniformly
// random directions (an aster, paper Fig. 3g).
struct CentrosomeParams {
  static constexpr std::string_view kind = "centrosome";
  double x_um = 0.0, y_um = 0.0, z_um = 0.0;
  double radius_um = 0.25;  // fibers start this far from the centre (pericentriolar material, order 0.5 um across)
  bool operator==(const CentrosomeParams&) const = default;
};

// Two poles (a mitotic spindle, paper Fig. 3h): fibers alternate between the poles, start in a cone
// around the pole-to-pole axis and are steered towards their target: the other pole (interpolar
// fibers) or the midplane (kinetochore-like fibers, which stop there).
struct SpindleParams {
  static constexpr std::string_view kind = "spindle";
  double pole_a_x_um = -6.0, pole_a_y_um = 0.0, pole_a_z_um = 0.0;
  double pole_b_x_um = 6.0, pole_b_y_um = 0.0, pole_b_z_um = 0.0;
  double spread_deg = 35.0;         // half-angle of the cone of initial directions around the axis
  double to_pole_fraction = 0.5;    // share of fibers heading for the other pole; the rest end at the midplane
  double steering = 0.15;           // pull towards the target per step (0 = a free walk)
  bool operator==(const SpindleParams&) const = default;
};

struct SeedPoint {
  double x_um = 0.0, y_um = 0.0, z_um = 0.0;
  double dx = 0.0, dy = 0.0, dz = 0.0;  // initial direction (need not be unit); all 0 = random
  bool operator==(const SeedPoint&) const = default;
};

// Explicit seed points: fiber k starts at seed[k mod number of seeds].
struct SeedsParams {
  static constexpr std::string_view kind = "seeds";
  std::vector<SeedPoint> seed;
  bool operator==(const SeedsParams&) const = default;
};

using OriginParams = std::variant<CentrosomeParams, SpindleParams, SeedsParams>;

// ---- motion ([fibers.motion]) ----

// Displacement of every fiber by 2D value noise over (arc length, time), zero at the minus end.
struct FiberMotionParams {
  Param amplitude_um = 0.0;        // peak displacement; 0 = fibers at rest
  Param frequency_per_um = 0.25;   // noise cells per um of arc length
  Param frequency_per_s = 0.5;     // noise cells per second (keyframed: the noise phase is its integral)
  double anchor_length_um = 2.0;   // the displacement rises from 0 at the centrosome over this length
  bool operator==(const FiberMotionParams&) const = default;
};

// ---- the network ([fibers]) ----

// Where the fibers come from: generated random walks, or a Cytosim simulation's report (fiber/cytosim.h).
enum class FiberSource { RandomWalk, Cytosim };

struct FiberNetworkParams {
  FiberSource source = FiberSource::RandomWalk;
  // Cytosim: `report fiber:points` (and optionally `report fiber:end`), found beside the scene or in
  // $TUBULE_DATA_DIR; the keys below say how to read it. The walk's keys are then unused.
  std::string cytosim_report;
  std::string cytosim_end_report;
  double cytosim_unit_nm = 1000.0;          // nm per report length unit (Cytosim works in um)
  double cytosim_time_scale = 1.0;          // scene seconds per report second
  double cytosim_frame_interval_s = 1.0;    // report seconds between frames that have no '% time'
  std::string cytosim_classes;              // "" = every fiber class, else e.g. "f1 f2"
  std::int64_t count = 100;            // number of fibers
  double persistence_length_um = 30.0;  // apparent Lp in living cells (Brangwynne, MacKintosh & Weitz 2007 PNAS);
                                        // the thermal Lp is ~5 mm (Gittes et al. 1993 JCB 120:923)
  double step_um = 0.5;                 // random-walk step (control-point spacing)
  double max_length_um = 20.0;          // walk length (cells: typically 10-20 um, up to ~50 um; textbook)
  std::int64_t max_redraws = 32;        // draws per step before the walk backtracks
  std::int64_t max_backtracks = 40;     // per fiber; then it stops early with a warning
  OriginParams origin = CentrosomeParams{};
  FiberMotionParams motion;
  bool operator==(const FiberNetworkParams&) const = default;
};

}  // namespace tubule
