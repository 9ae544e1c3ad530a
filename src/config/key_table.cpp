#include "config/key_table.hpp"

#include <cmath>
#include <initializer_list>

#include "common/checks.hpp"
#include "rotorbeam/model/assumed_modes_beam.hpp"
#include "rotorbeam/model/finite_difference_beam.hpp"

namespace rotorbeam::config_detail {

// "file.toml:12: " for a value read from the file, "" for one from --set or without a line.
std::string location(const toml::node& node) {
  const toml::source_region& source = node.source();
  if (source.path == nullptr || *source.path == "--set" || source.begin.line == 0) return {};
  return printable(*source.path, 200) + ":" + std::to_string(source.begin.line) + ": ";
}

std::string node_type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: {
      return "the string \"" + printable(node.as_string()->get(), 40) + "\"";
    }
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number with a fraction";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date or time";
  }
}

double read_number(const toml::node& node, const std::string& key) {
  if (auto value = node.as_floating_point()) {
    if (!std::isfinite(value->get())) {
      throw InputError(location(node) + key + ": must be a finite number, got " +
                       format_number(value->get()));
    }
    return value->get();
  }
  if (auto value = node.as_integer()) return static_cast<double>(value->get());
  throw InputError(location(node) + key + ": expected a number, got " + node_type_name(node));
}

int read_integer(const toml::node& node, const std::string& key) {
  if (auto value = node.as_integer()) {
    if (value->get() < -1'000'000'000 || value->get() > 1'000'000'000) {
      throw InputError(location(node) + key + " = " + std::to_string(value->get()) +
                       ": integer out of range");
    }
    return static_cast<int>(value->get());
  }
  if (auto value = node.as_floating_point()) {
    throw InputError(location(node) + key + ": expected a whole number (e.g. 21), got " +
                     format_number(value->get()));
  }
  throw InputError(location(node) + key + ": expected an integer, got " + node_type_name(node));
}

std::string read_string(const toml::node& node, const std::string& key) {
  if (auto value = node.as_string()) return value->get();
  throw InputError(location(node) + key + ": expected a string, got " + node_type_name(node));
}

std::vector<double> read_number_list(const toml::node& node, const std::string& key) {
  std::vector<double> values;
  if (auto array = node.as_array()) {
    for (const toml::node& element : *array) values.push_back(read_number(element, key));
    return values;
  }
  values.push_back(read_number(node, key));  // a single number is a list of one
  return values;
}

namespace {

// Row builders. `access` is a generic lambda that gives the option in a (const) RunConfig.
template <typename Access>
KeyEntry number(ConfigKey info, Access access, double scale = 1.0) {
  return {
      std::move(info),
      [access, scale](const toml::node& node, const std::string& key, Draft& draft) {
        access(draft.config) = read_number(node, key) * scale;
      },
      [access, scale](const RunConfig& config) { return nlohmann::json(access(config) / scale); },
      {}};
}

template <typename Access>
KeyEntry integer(ConfigKey info, Access access) {
  return {std::move(info),
          [access](const toml::node& node, const std::string& key, Draft& draft) {
            access(draft.config) = read_integer(node, key);
          },
          [access](const RunConfig& config) { return nlohmann::json(access(config)); },
          {}};
}

template <typename Access>
KeyEntry boolean(ConfigKey info, Access access) {
  return {std::move(info),
          [access](const toml::node& node, const std::string& key, Draft& draft) {
            if (auto value = node.as_boolean()) {
              access(draft.config) = value->get();
              return;
            }
            throw InputError(location(node) + key + ": expected true or false, got " +
                             node_type_name(node));
          },
          [access](const RunConfig& config) { return nlohmann::json(access(config)); },
          {}};
}

void read_choice(const toml::node& node, const std::string& key, Draft& draft) {
  draft.choices.insert_or_assign(key, read_string(node, key));
}

template <typename Enum, std::size_t N>
std::vector<std::string> names_of(const std::array<Enum, N>& values) {
  std::vector<std::string> names;
  for (const Enum value : values) names.emplace_back(to_string(value));
  return names;
}

template <typename Access, typename Enum, std::size_t N>
KeyEntry choice(ConfigKey info, Access access, const std::array<Enum, N>& values) {
  info.allowed = names_of(values);
  return {std::move(info), read_choice,
          [access](const RunConfig& config) { return nlohmann::json(to_string(access(config))); },
          [access, values](const std::string& key, const std::string& text, RunConfig& config) {
            access(config) = parse_choice(key, text, values);
          }};
}

template <typename Access>
KeyEntry boolean_flag(ConfigKey info, Access access) {
  return {std::move(info),
          [access](const toml::node& node, const std::string& key, Draft& draft) {
            if (auto value = node.as_boolean()) {
              access(draft.config) = value->get();
              return;
            }
            throw InputError(location(node) + key + ": expected true or false, got " +
                             node_type_name(node));
          },
          [access](const RunConfig& config) { return nlohmann::json(access(config)); },
          {}};
}

// The same row, written back to JSON otherwise (a default that depends on other keys).
KeyEntry writes(KeyEntry entry, std::function<nlohmann::json(const RunConfig&)> write) {
  entry.write = std::move(write);
  return entry;
}

}  // namespace

