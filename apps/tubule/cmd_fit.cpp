// `tubule fit`: estimates the two-state dynamic-instability parameters from a length trace.
#include "cli_values.h"
#include "commands.h"
#include "dynamics/fit.h"
#include "dynamics/trace_csv.h"

#include <fmt/format.h>

#include <memory>

namespace tubule::cli {

void add_fit_command(CLI::App& app, GlobalOptions& /*global*/) {
  struct Opts {
    std::string trace;
    bool json = false;
    FitOptions fit;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "fit",
      "Estimate growth and shrink speeds and catastrophe and rescue frequencies from a length trace\n"
      "(CSV time_s,length_um[,phase]; the phase column is ignored): the trace is cut into growth and\n"
      "shrinkage by the sign of its slope, speeds come from the slopes, frequencies from the number of\n"
      "switches over the time spent growing / shrinking. Example: tubule fit trace.csv --json");
  cmd->add_option("trace", o->trace, "length trace CSV")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->add_option("--pause-um-per-min", o->fit.pause_um_per_min, "slopes at or below this are pauses (um/min)")
      ->check(finite_range(0.0, 1e6));
  cmd->add_option("--nucleation-um", o->fit.nucleation_um,
                  "a regrowth starting at or below this length is a nucleation, not a rescue (um)")
      ->check(finite_range(0.0, 1e6));
  cmd->add_option("--min-excursion-um", o->fit.min_excursion_um,
                  "ignore runs that change the length by less than this (noise in measured traces) (um)")
      ->check(finite_range(0.0, 1e6));
  cmd->callback([o] {
    LengthTrace trace = read_length_trace_csv(o->trace);
    FitResult r = fit_instability(trace, o->fit, o->trace);
    fmt::print("{}", o->json ? fit_result_json(r) : fit_result_text(r));
  });
}

}  // namespace tubule::cli
