#include "rotorbeam/config/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "common/checks.hpp"
#include "common/format.hpp"
#include "config/key_table.hpp"
#include "config/spec_toml.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/polar_csv.hpp"
#include "rotorbeam/io/section_properties_csv.hpp"
#include "rotorbeam/io/speed_table_csv.hpp"
#include "rotorbeam/model/assumed_modes_beam.hpp"
#include "rotorbeam/model/finite_difference_beam.hpp"

namespace rotorbeam {

namespace {

using namespace config_detail;

using spec_toml::edit_distance;

/// The sections ("beam", "control.model", …) that hold keys.
std::vector<std::string> section_names() {
  std::vector<std::string> sections;
  for (const auto& [candidate, entry] : key_index()) {
    const std::string section = candidate.substr(0, candidate.rfind('.'));
    if (std::find(sections.begin(), sections.end(), section) == sections.end())
      sections.push_back(section);
  }
  return sections;
}

/// The valid key nearest to `key`: by edit distance of the whole key, or of its last part
/// (plus 2), so that "beam.lenght" finds beam.length and "hub.length" finds beam.length.
std::string nearest_key(const std::string& key) {
  std::vector<std::string> keys;
  for (const auto& [candidate, entry] : key_index()) keys.push_back(candidate);
  return spec_toml::nearest(key, keys);
}

std::string nearest_section(const std::string& name) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const std::string& section : section_names()) {
    const std::size_t distance = edit_distance(name, section);
    if (distance < best_distance) best_distance = distance, best = section;
  }
  return best;
}

bool is_section(const std::string& prefix) {
  for (const auto& [candidate, entry] : key_index()) {
    if (candidate.rfind(prefix + ".", 0) == 0) return true;
  }
  return false;
}

void apply_table(const toml::table& table, const std::string& prefix, Draft& draft) {
  for (const auto& [raw_key, node] : table) {
    const std::string key =
        prefix.empty() ? std::string(raw_key.str()) : prefix + "." + std::string(raw_key.str());
    if (const toml::table* sub = node.as_table(); sub != nullptr && is_section(key)) {
      apply_table(*sub, key, draft);
      continue;
    }
    if (const KeyEntry* entry = find_key(key)) {
      entry->read(node, key, draft);
      continue;
    }
    if (is_section(key)) {
      throw InputError(location(node) + "\"" + printable(key) + "\" is a section: write it as [" +
                       printable(key) + "] with its keys below, not as " + node_type_name(node));
    }
    if (node.is_table()) {
      throw InputError(location(node) + "unknown section [" + printable(key) + "]; did you mean [" +
                       nearest_section(key) + "]?");
    }
    throw InputError(location(node) + "unknown key \"" + printable(key) + "\"; did you mean \"" +
                     nearest_key(key) + "\"?");
  }
}

