// End-to-end tests of the failure classes of `rotorbeam` (README, "Exit status"): each runs
// the built tool, and checks the exit status (2 bad input, 1 failed run), that the one-line
// message names the key or the time, and what is on disk afterwards (nothing for bad input;
// for a failed run, every row written before the failure, readable, and a summary.json
// that gives the status and the reason).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace rotorbeam::testing;

using CliErrors = CliFixture;

/// The rows of timeseries.csv: a header, then rows of 9 finite numbers, times increasing.
std::vector<std::vector<double>> read_timeseries(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,h,hdot,theta,thetadot,force,torque,tip_deflection,tip_velocity");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) {
      char* end = nullptr;
      row.push_back(std::strtod(field.c_str(), &end));
      EXPECT_EQ(*end, '\0') << "not a number: \"" << field << "\" in row " << rows.size() + 1;
      EXPECT_TRUE(std::isfinite(row.back())) << line;
    }
    EXPECT_EQ(row.size(), 9u) << "row " << rows.size() + 1 << ": " << line;
    if (!rows.empty()) EXPECT_GT(row[0], rows.back()[0]) << line;
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json read_summary(const fs::path& directory) {
  std::ifstream in(directory / "summary.json");
  EXPECT_TRUE(in.good()) << "no summary.json in " << directory;
  return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
}

// ---- Bad input: exit status 2 --------------------------------------------------------------

// care --horizon (the Riccati differential equation): bad horizons, times and terminal
// weights are refused with one line naming the option or key, and nothing is written.
TEST_F(CliErrors, CareHorizonBadInput) {
  const std::string scalar = R"({"A": [[0]], "B": [[1]], "R": [[1]], "Q": [[1]])";
  const std::string problem = write_file("scalar.json", scalar + "}").string();
  const std::string solution = (dir_ / "solution.json").string();
  auto care = [&](std::vector<std::string> extra) {
    std::vector<std::string> arguments = {"care", problem, "--out", solution};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return run(arguments);
  };
  expect_bad_setting(care({"--horizon", "0"}), {"--horizon 0", "positive"}, solution);
  expect_bad_setting(care({"--horizon", "-2"}), {"--horizon -2", "positive"}, solution);
  expect_bad_setting(care({"--horizon", "inf"}), {"--horizon"}, solution);
  expect_bad_setting(care({"--horizon", "1", "--times", "0,1.5"}),
                     {"--times", "1.5 s is outside [0, --horizon]"}, solution);
  expect_bad_setting(care({"--horizon", "1", "--times", "0,x"}), {"--times"}, solution);
  expect_bad_setting(care({"--horizon", "1", "--samples", "1"}), {"--samples 1"}, solution);
  expect_bad_setting(care({"--horizon", "1", "--samples", "3", "--times", "0"}),
                     {"--times and --samples"}, solution);
  expect_bad_setting(care({"--samples", "3"}), {"need --horizon"}, solution);
  expect_bad_setting(care({"--horizon", "1", "--method", "newton"}), {"--horizon"}, solution);
  const std::string wrong_shape =
      write_file("wrong_shape.json", scalar + R"(, "Qf": [[1, 0], [0, 1]]})").string();
  expect_bad_setting(run({"care", wrong_shape, "--horizon", "1", "--out", solution}),
                     {"wrong_shape.json", "'Qf' is 2×2"}, solution);
  const std::string indefinite =
      write_file("indefinite.json", scalar + R"(, "Qf": [[-1]]})").string();
  expect_bad_setting(run({"care", indefinite, "--horizon", "1", "--out", solution}),
                     {"Q_f is not positive semidefinite"}, solution);
}

