// Tests of the Riccati differential equation (riccati_differential.hpp, docs/model.md §16):
// scalar closed forms (tanh, exponential growth without a stabilizing solution, 1/(1 + τ) on
// the imaginary axis, −tan up to its escape), the limit t_f → ∞ against the CARE solution and
// its rate, agreement with an independent Richardson-extrapolated RK4 integration on CAREX
// problems (including Q_f − X∞ singular), the two methods against each other, symmetry,
// semidefiniteness and the equation's residual by central differences, and bad input.

#include "rotorbeam/care/riccati_differential.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "carex_files.hpp"
#include "rotorbeam/care/riccati.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/care_json.hpp"

namespace {

using Eigen::MatrixXd;
using rotorbeam::RiccatiDifferentialMethod;
using rotorbeam::RiccatiDifferentialOptions;
using rotorbeam::solve_riccati_differential;

MatrixXd scalar(double value) { return MatrixXd::Constant(1, 1, value); }

std::vector<double> uniform_times(double horizon, int count) {
  std::vector<double> times;
  for (int k = 0; k < count; ++k) times.push_back(horizon * k / (count - 1));
  return times;
}

RiccatiDifferentialOptions with_method(RiccatiDifferentialMethod method) {
  RiccatiDifferentialOptions options;
  options.method = method;
  return options;
}

/// G = B R⁻¹ Bᵀ.
MatrixXd input_weight(const MatrixXd& B, const MatrixXd& R) {
  return B * R.llt().solve(B.transpose());
}

/// The right side in backward time τ = t_f − t: dX/dτ = AᵀX + XA − XGX + Q.
MatrixXd backward_rate(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q, const MatrixXd& X) {
  return A.transpose() * X + X * A - X * G * X + Q;
}

/// X(t_f − τ) at τ = 0, τ_max/4, …, τ_max by classical RK4 with `steps` equal steps per
/// quarter from X(t_f) = Q_f: written here, independent of the library.
std::vector<MatrixXd> rk4(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q,
                          const MatrixXd& Qf, double tau_max, int steps) {
  const double h = tau_max / 4 / steps;
  MatrixXd X = Qf;
  std::vector<MatrixXd> out = {X};
  for (int quarter = 0; quarter < 4; ++quarter) {
    for (int s = 0; s < steps; ++s) {
      const MatrixXd k1 = backward_rate(A, G, Q, X);
      const MatrixXd k2 = backward_rate(A, G, Q, X + 0.5 * h * k1);
      const MatrixXd k3 = backward_rate(A, G, Q, X + 0.5 * h * k2);
      const MatrixXd k4 = backward_rate(A, G, Q, X + h * k3);
      X += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    out.push_back(X);
  }
  return out;
}

/// The reference: RK4 with steps h, h/2, h/4, each pair Richardson-extrapolated for the h⁴
/// term, R(h) = (16 X_{h/2} − X_h)/15; the reference is R(h/2) and `error_estimates[k]` is
/// ‖R(h/2) − R(h)‖_F / 31 (the next term being h⁵), at the same five τ as rk4.
std::vector<MatrixXd> reference_solution(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q,
                                         const MatrixXd& Qf, double tau_max, int steps,
                                         std::vector<double>& error_estimates) {
  const auto X1 = rk4(A, G, Q, Qf, tau_max, steps);
  const auto X2 = rk4(A, G, Q, Qf, tau_max, 2 * steps);
  const auto X4 = rk4(A, G, Q, Qf, tau_max, 4 * steps);
  std::vector<MatrixXd> reference;
  error_estimates.clear();
  for (std::size_t k = 0; k < X1.size(); ++k) {
    const MatrixXd coarse = (16 * X2[k] - X1[k]) / 15;
    reference.push_back((16 * X4[k] - X2[k]) / 15);
    error_estimates.push_back((reference.back() - coarse).norm() / 31);
  }
  return reference;
}

double relative_difference(const MatrixXd& X, const MatrixXd& Y) {
  return (X - Y).norm() / std::max(Y.norm(), 1e-300);
}

// --- Scalar closed forms ----------------------------------------------------------------------

// a = 0, b = q = r = 1, Q_f = 0: −ẋ = 1 − x², x(t_f) = 0, so x(t) = tanh(t_f − t) (docs/model.md
// §16), by both methods.
TEST(RiccatiDifferential, ScalarTanhSolution) {
  const double horizon = 3.0;
  const std::vector<double> times = uniform_times(horizon, 61);
  for (const auto method :
       {RiccatiDifferentialMethod::automatic, RiccatiDifferentialMethod::hamiltonian_steps}) {
    const auto result = solve_riccati_differential(scalar(0), scalar(1), scalar(1), scalar(1),
                                                   scalar(0), horizon, times, with_method(method));
    ASSERT_EQ(result.X.size(), times.size());
    for (std::size_t k = 0; k < times.size(); ++k) {
      EXPECT_NEAR(result.X[k](0, 0), std::tanh(horizon - times[k]), 1e-12)
          << to_string(method) << ", t = " << times[k];
      EXPECT_NEAR(result.K[k](0, 0), std::tanh(horizon - times[k]), 1e-12);  // K = X/r·b
    }
  }
  const auto automatic = solve_riccati_differential(scalar(0), scalar(1), scalar(1), scalar(1),
                                                    scalar(0), horizon, times);
  EXPECT_EQ(automatic.method, RiccatiDifferentialMethod::closed_form);
  EXPECT_TRUE(automatic.message.empty()) << automatic.message;
}

// The general scalar equation dx/dτ = 2a x − s x² + q (s = b²/r) by Bernoulli's substitution:
// with β = √(a² + s q), x∞ = (a + β)/s,
//   x(τ) = x∞ + d e^{−2βτ} / (1 + d s (1 − e^{−2βτ}) / (2β)),   d = q_f − x∞.
TEST(RiccatiDifferential, ScalarBernoulliSolution) {
  const double a = -0.5, b = 2, q = 3, r = 0.5, qf = 0.7, horizon = 2.5;
  const double s = b * b / r, beta = std::sqrt(a * a + s * q), x_inf = (a + beta) / s;
  const std::vector<double> times = uniform_times(horizon, 26);
  const auto result = solve_riccati_differential(scalar(a), scalar(b), scalar(r), scalar(q),
                                                 scalar(qf), horizon, times);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double decay = std::exp(-2 * beta * (horizon - times[k]));
    const double d = qf - x_inf;
    const double expected = x_inf + d * decay / (1 + d * s * (1 - decay) / (2 * beta));
    EXPECT_NEAR(result.X[k](0, 0), expected, 1e-12 * std::abs(expected)) << times[k];
  }
}

// Not stabilizable (a = 1, b = 0): no CARE solution, and dx/dτ = 2x + q gives
// x(τ) = q_f e^{2τ} + q (e^{2τ} − 1)/2. The automatic method falls back and says why.
TEST(RiccatiDifferential, UnstabilizableFallsBackToHamiltonianSteps) {
  const double qf = 0.3, q = 2, horizon = 2;
  const std::vector<double> times = uniform_times(horizon, 11);
  const auto result = solve_riccati_differential(scalar(1), scalar(0), scalar(1), scalar(q),
                                                 scalar(qf), horizon, times);
  EXPECT_EQ(result.method, RiccatiDifferentialMethod::hamiltonian_steps);
  EXPECT_TRUE(result.care_tried);
  EXPECT_FALSE(result.care.ok());
  EXPECT_NE(result.message.find("no stabilizing CARE solution"), std::string::npos)
      << result.message;
  EXPECT_GT(result.hamiltonian_steps, 1);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double growth = std::exp(2 * (horizon - times[k]));
    const double expected = qf * growth + q * (growth - 1) / 2;
    EXPECT_NEAR(result.X[k](0, 0), expected, 1e-12 * expected) << times[k];
  }
  EXPECT_THROW(
      solve_riccati_differential(scalar(1), scalar(0), scalar(1), scalar(q), scalar(qf), horizon,
                                 times, with_method(RiccatiDifferentialMethod::closed_form)),
      rotorbeam::RunError);
}

