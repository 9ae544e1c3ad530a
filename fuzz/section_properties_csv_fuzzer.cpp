// libFuzzer target: arbitrary bytes into the blade property table's CSV reader
// (rotorbeam::parse_section_properties_csv, io/section_properties_csv.hpp), then the table it
// returns through SectionProperties' evaluation and integrals. Run it like the others
// (scripts/fuzz.sh), e.g.
//   build-fuzz/fuzz/section_properties_csv_fuzzer -dict=fuzz/section_properties_csv.dict
//   build-fuzz/fuzz/corpus_section fuzz/corpus_section
//
// An InputError is an expected outcome (bad input); anything else — another exception, a
// crash, a sanitizer report, a hang, an empty or multi-line message, a table that passed the
// reader but not SectionProperties::validate, a non-finite or non-positive mass or stiffness
// between the stations, an integral that is not finite — is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/section_properties_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  rotorbeam::SectionProperties table;
  try {
    table = rotorbeam::parse_section_properties_csv(input, "fuzz.csv");
  } catch (const rotorbeam::InputError& error) {
    const std::string_view message = error.what();
    if (message.empty() || message.find('\n') != std::string_view::npos) __builtin_trap();
    return 0;
  }
  try {
    table.validate();  // the reader promised a valid table
  } catch (const rotorbeam::InputError&) {
    __builtin_trap();
  }
  if (table.size() < 2 || table.span_fraction.front() != 0.0 || table.span_fraction.back() != 1.0)
    __builtin_trap();
  for (const double xi : {0.0, 0.25, 0.5, 0.75, 1.0, -1.0, 2.0}) {
    const double m = table.mass_at(xi), ei = table.flatwise_stiffness_at(xi);
    if (!(m > 0.0) || !(ei > 0.0) || !std::isfinite(m) || !std::isfinite(ei)) __builtin_trap();
  }
  const double mass = table.mass_integral(0.0, 1.0);
  const double moment = table.mass_moment_integral(0.0, 1.0, 0.1);
  // Overflow to inf is possible for fields near the largest double; NaN never is.
  if (std::isnan(mass) || std::isnan(moment) || !(mass > 0.0)) __builtin_trap();
  return 0;
}
