// `rotorbeam run` with [hub] motion = "prescribed" (docs/model.md §17): the drive_torque column
// and the summary's hub motion, and the bad input that stops before anything is written.

#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"

namespace rotorbeam::testing {
namespace {

using json = nlohmann::json;

class CliPrescribedHub : public CliFixture {};

TEST_F(CliPrescribedHub, WritesTheDriveTorqueAndTheMotion) {
  const CliResult result =
      run_example({"hub.motion=prescribed", "control.torque=0", "hub.spin_up_speed=30",
                   "hub.spin_up_time=0.1", "time.end=0.15", "discretization.nodes=9"});
  ASSERT_EQ(result.status, 0) << result.error;
  std::istringstream rows(read_text(out() / "timeseries.csv"));
  std::string header, line, last;
  std::getline(rows, header);
  EXPECT_EQ(header,
            "t,h,hdot,theta,thetadot,force,torque,tip_deflection,tip_velocity,drive_torque");
  while (std::getline(rows, line)) last = line;
  double values[10];
  char comma = 0;
  std::istringstream fields(last);
  for (int i = 0; i < 10; ++i) fields >> values[i] >> comma;
  EXPECT_NEAR(values[0], 0.15, 1e-12);
  EXPECT_NEAR(values[4], 30.0, 1e-9);  // θ̇ = ω_s after T_s
  EXPECT_GT(values[9], 0.0);           // the drive holds the speed against the drag
  const json summary = json::parse(read_text(out() / "summary.json"));
  EXPECT_EQ(summary["hub"]["motion"], "prescribed");
  EXPECT_EQ(summary["hub"]["profile"], "spin-up");
  EXPECT_EQ(summary["hub"]["spin_up_speed"], 30.0);
  EXPECT_NEAR(summary["hub"]["final_drive_torque"].get<double>(), values[9],
              1e-9 * std::abs(values[9]));
  EXPECT_EQ(summary["parameters"]["hub"]["motion"], "prescribed");
}

TEST_F(CliPrescribedHub, AFreeHubKeepsItsColumns) {
  const CliResult result = run_example({"time.end=0.01", "discretization.nodes=9"});
  ASSERT_EQ(result.status, 0) << result.error;
  std::istringstream rows(read_text(out() / "timeseries.csv"));
  std::string header;
  std::getline(rows, header);
  EXPECT_EQ(header, "t,h,hdot,theta,thetadot,force,torque,tip_deflection,tip_velocity");
  EXPECT_EQ(json::parse(read_text(out() / "summary.json"))["hub"]["motion"], "free");
}

TEST_F(CliPrescribedHub, EveryIntegratorRunsADrivenHub) {
  for (const char* integrator : {"adaptive", "implicit"}) {
    const CliResult result =
        run_example({"hub.motion=prescribed", "control.torque=0", "hub.spin_up_speed=30",
                     "hub.spin_up_time=0.1", "time.end=0.12", "discretization.nodes=9",
                     std::string("time.integrator=") + integrator, "time.step=0"});
    ASSERT_EQ(result.status, 0) << integrator << ": " << result.error;
    const json summary = json::parse(read_text(out() / "summary.json"));
    EXPECT_NEAR(summary["final_state"]["thetadot"].get<double>(), 30.0, 1e-4) << integrator;
    fs::remove_all(out());
  }
}

TEST_F(CliPrescribedHub, BadInputStopsBeforeAnythingIsWritten) {
  const auto prescribed = [](std::vector<std::string> settings) {
    settings.insert(settings.begin(), {"hub.motion=prescribed", "control.torque=0"});
    return settings;
  };
  expect_bad_setting(run_example(prescribed({"hub.spin_up_time=0"})), {"hub.spin_up_time = 0"},
                     out());
  expect_bad_setting(run_example(prescribed({"hub.spin_up_time=-2"})), {"hub.spin_up_time"}, out());
  expect_bad_setting(run_example(prescribed({"hub.spin_up_speed=nan"})), {"hub.spin_up_speed"},
                     out());
  expect_bad_setting(run_example({"hub.motion=prescribed"}), {"control.torque = 0.5"}, out());
  expect_bad_setting(run_example(prescribed({"control.mode=sdre"})),
                     {"control.mode = \"sdre\"", "not an input"}, out());
  expect_bad_setting(run_example(prescribed({"hub.motion=driven"})), {"hub.motion"}, out());
  const fs::path missing = dir_ / "missing.csv";
  expect_bad_setting(run_example(prescribed({"hub.speed_file=" + missing.string()})),
                     {"missing.csv: the speed table (hub.speed_file) does not exist"}, out());
  const fs::path backwards =
      write_file("backwards.csv", "time,angular_velocity\n0,0\n0.5,10\n0.4,20\n");
  expect_bad_setting(run_example(prescribed({"hub.speed_file=" + backwards.string()})),
                     {"backwards.csv:4: column 1 (time) = 0.4 s does not increase"}, out());
  const fs::path not_a_number = write_file("nan.csv", "time,angular_velocity\n0,0\n0.5,NaN\n");
  expect_bad_setting(run_example(prescribed({"hub.speed_file=" + not_a_number.string()})),
                     {"nan.csv:3: column 2 (angular_velocity) = \"NaN\" is not finite"}, out());
  const fs::path malformed = write_file("bad.csv", "time;angular_velocity\n0;0\n");
  expect_bad_setting(run_example(prescribed({"hub.speed_file=" + malformed.string()})),
                     {"bad.csv:1: expected the header"}, out());
}

}  // namespace
}  // namespace rotorbeam::testing