// toml++ 3.3.0 (Debian 12) reaches __builtin_unreachable() — undefined behaviour — when it
// tests a non-ASCII character for whitespace (tomlplusplus issue #190; found by
// fuzz/config_fuzzer.cpp), and it does so in many places: after a key, in a value's
// look-ahead, after a backslash in a multi-line string. So toml++ never sees one: keys,
// whitespace and every value of a configuration are ASCII, which leaves comments (where the
// examples use ρ, θ̇, …) as the only place for other text. ascii_for_toml() refuses a
// non-ASCII character outside a comment, with its line and column, and hands toml++ a copy
// in which the bytes of those in comments are '?' — so that even where this scan and
// toml++ disagree about what is a comment (only past a syntax error), toml++ reads ASCII.
std::size_t first_non_ascii_outside_comments(std::string_view text) {
  enum class State { normal, comment, basic, literal, multi_line_basic, multi_line_literal };
  State state = State::normal;
  std::size_t i = 0;
  const auto starts = [&](std::string_view what) { return text.substr(i, what.size()) == what; };
  // After a closing """ or ''', up to two more quotes still belong to the string.
  const auto close_multi_line = [&](char quote) {
    i += 3;
    for (int extra = 0; extra < 2 && i < text.size() && text[i] == quote; ++extra) ++i;
    state = State::normal;
  };
  // Strings are followed only so that a '#' in one does not start a comment.
  while (i < text.size()) {
    const char c = text[i];
    if (state != State::comment && static_cast<unsigned char>(c) >= 0x80) return i;
    switch (state) {
      case State::normal:
        if (c == '#') {
          state = State::comment;
        } else if (c == '"') {
          state = starts("\"\"\"") ? (i += 2, State::multi_line_basic) : State::basic;
        } else if (c == '\'') {
          state = starts("'''") ? (i += 2, State::multi_line_literal) : State::literal;
        }
        ++i;
        break;
      case State::comment:
        if (c == '\n') state = State::normal;
        ++i;
        break;
      case State::basic:
        if (c == '\\') {
          ++i;  // the escaped character cannot end the string
        } else if (c == '"' || c == '\n') {
          state = State::normal;
        }
        ++i;
        break;
      case State::literal:
        if (c == '\'' || c == '\n') state = State::normal;
        ++i;
        break;
      case State::multi_line_basic:
        if (c == '\\') {
          i += 2;
        } else if (starts("\"\"\"")) {
          close_multi_line('"');
        } else {
          ++i;
        }
        break;
      case State::multi_line_literal:
        if (starts("'''")) {
          close_multi_line('\'');
        } else {
          ++i;
        }
        break;
    }
  }
  return std::string_view::npos;
}

std::string ascii_for_toml(std::string_view text, const std::string& source_name) {
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.remove_prefix(3);  // a UTF-8 byte-order mark
  const std::size_t at = first_non_ascii_outside_comments(text);
  if (at != std::string_view::npos) {
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < at; ++i) {
      if (text[i] == '\n') {
        line += 1, column = 1;
      } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
        ++column;  // count characters, not UTF-8 continuation bytes
      }
    }
    throw InputError(
        printable(source_name, 200) + ":" + std::to_string(line) + ":" + std::to_string(column) +
        ": a non-ASCII character outside a comment; configuration keys and values are plain ASCII");
  }
  std::string ascii(text);
  for (char& c : ascii) {
    if (static_cast<unsigned char>(c) >= 0x80) c = '?';
  }
  return ascii;
}

// "section.key=value": the value is read as TOML ("5", "1e-4", "\"text\"", "[0, 0.5]");
// a bare word that is not valid TOML is taken as a string (method=assumed-modes).
void apply_override(const std::string& assignment, toml::table& root) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError("--set \"" + printable(assignment) +
                     "\": expected section.key=value, e.g. beam.alpha_deg=1");
  }
  // "beam.length = 2" (spaces, as in the file) is fine too.
  std::string path = assignment.substr(0, equals);
  path.erase(path.find_last_not_of(" \t") + 1);
  path.erase(0, path.find_first_not_of(" \t"));
  std::string value_text = assignment.substr(equals + 1);
  value_text.erase(value_text.find_last_not_of(" \t") + 1);
  value_text.erase(0, value_text.find_first_not_of(" \t"));
  if (path.find('.') == std::string::npos || path.front() == '.' || path.back() == '.' ||
      path.find("..") != std::string::npos) {
    throw InputError("--set \"" + printable(assignment) +
                     "\": the key must be section.key, e.g. beam.alpha_deg" +
                     (path.find('.') == std::string::npos
                          ? "; did you mean \"" + nearest_key(path) + "\"?"
                          : std::string()));
  }
  if (find_key(path) == nullptr) {
    throw InputError("--set: unknown key \"" + printable(path) + "\"; did you mean \"" +
                     nearest_key(path) + "\"?");
  }
  const auto invalid_value = [&] {
    return InputError("--set " + path + ": \"" + printable(value_text) +
                      "\" is not a valid value (a number, a word, \"a string\" or [a, list])");
  };
  toml::table parsed;
  try {
    // No value is non-ASCII; such text is taken as a word (and refused by the key's check).
    if (std::any_of(value_text.begin(), value_text.end(),
                    [](char c) { return static_cast<unsigned char>(c) >= 0x80; })) {
      throw std::invalid_argument(value_text);
    }
    parsed = toml::parse("value = " + value_text, std::string_view("--set"));
  } catch (const std::exception&) {
    if (value_text.empty() || value_text.find_first_of("\"'[]{}=#\n\r") != std::string::npos ||
        value_text.find('\0') != std::string::npos) {
      throw invalid_value();
    }
    parsed.insert_or_assign("value", value_text);
  }
  const toml::node* value = parsed.get("value");
  if (value == nullptr || parsed.size() != 1) throw invalid_value();  // e.g. "1\nother = 2"
  // Walk (and create) the tables of the path, then set the value.
  toml::table* table = &root;
  std::size_t start = 0;
  for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
    const std::string part = path.substr(start, dot - start);
    toml::node* child = table->get(part);
    if (child == nullptr) {
      table->insert_or_assign(part, toml::table{});
      child = table->get(part);
    }
    if (!child->is_table()) {
      throw InputError("--set " + path + ": \"" + path.substr(0, dot) +
                       "\" is not a section in the configuration file (it holds " +
                       node_type_name(*child) + ")");
    }
    table = child->as_table();
    start = dot + 1;
  }
  table->insert_or_assign(path.substr(start), *value);
}

