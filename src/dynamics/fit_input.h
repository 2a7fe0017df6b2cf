// What `tubule fit` reads: the three forms biologists have, told apart by the header.
//
// - One trace: `time_s,length_um[,phase]` (trace_csv.h; the phase column is ignored by the fit).
// - Many microtubules: `mt,time_s,length_um`: rows of one microtubule share its id (any text without a
//   comma); its times increase; the microtubules may be interleaved.
// - Kymograph events: one polyline of (time, tip position) vertices per growth, shrinkage or pause, as a
//   tracer clicks them on a kymograph (ImageJ/Fiji polyline ROIs, KymoButler tracks): columns `event`
//   (an id shared by an event's vertices), `time_s` or `frame`, `position_um` or `position_px`, and
//   optionally `mt` (which kymograph: its events join into one history, in time order) and `kind`
//   (growth, shrinkage or pause; else the event's net slope decides). Frames and pixels need the frame
//   interval and pixel size (FitUnits). The tip's length is its position less the lowest position of its
//   microtubule's events (the seed end), so a regrowth from there is not a rescue.
// Every malformed line is reported with file:line:column (InputError, all at once up to a limit).
#pragma once

#include "dynamics/fit.h"
#include "dynamics/length_track.h"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tubule {

enum class FitInputForm { Trace, Microtubules, Events };

struct FitUnits {
  double pixel_um = 0.0;  // um per pixel, for position_px; 0 = not given
  double frame_s = 0.0;   // s per frame, for frame; 0 = not given
};

struct TracedEvent {
  std::string id;
  std::vector<TracePoint> vertices;  // time (s), tip position (um), in time order
  std::optional<GrowthPhase> kind;   // from the `kind` column
  int line = 0;                      // of its first vertex
};

struct FitInput {
  FitInputForm form = FitInputForm::Trace;
  std::string source;
  std::vector<std::string> ids;                     // one per microtubule
  std::vector<LengthTrace> traces;                  // Trace and Microtubules: one per id
  std::vector<std::vector<TracedEvent>> events;     // Events: one list per id, by start time
};

FitInput parse_fit_input(std::string_view text, std::string_view source, const FitUnits& units = {});
FitInput read_fit_input(const std::filesystem::path& path, const FitUnits& units = {});

// Segments the traces (or takes the traced events), estimates the rates and, for sampled traces,
// corrects them for detection (fit.h). Throws InputError naming the input when it cannot be fitted.
FitReport fit_dynamics(const FitInput& input, const FitOptions& options);

}  // namespace tubule
