#pragma once
// SDRE control of the hub's angular velocity (docs/model.md §10).
//
// At each control update, on the controller's own model of the beam:
//  1. Reference ω_d(t) (optionally ramped) and trim (Dynamics::trim): c*, a, T* (and F*).
//  2. Controller state z = [ξ, θ̇ − ω_d, c − c*, ċ] (force+torque: [h − h_d, ḣ, ξ, …]), with
//     ξ = θ − θ_d(t), θ_d = θ(0) + ∫ω_d dt: the integral of the speed error, exactly.
//  3. Error dynamics ż = φ(z) + B(x) (u − u_ff), φ(0) = 0. The state-dependent coefficient
//     A(z) = ∫₀¹ ∂φ/∂z(s z) ds (secant, 3-point Gauss–Legendre in s, so φ(z) = A(z) z to
//     quadrature accuracy) or A = ∂φ/∂z(z) (pointwise Jacobian).
//  4. The stabilizing solution P of AᵀP + PA − PBR⁻¹BᵀP + Q = 0 (riccati.hpp): a direct solve
//     at the first update, then Newton–Kleinman warm-started from the previous P.
//  5. u = u_ff − R⁻¹BᵀP z, the torque optionally saturated.
//
// The model the controller designs on may differ from the plant (a 2-mode controller on a
// 41-node FD plant): the plant state is mapped onto the model by its deflection and
// velocity shapes (Dynamics::coordinates_from_shape: sampling at the nodes, or least squares
// onto the modes); the hub states are shared.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <vector>

#include "rotorbeam/care/riccati.hpp"
#include "rotorbeam/control/control_options.hpp"
#include "rotorbeam/control/controller.hpp"
#include "rotorbeam/model/dynamics.hpp"

namespace rotorbeam {

/// Receives the Riccati problem Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q = 0 of the update at `time` [s],
/// at the times of ControlOptions::export_riccati_at (rotorbeam/io/riccati_export.hpp writes
/// them as files).
using RiccatiExportSink =
    std::function<void(double time, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                       const Eigen::MatrixXd& R, const Eigen::MatrixXd& Q)>;

/// One control update's design, exposed for tests and exports.
struct SdreDesign {
  double time = 0.0;            ///< [s]
  double omega_ref = 0.0;       ///< ω_d(t) [rad/s]
  double climb_rate_ref = 0.0;  ///< ḣ_d(t) [m/s], force+torque (D99)
  double height_ref = 0.0;      ///< h_d(t) [m], force+torque
  TrimState trim;
  Eigen::VectorXd model_state;  ///< the plant state mapped onto the controller's model
  Eigen::VectorXd z;            ///< controller state
  Eigen::VectorXd phi;          ///< φ(z): ż with u = u_ff
  Eigen::MatrixXd A;            ///< state-dependent coefficient, φ(z) ≈ A z
  Eigen::MatrixXd B;            ///< ∂ż/∂u for the controlled inputs
  Eigen::MatrixXd Q;
  Eigen::MatrixXd R;
  Eigen::VectorXd feedforward;  ///< u_ff for the controlled inputs
};

class SdreController final : public Controller {
 public:
  /// `model` is the controller's own discretization (nullptr: design on the plant itself).
  /// `export_sink` receives the Riccati problems at options.export_riccati_at (none if empty).
  SdreController(const ControlOptions& options, const Dynamics& plant,
                 std::unique_ptr<Dynamics> model,
                 const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                 RiccatiExportSink export_sink = {});

  void update(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
              Eigen::Ref<Eigen::VectorXd> input) override;
  double update_period() const override {
    return options_.rate_hz > 0.0 ? 1.0 / options_.rate_hz : 0.0;
  }
  ControllerStatistics statistics() const override;
  std::string name() const override { return to_string(ControlMode::sdre); }

