#pragma once
// Polar tables in CSV (docs/model.md §13, "Polars"): one row per angle of attack,
//
//   # comments start with '#' and run to the end of the line
//   alpha_deg, cl, cd          <- optional header: the first row, no field a number
//   -180, 0.0, 0.025
//   ...
//
// three comma-separated columns: the angle of attack [deg], C_L [-], C_D [-]. Blank lines,
// spaces and tabs around fields, a UTF-8 byte-order mark and CRLF line ends are accepted.
// Angles must be finite, within [−180°, 180°] and strictly increasing; at least 2 rows;
// |C_L|, |C_D| ≤ 1000 and finite slopes between rows (TablePolar's conditions, polar.hpp).
// Every problem is an InputError with a one-line message that names the file and the line,
// e.g. "naca0012.csv:14: column 2 (C_L) = \"abc\" is not a number". Angles are returned in
// radians.

#include <filesystem>
#include <string_view>

#include "rotorbeam/aero/polar.hpp"

namespace rotorbeam {

/// The rows of the CSV text `text`; `file_name` only names the source in messages.
PolarTable parse_polar_csv(std::string_view text, std::string_view file_name);

/// The rows of the polar CSV file at `path` (InputError if it is missing or unreadable).
PolarTable read_polar_csv_table(const std::filesystem::path& path);

/// The polar of the CSV file at `path`, named after the file, with the given policy for
/// angles outside its rows.
TablePolar read_polar_csv(const std::filesystem::path& path,
                          OutOfRangePolicy policy = OutOfRangePolicy::error);

}  // namespace rotorbeam
