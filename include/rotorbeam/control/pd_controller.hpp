#pragma once
// A PD law on the hub angle (docs/model.md (D75)), control.mode = "pd": the torque that drives
// θ̇ to ω_d through the angle error against θ_d(t) = θ(0) + ω_d t,
//
//     T = k_p (θ_d(t) − θ) + k_d (ω_d − θ̇),   |T| ≤ T_max (0 = no limit),   F = 0.
//
// No model, no trim: the reference point of the SDRE controller (§10) and of a controller
// written in Python (bench/python_bench.py). On a rigid rotor of inertia J without loads the
// error e = θ_d − θ obeys J ë + k_d ė + k_p e = 0.

#include <Eigen/Core>
#include <string>

#include "rotorbeam/control/control_options.hpp"
#include "rotorbeam/control/controller.hpp"

namespace rotorbeam {

/// The gains and limits of the law (the [control] keys pd_kp, pd_kd, omega_ref,
/// torque_limit and rate_hz).
struct PdGains {
  double kp = 0.0;            ///< k_p, on the angle error [N·m/rad]
  double kd = 0.0;            ///< k_d, on the speed error [N·m·s/rad]
  double omega_ref = 0.0;     ///< ω_d [rad/s]
  double torque_limit = 0.0;  ///< T_max [N·m]; 0 = none
  double rate_hz = 0.0;       ///< updates per second; 0 = every step [Hz]
  void validate() const;      ///< InputError naming the control.* key
};

class PdController final : public Controller {
 public:
  /// `initial_angle` is θ(0) [rad], where the reference angle θ_d starts.
  PdController(const PdGains& gains, double initial_angle);
  /// The law of control.mode = "pd": the gains of `options`, θ(0) of `initial`.
  PdController(const ControlOptions& options, double initial_angle);

  void update(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
              Eigen::Ref<Eigen::VectorXd> input) override;
  double update_period() const override {
    return gains_.rate_hz > 0.0 ? 1.0 / gains_.rate_hz : 0.0;
  }
  std::string name() const override { return to_string(ControlMode::pd); }

  /// T [N·m] of (D75) at time t [s] for the hub angle θ [rad] and spin rate θ̇ [rad/s].
  double torque(double time, double angle, double angular_velocity) const;
  const PdGains& gains() const { return gains_; }

 private:
  PdGains gains_;
  double initial_angle_;  ///< θ(0) [rad]
};

}  // namespace rotorbeam