// A horizon the solution cannot reach: Q = −1 makes X = −tan(T − t) escape at T − t = π/2.
TEST_F(CliErrors, CareHorizonPastAnEscapeFails) {
  const std::string problem =
      write_file("escape.json", R"({"A": [[0]], "B": [[1]], "R": [[1]], "Q": [[-1]]})").string();
  const std::string solution = (dir_ / "solution.json").string();
  const CliResult result = run({"care", problem, "--horizon", "2", "--out", solution});
  EXPECT_EQ(result.status, 1) << result.error;
  EXPECT_EQ(result.error.rfind("rotorbeam: run failed: ", 0), 0u) << result.error;
  EXPECT_NE(result.error.find("escapes to infinity"), std::string::npos) << result.error;
  EXPECT_FALSE(fs::exists(solution));
}

TEST_F(CliErrors, MissingConfigFile) {
  const std::string missing = (dir_ / "no_such.toml").string();
  expect_bad_setting(run({"run", missing, "--out", out().string()}), {missing, "No such file"},
                     out());
}

TEST_F(CliErrors, UnreadableConfigFile) {
  // A directory is unreadable as a file for every user, root included.
  fs::create_directory(dir_ / "folder.toml");
  expect_bad_setting(run({"run", (dir_ / "folder.toml").string(), "--out", out().string()}),
                     {"folder.toml", "directory"}, out());
  if (::geteuid() != 0) {  // permissions do not stop root
    const fs::path locked = write_file("locked.toml", "[beam]\nlength = 1.0\n");
    fs::permissions(locked, fs::perms::none);
    expect_bad_setting(run({"run", locked.string(), "--out", out().string()}),
                       {"locked.toml", "Permission denied"}, out());
  }
}

TEST_F(CliErrors, TomlSyntaxErrorGivesTheLine) {
  const fs::path config = write_file("syntax.toml", "[beam]\nlength = 1.0\nchord = = 0.025\n");
  expect_bad_setting(run_config(config.string(), {}), {"syntax.toml:3:", "TOML syntax error"},
                     out());
}

TEST_F(CliErrors, UnknownKeySuggestsTheNearest) {
  const fs::path config = write_file("typo.toml", "[beam]\nlenght = 1.0\n");
  expect_bad_setting(
      run_config(config.string(), {}),
      {"typo.toml:2:", "unknown key \"beam.lenght\"", "did you mean \"beam.length\""}, out());
  const fs::path section = write_file("section.toml", "[bema]\nlength = 1.0\n");
  expect_bad_setting(run_config(section.string(), {}),
                     {"unknown section [bema]", "did you mean [beam]"}, out());
  expect_bad_setting(run_example({"hub.length=2"}), {"hub.length", "did you mean \"beam.length\""},
                     out());
}

TEST_F(CliErrors, WrongType) {
  const fs::path config = write_file("type.toml", "[beam]\nlength = \"long\"\n");
  expect_bad_setting(run_config(config.string(), {}),
                     {"type.toml:2:", "beam.length", "expected a number", "\"long\""}, out());
  expect_bad_setting(run_example({"discretization.nodes=21.5"}),
                     {"discretization.nodes", "whole number"}, out());
}

TEST_F(CliErrors, NonPositivePhysicalValues) {
  for (const std::string key : {"beam.length", "beam.youngs_modulus", "beam.area_moment",
                                "beam.density", "beam.area", "hub.mass", "hub.inertia"}) {
    for (const std::string value : {"0", "-1"}) {
      SCOPED_TRACE(key + "=" + value);
      expect_bad_setting(run_example({key + "=" + value}), {key, "must be a positive number"},
                         out());
    }
  }
}

