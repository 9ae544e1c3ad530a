// The Riccati differential equation in closed form about X∞ (rde_closed_form.hpp).

#include "rde_closed_form.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

#include "format.hpp"
#include "lapack_prototypes.hpp"

namespace rotorbeam::care {

bool closed_loop_lyapunov(const MatrixXd& closed_loop, const MatrixXd& G, const MatrixXd& r,
                          MatrixXd& W, MatrixXd& W_error, MatrixXd& Y, std::string& why) {
  const int n = fortran_int(closed_loop.rows());
  // Ā = U T Uᵀ (dgees), then T Y + Y Tᵀ = −Uᵀ G U (SB03MY with op(T) = Tᵀ), W = U Y Uᵀ.
  MatrixXd T = closed_loop;
  MatrixXd U(n, n);
  VectorXd wr(n), wi(n);
  std::vector<int> bwork(static_cast<std::size_t>(n));
  int sdim = 0, info = 0, query = -1;
  double optimal = 0;
  dgees_("V", "N", select_none, &n, T.data(), &n, &sdim, wr.data(), wi.data(), U.data(), &n,
         &optimal, &query, bwork.data(), &info, 1, 1);
  const int lwork = std::max(static_cast<int>(optimal), 3 * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgees_("V", "N", select_none, &n, T.data(), &n, &sdim, wr.data(), wi.data(), U.data(), &n,
         work.data(), &lwork, bwork.data(), &info, 1, 1);
  if (info != 0) {
    why = format("the Schur form of the closed loop A − G X∞ failed (dgees info %d)", info);
    return false;
  }
  // Stable to working precision relative to its size: the Gramian is then finite.
  const double abscissa = wr.maxCoeff();
  const double size = T.norm();
  if (!(abscissa < -static_cast<double>(n) * kEps * size)) {
    why = format("the closed loop A − G X∞ is not stable (max Re λ = %.3g)", abscissa);
    return false;
  }
  const MatrixXd UtGU = U.transpose() * G * U;
  MatrixXd C = -0.5 * (UtGU + UtGU.transpose());
  double scale = 1;
  sb03my_("T", &n, T.data(), &n, C.data(), &n, &scale, &info, 1);
  if (info < 0 || !(scale > 0)) {
    why = format("the Lyapunov solve for W failed (SB03MY info %d)", info);
    return false;
  }
  W = U * (C / scale) * U.transpose();
  symmetrize(W);
  // One step of iterative refinement, W += V with Ā V + V Āᵀ = −(Ā W + W Āᵀ + G) (the
  // residual in double): W's error is what limits the closed form on stiff problems. The same
  // step once more gives W_error, the refined W's first-order error (D80).
  const auto correction = [&](MatrixXd& out) {
    const MatrixXd residual = closed_loop * W + W * closed_loop.transpose() + G;
    const MatrixXd UtRU = U.transpose() * residual * U;
    MatrixXd V = -0.5 * (UtRU + UtRU.transpose());
    double scale_v = 1;
    sb03my_("T", &n, T.data(), &n, V.data(), &n, &scale_v, &info, 1);
    out = U * (V / std::max(scale_v, kEps)) * U.transpose();
    symmetrize(out);
  };
  correction(W_error);
  W += W_error;
  correction(W_error);
  // Tᵀ Z + Z T = −Uᵀ r U (SB03MY with op(T) = T), Y = U Z Uᵀ.
  const MatrixXd UtrU = U.transpose() * r * U;
  MatrixXd Z = -0.5 * (UtrU + UtrU.transpose());
  double scale_y = 1;
  sb03my_("N", &n, T.data(), &n, Z.data(), &n, &scale_y, &info, 1);
  if (info < 0 || !(scale_y > 0)) {
    why = format("the Lyapunov solve for the residual's effect failed (SB03MY info %d)", info);
    return false;
  }
  Y = U * (Z / scale_y) * U.transpose();
  symmetrize(Y);
  if (!W.allFinite() || !Y.allFinite()) {
    why = "the closed-loop Lyapunov solves gave non-finite entries";
    return false;
  }
  return true;
}

bool closed_form_solution(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q,
                          const MatrixXd& Qf, const MatrixXd& X_infinity,
                          const std::vector<double>& backward_times, double min_rcond,
                          ClosedForm& out, std::string& why) {
  const Index n = A.rows();
  const MatrixXd closed_loop = A - G * X_infinity;
  // X∞'s own residual r: the closed form solves the equation with Q − r; its effect on X(τ)
  // is, to first order, Y − e^{Āᵀτ} Y e^{Āτ} with Āᵀ Y + Y Ā + r = 0 (docs/model.md (D80)).
  const MatrixXd r = A.transpose() * X_infinity + X_infinity * A - X_infinity * G * X_infinity + Q;
  MatrixXd W, W_error, Y;
  if (!closed_loop_lyapunov(closed_loop, G, r, W, W_error, Y, why)) return false;
  const MatrixXd Delta0 = Qf - X_infinity;  // (D77): Δ(0)
  const MatrixXd identity = MatrixXd::Identity(n, n);
  const double rounding = kEps * static_cast<double>(n);
  out.X.assign(backward_times.size(), MatrixXd());
  out.relative_error_estimate = 0;
  for (std::size_t k = 0; k < backward_times.size(); ++k) {
    const double tau = backward_times[k];
    if (tau == 0) {  // the terminal condition itself
      out.X[k] = 0.5 * (Qf + Qf.transpose());
      continue;
    }
    const MatrixXd E = (closed_loop * tau).exp();  // e^{Āτ}, decaying
    MatrixXd Gamma = W - E * W * E.transpose();    // ∫₀^τ e^{Ās} G e^{Āᵀs} ds ⪰ 0
    symmetrize(Gamma);
    // (D78): (I + Δ₀ Γ)⁻¹ Δ₀, the form of (D77) that never inverts Δ₀. I + Δ₀ Γ(τ) is the
    // U block of the Hamiltonian flow, regular wherever X(t_f − τ) exists.
    const Eigen::PartialPivLU<MatrixXd> lu(identity + Delta0 * Gamma);
    const double rcond = lu.rcond();
    if (!(rcond >= min_rcond)) {
      why = format("I + Δ₀ Γ(τ) is singular to working precision at τ = %.6g s (rcond %.3g)", tau,
                   rcond);
      return false;
    }
    MatrixXd N = lu.solve(Delta0);
    symmetrize(N);
    MatrixXd& X = out.X[k];
    X = X_infinity + E.transpose() * N * E;
    symmetrize(X);
    if (!X.allFinite()) {
      why = format("the closed form is not finite at τ = %.6g s", tau);
      return false;
    }
    // First-order error estimate (D80), entry by entry (so that it does not depend on the
    // scaling of the states): the residual's effect; rounding in Γ's difference,
    // |δΓ| ≤ nε (|W| + |E||W||E|ᵀ), carried as Eᵀ N δΓ N E (δN = −M⁻¹ Δ₀ δΓ N, M⁻¹ Δ₀ = N);
    // in the LU, |δM| ≤ nε (I + |Δ₀||Γ|), carried as Eᵀ M⁻¹ δM N E; in X∞ + Δ.
    const MatrixXd abs_E = E.cwiseAbs();
    const MatrixXd abs_NE = (N * E).cwiseAbs();
    const MatrixXd abs_W = W.cwiseAbs();
    const MatrixXd gamma_bound = rounding * (abs_W + abs_E * abs_W * abs_E.transpose());
    const MatrixXd lu_bound = rounding * (identity + Delta0.cwiseAbs() * Gamma.cwiseAbs());
    const MatrixXd left_lu = (E.transpose() * lu.inverse()).cwiseAbs();
    const double carried =
        (Y - E.transpose() * Y * E).norm() +
        (E.transpose() * N * (W_error - E * W_error * E.transpose()) * N * E).norm();
    const double rounded = (abs_NE.transpose() * gamma_bound * abs_NE).norm() +
                           (left_lu * lu_bound * abs_NE).norm() +
                           rounding * (X_infinity.cwiseAbs() + X.cwiseAbs()).norm();
    const double size = std::max(X.norm(), std::numeric_limits<double>::min());
    out.relative_error_estimate = std::max(out.relative_error_estimate, (carried + rounded) / size);
  }
  return true;
}

}  // namespace rotorbeam::care
