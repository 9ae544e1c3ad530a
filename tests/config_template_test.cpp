// `rotorbeam init`'s text (config_template.hpp): read back, it is the defaults exactly (and a
// preset's values), and it documents every key of the one table with its unit.

#include "rotorbeam/config/config_template.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "rotorbeam/aero/polar.hpp"
#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

// The keys written in `text`, as "section.key", active or commented out ("# key ="), with the
// comment line above each.
std::map<std::string, std::string> documented_keys(const std::string& text,
                                                   std::set<std::string>* active = nullptr) {
  std::map<std::string, std::string> keys;
  std::istringstream lines(text);
  std::string line, section, previous;
  while (std::getline(lines, line)) {
    if (line.size() > 2 && line.front() == '[' && line.back() == ']') {
      section = line.substr(1, line.size() - 2);
    } else if (!section.empty() && !line.empty()) {
      const bool commented = line.rfind("# ", 0) == 0;
      const std::string body = commented ? line.substr(2) : line;
      const std::size_t equals = body.find(" =");
      const bool is_key = equals != std::string::npos &&
                          body.find_first_of(" #") == equals;  // "name = …", not prose
      if (is_key) {
        const std::string key = section + "." + body.substr(0, equals);
        keys[key] = previous;
        if (active != nullptr && !commented) active->insert(key);
      }
    }
    previous = line;
  }
  return keys;
}

TEST(ConfigTemplate, ReadsBackAsTheDefaultsExactly) {
  const std::string text = commented_configuration(nullptr);
  const RunConfig written = parse_run_config(text, "init.toml");
  const RunConfig defaults = parse_run_config("", "empty.toml");
  // to_json holds every value in use, defaults included: equal JSON = equal doubles, bit
  // for bit (nlohmann compares numbers exactly).
  EXPECT_EQ(written.to_json(), defaults.to_json());
  EXPECT_TRUE(written.warnings.empty());
}

TEST(ConfigTemplate, DocumentsEveryKeyWithItsUnit) {
  const std::string text = commented_configuration(nullptr);
  std::set<std::string> active;
  const std::map<std::string, std::string> keys = documented_keys(text, &active);
  std::set<std::string> table;
  for (const ConfigKey& key : config_keys()) {
    table.insert(key.key);
    SCOPED_TRACE(key.key);
    ASSERT_TRUE(keys.count(key.key)) << "not in the init file";
    const std::string& comment = keys.at(key.key);
    EXPECT_NE(comment.find(key.description), std::string::npos) << comment;
    if (!key.unit.empty()) EXPECT_NE(comment.find("[" + key.unit + "]"), std::string::npos);
    for (const std::string& name : key.allowed)
      EXPECT_NE(comment.find("\"" + name + "\""), std::string::npos) << comment;
    // A key with a fixed default is written with it; one whose default depends on other
    // keys is left commented out (so that the dependence still applies).
    EXPECT_EQ(active.count(key.key), key.default_toml.empty() ? 0u : 1u);
  }
  std::set<std::string> written;
  for (const auto& [key, comment] : keys) written.insert(key);
  EXPECT_EQ(written, table) << "the init file documents keys the table does not have";
}

TEST(ConfigTemplate, PresetsAreTheirOverridesOfTheDefaults) {
  ASSERT_FALSE(config_presets().empty());
  std::set<std::string> table;
  for (const ConfigKey& key : config_keys()) table.insert(key.key);
  for (const ConfigPreset& preset : config_presets()) {
    SCOPED_TRACE(preset.name);
    std::vector<std::string> settings;
    for (const auto& [key, value] : preset.overrides) {
      EXPECT_TRUE(table.count(key)) << key << " is not a configuration key";
      settings.push_back(key + "=" + value);
    }
    const std::string text = commented_configuration(&preset);
    EXPECT_EQ(parse_run_config(text, "init.toml").to_json(),
              parse_run_config("", "empty.toml", settings).to_json());
    EXPECT_NE(text.find("Preset \"" + preset.name + "\""), std::string::npos);
    EXPECT_EQ(&find_config_preset(preset.name), &preset);
  }
  // The paper preset is the paper's SDRE case (paper §5: α = 5°, N = 21, ω_d = 80 rad/s).
  const RunConfig paper =
      parse_run_config(commented_configuration(&find_config_preset("paper")), "paper.toml");
  EXPECT_EQ(paper.control.mode, ControlMode::sdre);
  EXPECT_EQ(paper.control.omega_ref, 80.0);
  EXPECT_EQ(paper.discretization.nodes, 21);
  EXPECT_EQ(paper.parameters.angle_of_attack, parse_run_config("", "e").parameters.angle_of_attack);
}

