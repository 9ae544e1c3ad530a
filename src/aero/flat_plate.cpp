#include "rotorbeam/aero/flat_plate.hpp"

#include <cmath>
#include <numbers>

namespace rotorbeam {

FlatPlateAerodynamics::FlatPlateAerodynamics(double air_density, double chord,
                                             double angle_of_attack)
    : lift_coefficient_(2.0 * std::numbers::pi * angle_of_attack),
      drag_coefficient_(1.28 * std::sin(angle_of_attack)) {
  const double dynamic_factor = 0.5 * air_density * chord;
  const double sin_alpha = std::sin(angle_of_attack);
  const double cos_alpha = std::cos(angle_of_attack);
  lift_per_speed_squared_ = dynamic_factor * lift_coefficient_;
  drag_per_speed_squared_ = dynamic_factor * drag_coefficient_ * sin_alpha;
  normal_per_speed_squared_ =
      lift_per_speed_squared_ * cos_alpha + drag_per_speed_squared_ * sin_alpha;
}

// docs/model.md (D15).
SectionLoads FlatPlateAerodynamics::loads(double /*x*/, double tangential_speed,
                                          double vertical_speed) const {
  const double speed_squared =
      tangential_speed * tangential_speed + vertical_speed * vertical_speed;
  return {lift_per_speed_squared_ * speed_squared, drag_per_speed_squared_ * speed_squared,
          normal_per_speed_squared_ * speed_squared};
}

SectionLoadDerivatives FlatPlateAerodynamics::load_derivatives(double /*x*/,
                                                               double tangential_speed,
                                                               double vertical_speed) const {
  // ∂U²/∂U_t = 2 U_t, ∂U²/∂U_p = 2 U_p.
  const double by_t = 2.0 * tangential_speed;
  const double by_p = 2.0 * vertical_speed;
  return {{lift_per_speed_squared_ * by_t, drag_per_speed_squared_ * by_t,
           normal_per_speed_squared_ * by_t},
          {lift_per_speed_squared_ * by_p, drag_per_speed_squared_ * by_p,
           normal_per_speed_squared_ * by_p}};
}

}  // namespace rotorbeam
