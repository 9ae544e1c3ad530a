// [blade] properties and damping_ratio (docs/configuration.md): the CSV reader's one-line errors
// (file, line, column), the keys a table replaces, and the example's table read into the model.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/section_properties_csv.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/study/run.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

constexpr const char* kHeader =
    "span_fraction,mass_per_length,flatwise_stiffness,edgewise_stiffness,chord,twist_deg\n";

std::string parse_error(const std::string& text) {
  try {
    parse_section_properties_csv(text, "blade.csv");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(SectionPropertiesCsv, ReadsColumnsInAnyOrderWithOptionalOnes) {
  const SectionProperties table = parse_section_properties_csv(
      "\xEF\xBB\xBF# a comment\r\n"
      "chord, twist_deg, span_fraction, mass_per_length, flatwise_stiffness, edgewise_stiffness, "
      "structural_twist_deg, polar_file\r\n"
      "0.1, 0, 0.0, 2.0, 30, 300, 1.0, root.csv\n"
      "\n"
      "0.1, -2, 1.0, 1.0, 10, 100, 2.0, tip.csv  # the tip\n",
      "blade.csv");
  ASSERT_EQ(table.size(), 2u);
  EXPECT_DOUBLE_EQ(table.mass_per_length[0], 2.0);
  EXPECT_DOUBLE_EQ(table.flatwise_stiffness[1], 10.0);
  EXPECT_DOUBLE_EQ(table.edgewise_stiffness[1], 100.0);
  EXPECT_NEAR(table.twist[1], -2.0 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_NEAR(table.structural_twist_at(0.5), 1.5 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_EQ(table.polar_file[1], "tip.csv");
}

TEST(SectionPropertiesCsv, BadTablesNameTheFileLineAndColumn) {
  const std::string row0 = "0, 1, 2, 3, 0.1, 0\n", row1 = "1, 1, 2, 3, 0.1, 0\n";
  const std::pair<std::string, std::string> cases[] = {
      {"", "blade.csv: empty"},
      {std::string("a\0b", 3), "not a text CSV"},
      {"x,y,z\n" + row0, "blade.csv:1: column 1: \"x\" is not a blade-table column"},
      {"span_fraction,mass_per_length\n0,1\n1,1\n",
       "blade.csv:1: the header has no column "
       "flatwise_stiffness"},
      {kHeader + row0, "blade.csv:2: 1 stations"},
      {kHeader + std::string("0.1, 1, 2, 3, 0.1, 0\n") + row1,
       "blade.csv:2: column 1 (span_fraction) = 0.1: the first station must be 0"},
      {kHeader + row0 + "0.9, 1, 2, 3, 0.1, 0\n",
       "blade.csv:3: column 1 (span_fraction) = 0.9: the last station must be 1"},
      {kHeader + row0 + "0.5, 1, 2, 3, 0.1, 0\n0.4, 1, 2, 3, 0.1, 0\n" + row1,
       "blade.csv:4: column 1 (span_fraction) = 0.4: must increase from line 3's 0.5"},
      {kHeader + row0 + "1, 0, 2, 3, 0.1, 0\n",
       "blade.csv:3: column 2 (mass_per_length) = 0: must be positive [kg/m]"},
      {kHeader + row0 + "1, 1, -2, 3, 0.1, 0\n",
       "blade.csv:3: column 3 (flatwise_stiffness) = -2: must be positive"},
      {kHeader + row0 + "1, 1, 2, nan, 0.1, 0\n",
       "blade.csv:3: column 4 (edgewise_stiffness) = \"nan\" is not a finite number"},
      {kHeader + row0 + "1, 1, 2, 3, 0.1\n", "blade.csv:3: 5 columns, expected 6"},
      {kHeader + row0 + "1, 1, 2, 3, abc, 0\n", "blade.csv:3: column 5 (chord) = \"abc\""},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = parse_error(text);
    EXPECT_NE(message.find(expected), std::string::npos) << "text:\n"
                                                         << text << "\nmessage: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  try {
    read_section_properties_csv("/nonexistent/blade.csv");
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("/nonexistent/blade.csv: the blade properties file "
                        "does not exist"),
              std::string::npos);
  }
}

class BladeKeys : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("rotorbeam_blade_keys_" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(folder_ / name) << text;
    return (folder_ / name).string();
  }
  std::string error_of(const std::string& toml) {
    try {
      load_run_config(write("case.toml", toml));
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  }
  std::filesystem::path folder_;
};

TEST_F(BladeKeys, ATableReplacesTheUniformBeamsKeys) {
  write("blade.csv", std::string(kHeader) + "0, 2, 30, 300, 0.05, 0\n1, 1, 10, 100, 0.05, -3\n");
  const RunConfig config = load_run_config(
      write("case.toml", "[blade]\nproperties = \"blade.csv\"\ndamping_ratio = 0.02\n"));
  ASSERT_TRUE(config.parameters.sections);
  EXPECT_DOUBLE_EQ(config.parameters.mass_per_length(), 1.5);  // the span mean
  EXPECT_DOUBLE_EQ(config.parameters.chord, 0.05);
  EXPECT_NEAR(config.discretization.blade_element.twist, -3.0 * 3.14159265358979323846 / 180.0,
              1e-15);
  EXPECT_DOUBLE_EQ(config.parameters.damping_ratio, 0.02);
  EXPECT_EQ(config.to_json()["blade"]["properties"], "blade.csv");
  for (const char* key :
       {"beam.density = 8000", "beam.area = 1e-4", "beam.area_moment = 1e-10",
        "beam.youngs_modulus = 7e10", "beam.chord = 0.03", "rotor.twist_deg = -2"}) {
    const std::string text = std::string(key);
    const std::string section = text.substr(0, text.find('.'));
    const std::string message = error_of("[blade]\nproperties = \"blade.csv\"\n[" + section +
                                         "]\n" + text.substr(text.find('.') + 1) + "\n");
    EXPECT_NE(message.find(text.substr(0, text.find(' ')) + " must not be set as well"),
              std::string::npos)
        << message;
  }
}

// A chord or twist that varies otherwise, or polars per station, reach the blade element as
// sections along the span (docs/model.md (D105)–(D107)); the flat plate refuses them.
TEST_F(BladeKeys, AVaryingChordTwistOrPolarBecomesTheBladeElementsSections) {
  write("chord.csv", std::string(kHeader) + "0, 2, 30, 300, 0.05, 0\n1, 1, 10, 100, 0.03, 0\n");
  const RunConfig tapered =
      load_run_config(write("tapered.toml", "[blade]\nproperties = \"chord.csv\"\n"));
  const SpanwiseSections& sections = tapered.discretization.blade_element.sections;
  ASSERT_EQ(sections.size(), 2u);
  EXPECT_EQ(sections.chord, (std::vector<double>{0.05, 0.03}));
  EXPECT_EQ(sections.twist, (std::vector<double>{0.0, 0.0}));
  EXPECT_TRUE(sections.polars.empty());
  EXPECT_DOUBLE_EQ(tapered.parameters.chord, 0.04);  // the span mean
  EXPECT_EQ(tapered.discretization.blade_element.twist, 0.0);
  write("twist.csv", std::string(kHeader) + "0, 2, 30, 300, 0.05, 1\n1, 1, 10, 100, 0.05, 0\n");
  const RunConfig twisted =
      load_run_config(write("twisted.toml", "[blade]\nproperties = \"twist.csv\"\n"));
  ASSERT_EQ(twisted.discretization.blade_element.sections.size(), 2u);
  EXPECT_NEAR(twisted.discretization.blade_element.sections.twist[0],
              3.14159265358979323846 / 180.0, 1e-15);
  // Polars per station, relative to the table.
  write("naca.csv", "alpha_deg,cl,cd\n-20,-1.2,0.1\n0,0,0.01\n20,1.2,0.1\n");
  write("flat.csv", "alpha_deg,cl,cd\n-20,-2,0.1\n0,0,0.01\n20,2,0.1\n");
  const std::string polar_header =
      "span_fraction,mass_per_length,flatwise_stiffness,edgewise_stiffness,chord,twist_deg,"
      "polar_file\n";
  write("polars.csv", polar_header +
                          "0, 2, 30, 300, 0.05, 0, naca.csv\n1, 1, 10, 100, 0.05, "
                          "0, flat.csv\n");
  const RunConfig with_polars =
      load_run_config(write("polars.toml", "[blade]\nproperties = \"polars.csv\"\n"));
  const auto& polars = with_polars.discretization.blade_element.sections.polars;
  ASSERT_EQ(polars.size(), 2u);
  EXPECT_NEAR(polars[0]->coefficients(10.0 * 3.14159265358979323846 / 180.0).lift, 0.6, 1e-12);
  EXPECT_NEAR(polars[1]->coefficients(10.0 * 3.14159265358979323846 / 180.0).lift, 1.0, 1e-12);
  EXPECT_NE(error_of("[blade]\nproperties = \"chord.csv\"\n[aerodynamics]\nmodel = "
                     "\"flat-plate\"\n")
                .find("needs aerodynamics.model = \"blade-element\""),
            std::string::npos);
  write("nopolar.csv", polar_header +
                           "0, 2, 30, 300, 0.05, 0, absent.csv\n1, 1, 10, 100, "
                           "0.05, 0, flat.csv\n");
  EXPECT_NE(error_of("[blade]\nproperties = \"nopolar.csv\"\n").find("absent.csv"),
            std::string::npos);
}

TEST_F(BladeKeys, RefusesBadFiles) {
  write("linear.csv", std::string(kHeader) + "0, 2, 30, 300, 0.05, 0\n1, 1, 10, 100, 0.05, -2\n");
  EXPECT_NE(error_of("[blade]\nproperties = \"linear.csv\"\n[aerodynamics]\nmodel = "
                     "\"flat-plate\"\n")
                .find("needs aerodynamics.model"),
            std::string::npos);
  EXPECT_NE(error_of("[blade]\nproperties = \"missing.csv\"\n")
                .find("missing.csv: the blade "
                      "properties file does not "
                      "exist"),
            std::string::npos);
  write("bad.csv", std::string(kHeader) + "0, 2, 30, 300, 0.05, 0\n1, -1, 10, 100, 0.05, 0\n");
  EXPECT_NE(error_of("[blade]\nproperties = \"bad.csv\"\n").find("bad.csv:3: column 2"),
            std::string::npos);
  EXPECT_NE(error_of("[blade]\ndamping_ratio = -0.1\n").find("blade.damping_ratio"),
            std::string::npos);
  EXPECT_NE(error_of("[blade]\ndamping_ratio = 1.5\n").find("blade.damping_ratio"),
            std::string::npos);
}

TEST(BladeExample, TaperedStripParses) {
  const RunConfig config = load_run_config(std::filesystem::path(ROTORBEAM_SOURCE_DIR) /
                                           "examples" / "blades" / "tapered_strip.toml");
  ASSERT_TRUE(config.parameters.sections);
  EXPECT_EQ(config.parameters.sections->size(), 11u);
  EXPECT_TRUE(config.warnings.empty());
}

// A table that describes the uniform blade is the uniform blade: a closed loop (the SDRE on the
// new configuration's model: stiffening, blade elements with BEMT) follows the same trajectory
// to round-off, with either discretization. The direct Riccati solve makes the gain a function
// of the matrices alone; Newton's warm starts accept any start within the 1e-12 residual
// tolerance, so a round-off difference in A can flip that choice (measured: 1e-7 apart then).
// 200 steps of a fast closed loop grow the round-off to about 2e-12 (measured), hence 1e-11 on
// the states (the torque, a gain times a small tracking error, loses more digits).
TEST_F(BladeKeys, UniformTableRunsTheUniformBladesClosedLoop) {
  const Parameters p;  // the uniform keys' defaults
  char rows[256];
  std::snprintf(rows, sizeof rows,
                "0, %.17g, %.17g, %.17g, %.17g, 0\n1, %.17g, %.17g, %.17g, %.17g, 0\n",
                p.mass_per_length(), p.bending_stiffness(), 10 * p.bending_stiffness(), p.chord,
                p.mass_per_length(), p.bending_stiffness(), 10 * p.bending_stiffness(), p.chord);
  write("uniform.csv", std::string(kHeader) + rows);
  for (const char* method : {"finite-difference", "assumed-modes"}) {
    SCOPED_TRACE(method);
    const std::string common =
        std::string("[control]\nmode = \"sdre\"\nomega_ref = 80.0\nriccati = \"direct\"\n") +
        "[time]\nend = 0.02\nstep = 1e-4\n[discretization]\nmethod = \"" + method +
        "\"\nmodes = 2\n";
    const RunConfig keys = load_run_config(write("keys.toml", common));
    const RunConfig table =
        load_run_config(write("table.toml", common + "[blade]\nproperties = \"uniform.csv\"\n"));
    ASSERT_TRUE(table.parameters.sections);
    testing::HubTrace trace_keys, trace_table;
    const auto run = [](const RunConfig& config, testing::HubTrace& trace) {
      const auto plant = make_discretization(config.parameters, config.discretization);
      const auto controller = make_controller(config, *plant, {});
      const RunOutcome outcome = run_case(config, *plant, *controller, trace);
      EXPECT_TRUE(outcome.simulation.ok()) << outcome.simulation.message;
      std::vector<double> end;
      for (const char* name : {"h", "hdot", "theta", "thetadot", "tip_deflection", "tip_velocity"})
        end.push_back(outcome.summary["final_state"][name].get<double>());
      return end;
    };
    const std::vector<double> end_keys = run(keys, trace_keys), end_table = run(table, trace_table);
    ASSERT_EQ(trace_keys.time.size(), trace_table.time.size());
    ASSERT_GT(trace_keys.speed.back(), 1.0);  // the controller has spun the hub up
    for (std::size_t i = 0; i < trace_keys.time.size(); ++i) {
      EXPECT_NEAR(trace_table.speed[i], trace_keys.speed[i],
                  1e-11 * std::max(1.0, std::abs(trace_keys.speed[i])));
      EXPECT_NEAR(trace_table.climb_rate[i], trace_keys.climb_rate[i], 1e-11);
    }
    ASSERT_EQ(end_keys.size(), end_table.size());
    double norm = 0.0, difference = 0.0;
    for (std::size_t i = 0; i < end_keys.size(); ++i) {
      norm = std::max(norm, std::abs(end_keys[i]));
      difference = std::max(difference, std::abs(end_table[i] - end_keys[i]));
    }
    EXPECT_LE(difference, 1e-11 * norm);
  }
}

}  // namespace
}  // namespace rotorbeam
