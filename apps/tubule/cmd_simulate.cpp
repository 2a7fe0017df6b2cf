// `tubule simulate`: one stochastic length history (Dogterom & Leibler two-state model, with optional
// pauses), written as a trace CSV and optionally plotted as SVG.
#include "cli_values.h"
#include "commands.h"
#include "core/error.h"
#include "dynamics/instability.h"
#include "dynamics/trace_csv.h"
#include "dynamics/trace_svg.h"
#include "scene/validate_memory.h"

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>

namespace tubule::cli {

void add_simulate_command(CLI::App& app, GlobalOptions& global) {
  struct Opts {
    std::string preset;
    std::optional<double> vg, vs, fcat, fres, pause, pause_mean, nucleation, initial, max_length;
    double duration_s = 600.0;
    std::int64_t seed = 1;
    double sample_s = 1.0;
    std::string output = "-";
    std::string svg;
    bool list = false;
  };
  auto o = std::make_shared<Opts>();
  std::string presets;
  for (const auto& p : instability_presets()) presets += fmt::format("{}{}", presets.empty() ? "" : ", ", p.name);
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate the length of one microtubule over time (dynamic instability: two-state model of Dogterom &\n"
      "Leibler 1993, exact event-driven simulation) and write the trace as CSV time_s,length_um,phase.\n"
      "Start from a preset (" + presets + ")\n"
      "and/or give the rates. Example:\n"
      "  tubule simulate --preset rusan2001-mitosis --duration-s 1800 --seed 3 -o trace.csv --svg trace.svg");
  cmd->add_option("--preset", o->preset, "literature parameter set (see --list-presets)");
  cmd->add_flag("--list-presets", o->list, "print the presets with their sources and exit");
  cmd->add_option("--growth-um-per-min", o->vg, "growth speed v_g (um/min)")->check(finite_range(1e-6, 1e4));
  cmd->add_option("--shrink-um-per-min", o->vs, "shrink speed v_s (um/min)")->check(finite_range(1e-6, 1e4));
  cmd->add_option("--catastrophe-per-s", o->fcat, "catastrophe frequency f_cat (per s of growth)")
      ->check(finite_range(0.0, 1e3));
  cmd->add_option("--rescue-per-s", o->fres, "rescue frequency f_res (per s of shrinkage)")->check(finite_range(0.0, 1e3));
  cmd->add_option("--pause-per-s", o->pause, "rate of entering a pause (per s), 0 = no pauses")
      ->check(finite_range(0.0, 1e3));
  cmd->add_option("--pause-mean-s", o->pause_mean, "mean pause duration (s)")->check(finite_range(1e-6, 1e6));
  cmd->add_option("--nucleation-delay-s", o->nucleation, "mean wait at zero length before regrowth (s)")
      ->check(finite_range(0.0, 1e6));
  cmd->add_option("--initial-length-um", o->initial, "length at t = 0 (um)")->check(finite_range(0.0, 1e4));
  cmd->add_option("--max-length-um", o->max_length, "growth stalls at this length until a catastrophe (um)")
      ->check(finite_range(1e-6, 1e5));
  cmd->add_option("--duration-s", o->duration_s, "simulated time (s)")->check(finite_range(0.0, 1e7));
  cmd->add_option("--seed", o->seed, "random seed: the same seed gives the same trace");
  cmd->add_option("--sample-s", o->sample_s,
                  "sampling interval of the written trace (s), as a microscope records; 0 = the exact events")
      ->check(finite_range(0.0, 1e6));
  cmd->add_option("-o,--output", o->output, "trace CSV, written atomically ('-' = standard output)");
  cmd->add_option("--svg", o->svg, "also plot the trace as SVG to this file");
  cmd->callback([o, &global] {
    if (o->list) {
      for (const auto& p : instability_presets()) {
        const auto& q = p.params;
        fmt::print("{}\n  v_g {:.3g} um/min, v_s {:.3g} um/min, f_cat {:.3g} /s, f_res {:.3g} /s, pauses {:.3g} /s\n  {}\n",
                   p.name, q.growth_um_per_min, q.shrink_um_per_min, q.catastrophe_per_s, q.rescue_per_s,
                   q.pause_per_s, p.citation);
      }
      return;
    }
    check_output_file(o->output, "-o");
    check_output_file(o->svg, "--svg");
    InstabilityParams p;
    std::string source = "two-state parameters given on the command line";
    if (!o->preset.empty()) {
      const InstabilityPreset* preset = find_instability_preset(o->preset);
      if (!preset) {
        std::vector<std::string> names;
        for (const auto& q : instability_presets()) names.emplace_back(q.name);
        throw InputError({}, fmt::format("--preset '{}' is not known: one of {}", o->preset, fmt::join(names, ", ")));
      }
      p = preset->params;
      source = fmt::format("preset {} ({})", preset->name, preset->citation);
      if (!preset->frequencies_cited && (!o->fcat || !o->fres))
        throw InputError({}, fmt::format("--preset {} gives the speeds only ({}): give --catastrophe-per-s and "
                                         "--rescue-per-s too",
                                         preset->name, preset->citation));
    } else if (!o->vg || !o->vs || !o->fcat || !o->fres) {
      throw InputError({}, "give --preset NAME, or all four of --growth-um-per-min, --shrink-um-per-min, "
                           "--catastrophe-per-s and --rescue-per-s");
    }
    if (o->vg) p.growth_um_per_min = *o->vg;
    if (o->vs) p.shrink_um_per_min = *o->vs;
    if (o->fcat) p.catastrophe_per_s = *o->fcat;
    if (o->fres) p.rescue_per_s = *o->fres;
    if (o->pause) p.pause_per_s = *o->pause;
    if (o->pause_mean) p.pause_mean_s = *o->pause_mean;
    if (o->nucleation) p.nucleation_delay_s = *o->nucleation;
    if (o->initial) p.initial_length_um = *o->initial;
    if (o->max_length) p.max_length_um = *o->max_length;
    std::vector<std::string> problems;
    validate_instability(p, problems, "--");
    if (!problems.empty()) {
      std::vector<Diagnostic> ds;
      for (std::string& m : problems) {
        // Option names are kebab-case: "--catastrophe_per_s = -1 ..." -> "--catastrophe-per-s = -1 ...".
        std::size_t sp = m.find(' ');
        for (std::size_t k = 0; k < sp && k < m.size(); ++k)
          if (m[k] == '_') m[k] = '-';
        ds.push_back({{}, m});
      }
      throw InputError(std::move(ds));
    }
    // A sampled trace holds every sample, about 60 bytes each with its CSV line (measured: 10^7 samples,
    // 0.57 GiB): refuse one beyond this machine's memory before simulating, not after minutes.
    if (const double memory = physical_memory_bytes(); o->sample_s > 0.0 && memory > 0.0) {
      const double samples = o->duration_s / o->sample_s + 1.0;
      if (samples * 64.0 > memory)
        throw InputError(
            {}, fmt::format("--sample-s {}: {:.3g} samples over --duration-s {} need about {:.0f} GiB, and "
                            "this machine has {:.0f} GiB: sample about {:.3g} times less often",
                            o->sample_s, samples, o->duration_s, samples * 64.0 / (1 << 30), memory / (1 << 30),
                            samples * 64.0 / memory));
    }
    // The exact history holds every switch, about 32 bytes each; switches come at most at the sum of
    // the rates (and once per pause, per regrowth from zero): refuse a history beyond memory, and one
    // that would take hours, before simulating.
    {
      const double per_s = p.catastrophe_per_s + p.rescue_per_s + p.pause_per_s +
                           (p.pause_per_s > 0.0 ? 1.0 / p.pause_mean_s : 0.0) +
                           (p.nucleation_delay_s > 0.0 ? 1.0 / p.nucleation_delay_s : 0.0);
      const double events = per_s * o->duration_s;
      const double memory = physical_memory_bytes();
      if (memory > 0.0 && events * 32.0 > memory)
        throw InputError({}, fmt::format("--duration-s {}: at these rates ({:.3g} switches per second) the history holds "
                                         "about {:.3g} switches, {:.0f} GiB, and this machine has {:.0f} GiB: simulate "
                                         "about {:.3g} times less time",
                                         o->duration_s, per_s, events, events * 32.0 / (1 << 30), memory / (1 << 30),
                                         events * 32.0 / memory));
    }
    RandomStream rng(static_cast<std::uint64_t>(o->seed), 0, 0, Purpose::Dynamics);
    LengthTrace exact = simulate_instability(p, o->duration_s, rng);
    LengthTrace out = o->sample_s > 0.0 ? sample_trace(exact, o->sample_s) : exact;
    std::string comment = fmt::format(
        "SIMULATED, not measured: tubule simulate, seed {}, {} s{}\n"
        "{}\n"
        "v_g = {:.4g} um/min, v_s = {:.4g} um/min, f_cat = {:.4g} /s, f_res = {:.4g} /s, pauses {:.4g} /s (mean {:.3g} s)",
        o->seed, o->duration_s, o->sample_s > 0 ? fmt::format(", sampled every {} s", o->sample_s) : ", exact events",
        source, p.growth_um_per_min, p.shrink_um_per_min, p.catastrophe_per_s, p.rescue_per_s, p.pause_per_s,
        p.pause_mean_s);
    if (o->output == "-") {
      std::cout << length_trace_csv(out, comment);
    } else {
      write_length_trace_csv(out, o->output, comment);
    }
    if (!o->svg.empty()) {
      std::string title = o->preset.empty() ? std::string("simulated length") : fmt::format("simulated: {}", o->preset);
      write_length_trace_svg(out, fmt::format("{} (seed {})", title, o->seed), o->svg);
    }
    if (!global.quiet) {
      TraceStatistics st = trace_statistics(exact);
      double J = drift_um_per_s(p) * 60.0;
      fmt::print(stderr, "simulated {} s: {} catastrophes, {} rescues, {} regrowths from zero; mean length {:.3g} um\n",
                 o->duration_s, st.catastrophes, st.rescues, st.nucleations, st.mean_length_um());
      if (bounded(p)) {
        fmt::print(stderr, "theory: J = {:.3g} um/min (bounded), <L> = {:.3g} um\n", J, mean_length_um(p));
      } else {
        fmt::print(stderr, "theory: J = {:.3g} um/min (unbounded growth)\n", J);
      }
      if (o->output != "-") fmt::print(stderr, "wrote {} points to {}\n", out.points.size(), o->output);
    }
  });
}

}  // namespace tubule::cli
