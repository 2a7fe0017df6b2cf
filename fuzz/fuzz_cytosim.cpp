// fuzz_cytosim: a Cytosim `report fiber:points` as text -> parse_cytosim_points; then what a scene does
// with a report that reads: the same text as a `report fiber:end` of it (plus-end states; its own
// InputError allowed), build_cytosim_network (fibers with keyed shapes), each fiber sampled at every
// frame time and between, and its length track (length_track_of). InputError is the documented answer
// to bad input; anything else escaping, or a crash, is a finding.
#include "cap/microtubules.h"
#include "core/error.h"
#include "fiber/cytosim.h"
#include "fuzz_common.h"

#include <cstdint>
#include <string_view>

namespace {

volatile double g_sink;  // keeps the samples from being optimised away

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tubule::CytosimReport report;
  try {
    report = tubule::parse_cytosim_points(text, "fuzz.txt");
  } catch (const tubule::InputError& e) {
    tubule::fuzz::note_refused(e);
    return 0;
  }
  try {
    tubule::parse_cytosim_ends(text, "fuzz-end.txt", report);
  } catch (const tubule::InputError& e) {
    tubule::fuzz::note_refused(e);
  }
  tubule::FiberNetwork net;
  try {
    g_sink = tubule::cytosim_network_bytes(report, {});
    net = tubule::build_cytosim_network(report, {});
  } catch (const tubule::InputError& e) {
    tubule::fuzz::note_refused(e);
    return 0;
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < net.fibers.size(); ++k) {
    const tubule::Fiber& f = net.fibers[k];
    const tubule::LengthTrack track = tubule::length_track_of(net.lengths[k]);
    for (std::size_t i = 0; i < report.frames.size() && i < 64; ++i) {
      const double t = tubule::cytosim_frame_time(report, i, {});
      for (double dt : {-0.25, 0.0, 0.5}) {
        for (double s : {0.0, 0.5 * f.length_nm(), f.length_nm()}) sum += f.sample(s, t + dt).position_nm.x;
        sum += track.sample(t + dt).length_um;
      }
    }
  }
  g_sink = sum;
  return 0;
}
