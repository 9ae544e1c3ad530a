#pragma once
// Blade-element aerodynamics with induced inflow inside the time simulation (docs/model.md
// §13, (D65)–(D68) and (D70)–(D72)): the exact inflow angle, lift ⊥ and drag ∥ to the relative
// wind, a polar behind polar.hpp, linear twist, N_b identical blades, and the induced velocity
// from nothing, momentum theory for the whole disc (uniform) or BEMT per station.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <span>

#include "rotorbeam/aero/aerodynamic_model.hpp"
#include "rotorbeam/aero/bemt.hpp"
#include "rotorbeam/aero/polar.hpp"

namespace rotorbeam {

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
  InflowKind inflow = InflowKind::uniform;  ///< how v_i is found
  bool tip_loss = true;                     ///< Prandtl's tip loss (BEMT only)
  bool root_loss = false;                   ///< Prandtl's root loss at the hub radius (BEMT only)
  /// Test only: φ forced to 0 in (D65)–(D66) (W keeps U_p + v_i). With the flat-plate polar
  /// and no inflow this is the paper's flat plate (D15) exactly.
  bool zero_inflow_angle = false;
};

/// A blade element of chord c at the section pitch α + α_tw(x) (D65), on the rotor of hub
/// radius r and blade length L (disc area π(r + L)²).
class BladeElementAerodynamics final : public AerodynamicModel {
 public:
  /// InputError for N_b < 1, |α + twist| ≥ 90° anywhere on the blade, ρ_f ≤ 0 with inflow.
  BladeElementAerodynamics(double air_density, double chord, double pitch, double hub_radius,
                           double length, std::shared_ptr<const Polar> polar,
                           const BladeElementOptions& options);

  SectionLoads loads(double x, double tangential_speed, double vertical_speed) const override;
  SectionLoadDerivatives load_derivatives(double x, double tangential_speed,
                                          double vertical_speed) const override;
  SectionLoads station_loads(double x, double tangential_speed, double vertical_speed,
                             InflowStart& warm_start) const override;
  SectionLoadDerivatives station_load_derivatives(double x, double tangential_speed,
                                                  double vertical_speed,
                                                  InflowStart& warm_start) const override;
  std::string name() const override { return "blade-element"; }
  int num_blades() const override { return options_.num_blades; }
  bool has_uniform_inflow() const override { return options_.inflow == InflowKind::uniform; }
  UniformInflow uniform_inflow(const Eigen::Ref<const Eigen::VectorXd>& stations,
                               const Eigen::Ref<const Eigen::VectorXd>& weights,
                               const Eigen::Ref<const Eigen::VectorXd>& tangential_speeds,
                               const Eigen::Ref<const Eigen::VectorXd>& vertical_speeds,
                               double climb_rate, double warm_start,
                               StationLoadBuffers buffers) const override;
  using AerodynamicModel::uniform_inflow;
  /// Vectorized over the stations with the linear polar (blade_element_grid.cpp); another
  /// polar, or root loss with BEMT, one station at a time.
  void grid_loads(const Eigen::Ref<const Eigen::VectorXd>& stations,
                  const Eigen::Ref<const Eigen::VectorXd>& tangential,
                  const Eigen::Ref<const Eigen::VectorXd>& vertical, double inflow,
                  std::span<InflowStart> warm_starts, std::span<SectionLoads> loads) const override;

  /// Everything about one station, for hover output: φ, v_i, α_e, C_L, C_D, F, f_z, f_t.
  struct StationState {
    double induced_velocity = 0.0;  ///< v_i [m/s] (the BEMT one; uniform: added by the caller)
    double inflow_angle = 0.0;      ///< φ [rad]
    double angle_of_attack = 0.0;   ///< α_e [rad]
    double lift_coefficient = 0.0;  ///< C_L [-]
    double drag_coefficient = 0.0;  ///< C_D [-]
    double loss_factor = 1.0;       ///< F [-]
    SectionLoads loads;             ///< f_z (lift), f_t (drag), f_n per blade [N/m]
  };
  StationState station(double x, double tangential_speed, double vertical_speed) const;