// a = 0, q = 0: the Hamiltonian's eigenvalues are on the imaginary axis (no stabilizing
// solution), and dx/dτ = −x² gives x(τ) = q_f / (1 + q_f τ).
TEST(RiccatiDifferential, ImaginaryAxisCaseFollowsOneOverTau) {
  const double qf = 1.5, horizon = 4;
  const std::vector<double> times = uniform_times(horizon, 17);
  const auto result = solve_riccati_differential(scalar(0), scalar(1), scalar(1), scalar(0),
                                                 scalar(qf), horizon, times);
  EXPECT_EQ(result.method, RiccatiDifferentialMethod::hamiltonian_steps);
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_NEAR(result.X[k](0, 0), qf / (1 + qf * (horizon - times[k])), 1e-12) << times[k];
  }
}

// Q = −1 < 0 (indefinite): dx/dτ = −x² − 1 gives x = −tan τ, which escapes at τ = π/2. Short
// of it the solution is followed; past it the solve refuses.
TEST(RiccatiDifferential, IndefiniteQEscapesInFiniteTime) {
  const std::vector<double> times = uniform_times(1.4, 8);
  const auto result = solve_riccati_differential(scalar(0), scalar(1), scalar(1), scalar(-1),
                                                 scalar(0), 1.4, times);
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_NEAR(result.X[k](0, 0), -std::tan(1.4 - times[k]), 1e-11) << times[k];
  }
  try {
    solve_riccati_differential(scalar(0), scalar(1), scalar(1), scalar(-1), scalar(0), 2.0, {0.0});
    FAIL() << "the escape at τ = π/2 was not detected";
  } catch (const rotorbeam::RunError& error) {
    EXPECT_NE(std::string(error.what()).find("escapes to infinity"), std::string::npos)
        << error.what();
  }
}

