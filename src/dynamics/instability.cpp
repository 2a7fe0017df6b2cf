#include "dynamics/instability.h"

#include "core/error.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace tubule {

void validate_instability(const InstabilityParams& p, std::vector<std::string>& problems, std::string_view prefix) {
  auto need = [&](std::string_view key, double x, bool positive) {
    if (!std::isfinite(x) || x < 0.0 || (positive && x == 0.0)) {
      problems.push_back(fmt::format("{}{} = {} must be {} (a finite rate or speed)", prefix, key, x,
                                     positive ? "> 0" : ">= 0"));
    }
  };
  need("initial_length_um", p.initial_length_um, false);
  need("warmup_s", p.warmup_s, false);
  if (const RateSchedule* r = p.schedule ? &*p.schedule : nullptr) {
    // A keyframed value must stay in range at every time; a track's extremes are its keys (linear or
    // smooth interpolation never overshoots them, anim/track.h).
    need("growth_um_per_min", r->growth_um_per_min.min_value(), true);
    need("shrink_um_per_min", r->shrink_um_per_min.min_value(), true);
    need("catastrophe_per_s", r->catastrophe_per_s.min_value(), false);
    need("rescue_per_s", r->rescue_per_s.min_value(), false);
    need("pause_per_s", r->pause_per_s.min_value(), false);
    need("nucleation_delay_s", r->nucleation_delay_s.min_value(), false);
    if (r->pause_per_s.max_value() > 0.0) need("pause_mean_s", r->pause_mean_s.min_value(), true);
  } else {
    need("growth_um_per_min", p.growth_um_per_min, true);
    need("shrink_um_per_min", p.shrink_um_per_min, true);
    need("catastrophe_per_s", p.catastrophe_per_s, false);
    need("rescue_per_s", p.rescue_per_s, false);
    need("pause_per_s", p.pause_per_s, false);
    need("nucleation_delay_s", p.nucleation_delay_s, false);
    if (p.pause_per_s > 0.0) need("pause_mean_s", p.pause_mean_s, true);
  }
  if (!(p.max_length_um > 0.0)) problems.push_back(fmt::format("{}max_length_um = {} must be > 0", prefix, p.max_length_um));
  if (p.initial_length_um > p.max_length_um)
    problems.push_back(fmt::format("{}initial_length_um = {} is longer than max_length_um = {}", prefix,
                                   p.initial_length_um, p.max_length_um));
}

double drift_um_per_s(const InstabilityParams& p) {
  double vg = p.growth_um_per_min / 60.0, vs = p.shrink_um_per_min / 60.0;
  double sum = p.catastrophe_per_s + p.rescue_per_s;
  if (sum <= 0.0) return vg;  // never switches: grows for ever
  return (vg * p.rescue_per_s - vs * p.catastrophe_per_s) / sum;
}

bool bounded(const InstabilityParams& p) { return drift_um_per_s(p) < 0.0; }

double mean_length_um(const InstabilityParams& p) {
  if (!bounded(p)) return std::numeric_limits<double>::infinity();
  double vg = p.growth_um_per_min / 60.0, vs = p.shrink_um_per_min / 60.0;
  return vg * vs / (vs * p.catastrophe_per_s - vg * p.rescue_per_s);
}

