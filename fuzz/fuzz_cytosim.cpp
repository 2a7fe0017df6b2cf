// fuzz_cytosim: a Cytosim `report fiber:points` as text -> parse_cytosim_points; then what a scene does
// with a report that reads: the same text as a `report fiber:end` of it (plus-end states; its own
// InputError allowed), build_cytosim_network (fibers with keyed shapes), each fiber sampled at every
// frame time and between, and its length track (length_track_of). InputError is the documented answer
// to bad input; anything else escaping, or a crash, is a finding.
#include "cap/microtubules.h"
#include "core/error.h"
#include "fiber/cytosim.h"
#include "fuzz_common.h"

#include <cmath>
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
        for (double s : {0.0, 0.5 * f.length_nm(), f.length_nm()}) {
          const tubule::FiberSample fs = f.sample(s, t + dt);
          // A frame that is not finite would reach the lattice and the exports (as "nan" in JSON).
          if (!std::isfinite(fs.position_nm.x + fs.position_nm.y + fs.position_nm.z) ||
              !std::isfinite(fs.tangent.x + fs.tangent.y + fs.tangent.z) ||
              !std::isfinite(fs.normal.x + fs.normal.y + fs.normal.z))
            tubule::fuzz::fail("a Cytosim fiber's sample is not finite");
          sum += fs.position_nm.x;
        }
        const double length = track.sample(t + dt).length_um;
        if (!std::isfinite(length)) tubule::fuzz::fail("a Cytosim fiber's length is not finite");
        sum += length;
      }
    }
  }
  g_sink = sum;
  return 0;
}
