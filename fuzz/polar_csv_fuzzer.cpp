// libFuzzer target: arbitrary bytes into the polar CSV parser (rotorbeam::parse_polar_csv,
// io/polar_csv.hpp), then the table it returns into TablePolar and a few lookups.
// Run it like the configuration fuzzer (scripts/fuzz.sh), e.g.
//   build-fuzz/fuzz/polar_csv_fuzzer -dict=fuzz/polar_csv.dict build-fuzz/fuzz/corpus_polar
//   fuzz/corpus_polar
//
// An InputError is an expected outcome (bad input); anything else — another exception, a
// crash, a sanitizer report, a hang, an empty or multi-line message, a table that passed the
// parser but not TablePolar, a non-finite coefficient or slope — is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "rotorbeam/aero/polar.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/polar_csv.hpp"

namespace {

void check_finite(const rotorbeam::PolarCoefficients& c) {
  if (!std::isfinite(c.lift) || !std::isfinite(c.drag) || !std::isfinite(c.lift_slope) ||
      !std::isfinite(c.drag_slope)) {
    __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  rotorbeam::PolarTable table;
  try {
    table = rotorbeam::parse_polar_csv(input, "fuzz.csv");
  } catch (const rotorbeam::InputError& error) {
    // Expected; the message must say something, on one line.
    const std::string_view message = error.what();
    if (message.empty() || message.find('\n') != std::string_view::npos) __builtin_trap();
    return 0;
  }
  if (table.angles.size() < 2) __builtin_trap();  // the parser promised 2 rows
  // The parser checks everything TablePolar does, so this must not throw.
  const rotorbeam::TablePolar polar(table, rotorbeam::OutOfRangePolicy::clamp, "fuzz.csv");
  const double first = table.angles.front();
  const double last = table.angles.back();
  for (const double angle : {first, last, 0.5 * (first + last), first - 1.0, last + 1.0}) {
    check_finite(polar.coefficients(angle));
  }
  for (std::size_t i = 0; i < table.angles.size(); ++i) {
    if (polar.lift_coefficient(table.angles[i]) != table.lift[i])
      __builtin_trap();  // exact at rows
  }
  return 0;
}