namespace {

enum class State { Growing, Shrinking, Paused, Nucleating, Stalled };

GrowthPhase phase_of(State s) {
  switch (s) {
    case State::Growing: return GrowthPhase::Growing;
    case State::Shrinking: return GrowthPhase::Shrinking;
    default: return GrowthPhase::Paused;
  }
}

// Exponential waiting time; infinite for a zero rate.
double wait(RandomStream& rng, double rate) {
  return rate > 0.0 ? rng.exponential(rate) : std::numeric_limits<double>::infinity();
}

// Drops the warm-up: the trace starts at t = 0 with the length the history had reached there.
LengthTrace drop_warmup(LengthTrace tr, double t_begin) {
  if (t_begin >= 0.0) return tr;
  LengthTrack whole = LengthTrack::from_trace(tr);
  LengthTrace out;
  out.points.push_back({0.0, whole.length_um(0.0)});
  out.phases.push_back(whole.phase(0.0));
  for (std::size_t k = 0; k < tr.points.size(); ++k) {
    if (tr.points[k].t_s <= 0.0) continue;
    out.points.push_back(tr.points[k]);
    out.phases.push_back(tr.phases[k]);
  }
  return out;
}

// A run with a RateSchedule (see the header): pieces of at most kScheduleStepS, a knot at the end of
// every piece and at every event. Each hazard keeps its exponential draw ("budget") across pieces and
// is spent by the rate's integral; the state's competing events race as in the constant case.
LengthTrace simulate_scheduled(const InstabilityParams& p, double duration_s, RandomStream& rng) {
  const RateSchedule& r = *p.schedule;
  const double t_begin = -std::max(0.0, p.warmup_s), t_end = std::max(0.0, duration_s);
  const double lmax = p.max_length_um;
  auto integral = [](const Param& q, double a, double b) { return q.integral_to(b) - q.integral_to(a); };
  auto budget = [&] { return rng.exponential(1.0); };
  LengthTrace tr;
  double t = t_begin, len = std::clamp(p.initial_length_um, 0.0, lmax);
  State state = len >= lmax ? State::Stalled : State::Growing, resume = State::Growing;
  double switch_budget = budget(), pause_budget = budget();  // catastrophe or rescue; pause entry
  double fixed_end = t;  // Paused, Nucleating: the drawn end of the wait
  auto enter = [&](State s) {
    if ((s == State::Growing || s == State::Shrinking || s == State::Stalled) && s != state) switch_budget = budget();
    if (s == State::Paused) fixed_end = t + wait(rng, 1.0 / r.pause_mean_s.at(t));
    if (s == State::Nucleating) fixed_end = t + wait(rng, 1.0 / r.nucleation_delay_s.at(t));
    if (s == State::Growing || s == State::Shrinking) pause_budget = budget();
    state = s;
  };
  auto push = [&] {
    tr.points.push_back({t, len});
    tr.phases.push_back(phase_of(state));
  };
  push();
  while (t < t_end) {
    double b = std::min(t_end, t + kScheduleStepS);
    if (state == State::Paused || state == State::Nucleating) {
      if (fixed_end < b) {
        t = fixed_end;
        enter(state == State::Paused ? resume : State::Growing);
        push();
      } else {
        t = b;
        push();
      }
      continue;
    }
    // Over [t, b]: the length change and the hazards of the state's events.
    bool growing = state == State::Growing || state == State::Stalled;
    double dl = state == State::Stalled ? 0.0
                                        : (growing ? 1.0 : -1.0) *
                                              integral(growing ? r.growth_um_per_min : r.shrink_um_per_min, t, b) / 60.0;
    double h_switch = integral(growing ? r.catastrophe_per_s : r.rescue_per_s, t, b);
    double h_pause = state == State::Stalled ? 0.0 : integral(r.pause_per_s, t, b);
    // Fractions of the piece at which each event happens (> 1: not in this piece).
    constexpr double kNever = std::numeric_limits<double>::infinity();
    double u_switch = h_switch > 0.0 ? switch_budget / h_switch : kNever;
    double u_pause = h_pause > 0.0 ? pause_budget / h_pause : kNever;
    double u_edge = kNever;
    if (dl > 0.0) u_edge = (lmax - len) / dl;
    if (dl < 0.0) u_edge = len / -dl;
    double u = std::min({u_switch, u_pause, u_edge});
    if (u >= 1.0) {  // no event: spend the budgets, move the length
      switch_budget -= h_switch;
      pause_budget -= h_pause;
      len = std::clamp(len + dl, 0.0, lmax);
      t = b;
      push();
      continue;
    }
    double te = t + u * (b - t);
    double dl_e = state == State::Stalled ? 0.0
                                          : (growing ? 1.0 : -1.0) *
                                                integral(growing ? r.growth_um_per_min : r.shrink_um_per_min, t, te) / 60.0;
    switch_budget -= u * h_switch;
    pause_budget -= u * h_pause;
    t = te;
    if (u == u_edge) {
      len = dl > 0.0 ? lmax : 0.0;
      if (dl > 0.0) {
        enter(State::Stalled);
      } else {
        enter(r.nucleation_delay_s.at(t) > 0.0 ? State::Nucleating : State::Growing);
      }
    } else if (u == u_switch) {
      len = std::clamp(len + dl_e, 0.0, lmax);
      enter(growing ? State::Shrinking : State::Growing);
    } else {
      len = std::clamp(len + dl_e, 0.0, lmax);
      resume = state;
      enter(State::Paused);
    }
    push();
  }
  return drop_warmup(std::move(tr), t_begin);
}

}  // namespace

