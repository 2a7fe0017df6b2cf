// Values given on the command line, parsed whole and checked where they enter (docs/architecture.md,
// "numbers from outside"): a number must be finite and in range, "A:B" and "WxH" must be nothing else
// ("0:1junk" and "0.5:2" are errors, not their valid prefixes). Errors name the flag.
#pragma once

#include "core/csv_fields.h"
#include "core/error.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>

namespace tubule::cli {

// Parses all of `s` as a T; false for anything else ("", "1x", "1.5" for an integer, " 1").
using csv::parse_whole;

// A CLI11 check for a real-valued option: a finite number in [lo, hi]. CLI::Range lets NaN through (it
// compares), and CLI11 reads "nan" and "inf" as numbers.
inline CLI::Validator finite_range(double lo, double hi) {
  CLI::Validator v(
      [lo, hi](std::string& input) -> std::string {
        double x = 0.0;
        if (!parse_whole(input, x)) return fmt::format("'{}' is not a number", input);
        if (!std::isfinite(x)) return fmt::format("{} is not a finite number", input);
        if (x < lo || x > hi) return fmt::format("{} is out of range: allowed {} to {}", input, lo, hi);
        return {};
      },
      fmt::format("NUMBER in [{}, {}]", lo, hi));
  return v;
}

// "A:B" (inclusive, 0 <= A <= B < count); "A" alone is the single frame A.
inline std::pair<std::int64_t, std::int64_t> parse_frame_range(const std::string& s, std::int64_t count) {
  const auto c = s.find(':');
  std::int64_t a = 0, b = 0;
  bool ok = c == std::string::npos ? parse_whole(s, a) && (b = a, true)
                                   : parse_whole(std::string_view(s).substr(0, c), a) &&
                                         parse_whole(std::string_view(s).substr(c + 1), b);
  if (!ok) throw InputError({}, fmt::format("--frames {}: expected FIRST:LAST (whole frame indices), e.g. 0:239", s));
  if (a < 0 || b < a || b >= count)
    throw InputError({}, fmt::format("--frames {}: the scene has frames 0 to {}", s, count - 1));
  return {a, b};
}

// "WIDTHxHEIGHT" in pixels, each in [min, 16384]; `flag` names the option in the error.
inline std::pair<int, int> parse_size(const std::string& s, const char* flag, int min_w, int min_h,
                                      const char* example) {
  const auto x = s.find('x');
  int w = 0, h = 0;
  if (x == std::string::npos || !parse_whole(std::string_view(s).substr(0, x), w) ||
      !parse_whole(std::string_view(s).substr(x + 1), h) || w < min_w || h < min_h || w > 16384 || h > 16384)
    throw InputError({}, fmt::format("{} {}: expected WIDTHxHEIGHT in pixels, e.g. {} (at least {}x{}, at most "
                                     "16384 each)",
                                     flag, s, example, min_w, min_h));
  return {w, h};
}

// An output file named by `flag` ("-" = standard output is always fine), checked before any work, so a
// command does not compute for minutes, or write one of its outputs, and then fail on another.
inline void check_output_file(const std::string& path, const char* flag) {
  if (path.empty() || path == "-") return;
  namespace fs = std::filesystem;
  const fs::path p(path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw InputError({path}, fmt::format("{}: this is a directory; give a file name", flag));
  if (!fs::is_directory(dir, ec))
    throw InputError({path}, fmt::format("{}: cannot write: directory '{}' does not exist", flag, dir.string()));
}

}  // namespace tubule::cli
