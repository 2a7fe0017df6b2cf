// A plot of a length trace as SVG (`tubule simulate --svg`): length over time, each piece coloured by
// its phase (growing green, shrinking red, paused grey), with axes in s and um. Plain SVG 1.1, no
// scripts or external resources.
#pragma once

#include "dynamics/length_track.h"

#include <filesystem>
#include <string>

namespace tubule {

std::string length_trace_svg(const LengthTrace& trace, const std::string& title);
void write_length_trace_svg(const LengthTrace& trace, const std::string& title, const std::filesystem::path& path);

}  // namespace tubule