// [blade] properties: a bad table stops with exit 2, one line naming the file, line and column,
// and nothing written; so do the keys the table replaces.
TEST_F(CliErrors, BadBladePropertyTable) {
  const std::string header =
      "span_fraction,mass_per_length,flatwise_stiffness,edgewise_stiffness,chord,twist_deg\n";
  const fs::path config = write_file("blade.toml", "[blade]\nproperties = \"blade.csv\"\n");
  expect_bad_setting(run_config(config.string(), {}),
                     {"blade.csv", "the blade properties file does not exist"}, out());
  const std::pair<std::string, std::vector<std::string>> cases[] = {
      {header + "0, 1, 2, 3, 0.1, 0\n", {"blade.csv:2:", "1 stations"}},
      {header + "0, 1, 2, 3, 0.1, 0\n0.5, 1, 2, 3, 0.1, 0\n",
       {"blade.csv:3:", "column 1 (span_fraction)", "the last station must be 1"}},
      {header + "0, 1, 2, 3, 0.1, 0\n1, 1, 0, 3, 0.1, 0\n",
       {"blade.csv:3:", "column 3 (flatwise_stiffness)", "must be positive"}},
      {header + "0, 1, 2, 3, 0.1, 0\n1, nan, 2, 3, 0.1, 0\n",
       {"blade.csv:3:", "column 2 (mass_per_length)", "not a finite number"}},
      {"span_fraction,mass_per_length\n0,1\n1,1\n", {"blade.csv:1:", "no column"}},
      {std::string("\x7f"
                   "ELF\0\0",
                   6),
       {"blade.csv", "not a text CSV"}}};
  for (const auto& [table, expected] : cases) {
    std::ofstream(dir_ / "blade.csv", std::ios::binary) << table;
    expect_bad_setting(run_config(config.string(), {}), expected, out());
  }
  std::ofstream(dir_ / "blade.csv") << header << "0, 1, 2, 3, 0.1, 0\n1, 1, 2, 3, 0.1, 0\n";
  expect_bad_setting(run_config(config.string(), {"beam.density=8000"}),
                     {"beam.density must not be set as well"}, out());
}

TEST_F(CliErrors, NodesAndModesOutOfRange) {
  expect_bad_setting(run_example({"discretization.nodes=4"}),
                     {"discretization.nodes = 4", "at least 5"}, out());
  expect_bad_setting(run_example({"discretization.nodes=100000"}),
                     {"discretization.nodes", "at most"}, out());
  expect_bad_setting(run_example({"discretization.method=assumed-modes", "discretization.modes=0"}),
                     {"discretization.modes = 0", "between 1 and 40"}, out());
  expect_bad_setting(
      run_example({"discretization.method=assumed-modes", "discretization.modes=41"}),
      {"discretization.modes = 41", "between 1 and 40"}, out());
}

TEST_F(CliErrors, UnknownMethod) {
  expect_bad_setting(
      run_example({"discretization.method=spectral"}),
      {"discretization.method = \"spectral\"", "\"finite-difference\", \"assumed-modes\""}, out());
}

TEST_F(CliErrors, StepAboveTheStabilityBoundGivesTheBound) {
  const CliResult result = run_example({"time.step=0.01"});
  expect_bad_setting(result, {"time.step = 0.01 s", "stability bound"}, out());
  // The bound is a number in seconds, below the step asked for.
  const std::size_t at = result.error.find("stability bound ");
  ASSERT_NE(at, std::string::npos);
  const double bound = std::strtod(result.error.c_str() + at + 16, nullptr);
  EXPECT_GT(bound, 0.0);
  EXPECT_LT(bound, 0.01);
}

TEST_F(CliErrors, EndTimeNotPositive) {
  for (const std::string value : {"0", "-1"}) {
    expect_bad_setting(run_example({"time.end=" + value}), {"time.end", "positive duration"},
                       out());
  }
}

TEST_F(CliErrors, MoreStepsThanARunMayTake) {
  // A very stiff beam: the automatic step follows the stability bound down to ~1e-149 s
  // (this once overflowed the step count into a single 1 s step and a "diverged" run).
  expect_bad_setting(run_example({"beam.youngs_modulus=1e300"}),
                     {"time.end = 1 s needs", "steps of the automatic step", "1e+10", "[beam]"},
                     out());
  expect_bad_setting(run_example({"time.end=1e300"}), {"time.end = 1e+300 s needs", "1e+10"},
                     out());
  expect_bad_setting(run_example({"time.end=1e12"}), {"time.end = 1e+12 s needs", "1e+10"}, out());
  expect_bad_setting(run_example({"time.end=1e300", "time.step=1e-4"}),
                     {"time.end / time.step", "1e+304 steps", "1e+10"}, out());
}

