#include "dynamics/fit.h"

#include "core/error.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tubule {
namespace {

struct Interval {
  double dt = 0.0;
  double dl = 0.0;
  GrowthPhase cls = GrowthPhase::Paused;
  std::size_t run = 0;
};

struct Run {
  GrowthPhase cls = GrowthPhase::Paused;
  std::size_t first = 0, last = 0;  // intervals
  double change_um = 0.0;
};

std::vector<Run> make_runs(std::vector<Interval>& iv) {
  std::vector<Run> runs;
  for (std::size_t k = 0; k < iv.size(); ++k) {
    if (runs.empty() || runs.back().cls != iv[k].cls) runs.push_back({iv[k].cls, k, k, 0.0});
    runs.back().last = k;
    runs.back().change_um += iv[k].dl;
    iv[k].run = runs.size() - 1;
  }
  return runs;
}

}  // namespace

FitResult fit_instability(const LengthTrace& trace, const FitOptions& options, const std::string& source) {
  const auto& pts = trace.points;
  if (pts.size() < 3) throw InputError({source}, fmt::format("a fit needs at least 3 points, the trace has {}", pts.size()));
  const double pause = options.pause_um_per_min / 60.0;
  std::vector<Interval> iv(pts.size() - 1);
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    iv[k].dt = pts[k + 1].t_s - pts[k].t_s;
    iv[k].dl = pts[k + 1].length_um - pts[k].length_um;
    double slope = iv[k].dt > 0 ? iv[k].dl / iv[k].dt : 0.0;
    iv[k].cls = slope > pause ? GrowthPhase::Growing : (slope < -pause ? GrowthPhase::Shrinking : GrowthPhase::Paused);
  }
  std::vector<Run> runs = make_runs(iv);
  if (options.min_excursion_um > 0.0) {
    // Small excursions are noise: give them the class of the run before and merge.
    for (std::size_t r = 1; r < runs.size(); ++r) {
      if (std::abs(runs[r].change_um) < options.min_excursion_um && runs[r].cls != GrowthPhase::Paused)
        for (std::size_t k = runs[r].first; k <= runs[r].last; ++k) iv[k].cls = runs[r - 1].cls;
    }
    runs = make_runs(iv);
  }

  // Speeds from the intervals wholly inside runs (both neighbours in the same run).
  auto speed = [&](GrowthPhase cls) {
    double dl = 0.0, dt = 0.0, dl_all = 0.0, dt_all = 0.0;
    for (std::size_t k = 0; k < iv.size(); ++k) {
      if (iv[k].cls != cls) continue;
      dl_all += iv[k].dl;
      dt_all += iv[k].dt;
      const Run& r = runs[iv[k].run];
      if (k == r.first || k == r.last) continue;
      dl += iv[k].dl;
      dt += iv[k].dt;
    }
    if (dt > 0.0) return std::abs(dl / dt);
    return dt_all > 0.0 ? std::abs(dl_all / dt_all) : 0.0;
  };
  double vg = speed(GrowthPhase::Growing), vs = speed(GrowthPhase::Shrinking);
  if (vg <= 0.0) throw InputError({source}, "the trace never grows: no growth speed or catastrophe frequency to fit");
  if (vs <= 0.0) throw InputError({source}, "the trace never shrinks: no shrink speed or rescue frequency to fit");
  auto signed_speed = [&](GrowthPhase cls) {
    return cls == GrowthPhase::Growing ? vg : (cls == GrowthPhase::Shrinking ? -vs : 0.0);
  };

  // Pauses long enough to be pauses (two or more intervals); a single flat interval is usually a switch.
  bool has_pauses = false;
  for (const Run& r : runs) has_pauses = has_pauses || (r.cls == GrowthPhase::Paused && r.last > r.first);
  FitResult res;
  res.samples = static_cast<std::int64_t>(pts.size());
  auto add_time = [&](GrowthPhase cls, double dt) {
    if (cls == GrowthPhase::Growing) res.time_growing_s += dt;
    else if (cls == GrowthPhase::Shrinking) res.time_shrinking_s += dt;
    else res.time_paused_s += dt;
  };
  // Times: an interval at a run edge is split between its class and the neighbouring run's class.
  for (std::size_t k = 0; k < iv.size(); ++k) {
    const Run& r = runs[iv[k].run];
    std::size_t ri = iv[k].run;
    const Run* other = nullptr;
    if (k == r.first && ri > 0) other = &runs[ri - 1];
    else if (k == r.last && ri + 1 < runs.size()) other = &runs[ri + 1];
    if (!other) {
      // Inside a run: a slope well short of the run's speed hides a switch there and back, shorter than
      // the sampling interval (a catastrophe and a rescue inside one growth interval, or the reverse).
      if (options.hidden_switches && iv[k].cls != GrowthPhase::Paused && iv[k].dt > 0.0) {
        GrowthPhase opp = iv[k].cls == GrowthPhase::Growing ? GrowthPhase::Shrinking : GrowthPhase::Growing;
        double va = signed_speed(iv[k].cls), vb = signed_speed(opp);
        double a = std::clamp((iv[k].dl - vb * iv[k].dt) / (va - vb), 0.0, iv[k].dt);
        if (iv[k].dt - a > options.hidden_fraction * iv[k].dt) {
          add_time(iv[k].cls, a);
          add_time(opp, iv[k].dt - a);
          ++res.catastrophes;
          // The lowest the end can have reached: all of the shrinking first.
          double shrink_s = iv[k].cls == GrowthPhase::Shrinking ? a : iv[k].dt - a;
          if (pts[k].length_um - vs * shrink_s <= options.nucleation_um) ++res.nucleations;
          else ++res.rescues;
          continue;
        }
      }
      add_time(iv[k].cls, iv[k].dt);
      continue;
    }
    double va = signed_speed(iv[k].cls), vb = signed_speed(other->cls);
    double a = va != vb ? std::clamp((iv[k].dl - vb * iv[k].dt) / (va - vb), 0.0, iv[k].dt) : iv[k].dt;
    add_time(iv[k].cls, a);
    add_time(other->cls, iv[k].dt - a);
  }

  // Switches between moving runs (pauses in between are skipped).
  const Run* last_moving = nullptr;
  for (const Run& r : runs) {
    if (r.cls == GrowthPhase::Paused) continue;
    if (last_moving && last_moving->cls != r.cls) {
      if (r.cls == GrowthPhase::Shrinking) {
        ++res.catastrophes;
      } else {
        // Length at the switch: the lowest sample around it, or the meeting point of the two lines.
        // Length at the switch: the lowest sample from the last shrinking interval to the first growing
        // one, or lower where an interval holds the switch (shrinking first, then growing).
        double lmin = std::numeric_limits<double>::infinity();
        for (std::size_t k = last_moving->last; k <= r.first; ++k) {
          const Interval& in = iv[k];
          double b = std::clamp((vg * in.dt - in.dl) / (vg + vs), 0.0, in.dt);  // shrinking part
          lmin = std::min({lmin, pts[k].length_um, pts[k + 1].length_um, pts[k].length_um - vs * b});
        }
        if (lmin <= options.nucleation_um) ++res.nucleations;
        else ++res.rescues;
      }
    }
    last_moving = &r;
  }
  res.growth_um_per_min = vg * 60.0;
  res.shrink_um_per_min = vs * 60.0;
  res.catastrophe_per_s = res.time_growing_s > 0 ? static_cast<double>(res.catastrophes) / res.time_growing_s : 0.0;
  res.rescue_per_s = res.time_shrinking_s > 0 ? static_cast<double>(res.rescues) / res.time_shrinking_s : 0.0;
  return res;
}

