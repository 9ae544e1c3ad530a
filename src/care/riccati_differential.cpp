// The Riccati differential equation (riccati_differential.hpp): input checks, the X∞ solve,
// the choice between the closed form and Hamiltonian steps, the gains.

#include "rotorbeam/care/riccati_differential.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include "dense_kernels.hpp"
#include "format.hpp"
#include "problem.hpp"
#include "rde_closed_form.hpp"
#include "rde_hamiltonian.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

using care::format;
using Eigen::Index;
using Eigen::MatrixXd;

const char* to_string(RiccatiDifferentialMethod method) {
  switch (method) {
    case RiccatiDifferentialMethod::automatic:
      return "automatic";
    case RiccatiDifferentialMethod::closed_form:
      return "closed-form";
    case RiccatiDifferentialMethod::hamiltonian_steps:
      return "hamiltonian-steps";
  }
  return "?";
}

void RiccatiDifferentialOptions::validate() const {
  care.validate();
  if (!(max_growth_per_step > 0 && max_growth_per_step <= 20)) {
    throw InputError(format("max_growth_per_step = %g: must be in (0, 20]", max_growth_per_step));
  }
  if (!(min_rcond > 0 && min_rcond < 1)) {
    throw InputError(format("min_rcond = %g: must be in (0, 1)", min_rcond));
  }
  if (!(closed_form_tolerance > 0)) {
    throw InputError(format("closed_form_tolerance = %g: must be positive", closed_form_tolerance));
  }
}

