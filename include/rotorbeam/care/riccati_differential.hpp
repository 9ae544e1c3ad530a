#pragma once
// The Riccati differential equation of the finite-horizon LQ problem (docs/model.md §16,
// (D76)–(D80)): over a horizon t_f [s], the gain K(t) = R⁻¹ Bᵀ X(t) with
//
//     −Ẋ = Aᵀ X + X A − X G X + Q,     X(t_f) = Q_f,     G = B R⁻¹ Bᵀ,
//
// integrated backwards from t_f. A n×n [1/s], B n×m, Q n×n symmetric, R m×m symmetric
// positive definite, Q_f n×n symmetric positive semidefinite. As t_f → ∞, X(0) tends to the
// stabilizing solution X∞ of the algebraic equation (riccati.hpp).
//
// Methods (RiccatiDifferentialMethod; why these two: docs/model.md §16)
//  - closed form about X∞ (D77)–(D78): with the closed loop Ā = A − G X∞ and W solving
//    Ā W + W Āᵀ + G = 0, the difference Δ(τ) = X(t_f − τ) − X∞ is
//        Δ(τ) = e^{Āᵀτ} (I + Δ₀ Γ(τ))⁻¹ Δ₀ e^{Āτ},   Γ(τ) = W − e^{Āτ} W e^{Āᵀτ},  Δ₀ = Q_f − X∞,
//    the form of (D77) that never inverts Δ₀, so Q_f = X∞ and rank-deficient differences need
//    nothing special. Cost per time: one matrix exponential (Eigen's MatrixFunctions:
//    scaling and squaring with a [13/13] Padé approximant, Higham 2005) and one LU of order n;
//    X(0) alone is one of each after the CARE solve and four triangular Lyapunov solves with
//    one Schur form (Bartels–Stewart, LAPACK dgees and SLICOT SB03MY: W, one refinement step
//    of W, and the two terms of the error estimate). It carries X∞'s residual and W's error;
//    its first-order error estimate (D80) decides, in the automatic method, whether it is
//    kept.
//  - Hamiltonian steps (D79): the Davison–Maki propagation with re-initialisation at every
//    step, X ← (Φ₂₁ + Φ₂₂ X)(Φ₁₁ + Φ₁₂ X)⁻¹ with Φ = e^{H h}, exact up to rounding for any
//    step h; h is limited so that the Hamiltonian's fastest growth e^{ρh} stays moderate. For
//    problems without a stabilizing X∞ (not stabilizable, or eigenvalues of the Hamiltonian
//    on the imaginary axis), when the closed form's LU is singular to working precision, and
//    when the closed form's estimate is above `closed_form_tolerance` (short horizons of the
//    badly scaled FD SDRE equations). Known limit: on some stiff SDRE matrices (AM n = 5,
//    FD N = 11) the steps lose accuracy, 1e-5 to 1e-4 over 1 s (docs/model.md §16).
//
// Errors: bad input (sizes, non-finite entries, Q, R, Q_f not symmetric, R not positive
// definite, Q_f not positive semidefinite, t_f ≤ 0, a time outside [0, t_f]) throws
// InputError naming the argument; a problem without a solution on the horizon (X escapes to
// infinity, possible when Q is indefinite) or a forced closed form without X∞ throws RunError.
//
// References
//   E. J. Davison, M. C. Maki, The numerical solution of the matrix Riccati differential
//     equation, IEEE TAC 18 (1973); C. S. Kenney, R. B. Leipnik, Numerical integration of the
//     differential matrix Riccati equation, IEEE TAC 30 (1985).
//   B. D. O. Anderson, J. B. Moore, Optimal Control: Linear Quadratic Methods (1990), §3.3.
//   N. J. Higham, The scaling and squaring method for the matrix exponential revisited,
//     SIAM J. Matrix Anal. Appl. 26 (2005).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "rotorbeam/care/riccati.hpp"

