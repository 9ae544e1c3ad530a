// End-to-end tests of time.integrator = "adaptive" | "implicit" (docs/integrators.md): bad
// input exits 2 with one line naming the key and writes nothing; a tolerance the integrator
// cannot meet is a failed run (exit 1, the time in the message, the rows kept); a run's
// summary.json gives the integrator's counters.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.hpp"

namespace {

using namespace rotorbeam::testing;

using CliIntegrators = CliFixture;

nlohmann::json read_summary(const fs::path& directory) {
  std::ifstream in(directory / "summary.json");
  EXPECT_TRUE(in.good()) << "no summary.json in " << directory;
  return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
}

TEST_F(CliIntegrators, ClosedLoopNeedsARate) {
  for (const char* kind : {"adaptive", "implicit"}) {
    expect_bad_setting(
        run_config(kExamples + "finite_difference.toml", {std::string("time.integrator=") + kind}),
        {"control.rate_hz", kind}, out());
  }
}

TEST_F(CliIntegrators, TolerancesOutsideZeroToOne) {
  for (const char* setting :
       {"time.rtol=0", "time.rtol=1", "time.rtol=-1e-6", "time.atol=0", "time.atol=2"}) {
    const std::string key = std::string(setting).substr(0, std::string(setting).find('='));
    expect_bad_setting(run_example({"time.integrator=adaptive", setting}), {key, "(0, 1)"}, out());
  }
}

TEST_F(CliIntegrators, TimeStepIsRefused) {
  expect_bad_setting(run_example({"time.integrator=implicit", "time.step=1e-5"}),
                     {"time.step", "chooses its own steps"}, out());
}

TEST_F(CliIntegrators, UnmeetableToleranceFailsTheRunAndKeepsTheRows) {
  const CliResult result = run_example(
      {"time.integrator=implicit", "time.rtol=1e-300", "time.atol=1e-300", "time.end=0.01"});
  EXPECT_EQ(result.status, 1) << result.error;
  EXPECT_EQ(result.error.rfind("rotorbeam: run failed: ", 0), 0u) << result.error;
  EXPECT_NE(result.error.find("t = "), std::string::npos) << result.error;
  EXPECT_NE(result.error.find("time.rtol"), std::string::npos) << result.error;
  const nlohmann::json summary = read_summary(out());
  ASSERT_TRUE(summary.is_object());
  EXPECT_EQ(summary["status"], "failed");
  std::ifstream rows(out() / "timeseries.csv");
  std::string header, first;
  std::getline(rows, header);
  std::getline(rows, first);
  EXPECT_EQ(first.rfind("0,", 0), 0u) << "the row at t = 0 is kept: " << first;
}

TEST_F(CliIntegrators, SummaryGivesTheCounters) {
  for (const char* kind : {"rk4", "adaptive", "implicit"}) {
    fs::remove_all(out());
    const CliResult result = run_example({std::string("time.integrator=") + kind, "time.end=0.02"});
    ASSERT_EQ(result.status, 0) << result.error;
    const nlohmann::json integrator = read_summary(out())["integrator"];
    EXPECT_EQ(integrator["name"], kind);
    EXPECT_GT(integrator["steps"].get<long>(), 0);
    EXPECT_GE(integrator["rhs_evaluations"].get<long>(), integrator["steps"].get<long>());
    EXPECT_GE(integrator["rejected_steps"].get<long>(), 0);
    EXPECT_EQ(integrator["jacobian_evaluations"].get<long>() > 0, std::string(kind) == "implicit");
    EXPECT_EQ(integrator["rtol"].get<double>(), 1e-6);
    EXPECT_EQ(integrator["atol"].get<double>(), 1e-9);
  }
}

}  // namespace
