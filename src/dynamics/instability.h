// Dynamic instability as a stochastic two-state model (Dogterom & Leibler 1993, PRL 70:1347): a plus
// end grows at v_g until a catastrophe (rate f_cat per s of growth), then shrinks at v_s until a rescue
// (rate f_res per s of shrinkage). Optional pauses interrupt either state (rate pause_per_s, mean
// duration pause_mean_s) and resume it, so they change the time scale but not f_cat, f_res or the
// length distribution. A microtubule that shrinks to zero length waits (exponentially, mean
// nucleation_delay_s; 0 = at once) and is nucleated again, growing; with no delay this is the reflecting
// boundary of Dogterom & Leibler, under which lengths are exponential with the mean below when J < 0.
// At max_length_um (the cell edge, or the end of the fiber) growth stalls until a catastrophe.
//
// The simulation is event-driven and exact: every waiting time is drawn from the exponential
// distribution of the current state (RandomStream, core/random.h), and the length between events is
// linear, so the trace's knots are the event times themselves. One stream per microtubule keeps every
// history independent and reproducible.
//
// Rates that change during a run (keyframed scene keys: a drug washed in, a temperature step) follow
// a RateSchedule: the simulation then steps time in pieces of at most kScheduleStepS, integrating the
// speeds exactly (Param::integral_to) and each hazard (catastrophe, rescue, pause entry) as its exact
// integral over the piece, an event falling where the cumulative hazard reaches its exponential draw
// (linear within a piece). A wait (a pause, the delay before nucleation) is drawn when it starts, with
// the mean of that time: a pause begun before a change of pause_mean_s keeps the length it was given.
//
// Not modelled: length- or age-dependent catastrophe (Gardner 2011), minus-end dynamics and tubulin
// depletion.
#pragma once

#include "anim/track.h"
#include "core/random.h"
#include "dynamics/length_track.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tubule {

// The rates as functions of time (t < 0, the warm-up, holds the first key's value).
struct RateSchedule {
  Param growth_um_per_min, shrink_um_per_min, catastrophe_per_s, rescue_per_s;
  Param pause_per_s = 0.0, pause_mean_s = 10.0, nucleation_delay_s = 0.0;
  bool operator==(const RateSchedule&) const = default;
};
inline constexpr double kScheduleStepS = 0.1;  // knot spacing of a scheduled run

struct InstabilityParams {
  // Defaults: newt lung cells in vivo, Cassimeris, Pryer & Salmon 1988 JCB 107:2223.
  double growth_um_per_min = 7.2;
  double shrink_um_per_min = 17.3;
  double catastrophe_per_s = 0.014;
  double rescue_per_s = 0.044;
  double pause_per_s = 0.0;         // rate of entering a pause from growth or shrinkage
  double pause_mean_s = 10.0;       // mean pause duration
  double nucleation_delay_s = 0.0;  // mean wait at zero length before regrowth; 0 = at once
  double initial_length_um = 0.0;   // length at the start of the run (warm-up included)
  double max_length_um = std::numeric_limits<double>::infinity();  // growth stalls here
  double warmup_s = 0.0;            // simulated before t = 0, so a population starts out of step
  // When set, this replaces the constant rates, pauses and delay above (which then hold their values at
  // t = 0, for the theory below).
  std::optional<RateSchedule> schedule;
  bool operator==(const InstabilityParams&) const = default;
};

// User-facing check of the parameters (negative or non-finite rates and speeds); the messages name
// the keys with `prefix` (e.g. "microtubule[3].dynamics." or "--").
void validate_instability(const InstabilityParams& p, std::vector<std::string>& problems,
                          std::string_view prefix = "");

// Theory (Dogterom & Leibler 1993), speeds in um/s.
double drift_um_per_s(const InstabilityParams& p);  // J = (v_g f_res - v_s f_cat) / (f_cat + f_res)
bool bounded(const InstabilityParams& p);            // J < 0
// <L> = v_g v_s / (v_s f_cat - v_g f_res) for J < 0 (infinite otherwise), without pauses or delay.
double mean_length_um(const InstabilityParams& p);

// Simulates [0, duration_s]; the knots are the events, with the exact phase of each piece.
LengthTrace simulate_instability(const InstabilityParams& p, double duration_s, RandomStream& rng);

// The trace sampled every `interval_s` (as a microscope would record it), phases of the sampled
// pieces from the exact trace. interval_s > 0.
LengthTrace sample_trace(const LengthTrace& exact, double interval_s);

// Counts on an exact trace (knots at the events): catastrophes per time growing, rescues per time
// shrinking (a regrowth from zero length is a nucleation, not a rescue), time-averaged length.
struct TraceStatistics {
  double time_growing_s = 0.0;
  double time_shrinking_s = 0.0;
  double time_paused_s = 0.0;
  std::int64_t catastrophes = 0;
  std::int64_t rescues = 0;
  std::int64_t nucleations = 0;
  double length_time_integral_um_s = 0.0;  // integral of L dt
  double duration_s = 0.0;
  double mean_length_um() const { return duration_s > 0 ? length_time_integral_um_s / duration_s : 0.0; }
  void add(const TraceStatistics& o);
};
// Statistics of the part of the trace in [from_s, end].
TraceStatistics trace_statistics(const LengthTrace& exact, double from_s = -std::numeric_limits<double>::infinity());

// --- Presets ---------------------------------------------------------------------------------------

struct InstabilityPreset {
  std::string_view name;
  std::string_view citation;
  InstabilityParams params;
  // False when the source gives the speeds only: the catastrophe and rescue frequencies then come from
  // the user (the scene's keys, simulate's options), never from a number without a source.
  bool frequencies_cited = true;
};

// walker1988-invitro, cassimeris1988-invivo, rusan2001-interphase, rusan2001-mitosis (sources in
// instability.cpp and docs/science.md).
std::span<const InstabilityPreset> instability_presets();
// nullptr when unknown.
const InstabilityPreset* find_instability_preset(std::string_view name);

}  // namespace tubule