TEST_F(CliErrors, OutputIntervalShorterThanTheStep) {
  expect_bad_setting(run_example({"time.step=1e-4", "time.output_interval=1e-5"}),
                     {"time.output_interval", "shorter than the step"}, out());
}

TEST_F(CliErrors, MalformedSet) {
  expect_bad_setting(run_example({"beam.length"}), {"--set \"beam.length\"", "section.key=value"},
                     out());
  expect_bad_setting(run_example({"beamlength=2"}), {"beamlength", "section.key"}, out());
  expect_bad_setting(run_example({"beam.length="}), {"--set beam.length", "not a valid value"},
                     out());
  expect_bad_setting(run_example({"beam.length=[1,"}), {"--set beam.length", "not a valid value"},
                     out());
  expect_bad_setting(run_example({"beam.lenght=2"}),
                     {"beam.lenght", "did you mean \"beam.length\""}, out());
  expect_bad_setting(run_example({"beam.length=abc"}), {"beam.length", "expected a number"}, out());
}

TEST_F(CliErrors, UnknownCommandLineOption) {
  const CliResult result = run({"run", kExamples + "open_loop.toml", "--bogus"});
  EXPECT_EQ(result.status, 2) << result.error;
  EXPECT_NE(result.error.find("--bogus"), std::string::npos) << result.error;
}

TEST_F(CliErrors, OutputDirectoryHoldingResultsNeedsOverwrite) {
  ASSERT_EQ(run_example({"time.end=0.01"}).status, 0);
  const std::string timeseries = read_text(out() / "timeseries.csv");
  const std::string summary = read_text(out() / "summary.json");
  const std::string beam = read_text(out() / "beam.csv");

  expect_input_error(run_example({"time.end=0.02"}),
                     {out().string(), "already holds results", "--overwrite"});
  EXPECT_EQ(read_text(out() / "timeseries.csv"), timeseries)
      << "the earlier results must stay as they were";
  EXPECT_EQ(read_text(out() / "summary.json"), summary);
  EXPECT_EQ(read_text(out() / "beam.csv"), beam);

  const CliResult replaced =
      run_config(kExamples + "open_loop.toml", {"time.end=0.02"}, {"--overwrite"});
  ASSERT_EQ(replaced.status, 0) << replaced.error;
  EXPECT_DOUBLE_EQ(read_summary(out())["timing"]["end_time"].get<double>(), 0.02);
}

TEST_F(CliErrors, UnwritableOutputDirectory) {
  // Below a regular file nothing can be created, whoever runs the test.
  write_file("plain_file", "x");
  const fs::path below_file = dir_ / "plain_file" / "results";
  expect_input_error(run({"run", kExamples + "open_loop.toml", "--out", below_file.string()}),
                     {below_file.string(), "cannot be created"});
  expect_input_error(
      run({"run", kExamples + "open_loop.toml", "--out", (dir_ / "plain_file").string()}),
      {"plain_file", "not a directory"});
  if (::geteuid() != 0) {
    fs::create_directory(dir_ / "readonly");
    fs::permissions(dir_ / "readonly", fs::perms::owner_read | fs::perms::owner_exec);
    expect_input_error(
        run({"run", kExamples + "open_loop.toml", "--out", (dir_ / "readonly").string()}),
        {"readonly", "not writable"});
  }
}

// ---- Failed runs: exit status 1, files intact ----------------------------------------------