// ONE set of defaults: a default-constructed RunConfig (the library's structs) is the key
// table's defaults (an empty TOML), every key through the JSON the configuration writes, and
// the options that have no key (the blade-element polar object, the test-only flags) too.
TEST(ConfigTemplate, StructDefaultsAreTheKeyTablesDefaults) {
  const RunConfig structs;
  const RunConfig table = parse_run_config("", "empty.toml");
  const nlohmann::json a = structs.to_json(), b = table.to_json();
  for (const ConfigKey& key : config_keys()) {
    const nlohmann::json::json_pointer pointer("/" + [&] {
      std::string path = key.key;
      std::replace(path.begin(), path.end(), '.', '/');
      return path;
    }());
    EXPECT_EQ(a.at(pointer), b.at(pointer)) << key.key << ": the struct's default differs";
  }
  EXPECT_EQ(a, b);
  // The polar the blade elements use: the same linear polar, coefficient for coefficient.
  ASSERT_NE(structs.discretization.polar, nullptr);
  ASSERT_NE(table.discretization.polar, nullptr);
  EXPECT_EQ(structs.discretization.polar->name(), table.discretization.polar->name());
  for (double alpha : {-0.3, -0.05, 0.0, 0.087, 0.2, 0.5}) {
    const PolarCoefficients x = structs.discretization.polar->coefficients(alpha);
    const PolarCoefficients y = table.discretization.polar->coefficients(alpha);
    EXPECT_EQ(x.lift, y.lift) << alpha;
    EXPECT_EQ(x.drag, y.drag) << alpha;
  }
  EXPECT_EQ(structs.discretization.blade_element.zero_inflow_angle,
            table.discretization.blade_element.zero_inflow_angle);
  EXPECT_EQ(structs.initial.tip_deflection, table.initial.tip_deflection);
  EXPECT_EQ(structs.control.model.method, table.control.model.method);
  // The struct of each layer on its own is the same physics: the physical rotor.
  EXPECT_TRUE(Parameters{}.centrifugal_stiffening);
  EXPECT_EQ(DiscretizationOptions{}.aerodynamics, AerodynamicsKind::blade_element);
  EXPECT_EQ(DiscretizationOptions{}.blade_element.inflow, InflowKind::bem);
}

// The library's presets are the overrides of config_presets() on those defaults: what
// `rotorbeam init --preset NAME` writes, read back.
TEST(ConfigTemplate, LibraryPresetsAreTheInitFilesPresets) {
  for (const ConfigPreset& preset : config_presets()) {
    SCOPED_TRACE(preset.name);
    EXPECT_EQ(preset_run_config(preset.name).to_json(),
              parse_run_config(commented_configuration(&preset), "init.toml").to_json());
  }
  const RunConfig paper = paper_preset();
  EXPECT_EQ(paper.to_json(), preset_run_config("paper").to_json());
  EXPECT_FALSE(paper.parameters.centrifugal_stiffening);  // the paper's model
  EXPECT_EQ(paper.discretization.aerodynamics, AerodynamicsKind::flat_plate);
  const RunConfig rotor = rotor_preset();
  EXPECT_TRUE(rotor.parameters.centrifugal_stiffening);
  EXPECT_EQ(rotor.discretization.aerodynamics, AerodynamicsKind::blade_element);
  EXPECT_EQ(rotor.discretization.blade_element.inflow, InflowKind::bem);
  EXPECT_EQ(rotor.control.ramp_time, 1.0);
  // Further overrides come after the preset's; an unknown name lists the presets.
  EXPECT_EQ(preset_run_config("paper", {"control.omega_ref=50"}).control.omega_ref, 50.0);
  EXPECT_THROW(preset_run_config("heli"), InputError);
}

// The tests' "paper model" (tests/test_support.hpp) is the paper preset's model.
TEST(ConfigTemplate, TheTestsPaperModelIsThePaperPresets) {
  const RunConfig paper = paper_preset();
  RunConfig helpers = paper;
  helpers.parameters = testing::paper_parameters();
  helpers.discretization = testing::paper_discretization();
  nlohmann::json a = helpers.to_json(), b = paper.to_json();
  // The flat plate uses no blade-element option: the helper keeps the ones the structs had.
  EXPECT_EQ(a["aerodynamics"]["inflow"], "uniform");
  a["aerodynamics"].erase("inflow");
  b["aerodynamics"].erase("inflow");
  EXPECT_EQ(a, b);
}

TEST(ConfigTemplate, UnknownPresetNamesThePresets) {
  try {
    find_config_preset("heli");
    FAIL() << "no error";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("\"heli\""), std::string::npos) << message;
    EXPECT_NE(message.find("\"paper\", \"rotor\""), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace rotorbeam
