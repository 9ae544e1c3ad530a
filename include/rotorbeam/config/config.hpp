#pragma once
// The run configuration: a TOML file plus `--set section.key=value` overrides, turned into
// the options of every layer, validated, with one-line errors that name the key. This is
// where the names of the closed choices ("sdre", "assumed-modes", …) become their enums.
// The keys are in one table, config_keys(); the README's "Configuration" lists the same
// (tests/config_test.cpp checks it).

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "rotorbeam/control/control_options.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/parameters.hpp"
#include "rotorbeam/model/spin_profile.hpp"
#include "rotorbeam/simulation/simulation.hpp"

namespace rotorbeam {

/// The blade element's polar as configured ([aerodynamics] polar and its coefficients or
/// file); RunConfig's validation builds DiscretizationOptions::polar from it.
struct PolarOptions {
  PolarKind kind = PolarKind::linear;
  double lift_slope = DefaultLinearPolar::lift_slope;            ///< a [1/rad]
  double zero_lift_angle = DefaultLinearPolar::zero_lift_angle;  ///< α_0 [rad]
  double drag0 = DefaultLinearPolar::drag0;                      ///< c_d0 [-]
  double drag1 = DefaultLinearPolar::drag1;                      ///< c_d1 [1/rad]
  double drag2 = DefaultLinearPolar::drag2;                      ///< c_d2 [1/rad²]
  std::string file;                                              ///< polar_file as given
  std::filesystem::path base;  ///< the configuration file's folder: relative files start here
};

/// [hub] motion: free, or driven at a prescribed speed (docs/model.md (D90)); RunConfig's
/// validation builds `profile` for a prescribed hub (reading speed_file).
struct HubMotionOptions {
  HubMotion motion = HubMotion::free;
  double spin_up_speed = 80.0;  ///< ω_s of the smooth spin-up [rad/s]
  double spin_up_time = 1.0;    ///< T_s of the smooth spin-up [s]
  std::string speed_file;       ///< a (t, θ̇) CSV instead of the spin-up, as given ("": none)
  std::filesystem::path base;   ///< the configuration file's folder: relative files start here
  std::shared_ptr<const SpinProfile> profile;  ///< prescribed: the speed θ̇(t)
};

struct RunConfig {
  std::string name = "run";  ///< the configuration file's stem: default output folder name
  /// The defaults of every option are the key table's: the physical rotor (centrifugal
  /// stiffening, docs/model.md §11; blade elements with BEMT inflow, Prandtl's tip loss and
  /// the linear polar, §13). The paper's model is the preset "paper" (paper_preset()).
  Parameters parameters;
  DiscretizationOptions discretization;
  PolarOptions polar;    ///< the blade element's polar (aerodynamics.polar …)
  HubMotionOptions hub;  ///< [hub] motion and its prescribed speed
  /// [blade] properties: the CSV of the blade's properties along the span as given (relative
  /// to the configuration file); "" = the uniform [beam] keys. Validation reads it into
  /// parameters.sections (docs/configuration.md, [blade]).
  std::string blade_properties;
  InitialConditions initial;
  ControlOptions control;
  TimeOptions time;
  double deflection_limit = 0.0;      ///< [limits] tip_deflection [m]; 0 = the beam length
  std::vector<std::string> warnings;  ///< e.g. α outside the flat plate's validity

  /// Every value in use, defaults included, in the configuration's own keys and units.
  nlohmann::json to_json() const;
};

/// Parses TOML text (source_name is used in messages) with overrides "section.key=value"
/// (the value read as TOML, or as a string if it is a bare word), and validates every key:
/// type, range in its unit, and the relations between keys that need no discretization
/// (fixed step count, output interval ≤ end, initial deflection below the limit, the FD node
/// and mode maxima). Throws InputError, one line naming the key (and the file's line where
/// there is one), for a syntax error, an unknown key or section (with the nearest valid one),
/// a wrong type, a value out of range, or a non-ASCII character outside a comment (keys and
/// values are ASCII; toml++ 3.3.0 misbehaves on such characters); adds warnings (e.g.
/// |α| > 5° for the flat plate).
/// The step against the stability bound is checked by check_runnable (run.hpp).
RunConfig parse_run_config(std::string_view toml_text, const std::string& source_name,
                           const std::vector<std::string>& overrides = {});

/// Reads and parses a configuration file; InputError if it is missing, a directory or unreadable.
RunConfig load_run_config(const std::filesystem::path& path,
                          const std::vector<std::string>& overrides = {});

/// All valid keys, "section.key", in alphabetical order (for --help and suggestions).
std::vector<std::string> known_config_keys();

/// One configuration key, as a listing of the keys (README, `rotorbeam init`) shows it.
struct ConfigKey {
  std::string key;   ///< "section.key"
  std::string unit;  ///< of the value ("m", "rad/s", "kg·m^2"); "" for a count or a choice
  /// The default as TOML text ("2.1e11", "\"flat-plate\"", "[]"); "" when it depends on
  /// other keys (the description says how).
  std::string default_toml;
  std::string description;                ///< one line
  std::vector<std::string> allowed = {};  ///< the names a closed choice takes; empty otherwise
};

/// Every key, section by section in the README's order.
const std::vector<ConfigKey>& config_keys();

}  // namespace rotorbeam
