#pragma once
// Numbers in messages and file names, printf %g style ({fmt}): 1e-07 and 2.1e+11, where
// std::to_string would print 0.000000 and 210000000000.000000. Private to the library.

#include <fmt/format.h>

#include <string>
#include <string_view>

namespace rotorbeam {

/// `value` with six significant digits (%g).
inline std::string format_number(double value) { return fmt::format("{:.6g}", value); }

/// `value` with `digits` significant digits (%.<digits>g).
inline std::string format_significant(double value, int digits) {
  return fmt::format("{:.{}g}", value, digits);
}

/// `value` with ten significant digits (%.10g): the air-load models' messages, where the
/// values of an annulus or a polar row that agree to six digits must still read apart.
inline std::string format_precise(double value) { return format_significant(value, 10); }

/// "<value> s".
inline std::string format_seconds(double value) { return format_number(value) + " s"; }

// User text in a message: control characters escaped (a message is one line) and at most
// `limit` characters.
inline std::string printable(std::string_view text, std::size_t limit = 60) {
  if (limit >= text.size()) {
    limit = text.size();
  } else {
    while (limit > 0 && (static_cast<unsigned char>(text[limit]) & 0xC0) == 0x80) --limit;  // UTF-8
  }
  std::string out;
  for (const char c : text.substr(0, limit)) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (byte < 0x20 || byte == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  if (limit < text.size()) out += "...";
  return out;
}

}  // namespace rotorbeam