// The option at `path` in a RunConfig, const or not.
#define ROTORBEAM_OPTION(path) ([](auto& c) -> auto& { return c.path; })

// The configuration keys, section by section in the order of the README's Configuration
// table: {key, unit, default as TOML text ("" when it depends on other keys), description}.
const std::vector<KeyEntry>& key_table() {
  static const std::vector<KeyEntry> table = [] {
    std::vector<KeyEntry> t;
    // [beam]
    t.push_back(number({"beam.youngs_modulus", "Pa", "2.1e11", "Young's modulus E"},
                       ROTORBEAM_OPTION(parameters.youngs_modulus)));
    t.push_back(
        number({"beam.area_moment", "m^4", "1.2358e-10", "flapwise second moment of area I"},
               ROTORBEAM_OPTION(parameters.area_moment)));
    t.push_back(number({"beam.density", "kg/m^3", "7860.0", "density ρ"},
                       ROTORBEAM_OPTION(parameters.density)));
    t.push_back(number({"beam.area", "m^2", "9.75e-5", "cross-section area A"},
                       ROTORBEAM_OPTION(parameters.area)));
    t.push_back(
        number({"beam.length", "m", "1.0", "length L"}, ROTORBEAM_OPTION(parameters.length)));
    t.push_back(
        number({"beam.chord", "m", "0.025", "chord c"}, ROTORBEAM_OPTION(parameters.chord)));
    t.push_back(number({"beam.alpha_deg", "deg", "5.0",
                        "angle of attack α; a warning above 5°, where the flat plate is not valid"},
                       ROTORBEAM_OPTION(parameters.angle_of_attack), kDegree));
    t.push_back(
        boolean({"beam.centrifugal_stiffening", "", "true",
                 "the tension θ̇² N(x) that stiffens the spinning beam; false = the paper's"},
                ROTORBEAM_OPTION(parameters.centrifugal_stiffening)));
    // [blade]
    t.push_back({{"blade.properties", "", "\"\"",
                  "CSV of the properties along the span (span_fraction, mass_per_length, "
                  "flatwise_stiffness, edgewise_stiffness, chord, twist_deg), relative to the "
                  "configuration file; replaces beam.density, area, area_moment, youngs_modulus, "
                  "chord and rotor.twist_deg (\"\" = the uniform [beam])"},
                 [](const toml::node& node, const std::string& key, Draft& draft) {
                   draft.config.blade_properties = read_string(node, key);
                 },
                 [](const RunConfig& c) { return nlohmann::json(c.blade_properties); },
                 {}});
    t.push_back(number({"blade.damping_ratio", "", "0.0",
                        "structural damping ratio ζ of the first non-rotating mode, "
                        "stiffness-proportional (0 = none, the paper's)"},
                       ROTORBEAM_OPTION(parameters.damping_ratio)));
    // [hub]
    t.push_back(number({"hub.radius", "m", "0.1", "radius r at which the beam is clamped"},
                       ROTORBEAM_OPTION(parameters.hub_radius)));
    t.push_back(
        number({"hub.mass", "kg", "1.0", "hub mass m_H"}, ROTORBEAM_OPTION(parameters.hub_mass)));
    t.push_back(
        number({"hub.inertia", "kg·m^2", "0.005", "hub inertia I_H about the vertical axis"},
               ROTORBEAM_OPTION(parameters.hub_inertia)));
    t.push_back(choice({"hub.motion", "", "\"free\"",
                        "free: torque and controller turn the hub; prescribed: driven at the "
                        "speed below, the drive torque an output (control.mode = \"open-loop\")"},
                       ROTORBEAM_OPTION(hub.motion), kHubMotions));
    t.push_back(number(
        {"hub.spin_up_speed", "rad/s", "80.0", "prescribed: final speed ω_s of the smooth spin-up"},
        ROTORBEAM_OPTION(hub.spin_up_speed)));
    t.push_back(number({"hub.spin_up_time", "s", "1.0",
                        "prescribed: duration T_s of the spin-up, θ̇ = (ω_s/T_s)(t − (T_s/2π) "
                        "sin(2πt/T_s))"},
                       ROTORBEAM_OPTION(hub.spin_up_time)));
    t.push_back({{"hub.speed_file", "", "\"\"",
                  "prescribed: CSV of time,angular_velocity (s, rad/s) instead of the spin-up, "
                  "relative to the configuration file; monotone cubic between rows"},
                 [](const toml::node& node, const std::string& key, Draft& draft) {
                   draft.config.hub.speed_file = read_string(node, key);
                 },
                 [](const RunConfig& c) { return nlohmann::json(c.hub.speed_file); },
                 {}});
    // [environment]
    t.push_back(number({"environment.gravity", "m/s^2", "9.81", "gravity g"},
                       ROTORBEAM_OPTION(parameters.gravity)));
    t.push_back(
        number({"environment.air_density", "kg/m^3", "1.184",
                "air density ρ_f; 0 switches the air off (blade elements: with inflow \"none\")"},
               ROTORBEAM_OPTION(parameters.air_density)));
    // [aerodynamics]
    t.push_back(choice({"aerodynamics.model", "", "\"blade-element\"",
                        "the air-load model; \"flat-plate\" = the paper's"},
                       ROTORBEAM_OPTION(discretization.aerodynamics), kAerodynamicsKinds));
    // The blade element's (docs/model.md §13); the flat plate ignores them.
    t.push_back(choice({"aerodynamics.inflow", "", "\"bem\"",
                        "blade element: induced velocity none, uniform (momentum) or per station"},
                       ROTORBEAM_OPTION(discretization.blade_element.inflow), kInflowKinds));
    t.push_back(choice({"aerodynamics.polar", "", "\"linear\"", "blade element: the section polar"},
                       ROTORBEAM_OPTION(polar.kind), kPolarKinds));
    t.push_back(number({"aerodynamics.lift_slope", "1/rad", "5.73", "linear polar: lift slope a"},
                       ROTORBEAM_OPTION(polar.lift_slope)));
    t.push_back(number(
        {"aerodynamics.zero_lift_angle_deg", "deg", "0.0", "linear polar: zero-lift angle α_0"},
        ROTORBEAM_OPTION(polar.zero_lift_angle), kDegree));
    t.push_back(number({"aerodynamics.drag0", "", "0.01", "linear polar: c_d0 in C_D"},
                       ROTORBEAM_OPTION(polar.drag0)));
    t.push_back(number({"aerodynamics.drag1", "1/rad", "0.0", "linear polar: c_d1 in C_D"},
                       ROTORBEAM_OPTION(polar.drag1)));
    t.push_back(number({"aerodynamics.drag2", "1/rad^2", "1.0", "linear polar: c_d2 in C_D"},
                       ROTORBEAM_OPTION(polar.drag2)));
    t.push_back({{"aerodynamics.polar_file", "", "\"\"",
                  "table polar: CSV (alpha_deg, cl, cd), relative to the configuration file"},
                 [](const toml::node& node, const std::string& key, Draft& draft) {
                   draft.config.polar.file = read_string(node, key);
                 },
                 [](const RunConfig& c) { return nlohmann::json(c.polar.file); },
                 {}});
    t.push_back(boolean_flag({"aerodynamics.tip_loss", "", "true", "BEMT: Prandtl's tip loss"},
                             ROTORBEAM_OPTION(discretization.blade_element.tip_loss)));
    t.push_back(
        boolean_flag({"aerodynamics.root_loss", "", "false", "BEMT: Prandtl's root loss at r"},
                     ROTORBEAM_OPTION(discretization.blade_element.root_loss)));
    // [rotor]
    t.push_back(integer({"rotor.blades", "", "1",
                         "blade element: N_b identical blades, their loads, mass and inertia on "
                         "the hub"},
                        ROTORBEAM_OPTION(discretization.blade_element.num_blades)));
    t.push_back(number({"rotor.twist_deg", "deg", "0.0",
                        "blade element: linear twist, tip pitch minus root pitch"},
                       ROTORBEAM_OPTION(discretization.blade_element.twist), kDegree));
    // [discretization]
    t.push_back(
        choice({"discretization.method", "", "\"finite-difference\"", "the spatial discretization"},
               ROTORBEAM_OPTION(discretization.method), kDiscretizationMethods));
    t.push_back(integer({"discretization.nodes", "", "21",
                         "FD nodes N ≥ 5; for assumed modes, the output stations"},
                        ROTORBEAM_OPTION(discretization.nodes)));
    t.push_back(integer({"discretization.modes", "", "1", "assumed modes n, 1 to 40"},
                        ROTORBEAM_OPTION(discretization.modes)));
    t.push_back(integer({"discretization.tip_load_points", "", "0",
                         "FD: the air loads also on M - 1 points clustered at the tip, 0 to 1000 "
                         "(0 = on the nodes only, the paper's)"},
                        ROTORBEAM_OPTION(discretization.tip_load_points)));
    // [initial]
    t.push_back(number({"initial.height", "m", "0.0", "hub height h(0)"},
                       ROTORBEAM_OPTION(initial.height)));
    t.push_back(number({"initial.climb_rate", "m/s", "0.0", "climb rate ḣ(0)"},
                       ROTORBEAM_OPTION(initial.climb_rate)));
    t.push_back(number({"initial.angle_deg", "deg", "100.0", "hub angle θ(0)"},
                       ROTORBEAM_OPTION(initial.angle), kDegree));
    t.push_back(number({"initial.angular_velocity", "rad/s", "0.0", "spin rate θ̇(0)"},
                       ROTORBEAM_OPTION(initial.angular_velocity)));
    t.push_back({{"initial.tip_deflection", "m", "",
                  std::string("tip deflection v(L, 0), of a uniform-load shape; default ") +
                      kDefaultTipDeflectionFormula},
                 [](const toml::node& node, const std::string& key, Draft& draft) {
                   draft.config.initial.tip_deflection = read_number(node, key);
                 },
                 [](const RunConfig& c) {
                   return nlohmann::json(
                       initial_tip_deflection(c.initial, c.parameters.angle_of_attack));
                 },
                 {}});
    // [control]
    t.push_back(choice(
        {"control.mode", "", "\"open-loop\"",
         "constant inputs, the SDRE speed controller, the PD law on the hub angle, LQR gains "
         "scheduled on the spin rate, or the finite-horizon Riccati controller"},
        ROTORBEAM_OPTION(control.mode), kControlModes));
    t.push_back(number({"control.torque", "N·m", "0.0", "open loop: constant hub torque T"},
                       ROTORBEAM_OPTION(control.torque)));
    t.push_back(number({"control.force", "N", "0.0", "open loop: constant vertical hub force F"},
                       ROTORBEAM_OPTION(control.force)));
    t.push_back(
        number({"control.omega_ref", "rad/s", "80.0", "SDRE and PD: reference spin rate ω_d"},
               ROTORBEAM_OPTION(control.omega_ref)));
    t.push_back(number({"control.ramp_time", "s", "0.0",
                        "SDRE: ω_d ramps linearly from θ̇(0) over this time; 0 = a step"},
                       ROTORBEAM_OPTION(control.ramp_time)));
    t.push_back(
        choice({"control.inputs", "", "\"torque\"", "SDRE: the inputs it acts on (paper eq. 39)"},
               ROTORBEAM_OPTION(control.inputs), kControlInputs));
    t.push_back(number({"control.climb_rate_ref", "m/s", "0.0",
                        "force+torque: a climb-rate step of the reference ḣ_d, from climb_start "
                        "to climb_end, hover before and after; 0 = hover throughout"},
                       ROTORBEAM_OPTION(control.climb_rate_ref)));
    t.push_back(number({"control.climb_start", "s", "0.0", "force+torque: when the climb starts"},
                       ROTORBEAM_OPTION(control.climb_start)));
    t.push_back(number({"control.climb_end", "s", "0.0",
                        "force+torque: when the climb ends and the hub hovers again; 0 = never"},
                       ROTORBEAM_OPTION(control.climb_end)));
    t.push_back(number({"control.q_angle", "1/rad^2", "1e5", "SDRE weight on ξ = ∫(θ̇ − ω_d) dt"},
                       ROTORBEAM_OPTION(control.q_angle)));
    t.push_back(number({"control.q_speed", "s^2/rad^2", "1e6", "SDRE weight on θ̇ − ω_d"},
                       ROTORBEAM_OPTION(control.q_speed)));
    t.push_back(number({"control.q_deflection", "1/m^2", "5e3",
                        "SDRE weight on each beam coordinate (or on ∫v²/L)"},
                       ROTORBEAM_OPTION(control.q_deflection)));
    t.push_back(number({"control.q_deflection_rate", "s^2/m^2", "2.5e7",
                        "SDRE weight on each beam velocity (or on ∫v̇²/L)"},
                       ROTORBEAM_OPTION(control.q_deflection_rate)));
    t.push_back(
        number({"control.q_height", "1/m^2", "1e5", "SDRE weight on h − h_d, force+torque only"},
               ROTORBEAM_OPTION(control.q_height)));
    t.push_back(number(
        {"control.q_climb_rate", "s^2/m^2", "2.5e4", "SDRE weight on ḣ − ḣ_d, force+torque only"},
        ROTORBEAM_OPTION(control.q_climb_rate)));
    t.push_back(number({"control.r_torque", "1/(N·m)^2", "200.0", "SDRE weight R on the torque T"},
                       ROTORBEAM_OPTION(control.r_torque)));
    t.push_back(number({"control.r_force", "1/N^2", "200.0", "SDRE weight R on the force F"},
                       ROTORBEAM_OPTION(control.r_force)));
    t.push_back(number({"control.pd_kp", "N·m/rad", "4000.0",
                        "PD: gain k_p on the hub angle error θ(0) + ω_d t − θ"},
                       ROTORBEAM_OPTION(control.pd_kp)));
    t.push_back(number(
        {"control.pd_kd", "N·m·s/rad", "150.0", "PD: gain k_d on the spin rate error ω_d − θ̇"},
        ROTORBEAM_OPTION(control.pd_kd)));
    t.push_back({{"control.schedule_speeds", "rad/s", "[]",
                  "lqr-scheduled: the spin rates (increasing) at whose trims LQR gains are "
                  "designed; they must cover the reference ω_d(t)"},
                 [](const toml::node& node, const std::string& key, Draft& draft) {
                   draft.config.control.schedule_speeds = read_number_list(node, key);
                 },
                 [](const RunConfig& c) { return nlohmann::json(c.control.schedule_speeds); },
                 {}});
    t.push_back(number({"control.horizon", "s", "0.0",
                        "finite-horizon: receding horizon T, re-solved at every update; 0 = none"},
                       ROTORBEAM_OPTION(control.horizon)));
    t.push_back(number({"control.final_time", "s", "0.0",
                        "finite-horizon: the time t_f at which a fixed-time manoeuvre ends "
                        "(horizon t_f − t); 0 = none"},
                       ROTORBEAM_OPTION(control.final_time)));
    t.push_back(number({"control.q_final_scale", "", "1.0",
                        "finite-horizon: terminal weight Q_f = q_final_scale · Q"},
                       ROTORBEAM_OPTION(control.q_final_scale)));
    t.push_back(choice({"control.beam_weighting", "", "\"per-coordinate\"",
                        "SDRE: beam weights per coordinate (the paper's) or on the integrals"},
                       ROTORBEAM_OPTION(control.beam_weighting), kBeamWeightings));
    t.push_back(choice(
        {"control.sdc", "", "\"secant\"",
         "SDRE: the state-dependent coefficient, secant (3-point Gauss–Legendre) or the Jacobian"},
        ROTORBEAM_OPTION(control.sdc), kSdcMethods));
    t.push_back(
        number({"control.rate_hz", "Hz", "0.0", "control updates per second; 0 = every step"},
               ROTORBEAM_OPTION(control.rate_hz)));
    t.push_back(number({"control.torque_limit", "N·m", "0.0", "|T| saturation; 0 = none"},
                       ROTORBEAM_OPTION(control.torque_limit)));
    t.push_back(choice({"control.riccati", "", "\"newton\"",
                        "SDRE: warm Newton–Kleinman updates, or a direct solve at every update"},
                       ROTORBEAM_OPTION(control.riccati), kRiccatiUpdates));
    t.push_back({{"control.export_riccati_at", "s", "[]",
                  "times at which to write the SDRE's Riccati problem"},
                 [](const toml::node& node, const std::string& key, Draft& draft) {
                   draft.config.control.export_riccati_at = read_number_list(node, key);
                 },
                 [](const RunConfig& c) { return nlohmann::json(c.control.export_riccati_at); },
                 {}});
    // [control.model]: unset, "" or 0 is the plant's.
    t.push_back({{"control.model.method", "", "",
                  "the discretization the SDRE controller designs on; default: the plant's",
                  names_of(kDiscretizationMethods)},
                 read_choice,
                 [](const RunConfig& c) {
                   return nlohmann::json(
                       to_string(c.control.model.method.value_or(c.discretization.method)));
                 },
                 [](const std::string& key, const std::string& text, RunConfig& config) {
                   if (text.empty()) {
                     config.control.model.method.reset();
                   } else {
                     config.control.model.method = parse_choice(key, text, kDiscretizationMethods);
                   }
                 }});
    t.push_back(writes(integer({"control.model.nodes", "", "0",
                                "FD nodes of the controller's model; 0 = the plant's"},
                               ROTORBEAM_OPTION(control.model.nodes)),
                       [](const RunConfig& c) {
                         return nlohmann::json(c.control.model.nodes == 0 ? c.discretization.nodes
                                                                          : c.control.model.nodes);
                       }));
    t.push_back(writes(integer({"control.model.modes", "", "0",
                                "assumed modes of the controller's model; 0 = the plant's"},
                               ROTORBEAM_OPTION(control.model.modes)),
                       [](const RunConfig& c) {
                         return nlohmann::json(c.control.model.modes == 0 ? c.discretization.modes
                                                                          : c.control.model.modes);
                       }));
    // [time]
    t.push_back(number({"time.end", "s", "1.0", "simulated duration"}, ROTORBEAM_OPTION(time.end)));
    t.push_back(number(
        {"time.step", "s", "0.0",
         "rk4's integration step; 0 = automatic: half the RK4 stability bound, at most 1 ms"},
        ROTORBEAM_OPTION(time.step)));
    t.push_back(number({"time.output_interval", "s", "0.0",
                        "time between output rows; 0 = 1 ms (or the step if longer)"},
                       ROTORBEAM_OPTION(time.output_interval)));
    t.push_back(choice({"time.integrator", "", "\"rk4\"",
                        "the time integrator: RK4 at a fixed step, or error-controlled (an "
                        "explicit 5(4) pair or BDF; docs/integrators.md)"},
                       ROTORBEAM_OPTION(time.integrator), kIntegratorKinds));
    t.push_back(number({"time.rtol", "", "1e-6",
                        "relative local error tolerance of adaptive and implicit, in (0, 1)"},
                       ROTORBEAM_OPTION(time.rtol)));
    t.push_back(number({"time.atol", "", "1e-9",
                        "absolute local error tolerance of adaptive and implicit, in (0, 1), "
                        "in each state's unit"},
                       ROTORBEAM_OPTION(time.atol)));
    // [limits]
    t.push_back(writes(number({"limits.tip_deflection", "m", "0.0",
                               "a run stops when |v(L)| passes it; 0 = the beam length"},
                              ROTORBEAM_OPTION(deflection_limit)),
                       [](const RunConfig& c) {
                         return nlohmann::json(c.deflection_limit > 0.0 ? c.deflection_limit
                                                                        : c.parameters.length);
                       }));
    return t;
  }();
  return table;
}

#undef ROTORBEAM_OPTION

const std::map<std::string, const KeyEntry*, std::less<>>& key_index() {
  static const std::map<std::string, const KeyEntry*, std::less<>> index = [] {
    std::map<std::string, const KeyEntry*, std::less<>> i;
    for (const KeyEntry& entry : key_table()) i.emplace(entry.info.key, &entry);
    return i;
  }();
  return index;
}

const KeyEntry* find_key(const std::string& key) {
  const auto found = key_index().find(key);
  return found == key_index().end() ? nullptr : found->second;
}

}  // namespace rotorbeam::config_detail
