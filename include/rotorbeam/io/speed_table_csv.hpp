#pragma once
// The prescribed hub speed as a CSV table ([hub] speed_file, docs/model.md (D90)):
//
//   # comments start with '#' and run to the end of the line
//   time,angular_velocity      <- the header, required: the first row
//   0.0, 0.0
//   0.5, 20.0
//   ...
//
// two comma-separated columns: the time t [s] and the hub speed θ̇ [rad/s]. Blank lines, spaces
// and tabs around fields, a UTF-8 byte-order mark and CRLF line ends are accepted. At least 2
// rows, every value finite, the times strictly increasing from t = 0. Every problem is an
// InputError with one line naming the file, the line and the column, e.g.
// "spin.csv:7: column 2 (angular_velocity) = \"abc\" is not a number".

#include <filesystem>
#include <string_view>
#include <vector>

namespace rotorbeam {

struct SpeedTable {
  std::vector<double> times;   ///< t [s]
  std::vector<double> speeds;  ///< θ̇ [rad/s]
};

/// The rows of the CSV text `text`; `file_name` only names the source in messages.
SpeedTable parse_speed_table_csv(std::string_view text, std::string_view file_name);

/// The rows of the speed table file at `path` (InputError if it is missing or unreadable).
SpeedTable read_speed_table_csv(const std::filesystem::path& path);

}  // namespace rotorbeam