  double section_pitch(double x) const { return pitch_ + options_.twist * x / length_; }  ///< [rad]
  double rotor_radius() const { return hub_radius_ + length_; }                           ///< R [m]
  double disc_area() const;  ///< π R² [m²]
  const Polar& polar() const { return *polar_; }
  const BladeElementOptions& options() const { return options_; }

 private:
  /// The BEMT problem of station x at these section speeds (blade_element.cpp).
  BemtSection bemt_section(double x, double tangential_speed, double vertical_speed) const;
  BemtOptions bemt_options(const BemtSection& section) const;
  /// Loads and their partials in (U_t, U_p) at a given vertical speed seen by the section
  /// (U_p + v_i): (D65)–(D66) without any inflow solve.
  SectionLoads element(double x, double tangential_speed, double wind_speed,
                       SectionLoadDerivatives* derivatives, StationState* state) const;
  /// The loads and their derivatives by the wind speed w = U_p + v_i alone (the uniform
  /// inflow's Newton slope), for U_t > 0 without atan2 and hypot.
  SectionLoads element_by_wind(double x, double tangential_speed, double wind_speed,
                               SectionLoads& by_wind) const;
  /// The BEMT solve of the station from `warm_start` (updated) or from `continued`: φ [rad],
  /// the residual's partials at the last Newton iterate and the section values there
  /// (bemt.hpp).
  BemtAngle bemt_angle(double x, double tangential_speed, double vertical_speed,
                       InflowStart& warm_start, const BemtNewtonState* continued = nullptr) const;
  /// station_loads(), with BEMT continued from a first Newton step taken by the chunked solve
  /// (`continued`; null: from the warm start's prediction).
  SectionLoads station_loads_from(double x, double tangential_speed, double vertical_speed,
                                  InflowStart& warm_start, const BemtNewtonState* continued) const;
  /// The loads at a given inflow angle φ [rad] (D65)–(D66), W = U_t/cos φ.
  SectionLoads element_at_angle(double x, double tangential_speed, double inflow_angle) const;
  /// The same from sin φ, cos φ [-] and the polar at θ − φ (a BEMT solve's last evaluation).
  SectionLoads element_at_angle(double tangential_speed, double sin_inflow_angle,
                                double cos_inflow_angle, const PolarCoefficients& c) const;

  /// Whether grid_loads and thrust_pass take the vectorized loops (blade_element_grid.cpp).
  bool grid_vectorized() const;
  /// One pass of the uniform inflow's Newton iteration (D70) at inflow v_i [m/s]: returns
  /// T(v_i) = N_b Σ W_g f_z,g [N] and sets slope = ∂T/∂v_i [N·s/m]; the loads and their ∂/∂v_i
  /// go to `buffers` when they have the grid's size.
  double thrust_pass(const Eigen::Ref<const Eigen::VectorXd>& stations,
                     const Eigen::Ref<const Eigen::VectorXd>& weights,
                     const Eigen::Ref<const Eigen::VectorXd>& tangential,
                     const Eigen::Ref<const Eigen::VectorXd>& vertical, double inflow,
                     StationLoadBuffers buffers, double& slope) const;

  double air_density_;  ///< ρ_f [kg/m³]
  double chord_;        ///< c [m]
  double pitch_;        ///< α, the root's pitch (= the paper's angle of attack) [rad]
  double sin_pitch_, cos_pitch_;
  double hub_radius_;  ///< r [m]
  double length_;      ///< L [m]
  std::shared_ptr<const Polar> polar_;
  const LinearPolar* linear_polar_ = nullptr;  ///< polar_ when it is linear (inlined), else null
  BladeElementOptions options_;
};

/// The model of that kind for `parameters`; the blade element with `options` and `polar`
/// (null: the flat-plate polar).
std::unique_ptr<AerodynamicModel> make_aerodynamic_model(AerodynamicsKind kind,
                                                         const Parameters& parameters,
                                                         const BladeElementOptions& options,
                                                         std::shared_ptr<const Polar> polar);

}  // namespace rotorbeam