void validate_derived(const Parameters& p) {
  // Each input may be in range while a product is not (1e200 · 1e200 overflows to inf).
  for (const auto& [name, value] :
       {std::pair{"EI = beam.youngs_modulus · beam.area_moment", p.bending_stiffness()},
        {"ρA = beam.density · beam.area", p.mass_per_length()},
        {"the beam mass ρAL", p.beam_mass()},
        {"the total mass hub.mass + ρAL", p.total_mass()},
        {"the frequency scale √(EI/(ρA L⁴))",
         std::sqrt(p.bending_stiffness() / p.mass_per_length()) / (p.length * p.length)}}) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw InputError(std::string(name) + " = " + format_number(value) +
                       ": out of range (overflow or underflow); check the [beam] and [hub] values "
                       "and their units");
    }
  }
}

// The closed choices of `keys` given in the draft, from their names into the options.
void parse_choices(Draft& draft, std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    const auto given = draft.choices.find(std::string_view(key));
    if (given == draft.choices.end()) continue;
    find_key(key)->parse(given->first, given->second, draft.config);
    draft.choices.erase(given);
  }
}

// The blade element's polar from [aerodynamics] (docs/model.md §13). A table is read now, so
// that a bad file stops before the run with its file and line (io/polar_csv.hpp); its angles
// outside the rows stop the run (OutOfRangePolicy::error), never a silent extrapolation.
std::shared_ptr<const Polar> make_configured_polar(const PolarOptions& options) {
  switch (options.kind) {
    case PolarKind::flat_plate:
      return std::make_shared<FlatPlatePolar>();
    case PolarKind::linear:
      if (!(options.lift_slope > 0.0)) {
        throw InputError("aerodynamics.lift_slope = " + format_number(options.lift_slope) +
                         ": must be positive [1/rad]");
      }
      if (options.drag0 < 0.0 || options.drag2 < 0.0) {
        throw InputError("aerodynamics.drag0, drag2 = " + format_number(options.drag0) + ", " +
                         format_number(options.drag2) + ": must not be negative");
      }
      {
        // C_D = c_d0 + c_d1 α + c_d2 α² must not be negative at any angle a section can see
        // (|α| ≤ π): a negative drag leaves the BEMT residual without a bracket at run time.
        const auto drag = [&](double a) {
          return options.drag0 + (options.drag1 + options.drag2 * a) * a;
        };
        double lowest = std::min(drag(-std::numbers::pi), drag(std::numbers::pi));
        if (options.drag2 > 0.0) {
          const double vertex = -options.drag1 / (2.0 * options.drag2);
          if (std::abs(vertex) < std::numbers::pi) lowest = std::min(lowest, drag(vertex));
        }
        if (lowest < 0.0) {
          throw InputError(
              "aerodynamics.drag0, drag1, drag2 = " + format_number(options.drag0) + ", " +
              format_number(options.drag1) + ", " + format_number(options.drag2) +
              ": the drag coefficient c_d0 + c_d1 α + c_d2 α² is negative for some "
              "|α| ≤ 180 deg (its least value " +
              format_number(lowest) + "); need |c_d1| ≤ 2√(c_d0 c_d2) when the vertex is inside");
        }
      }
      return std::make_shared<LinearPolar>(options.lift_slope, options.zero_lift_angle,
                                           options.drag0, options.drag1, options.drag2);
    case PolarKind::table: {
      if (options.file.empty()) {
        throw InputError(
            "aerodynamics.polar = \"table\" needs aerodynamics.polar_file (a CSV of alpha_deg, "
            "cl, cd)");
      }
      std::filesystem::path path(options.file);
      if (path.is_relative() && !options.base.empty()) path = options.base / path;
      return std::make_shared<TablePolar>(read_polar_csv(path, OutOfRangePolicy::error));
    }
  }
  throw std::logic_error("make_configured_polar: not a PolarKind");
}

