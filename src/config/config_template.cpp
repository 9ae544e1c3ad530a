#include "rotorbeam/config/config_template.hpp"

#include <stdexcept>

#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

const std::vector<ConfigPreset>& config_presets() {
  static const std::vector<ConfigPreset> presets = {
      {"paper",
       "the paper's case: α = 5°, FD N = 21, SDRE speed control to ω_d = 80 rad/s with the "
       "paper's weights (eq. 40-41), 5 s",
       {},
       // The paper's model, which a new configuration no longer defaults to.
       {{"beam.centrifugal_stiffening", "false"},
        {"aerodynamics.model", "\"flat-plate\""},
        {"control.mode", "\"sdre\""},
        {"control.omega_ref", "80.0"},
        {"time.end", "5.0"}}},
      {"rotor",
       "the paper's rotor as a physical model, spun up as a real one would be: centrifugal "
       "stiffening, blade elements with BEM inflow and tip loss, ω_d reached by a 1 s ramp, "
       "the hub torque limited to 100 N·m, 5 s",
       {"a preset is a list of overrides of the key table (src/config/config_template.cpp)."},
       {{"beam.centrifugal_stiffening", "true"},
        {"aerodynamics.model", "\"blade-element\""},
        {"aerodynamics.inflow", "\"bem\""},
        {"control.mode", "\"sdre\""},
        {"control.omega_ref", "80.0"},
        {"control.ramp_time", "1.0"},
        {"control.torque_limit", "100.0"},
        {"time.end", "5.0"}}},
  };
  return presets;
}

const ConfigPreset& find_config_preset(const std::string& name) {
  std::string names;
  for (const ConfigPreset& preset : config_presets()) {
    if (preset.name == name) return preset;
    names += (names.empty() ? "\"" : ", \"") + preset.name + "\"";
  }
  throw InputError("--preset \"" + name + "\": unknown; allowed: " + names);
}

std::vector<std::string> preset_settings(const ConfigPreset& preset) {
  std::vector<std::string> settings;
  for (const auto& [key, value] : preset.overrides) settings.push_back(key + "=" + value);
  return settings;
}

RunConfig preset_run_config(const std::string& name, const std::vector<std::string>& overrides) {
  std::vector<std::string> settings = preset_settings(find_config_preset(name));
  settings.insert(settings.end(), overrides.begin(), overrides.end());
  return parse_run_config("", "preset " + name, settings);
}

RunConfig paper_preset() { return preset_run_config("paper"); }

RunConfig rotor_preset() { return preset_run_config("rotor"); }

namespace {

std::string allowed_text(const ConfigKey& key) {
  std::string text;
  for (const std::string& name : key.allowed) text += (text.empty() ? "\"" : " | \"") + name + "\"";
  return text;
}

}  // namespace

std::string commented_configuration(const ConfigPreset* preset, const std::string& head) {
  std::string text = head;
  text +=
      "# A rotorbeam configuration with every key, its unit and its default (`rotorbeam init`).\n"
      "# Every key is optional: a key left out, or commented out, takes its default.\n";
  if (preset != nullptr) {
    text += "# Preset \"" + preset->name + "\": " + preset->description + ";\n" +
            "# the keys it sets are marked \"preset\".\n";
    for (const std::string& note : preset->notes) text += "# " + note + "\n";
  }
  text += "#   rotorbeam run THIS_FILE    (and rotorbeam plot results/<file name>)\n";

  std::string section;
  for (const ConfigKey& key : config_keys()) {
    const std::size_t dot = key.key.rfind('.');
    const std::string key_section = key.key.substr(0, dot);
    const std::string name = key.key.substr(dot + 1);
    if (key_section != section) {
      section = key_section;
      text += "\n[" + section + "]\n";
    }
    std::string comment = "# " + key.description;
    if (!key.unit.empty()) comment += " [" + key.unit + "]";
    if (!key.allowed.empty()) comment += "; one of " + allowed_text(key);
    std::string value = key.default_toml;
    if (preset != nullptr) {
      for (const auto& [override_key, override_value] : preset->overrides) {
        if (override_key != key.key) continue;
        comment += "; preset " + preset->name + ", default " +
                   (key.default_toml.empty() ? std::string("unset") : key.default_toml);
        value = override_value;
      }
    }
    text += comment + "\n";
    text += value.empty() ? "# " + name + " =    (unset: the default above depends on other keys)\n"
                          : name + " = " + value + "\n";
  }
  return text;
}

}  // namespace rotorbeam
