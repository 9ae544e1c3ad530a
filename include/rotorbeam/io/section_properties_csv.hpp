#pragma once
// Blade property tables in CSV (docs/model.md (D81); docs/configuration.md, [blade]): one row
// per station, a header naming the columns (in any order):
//
//   # comments start with '#' and run to the end of the line
//   span_fraction,mass_per_length,flatwise_stiffness,edgewise_stiffness,chord,twist_deg
//   0.0, 0.766, 25.95, 2500, 0.025, 0.0
//   ...
//
// span_fraction [-] (of beam.length from the root: 0 first, 1 last, increasing),
// mass_per_length [kg/m], flatwise_stiffness and edgewise_stiffness [N·m²] (positive),
// chord [m] (positive), twist_deg [deg]; optionally structural_twist_deg [deg] and polar_file
// (a path, relative to the table's folder). Blank lines, spaces around fields, a UTF-8
// byte-order mark and CRLF line ends are accepted. Every problem is an InputError with one line
// naming the file, the line and the column, e.g. "blade.csv:4: column 2 (mass_per_length) =
// -1: must be positive [kg/m]".

#include <filesystem>
#include <string_view>

#include "rotorbeam/model/section_properties.hpp"

namespace rotorbeam {

/// The table of the CSV text `text`; `file_name` names the source in messages. Polar files stay
/// as written.
SectionProperties parse_section_properties_csv(std::string_view text, std::string_view file_name);

/// The table of the CSV file at `path` (InputError if it is missing, not a regular file or
/// unreadable); relative polar files are resolved against the file's folder.
SectionProperties read_section_properties_csv(const std::filesystem::path& path);

}  // namespace rotorbeam
