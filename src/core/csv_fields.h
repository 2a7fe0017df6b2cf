// The fields of one line of a comma-separated table, as the readers of outside tables see them
// (dynamics/trace_csv.cpp, dynamics/fit_input.cpp, fiber/cytosim.cpp; parse_whole also for the command
// line, apps/tubule/cli_values.h): blanks and a CR around a field do not count, a number
// is finite and written as C++'s from_chars reads it (a leading '+' allowed).
#pragma once

#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

namespace tubule::csv {

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

inline std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t k = 0; k <= line.size(); ++k) {
    if (k == line.size() || line[k] == ',') {
      out.push_back(trim(line.substr(start, k - start)));
      start = k + 1;
    }
  }
  return out;
}

// Parses all of `s` as a T by from_chars (a leading '+' allowed); false for anything else ("", "1x",
// "1.5" for an integer, " 1"). A floating T may come out infinite or NaN: parse_number refuses those.
template <class T>
bool parse_whole(std::string_view s, T& value) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  auto r = std::from_chars(s.data(), s.data() + s.size(), value);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

inline bool parse_number(std::string_view s, double& x) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(x);
}

// 1-based column of field `k` of `line` (for messages).
inline int field_column(std::string_view line, std::size_t k) {
  std::size_t pos = 0;
  for (std::size_t i = 0; i < k && pos != std::string_view::npos; ++i) {
    pos = line.find(',', pos);
    if (pos != std::string_view::npos) ++pos;
  }
  return pos == std::string_view::npos ? 1 : static_cast<int>(pos) + 1;
}

}  // namespace tubule::csv
