// End-to-end: `rotorbeam run` with control.mode = "pd" (docs/model.md (D75)), and its bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace rotorbeam::testing {
namespace {

class CliControl : public CliFixture {};

// The PD law spins the paper's rotor of examples/open_loop.toml up to ω_d and holds it there.
TEST_F(CliControl, PdModeRunsAndReachesTheReference) {
  const CliResult result =
      run_example({"control.mode=\"pd\"", "control.omega_ref=60", "control.pd_kp=2000",
                   "control.pd_kd=60", "control.rate_hz=1000", "time.end=1.0"});
  ASSERT_EQ(result.status, 0) << result.error;
  const nlohmann::json summary = nlohmann::json::parse(read_text(out() / "summary.json"));
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["controller"]["name"], "pd");
  EXPECT_EQ(summary["controller"]["updates"], 1000);  // 1 kHz over 1 s
  EXPECT_EQ(summary["parameters"]["control"]["mode"], "pd");
  EXPECT_EQ(summary["parameters"]["control"]["pd_kp"], 2000.0);
  EXPECT_NEAR(summary["final_state"]["thetadot"].get<double>(), 60.0, 0.1);
}

TEST_F(CliControl, PdGainsMustNotBeNegative) {
  expect_bad_setting(run_example({"control.mode=\"pd\"", "control.pd_kp=-5"}),
                     {"control.pd_kp = -5", "zero or positive"}, out());
  expect_bad_setting(run_example({"control.mode=\"pd\"", "control.pd_kd=-0.5"}),
                     {"control.pd_kd = -0.5", "N·m·s/rad"}, out());
  expect_bad_setting(run_example({"control.mode=\"pid\""}),
                     {"control.mode = \"pid\"", "\"open-loop\", \"sdre\", \"pd\""}, out());
}

}  // namespace
}  // namespace rotorbeam::testing