// --- The long-horizon limit -------------------------------------------------------------------

// X(0) → X∞ as t_f grows, and equals it to 1e-10 at 20 time constants 1/σ, σ = min |Re λ(Ā)|.
// The approach is ‖X(0) − X∞‖ ∝ e^{−2 σ t_f} when the slowest closed-loop mode is excited and
// simple and well apart from the next (CAREX 1.5: σ = 0.34, then 3.3 1/s; in 1.1 it is a
// double eigenvalue, in 1.2 it is not excited, in 3.1 the next is at 0.75: only the limit is
// checked there).
TEST(RiccatiDifferential, InitialValueTendsToTheCareSolution) {
  for (const char* file :
       {"carex_1_1.json", "carex_1_2.json", "carex_1_5.json", "carex_3_1.json"}) {
    SCOPED_TRACE(file);
    const auto p = rotorbeam::read_care_problem(rotorbeam::testing::kCarexDir / file);
    const MatrixXd Qf = MatrixXd::Zero(p.num_states(), p.num_states());
    const rotorbeam::CareResult care = rotorbeam::solve_care(p.A, p.B, p.R, p.Q);
    ASSERT_TRUE(care.ok()) << care.message;
    const MatrixXd closed_loop = p.A - p.B * care.K;
    const double sigma = closed_loop.eigenvalues().real().cwiseAbs().minCoeff();  // [1/s]
    std::vector<double> errors;
    const std::vector<double> horizons = {2 / sigma, 4 / sigma, 5 / sigma};
    for (const double horizon : horizons) {
      const MatrixXd X0 = rotorbeam::riccati_differential_initial(p.A, p.B, p.R, p.Q, Qf, horizon);
      errors.push_back(relative_difference(X0, care.X));
    }
    EXPECT_GT(errors[0], errors[1]);
    EXPECT_GT(errors[1], errors[2]);
    if (std::string(file) == "carex_1_5.json") {
      const double rate = std::log(errors[1] / errors[2]) / (horizons[2] - horizons[1]);
      EXPECT_NEAR(rate / (2 * sigma), 1.0, 0.05);
    }
    const MatrixXd X_long =
        rotorbeam::riccati_differential_initial(p.A, p.B, p.R, p.Q, Qf, 20 / sigma);
    EXPECT_LE(relative_difference(X_long, care.X), 1e-10);
  }
}

