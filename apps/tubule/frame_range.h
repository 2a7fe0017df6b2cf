// `--frames FIRST:LAST` for subcommands that write several frames (export; render has its own).
#pragma once

#include "core/error.h"

#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <string>
#include <utility>

namespace tubule::cli {

// Parses "A:B" (inclusive, 0 <= A <= B < count); "A" alone is the single frame A.
inline std::pair<std::int64_t, std::int64_t> parse_frame_range(const std::string& s, std::int64_t count) {
  auto c = s.find(':');
  std::int64_t a = 0, b = 0;
  const char* end = s.data() + s.size();
  bool ok = false;
  if (c == std::string::npos) {
    auto r = std::from_chars(s.data(), end, a);
    ok = r.ec == std::errc() && r.ptr == end;
    b = a;
  } else {
    auto r1 = std::from_chars(s.data(), s.data() + c, a);
    auto r2 = std::from_chars(s.data() + c + 1, end, b);
    ok = r1.ec == std::errc() && r1.ptr == s.data() + c && r2.ec == std::errc() && r2.ptr == end;
  }
  if (!ok) throw InputError({}, fmt::format("--frames {}: expected FIRST:LAST, e.g. 0:239", s));
  if (a < 0 || b < a || b >= count)
    throw InputError({}, fmt::format("--frames {}: the scene has frames 0 to {}", s, count - 1));
  return {a, b};
}

}  // namespace tubule::cli