LengthTrace simulate_instability(const InstabilityParams& p, double duration_s, RandomStream& rng) {
  if (p.schedule) return simulate_scheduled(p, duration_s, rng);
  const double vg = p.growth_um_per_min / 60.0, vs = p.shrink_um_per_min / 60.0;
  const double t_begin = -std::max(0.0, p.warmup_s), t_end = std::max(0.0, duration_s);
  const double lmax = p.max_length_um;
  LengthTrace tr;
  double t = t_begin, len = std::clamp(p.initial_length_um, 0.0, lmax);
  State state = len >= lmax ? State::Stalled : State::Growing;
  State resume = State::Growing;  // the state a pause returns to
  auto push = [&] {
    tr.points.push_back({t, len});
    tr.phases.push_back(phase_of(state));
  };
  push();
  while (t < t_end) {
    double speed = 0.0, dt = 0.0;
    bool hit_zero = false;
    State next = state;
    switch (state) {
      case State::Growing: {
        speed = vg;
        double cat = wait(rng, p.catastrophe_per_s), pause = wait(rng, p.pause_per_s);
        double hit = (lmax - len) / vg;
        dt = std::min({cat, pause, hit});
        next = dt == hit ? State::Stalled : (dt == cat ? State::Shrinking : State::Paused);
        resume = State::Growing;
        break;
      }
      case State::Shrinking: {
        speed = -vs;
        double res = wait(rng, p.rescue_per_s), pause = wait(rng, p.pause_per_s);
        double hit = len / vs;
        dt = std::min({res, pause, hit});
        if (dt == hit) {
          hit_zero = true;
          next = p.nucleation_delay_s > 0.0 ? State::Nucleating : State::Growing;
        } else {
          next = dt == res ? State::Growing : State::Paused;
        }
        resume = State::Shrinking;
        break;
      }
      case State::Paused:
        dt = wait(rng, 1.0 / p.pause_mean_s);
        next = resume;
        break;
      case State::Nucleating:
        dt = wait(rng, 1.0 / p.nucleation_delay_s);
        next = State::Growing;
        break;
      case State::Stalled:
        // At the edge: the growing end keeps its catastrophe hazard.
        dt = wait(rng, p.catastrophe_per_s);
        next = State::Shrinking;
        break;
    }
    if (!std::isfinite(dt) || t + dt >= t_end) {
      len = std::clamp(len + speed * (t_end - t), 0.0, lmax);
      t = t_end;
      tr.points.push_back({t, len});
      tr.phases.push_back(phase_of(state));
      break;
    }
    t += dt;
    if (next == State::Stalled) {
      len = lmax;
    } else if (hit_zero) {
      len = 0.0;
    } else {
      len = std::clamp(len + speed * dt, 0.0, lmax);
    }
    state = next;
    push();
  }
  return drop_warmup(std::move(tr), t_begin);
}

LengthTrace sample_trace(const LengthTrace& exact, double interval_s) {
  TUBULE_CHECK(interval_s > 0.0);
  LengthTrack track = LengthTrack::from_trace(exact);
  LengthTrace out;
  double t0 = track.begin_s(), t1 = track.end_s();
  auto n = static_cast<std::int64_t>(std::floor((t1 - t0) / interval_s + 1e-9));
  for (std::int64_t k = 0; k <= n; ++k) {
    double t = t0 + static_cast<double>(k) * interval_s;
    LengthSample s = track.sample(t);
    out.points.push_back({t, s.length_um});
    out.phases.push_back(s.phase);
  }
  return out;
}

void TraceStatistics::add(const TraceStatistics& o) {
  time_growing_s += o.time_growing_s;
  time_shrinking_s += o.time_shrinking_s;
  time_paused_s += o.time_paused_s;
  catastrophes += o.catastrophes;
  rescues += o.rescues;
  nucleations += o.nucleations;
  length_time_integral_um_s += o.length_time_integral_um_s;
  duration_s += o.duration_s;
}