  /// Steps 1–3 for the plant state at `time` (no Riccati solve), evaluating model() in
  /// `model_workspace` (made by model().make_workspace(); update() uses the controller's own).
  SdreDesign design(double time, const Eigen::Ref<const Eigen::VectorXd>& plant_state,
                    DynamicsWorkspace& model_workspace) const;
  /// The same in a workspace made for the call (allocates; for tests and exports).
  SdreDesign design(double time, const Eigen::Ref<const Eigen::VectorXd>& plant_state) const;
  /// The design at the hover trim of spin rate `speed` [rad/s] (ḣ = 0, h = h(0), z = 0): A is
  /// the Jacobian there, B the input matrix at the trim (control.mode = "lqr-scheduled", D95).
  SdreDesign design_at_trim(double speed) const;
  /// Steps 1–2 alone in the controller's workspace: z and u_ff for the controlled inputs.
  void error_state(double time, const Eigen::Ref<const Eigen::VectorXd>& plant_state,
                   Eigen::VectorXd& z, Eigen::VectorXd& feedforward);
  /// Steps 1–4 in the controller's workspace: the design and P (warm from the previous
  /// update), counted in statistics(); last_riccati() holds P and K. RunError without a
  /// stabilizing solution.
  const SdreDesign& solve(double time, const Eigen::Ref<const Eigen::VectorXd>& state);
  /// Step 5 with the gain K (inputs × z): u = u_ff − K z, the torque saturated; counted.
  void apply_feedback(const Eigen::VectorXd& feedforward, const Eigen::MatrixXd& K,
                      const Eigen::VectorXd& z, Eigen::Ref<Eigen::VectorXd> input);
  /// (D54): RunError when the loop sampled at control.rate_hz with gain K is unstable at (A, B).
  void check_sampled_loop(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                          const Eigen::MatrixXd& K) const;
  const CareOptions& care_options() const { return care_options_; }
  const ControlOptions& options() const { return options_; }
  const CareResult& last_riccati() const { return riccati_; }
  const Dynamics& model() const { return *model_; }
  int num_controller_states() const { return static_cast<int>(z_indices_.size()); }
  /// The model-state index of each entry of z, and the input index ([F, T]) of each
  /// controlled input: K (inputs × z) acts on the state through them.
  const std::vector<int>& state_indices() const { return z_indices_; }
  const std::vector<int>& input_columns() const { return input_columns_; }

  /// ω_d(t) and θ_d(t) of the reference [rad/s], [rad].
  double reference_speed(double time) const;
  double reference_angle(double time) const;

 private:
  void map_to_model(const Eigen::Ref<const Eigen::VectorXd>& plant_state,
                    Eigen::Ref<Eigen::VectorXd> model_state) const;
  /// Steps 1–2 for d.model_state at the reference (d.omega_ref, θ_d = theta_ref): d.trim, d.z,
  /// the trim state x* and the full feed-forward [F*, T*].
  void trim_and_error(double theta_ref, SdreDesign& d, Eigen::VectorXd& trim_state,
                      Eigen::VectorXd& feedforward_full, DynamicsWorkspace& model_workspace) const;
  /// Step 3 and the weights: d.A, d.phi, d.B, d.Q, d.R, d.feedforward; `omega_rate` = ω̇_d.
  void linearize(const Eigen::VectorXd& trim_state, const Eigen::VectorXd& feedforward_full,
                 double omega_rate, SdreDesign& d, DynamicsWorkspace& model_workspace) const;

  ControlOptions options_;
  const Dynamics& plant_;
  std::unique_ptr<Dynamics> owned_model_;
  const Dynamics* model_;
  /// The scratch of model_'s evaluations (several trims, Jacobians and derivatives per
  /// update), the trim's factorization at ω_d kept from one update to the next. Its own even
  /// when model_ is the plant: the integrator has another.
  std::unique_ptr<DynamicsWorkspace> model_workspace_;
  bool force_and_torque_;
  double initial_angle_;
  double initial_speed_;
  double initial_height_;
  std::vector<int> z_indices_;      ///< model state index of each z entry
  std::vector<int> input_columns_;  ///< input index of each controlled input
  Eigen::VectorXd state_weights_;
  RiccatiExportSink export_sink_;
  std::vector<double> pending_exports_;

  CareOptions care_options_;
  CareWorkspace workspace_;
  CareResult riccati_;
  SdreDesign last_design_;
  bool have_solution_ = false;

  // Figures for the report.
  long solves_ = 0, direct_solves_ = 0, newton_updates_ = 0, reused_ = 0, fallbacks_ = 0;
  long chord_updates_ = 0, extrapolated_ = 0, lyapunov_certificates_ = 0, lyapunov_solves_ = 0;
  long saturated_updates_ = 0;
  double worst_residual_ = 0.0, solver_seconds_ = 0.0, direct_seconds_ = 0.0, warm_seconds_ = 0.0;
  double max_abs_torque_ = 0.0, max_abs_force_ = 0.0;
  double first_update_time_ = -1.0;
};

}  // namespace rotorbeam
