// Unit tests of the configuration parser and validator (config.hpp): every key is read,
// reaches its option and comes back out of to_json; every key refuses a wrong type; each
// rule between keys has its message naming the key.

#include "rotorbeam/config/config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/finite_difference_beam.hpp"

namespace rotorbeam {
namespace {

/// The InputError message of parsing `text` with `overrides` ("" if it parses).
std::string input_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_run_config(text, "test.toml", overrides);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

void expect_error(const std::string& text, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& fragments) {
  const std::string message = input_error(text, overrides);
  ASSERT_FALSE(message.empty()) << "accepted: " << text
                                << (overrides.empty() ? "" : " --set " + overrides[0]);
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  for (const std::string& fragment : fragments) {
    EXPECT_NE(message.find(fragment), std::string::npos)
        << "no \"" << fragment << "\" in: " << message;
  }
}

nlohmann::json at_key(const nlohmann::json& j, const std::string& key) {
  nlohmann::json node = j;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.');; dot = key.find('.', start)) {
    node = node.at(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

// A valid value for every key, different from its default where there is a choice, and
// what to_json() gives back for it.
const std::map<std::string, std::pair<std::string, nlohmann::json>>& valid_values() {
  static const std::map<std::string, std::pair<std::string, nlohmann::json>> values = {
      {"aerodynamics.drag0", {"0.02", 0.02}},
      {"blade.damping_ratio", {"0.02", 0.02}},
      {"blade.properties",
       {std::string(ROTORBEAM_SOURCE_DIR) + "/tests/data/uniform_blade.csv",
        std::string(ROTORBEAM_SOURCE_DIR) + "/tests/data/uniform_blade.csv"}},
      {"aerodynamics.drag1", {"0.1", 0.1}},
      {"aerodynamics.drag2", {"2", 2.0}},
      {"aerodynamics.inflow", {"uniform", "uniform"}},
      {"aerodynamics.lift_slope", {"6", 6.0}},
      {"aerodynamics.model", {"flat-plate", "flat-plate"}},
      {"aerodynamics.polar", {"table", "table"}},
      {"aerodynamics.polar_file", {"polar.csv", "polar.csv"}},
      {"aerodynamics.root_loss", {"true", true}},
      {"aerodynamics.tip_loss", {"false", false}},
      {"aerodynamics.zero_lift_angle_deg", {"-2", -2.0}},
      {"rotor.blades", {"3", 3}},
      {"rotor.twist_deg", {"-8", -8.0}},
      {"beam.alpha_deg", {"3", 3.0}},
      {"beam.area", {"1e-4", 1e-4}},
      {"beam.area_moment", {"1.3e-10", 1.3e-10}},
      {"beam.centrifugal_stiffening", {"false", false}},
      {"beam.chord", {"0.03", 0.03}},
      {"beam.density", {"7000", 7000.0}},
      {"beam.length", {"0.9", 0.9}},
      {"beam.youngs_modulus", {"2e11", 2e11}},
      {"control.beam_weighting", {"integral", "integral"}},
      {"control.climb_end", {"2.5", 2.5}},
      {"control.climb_rate_ref", {"0.5", 0.5}},
      {"control.climb_start", {"1", 1.0}},
      {"control.final_time", {"1.5", 1.5}},
      {"control.horizon", {"0.25", 0.25}},
      {"control.q_final_scale", {"3", 3.0}},
      {"control.schedule_speeds", {"[10, 40, 80]", nlohmann::json::array({10.0, 40.0, 80.0})}},
      {"control.export_riccati_at", {"[0, 0.5]", nlohmann::json::array({0.0, 0.5})}},
      {"control.force", {"1.5", 1.5}},
      {"control.inputs", {"force+torque", "force+torque"}},
      {"control.mode", {"sdre", "sdre"}},
      {"control.model.method", {"assumed-modes", "assumed-modes"}},
      {"control.model.modes", {"3", 3}},
      {"control.model.nodes", {"11", 11}},
      {"control.omega_ref", {"60", 60.0}},
      {"control.pd_kd", {"90", 90.0}},
      {"control.pd_kp", {"2500", 2500.0}},
      {"control.q_angle", {"1", 1.0}},
      {"control.q_climb_rate", {"2", 2.0}},
      {"control.q_deflection", {"3", 3.0}},
      {"control.q_deflection_rate", {"4", 4.0}},
      {"control.q_height", {"5", 5.0}},
      {"control.q_speed", {"6", 6.0}},
      {"control.r_force", {"7", 7.0}},
      {"control.r_torque", {"8", 8.0}},
      {"control.ramp_time", {"0.5", 0.5}},
      {"control.rate_hz", {"500", 500.0}},
      {"control.riccati", {"direct", "direct"}},
      {"control.sdc", {"jacobian", "jacobian"}},
      {"control.torque", {"0.25", 0.25}},
      {"control.torque_limit", {"10", 10.0}},
      {"discretization.method", {"assumed-modes", "assumed-modes"}},
      {"discretization.modes", {"4", 4}},
      {"discretization.nodes", {"31", 31}},
      {"discretization.tip_load_points", {"10", 10}},
      {"environment.air_density", {"1.0", 1.0}},
      {"environment.gravity", {"9.8", 9.8}},
      {"hub.inertia", {"0.01", 0.01}},
      {"hub.mass", {"2", 2.0}},
      {"hub.motion", {"prescribed", "prescribed"}},
      {"hub.radius", {"0.05", 0.05}},
      {"hub.speed_file", {"spin.csv", "spin.csv"}},
      {"hub.spin_up_speed", {"50", 50.0}},
      {"hub.spin_up_time", {"2", 2.0}},
      {"initial.angle_deg", {"90", 90.0}},
      {"initial.angular_velocity", {"10", 10.0}},
      {"initial.climb_rate", {"0.5", 0.5}},
      {"initial.height", {"1", 1.0}},
      {"initial.tip_deflection", {"-0.05", -0.05}},
      {"limits.tip_deflection", {"0.5", 0.5}},
      {"time.end", {"2", 2.0}},
      {"time.atol", {"1e-10", 1e-10}},
      {"time.integrator", {"rk4", "rk4"}},
      {"time.output_interval", {"0.002", 0.002}},
      {"time.rtol", {"1e-8", 1e-8}},
      {"time.step", {"1e-4", 1e-4}},
  };
  return values;
}

TEST(Config, EveryKeyIsCoveredByThisTest) {
  std::set<std::string> known;
  for (const ConfigKey& entry : config_keys()) {
    known.insert(entry.key);
    EXPECT_TRUE(valid_values().count(entry.key)) << entry.key << ": add it to valid_values()";
  }
  for (const auto& [key, value] : valid_values())
    EXPECT_TRUE(known.count(key)) << key << " is not a key";
}

/// The part of "section.key" before the last dot.
std::string section_of(const std::string& key) { return key.substr(0, key.rfind('.')); }
/// The part after it.
std::string name_of(const std::string& key) { return key.substr(key.rfind('.') + 1); }

TEST(Config, TableHoldsEachKeyOnceWithItsSectionAndDescription) {
  std::set<std::string> keys;
  for (const ConfigKey& entry : config_keys()) {
    SCOPED_TRACE(entry.key);
    EXPECT_TRUE(keys.insert(entry.key).second) << "twice in the table";
    EXPECT_NE(entry.key.find('.'), std::string::npos) << "no section";
    EXPECT_FALSE(entry.description.empty());
    EXPECT_EQ(entry.description.find('\n'), std::string::npos) << "one line";
  }
  // known_config_keys() is the same list, in alphabetical order.
  EXPECT_EQ(known_config_keys(), std::vector<std::string>(keys.begin(), keys.end()));
}

TEST(Config, TableDefaultsAreTheDefaults) {
  const nlohmann::json defaults = parse_run_config("", "test.toml").to_json();
  for (const ConfigKey& entry : config_keys()) {
    SCOPED_TRACE(entry.key);
    if (entry.default_toml.empty()) {
      // It depends on other keys: the description says what it is.
      EXPECT_NE(entry.description.find("default"), std::string::npos) << entry.description;
      continue;
    }
    const nlohmann::json expected = at_key(defaults, entry.key);
    for (const RunConfig& config :
         {parse_run_config("", "test.toml", {entry.key + "=" + entry.default_toml}),
          parse_run_config("[" + section_of(entry.key) + "]\n" + name_of(entry.key) + " = " +
                               entry.default_toml + "\n",
                           "test.toml")}) {
      const nlohmann::json got = at_key(config.to_json(), entry.key);
      if (expected.is_number_float()) {
        ASSERT_TRUE(got.is_number());
        EXPECT_NEAR(got.get<double>(), expected.get<double>(),
                    1e-15 * std::abs(expected.get<double>()));
      } else {
        EXPECT_EQ(got, expected);
      }
    }
  }
}

// The settings that pin the paper's flat plate for a test of one key alone: a new configuration
// has blade elements, which use the polar keys (polar = "table" needs a polar_file) and need
// air for their inflow. None for aerodynamics.model itself.
std::vector<std::string> flat_plate_unless(const std::string& key) {
  if (key == "aerodynamics.model") return {};
  return {"aerodynamics.model=flat-plate"};
}

std::vector<std::string> with(std::vector<std::string> settings, const std::string& setting) {
  settings.push_back(setting);
  return settings;
}

TEST(Config, EveryChoiceTakesEachOfItsNamesAndNoOther) {
  int choices = 0;
  for (const ConfigKey& entry : config_keys()) {
    if (entry.allowed.empty()) continue;
    SCOPED_TRACE(entry.key);
    ++choices;
    std::string list;
    // The modes that need more: a speed grid (lqr-scheduled), a horizon (finite-horizon).
    std::vector<std::string> settings = flat_plate_unless(entry.key);
    if (entry.key == "control.mode")
      settings.insert(settings.end(), {"control.schedule_speeds=[80]", "control.horizon=1"});
    for (const std::string& name : entry.allowed) {
      EXPECT_EQ(
          at_key(
              parse_run_config("", "test.toml", with(settings, entry.key + "=" + name)).to_json(),
              entry.key),
          name);
      list += (list.empty() ? "\"" : ", \"") + name + "\"";
    }
    EXPECT_EQ(input_error("", {entry.key + "=nothing-of-the-kind"}),
              entry.key + " = \"nothing-of-the-kind\": unknown; allowed: " + list);
    if (!entry.default_toml.empty()) {
      const std::string name =
          entry.default_toml.substr(1, entry.default_toml.size() - 2);  // "name"
      EXPECT_EQ(std::count(entry.allowed.begin(), entry.allowed.end(), name), 1)
          << entry.default_toml;
    }
  }
  EXPECT_EQ(choices, 12);  // aerodynamics.inflow, aerodynamics.polar and hub.motion among them
}

// The "Sections" table of docs/configuration.md: one row per section, "| `[section]` | ... |",
// whose keys are the bare names in backquotes (values are quoted: `"sdre"`).
std::map<std::string, std::set<std::string>> documented_configuration_keys() {
  std::ifstream page(std::filesystem::path(ROTORBEAM_SOURCE_DIR) / "docs" / "configuration.md");
  std::map<std::string, std::set<std::string>> keys;
  bool in_configuration = false;
  for (std::string line; std::getline(page, line);) {
    if (line.rfind("#", 0) == 0) {
      in_configuration = line == "## Sections";
      continue;
    }
    if (!in_configuration || line.rfind("| `[", 0) != 0) continue;
    const std::size_t close = line.find("]`");
    if (close == std::string::npos) continue;
    std::set<std::string>& names = keys[line.substr(4, close - 4)];
    const std::string cells = line.substr(close + 2);
    for (std::size_t open = cells.find('`'); open != std::string::npos;) {
      const std::size_t end = cells.find('`', open + 1);
      if (end == std::string::npos) break;
      const std::string word = cells.substr(open + 1, end - open - 1);
      if (!word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
            return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
          })) {
        names.insert(word);
      }
      open = cells.find('`', end + 1);
    }
  }
  return keys;
}

TEST(Config, ConfigurationPageListsTheKeysOfTheTable) {
  std::map<std::string, std::set<std::string>> table;
  for (const ConfigKey& entry : config_keys())
    table[section_of(entry.key)].insert(name_of(entry.key));
  const std::map<std::string, std::set<std::string>> documented = documented_configuration_keys();
  ASSERT_FALSE(documented.empty()) << "no Sections table in docs/configuration.md";
  std::set<std::string> sections;
  for (const auto& [section, names] : table) sections.insert(section);
  for (const auto& [section, names] : documented) sections.insert(section);
  for (const std::string& section : sections) {
    SCOPED_TRACE("[" + section + "]");
    const std::set<std::string> in_table =
        table.count(section) ? table.at(section) : std::set<std::string>{};
    const std::set<std::string> in_page =
        documented.count(section) ? documented.at(section) : std::set<std::string>{};
    for (const std::string& name : in_table) {
      EXPECT_TRUE(in_page.count(name))
          << section << "." << name << " is not in docs/configuration.md's table";
    }
    for (const std::string& name : in_page) {
      EXPECT_TRUE(in_table.count(name))
          << "docs/configuration.md lists " << section << "." << name << ", which is not a key";
    }
  }
}

TEST(Config, EveryKeyReachesItsOptionAndComesBackInToJson) {
  for (const auto& [key, value] : valid_values()) {
    SCOPED_TRACE(key);
    const RunConfig from_set =
        parse_run_config("", "test.toml", with(flat_plate_unless(key), key + "=" + value.first));
    const nlohmann::json got = at_key(from_set.to_json(), key);
    if (value.second.is_number_float()) {
      EXPECT_NEAR(got.get<double>(), value.second.get<double>(),
                  1e-12 * std::abs(value.second.get<double>()));
    } else {
      EXPECT_EQ(got, value.second);
    }
    // The same from the file, as section + key.
    const std::size_t dot = key.rfind('.');
    const std::string text = value.second.is_string() ? "\"" + value.first + "\"" : value.first;
    const RunConfig from_file = parse_run_config(
        "[" + key.substr(0, dot) + "]\n" + key.substr(dot + 1) + " = " + text + "\n", "test.toml",
        flat_plate_unless(key));
    EXPECT_EQ(from_file.to_json(), from_set.to_json());
  }
}

TEST(Config, EveryKeyRefusesAWrongType) {
  for (const std::string& key : known_config_keys()) {
    SCOPED_TRACE(key);
    const bool boolean = valid_values().at(key).second.is_boolean();
    if (boolean) {
      expect_error("", {key + "=1"}, {key, "expected true or false, got an integer"});
    } else {
      expect_error("", {key + "=true"}, {key, "got a boolean"});
    }
    const std::size_t dot = key.rfind('.');
    expect_error("[" + key.substr(0, dot) + "]\n" + key.substr(dot + 1) + " = 1979-05-27\n", {},
                 {"test.toml:2: ", key, "a date or time"});
  }
}

TEST(Config, EmptyConfigurationGivesTheDefaults) {
  const RunConfig config = parse_run_config("", "test.toml");
  EXPECT_EQ(config.discretization.method, DiscretizationMethod::finite_difference);
  EXPECT_EQ(config.discretization.nodes, 21);
  EXPECT_EQ(config.control.mode, ControlMode::open_loop);
  // A new model is a rotor engineer's: stiffened, blade elements with BEMT and tip loss.
  EXPECT_TRUE(config.parameters.centrifugal_stiffening);
  EXPECT_EQ(config.discretization.aerodynamics, AerodynamicsKind::blade_element);
  EXPECT_EQ(config.discretization.blade_element.inflow, InflowKind::bem);
  EXPECT_TRUE(config.discretization.blade_element.tip_loss);
  EXPECT_EQ(config.discretization.blade_element.num_blades, 1);
  EXPECT_EQ(config.deflection_limit, 0.0);
  EXPECT_TRUE(config.warnings.empty());
  EXPECT_DOUBLE_EQ(at_key(config.to_json(), "limits.tip_deflection").get<double>(), 1.0);
}

TEST(Config, SyntaxErrorGivesLineAndColumn) {
  expect_error("[beam]\nlength = 1.0\nchord = = 2\n", {}, {"test.toml:3:", "TOML syntax error"});
  expect_error("[beam\n", {}, {"test.toml:1:", "TOML syntax error"});
  expect_error("[beam]\nlength = 1\nlength = 2\n", {}, {"test.toml:3:"});
}

TEST(Config, UnknownKeysAndSectionsSuggestTheNearest) {
  expect_error("[beam]\nlenght = 1\n", {},
               {"test.toml:2: ", "unknown key \"beam.lenght\"", "\"beam.length\""});
  expect_error("[hub]\nlength = 1\n", {}, {"\"hub.length\"", "did you mean \"beam.length\""});
  expect_error("[control.model]\nnode = 11\n", {}, {"did you mean \"control.model.nodes\""});
  expect_error("[bema]\nlength = 1\n", {}, {"unknown section [bema]", "did you mean [beam]"});
  expect_error("[control.modle]\nnodes = 11\n", {},
               {"unknown section [control.modle]", "[control.model]"});
  expect_error("beam = 1\n", {}, {"\"beam\" is a section", "[beam]"});
  expect_error("[[beam]]\nlength = 1\n", {}, {"\"beam\" is a section"});
  expect_error("", {"beam.lenght=1"}, {"--set", "\"beam.lenght\"", "did you mean \"beam.length\""});
}

TEST(Config, MalformedSetIsRefused) {
  expect_error("", {"beam.length"}, {"--set \"beam.length\"", "section.key=value"});
  expect_error("", {"=1"}, {"section.key=value"});
  expect_error("", {"length=1"}, {"section.key", "did you mean \"beam.length\""});
  expect_error("", {".beam.length=1"}, {"section.key"});
  expect_error("", {"beam..length=1"}, {"section.key"});
  expect_error("", {"beam.length="}, {"--set beam.length", "not a valid value"});
  expect_error("", {"beam.length=[1,"}, {"--set beam.length", "not a valid value"});
  expect_error("", {"beam.length=1\nbeam.area=2"}, {"--set beam.length", "not a valid value"});
  expect_error("", {"beam.length=1\n[x]"}, {"--set beam.length", "not a valid value"});
  expect_error("", {"beam.length=abc"}, {"beam.length", "expected a number", "\"abc\""});
  expect_error("control = 5\n", {"control.mode=sdre"},
               {"--set control.mode", "\"control\" is not a section"});
}

TEST(Config, SetTakesTomlValuesAndBareWords) {
  const RunConfig config =
      parse_run_config("[beam]\nlength = 2.0\n", "test.toml",
                       {"beam.length=1.5", "discretization.method=assumed-modes",
                        "control.mode=\"sdre\"", "control.export_riccati_at=0.25"});
  EXPECT_DOUBLE_EQ(config.parameters.length, 1.5);  // --set wins over the file
  EXPECT_EQ(config.discretization.method, DiscretizationMethod::assumed_modes);
  EXPECT_EQ(config.control.mode, ControlMode::sdre);
  EXPECT_EQ(config.control.export_riccati_at, std::vector<double>{0.25});
  const RunConfig spaced =
      parse_run_config("", "t", {" beam.length = 1.25 ", "discretization.method = assumed-modes "});
  EXPECT_DOUBLE_EQ(spaced.parameters.length, 1.25);
  EXPECT_EQ(spaced.discretization.method, DiscretizationMethod::assumed_modes);
}

// toml++ 3.3.0 has undefined behaviour (tomlplusplus issue #190, found by the fuzzer) when
// it meets a non-ASCII character where whitespace may stand; parse_run_config refuses those
// characters outside comments, and keeps them in comments.
TEST(Config, NonAsciiOnlyInComments) {
  expect_error("s = \"\"\"\\\n\xc2\xa7\"\"\"\n", {}, {"test.toml:2:1: ", "non-ASCII"});
  expect_error("[control\xca\xa2]\n", {}, {"test.toml:1:9: ", "non-ASCII"});
  expect_error("[beam]\nlength = \xca\xa2\n", {}, {"test.toml:2:10: ", "non-ASCII"});
  expect_error("[beam]\nlength\xc2\xa0= 1\n", {}, {"test.toml:2:7: ", "non-ASCII"});
  expect_error("a = '''\xce\xb8'''\n", {}, {"test.toml:1:8: ", "non-ASCII"});
  expect_error("[control]\nmode = \"sdr\xc3\xa9\"\n", {}, {"test.toml:2:12: ", "non-ASCII"});
  expect_error("[control]\nmode = 'sdr\xc3\xa9'\n", {}, {"test.toml:2:12: ", "non-ASCII"});
  // The fuzzer's second finding: toml++ looks ahead through a value, quotes and all.
  expect_error("area = 9.75e-''''''\x18'\xef\xbb\xbd''\n", {}, {"test.toml:1:22: ", "non-ASCII"});
  // Comments (the examples use θ̇, ρ, …) are fine, after a key or a string too.
  EXPECT_EQ(input_error("# \xce\xb8\xcc\x87 [rad/s]\n[beam] # \xcf\x81 [kg/m^3]\nlength = 1.0 # L "
                        "\xe2\x80\x94 m\n"),
            "");
  EXPECT_EQ(input_error("[control]\nmode = \"sdre\" # \xcf\x89\n"), "");
  // A '#' inside a string starts no comment; quotes inside a comment are text; a multi-line
  // string may end in up to five quotes.
  expect_error("a = \"#\" \xce\xb8\n", {}, {"test.toml:1:9: ", "non-ASCII"});
  expect_error("a = '''#\n''' \xce\xb8\n", {}, {"test.toml:2:5: ", "non-ASCII"});
  EXPECT_EQ(input_error("# it's \"quoted\" \xce\xb8\n"), "");
  expect_error("a = \"\"\"x\"\"\"\"\" # \xce\xb8\n", {}, {"unknown key \"a\""});
  expect_error("a = '''x''''' # \xce\xb8\n", {}, {"unknown key \"a\""});
  expect_error("a = \"x\\\"\" # \xce\xb8\n", {}, {"unknown key \"a\""});
  // A UTF-8 byte-order mark is allowed; --set values are never non-ASCII.
  EXPECT_EQ(input_error("\xef\xbb\xbf[beam]\nlength = 1.0\n"), "");
  expect_error("", {"beam.length=\xca\xa2"}, {"beam.length", "expected a number"});
  expect_error("", {"control.mode=sdr\xc3\xa9"}, {"control.mode", "allowed"});
}

TEST(Config, NumbersMustBeFiniteAndIntegersWhole) {
  expect_error("[beam]\nlength = nan\n", {}, {"test.toml:2: ", "beam.length", "finite"});
  expect_error("", {"beam.length=inf"}, {"beam.length", "finite"});
  expect_error("", {"time.end=-inf"}, {"time.end", "finite"});
  expect_error("", {"discretization.nodes=21.5"}, {"discretization.nodes", "whole number"});
  expect_error("", {"discretization.nodes=9999999999"}, {"discretization.nodes", "out of range"});
}

TEST(Config, PhysicalRanges) {
  for (const std::string key :
       {"beam.youngs_modulus", "beam.area_moment", "beam.density", "beam.area", "beam.length",
        "beam.chord", "hub.mass", "hub.inertia"}) {
    expect_error("", {key + "=0"}, {key, "positive"});
    expect_error("", {key + "=-1"}, {key, "positive"});
  }
  for (const std::string key : {"hub.radius", "environment.gravity", "environment.air_density"}) {
    // The flat plate: ρ_f = 0 switches its air off.
    EXPECT_EQ(input_error("", {"aerodynamics.model=flat-plate", key + "=0"}), "") << key;
    expect_error("", {key + "=-1"}, {key, "zero or positive"});
  }
  // A new configuration's BEMT inflow needs air; without inflow the blade elements do not.
  expect_error("", {"environment.air_density=0"},
               {"environment.air_density = 0", "inflow = \"bem\" needs air", "inflow = \"none\""});
  EXPECT_EQ(input_error("", {"environment.air_density=0", "aerodynamics.inflow=none"}), "");
  expect_error("", {"beam.alpha_deg=90"}, {"beam.alpha_deg = 90:", "between -90 and 90 [deg]"});
  expect_error("", {"beam.alpha_deg=-95"}, {"beam.alpha_deg = -95:"});
  // Small values print as such, not as 0.000000 (std::to_string).
  expect_error("", {"beam.area=-1e-7"}, {"beam.area = -1e-07:", "[m^2]"});
  expect_error("", {"hub.radius=-2.5e-9"}, {"hub.radius = -2.5e-09:", "[m]"});
  expect_error("", {"time.end=-1e-7"}, {"time.end = -1e-07:", "[s]"});
  // In range one by one, out of range together.
  expect_error("", {"beam.youngs_modulus=1e300", "beam.area_moment=1e300"}, {"EI", "out of range"});
  expect_error("", {"beam.density=1e-200", "beam.area=1e-200"}, {"ρA", "out of range"});
}

TEST(Config, FlatPlateWarningOutsideFiveDegrees) {
  const std::string flat_plate = "aerodynamics.model=flat-plate";
  EXPECT_TRUE(parse_run_config("", "t", {flat_plate, "beam.alpha_deg=5"}).warnings.empty());
  const RunConfig config = parse_run_config("", "t", {flat_plate, "beam.alpha_deg=-8"});
  ASSERT_EQ(config.warnings.size(), 1u);
  EXPECT_NE(config.warnings[0].find("beam.alpha_deg = -8"), std::string::npos)
      << config.warnings[0];
}

// The flat plate is one blade (docs/model.md (D74)): a blade count for it is said to be ignored.
TEST(Config, FlatPlateWarnsThatItHasOneBlade) {
  const std::string flat_plate = "aerodynamics.model=flat-plate";
  EXPECT_TRUE(parse_run_config("", "t", {flat_plate, "rotor.blades=1"}).warnings.empty());
  EXPECT_TRUE(parse_run_config("", "t", {"aerodynamics.model=blade-element", "rotor.blades=3"})
                  .warnings.empty());
  const RunConfig config = parse_run_config("", "t", {flat_plate, "rotor.blades=3"});
  ASSERT_EQ(config.warnings.size(), 1u);
  EXPECT_NE(config.warnings[0].find("rotor.blades = 3 is ignored"), std::string::npos)
      << config.warnings[0];
}

TEST(Config, DiscretizationLimits) {
  expect_error("", {"discretization.nodes=4"}, {"discretization.nodes = 4", "at least 5"});
  expect_error("", {"discretization.nodes=1002"}, {"discretization.nodes = 1002", "at most 1001"});
  EXPECT_EQ(input_error("", {"discretization.nodes=5"}), "");
  EXPECT_EQ(input_error("", {"discretization.nodes=1001"}), "");
  expect_error("", {"discretization.method=assumed-modes", "discretization.nodes=1002"},
               {"discretization.nodes = 1002", "at most 1001"});
  // The library refuses it too, without the configuration.
  EXPECT_EQ(FiniteDifferenceBeam::kMaxNodes, 1001);
  try {
    make_discretization(Parameters{},
                        {.method = DiscretizationMethod::finite_difference, .nodes = 1002});
    ADD_FAILURE() << "make_discretization accepted 1002 finite-difference nodes";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("discretization.nodes = 1002"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("at most 1001"), std::string::npos) << error.what();
  }
  EXPECT_NO_THROW(make_discretization(
      Parameters{}, {.method = DiscretizationMethod::finite_difference, .nodes = 1001}));
  expect_error("", {"discretization.modes=0"}, {"discretization.modes = 0", "between 1 and 40"});
  expect_error("", {"discretization.modes=41"}, {"discretization.modes = 41", "between 1 and 40"});
  EXPECT_EQ(input_error("", {"discretization.modes=40"}), "");
  expect_error("", {"discretization.tip_load_points=-1"},
               {"discretization.tip_load_points = -1", "between 0 and 1000"});
  expect_error("", {"discretization.tip_load_points=1001"},
               {"discretization.tip_load_points = 1001", "between 0 and 1000"});
  expect_error("", {"discretization.method=assumed-modes", "discretization.tip_load_points=20"},
               {"discretization.tip_load_points = 20", "applies to finite differences"});
  EXPECT_EQ(input_error("", {"discretization.tip_load_points=1000"}), "");
  expect_error("", {"discretization.method=spectral"},
               {"discretization.method = \"spectral\"", "allowed"});
  expect_error("", {"aerodynamics.model=thin-airfoil"}, {"aerodynamics.model", "\"flat-plate\""});
  expect_error("", {"control.model.nodes=4"}, {"control.model.nodes = 4", "or 0 for the plant's"});
  expect_error("", {"control.model.nodes=2000"}, {"control.model.nodes = 2000"});
  expect_error("", {"control.model.modes=41"},
               {"control.model.modes = 41", "or 0 for the plant's"});
  expect_error("", {"control.model.modes=-1"}, {"control.model.modes = -1"});
  expect_error("", {"control.model.method=x"}, {"control.model.method = \"x\""});
}

TEST(Config, TimeRelations) {
  expect_error("", {"time.end=0"}, {"time.end", "positive"});
  expect_error("", {"time.end=-1"}, {"time.end", "positive"});
  expect_error("", {"time.step=-1e-4"}, {"time.step", "positive"});
  expect_error("", {"time.output_interval=-1"}, {"time.output_interval", "positive"});
  expect_error("", {"time.end=1", "time.output_interval=2"},
               {"time.output_interval = 2 s", "time.end = 1 s"});
  expect_error("", {"time.end=1e6", "time.step=1e-6"}, {"time.end / time.step", "1e+12 steps"});
  expect_error("", {"time.integrator=euler"}, {"time.integrator = \"euler\"", "\"rk4\""});
  // The tolerances of the error-controlled integrators (docs/integrators.md).
  expect_error("", {"time.integrator=implicit", "time.rtol=0"}, {"time.rtol = 0", "(0, 1)"});
  expect_error("", {"time.integrator=adaptive", "time.atol=1"}, {"time.atol = 1", "(0, 1)"});
  expect_error("", {"time.integrator=adaptive", "time.step=1e-5"},
               {"time.step = 1e-05 s", "chooses its own steps"});
  EXPECT_EQ(input_error("", {"time.integrator=implicit", "time.rtol=1e-8"}), "");
  EXPECT_EQ(input_error("", {"time.end=1", "time.output_interval=1"}), "");
}

TEST(Config, ControlRanges) {
  for (const std::string key :
       {"control.q_angle", "control.q_speed", "control.q_deflection", "control.q_deflection_rate",
        "control.q_height", "control.q_climb_rate"}) {
    EXPECT_EQ(input_error("", {key + "=0"}), "") << key;
    expect_error("", {key + "=-1"}, {key + " = -1", "zero or positive"});
  }
  for (const std::string key : {"control.r_torque", "control.r_force"}) {
    expect_error("", {key + "=0"}, {key + " = 0", "positive"});
  }
  for (const std::string key : {"control.pd_kp", "control.pd_kd"}) {  // (D75), any mode
    EXPECT_EQ(input_error("", {key + "=0"}), "") << key;
    expect_error("", {key + "=-1"}, {key + " = -1", "zero or positive"});
  }
  expect_error("", {"control.mode=pid"},
               {"control.mode = \"pid\"", "\"open-loop\", \"sdre\", \"pd\""});
  expect_error("", {"control.inputs=force"}, {"control.inputs", "\"force+torque\""});
  expect_error("", {"control.beam_weighting=x"}, {"control.beam_weighting"});
  expect_error("", {"control.sdc=x"}, {"control.sdc"});
  expect_error("", {"control.riccati=x"}, {"control.riccati"});
  expect_error("", {"control.ramp_time=-1"}, {"control.ramp_time"});
  expect_error("", {"control.rate_hz=-1"}, {"control.rate_hz"});
  expect_error("", {"control.torque_limit=-1"}, {"control.torque_limit"});
  expect_error("", {"control.export_riccati_at=[0, -1]"}, {"control.export_riccati_at"});
  expect_error("", {"control.export_riccati_at=[0, \"a\"]"},
               {"control.export_riccati_at", "expected a number"});
  const RunConfig late = parse_run_config(
      "", "t", {"control.mode=sdre", "time.end=1", "control.export_riccati_at=[0.5, 2]"});
  ASSERT_EQ(late.warnings.size(), 1u);
  EXPECT_NE(late.warnings[0].find("2 s is past time.end"), std::string::npos) << late.warnings[0];
}

TEST(Config, DeflectionLimitAndInitialDeflection) {
  expect_error("", {"limits.tip_deflection=-1"}, {"limits.tip_deflection = -1", "positive"});
  expect_error("", {"limits.tip_deflection=0.01"},
               {"limits.tip_deflection = 0.01 m", "initial tip deflection"});
  expect_error("", {"initial.tip_deflection=-0.2", "limits.tip_deflection=0.1"},
               {"limits.tip_deflection = 0.1 m"});
  expect_error("", {"initial.tip_deflection=1.5"},
               {"initial.tip_deflection = 1.5 m", "beam.length = 1 m"});
  EXPECT_EQ(input_error("", {"initial.tip_deflection=0", "limits.tip_deflection=0.01"}), "");
}

TEST(Config, LoadRunConfigNamesTheFile) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() /
                                       ("rotorbeam_config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const auto message = [](const std::filesystem::path& path) {
    try {
      load_run_config(path);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(message(folder / "missing.toml").find("missing.toml"), std::string::npos);
  EXPECT_NE(message(folder).find("is a directory"), std::string::npos);
  std::ofstream(folder / "case.toml") << "[beam]\nlength = 2.0\n";
  const RunConfig config = load_run_config(folder / "case.toml", {"time.end=3"});
  EXPECT_EQ(config.name, "case");
  EXPECT_DOUBLE_EQ(config.parameters.length, 2.0);
  EXPECT_DOUBLE_EQ(config.time.end, 3.0);
  std::ofstream(folder / "bad.toml") << "[beam]\nlength = -2.0\n";
  EXPECT_NE(message(folder / "bad.toml").find("beam.length"), std::string::npos);
  std::filesystem::remove_all(folder);
}

TEST(Config, ExamplesParse) {
  for (const char* name : {"finite_difference.toml", "assumed_modes.toml", "open_loop.toml",
                           "compare_controllers.toml", "prescribed_spin_up.toml"}) {
    SCOPED_TRACE(name);
    const RunConfig config =
        load_run_config(std::filesystem::path(ROTORBEAM_SOURCE_DIR) / "examples" / name);
    EXPECT_TRUE(config.warnings.empty());
  }
}

}  // namespace
}  // namespace rotorbeam
