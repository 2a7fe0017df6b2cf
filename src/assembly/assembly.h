// A generic instanced assembly built from the section-3 framework parts: N molecules passing through a
// sequence of states (static or time-varying keyframes), staged by instance-dependent timing and shaped
// by instance-dependent transition functions. The paper's Fig. 2 demos are scenes of this kind:
//   2a keyframing (scatter -> sphere), 2b IDT staging, 2c an IDTF that fills the sphere through a
//   growing pillar, 2d both states dynamic (Brownian scatter -> rotating sphere).
#pragma once

#include "anim/framework.h"
#include "anim/track.h"

#include <cstdint>
#include <memory>
#include <string_view>
#include <variant>
#include <vector>

namespace tubule {

// Molecules scattered uniformly in a cube, optionally moving: Brownian-like motion from
// high-frequency value noise in time (as the paper does for free tubulin) and tumbling.
struct ScatterStateParams {
  static constexpr std::string_view kind = "scatter";
  Param extent_nm = 150.0;          // half the side of the cube, centred at the origin
  Param brownian_nm = 0.0;          // amplitude of the displacement noise
  Param brownian_hz = 2.0;          // noise lattice cells per second
  Param tumble_deg = 0.0;           // amplitude of the rotation noise
  bool operator==(const ScatterStateParams&) const = default;
};

// Molecules on a sphere (a Fibonacci lattice of points, each facing outward), optionally spinning
// about the z axis.
struct SphereStateParams {
  static constexpr std::string_view kind = "sphere";
  Param radius_nm = 50.0;
  Param spin_deg_per_s = 0.0;  // rotation rate about +z
  bool operator==(const SphereStateParams&) const = default;
};

using StateParams = std::variant<ScatterStateParams, SphereStateParams>;

// The order in which instances start their transition (IDT).
enum class StagingOrder {
  Together,  // all at once: plain keyframing (Fig. 2a)
  Random,    // start times drawn uniformly (Fig. 2b)
  BottomUp,  // ordered by the target's height, lowest first (Fig. 2c)
};

// The path an instance takes between states (IDTF).
enum class TransitionPath {
  Straight,  // the interpolated path itself
  Pillar,    // drawn into a vertical column below the target, rising up it, then out to its place
};

struct TransitionParams {
  double start_s = 0.5;   // first instance starts
  double end_s = 3.5;     // last instance arrives
  double travel_s = 1.0;  // each instance's own transition time (ignored for order = "together")
  StagingOrder order = StagingOrder::Together;
  Easing easing = Easing::Smooth;
  TransitionPath path = TransitionPath::Straight;
  double pillar_radius_nm = 6.0;   // radius of the pillar column
  double pillar_length_nm = 120.0; // how far below the target's lowest point the pillar starts
  bool operator==(const TransitionParams&) const = default;
};

struct AssemblyParams {
  std::int64_t count = 500;         // molecules
  double molecule_radius_nm = 2.5;  // size of each molecule (for rendering)
  std::vector<StateParams> states;  // at least 2
  std::vector<TransitionParams> transitions;  // states - 1
  bool operator==(const AssemblyParams&) const = default;
};

// --- The framework instances built from the parameters ------------------------------------------

// Per-instance data that does not change over time is computed once when the model is built
// (shared between copies of a state); operator() adds only the time-dependent part.
struct ScatterState {
  ScatterStateParams p;
  std::uint64_t seed = 0;
  std::uint64_t object = 0;
  std::shared_ptr<const std::vector<Transform>> base;  // unit-cube position, random rotation

  ScatterState(ScatterStateParams params, std::uint64_t seed, std::uint64_t object, std::uint32_t count);
  Transform operator()(std::uint32_t m, double t) const;
};

struct SphereState {
  SphereStateParams p;
  std::shared_ptr<const std::vector<Transform>> unit;  // Fibonacci point on the unit sphere, facing out

  SphereState(SphereStateParams params, std::uint32_t count);
  Transform rest(std::uint32_t m, double radius) const;  // before spin
  Transform operator()(std::uint32_t m, double t) const;
};

using AssemblyState = std::variant<ScatterState, SphereState>;

// Fig. 2c: pulls the interpolated position towards a vertical column (the pillar) through the target's
// axis, at a height that rises from below the target to the instance's own height; the weight is a
// plateau in i that is zero at i = 0 and i = 1, so both keyframes are reached exactly.
struct PillarTransition {
  // Fractions of the way spent drawing into the pillar and stepping out of it.
  static constexpr float kRampIn = 0.4f;
  static constexpr float kRampOut = 0.2f;

  std::vector<float> target_z;  // per instance, nm
  float base_z = 0.0f;          // bottom of the pillar, nm
  float radius_nm = 6.0f;
  std::uint64_t key = 0;
  Transform operator()(const Transform& x, std::uint32_t m, float i) const;
};

using AssemblyTransition = std::variant<IdentityTransition, PillarTransition>;

struct AssemblyModel {
  KeyframeSequence<AssemblyState, AssemblyTransition> sequence;
  double molecule_radius_nm = 2.5;
};

// Builds the model; parameters are assumed validated (scene layer). `object` keys the random streams.
AssemblyModel build_assembly(const AssemblyParams& params, std::uint64_t seed, std::uint64_t object = 1);

// Writes all instances at time t into `out` (resized to the instance count).
void evaluate_assembly(const AssemblyModel& model, double t, Frame& out);

}  // namespace tubule
