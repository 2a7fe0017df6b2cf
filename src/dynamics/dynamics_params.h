// The scene's length-over-time keys ([microtubules.dynamics]): where each microtubule's L(t) comes
// from (DESIGN.md "Dynamics"): a stochastic two-state history per microtubule (instability.h), a
// measured trace CSV (trace_csv.h), or keyframes (`length_um` as a track). The rates, the pauses and the
// nucleation delay may be keyframed (instability.h RateSchedule); like every key here they shape the
// history at build time.
#pragma once

#include "anim/track.h"
#include "dynamics/instability.h"

#include <string>

namespace tubule {

enum class LengthSource {
  Stochastic,  // each microtubule its own history (its own random stream)
  Measured,    // trace_csv, the same trace for every microtubule
  Keyframes,   // length_um as a keyframed track (or a constant)
};

struct DynamicsParams {
  LengthSource source = LengthSource::Stochastic;
  std::string preset;  // "" = the rates below; else a preset of instability.h, which then gives the rates
  // Two-state rates (defaults: Cassimeris, Pryer & Salmon 1988 JCB 107:2223, newt lung cells).
  Param growth_um_per_min = 7.2;
  Param shrink_um_per_min = 17.3;
  Param catastrophe_per_s = 0.014;
  Param rescue_per_s = 0.044;
  Param pause_per_s = 0.0;
  Param pause_mean_s = 10.0;
  Param nucleation_delay_s = 0.0;
  double initial_length_um = 1.0;
  double warmup_s = 0.0;  // simulated before t = 0 so that a population starts out of step
  // Measured trace.
  std::string trace_csv;         // path, relative to the scene file
  Interp trace_interp = Interp::Linear;  // "linear" or "smooth" (monotone cubic)
  // Keyframes.
  Param length_um = 2.0;
  bool operator==(const DynamicsParams&) const = default;

  // The instability parameters (preset or rates), growth stalling at max_length_um.
  InstabilityParams instability(double max_length_um) const;
};

inline InstabilityParams DynamicsParams::instability(double max_length_um) const {
  InstabilityParams p;
  RateSchedule r{growth_um_per_min, shrink_um_per_min, catastrophe_per_s, rescue_per_s,
                 pause_per_s,       pause_mean_s,      nucleation_delay_s};
  if (const InstabilityPreset* pre = preset.empty() ? nullptr : find_instability_preset(preset)) {
    p = pre->params;  // the preset's rates and pauses, constant
    r = {p.growth_um_per_min, p.shrink_um_per_min, p.catastrophe_per_s, p.rescue_per_s,
         p.pause_per_s,       p.pause_mean_s,      nucleation_delay_s};
    if (!pre->frequencies_cited) {  // the frequencies are the keys' (validate requires them)
      p.catastrophe_per_s = catastrophe_per_s.at(0.0);
      p.rescue_per_s = rescue_per_s.at(0.0);
      r.catastrophe_per_s = catastrophe_per_s;
      r.rescue_per_s = rescue_per_s;
    }
  } else {
    p.growth_um_per_min = growth_um_per_min.at(0.0);
    p.shrink_um_per_min = shrink_um_per_min.at(0.0);
    p.catastrophe_per_s = catastrophe_per_s.at(0.0);
    p.rescue_per_s = rescue_per_s.at(0.0);
    p.pause_per_s = pause_per_s.at(0.0);
    p.pause_mean_s = pause_mean_s.at(0.0);
  }
  p.nucleation_delay_s = nucleation_delay_s.at(0.0);
  for (const Param* q : {&r.growth_um_per_min, &r.shrink_um_per_min, &r.catastrophe_per_s, &r.rescue_per_s,
                         &r.pause_per_s, &r.pause_mean_s, &r.nucleation_delay_s})
    if (q->animated()) p.schedule = r;
  p.initial_length_um = std::min(initial_length_um, max_length_um);
  p.warmup_s = warmup_s;
  p.max_length_um = max_length_um;
  return p;
}

}  // namespace tubule
