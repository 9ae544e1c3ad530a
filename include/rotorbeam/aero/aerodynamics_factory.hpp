#pragma once
// The choice of air-load model, made once when it is built: the kinds (aerodynamics.model and
// aerodynamics.inflow in the configuration), the blade element's options, and the factory,
// which takes the rotor as plain values. The inflow solver is part of the object it returns
// (one class per inflow kind): no evaluation asks which one it is.

#include <array>
#include <memory>

#include "rotorbeam/aero/spanwise_sections.hpp"

namespace rotorbeam {

class AerodynamicModel;
class Polar;

/// The air-load models there are (aerodynamics.model in the configuration).
enum class AerodynamicsKind {
  flat_plate,     ///< the paper's §4 (docs/model.md (D15)–(D16))
  blade_element,  ///< blade elements with inflow (docs/model.md §13, blade_element.hpp)
};

/// Every AerodynamicsKind, in the order messages list them.
inline constexpr std::array kAerodynamicsKinds{AerodynamicsKind::flat_plate,
                                               AerodynamicsKind::blade_element};

/// "flat-plate" | "blade-element": the name in configurations, messages and files.
constexpr const char* to_string(AerodynamicsKind kind) {
  switch (kind) {
    case AerodynamicsKind::flat_plate:
      return "flat-plate";
    case AerodynamicsKind::blade_element:
      return "blade-element";
  }
  return "?";
}

/// How the induced velocity is found (aerodynamics.inflow in the configuration).
enum class InflowKind {
  none,     ///< v_i = 0: the blade element sees only its own motion
  uniform,  ///< one v_i for the disc, momentum theory (D67), solved per evaluation (D70)
  bem,      ///< v_i per station from BEMT with Prandtl's losses (D68)
};
inline constexpr std::array kInflowKinds{InflowKind::none, InflowKind::uniform, InflowKind::bem};
constexpr const char* to_string(InflowKind kind) {
  switch (kind) {
    case InflowKind::none:
      return "none";
    case InflowKind::uniform:
      return "uniform";
    case InflowKind::bem:
      return "bem";
  }
  return "?";
}

/// The polar of a blade-element model (aerodynamics.polar in the configuration).
enum class PolarKind { flat_plate, linear, table };
inline constexpr std::array kPolarKinds{PolarKind::flat_plate, PolarKind::linear, PolarKind::table};
constexpr const char* to_string(PolarKind kind) {
  switch (kind) {
    case PolarKind::flat_plate:
      return "flat-plate";
    case PolarKind::linear:
      return "linear";
    case PolarKind::table:
      return "table";
  }
  return "?";
}

/// What, besides the polar, defines the blade-element model.
struct BladeElementOptions {
  int num_blades = 1;  ///< N_b ≥ 1 [-]
  double twist = 0.0;  ///< α_tw(L) − α_tw(0), linear from root to tip [rad]
  /// A blade table's chord, twist and polars along the span (D105)–(D107), replacing
  /// AeroRotor::chord, `twist` (then 0) and the model's one polar where given. Empty: the
  /// uniform blade. The flat plate refuses them.
  SpanwiseSections sections;
  InflowKind inflow = InflowKind::bem;  ///< how v_i is found (a configuration's default)
  bool tip_loss = true;                 ///< Prandtl's tip loss (BEMT only)
  bool root_loss = false;               ///< Prandtl's root loss at the hub radius (BEMT only)
  /// Test only: φ forced to 0 in (D65)–(D66) (W keeps U_p + v_i). With the flat-plate polar
  /// and no inflow this is the paper's flat plate (D15) exactly.
  bool zero_inflow_angle = false;
};

/// The section polar of a new model: aerodynamics.polar = "linear" with its default
/// coefficients (docs/model.md §13), C_L = a (α_e − α_0), C_D = c_d0 + c_d1 α_e + c_d2 α_e².
struct DefaultLinearPolar {
  static constexpr double lift_slope = 5.73;      ///< a [1/rad]
  static constexpr double zero_lift_angle = 0.0;  ///< α_0 [rad]
  static constexpr double drag0 = 0.01;           ///< c_d0 [-]
  static constexpr double drag1 = 0.0;            ///< c_d1 [1/rad]
  static constexpr double drag2 = 1.0;            ///< c_d2 [1/rad²]
};
/// That polar (one shared, immutable instance).
std::shared_ptr<const Polar> default_polar();

/// The rotor as its air loads see it.
struct AeroRotor {
  double air_density = 0.0;  ///< ρ_f [kg/m³]
  double chord = 0.0;        ///< c [m]
  double pitch = 0.0;        ///< α, the root's pitch (the paper's angle of attack) [rad]
  double hub_radius = 0.0;   ///< r, the blade root's distance from the axis [m]
  double length = 0.0;       ///< L, the blade's length [m]
};

/// The model of that kind; the blade element with `options` and `polar` (null: the
/// flat-plate polar). InputError for options the blade element refuses (blade_element.hpp),
/// and for the flat plate with options.sections (it has one chord).
std::unique_ptr<AerodynamicModel> make_aerodynamic_model(AerodynamicsKind kind,
                                                         const AeroRotor& rotor,
                                                         const BladeElementOptions& options = {},
                                                         std::shared_ptr<const Polar> polar = {});

}  // namespace rotorbeam
