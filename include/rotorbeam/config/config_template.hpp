#pragma once
// A complete, commented configuration to start from (`rotorbeam init`): every key of the one
// key table (config_keys()) with its unit, default and description, optionally with a preset's
// values. A preset is a list of overrides of that table, nothing more: the same list gives the
// library's presets (paper_preset(), rotor_preset()) and Python's Config.preset.

#include <string>
#include <utility>
#include <vector>

#include "rotorbeam/config/config.hpp"

namespace rotorbeam {

struct ConfigPreset {
  std::string name;         ///< as given to `rotorbeam init --preset`
  std::string description;  ///< one line, for --help and the file's head
  /// Further lines for the file's head (e.g. what the preset will gain), may be empty.
  std::vector<std::string> notes;
  /// {"section.key", value as TOML text}: the values that differ from the defaults.
  std::vector<std::pair<std::string, std::string>> overrides;
};

/// The presets: "paper" (the paper's α = 5°, ω_d = 80 rad/s SDRE case) and "rotor".
const std::vector<ConfigPreset>& config_presets();

/// The preset named `name`; InputError listing the presets otherwise.
const ConfigPreset& find_config_preset(const std::string& name);

/// The preset's overrides as `--set` assignments "section.key=value" (for parse_run_config,
/// before any of the user's own).
std::vector<std::string> preset_settings(const ConfigPreset& preset);

/// The configuration of the preset named `name`: the key table's defaults (those of a
/// default-constructed RunConfig) with the preset's overrides, exactly what `rotorbeam init
/// --preset NAME` writes, read back. `overrides` ("section.key=value") come after the preset's.
/// InputError for an unknown name or a bad override.
RunConfig preset_run_config(const std::string& name,
                            const std::vector<std::string>& overrides = {});
/// The paper's case (preset "paper"): no centrifugal stiffening, the flat plate, SDRE to 80 rad/s.
RunConfig paper_preset();
/// The paper's rotor as a physical model, spun up with a ramp and a torque limit (preset "rotor").
RunConfig rotor_preset();

/// The configuration file's text: each section of the key table with every key as
/// `key = value` (the default, or the preset's value) under a comment with its description,
/// unit and allowed values; a key whose default depends on other keys is written commented
/// out. parse_run_config() of the text gives the defaults (with the preset's overrides) exactly.
/// `preset` may be nullptr (the defaults).
std::string commented_configuration(const ConfigPreset* preset, const std::string& head = {});

}  // namespace rotorbeam
