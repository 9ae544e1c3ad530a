// End-to-end: `rotorbeam compare-controllers` (docs/control.md) on a small fast case, and the
// bad input of the controller modes it compares (docs/model.md (D95)–(D99)).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace rotorbeam::testing {
namespace {

class CliCompareControllers : public CliFixture {
 protected:
  // The paper's model on one assumed mode: a 1 s ramp to 80 rad/s, then a 1 m/s climb from
  // 1.2 s to 1.6 s and hover to 2 s.
  fs::path config() const {
    return write_file("compare.toml", R"(
[beam]
centrifugal_stiffening = false
[aerodynamics]
model = "flat-plate"
[discretization]
method = "assumed-modes"
modes = 1
[control]
omega_ref = 80.0
ramp_time = 1.0
inputs = "force+torque"
climb_rate_ref = 1.0
climb_start = 1.2
climb_end = 1.6
[time]
end = 2.0
output_interval = 0.01
)");
  }
  CliResult compare(const std::vector<std::string>& extra) const {
    std::vector<std::string> arguments = {"compare-controllers", config().string(), "--out",
                                          out().string(), "-q"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return run(arguments);
  }
};

TEST_F(CliCompareControllers, RunsTheThreeControllersAndWritesTheTable) {
  const CliResult result = compare({});
  ASSERT_EQ(result.status, 0) << result.error;
  for (const char* name : {"comparison.csv", "comparison.md", "comparison.png"})
    EXPECT_TRUE(fs::exists(out() / name)) << name;
  for (const char* mode : {"sdre", "lqr-scheduled", "finite-horizon"}) {
    const nlohmann::json summary = nlohmann::json::parse(read_text(out() / mode / "summary.json"));
    EXPECT_EQ(summary["status"], "ok") << mode;
    EXPECT_EQ(summary["controller"]["name"], mode);
    EXPECT_EQ(summary["parameters"]["control"]["mode"], mode);
    // Each reaches ω_d and follows the climb back to hover near the height it climbed to.
    EXPECT_NEAR(summary["final_state"]["thetadot"].get<double>(), 80.0, 0.8) << mode;
    EXPECT_TRUE(fs::exists(out() / mode / "timeseries.csv")) << mode;
  }
  const nlohmann::json lqr =
      nlohmann::json::parse(read_text(out() / "lqr-scheduled" / "summary.json"))["controller"];
  EXPECT_EQ(lqr["riccati_solves"], 0);              // no Riccati solve in the loop
  EXPECT_EQ(lqr["schedule"]["speeds"].size(), 6u);  // the default grid
  const nlohmann::json fh =
      nlohmann::json::parse(read_text(out() / "finite-horizon" / "summary.json"))["controller"];
  EXPECT_EQ(fh["finite_horizon"]["kind"], "receding");
  EXPECT_EQ(fh["finite_horizon"]["rde_solves"], fh["updates"]);
  // The CSV: a header and one row per mode, in order.
  const std::string csv = read_text(out() / "comparison.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;
  EXPECT_NE(csv.find("\nsdre,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nlqr-scheduled,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nfinite-horizon,ok,"), std::string::npos) << csv;
  EXPECT_NE(read_text(out() / "comparison.md").find("climb-rate step ḣ_d = 1 m/s"),
            std::string::npos);

  // Not again without --overwrite (exit 2, nothing changed); with it, yes.
  const std::string before = read_text(out() / "comparison.csv");
  const CliResult again = compare({});
  expect_input_error(again, {"already holds a comparison", "--overwrite"});
  EXPECT_EQ(read_text(out() / "comparison.csv"), before);
  EXPECT_EQ(compare({"--overwrite", "--no-figure"}).status, 0);
  EXPECT_FALSE(fs::exists(out() / "comparison.png"));  // the manifest's, removed
}

TEST_F(CliCompareControllers, BadInputIsOneLineAndWritesNothing) {
  // A climb reference the torque alone cannot follow.
  expect_bad_setting(compare({"--set", "control.inputs=\"torque\""}),
                     {"control.climb_rate_ref = 1", "control.inputs = \"torque\""}, out());
  // A grid that does not cover the ramp from θ̇(0) = 0.
  expect_bad_setting(compare({"--set", "control.schedule_speeds=[20, 80]"}),
                     {"control.schedule_speeds", "0 rad/s", "initial.angular_velocity"}, out());
  expect_bad_setting(compare({"--set", "control.horizon=-1"}), {"control.horizon = -1", "positive"},
                     out());
  expect_bad_setting(compare({"--set", "control.climb_end=1"}),
                     {"control.climb_end = 1", "after control.climb_start"}, out());
}

// `rotorbeam run` with the modes themselves.
TEST_F(CliCompareControllers, RunRefusesAFiniteHorizonWithoutAHorizon) {
  expect_bad_setting(run_example({"control.mode=\"finite-horizon\""}),
                     {"finite-horizon", "control.horizon > 0", "control.final_time > 0"}, out());
  expect_bad_setting(run_example({"control.mode=\"finite-horizon\"", "control.horizon=0",
                                  "control.final_time=-0.5"}),
                     {"control.final_time = -0.5"}, out());
  expect_bad_setting(run_example({"control.mode=\"lqr-scheduled\""}), {"control.schedule_speeds"},
                     out());
  expect_bad_setting(run_example({"control.mode=\"lqr-scheduled\"",
                                  "control.schedule_speeds=[10, 40]", "control.omega_ref=60"}),
                     {"control.schedule_speeds", "60 rad/s", "control.omega_ref"}, out());
}

}  // namespace
}  // namespace rotorbeam::testing