// [hub] motion = "prescribed" (docs/model.md (D90)): the profile, read now so that a bad table
// stops before the run; the torque is then the drive's, not an input.
void validate_hub_motion(RunConfig& config) {
  HubMotionOptions& hub = config.hub;
  if (hub.motion == HubMotion::free) {
    if (!hub.speed_file.empty()) {
      config.warnings.push_back("hub.speed_file is ignored: hub.motion = \"free\"");
    }
    return;
  }
  if (hub.speed_file.empty()) {
    hub.profile =
        std::make_shared<SpinProfile>(SpinProfile::spin_up(hub.spin_up_speed, hub.spin_up_time));
  } else {
    std::filesystem::path path(hub.speed_file);
    if (path.is_relative() && !hub.base.empty()) path = hub.base / path;
    SpeedTable table = read_speed_table_csv(path);
    hub.profile = std::make_shared<SpinProfile>(
        SpinProfile::table(std::move(table.times), std::move(table.speeds), path.string()));
  }
  const ControlOptions& control = config.control;
  if (control.mode == ControlMode::sdre) {
    throw InputError(std::string("control.mode = \"sdre\" with control.inputs = \"") +
                     to_string(control.inputs) +
                     "\": with hub.motion = \"prescribed\" the hub torque is the drive's, not an "
                     "input; use control.mode = \"open-loop\" (control.force acts on the hub)");
  }
  if (control.mode != ControlMode::open_loop) {
    throw InputError(std::string("control.mode = \"") + to_string(control.mode) +
                     "\": with hub.motion = \"prescribed\" the hub torque is the drive's, not an "
                     "input; use control.mode = \"open-loop\" (control.force acts on the hub)");
  }
  if (control.torque != 0.0) {
    throw InputError("control.torque = " + format_number(control.torque) +
                     " N·m: with hub.motion = \"prescribed\" the drive supplies the torque "
                     "(timeseries.csv drive_torque); remove control.torque");
  }
  const double start_speed = hub.profile->at(0.0).angular_velocity;
  const double given = config.initial.angular_velocity;
  if (given != 0.0 && given != start_speed) {
    throw InputError("initial.angular_velocity = " + format_number(given) +
                     " rad/s: with hub.motion = \"prescribed\" θ̇(0) is the profile's, " +
                     format_number(start_speed) + " rad/s; remove initial.angular_velocity");
  }
  config.initial.angular_velocity = start_speed;
}

