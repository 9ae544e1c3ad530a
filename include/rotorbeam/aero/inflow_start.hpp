#pragma once
// What a per-station inflow solve keeps between evaluations (BEMT, docs/model.md (D68), (D72)):
// the last answer, the speeds it was solved at and its sensitivities, so that the next solve
// starts from a first-order prediction, and an estimate of the residual's curvature, which
// bounds the error of one Newton step from there. One per load-grid station, in the caller's
// workspace; a default-constructed one means "no previous solve" (a cold start). The answer
// of a solve does not depend on it beyond the solver's tolerance.

#include <limits>

namespace rotorbeam {

struct InflowStart {
  double inflow_angle = std::numeric_limits<double>::quiet_NaN();  ///< φ of the last solve [rad]
  double tangential_speed = 0.0;           ///< U_t at which φ was solved [m/s]
  double climb_speed = 0.0;                ///< V_c at which φ was solved [m/s]
  double angle_by_tangential_speed = 0.0;  ///< dφ/dU_t = −G_Ut/G_φ there [rad·s/m]
  double angle_by_climb_speed = 0.0;       ///< dφ/dV_c = −G_Vc/G_φ there [rad·s/m]
  /// The last residual evaluation: its angle [rad] and slope ∂G/∂φ [m/s per rad] (NaN: none),
  /// for the next curvature estimate.
  double slope_angle = std::numeric_limits<double>::quiet_NaN();
  double slope = std::numeric_limits<double>::quiet_NaN();
  /// |∂²G/∂φ²| / (2 |∂G/∂φ|) from the last two slopes [1/rad] (NaN: not known yet).
  double curvature = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace rotorbeam