/// The message names the time; the rows written up to the failure are readable and end
/// at the time at which the summary says the run stopped.
void expect_failed_run(const CliResult& result, const fs::path& out, const std::string& status,
                       const std::vector<std::string>& fragments) {
  EXPECT_EQ(result.status, 1) << result.error;
  EXPECT_EQ(result.error.rfind("rotorbeam: run failed: ", 0), 0u) << result.error;
  EXPECT_NE(result.error.find("t = "), std::string::npos)
      << "the message must give the time: " << result.error;
  for (const std::string& fragment : fragments) {
    EXPECT_NE(result.error.find(fragment), std::string::npos)
        << "no \"" << fragment << "\" in: " << result.error;
  }
  const nlohmann::json summary = read_summary(out);
  ASSERT_TRUE(summary.is_object()) << "summary.json must be complete JSON";
  EXPECT_EQ(summary["status"], status);
  EXPECT_NE(summary["message"].get<std::string>().find("t = "), std::string::npos)
      << summary["message"];
  EXPECT_FALSE(std::filesystem::exists(out / "summary.json.tmp"));
  const std::vector<std::vector<double>> rows = read_timeseries(out / "timeseries.csv");
  const double end_time = summary["timing"]["end_time"].get<double>();
  ASSERT_FALSE(rows.empty()) << "a failed run writes at least the row at its stop";
  EXPECT_EQ(rows.front()[0], 0.0);
  // The CSV prints times to 10 digits.
  EXPECT_NEAR(rows.back()[0], end_time, 1e-9 * std::max(1.0, end_time))
      << "the last row is not at the stop";
}

TEST_F(CliErrors, DeflectionPastTheLimitStopsTheRun) {
  // A hub torque far beyond the example's spins the rotor up within milliseconds, and the
  // lift, growing as θ̇², bends the tip past 0.2 m.
  const CliResult result = run_example({"control.torque=1e6", "limits.tip_deflection=0.2"});
  expect_failed_run(result, out(), "deflection-limit", {"tip deflection", "limit"});
  const nlohmann::json summary = read_summary(out());
  EXPECT_GT(summary["max_tip_deflection"].get<double>(), 0.2);
  // The row at the moment the limit was passed is the last one written, and shows it.
  const std::vector<std::vector<double>> rows = read_timeseries(out() / "timeseries.csv");
  EXPECT_GT(std::abs(rows.back()[7]), 0.2);
}

TEST_F(CliErrors, NonFiniteStateStopsTheRun) {
  // The same spin-up with the limit out of the way: centrifugal stiffening drives the beam's
  // highest frequency past the RK4 bound of the step fixed at the start, and the state blows up.
  const CliResult result = run_example({"control.torque=1e6", "limits.tip_deflection=1e300"});
  expect_failed_run(result, out(), "diverged", {"non-finite", "time.step"});
  const nlohmann::json summary = read_summary(out());
  for (const auto& [name, value] : summary["final_state"].items()) {
    EXPECT_TRUE(value.is_number()) << "final_state." << name << " must be the last finite state";
  }
}

TEST_F(CliErrors, UncontrollableAtZeroAngleOfAttack) {
  const CliResult result = run_config(kExamples + "finite_difference.toml",
                                      {"beam.alpha_deg=0", "control.mode=sdre", "time.end=0.1"});
  expect_failed_run(result, out(), "controller-failed",
                    {"Riccati", "beam.alpha_deg = 0", "not controllable"});
}

TEST_F(CliErrors, SigtermLeavesReadableResults) {
  const pid_t pid = spawn({"run", kExamples + "finite_difference.toml", "--set", "time.end=100",
                           "--out", out().string()});
  ASSERT_GT(pid, 0);
  // Wait until the run is under way (some rows written), at least 1 s, at most 120 s.
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::size_t lines = 0;
  while (elapsed() < 120.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const std::string text = read_text(out() / "timeseries.csv");
    lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    if (lines > 5 && elapsed() >= 1.0) break;
  }
  ASSERT_GT(lines, 5u) << "the run did not start writing rows";
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const CliResult result = wait_for(pid);
  expect_failed_run(result, out(), "interrupted", {"interrupted"});
  const nlohmann::json summary = read_summary(out());
  EXPECT_LT(summary["timing"]["end_time"].get<double>(), 100.0);
  EXPECT_GE(read_timeseries(out() / "timeseries.csv").size(), lines - 1);
}

}  // namespace