TraceStatistics trace_statistics(const LengthTrace& exact, double from_s) {
  TraceStatistics st;
  const auto& pts = exact.points;
  const auto& ph = exact.phases;
  TUBULE_CHECK_EQ(pts.size(), ph.size());
  GrowthPhase last_moving = GrowthPhase::Paused;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    double a = std::max(pts[k].t_s, from_s), b = pts[k + 1].t_s;
    GrowthPhase p = ph[k];
    bool counted = pts[k].t_s >= from_s;
    if (p != GrowthPhase::Paused) {
      if (counted && last_moving == GrowthPhase::Growing && p == GrowthPhase::Shrinking) ++st.catastrophes;
      if (counted && last_moving == GrowthPhase::Shrinking && p == GrowthPhase::Growing) {
        if (pts[k].length_um <= 0.0) ++st.nucleations;
        else ++st.rescues;
      }
      last_moving = p;
    }
    if (b <= a) continue;
    double dt = b - a;
    // Length at a (the piece is linear).
    double u = (a - pts[k].t_s) / (pts[k + 1].t_s - pts[k].t_s);
    double la = pts[k].length_um + u * (pts[k + 1].length_um - pts[k].length_um);
    st.length_time_integral_um_s += 0.5 * (la + pts[k + 1].length_um) * dt;
    st.duration_s += dt;
    if (p == GrowthPhase::Growing) st.time_growing_s += dt;
    else if (p == GrowthPhase::Shrinking) st.time_shrinking_s += dt;
    else st.time_paused_s += dt;
  }
  return st;
}

// --- Presets ---------------------------------------------------------------------------------------

namespace {

// Pause entry rate giving a fraction f of the time paused when pauses last `mean_s` on average:
// paused / moving = rate * mean_s.
constexpr double pause_rate(double fraction, double mean_s) { return fraction / ((1.0 - fraction) * mean_s); }

// Walker et al. 1988: plus-end association 8.9 /uM/s and dissociation 44 /s, so at 10 uM tubulin the
// end gains 89 - 44 = 45 dimers/s; rapid shortening 733 dimers/s. One dimer adds 8.1 nm / 13 to the
// length of a 13-protofilament tube (dimer repeat 8.1 nm, Baker & Amos 1978).
constexpr double kDimerLengthUm = 0.0081 / 13.0;
constexpr double kWalkerGrowthUmPerMin = (8.9 * 10.0 - 44.0) * kDimerLengthUm * 60.0;  // ~1.7 um/min
constexpr double kWalkerShrinkUmPerMin = 733.0 * kDimerLengthUm * 60.0;                // ~27 um/min

// Rusan et al. 2001 (LLC-Pk1 cells; interphase -> mitosis: catastrophe x2, rescue / 4, time paused 73.5% ->
// 11.4%, speeds unchanged). SCIENCE.md gives the ratios, not the absolute interphase rates, so the
// interphase presets take the Cassimeris 1988 speeds and frequencies as the base (check).
constexpr double kPauseMeanS = 10.0;  // mean pause duration (check): not in SCIENCE.md

InstabilityParams make(double vg, double vs, double fcat, double fres, double pause_fraction = 0.0) {
  InstabilityParams p;
  p.growth_um_per_min = vg;
  p.shrink_um_per_min = vs;
  p.catastrophe_per_s = fcat;
  p.rescue_per_s = fres;
  p.pause_mean_s = kPauseMeanS;
  p.pause_per_s = pause_fraction > 0.0 ? pause_rate(pause_fraction, kPauseMeanS) : 0.0;
  return p;
}

}  // namespace

std::span<const InstabilityPreset> instability_presets() {
  static const std::array<InstabilityPreset, 4> presets{{
      {"walker1988-invitro",
       "Walker et al. 1988 JCB 107:1437, plus end at 10 uM tubulin: growth from on 8.9 /uM/s and off 44 /s, "
       "rapid shortening 733 dimers/s; the catastrophe and rescue frequencies are the user's (Table III of the "
       "paper could not be checked here)",
       make(kWalkerGrowthUmPerMin, kWalkerShrinkUmPerMin, 0.0, 0.0), false},
      {"cassimeris1988-invivo", "Cassimeris, Pryer & Salmon 1988 JCB 107:2223, newt lung cells in vivo",
       make(7.2, 17.3, 0.014, 0.044)},
      {"rusan2001-interphase",
       "Rusan et al. 2001 MBoC 12:971, interphase: 73.5% of the time paused; speeds and frequencies from "
       "Cassimeris 1988 (check); mean pause 10 s (check)",
       make(7.2, 17.3, 0.014, 0.044, 0.735)},
      {"rusan2001-mitosis",
       "Rusan et al. 2001 MBoC 12:971, mitosis: catastrophe x2, rescue / 4 and 11.4% paused relative to "
       "interphase (Cassimeris 1988 base, check); bounded, <L> ~ 5.1 um",
       make(7.2, 17.3, 0.028, 0.011, 0.114)},
  }};
  return presets;
}

const InstabilityPreset* find_instability_preset(std::string_view name) {
  for (const InstabilityPreset& p : instability_presets())
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace tubule
