#include "rotorbeam/io/section_properties_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "rotorbeam/errors.hpp"

namespace rotorbeam {
namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

enum Column : int {
  kSpan,
  kMass,
  kFlatwise,
  kEdgewise,
  kChord,
  kTwist,
  kStructuralTwist,
  kPolar,
  kColumnCount
};
constexpr std::array<const char*, kColumnCount> kNames = {
    "span_fraction", "mass_per_length", "flatwise_stiffness",   "edgewise_stiffness",
    "chord",         "twist_deg",       "structural_twist_deg", "polar_file"};
constexpr std::array<const char*, kColumnCount> kUnits = {"-", "kg/m", "N*m^2", "N*m^2",
                                                          "m", "deg",  "deg",   ""};
constexpr int kRequired = kTwist + 1;  // the first six are required

std::string format_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

// A field as a one-line message shows it: quoted, at most 40 bytes, other bytes as \xNN.
std::string quoted(std::string_view field) {
  std::string out = "\"";
  for (std::size_t i = 0; i < field.size() && i < 40; ++i) {
    const auto byte = static_cast<unsigned char>(field[i]);
    if (byte >= 0x20 && byte < 0x7f && byte != '"' && byte != '\\') {
      out += static_cast<char>(byte);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    }
  }
  if (field.size() > 40) out += "...";
  return out + "\"";
}

std::string_view trim(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  while (true) {
    const std::size_t comma = line.find(',');
    fields.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return fields;
    line.remove_prefix(comma + 1);
  }
}

// The whole field a finite decimal number ("1", "-0.5", "+2e-3"), or nothing.
std::optional<double> parse_number(std::string_view field) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty() || field.front() == '+') return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