// Q_f = X∞: X∞ is an equilibrium of the differential equation, so X(t) = X∞ throughout
// (Δ₀ = 0: the singular difference needs no inverse in (D78)).
TEST(RiccatiDifferential, TerminalWeightAtTheCareSolutionStaysThere) {
  const auto p = rotorbeam::read_care_problem(rotorbeam::testing::kCarexDir / "carex_1_1.json");
  const rotorbeam::CareResult care = rotorbeam::solve_care(p.A, p.B, p.R, p.Q);
  ASSERT_TRUE(care.ok());
  const auto result =
      solve_riccati_differential(p.A, p.B, p.R, p.Q, care.X, 5.0, uniform_times(5.0, 11));
  EXPECT_EQ(result.method, RiccatiDifferentialMethod::closed_form);
  for (const MatrixXd& X : result.X) EXPECT_LE(relative_difference(X, care.X), 1e-14);
}

// The error estimate (D80) is the first-order effect of X∞'s residual: with X∞ perturbed by
// 1e-8 relative (residual r ≠ 0), the closed form moves by what the estimate says, within
// second-order terms.
TEST(RiccatiDifferential, ErrorEstimatePredictsTheEffectOfAPerturbedCareSolution) {
  const auto p = rotorbeam::read_care_problem(rotorbeam::testing::kCarexDir / "carex_1_5.json");
  const Eigen::Index n = p.num_states();
  const rotorbeam::CareResult care = rotorbeam::solve_care(p.A, p.B, p.R, p.Q);
  ASSERT_TRUE(care.ok());
  const MatrixXd G = input_weight(p.B, p.R);
  const MatrixXd Qf = MatrixXd::Zero(n, n);
  const MatrixXd bump = 1e-8 * care.X.norm() * MatrixXd::Identity(n, n);
  for (const double horizon : {0.5, 2.0, 8.0}) {
    const auto exact =
        rotorbeam::riccati_differential_about(p.A, G, p.Q, Qf, care.X, horizon, {0.0});
    const auto perturbed =
        rotorbeam::riccati_differential_about(p.A, G, p.Q, Qf, care.X + bump, horizon, {0.0});
    const double moved = relative_difference(perturbed.X[0], exact.X[0]);
    EXPECT_LE(exact.closed_form_error_estimate, 1e-12) << horizon;
    EXPECT_NEAR(perturbed.closed_form_error_estimate / moved, 1.0, 0.05) << "t_f = " << horizon;
  }
}

// --- CAREX problems against an independent integration ---------------------------------------

struct CarexCase {
  const char* file;
  double horizon;            ///< [s]
  int steps;                 ///< RK4 steps of the coarse reference over the horizon
  bool singular_difference;  ///< Q_f = X∞ + v vᵀ (rank-one Δ₀) instead of Q_f = 0
};

/// At five times, both methods against RK4 + Richardson (its error estimate far below the
/// tolerance), and X(t) symmetric and positive semidefinite.
void check_against_integration(const CarexCase& c) {
  const auto p = rotorbeam::read_care_problem(rotorbeam::testing::kCarexDir / c.file);
  const Eigen::Index n = p.num_states();
  MatrixXd Qf = MatrixXd::Zero(n, n);
  if (c.singular_difference) {
    const rotorbeam::CareResult care = rotorbeam::solve_care(p.A, p.B, p.R, p.Q);
    ASSERT_TRUE(care.ok());
    const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(n, 0.5, 1.0);
    Qf = care.X + v * v.transpose();  // Q_f − X∞ has rank one
  }
  const MatrixXd G = input_weight(p.B, p.R);
  const std::vector<double> times = uniform_times(c.horizon, 5);  // τ = t_f, …, 0
  const auto closed = solve_riccati_differential(p.A, p.B, p.R, p.Q, Qf, c.horizon, times);
  const auto steps =
      solve_riccati_differential(p.A, p.B, p.R, p.Q, Qf, c.horizon, times,
                                 with_method(RiccatiDifferentialMethod::hamiltonian_steps));
  EXPECT_EQ(closed.method, RiccatiDifferentialMethod::closed_form) << closed.message;
  std::vector<double> estimates;
  const auto reference = reference_solution(p.A, G, p.Q, Qf, c.horizon, c.steps, estimates);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::size_t quarter = times.size() - 1 - k;  // τ_k = t_f − t_k
    const MatrixXd& expected = reference[quarter];
    EXPECT_LE(estimates[quarter], 1e-11 * expected.norm()) << "the reference is not converged";
    EXPECT_LE(relative_difference(closed.X[k], expected), 1e-10) << "closed form, t = " << times[k];
    EXPECT_LE(relative_difference(steps.X[k], expected), 1e-10) << "Hamiltonian, t = " << times[k];
    EXPECT_EQ((closed.X[k] - closed.X[k].transpose()).norm(), 0.0);
    const double lowest = Eigen::SelfAdjointEigenSolver<MatrixXd>(closed.X[k]).eigenvalues()(0);
    EXPECT_GE(lowest, -1e-12 * closed.X[k].norm()) << "not positive semidefinite, t = " << times[k];
  }
}