// [blade] properties (docs/configuration.md): the table replaces the uniform beam's density,
// area, area moment, Young's modulus and chord and the rotor's twist, so those keys must keep
// their defaults (as `rotorbeam init` writes them). Its chord, twist and polars reach the blade
// element as sections along the span; the paper's flat plate takes one chord and refuses them.
void configure_blade_table(RunConfig& config) {
  if (config.blade_properties.empty()) return;
  const std::string key = "blade.properties = \"" + printable(config.blade_properties, 200) + "\"";
  const Parameters defaults;
  const std::pair<const char*, bool> replaced[] = {
      {"beam.density", config.parameters.density != defaults.density},
      {"beam.area", config.parameters.area != defaults.area},
      {"beam.area_moment", config.parameters.area_moment != defaults.area_moment},
      {"beam.youngs_modulus", config.parameters.youngs_modulus != defaults.youngs_modulus},
      {"beam.chord", config.parameters.chord != defaults.chord},
      {"rotor.twist_deg", config.discretization.blade_element.twist != 0.0}};
  for (const auto& [name, given] : replaced) {
    if (given) {
      throw InputError(key + ": the table gives the blade's mass, stiffness, chord and twist; " +
                       name + " must not be set as well (remove it, or blade.properties)");
    }
  }
  std::filesystem::path path(config.blade_properties);
  if (path.is_relative() && !config.polar.base.empty()) path = config.polar.base / path;
  SectionProperties table = read_section_properties_csv(path);
  const std::string name = path.string();
  // A constant chord and a twist linear from 0 at the root, without polars per station, are
  // the uniform blade element's own (beam.chord, rotor.twist_deg): bit-for-bit today's loads.
  // Anything else goes to the air loads as sections along the span (D105)–(D107).
  bool constant_chord = true;
  for (std::size_t i = 1; i < table.size(); ++i) constant_chord &= table.chord[i] == table.chord[0];
  const double tip_twist = table.twist.back();
  bool linear_twist = true;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const double linear = tip_twist * table.span_fraction[i];
    linear_twist &= std::abs(table.twist[i] - linear) <= 1e-12 * (1.0 + std::abs(tip_twist));
  }
  bool station_polars = false;
  for (const std::string& file : table.polar_file) station_polars |= !file.empty();
  if (constant_chord && linear_twist && !station_polars) {
    config.parameters.chord = table.chord[0];
    config.discretization.blade_element.twist = tip_twist;
  } else {
    SpanwiseSections& sections = config.discretization.blade_element.sections;
    sections.span_fraction = table.span_fraction;
    sections.chord = table.chord;
    sections.twist = table.twist;
    // The reader has made each station's polar_file relative to the table's folder.
    for (const std::string& file : table.polar_file)
      sections.polars.push_back(
          std::make_shared<TablePolar>(read_polar_csv(file, OutOfRangePolicy::error)));
    validate(sections, name);
    // The mean chord stands for the blade where one number is asked for (the flat plate
    // refuses sections; summaries, the rotor's solidity).
    double area = 0.0;  // ∫c dξ [m]
    for (std::size_t i = 1; i < table.size(); ++i)
      area += 0.5 * (table.chord[i] + table.chord[i - 1]) *
              (table.span_fraction[i] - table.span_fraction[i - 1]);
    config.parameters.chord = area;
  }

  config.parameters.sections = std::make_shared<const SectionProperties>(std::move(table));
}

