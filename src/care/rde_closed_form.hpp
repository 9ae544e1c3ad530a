#pragma once
// The Riccati differential equation in closed form about the stabilizing CARE solution
// (docs/model.md (D77)–(D78)): the closed-loop Lyapunov equation for W and the difference
// Δ(τ) = X(t_f − τ) − X∞. Private to src/care/.

#include <string>
#include <vector>

#include "dense_kernels.hpp"

namespace rotorbeam::care {

/// W of Ā W + W Āᵀ + G = 0 with one step of iterative refinement, its first-order error (the
/// same equation with W's residual in double as right side), and Y of Āᵀ Y + Y Ā + r = 0, for
/// a stable Ā (Bartels–Stewart: LAPACK dgees once, SLICOT SB03MY four times). False, with `why`,
/// when Ā is not stable to working precision or a solve fails.
bool closed_loop_lyapunov(const MatrixXd& closed_loop, const MatrixXd& G, const MatrixXd& r,
                          MatrixXd& W, MatrixXd& W_error, MatrixXd& Y, std::string& why);

/// X(t_f − τ_k) and the largest estimated relative error over the times.
struct ClosedForm {
  std::vector<MatrixXd> X;
  double relative_error_estimate = 0;  ///< [-] max over k of the first-order estimate (D80)
};

/// X at each backward time τ_k = t_f − t_k [s] (any order) of −Ẋ = AᵀX + XA − XGX + Q,
/// X(t_f) = Q_f, from the stabilizing X∞: Δ(τ) = e^{Āᵀτ} (I + Δ₀ Γ(τ))⁻¹ Δ₀ e^{Āτ} (D78).
/// False, with `why`, when Ā is not stable or I + Δ₀ Γ(τ) has rcond below `min_rcond`.
bool closed_form_solution(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q,
                          const MatrixXd& Qf, const MatrixXd& X_infinity,
                          const std::vector<double>& backward_times, double min_rcond,
                          ClosedForm& out, std::string& why);

}  // namespace rotorbeam::care
