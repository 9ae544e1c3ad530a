#pragma once
// What the time loop asks of a control law: the input u = [F, T] for the current state.
// The loop calls update() at the control rate and holds u in between (sample-and-hold).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "rotorbeam/control/control_options.hpp"
#include "rotorbeam/model/dynamics.hpp"

namespace rotorbeam {

/// What an SDRE controller counts over a run (summary.json "controller").
struct SdreStatistics {
  DiscretizationMethod model = DiscretizationMethod::finite_difference;  ///< the one it designs on
  int model_beam_coordinates = 0;                ///< beam coordinates of that model [-]
  int controller_states = 0;                     ///< size of z [-]
  ControlInputs inputs = ControlInputs::torque;  ///< the inputs it acts on
  long riccati_solves = 0;                       ///< Riccati solutions computed (direct or warm)
  long direct_solves = 0;                        ///< cold solves, fallbacks included
  long newton_updates = 0;                       ///< warm updates by full Newton–Kleinman
  long chord_updates = 0;                        ///< warm updates by chord steps
  long extrapolated_solutions = 0;       ///< warm updates accepted from the extrapolated start
  long reused_solutions = 0;             ///< updates that kept the previous solution
  long lyapunov_certificates = 0;        ///< solutions certified stabilizing by the Lyapunov test
  long lyapunov_solves = 0;              ///< Lyapunov equations solved in warm updates
  long newton_fallbacks = 0;             ///< warm updates that fell back to the direct solve
  double worst_relative_residual = 0.0;  ///< largest relative CARE residual [-]
  double solver_seconds = 0.0;           ///< wall time in the Riccati solver [s]
  double mean_direct_seconds = 0.0;      ///< per cold solve, fallbacks excluded [s]
  double mean_warm_seconds = 0.0;        ///< per warm update [s]
  double max_abs_torque = 0.0;           ///< largest |T| commanded [N·m]
  double max_abs_force = 0.0;            ///< largest |F| commanded [N]
  long saturated_updates = 0;            ///< updates whose torque hit control.torque_limit
};

/// What the gain-scheduled LQR counts (summary.json "controller"."schedule", D95–D96).
struct ScheduleStatistics {
  std::vector<double> speeds;   ///< the grid [rad/s]
  double design_seconds = 0.0;  ///< wall time of the grid's CARE solves, at construction [s]
  double gain_seconds = 0.0;    ///< wall time interpolating gains in the loop [s]
  long updates = 0;             ///< control updates [-]
  long clamped_updates = 0;     ///< updates whose measured θ̇ was outside the grid (clamped)
  double lowest_speed = 0.0;    ///< lowest measured θ̇ seen [rad/s]
  double highest_speed = 0.0;   ///< highest measured θ̇ seen [rad/s]
};

/// What the finite-horizon controller counts (summary.json "controller"."finite_horizon").
struct FiniteHorizonStatistics {
  bool receding = true;               ///< receding horizon, or fixed final time
  double horizon = 0.0;               ///< control.horizon T [s] (receding)
  double final_time = 0.0;            ///< control.final_time t_f [s] (fixed time)
  double q_final_scale = 1.0;         ///< Q_f = q_final_scale · Q [-]
  long rde_solves = 0;                ///< X(0) computed by the closed form about X∞ (D78)
  long rde_fallbacks = 0;             ///< X(0) by the full solver (Hamiltonian steps) instead
  long after_final_time = 0;          ///< updates at t ≥ t_f, with the infinite-horizon gain
  double rde_seconds = 0.0;           ///< wall time of the X(0) computations [s]
  double worst_error_estimate = 0.0;  ///< largest closed-form error estimate (D80) [-]
};

/// Figures of a controller for the run's summary; empty for a controller without any.
struct ControllerStatistics {
  std::optional<SdreStatistics> sdre;
  std::optional<ScheduleStatistics> schedule;
  std::optional<FiniteHorizonStatistics> finite_horizon;
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Computes u = [F, T] at time t [s] for state x. May throw RunError (e.g. no stabilizing
  /// Riccati solution); the loop then stops and reports it.
  virtual void update(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                      Eigen::Ref<Eigen::VectorXd> input) = 0;
  /// Time between updates [s]; 0 means every integration step.
  virtual double update_period() const { return 0.0; }
  /// Figures for the run's summary (solver counts, worst residual, …).
  virtual ControllerStatistics statistics() const { return {}; }
  virtual std::string name() const = 0;
};

/// Open loop: a constant hub force F [N] and torque T [N·m].
class ConstantInput final : public Controller {
 public:
  ConstantInput(double force, double torque) : force_(force), torque_(torque) {}
  void update(double, const Eigen::Ref<const Eigen::VectorXd>&,
              Eigen::Ref<Eigen::VectorXd> input) override {
    input << force_, torque_;
  }
  std::string name() const override { return to_string(ControlMode::open_loop); }

 private:
  double force_;
  double torque_;
};

}  // namespace rotorbeam