namespace rotorbeam {

/// How X(t) is computed.
enum class RiccatiDifferentialMethod {
  automatic,    ///< closed form when X∞ exists and its LU is regular, else Hamiltonian steps
  closed_form,  ///< closed form about X∞ (D77)–(D78); RunError when there is no X∞
  hamiltonian_steps,  ///< Davison–Maki steps with re-initialisation (D79)
};

const char* to_string(RiccatiDifferentialMethod method);

/// Settings of a solve.
struct RiccatiDifferentialOptions {
  RiccatiDifferentialMethod method = RiccatiDifferentialMethod::automatic;
  CareOptions care;  ///< the X∞ solve (closed form)
  /// [-] Hamiltonian steps: the step h keeps ρ h ≤ this, ρ = max |Re λ(H)| [1/s] (growth of
  /// the propagated basis ≤ e^{this} per step)
  double max_growth_per_step = 1.0;
  /// [-] closed form: below this reciprocal condition number of I + Δ₀ Γ(τ) the automatic
  /// method switches to Hamiltonian steps (the forced closed form throws RunError)
  double min_rcond = 1e-12;
  /// [-] automatic method: the closed form is kept when its estimated relative error (D80) is
  /// at most this at every requested time, else Hamiltonian steps. The estimate grows with
  /// X∞'s residual and with the cancellation in X∞ + Δ when ‖X∞‖ ≫ ‖X(t)‖ (short horizons of
  /// badly scaled problems such as the FD SDRE equations).
  double closed_form_tolerance = 1e-9;

  /// Throws InputError naming the first setting out of range.
  void validate() const;
};

/// X(t) at the requested times, in their order.
struct RiccatiDifferentialResult {
  std::vector<double> times;       ///< [s] as requested, in [0, t_f]
  std::vector<Eigen::MatrixXd> X;  ///< X(times[k]), n×n symmetric
  std::vector<Eigen::MatrixXd> K;  ///< R⁻¹ Bᵀ X(times[k]), m×n (empty when only G was given)
  RiccatiDifferentialMethod method = RiccatiDifferentialMethod::automatic;  ///< the one used
  std::string message;        ///< one line: why the fallback was taken, empty otherwise
  CareResult care;            ///< the X∞ solve (status none-computed when it was not tried)
  bool care_tried = false;    ///< whether `care` holds a solve
  int hamiltonian_steps = 0;  ///< Davison–Maki steps taken (0 for the closed form)
  /// [-] closed form: the largest estimated relative error ‖δX‖_F / ‖X‖_F over the times (D80),
  /// also when the automatic method then took Hamiltonian steps; NaN when not computed
  double closed_form_error_estimate = std::numeric_limits<double>::quiet_NaN();
  double seconds = 0;  ///< [s] wall-clock time of the call
};

/// X(t) of −Ẋ = AᵀX + XA − XBR⁻¹BᵀX + Q, X(t_f) = Q_f, at each of `times` (in [0, t_f]).
RiccatiDifferentialResult solve_riccati_differential(
    const MatrixRef& A, const MatrixRef& B, const MatrixRef& R, const MatrixRef& Q,
    const MatrixRef& Qf, double horizon, const std::vector<double>& times,
    const RiccatiDifferentialOptions& options = {});
/// The same with G = B R⁻¹ Bᵀ given instead of B and R (no gains in the result).
RiccatiDifferentialResult solve_riccati_differential_with_g(
    const MatrixRef& A, const MatrixRef& G, const MatrixRef& Q, const MatrixRef& Qf, double horizon,
    const std::vector<double>& times, const RiccatiDifferentialOptions& options = {});

/// X(0) alone: one exponential and one LU after the X∞ and W solves (closed form).
Eigen::MatrixXd riccati_differential_initial(const MatrixRef& A, const MatrixRef& B,
                                             const MatrixRef& R, const MatrixRef& Q,
                                             const MatrixRef& Qf, double horizon,
                                             const RiccatiDifferentialOptions& options = {});

/// The closed form from an X∞ the caller already has (e.g. the SDRE's warm update): X(t) at
/// `times` given G = B R⁻¹ Bᵀ and a stabilizing X∞ (no gains, `care_tried` false). Throws
/// InputError for bad sizes or times, RunError when A − G X∞ is not stable or I + Δ₀ Γ(τ) is
/// singular to working precision (rcond below `min_rcond`).
RiccatiDifferentialResult riccati_differential_about(const MatrixRef& A, const MatrixRef& G,
                                                     const MatrixRef& Q, const MatrixRef& Qf,
                                                     const MatrixRef& X_infinity, double horizon,
                                                     const std::vector<double>& times,
                                                     double min_rcond = 1e-12);

}  // namespace rotorbeam
