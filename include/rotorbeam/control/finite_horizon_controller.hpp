#pragma once
// Finite-horizon control of the hub's spin rate (docs/model.md §16, (D97)–(D98)),
// control.mode = "finite-horizon": at each update the SDRE's frozen pair (A(z), B(x)), weights
// Q, R and controller state z (sdre_controller.hpp), and the gain of the Riccati differential
// equation (D76) at the start of the remaining horizon,
//
//     K = R⁻¹ Bᵀ X(0),   −Ẋ = AᵀX + XA − XBR⁻¹BᵀX + Q on [0, τ],   X(τ) = Q_f = s_f Q,
//     τ = T (receding, control.horizon)   or   τ = t_f − t (fixed time, control.final_time),
//
// with s_f = control.q_final_scale. X(0) is the closed form about X∞ (D78) with the X∞ of the
// SDRE's warm Newton–Kleinman update (riccati_differential_about): "warm" is the CARE's warm
// start, the closed form itself is direct. When the closed form is impossible (I + Δ₀Γ singular)
// or its error estimate (D80) is above kMaxErrorEstimate, X(0) comes from Hamiltonian steps.
// A fixed-time manoeuvre ends at t_f; from then on the controller applies the infinite-horizon
// (SDRE) gain, and counts those updates.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "rotorbeam/control/controller.hpp"
#include "rotorbeam/control/sdre_controller.hpp"

namespace rotorbeam {

/// What one X(0) computation did.
struct FiniteHorizonGain {
  Eigen::MatrixXd X;            ///< X(0) [units of Q · s]
  Eigen::MatrixXd K;            ///< R⁻¹ Bᵀ X(0)
  bool fallback = false;        ///< Hamiltonian steps instead of the closed form
  double error_estimate = 0.0;  ///< the closed form's estimate (D80) [-]
};

/// K(0) of (D97) for the pair (A, B), weights Q, R (R diagonal or not), terminal weight Qf and
/// the horizon τ > 0 [s], from the stabilizing X∞ of the same CARE.
FiniteHorizonGain finite_horizon_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      const Eigen::MatrixXd& R, const Eigen::MatrixXd& Q,
                                      const Eigen::MatrixXd& Qf, const Eigen::MatrixXd& X_infinity,
                                      double horizon);

class FiniteHorizonController final : public Controller {
 public:
  /// The closed form is kept while its relative error estimate (D80) is at most this [-]: the
  /// gains of the FD SDRE equations are reproducible to about 1 % anyway (docs/model.md §10).
  static constexpr double kMaxErrorEstimate = 1e-3;

  /// As SdreController's constructor; options.horizon or options.final_time (one of them > 0).
  FiniteHorizonController(const ControlOptions& options, const Dynamics& plant,
                          std::unique_ptr<Dynamics> model,
                          const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                          RiccatiExportSink export_sink = {});

  void update(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
              Eigen::Ref<Eigen::VectorXd> input) override;
  double update_period() const override { return sdre_.update_period(); }
  ControllerStatistics statistics() const override;
  std::string name() const override { return to_string(ControlMode::finite_horizon); }

  /// The remaining horizon τ at `time` [s]: T, or t_f − t (≤ 0 after the manoeuvre).
  double horizon_at(double time) const;
  /// The gain of the last update (inputs × z).
  const Eigen::MatrixXd& last_gain() const { return gain_; }
  const SdreController& sdre() const { return sdre_; }

 private:
  SdreController sdre_;
  bool receding_;
  Eigen::MatrixXd gain_;
  FiniteHorizonStatistics statistics_;
  bool checked_ = false;
};

}  // namespace rotorbeam
