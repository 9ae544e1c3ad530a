// The Riccati differential equation in closed form about X∞ (rde_closed_form.hpp).

#include "rde_closed_form.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

#include "format.hpp"
#include "lapack_prototypes.hpp"

namespace rotorbeam::care {

bool closed_loop_gramians(const MatrixXd& closed_loop, const MatrixXd& G, MatrixXd& W, MatrixXd& P,
                          std::string& why) {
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
  // Tᵀ Z + Z T = −I (SB03MY with op(T) = T), P = U Z Uᵀ.
  MatrixXd Z = -MatrixXd::Identity(n, n);
  double scale_p = 1;
  sb03my_("N", &n, T.data(), &n, Z.data(), &n, &scale_p, &info, 1);
  if (info < 0 || !(scale_p > 0)) {
    why = format("the Lyapunov solve for P failed (SB03MY info %d)", info);
    return false;
  }
  P = U * (Z / scale_p) * U.transpose();
  symmetrize(P);
  if (!W.allFinite() || !P.allFinite()) {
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
  MatrixXd W, P;
  if (!closed_loop_gramians(closed_loop, G, W, P, why)) return false;
  const MatrixXd Delta0 = Qf - X_infinity;  // (D76): Δ(0)
  const MatrixXd identity = MatrixXd::Identity(n, n);
  // X∞'s own residual: the closed form solves the equation with Q − r(X∞) (docs/model.md §16).
  const double residual =
      (A.transpose() * X_infinity + X_infinity * A - X_infinity * G * X_infinity + Q).norm();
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
    // (D77): (I + Δ₀ Γ)⁻¹ Δ₀, the form of (D76) that never inverts Δ₀. I + Δ₀ Γ(τ) is the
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
    // First-order error estimate (D79): X∞'s residual carried by the closed loop over τ,
    // ‖r‖ ‖P − Eᵀ P E‖; rounding in X∞ + Δ, in the LU (κ(M) ‖N‖) and in Γ's difference
    // (ε ‖W‖ ‖N‖², since δN = M⁻¹ Δ₀ δΓ N and M⁻¹ Δ₀ = N), each through Eᵀ · E.
    const double e2 = E.squaredNorm();
    const double n_norm = N.norm();
    const double carried = residual * (P - E.transpose() * P * E).norm();
    const double rounded =
        rounding * (X_infinity.norm() + e2 * n_norm * (1 / rcond + W.norm() * n_norm));
    const double size = std::max(X.norm(), std::numeric_limits<double>::min());
    out.relative_error_estimate = std::max(out.relative_error_estimate, (carried + rounded) / size);
  }
  return true;
}

}  // namespace rotorbeam::care
