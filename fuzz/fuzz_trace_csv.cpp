// fuzz_trace_csv: a length trace CSV as text -> parse_length_trace_csv, then what the scene and the CLI
// do with a trace that reads: LengthTrack::from_trace (scene validation), from_points with the trace's
// lengths cut at a fiber's length, linear and smooth (cap/microtubules.cpp), sampling it, writing the
// trace back; and the same text as `tubule fit` reads it (parse_fit_input: one trace, many microtubules
// or a kymograph event table, in frames and pixels) and fits it (fit_dynamics, without the detection
// correction, whose simulations would make each run seconds long; its InputError for unfittable data is
// allowed).
// InputError is the documented answer to bad input; anything else escaping, or a crash, is a finding.
#include "core/error.h"
#include "dynamics/fit.h"
#include "dynamics/fit_input.h"
#include "dynamics/length_track.h"
#include "dynamics/trace_csv.h"
#include "dynamics/trace_svg.h"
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

int read_trace(std::string_view text) {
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
  g_sink = static_cast<double>(tubule::length_trace_csv(trace, "a comment\nof two lines").size());
  return 0;
}

// What `tubule fit` does with the text: read it in whichever form its header says, fit it twice (noise
// estimated, and given with a minimum event), write the results, the plot and the scene snippet.
int fit_table(std::string_view text) {
  tubule::FitInput input;
  try {
    input = tubule::parse_fit_input(text, "fuzz.csv", {0.16, 2.0});
  } catch (const tubule::InputError& e) {
    tubule::fuzz::note_refused(e);
    return 0;
  }
  tubule::FitOptions estimated, given;
  estimated.detection_correction = given.detection_correction = false;
  given.noise_um = 0.15;
  given.min_event_um = 0.3;
  for (const tubule::FitOptions& options : {estimated, given}) {
    try {
      tubule::FitReport report = tubule::fit_dynamics(input, options);
      g_sink = static_cast<double>(tubule::fit_result_json(report.result).size() +
                                   tubule::fit_result_text(report.result).size() +
                                   tubule::fit_scene_snippet(report).size() + tubule::fit_report_svg(report, "t").size());
    } catch (const tubule::InputError& e) {
      tubule::fuzz::note_refused(e);
    }
  }
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  read_trace(text);
  return fit_table(text);
}
