#pragma once
// Fields of the CSV inputs (private to io/): trimming, quoting for a one-line message, and a
// strict decimal number. The same rules as the polar reader's (polar_csv.cpp).

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>

namespace rotorbeam::csv {

inline std::string_view trim(std::string_view text) {
  const auto blank = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
  };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

/// `field` quoted, at most 40 bytes, control and non-ASCII bytes as \xNN.
inline std::string quoted(std::string_view field) {
  constexpr std::size_t kLongest = 40;
  std::string out = "\"";
  for (std::size_t i = 0; i < field.size() && i < kLongest; ++i) {
    const auto byte = static_cast<unsigned char>(field[i]);
    if (byte >= 0x20 && byte < 0x7f && byte != '"' && byte != '\\') {
      out += static_cast<char>(byte);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    }
  }
  if (field.size() > kLongest) out += "...";
  return out + "\"";
}

enum class FieldStatus { number, not_a_number, not_finite, out_of_range, empty };

struct ParsedField {
  FieldStatus status = FieldStatus::empty;
  double value = 0.0;
};

/// The whole field must be a decimal floating-point number ("1", "-0.5", "+2e-3", ".5").
inline ParsedField parse_number(std::string_view field) {
  if (field.empty()) return {FieldStatus::empty, 0.0};
  std::string_view digits = field;
  if (digits.front() == '+') {  // from_chars takes no '+'; allow one, not "+-1" or "++1"
    digits.remove_prefix(1);
    if (digits.empty() || digits.front() == '+' || digits.front() == '-')
      return {FieldStatus::not_a_number, 0.0};
  }
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::invalid_argument || end != digits.data() + digits.size()) {
    return {FieldStatus::not_a_number, 0.0};
  }
  if (error == std::errc::result_out_of_range) return {FieldStatus::out_of_range, 0.0};
  if (error != std::errc()) return {FieldStatus::not_a_number, 0.0};
  if (!std::isfinite(value)) return {FieldStatus::not_finite, value};  // "nan", "inf"
  return {FieldStatus::number, value};
}

}  // namespace rotorbeam::csv
