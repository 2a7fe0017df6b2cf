// Length traces as CSV: `time_s,length_um[,phase]` (DESIGN.md "Files and formats"), as measured (the
// paper drives its Fig. 12 with Fygenson, Braun & Libchaber 1994 traces), or written by `tubule
// simulate`. The reader reports every bad line with its line number (InputError, all at once, up to a
// limit): unsorted or repeated times, empty fields, negative lengths, text where a number belongs,
// the wrong number of columns, an unknown phase. A header line is optional; `#` starts a comment.
#pragma once

#include "dynamics/length_track.h"

#include <filesystem>
#include <string>
#include <string_view>

namespace tubule {

// Bounds of what a trace may hold (here and in fit_input.h's tables): far beyond any measurement, near
// enough that the cap generator's row counts and the scene's memory estimate stay finite integers.
inline constexpr double kMaxTraceLengthUm = 1e5;
inline constexpr double kMaxTraceTimeS = 1e9;

// Throws InputError naming `source_name` and the line of each problem.
LengthTrace parse_length_trace_csv(std::string_view text, std::string_view source_name);
LengthTrace read_length_trace_csv(const std::filesystem::path& path);

// With the phase column when phases are known; `comment` (may hold several lines) goes first, as `#` lines.
std::string length_trace_csv(const LengthTrace& trace, std::string_view comment = "");
void write_length_trace_csv(const LengthTrace& trace, const std::filesystem::path& path,
                            std::string_view comment = "");  // atomic

}  // namespace tubule
