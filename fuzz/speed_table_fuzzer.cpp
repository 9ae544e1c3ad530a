// libFuzzer target: arbitrary bytes into the prescribed hub speed table's parser
// (rotorbeam::parse_speed_table_csv, io/speed_table_csv.hpp), then the table it returns into
// SpinProfile::table and a few samples. Run it like the other fuzzers (scripts/fuzz.sh), e.g.
//   build-fuzz/fuzz/speed_table_fuzzer -dict=fuzz/speed_table.dict fuzz/corpus_speed
//
// An InputError is an expected outcome (bad input); anything else — another exception, a
// crash, a sanitizer report, a hang, an empty or multi-line message, a table that passed the
// parser but not SpinProfile, a non-finite sample or one off the rows — is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/speed_table_csv.hpp"
#include "rotorbeam/model/spin_profile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  rotorbeam::SpeedTable table;
  try {
    table = rotorbeam::parse_speed_table_csv(input, "fuzz.csv");
  } catch (const rotorbeam::InputError& error) {
    const std::string_view message = error.what();
    if (message.empty() || message.find('\n') != std::string_view::npos) __builtin_trap();
    return 0;
  }
  if (table.times.size() < 2) __builtin_trap();  // the parser promised 2 rows
  // The parser checks everything SpinProfile::table does, so this must not throw.
  const rotorbeam::SpinProfile profile =
      rotorbeam::SpinProfile::table(table.times, table.speeds, "fuzz.csv");
  const double last = table.times.back();
  for (const double t : {0.0, 0.5 * last, last, 2.0 * last + 1.0}) {
    const rotorbeam::SpinSample s = profile.at(t);
    if (!std::isfinite(s.angular_velocity) || !std::isfinite(s.angular_acceleration)) {
      __builtin_trap();
    }
  }
  for (std::size_t i = 0; i < table.times.size(); ++i) {
    if (profile.at(table.times[i]).angular_velocity != table.speeds[i]) __builtin_trap();
  }
  return 0;
}