class RiccatiDifferentialCarex : public ::testing::TestWithParam<CarexCase> {};
class RiccatiDifferentialCarexSlow : public ::testing::TestWithParam<CarexCase> {};

TEST_P(RiccatiDifferentialCarex, AgreesWithAnIndependentIntegration) {
  check_against_integration(GetParam());
}
TEST_P(RiccatiDifferentialCarexSlow, AgreesWithAnIndependentIntegration) {
  check_against_integration(GetParam());
}

std::string case_name(const ::testing::TestParamInfo<CarexCase>& info) {
  std::string name = info.param.file;
  name = name.substr(0, name.find('.'));
  return name + (info.param.singular_difference ? "_singular_difference" : "");
}

INSTANTIATE_TEST_SUITE_P(Problems, RiccatiDifferentialCarex,
                         ::testing::Values(CarexCase{"carex_1_1.json", 3.0, 600, false},
                                           CarexCase{"carex_1_2.json", 3.0, 600, false},
                                           CarexCase{"carex_1_5.json", 2.0, 2000, false},
                                           CarexCase{"carex_1_1.json", 3.0, 600, true}),
                         case_name);
// n = 39: the reference integration takes about a second.
INSTANTIATE_TEST_SUITE_P(Problems, RiccatiDifferentialCarexSlow,
                         ::testing::Values(CarexCase{"carex_3_1.json", 3.0, 300, false},
                                           CarexCase{"carex_3_1.json", 3.0, 300, true}),
                         case_name);

// The equation itself at sample times: −Ẋ from fourth-order central differences of the
// returned X(t) against AᵀX + XA − XGX + Q, relative to the size of its terms.
TEST(RiccatiDifferential, ResidualOfTheDifferentialEquationIsSmall) {
  const auto p = rotorbeam::read_care_problem(rotorbeam::testing::kCarexDir / "carex_3_1.json");
  const MatrixXd G = input_weight(p.B, p.R);
  const double horizon = 4, delta = 1e-3;
  const MatrixXd Qf = MatrixXd::Identity(p.num_states(), p.num_states());
  for (const double t : {0.5, 1.7, 3.2, 3.9}) {
    const std::vector<double> stencil = {t - 2 * delta, t - delta, t, t + delta, t + 2 * delta};
    const auto r = solve_riccati_differential(p.A, p.B, p.R, p.Q, Qf, horizon, stencil);
    const MatrixXd X_dot = (r.X[0] - 8 * r.X[1] + 8 * r.X[3] - r.X[4]) / (12 * delta);
    const MatrixXd& X = r.X[2];
    const MatrixXd terms = p.A.transpose() * X + X * p.A - X * G * X + p.Q;
    const double scale = 2 * (p.A.transpose() * X).norm() + (X * G * X).norm() + p.Q.norm();
    EXPECT_LE((X_dot + terms).norm() / scale, 1e-9) << "t = " << t;
  }
}

// --- Bad input --------------------------------------------------------------------------------