class Parser {
 public:
  explicit Parser(std::string_view file_name) : file_name_(file_name) {}

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InputError(std::string(file_name_) + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(std::size_t line, int column, const std::string& what) const {
    fail(line,
         "column " + std::to_string(position_[column] + 1) + " (" + kNames[column] + ") " + what);
  }

  SectionProperties parse(std::string_view text) {
    if (text.find('\0') != std::string_view::npos)
      throw InputError(std::string(file_name_) + ": not a text CSV file (it holds a NUL byte)");
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    std::size_t line_number = 0, first_line = 0;
    while (!text.empty()) {
      const std::size_t end = text.find('\n');
      std::string_view line = text.substr(0, end);
      text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
      ++line_number;
      if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
        line = line.substr(0, hash);
      line = trim(line);
      if (line.empty()) continue;
      const std::vector<std::string_view> fields = split(line);
      if (!header_read_) {
        read_header(fields, line_number);
        continue;
      }
      if (fields.size() != columns_) {
        fail(line_number, std::to_string(fields.size()) + " columns, expected " +
                              std::to_string(columns_) + " as in the header (line " +
                              std::to_string(header_line_) + ")");
      }
      if (table_.span_fraction.empty()) first_line = line_number;
      read_row(fields, line_number);
      last_line_ = line_number;
    }
    if (!header_read_) {
      throw InputError(std::string(file_name_) +
                       ": empty; a blade table needs a header and at least 2 stations");
    }
    const std::size_t n = table_.span_fraction.size();
    if (n < 2) {
      fail(n == 0 ? header_line_ : last_line_,
           std::to_string(n) + " stations; a blade table needs at least 2 (span fraction 0 … 1)");
    }
    if (table_.span_fraction.front() != 0.0)
      fail(first_line, kSpan,
           "= " + format_number(table_.span_fraction.front()) + ": the first station must be 0");
    if (table_.span_fraction.back() != 1.0)
      fail(last_line_, kSpan,
           "= " + format_number(table_.span_fraction.back()) + ": the last station must be 1");
    table_.validate();  // the same conditions, checked above with the lines
    return std::move(table_);
  }

 private:
  void read_header(const std::vector<std::string_view>& fields, std::size_t line) {
    position_.fill(-1);
    for (std::size_t i = 0; i < fields.size(); ++i) {
      int found = -1;
      for (int c = 0; c < kColumnCount; ++c)
        if (fields[i] == kNames[c]) found = c;
      if (found < 0) {
        fail(line, "column " + std::to_string(i + 1) + ": " + quoted(fields[i]) +
                       " is not a blade-table column (the header names span_fraction, "
                       "mass_per_length, flatwise_stiffness, edgewise_stiffness, chord, twist_deg, "
                       "and optionally structural_twist_deg, polar_file)");
      }
      if (position_[found] >= 0) fail(line, std::string("the column ") + kNames[found] + " twice");
      position_[found] = static_cast<int>(i);
    }
    for (int c = 0; c < kRequired; ++c) {
      if (position_[c] < 0)
        fail(line, std::string("the header has no column ") + kNames[c] + " [" + kUnits[c] + "]");
    }
    columns_ = fields.size();
    header_read_ = true;
    header_line_ = line;
  }

  void read_row(const std::vector<std::string_view>& fields, std::size_t line) {
    std::array<double, kColumnCount> value{};
    for (int c = 0; c < kColumnCount; ++c) {
      if (c == kPolar || position_[c] < 0) continue;
      const std::string_view field = fields[static_cast<std::size_t>(position_[c])];
      const std::optional<double> number = parse_number(field);
      if (!number) fail(line, c, "= " + quoted(field) + " is not a finite number");
      value[c] = *number;
      const bool positive = c == kMass || c == kFlatwise || c == kEdgewise || c == kChord;
      if (positive && !(value[c] > 0.0))
        fail(line, c, "= " + format_number(value[c]) + ": must be positive [" + kUnits[c] + "]");
      if (positive && (value[c] < 1e-30 || value[c] > 1e30))
        fail(line, c,
             "= " + format_number(value[c]) + ": outside [1e-30, 1e30] [" + kUnits[c] +
                 "]; check the units (SI)");
      if (!positive && std::abs(value[c]) > 1e6)
        fail(line, c, "= " + format_number(value[c]) + ": implausible (|value| > 1e6)");
    }
    if (!table_.span_fraction.empty() && !(value[kSpan] > table_.span_fraction.back())) {
      fail(line, kSpan,
           "= " + format_number(value[kSpan]) + ": must increase from line " +
               std::to_string(last_line_) + "'s " + format_number(table_.span_fraction.back()));
    }
    if (value[kSpan] < 0.0 || value[kSpan] > 1.0)
      fail(line, kSpan, "= " + format_number(value[kSpan]) + ": must lie in [0, 1]");
    table_.span_fraction.push_back(value[kSpan]);
    table_.mass_per_length.push_back(value[kMass]);
    table_.flatwise_stiffness.push_back(value[kFlatwise]);
    table_.edgewise_stiffness.push_back(value[kEdgewise]);
    table_.chord.push_back(value[kChord]);
    table_.twist.push_back(value[kTwist] * kRadiansPerDegree);
    if (position_[kStructuralTwist] >= 0)
      table_.structural_twist.push_back(value[kStructuralTwist] * kRadiansPerDegree);
    if (position_[kPolar] >= 0) {
      const std::string_view file = fields[static_cast<std::size_t>(position_[kPolar])];
      if (file.empty()) fail(line, kPolar, "is empty; name the station's polar CSV");
      table_.polar_file.emplace_back(file);
    }
  }

  std::string_view file_name_;
  SectionProperties table_;
  std::array<int, kColumnCount> position_{};
  std::size_t columns_ = 0;
  bool header_read_ = false;
  std::size_t header_line_ = 0;
  std::size_t last_line_ = 0;
};

}  // namespace

SectionProperties parse_section_properties_csv(std::string_view text, std::string_view file_name) {
  return Parser(file_name).parse(text);
}

SectionProperties read_section_properties_csv(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status))
    throw InputError(name + ": the blade properties file does not exist");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(name + ": is not a regular file, not a blade properties CSV file");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(name + ": the blade properties file cannot be opened for reading");
  std::ostringstream contents;
  contents << file.rdbuf();
  if (file.bad()) throw InputError(name + ": reading the blade properties file failed");
  SectionProperties table = parse_section_properties_csv(contents.str(), name);
  for (std::string& polar : table.polar_file) {
    const std::filesystem::path polar_path(polar);
    if (polar_path.is_relative()) polar = (path.parent_path() / polar_path).string();
  }
  return table;
}

}  // namespace rotorbeam
