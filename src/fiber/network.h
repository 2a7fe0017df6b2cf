// The fiber generator of the cellular scale (paper section 5.1): persistent random walks from one or
// more microtubule organising centres, inside a compartment, turned into splines (fiber.h).
//
// Sampling law. Each step of length b draws the new direction uniformly (by area) from the spherical
// cap of half-angle alpha around the previous direction, with
//     cos(alpha) = 2 exp(-b / Lp) - 1.
// Uniform by area means cos(theta) is uniform on [cos(alpha), 1], so E[cos theta] = (1 + cos alpha) / 2
// = exp(-b / Lp). The draw is symmetric about the previous direction t_n, hence E[t_{n+1} | t_n] =
// E[cos theta] t_n, and by induction E[t_0 . t_n] = exp(-b / Lp)^n = exp(-s / Lp) at s = n b: exactly
// the tangent correlation of a worm-like chain of persistence length Lp (e.g. Doi & Edwards 1986),
// at every step length (for b << Lp the cap is narrow: alpha ~ 2 sqrt(b / Lp)). The spline through the
// control points keeps this decay up to a small smoothing at s ~ b (tests/fiber_walk_test.cpp).
//
// Boundaries. A step is accepted when it and its intermediate points (every <= 100 nm) are inside the
// compartment with a margin (a quarter step for the spline's bulge, plus the peak motion displacement
// scaled by the motion envelope). A rejected step is redrawn, up to max_redraws times; the second
// half of the redraws widens the cap step by step to a hemisphere (the wall deflects the fiber, as
// the cortex bends microtubules that reach it). When every redraw fails the walk backtracks one
// control point and tries again from there, at most max_backtracks times per fiber; then the fiber
// stops early and a warning says so. Every loop is bounded: the work per fiber is at most
// (steps + backtracks) x redraws draws. Finished fibers are checked every 10 nm against the
// compartment (with the motion margin only); where the spline overshoots the polyline and leaves
// it (at sharp deflections), the polyline there is refined by midpoints (up to 6 times), and failing
// that the fiber is cut back before the first point outside (with a warning). So every sampled
// point of a fiber at rest is inside, and, up to the margin approximation above, of a moving one.
//
// Origins: a centrosome (aster), two spindle poles, or explicit seeds; a seed outside the compartment
// is an InputError. Each fiber k draws from its own stream (seed, kFiberNetworkObject, k,
// Purpose::FiberWalk), so fibers are generated in parallel with results independent of threads.
#pragma once

#include "core/random.h"
#include "fiber/compartment.h"
#include "fiber/fiber.h"
#include "fiber/fiber_params.h"

#include <cstdint>
#include <string>
#include <vector>

namespace tubule {

inline constexpr std::uint64_t kFiberNetworkObject = 0x46494245u;  // "FIBE": object id of the network

// How a fiber's length changes from one length key to the next: as given by a simulation (Cytosim's
// plus-end state), or from the sign of the change.
enum class FiberEndState : std::uint8_t { BySlope, Growing, Shrinking, Paused };
struct FiberLengthKey {
  double t_s = 0.0;
  double length_um = 0.0;
  FiberEndState state = FiberEndState::BySlope;  // of the piece from this key to the next
};

struct FiberNetwork {
  Compartment compartment;
  std::vector<Fiber> fibers;  // fiber.id = its index k in [0, count) (a fiber with no room is dropped)
  std::vector<std::string> warnings;
  // Simulated fibers (fiber/cytosim.h) only, one per fiber: its length over time, which the microtubule on
  // it follows instead of [microtubules.dynamics], and its identity in the simulation.
  std::vector<std::vector<FiberLengthKey>> lengths;
  std::vector<std::int64_t> source_ids;
};

// Generates the network. Throws InputError for a bad parameter (e.g. Lp <= 0) or an origin outside
// the compartment; the messages name the key (`fibers.origin.x_um`) but have no file position
// (validate_scene reports the same problems with positions before a model is built).
FiberNetwork build_fiber_network(const FiberNetworkParams& params, Compartment compartment, std::uint64_t seed);

// Every origin point of the parameters with the key that sets it, relative to [fibers]
// (e.g. {"origin.pole_b_x_um", point}), for validation.
struct OriginPoint {
  std::string key;
  DVec3 position_nm;
};
std::vector<OriginPoint> origin_points(const OriginParams& origin);

// The walk on its own (used by build_fiber_network; exposed for tests and tools).
struct WalkSettings {
  double step_nm = 500.0;
  double persistence_length_nm = 30000.0;
  double length_nm = 20000.0;        // walk until this polyline length
  std::int64_t max_redraws = 32;
  std::int64_t max_backtracks = 40;
  double margin_nm = 125.0;          // constant margin (spline bulge)
  double motion_margin_nm = 0.0;     // peak motion displacement, scaled by the envelope below
  double anchor_length_nm = 2000.0;  // motion envelope rise length (FiberMotion::anchor_length_um)
};

// Steering towards a target (spindles); none by default.
struct WalkGuide {
  enum class Kind { None, Point, Plane } kind = Kind::None;
  DVec3 target_nm{0.0};  // Point: the target; Plane: a point on the plane
  DVec3 normal{0.0};     // Plane: unit normal pointing from the start side to the far side
  double steering = 0.0;
  double capture_nm = 0.0;  // Point: stop within this distance
};

struct WalkResult {
  std::vector<DVec3> points_nm;  // control points, the first is the start
  bool stopped_early = false;    // could not continue inside the compartment
  std::int64_t backtracks = 0;
};

// cos of the cap half-angle that gives tangent correlations exp(-s / Lp) at step b.
double cap_cos_half_angle(double step_nm, double persistence_length_nm);
// A direction drawn uniformly (by area) from the cap of the given cos half-angle around `axis` (unit).
DVec3 sample_cap(const DVec3& axis, double cos_half_angle, RandomStream& rng);

WalkResult random_walk(const Compartment& compartment, const DVec3& start_nm, const DVec3& direction,
                       const WalkSettings& settings, RandomStream& rng, const WalkGuide& guide = {});

}  // namespace tubule
