// `tubule fit`: estimates the four two-state parameters (Dogterom & Leibler 1993) from a length trace,
// measured or simulated. The trace is segmented into growth, shrinkage and pauses by the sign of each
// sampling interval's slope (|slope| <= pause threshold is a pause); speeds are the length change over
// the time of the intervals lying wholly inside a run; an interval at the edge of a run, which holds
// the switch, is split between its two neighbours' speeds, so the time spent in each phase is not
// biased by the sampling; the frequencies are the counts of switches over the time spent in the phase
// they leave: catastrophes per second of growth, rescues per second of shrinkage. A shrink -> grow
// switch at (near) zero length is a nucleation, not a rescue.
//
// Runs shorter than one sampling interval leave a slope short of the run's speed: such an interval
// counts as a switch there and back (see FitOptions::hidden_switches).
// Limits: two such short runs in one interval count once; sample at least a few times per mean run. On
// noisy measured traces, set min_excursion_um so that noise does not count as switches, and consider
// hidden_switches = false.
#pragma once

#include "dynamics/length_track.h"

#include <cstdint>
#include <string>

namespace tubule {

struct FitOptions {
  double pause_um_per_min = 0.1;   // |slope| at or below this is a pause
  double nucleation_um = 0.05;     // a shrink -> grow switch at or below this length is a nucleation
  double min_excursion_um = 0.0;   // runs changing the length by less are merged into the previous run
  // An interval inside a run whose slope falls short of the run's speed by more than hidden_fraction of
  // the way to the opposite speed holds a switch there and back, too short to be sampled: count both.
  // Off when the trace has pauses (a pause would look the same).
  bool hidden_switches = true;
  double hidden_fraction = 0.1;
};

struct FitResult {
  double growth_um_per_min = 0.0;
  double shrink_um_per_min = 0.0;
  double catastrophe_per_s = 0.0;
  double rescue_per_s = 0.0;
  double time_growing_s = 0.0;
  double time_shrinking_s = 0.0;
  double time_paused_s = 0.0;
  std::int64_t catastrophes = 0;
  std::int64_t rescues = 0;
  std::int64_t nucleations = 0;
  std::int64_t samples = 0;
};

// Throws InputError when the trace cannot be fitted (fewer than 3 points, no growth or no shrinkage).
FitResult fit_instability(const LengthTrace& trace, const FitOptions& options = {}, const std::string& source = "");

std::string fit_result_json(const FitResult& r);
std::string fit_result_text(const FitResult& r);

}  // namespace tubule