namespace {

constexpr const char* kFunction = "solve_riccati_differential";
constexpr double kSymmetryTolerance = 1e-10;  // as the CARE solver's (src/care/problem.cpp)

[[noreturn]] void bad_input(const std::string& what) {
  throw InputError(std::string(kFunction) + ": " + what);
}

void check_finite_symmetric(const char* name, const MatrixRef& M, bool symmetric) {
  Index row = 0, col = 0;
  if (care::first_non_finite(M, row, col)) {
    bad_input(format("%s(%td, %td) is not finite", name, row + 1, col + 1));
  }
  const double relative = symmetric ? care::asymmetry(M) : 0;
  if (relative > kSymmetryTolerance) {
    bad_input(format("%s is not symmetric (max |%s − %sᵀ| / max |%s| = %.3g)", name, name, name,
                     name, relative));
  }
}

/// Q_f ⪰ 0 to the symmetry tolerance: λ_min ≥ −1e-10 · max |λ|.
void check_positive_semidefinite(const char* name, const MatrixRef& M) {
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(0.5 * (M + M.transpose()),
                                                      Eigen::EigenvaluesOnly);
  const double lowest = eigen.eigenvalues()(0);
  const double largest = eigen.eigenvalues().cwiseAbs().maxCoeff();
  if (lowest < -kSymmetryTolerance * largest) {
    bad_input(
        format("%s is not positive semidefinite (its lowest eigenvalue is %.3g)", name, lowest));
  }
}

/// τ_k = t_f − t_k after checking t_f > 0 and every t_k in [0, t_f].
std::vector<double> backward_times(double horizon, const std::vector<double>& times) {
  if (!(std::isfinite(horizon) && horizon > 0)) {
    bad_input(format("the horizon t_f = %g s must be positive and finite", horizon));
  }
  std::vector<double> taus;
  taus.reserve(times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    if (!(t >= 0 && t <= horizon)) {
      bad_input(format("time %zu = %g s is outside [0, t_f] = [0, %g] s", k + 1, t, horizon));
    }
    taus.push_back(t == horizon ? 0.0 : horizon - t);
  }
  return taus;
}

/// What the solve needs once the input is checked: G, and B, R's Cholesky factor for gains.
struct Prepared {
  MatrixXd G;
  std::optional<Eigen::LLT<MatrixXd>> R_factor;  // when B and R were given
  MatrixXd B;
};

Prepared prepare(const care::Problem& p, const MatrixRef& Qf) {
  care::check_dimensions(kFunction, p);
  const Index n = p.n();
  if (Qf.rows() != n || Qf.cols() != n) {
    bad_input(format("Q_f is %td×%td, must be %td×%td like A", Qf.rows(), Qf.cols(), n, n));
  }
  check_finite_symmetric("A", p.A, false);
  check_finite_symmetric("Q", p.Q, true);
  check_finite_symmetric("Q_f", Qf, true);
  check_positive_semidefinite("Q_f", Qf);
  Prepared prepared;
  if (!p.has_b()) {
    check_finite_symmetric("G", *p.G, true);
    prepared.G = 0.5 * (*p.G + p.G->transpose());
    return prepared;
  }
  check_finite_symmetric("B", *p.B, false);
  check_finite_symmetric("R", *p.R, true);
  Eigen::LLT<MatrixXd> cholesky(0.5 * (*p.R + p.R->transpose()));
  if (cholesky.info() != Eigen::Success ||
      !(cholesky.rcond() > static_cast<double>(p.m()) * care::kEps)) {
    bad_input("R is not positive definite (to working precision)");
  }
  const MatrixXd F = cholesky.matrixL().solve(p.B->transpose()).transpose();  // B L⁻ᵀ
  prepared.G = F * F.transpose();
  prepared.R_factor = std::move(cholesky);
  prepared.B = *p.B;
  return prepared;
}

RiccatiDifferentialResult solve(const care::Problem& p, const MatrixRef& Qf, double horizon,
                                const std::vector<double>& times,
                                const RiccatiDifferentialOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.validate();
  const Prepared prepared = prepare(p, Qf);
  const std::vector<double> taus = backward_times(horizon, times);
  RiccatiDifferentialResult result;
  result.times = times;
  const MatrixXd A = p.A;
  const MatrixXd Q = 0.5 * (p.Q + p.Q.transpose());
  const MatrixXd terminal = Qf;
  bool solved = false;
  if (options.method != RiccatiDifferentialMethod::hamiltonian_steps) {
    result.care = p.has_b() ? solve_care(p.A, *p.B, *p.R, p.Q, options.care)
                            : solve_care_with_g(p.A, *p.G, p.Q, options.care);
    result.care_tried = true;
    std::string why;
    care::ClosedForm closed;
    if (!result.care.ok()) {
      why = std::string("no stabilizing CARE solution (") + to_string(result.care.status) +
            "): " + result.care.message;
    } else if (care::closed_form_solution(A, prepared.G, Q, terminal, result.care.X, taus,
                                          options.min_rcond, closed, why)) {
      result.closed_form_error_estimate = closed.relative_error_estimate;
      if (options.method == RiccatiDifferentialMethod::closed_form ||
          closed.relative_error_estimate <= options.closed_form_tolerance) {
        result.X = std::move(closed.X);
        result.method = RiccatiDifferentialMethod::closed_form;
        solved = true;
      } else {
        why = format("the closed form's estimated relative error %.3g is above %.3g",
                     closed.relative_error_estimate, options.closed_form_tolerance);
      }
    }
    if (!solved && options.method == RiccatiDifferentialMethod::closed_form) {
      throw RunError(std::string(kFunction) + ": closed form impossible: " + why);
    }
    if (!solved) result.message = "Hamiltonian steps because " + why;
  }
  if (!solved) {
    std::string why;
    if (!taus.empty() && !care::hamiltonian_steps_solution(A, prepared.G, Q, terminal, taus,
                                                           options.max_growth_per_step, result.X,
                                                           result.hamiltonian_steps, why)) {
      throw RunError(std::string(kFunction) + ": " + why);
    }
    result.method = RiccatiDifferentialMethod::hamiltonian_steps;
  }
  if (prepared.R_factor) {
    for (const MatrixXd& X : result.X) {
      result.K.push_back(prepared.R_factor->solve(prepared.B.transpose() * X));
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

RiccatiDifferentialResult solve_riccati_differential(const MatrixRef& A, const MatrixRef& B,
                                                     const MatrixRef& R, const MatrixRef& Q,
                                                     const MatrixRef& Qf, double horizon,
                                                     const std::vector<double>& times,
                                                     const RiccatiDifferentialOptions& options) {
  care::Problem p{A, Q};
  p.B = &B;
  p.R = &R;
  return solve(p, Qf, horizon, times, options);
}

RiccatiDifferentialResult solve_riccati_differential_with_g(
    const MatrixRef& A, const MatrixRef& G, const MatrixRef& Q, const MatrixRef& Qf, double horizon,
    const std::vector<double>& times, const RiccatiDifferentialOptions& options) {
  care::Problem p{A, Q};
  p.G = &G;
  return solve(p, Qf, horizon, times, options);
}

MatrixXd riccati_differential_initial(const MatrixRef& A, const MatrixRef& B, const MatrixRef& R,
                                      const MatrixRef& Q, const MatrixRef& Qf, double horizon,
                                      const RiccatiDifferentialOptions& options) {
  return std::move(solve_riccati_differential(A, B, R, Q, Qf, horizon, {0.0}, options).X.front());
}

RiccatiDifferentialResult riccati_differential_about(const MatrixRef& A, const MatrixRef& G,
                                                     const MatrixRef& Q, const MatrixRef& Qf,
                                                     const MatrixRef& X_infinity, double horizon,
                                                     const std::vector<double>& times,
                                                     double min_rcond) {
  const auto start = std::chrono::steady_clock::now();
  care::Problem p{A, Q};
  p.G = &G;
  const Prepared prepared = prepare(p, Qf);
  if (X_infinity.rows() != A.rows() || X_infinity.cols() != A.rows()) {
    bad_input(format("X∞ is %td×%td, must be %td×%td like A", X_infinity.rows(), X_infinity.cols(),
                     A.rows(), A.rows()));
  }
  check_finite_symmetric("X∞", X_infinity, true);
  RiccatiDifferentialResult result;
  result.times = times;
  care::ClosedForm closed;
  std::string why;
  if (!care::closed_form_solution(A, prepared.G, 0.5 * (Q + Q.transpose()), Qf, X_infinity,
                                  backward_times(horizon, times), min_rcond, closed, why)) {
    throw RunError(std::string("riccati_differential_about: ") + why);
  }
  result.X = std::move(closed.X);
  result.method = RiccatiDifferentialMethod::closed_form;
  result.closed_form_error_estimate = closed.relative_error_estimate;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace rotorbeam
