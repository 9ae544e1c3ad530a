#include "rotorbeam/io/speed_table_csv.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "common/format.hpp"
#include "csv_fields.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/spin_profile.hpp"

namespace rotorbeam {

namespace {

constexpr std::array<const char*, 2> kColumnNames = {"time", "angular_velocity"};
constexpr std::array<const char*, 2> kUnits = {"s", "rad/s"};

class Parser {
 public:
  explicit Parser(std::string_view file_name) : file_name_(file_name) {}

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InputError(std::string(file_name_) + ":" + std::to_string(line) + ": " + what);
  }

  SpeedTable parse(std::string_view text) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte-order mark
    std::size_t line_number = 0, last_data_line = 0;
    bool seen_header = false;
    while (!text.empty()) {
      const std::size_t end = text.find('\n');
      std::string_view line = text.substr(0, end);
      text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
      ++line_number;
      if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
        line = line.substr(0, hash);
      line = csv::trim(line);
      if (line.empty()) continue;

      std::array<std::string_view, 2> fields;
      std::size_t count = 0;
      while (true) {
        const std::size_t comma = line.find(',');
        if (count < fields.size()) fields[count] = csv::trim(line.substr(0, comma));
        ++count;
        if (comma == std::string_view::npos) break;
        line.remove_prefix(comma + 1);
      }
      if (!seen_header) {
        if (count != 2 || fields[0] != kColumnNames[0] || fields[1] != kColumnNames[1]) {
          fail(line_number, "expected the header \"time,angular_velocity\" as the first row");
        }
        seen_header = true;
        continue;
      }
      if (count != 2) {
        fail(line_number, std::to_string(count) + (count == 1 ? " column" : " columns") +
                              ", expected 2 separated by a comma (time [s], angular_velocity "
                              "[rad/s])");
      }
      std::array<double, 2> values{};
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string column = "column " + std::to_string(i + 1) + " (" + kColumnNames[i] + ")";
        const csv::ParsedField parsed = csv::parse_number(fields[i]);
        switch (parsed.status) {
          case csv::FieldStatus::number:
            break;
          case csv::FieldStatus::empty:
            fail(line_number, column + " is empty");
          case csv::FieldStatus::not_a_number:
            fail(line_number, column + " = " + csv::quoted(fields[i]) + " is not a number");
          case csv::FieldStatus::not_finite:
            fail(line_number, column + " = " + csv::quoted(fields[i]) + " is not finite");
          case csv::FieldStatus::out_of_range:
            fail(line_number,
                 column + " = " + csv::quoted(fields[i]) + " is outside the range of a double");
        }
        values[i] = parsed.value;
      }
      const double time = values[0], speed = values[1];
      if (!(time <= SpinProfile::kLongestTime)) {
        fail(line_number, "column 1 (time) = " + format_number(time) + " s is past the " +
                              format_number(SpinProfile::kLongestTime) + " s a table may span");
      }
      if (!(std::abs(speed) <= SpinProfile::kFastestSpeed)) {
        fail(line_number, "column 2 (angular_velocity) = " + format_number(speed) +
                              " rad/s is implausible for a hub (|θ̇| <= " +
                              format_number(SpinProfile::kFastestSpeed) + " rad/s)");
      }
      if (table_.times.empty() && time != 0.0) {
        fail(line_number,
             "column 1 (time) = " + format_number(time) + " s: the first row must be at t = 0");
      }
      if (!table_.times.empty()) {
        if (!(time > table_.times.back())) {
          fail(line_number, "column 1 (time) = " + format_number(time) +
                                " s does not increase from line " + std::to_string(last_data_line) +
                                "'s " + format_number(table_.times.back()) +
                                " s; times must be strictly increasing");
        }
        if (!(time - table_.times.back() >= SpinProfile::kShortestInterval)) {
          fail(line_number, "column 1 (time) = " + format_number(time) + " s is closer than " +
                                format_number(SpinProfile::kShortestInterval) + " s to line " +
                                std::to_string(last_data_line) + "'s");
        }
      }
      table_.times.push_back(time);
      table_.speeds.push_back(speed);
      last_data_line = line_number;
    }
    if (table_.times.empty()) {
      throw InputError(std::string(file_name_) + (seen_header ? ": no data rows" : ": empty") +
                       "; a speed table needs the header time,angular_velocity and at least 2 "
                       "rows of time [" +
                       kUnits[0] + "], angular_velocity [" + kUnits[1] + "]");
    }
    if (table_.times.size() < 2)
      fail(last_data_line, "the only data row; a table needs at least 2");
    return std::move(table_);
  }

 private:
  std::string_view file_name_;
  SpeedTable table_;
};

}  // namespace

SpeedTable parse_speed_table_csv(std::string_view text, std::string_view file_name) {
  return Parser(file_name).parse(text);
}

SpeedTable read_speed_table_csv(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) {
    throw InputError(name + ": the speed table (hub.speed_file) does not exist");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(name +
                     ": is not a regular file (a directory, device or pipe?), not a speed "
                     "table CSV file (hub.speed_file)");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(name + ": the speed table cannot be opened for reading");
  std::ostringstream contents;
  contents << file.rdbuf();
  if (file.bad()) throw InputError(name + ": reading the speed table failed");
  return parse_speed_table_csv(contents.str(), name);
}

}  // namespace rotorbeam
