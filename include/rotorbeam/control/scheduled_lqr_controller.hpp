#pragma once
// Gain-scheduled LQR of the hub's spin rate (docs/model.md §10, (D95)–(D96)),
// control.mode = "lqr-scheduled": the baseline a control engineer would compare the SDRE with.
//
// Design, once, at construction: at each speed Ω_k of control.schedule_speeds, the SDRE's design
// at the hover trim (SdreController::design_at_trim: z = 0, so A_k is the Jacobian there, B_k the
// input matrix at the trim; the same weights, inputs and [control.model]) and the stabilizing
// CARE solution P_k, K_k = R⁻¹ B_kᵀ P_k.
// In the loop: no Riccati solve. The gain is interpolated linearly in the measured spin rate θ̇,
// entry by entry, between the two grid speeds around it; the controller state z and the
// feed-forward u_ff are the SDRE's (trim at ω_d(t), D47–D48), u = u_ff − K(θ̇) z.
//
// Outside the grid: the reference ω_d(t) must lie in it (checked when the configuration is
// read, ControlOptions::validate_reference); a measured θ̇ outside it (the start of a step
// spin-up, an overshoot) takes the gain of the nearest end of the grid, and the updates that
// did so are counted (summary.json "controller"."schedule"."clamped_updates").

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "rotorbeam/control/controller.hpp"
#include "rotorbeam/control/sdre_controller.hpp"

namespace rotorbeam {

class ScheduledLqrController final : public Controller {
 public:
  /// As SdreController's constructor; options.schedule_speeds is the grid [rad/s]. When a grid
  /// speed has no stabilizing CARE solution, the first update (and gain_at) throws RunError
  /// naming the speed: the run fails as an SDRE run without a solution does.
  ScheduledLqrController(const ControlOptions& options, const Dynamics& plant,
                         std::unique_ptr<Dynamics> model,
                         const Eigen::Ref<const Eigen::VectorXd>& initial_state);

  void update(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
              Eigen::Ref<Eigen::VectorXd> input) override;
  double update_period() const override { return design_.update_period(); }
  ControllerStatistics statistics() const override;
  std::string name() const override { return to_string(ControlMode::lqr_scheduled); }

  /// K (inputs × z) at the spin rate `speed` [rad/s], clamped to the grid (D96).
  Eigen::MatrixXd gain_at(double speed) const;
  const std::vector<double>& speeds() const { return speeds_; }
  /// The gains at the grid speeds (D95).
  const std::vector<Eigen::MatrixXd>& gains() const { return gains_; }
  /// The SDRE whose machinery designs the gains and forms z.
  const SdreController& design() const { return design_; }

 private:
  SdreController design_;
  std::vector<double> speeds_;
  std::vector<Eigen::MatrixXd> gains_;
  std::vector<SdreDesign> designs_;  ///< (A_k, B_k) for the sampled-loop check
  Eigen::VectorXd z_, feedforward_;
  Eigen::MatrixXd gain_;
  ScheduleStatistics statistics_;
  bool checked_ = false;
  std::string design_failure_;  ///< why the design failed; empty when it did not
};

}  // namespace rotorbeam
