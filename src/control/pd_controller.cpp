#include "rotorbeam/control/pd_controller.hpp"

#include <algorithm>

#include "common/checks.hpp"
#include "rotorbeam/model/dynamics.hpp"

namespace rotorbeam {

void PdGains::validate() const {
  require_at_least("control.pd_kp", kp, 0.0, true, "must be zero or positive [N·m/rad]");
  require_at_least("control.pd_kd", kd, 0.0, true, "must be zero or positive [N·m·s/rad]");
  require_finite("control.omega_ref", omega_ref, "rad/s");
  require_at_least("control.torque_limit", torque_limit, 0.0, true,
                   "must be positive [N·m] (or 0 for no limit)");
  require_at_least("control.rate_hz", rate_hz, 0.0, true,
                   "must be positive [Hz] (or 0 to update at every step)");
}

namespace {
PdGains gains_of(const ControlOptions& options) {
  PdGains gains;
  gains.kp = options.pd_kp;
  gains.kd = options.pd_kd;
  gains.omega_ref = options.omega_ref;
  gains.torque_limit = options.torque_limit;
  gains.rate_hz = options.rate_hz;
  return gains;
}
}  // namespace

PdController::PdController(const PdGains& gains, double initial_angle)
    : gains_(gains), initial_angle_(initial_angle) {
  gains_.validate();
}

PdController::PdController(const ControlOptions& options, double initial_angle)
    : PdController(gains_of(options), initial_angle) {}

// docs/model.md (D75).
double PdController::torque(double time, double angle, double angular_velocity) const {
  const double angle_error = initial_angle_ + gains_.omega_ref * time - angle;  // θ_d − θ [rad]
  const double speed_error = gains_.omega_ref - angular_velocity;               // [rad/s]
  const double torque = gains_.kp * angle_error + gains_.kd * speed_error;
  if (gains_.torque_limit > 0.0)
    return std::clamp(torque, -gains_.torque_limit, gains_.torque_limit);
  return torque;
}

void PdController::update(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                          Eigen::Ref<Eigen::VectorXd> input) {
  input[input_index::kForce] = 0.0;
  input[input_index::kTorque] =
      torque(time, state[state_index::kAngle], state[state_index::kAngularVelocity]);
}

}  // namespace rotorbeam
