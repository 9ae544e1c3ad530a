#pragma once
// Choosing a spatial discretization at run time (finite differences, §7, or assumed modes,
// §8, of docs/model.md), and the initial state (D18)–(D20) on it.

#include <memory>
#include <optional>
#include <string>

#include "rotorbeam/model/aerodynamics.hpp"
#include "rotorbeam/model/blade_element.hpp"
#include "rotorbeam/model/dynamics.hpp"
#include "rotorbeam/model/hub_beam_system.hpp"
#include "rotorbeam/model/polar.hpp"

namespace rotorbeam {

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
/// A new model's blade elements: one blade, no twist, BEMT per station (aerodynamics.inflow =
/// "bem") with Prandtl's tip loss, as a configuration's defaults.
BladeElementOptions default_blade_element_options();

/// Defaults: those of a configuration (the key table), a rotor engineer's model: blade
/// elements with BEMT inflow and the linear polar. The paper's flat plate (D15) is
/// `aerodynamics = AerodynamicsKind::flat_plate` (preset "paper").
struct DiscretizationOptions {
  DiscretizationMethod method = DiscretizationMethod::finite_difference;
  int nodes = 21;  ///< FD nodes N ≥ 5; for assumed modes, the output stations [-]
  int modes = 1;   ///< assumed modes n, 1..40 [-]
  /// FD: M, the air loads also on M − 1 points clustered at the tip (D35a); 0 = on the nodes
  /// only, the paper's. The assumed modes have their own Gauss grid (must stay 0) [-].
  int tip_load_points = 0;
  AerodynamicsKind aerodynamics = AerodynamicsKind::blade_element;  ///< the air-load model
  /// For AerodynamicsKind::blade_element.
  BladeElementOptions blade_element = default_blade_element_options();
  /// Its polar; null: the flat-plate polar C_L = 2π α_e.
  std::shared_ptr<const Polar> polar = default_polar();
  void validate() const;  ///< InputError naming the key
};

std::unique_ptr<HubBeamSystem> make_discretization(const Parameters& parameters,
                                                   const DiscretizationOptions& options);

/// Initial conditions (docs/model.md §5 and (D19), paper Table 2).
struct InitialConditions {
  double height = 0.0;                                    ///< h(0) [m]
  double climb_rate = 0.0;                                ///< ḣ(0) [m/s]
  double angle = 100.0 * 3.14159265358979323846 / 180.0;  ///< θ(0) [rad]
  double angular_velocity = 0.0;                          ///< θ̇(0) [rad/s]
  /// v(L, 0) [m]; unset means the paper's, default_tip_deflection(α).
  std::optional<double> tip_deflection;
};

/// The paper's initial tip deflection v(L, 0) = −0.0630 cos α [m] (Table 2), for the angle
/// of attack α [rad].
double default_tip_deflection(double angle_of_attack);
/// That formula as messages write it.
inline constexpr const char* kDefaultTipDeflectionFormula = "-0.0630·cos α";
/// v(L, 0) [m]: `initial.tip_deflection`, or default_tip_deflection(α) when it is unset.
double initial_tip_deflection(const InitialConditions& initial, double angle_of_attack);

/// The static-load shape s(x) = (x⁴ − 4Lx³ + 6L²x²)/(3L⁴), s(0) = s'(0) = 0, s(L) = 1.
double uniform_load_shape(double x, double length);

/// x(0): the beam in the shape tip_deflection · s(x) (projected onto the modes for
/// assumed modes), at rest relative to the hub.
Eigen::VectorXd initial_state(const Dynamics& dynamics, const InitialConditions& initial);

/// The spin rate at which the lift carries the weight (∫ℓ dx = m g at steady spin, ḣ = 0),
/// docs/model.md (D17) [rad/s]; by bisection on the trim, so it holds for any aerodynamic model.
double hover_angular_velocity(const Dynamics& dynamics);

}  // namespace rotorbeam
