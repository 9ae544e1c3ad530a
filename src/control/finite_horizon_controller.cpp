#include "rotorbeam/control/finite_horizon_controller.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>

#include "rotorbeam/care/riccati_differential.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

FiniteHorizonGain finite_horizon_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      const Eigen::MatrixXd& R, const Eigen::MatrixXd& Q,
                                      const Eigen::MatrixXd& Qf, const Eigen::MatrixXd& X_infinity,
                                      double horizon) {
  const Eigen::LLT<Eigen::MatrixXd> r_factor(R);
  const Eigen::MatrixXd G = B * r_factor.solve(B.transpose());  // B R⁻¹ Bᵀ
  FiniteHorizonGain gain;
  bool closed = false;
  try {
    RiccatiDifferentialResult result =
        riccati_differential_about(A, G, Q, Qf, X_infinity, horizon, {0.0});
    gain.error_estimate = result.closed_form_error_estimate;
    if (gain.error_estimate <= FiniteHorizonController::kMaxErrorEstimate) {
      gain.X = std::move(result.X.front());
      closed = true;
    }
  } catch (const RunError&) {  // I + Δ₀Γ singular to working precision, or Ā not stable
  }
  if (!closed) {
    RiccatiDifferentialOptions options;
    options.method = RiccatiDifferentialMethod::hamiltonian_steps;
    gain.X =
        std::move(solve_riccati_differential(A, B, R, Q, Qf, horizon, {0.0}, options).X.front());
    gain.fallback = true;
  }
  gain.K = r_factor.solve(B.transpose() * gain.X);
  return gain;
}

FiniteHorizonController::FiniteHorizonController(
    const ControlOptions& options, const Dynamics& plant, std::unique_ptr<Dynamics> model,
    const Eigen::Ref<const Eigen::VectorXd>& initial_state, RiccatiExportSink export_sink)
    : sdre_(options, plant, std::move(model), initial_state, std::move(export_sink)),
      receding_(options.horizon > 0.0) {
  if (!(options.horizon > 0.0) && !(options.final_time > 0.0)) {
    throw InputError(
        "control.mode = \"finite-horizon\" needs control.horizon > 0 [s] or "
        "control.final_time > 0 [s]");
  }
  statistics_.receding = receding_;
  statistics_.horizon = options.horizon;
  statistics_.final_time = options.final_time;
  statistics_.q_final_scale = options.q_final_scale;
}

double FiniteHorizonController::horizon_at(double time) const {
  const ControlOptions& options = sdre_.options();
  return receding_ ? options.horizon : options.final_time - time;
}

void FiniteHorizonController::update(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                                     Eigen::Ref<Eigen::VectorXd> input) {
  const SdreDesign& d = sdre_.solve(time, state);  // the pair, and X∞ warm
  const double horizon = horizon_at(time);
  // A horizon below a nanosecond is the end of the manoeuvre: X = Q_f there, and after it the
  // manoeuvre is over.
  if (horizon <= 1e-9) {
    gain_ = sdre_.last_riccati().K;
    ++statistics_.after_final_time;
  } else {
    const auto start = std::chrono::steady_clock::now();
    const FiniteHorizonGain gain = finite_horizon_gain(
        d.A, d.B, d.R, d.Q, sdre_.options().q_final_scale * d.Q, sdre_.last_riccati().X, horizon);
    statistics_.rde_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++statistics_.rde_solves;
    if (gain.fallback) ++statistics_.rde_fallbacks;
    if (std::isfinite(gain.error_estimate))
      statistics_.worst_error_estimate =
          std::max(statistics_.worst_error_estimate, gain.error_estimate);
    gain_ = gain.K;
  }
  sdre_.apply_feedback(d.feedforward, gain_, d.z, input);
  if (!checked_) {
    checked_ = true;
    if (sdre_.update_period() > 0.0) sdre_.check_sampled_loop(d.A, d.B, gain_);
  }
}

ControllerStatistics FiniteHorizonController::statistics() const {
  ControllerStatistics s = sdre_.statistics();
  s.finite_horizon = statistics_;
  return s;
}

}  // namespace rotorbeam