void validate(Draft& draft) {
  RunConfig& config = draft.config;
  configure_blade_table(config);
  config.parameters.validate();
  validate_derived(config.parameters);
  parse_choices(draft, {"aerodynamics.model", "aerodynamics.inflow", "aerodynamics.polar",
                        "discretization.method"});
  config.discretization.validate();
  if (config.parameters.sections && config.discretization.blade_element.twist != 0.0 &&
      config.discretization.aerodynamics == AerodynamicsKind::flat_plate) {
    throw InputError("blade.properties = \"" + printable(config.blade_properties, 200) +
                     "\": its twist needs aerodynamics.model = \"blade-element\" (the flat plate "
                     "has one pitch, α)");
  }
  if (!config.discretization.blade_element.sections.empty() &&
      config.discretization.aerodynamics == AerodynamicsKind::flat_plate) {
    throw InputError("blade.properties = \"" + printable(config.blade_properties, 200) +
                     "\": its chord, twist or polars vary along the span, which needs "
                     "aerodynamics.model = \"blade-element\" (the flat plate has one chord and "
                     "one pitch)");
  }
  if (config.discretization.aerodynamics == AerodynamicsKind::blade_element) {
    config.discretization.polar = make_configured_polar(config.polar);
    // The blade element's own checks (blades, twist, air with inflow), now rather than later.
    make_aerodynamic_model(config.discretization.aerodynamics, config.parameters,
                           config.discretization.blade_element, config.discretization.polar);
  }
  // The FD bound holds for assumed modes too, where `nodes` counts the output stations.
  if (config.discretization.nodes > FiniteDifferenceBeam::kMaxNodes) {
    throw InputError("discretization.nodes = " + std::to_string(config.discretization.nodes) +
                     ": must be at most " + std::to_string(FiniteDifferenceBeam::kMaxNodes));
  }
  parse_choices(draft, {"time.integrator", "hub.motion"});
  config.time.validate();  // also end / step ≤ TimeOptions::kMaxSteps and output_interval ≤ end
  const TimeOptions& time = config.time;
  parse_choices(draft, {"control.mode", "control.inputs", "control.beam_weighting", "control.sdc",
                        "control.riccati", "control.model.method"});
  if (!draft.choices.empty()) {
    throw std::logic_error("parse_run_config: the choice " + draft.choices.begin()->first +
                           " is never parsed");
  }
  config.control.validate();
  if (time.error_controlled() && config.control.mode != ControlMode::open_loop &&
      config.control.rate_hz == 0.0) {
    throw InputError(std::string("control.rate_hz = 0: time.integrator = \"") +
                     to_string(time.integrator) +
                     "\" in closed loop needs a sampled controller, held between samples; give "
                     "control.rate_hz > 0 [Hz] (or use time.integrator = \"rk4\")");
  }
  const InitialConditions& initial = config.initial;
  validate_hub_motion(config);
  require_finite("initial.height", initial.height, "m");
  require_finite("initial.climb_rate", initial.climb_rate, "m/s");
  require_finite("initial.angle_deg", initial.angle / kDegree, "deg");
  require_finite("initial.angular_velocity", initial.angular_velocity, "rad/s");
  config.control.validate_reference(initial.angular_velocity);
  const double length = config.parameters.length;
  if (initial.tip_deflection) {
    require_finite("initial.tip_deflection", *initial.tip_deflection, "m");
    if (std::abs(*initial.tip_deflection) >= length) {
      throw InputError(
          "initial.tip_deflection = " + format_number(*initial.tip_deflection) +
          " m: must be smaller in magnitude than beam.length = " + format_number(length) + " m");
    }
  }
  require_at_least("limits.tip_deflection", config.deflection_limit, 0.0, true,
                   "must be positive [m] (or 0 for the beam length)");
  const double limit = config.deflection_limit > 0.0 ? config.deflection_limit : length;
  const double initial_tip = initial_tip_deflection(initial, config.parameters.angle_of_attack);
  if (std::abs(initial_tip) >= limit) {
    throw InputError(
        "limits.tip_deflection = " + format_number(limit) +
        " m: the initial tip deflection |v(L, 0)| = " + format_number(std::abs(initial_tip)) +
        " m is already past it (initial.tip_deflection" +
        (initial.tip_deflection ? std::string()
                                : std::string(", default ") + kDefaultTipDeflectionFormula) +
        "); use a larger limit");
  }
  const double alpha_deg = config.parameters.angle_of_attack / kDegree;
  if (std::abs(alpha_deg) > 5.0 + 1e-12 &&
      config.discretization.aerodynamics == AerodynamicsKind::flat_plate) {
    config.warnings.push_back("beam.alpha_deg = " + format_number(alpha_deg) +
                              ": the flat-plate aerodynamics (C_L = 2πα) are meant for |α| ≤ 5°");
  }
  const int blades = config.discretization.blade_element.num_blades;
  if (blades != 1 && config.discretization.aerodynamics == AerodynamicsKind::flat_plate) {
    // The flat plate is the paper's single blade (docs/model.md (D74) with N_b = 1).
    config.warnings.push_back("rotor.blades = " + std::to_string(blades) +
                              " is ignored: the flat-plate aerodynamics model one blade; "
                              "aerodynamics.model = \"blade-element\" has N_b blades");
  }
  if (config.control.mode == ControlMode::finite_horizon && config.control.final_time > 0.0 &&
      config.control.final_time > time.end) {
    config.warnings.push_back("control.final_time = " + format_number(config.control.final_time) +
                              " s is past time.end = " + format_number(time.end) +
                              " s: the run ends before the manoeuvre does");
  }
  if (config.control.mode == ControlMode::sdre ||
      config.control.mode == ControlMode::finite_horizon) {
    for (double t : config.control.export_riccati_at) {
      if (t > time.end) {
        config.warnings.push_back("control.export_riccati_at: " + format_number(t) +
                                  " s is past time.end = " + format_number(time.end) +
                                  " s and will not be written");
      }
    }
  }
}

}  // namespace

