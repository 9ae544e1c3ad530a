// [hub] motion = "prescribed" in the configuration (docs/model.md §17): the profile it builds,
// the speed table's reader (io/speed_table_csv.hpp), and the bad input each refuses with one
// line that names the key, or the file, line and column.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/speed_table_csv.hpp"

namespace rotorbeam {
namespace {

// The message of the InputError that `run` throws ("" if none).
template <typename F>
std::string input_error(F run) {
  try {
    run();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

RunConfig parse(const std::vector<std::string>& settings) {
  std::vector<std::string> all = {"aerodynamics.model=flat-plate", "hub.motion=prescribed"};
  all.insert(all.end(), settings.begin(), settings.end());
  return parse_run_config("", "test.toml", all);
}

TEST(HubMotionConfig, FreeByDefaultAndPrescribedBuildsTheSpinUp) {
  EXPECT_EQ(parse_run_config("", "test.toml").hub.motion, HubMotion::free);
  EXPECT_FALSE(parse_run_config("", "test.toml").hub.profile);
  const RunConfig config = parse({"hub.spin_up_speed=60", "hub.spin_up_time=0.5"});
  ASSERT_TRUE(config.hub.profile);
  EXPECT_EQ(config.hub.profile->kind(), SpinProfile::Kind::spin_up);
  EXPECT_EQ(config.hub.profile->at(0.5).angular_velocity, 60.0);
  EXPECT_EQ(config.to_json()["hub"]["motion"], "prescribed");
}

TEST(HubMotionConfig, RefusesBadSpinUpAndTorqueInputs) {
  for (const char* bad : {"hub.spin_up_time=0", "hub.spin_up_time=-1"}) {
    const std::string message = input_error([&] { parse({bad}); });
    EXPECT_NE(message.find("hub.spin_up_time"), std::string::npos) << bad << ": " << message;
  }
  EXPECT_NE(input_error([] { parse({"hub.spin_up_speed=nan"}); }).find("hub.spin_up_speed"),
            std::string::npos);
  for (const char* mode : {"sdre", "pd"}) {
    const std::string message = input_error([&] {
      parse({std::string("control.mode=") + mode, "control.rate_hz=0"});
    });
    EXPECT_NE(message.find("the hub torque is the drive's, not an input"), std::string::npos)
        << mode << ": " << message;
  }
  EXPECT_NE(input_error([] {
              parse({"control.mode=sdre", "control.inputs=force+torque"});
            }).find("control.inputs = \"force+torque\""),
            std::string::npos);
  EXPECT_NE(input_error([] { parse({"control.torque=1"}); }).find("control.torque"),
            std::string::npos);
  EXPECT_NE(
      input_error([] { parse({"initial.angular_velocity=5"}); }).find("initial.angular_velocity"),
      std::string::npos);
  // Open loop with a force is allowed: h stays free.
  EXPECT_EQ(input_error([] { parse({"control.force=2"}); }), "");
}

TEST(HubMotionConfig, ReadsASpeedTableRelativeToTheConfiguration) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / "rotorbeam_hub_motion_test";
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "spin.csv") << "time,angular_velocity\n0,10\n0.5,20\n1,40\n";
  const RunConfig config = parse_run_config(
      "[hub]\nmotion = \"prescribed\"\nspeed_file = \"spin.csv\"\n[aerodynamics]\nmodel = "
      "\"flat-plate\"\n",
      (folder / "run.toml").string());
  ASSERT_TRUE(config.hub.profile);
  EXPECT_EQ(config.hub.profile->kind(), SpinProfile::Kind::table);
  EXPECT_EQ(config.hub.profile->at(1.0).angular_velocity, 40.0);
  EXPECT_EQ(config.initial.angular_velocity, 10.0);  // θ̇(0), the table's
  const std::string missing = input_error([&] {
    parse_run_config("[hub]\nmotion = \"prescribed\"\nspeed_file = \"none.csv\"\n",
                     (folder / "run.toml").string());
  });
  EXPECT_NE(missing.find("none.csv: the speed table (hub.speed_file) does not exist"),
            std::string::npos)
      << missing;
  std::filesystem::remove_all(folder);
}

TEST(SpeedTableCsv, AcceptsCommentsBlanksAndCrlf) {
  const SpeedTable table = parse_speed_table_csv(
      "\xEF\xBB\xBF# spin-up\r\ntime , angular_velocity\r\n\r\n0, 0 # rest\r\n0.5,+2e1\r\n",
      "a.csv");
  ASSERT_EQ(table.times.size(), 2u);
  EXPECT_EQ(table.times[1], 0.5);
  EXPECT_EQ(table.speeds[1], 20.0);
}

TEST(SpeedTableCsv, NamesTheFileLineAndColumnOfEachProblem) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0,0\n1,1\n", "s.csv:1: expected the header \"time,angular_velocity\""},
      {"time,angular_velocity\n0,0\n0.5,abc\n",
       "s.csv:3: column 2 (angular_velocity) = \"abc\" is not a number"},
      {"time,angular_velocity\n0,0\n0.5,nan\n",
       "s.csv:3: column 2 (angular_velocity) = \"nan\" is not finite"},
      {"time,angular_velocity\n0,0\n,1\n", "s.csv:3: column 1 (time) is empty"},
      {"time,angular_velocity\n0,0\n1,1\n1,2\n",
       "s.csv:4: column 1 (time) = 1 s does not increase from line 3"},
      {"time,angular_velocity\n0,0\n2,1\n1,2\n",
       "s.csv:4: column 1 (time) = 1 s does not increase"},
      {"time,angular_velocity\n0.1,0\n1,1\n",
       "s.csv:2: column 1 (time) = 0.1 s: the first row must be at t = 0"},
      {"time,angular_velocity\n0,0\n1,1,2\n", "s.csv:3: 3 columns, expected 2"},
      {"time,angular_velocity\n0,0\n", "s.csv:2: the only data row"},
      {"time,angular_velocity\n", "s.csv: no data rows"},
      {"", "s.csv: empty"},
      {"time,angular_velocity\n0,0\n1,1e7\n",
       "s.csv:3: column 2 (angular_velocity) = 1e+07 rad/s is implausible"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = input_error([&] { parse_speed_table_csv(text, "s.csv"); });
    EXPECT_EQ(message.rfind(expected, 0), 0u) << "got: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace rotorbeam
