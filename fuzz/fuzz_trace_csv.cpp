// fuzz_trace_csv: a length trace CSV as text -> parse_length_trace_csv, then what the scene and the CLI
// do with a trace that reads: LengthTrack::from_trace (scene validation), from_points with the trace's
// lengths cut at a fiber's length, linear and smooth (cap/microtubules.cpp), sampling it, `tubule fit`
// (fit_instability, whose InputError for unfittable traces is allowed) and writing the trace back.
// InputError is the documented answer to bad input; anything else escaping, or a crash, is a finding.
#include "core/error.h"
#include "dynamics/fit.h"
#include "dynamics/length_track.h"
#include "dynamics/trace_csv.h"
#include "fuzz_common.h"

#include <algorithm>
#include <cstdint>
#include <string_view>

namespace {

volatile double g_sink;  // keeps the samples from being optimised away

void sample_all(const tubule::LengthTrack& track) {
  double sum = 0.0;
  const double t0 = track.begin_s(), t1 = track.end_s();
  for (double t : {t0 - 1.0, t0, 0.5 * (t0 + t1), t1, t1 + 1.0}) sum += track.sample(t).length_um;
  const auto& pts = track.points();
  for (std::size_t k = 0; k + 1 < pts.size() && k < 64; ++k) {
    sum += track.sample(pts[k].t_s).speed_um_per_s;
    sum += track.sample(0.5 * (pts[k].t_s + pts[k + 1].t_s)).length_um;
  }
  sum += track.max_length_um();
  g_sink = sum;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tubule::LengthTrace trace;
  try {
    trace = tubule::parse_length_trace_csv(text, "fuzz.csv");
  } catch (const tubule::InputError& e) {
    tubule::fuzz::note_refused(e);
    return 0;
  }
  sample_all(tubule::LengthTrack::from_trace(trace));
  for (tubule::Interp interp : {tubule::Interp::Linear, tubule::Interp::Smooth}) {
    std::vector<tubule::TracePoint> cut = trace.points;
    for (auto& q : cut) q.length_um = std::min(q.length_um, 10.0);
    sample_all(tubule::LengthTrack::from_points(cut, interp, 1e-6));
  }
  tubule::FitOptions noisy;
  noisy.min_excursion_um = 0.2;
  noisy.hidden_switches = false;
  for (const tubule::FitOptions& options : {tubule::FitOptions{}, noisy}) {
    try {
      tubule::FitResult r = tubule::fit_instability(trace, options, "fuzz.csv");
      g_sink = static_cast<double>(tubule::fit_result_json(r).size() + tubule::fit_result_text(r).size());
    } catch (const tubule::InputError& e) {
      tubule::fuzz::note_refused(e);
    }
  }
  g_sink = static_cast<double>(tubule::length_trace_csv(trace, "a comment\nof two lines").size());
  return 0;
}