RunConfig parse_run_config(std::string_view toml_text, const std::string& source_name,
                           const std::vector<std::string>& overrides) {
  const std::string ascii_text = ascii_for_toml(toml_text, source_name);
  toml::table root;
  try {
    root = toml::parse(ascii_text, std::string_view(source_name));
  } catch (const toml::parse_error& error) {
    std::ostringstream message;
    message << printable(source_name, 200) << ":" << error.source().begin.line << ":"
            << error.source().begin.column
            << ": TOML syntax error: " << printable(error.description(), 200);
    throw InputError(message.str());
  }
  for (const std::string& assignment : overrides) apply_override(assignment, root);
  Draft draft;
  draft.config.polar.base = std::filesystem::path(source_name).parent_path();
  draft.config.hub.base = draft.config.polar.base;
  apply_table(root, "", draft);
  validate(draft);
  return std::move(draft.config);
}

RunConfig load_run_config(const std::filesystem::path& path,
                          const std::vector<std::string>& overrides) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError("the configuration file \"" + printable(path.string(), 200) +
                     "\" is a directory; give a .toml file");
  }
  errno = 0;
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    const std::string reason = errno != 0 ? std::strerror(errno) : "cannot open it";
    throw InputError("cannot read the configuration file \"" + printable(path.string(), 200) +
                     "\" (" + reason + "); give the path of a readable .toml file");
  }
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad())
    throw InputError("reading the configuration file \"" + printable(path.string(), 200) +
                     "\" failed");
  RunConfig config = parse_run_config(text.str(), path.string(), overrides);
  config.name = path.stem().string();
  return config;
}

std::vector<std::string> known_config_keys() {
  std::vector<std::string> keys;
  for (const auto& [key, entry] : key_index()) keys.push_back(key);
  return keys;
}

const std::vector<ConfigKey>& config_keys() {
  static const std::vector<ConfigKey> keys = [] {
    std::vector<ConfigKey> k;
    for (const KeyEntry& entry : key_table()) k.push_back(entry.info);
    return k;
  }();
  return keys;
}

nlohmann::json RunConfig::to_json() const {
  nlohmann::json j;
  for (const KeyEntry& entry : key_table()) {
    nlohmann::json* node = &j;
    const std::string& key = entry.info.key;
    std::size_t start = 0;
    for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
      node = &(*node)[key.substr(start, dot - start)];
      start = dot + 1;
    }
    (*node)[key.substr(start)] = entry.write(*this);
  }
  return j;
}

}  // namespace rotorbeam
