// A procedural double-stranded B-DNA and its wound-to-unwound transition (the paper's Fig. 14),
// built from the section-3 framework parts, laid along any fiber path (fiber/fiber.h).
//
// Coarse model: three instances per nucleotide (phosphate, deoxyribose, base; the groups of the Arnott
// fibre model, dna/bdna.h), six per base pair. Each instance's template holds the group's atoms, so the
// finest level of detail is atomic and the coarsest is the classic phosphate-sugar-base bead model.
//
// The framework runs on the base-pair STEPS, the transforms taking base pair k to k + 1 in the helix's
// own frame (+z along the axis):
//   v0 wound  (a time-varying keyframe): a screw of rise and twist, plus optional thermal twist noise
//             (1D value noise in time, one stream per step);
//   v1 ladder (static): a pure translation of the ladder rise, no twist: the two backbones become the
//             rails and the base pairs the rungs of a flat ladder;
//   IDT       along the strand: step m starts unwinding at start_s + u_m (end_s - travel_s - start_s),
//             u_m = m / (steps - 1) from the start (or from the end), for travel_s each;
//   IDTF      the unwinding front opens: while a step unwinds it is stretched by a transient extra rise
//             4 i (1 - i) opening_nm, full for A-T steps and 2/3 for G-C steps (two hydrogen bonds
//             against three: A-T rich DNA opens first), zero at i = 0 and 1.
// Base pair k's frame is then the product of the steps from an anchor base pair (the first, or the
// last for direction = "from_end"), which stays where it is: the part already unwound lies flat while
// the part still wound turns about its axis and slides along the path as the front passes, as DNA does
// when a helicase unwinds it from one end. The products are taken in double precision (angle and axial
// length, exact for these screw steps) so a long DNA does not drift. The axial length is arc length
// along the path; beyond its ends the path continues straight along its end tangents.
//
// Not modelled: sequence-dependent structure, the two strands separating (the ladder keeps its base
// pairs), collisions between the unwound ladder and the wound helix on a strongly curved path.
#pragma once

#include "anim/framework.h"
#include "anim/track.h"
#include "dna/bdna.h"
#include "fiber/fiber.h"

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace tubule {

struct DnaPoint {  // [[dna.point]]: a control point of the path
  double x_nm = 0.0, y_nm = 0.0, z_nm = 0.0;
  bool operator==(const DnaPoint&) const = default;
};

enum class UnwindDirection {
  FromStart,  // base pair 0 stays in place, the front runs towards the last base pair
  FromEnd,    // the last base pair stays, the front runs towards base pair 0
};

struct DnaUnwindParams {
  double start_s = 0.5;    // the first step starts unwinding
  double end_s = 3.5;      // the last step is unwound
  double travel_s = 0.8;   // each step's own unwinding time (the width of the front, in time)
  UnwindDirection direction = UnwindDirection::FromStart;
  Easing easing = Easing::Smooth;
  double opening_nm = 0.15;  // extra rise of an A-T step halfway through unwinding (G-C: 2/3 of it)
  bool operator==(const DnaUnwindParams&) const = default;
};

struct DnaParams {
  std::int64_t base_pairs = 60;
  std::string sequence;  // strand I, base pair 0 first, letters ACGT, repeated to `base_pairs`; "" = random
  double rise_nm = bdna::kRiseNm;         // 0.338 nm (Arnott fibre model; SCIENCE.md)
  double bp_per_turn = bdna::kBpPerTurn;  // 10 in the fibre model, 10.5 in solution
  double ladder_rise_nm = 0.0;            // base-pair spacing of the ladder; 0 = the helix's P-P distance
  double phase_deg = 0.0;                 // rotation of base pair 0 about the axis
  Param twist_noise_deg = 0.0;            // thermal twist fluctuation of each wound step (amplitude)
  double twist_noise_hz = 1.0;            // its frequency (noise lattice cells per second)
  std::vector<DnaPoint> point;            // the path; fewer than 2 points: straight along +z, centred at 0
  DnaUnwindParams unwind;
  bool operator==(const DnaParams&) const = default;
};

// Twist of the helix per base pair, radians.
double dna_twist_rad(const DnaParams& p);
// The ladder's base-pair spacing: ladder_rise_nm, or when 0 the distance between consecutive
// phosphorus atoms of a strand in the helix, so the backbone keeps its length when it unwinds.
double dna_ladder_rise_nm(const DnaParams& p);
// Strand I bases, `base_pairs` of them: the sequence repeated, or random from (seed, object).
std::vector<bdna::Group> dna_sequence(const DnaParams& p, std::uint64_t seed, std::uint64_t object);

// --- The framework instances ---------------------------------------------------------------------

struct DnaWoundStep {  // v0: a screw, with optional twist noise
  double rise_nm = bdna::kRiseNm;
  double twist_rad = 0.0;
  Param noise_deg = 0.0;
  double noise_hz = 1.0;
  std::uint64_t key = 0;
  Transform operator()(std::uint32_t m, double t) const;
};

struct DnaLadderStep {  // v1: a translation along the axis
  double rise_nm = 0.0;
  Transform operator()(std::uint32_t /*m*/, double /*t*/) const {
    return {Vec3(0.0f, 0.0f, static_cast<float>(rise_nm)), Quat(1, 0, 0, 0)};
  }
};

using DnaStepState = std::variant<DnaWoundStep, DnaLadderStep>;

struct DnaOpeningTransition {  // the IDTF
  std::vector<float> opening_nm;  // per step
  Transform operator()(const Transform& x, std::uint32_t m, float i) const {
    Transform y = x;
    y.position.z += 4.0f * i * (1.0f - i) * opening_nm[m];
    return y;
  }
};

struct DnaModel {
  KeyframeSequence<DnaStepState, DnaOpeningTransition> steps;  // base_pairs - 1 steps
  std::vector<bdna::Group> bases;  // strand I, per base pair
  Fiber path;
  std::uint32_t anchor = 0;        // base pair that stays in place
  double anchor_s_nm = 0.0;        // its arc length along the path
  double anchor_angle_rad = 0.0;   // its rotation about the axis
  std::uint32_t base_pairs() const { return static_cast<std::uint32_t>(bases.size()); }
};

// Parameters are assumed validated (scene layer): base_pairs >= 2, bp_per_turn >= 2.5.
DnaModel build_dna(const DnaParams& params, std::uint64_t seed, std::uint64_t object = 2);

// Instances of base pair k: 6k + 3 strand + g, g = 0 phosphate, 1 sugar, 2 base (strand 0 = I).
// template_id = bdna::Group; pf = strand; row = base pair; mt = -1; phase: free = wound,
// cap = unwinding, assembled = unwound.
inline constexpr int kDnaInstancesPerBasePair = 6;
void evaluate_dna(const DnaModel& model, double t, Frame& out);

// Base pair frames at time t (world_from_base_pair: +z along the axis, +x the dyad), for tests and
// exporters that place atoms.
std::vector<Transform> dna_base_pair_frames(const DnaModel& model, double t);

}  // namespace tubule
