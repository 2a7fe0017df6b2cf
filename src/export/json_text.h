// JSON text shared by the writers of src/export (glTF, Simularium): a string's characters escaped as
// JSON requires (RFC 8259: '"', '\' and the control characters below 0x20, these as \u00XX).
#pragma once

#include <fmt/format.h>

#include <string>
#include <string_view>

namespace tubule {

// `s` escaped for the inside of a JSON string (no quotes added).
inline std::string json_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
    } else {
      out += c;
    }
  }
  return out;
}

// `s` as a JSON string, quoted.
inline std::string json_quoted(std::string_view s) { return "\"" + json_escape(s) + "\""; }

}  // namespace tubule
