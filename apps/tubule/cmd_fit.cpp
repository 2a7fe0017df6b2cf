// `tubule fit`: the dynamic-instability rates, with confidence intervals, from measured tip positions:
// one trace, many microtubules, or kymograph events (dynamics/fit_input.h, dynamics/fit.h).
#include "cli_values.h"
#include "commands.h"
#include "core/atomic_file.h"
#include "dynamics/fit_input.h"
#include "dynamics/trace_svg.h"

#include <fmt/format.h>

#include <memory>

namespace tubule::cli {

void add_fit_command(CLI::App& app, GlobalOptions& /*global*/) {
  struct Opts {
    std::string input;
    bool json = false;
    bool no_correction = false;
    std::string svg, snippet;
    FitOptions fit;
    FitUnits units;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "fit",
      "Estimate growth and shrink speeds, catastrophe and rescue frequencies and pauses, with confidence\n"
      "intervals, from measured tip positions. Reads one trace (time_s,length_um), many microtubules\n"
      "(mt,time_s,length_um) or kymograph events (event,time_s|frame,position_um|position_px[,mt][,kind]; one\n"
      "polyline per growth or shrinkage). A trace is cut into runs by a piecewise-linear fit under a noise\n"
      "model (the tip noise estimated, or --noise-um); rates of sampled traces are corrected for the runs\n"
      "too short to see (docs/science.md, 'Fitting measured dynamics').\n"
      "Examples: tubule fit trace.csv\n"
      "          tubule fit events.csv --frame-s 1 --pixel-um 0.16 --svg fit.svg --scene-snippet dynamics.toml");
  cmd->add_option("table", o->input, "trace, microtubules or event table (CSV)")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->add_option("--noise-um", o->fit.noise_um,
                  "SD of the tip position (about one pixel for a hand-traced tip); default: estimated from the trace")
      ->check(finite_range(1e-6, 1e3));
  cmd->add_option("--min-event-um", o->fit.min_event_um,
                  "runs changing the length by less are not growth or shrinkage (um); default 3 x the noise")
      ->check(finite_range(1e-6, 1e3));
  cmd->add_option("--min-pause-s", o->fit.min_pause_s,
                  "still runs shorter than this merge into a neighbour (s); default 10 s or 3 sampling intervals")
      ->check(finite_range(1e-6, 1e6));
  cmd->add_option("--pause-um-per-min", o->fit.pause_um_per_min, "runs at or below this speed are pauses (um/min)")
      ->check(finite_range(0.0, 1e3));
  cmd->add_option("--nucleation-um", o->fit.nucleation_um,
                  "a regrowth at or below this length is from the seed, not a rescue (um); default max(0.05, 2 x noise)")
      ->check(finite_range(1e-6, 1e3));
  cmd->add_option("--penalty", o->fit.penalty, "price of a switch, in noise^2; default 2 ln(samples) + 4")
      ->check(finite_range(1e-3, 1e6));
  cmd->add_option("--confidence", o->fit.confidence, "level of the intervals")->check(finite_range(0.5, 0.9999));
  cmd->add_flag("--no-correction", o->no_correction,
                "report the rates as the runs found show them, without the correction for runs too short to see");
  cmd->add_option("--frame-s", o->units.frame_s, "event tables in frames: the frame interval (s)")
      ->check(finite_range(1e-6, 1e6));
  cmd->add_option("--pixel-um", o->units.pixel_um, "event tables in pixels: the pixel size (um)")
      ->check(finite_range(1e-6, 1e3));
  cmd->add_option("--svg", o->svg, "draw the data with the runs the fit found (growth, shrinkage, pause; numbered)");
  cmd->add_option("--scene-snippet", o->snippet,
                  "write the [microtubules.dynamics] table with the fitted rates, to paste into a scene ('-' = "
                  "standard output)");
  cmd->callback([o] {
    check_output_file(o->svg, "--svg");
    check_output_file(o->snippet, "--scene-snippet");
    o->fit.detection_correction = !o->no_correction;
    FitInput input = read_fit_input(o->input, o->units);
    FitReport report = fit_dynamics(input, o->fit);
    // The results go to standard output first: the snippet may go there too, after them.
    fmt::print("{}", o->json ? fit_result_json(report.result) : fit_result_text(report.result));
    if (!o->svg.empty()) write_file_atomically(o->svg, fit_report_svg(report, "tubule fit: " + o->input));
    if (o->snippet == "-") fmt::print("\n{}", fit_scene_snippet(report));
    else if (!o->snippet.empty()) write_file_atomically(o->snippet, fit_scene_snippet(report));
  });
}

}  // namespace tubule::cli
