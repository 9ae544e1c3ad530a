#pragma once
// The paper's flat plate (docs/model.md (D15)–(D16)): no inflow, every station on its own.

#include <string>

#include "rotorbeam/aero/aerodynamic_model.hpp"
#include "rotorbeam/aero/aerodynamics_factory.hpp"

namespace rotorbeam {

/// The paper's flat plate (D15)–(D16): C_L = 2π α, C_D = 1.28 sin α, U² = U_t² + U_p²,
///   ℓ = ½ ρ_f c U² C_L,   d = ½ ρ_f c U² C_D sin α,   f_n = ℓ cos α + d sin α.
/// Valid for small α (≤ 5°); the drag acting is 1.28 sin²α (no profile drag), and any
/// vertical speed, up or down, adds lift.
class FlatPlateAerodynamics final : public AerodynamicModel {
 public:
  /// ρ_f [kg/m³], chord c [m], angle of attack α [rad].
  FlatPlateAerodynamics(double air_density, double chord, double angle_of_attack);
  SectionLoads loads(double x, double tangential_speed, double vertical_speed) const override;
  SectionLoadDerivatives load_derivatives(double x, double tangential_speed,
                                          double vertical_speed) const override;
  std::string name() const override { return to_string(AerodynamicsKind::flat_plate); }

  double lift_coefficient() const { return lift_coefficient_; }  ///< C_L [-]
  double drag_coefficient() const { return drag_coefficient_; }  ///< C_D [-]

 private:
  double lift_per_speed_squared_;    ///< ½ ρ_f c C_L [kg/m^2]
  double drag_per_speed_squared_;    ///< ½ ρ_f c C_D sin α [kg/m^2]
  double normal_per_speed_squared_;  ///< ½ ρ_f c (C_L cos α + C_D sin²α) [kg/m^2]
  double lift_coefficient_;
  double drag_coefficient_;
};

}  // namespace rotorbeam
