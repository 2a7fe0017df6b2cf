// A plot of a length trace as SVG (`tubule simulate --svg`): length over time, each piece coloured by
// its phase (growing green, shrinking red, paused grey), with axes in s and um. Plain SVG 1.1, no
// scripts or external resources.
//
#pragma once

#include "dynamics/fit.h"
#include "dynamics/length_track.h"

#include <filesystem>
#include <string>

namespace tubule {

std::string length_trace_svg(const LengthTrace& trace, const std::string& title);
// `tubule fit --svg`: one panel per microtubule (at most kMaxFitPanels), the data as grey points, each
// run the fit found as a line coloured by its phase, growth and shrinkage runs numbered, so a user sees
// what the fit decided.
inline constexpr std::size_t kMaxFitPanels = 40;
std::string fit_report_svg(const FitReport& report, const std::string& title);

void write_length_trace_svg(const LengthTrace& trace, const std::string& title, const std::filesystem::path& path);

}  // namespace tubule