void expect_input_error(const std::function<void()>& call, const std::string& fragment) {
  try {
    call();
    ADD_FAILURE() << "no InputError; expected one naming \"" << fragment << "\"";
  } catch (const rotorbeam::InputError& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

TEST(RiccatiDifferential, BadInputIsRefusedWithTheReason) {
  const MatrixXd A = MatrixXd::Identity(2, 2), B = MatrixXd::Ones(2, 1), R = scalar(1);
  const MatrixXd Q = MatrixXd::Identity(2, 2), Qf = MatrixXd::Zero(2, 2);
  const std::vector<double> t0 = {0.0};
  auto solve = [&](const MatrixXd& a, const MatrixXd& b, const MatrixXd& r, const MatrixXd& q,
                   const MatrixXd& qf, double horizon, const std::vector<double>& times) {
    return [=] { solve_riccati_differential(a, b, r, q, qf, horizon, times); };
  };
  expect_input_error(solve(MatrixXd::Ones(2, 3), B, R, Q, Qf, 1, t0), "A is 2×3");
  expect_input_error(solve(A, MatrixXd::Ones(3, 1), R, Q, Qf, 1, t0), "B has 3 rows");
  expect_input_error(solve(A, B, MatrixXd::Ones(2, 2), Q, Qf, 1, t0), "R is 2×2");
  expect_input_error(solve(A, B, R, MatrixXd::Identity(3, 3), Qf, 1, t0), "Q is 3×3");
  expect_input_error(solve(A, B, R, Q, MatrixXd::Zero(3, 3), 1, t0), "Q_f is 3×3");
  MatrixXd asymmetric = Q;
  asymmetric(0, 1) = 0.5;
  expect_input_error(solve(A, B, R, asymmetric, Qf, 1, t0), "Q is not symmetric");
  expect_input_error(solve(A, B, R, Q, asymmetric - Q, 1, t0), "Q_f is not symmetric");
  expect_input_error(solve(A, B, R, Q, -Q, 1, t0), "Q_f is not positive semidefinite");
  expect_input_error(solve(A, B, scalar(0), Q, Qf, 1, t0), "R is not positive definite");
  expect_input_error(solve(A, B, scalar(-2), Q, Qf, 1, t0), "R is not positive definite");
  MatrixXd not_finite = A;
  not_finite(1, 0) = std::nan("");
  expect_input_error(solve(not_finite, B, R, Q, Qf, 1, t0), "A(2, 1) is not finite");
  expect_input_error(solve(A, B, R, Q, Qf, 0, t0), "horizon");
  expect_input_error(solve(A, B, R, Q, Qf, -1, t0), "horizon");
  expect_input_error(solve(A, B, R, Q, Qf, INFINITY, t0), "horizon");
  expect_input_error(solve(A, B, R, Q, Qf, 1, {0.5, 1.5}), "time 2 = 1.5 s is outside [0, t_f]");
  expect_input_error(solve(A, B, R, Q, Qf, 1, {-0.1}), "outside");
  RiccatiDifferentialOptions options;
  options.max_growth_per_step = 0;
  expect_input_error([&] { solve_riccati_differential(A, B, R, Q, Qf, 1, t0, options); },
                     "max_growth_per_step");
}

// --- The FD N = 21 SDRE problem -------------------------------------------------------

// The controller's Riccati problem at FD N = 21 (bench/data/fd21, ‖X∞‖ ≈ 2e15, residual-limited):
// over a short horizon X(t) is far below X∞ and the closed form's estimate (D80) is large, so
// the automatic method takes Hamiltonian steps; those agree with themselves at a quarter of
// the step.
TEST(RiccatiDifferential, FiniteDifferenceSdreProblemTakesHamiltonianSteps) {
  const auto p = rotorbeam::read_care_problem(std::string(ROTORBEAM_SOURCE_DIR) +
                                              "/bench/data/fd21/riccati_t=0.5.json");
  const Eigen::Index n = p.num_states();
  const MatrixXd Qf = MatrixXd::Zero(n, n);
  const std::vector<double> times = {0.0, 0.05, 0.1};
  const auto automatic = solve_riccati_differential(p.A, p.B, p.R, p.Q, Qf, 0.1, times);
  EXPECT_EQ(automatic.method, RiccatiDifferentialMethod::hamiltonian_steps) << automatic.message;
  EXPECT_GT(automatic.closed_form_error_estimate, 1e-9);
  RiccatiDifferentialOptions finer = with_method(RiccatiDifferentialMethod::hamiltonian_steps);
  finer.max_growth_per_step = 0.25;
  const auto fine = solve_riccati_differential(p.A, p.B, p.R, p.Q, Qf, 0.1, times, finer);
  EXPECT_GT(fine.hamiltonian_steps, 3 * automatic.hamiltonian_steps);
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_LE(relative_difference(automatic.X[k], fine.X[k]), 1e-8) << times[k];
  }
}

}  // namespace