std::string fit_result_json(const FitResult& r) {
  return fmt::format(
      "{{\n  \"growth_um_per_min\": {:.6g},\n  \"shrink_um_per_min\": {:.6g},\n  \"catastrophe_per_s\": {:.6g},\n"
      "  \"rescue_per_s\": {:.6g},\n  \"time_growing_s\": {:.6g},\n  \"time_shrinking_s\": {:.6g},\n"
      "  \"time_paused_s\": {:.6g},\n  \"catastrophes\": {},\n  \"rescues\": {},\n  \"nucleations\": {},\n"
      "  \"samples\": {}\n}}\n",
      r.growth_um_per_min, r.shrink_um_per_min, r.catastrophe_per_s, r.rescue_per_s, r.time_growing_s,
      r.time_shrinking_s, r.time_paused_s, r.catastrophes, r.rescues, r.nucleations, r.samples);
}

std::string fit_result_text(const FitResult& r) {
  return fmt::format(
      "growth speed       {:.4g} um/min\n"
      "shrink speed       {:.4g} um/min\n"
      "catastrophe        {:.4g} /s  ({} in {:.1f} s of growth)\n"
      "rescue             {:.4g} /s  ({} in {:.1f} s of shrinkage; {} regrowths from zero length not counted)\n"
      "paused             {:.1f} s\n",
      r.growth_um_per_min, r.shrink_um_per_min, r.catastrophe_per_s, r.catastrophes, r.time_growing_s, r.rescue_per_s,
      r.rescues, r.time_shrinking_s, r.nucleations, r.time_paused_s);
}

}  // namespace tubule
