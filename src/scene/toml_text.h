// Formatting of TOML values shared by the scene writer and the documentation generator.
#pragma once

#include "anim/track.h"

#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace tubule {

// Shortest text that reads back to the same double, always with a '.' or exponent so TOML keeps it
// a float.
inline std::string toml_number(double x) {
  std::string s = fmt::format("{}", x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // 'n' covers "inf"/"nan"
  return s;
}

inline std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04x}", static_cast<int>(c));
        else out += c;
    }
  }
  return out + "\"";
}

inline std::string toml_param(const Param& p) {
  if (!p.animated()) return toml_number(p.value);
  std::string keys;
  for (const auto& k : p.track.keys()) {
    if (!keys.empty()) keys += ", ";
    keys += fmt::format("[{}, {}]", toml_number(k.t), toml_number(k.value));
  }
  return fmt::format("{{ keys = [{}], interp = \"{}\" }}", keys, interp_name(p.track.interp()));
}

}  // namespace tubule
