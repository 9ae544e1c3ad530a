// Hard Riccati problems (riccati.hpp, "Decision"): solved and verified instead of refused when
// a stabilizing solution exists to working precision, refused with how close it came when it
// does not. Every check is independent of the library's own figures: residuals in long
// double with G formed in long double, eigenvalues by Eigen or in closed form.
//  - CAREX 2.4 (Bai & Qian 1994) with ε → 0: closed-form solution of the stored data.
//  - every CAREX example and every exported SDRE update (bench/data): verified, and the error
//    against X_exact within the reported condition estimate.
//  - 2,000 seeded random stabilizable problems, n 2–200, m 1–n, singular Q, ill-conditioned R,
//    uncontrollable stable modes: direct and warm Newton from a perturbed solution.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "carex_files.hpp"
#include "rotorbeam/care/riccati.hpp"
#include "rotorbeam/io/care_json.hpp"

namespace rotorbeam {
namespace {

using Eigen::MatrixXd;
using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

/// G = B R⁻¹ Bᵀ in long double.
MatrixXld g_long_double(const MatrixXd& B, const MatrixXd& R) {
  const MatrixXld Bl = B.cast<long double>();
  const MatrixXld Rl = (0.5 * (R + R.transpose())).cast<long double>();
  return Bl * Rl.llt().solve(Bl.transpose());
}

/// ‖AᵀX + XA − XGX + Q‖_F / (2‖AᵀX‖_F + ‖XGX‖_F + ‖Q‖_F) in long double.
double residual_long_double(const MatrixXd& A, const MatrixXld& G, const MatrixXd& Q,
                            const MatrixXd& X) {
  const MatrixXld Al = A.cast<long double>(), Ql = Q.cast<long double>();
  const MatrixXld Xl = X.cast<long double>();
  const MatrixXld AtX = Al.transpose() * Xl;
  const MatrixXld XGX = Xl * G * Xl;
  const MatrixXld residual = AtX + Xl * Al - XGX + Ql;
  return static_cast<double>(residual.norm() / (2 * AtX.norm() + XGX.norm() + Ql.norm()));
}

/// max Re λ(A − G X) by Eigen's eigensolver (not the library's dgees).
double closed_loop_abscissa(const MatrixXd& A, const MatrixXld& G, const MatrixXd& X) {
  const MatrixXd Ac = (A.cast<long double>() - G * X.cast<long double>()).cast<double>();
  return Eigen::EigenSolver<MatrixXd>(Ac, false).eigenvalues().real().maxCoeff();
}

// --- CAREX 2.4 with ε → 0 ------------------------------------------------------------------

/// CAREX 2.4 (Bai & Qian 1994): A = [[1+ε, 1], [1, 1+ε]], B = R = I, Q = ε² I. The stored
/// data decouple exactly in V = [1 1; 1 −1]/√2 (A₁₁ = A₂₂, A₁₂ = A₂₁): scalar equations
/// 2 a x − x² + q = 0 with a₁ = 2 + ε', a₂ = ε', ε' = fl(1 + ε) − 1, q = fl(ε²), so
/// x = a + √(a² + q), closed-loop eigenvalues −√(aᵢ² + q), Hamiltonian eigenvalues ±√(aᵢ² + q).
struct BaiQian {
  MatrixXd A, B, R, Q;
  MatrixXld X_exact;            // of the stored data, in long double
  long double slow_eigenvalue;  // [1/s] −√(ε'² + q), the closed loop's eigenvalue nearest 0
};

BaiQian bai_qian(double epsilon) {
  BaiQian p;
  p.A.resize(2, 2);
  p.A << 1 + epsilon, 1, 1, 1 + epsilon;
  p.B = MatrixXd::Identity(2, 2);
  p.R = MatrixXd::Identity(2, 2);
  p.Q = (epsilon * epsilon) * MatrixXd::Identity(2, 2);
  const long double e = static_cast<long double>(p.A(0, 0)) - 1;  // exact (Sterbenz)
  const long double q = p.Q(0, 0);
  const long double x1 = (2 + e) + std::sqrt((2 + e) * (2 + e) + q);
  const long double x2 = e + std::sqrt(e * e + q);
  p.X_exact.resize(2, 2);
  p.X_exact << (x1 + x2) / 2, (x1 - x2) / 2, (x1 - x2) / 2, (x1 + x2) / 2;
  p.slow_eigenvalue = -std::sqrt(e * e + q);
  return p;
}

/// The eigenvalue nearest 0 of a 2×2 matrix in long double: det / (the other eigenvalue), no
/// cancellation for a real pair of widely different size.
long double small_eigenvalue_2x2(const MatrixXld& M) {
  const long double trace = M(0, 0) + M(1, 1);
  const long double det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
  const long double discriminant = trace * trace / 4 - det;
  const long double big =
      trace / 2 + (trace < 0 ? -1 : 1) * std::sqrt(std::max(discriminant, 0.0L));
  return det / big;
}

TEST(RiccatiHard, BaiQianFamilySolvedWithWarningUpToWorkingPrecision) {
  // ε from the CAREX default 1e-7 down to 1e-16: the Hamiltonian gap falls to ~ε/‖H‖, which
  // the solver refused below 1e-13 before; the stabilizing solution exists throughout.
  for (const double epsilon : {1e-7, 1e-8, 1e-10, 1e-12, 1e-13, 1e-14, 1e-15}) {
    SCOPED_TRACE("ε = " + std::to_string(epsilon));
    const BaiQian p = bai_qian(epsilon);
    const CareResult result = solve_care(p.A, p.B, p.R, p.Q);
    ASSERT_TRUE(result.ok()) << to_string(result.status) << ": " << result.message;
    const MatrixXd& X = result.X;
    EXPECT_EQ((X - X.transpose()).norm(), 0);
    const MatrixXld G = g_long_double(p.B, p.R);
    EXPECT_LE(residual_long_double(p.A, G, p.Q, X), 1e-15);
    // Stabilizing: the closed loop's slow eigenvalue in long double, against the exact one.
    const MatrixXld Ac = p.A.cast<long double>() - G * X.cast<long double>();
    const long double slow = small_eigenvalue_2x2(Ac);
    EXPECT_LT(slow, 0) << "not stabilizing";
    // Forward error within the reported first-order bound (condition · eps, with room for
    // the constant of the backward error: 10).
    const double error =
        static_cast<double>((X.cast<long double>() - p.X_exact).norm() / p.X_exact.norm());
    ASSERT_TRUE(std::isfinite(result.condition_estimate));
    EXPECT_LE(error, std::max(10 * kEps * result.condition_estimate, 1e-15));
    // Ac = A − X is symmetric: its eigenvalues move by at most ‖X − X_exact‖₂ (Weyl).
    const double x_error = static_cast<double>((X.cast<long double>() - p.X_exact).norm());
    EXPECT_LE(std::abs(static_cast<double>(slow - p.slow_eigenvalue)), 1.01 * x_error + 1e-19);
    // The figures say what is hard: the gap is ~√2 ε / ‖H‖ (‖H‖ of the balanced, scaled data,
    // within a factor 2 of ‖A‖_F + √(‖G‖_F‖Q‖_F)).
    const double h_norm = p.A.norm() + std::sqrt(G.cast<double>().norm() * p.Q.norm());
    const double gap = static_cast<double>(-p.slow_eigenvalue) / h_norm;
    EXPECT_GE(result.hamiltonian_gap, 0.5 * gap);
    EXPECT_LE(result.hamiltonian_gap, 2 * gap);

    EXPECT_GT(result.stability_margin, 0);
    if (epsilon <= 1e-10) {
      EXPECT_TRUE(result.poorly_conditioned()) << "no warning at ε = " << epsilon;
      EXPECT_NE(result.warning.find("imaginary axis"), std::string::npos) << result.warning;
    }
  }
}

TEST(RiccatiHard, BeyondWorkingPrecisionIsRefusedWithHowCloseItCame) {
  // ε = 1e-16 … 1e-20: fl(1 + ε) = 1, the slow closed-loop eigenvalue −ε is below the rounding
  // of A (eps ‖A‖ ≈ 4e-16), so no X can be shown stabilizing in double precision. Either the
  // solver refuses and says how close it came, or it returns an X proven stable by Lyapunov's
  // theorem — never an unproven one.
  for (const double epsilon : {1e-16, 1e-18, 1e-20}) {
    SCOPED_TRACE("ε = " + std::to_string(epsilon));
    const BaiQian p = bai_qian(epsilon);
    const CareResult result = solve_care(p.A, p.B, p.R, p.Q);
    if (result.ok()) {
      EXPECT_EQ(result.certificate, CareCertificate::lyapunov) << result.message;
      const MatrixXld G = g_long_double(p.B, p.R);
      EXPECT_LT(small_eigenvalue_2x2(p.A.cast<long double>() - G * result.X.cast<long double>()),
                0);
    } else {
      EXPECT_EQ(result.status, CareStatus::imaginary_axis_eigenvalues) << result.message;
      EXPECT_NE(result.message.find("working precision"), std::string::npos) << result.message;
      EXPECT_NE(result.message.find("min |Re λ"), std::string::npos) << result.message;
    }
  }
}

TEST(RiccatiHard, TrueImaginaryAxisEigenvaluesAreStillRefused) {
  // Undamped oscillator with Q = 0: ±i are exact eigenvalues of H, no stabilizing solution.
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -1, 0;
  B << 0, 1;
  const CareResult result = solve_care(A, B, MatrixXd::Identity(1, 1), MatrixXd::Zero(2, 2));
  EXPECT_EQ(result.status, CareStatus::imaginary_axis_eigenvalues) << result.message;
  EXPECT_NE(result.message.find("working precision"), std::string::npos) << result.message;
}

// --- CAREX and exported SDRE updates -------------------------------------------------------

TEST(RiccatiHard, CarexErrorsWithinTheConditionEstimate) {
  for (const std::string& file : testing::carex_files()) {
    const CareProblem problem = read_care_problem(testing::kCarexDir / file);
    SCOPED_TRACE("CAREX " + problem.id);
    const CareResult result = solve_care_problem(problem);
    ASSERT_TRUE(result.ok()) << result.message;
    ASSERT_TRUE(std::isfinite(result.condition_estimate));
    EXPECT_GT(result.stability_margin, 0);
    EXPECT_GE(result.condition_estimate, 1.0 - 1e-12);  // ‖P‖‖data‖/‖X‖ ≥ 1 (P ⪰ X·/data)
    if (const auto error = error_vs_exact(problem, result.X)) {
      EXPECT_LE(*error, std::max(10 * kEps * result.condition_estimate, 1e-15));
    }
  }
}

std::vector<std::filesystem::path> exported_sdre_problems() {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path root = std::filesystem::path(ROTORBEAM_SOURCE_DIR) / "bench/data";
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(RiccatiHard, ExportedSdreUpdatesDirectAndWarm) {
  const std::vector<std::filesystem::path> files = exported_sdre_problems();
  ASSERT_GE(files.size(), 20u) << "bench/data holds the exported SDRE updates";
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    const CareProblem problem = read_care_problem(path);
    const MatrixXld G = g_long_double(problem.B, problem.R);
    CareOptions options;  // the SDRE controller's tolerances
    options.tolerance = 1e-10;
    options.acceptable_residual = 1e-9;
    const CareResult direct = solve_care(problem.A, problem.B, problem.R, problem.Q, options);
    ASSERT_TRUE(direct.ok()) << direct.message;
    EXPECT_LE(residual_long_double(problem.A, G, problem.Q, direct.X), 1e-10);
    EXPECT_LT(closed_loop_abscissa(problem.A, G, direct.X), 0);
    EXPECT_GT(direct.stability_margin, 0);
    // Warm Newton from a start 1e-6 away (relative), as an SDRE update sees it.
    MatrixXd X0 = direct.X;
    X0 *= 1 + 1e-6;
    const CareResult warm =
        solve_care_newton(problem.A, problem.B, problem.R, problem.Q, X0, options);
    ASSERT_TRUE(warm.ok()) << warm.message;
    EXPECT_LE(residual_long_double(problem.A, G, problem.Q, warm.X), 1e-10);
    EXPECT_LT(closed_loop_abscissa(problem.A, G, warm.X), 0);
  }
}

// --- Random stabilizable problems -----------------------------------------------------------

struct RandomProblem {
  MatrixXd A, B, R, Q;
  bool ill_conditioned_R = false;
};

/// Problem `index` of a seeded family: mostly n ≤ 10, some up to 40 and 100, five up to 200;
/// m in 1..n (≥ n/8 above n = 10); a quarter with uncontrollable stable modes (stabilizable, not
/// controllable), half with singular Q = CᵀC (rank < n), a third with cond(R) from 1e3 to 1e6; A
/// scaled by 10^[−1, 1].
RandomProblem random_problem(int index) {
  std::mt19937_64 generator(0x5eed0000u + static_cast<unsigned>(index));
  std::normal_distribution<double> normal;
  auto uniform_int = [&](int low, int high) {
    return std::uniform_int_distribution<int>(low, high)(generator);
  };
  auto uniform = [&](double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(generator);
  };
  auto random = [&](Eigen::Index rows, Eigen::Index cols) {
    MatrixXd M(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j) {
      for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = normal(generator);
    }
    return M;
  };
  const int n = index < 1700   ? uniform_int(2, 10)
                : index < 1950 ? uniform_int(11, 40)
                : index < 1995 ? uniform_int(41, 100)
                               : uniform_int(101, 200);
  // m ≥ n/8 above n = 10: a random single-input system of n ≈ 40 is controllable only to
  // about 10^-n (X then beyond double precision: such a problem, n = 38, m = 1, is refused
  // with residual 6e-6 after both routes; see the report of issue 16).
  const int m = uniform_int(n > 10 ? (n + 7) / 8 : 1, n);
  RandomProblem p;
  p.A = random(n, n) / std::sqrt(static_cast<double>(n));
  p.B = random(n, m);
  if (uniform_int(0, 3) == 0) {
    // Uncontrollable stable modes: A = T [A₁₁ A₁₂; 0 A₂₂] Tᵀ, B = T [B₁; 0], A₂₂ Hurwitz.
    const int r = uniform_int(1, n - 1);
    const MatrixXd D = random(r, r);
    p.A.bottomLeftCorner(r, n - r).setZero();
    p.A.bottomRightCorner(r, r) =
        -(D * D.transpose() / r + 0.1 * MatrixXd::Identity(r, r)) + 0.5 * (D - D.transpose());
    p.B.bottomRows(r).setZero();
    const MatrixXd T = Eigen::HouseholderQR<MatrixXd>(random(n, n)).householderQ();
    p.A = T * p.A * T.transpose();
    p.B = T * p.B;
  }
  p.A *= std::pow(10.0, uniform(-1, 1));
  if (uniform_int(0, 1) == 0) {
    const MatrixXd C = random(uniform_int(1, n - 1), n);
    p.Q = C.transpose() * C;  // singular
  } else {
    const MatrixXd C = random(n, n);
    p.Q = C.transpose() * C / n + 0.1 * MatrixXd::Identity(n, n);
  }
  p.ill_conditioned_R = m > 1 && uniform_int(0, 2) == 0;
  if (p.ill_conditioned_R) {
    const MatrixXd U = Eigen::HouseholderQR<MatrixXd>(random(m, m)).householderQ();
    const double decades = uniform(3, 6);
    Eigen::VectorXd d(m);
    for (int i = 0; i < m; ++i) d(i) = std::pow(10.0, -decades * i / (m - 1));
    p.R = U * d.asDiagonal() * U.transpose();
    p.R = (0.5 * (p.R + p.R.transpose())).eval();  // exactly symmetric: G is then one matrix
  } else {
    const MatrixXd D = random(m, m);
    p.R = D * D.transpose() + MatrixXd::Identity(m, m);
  }
  return p;
}

/// The independent checks of one solution; false (with a message) when one fails.
int undetermined = 0;  // hopeless problems whose closed loop Eigen finds unstable

/// `direct` is the direct solve of the problem (its condition estimate; warm results have none).
::testing::AssertionResult verified(const RandomProblem& p, const MatrixXld& G,
                                    const CareResult& result, const CareResult& direct) {
  if (!result.ok()) {
    return ::testing::AssertionFailure() << to_string(result.status) << " ("
                                         << to_string(result.method) << "): " << result.message;
  }
  const MatrixXd& X = result.X;
  if (!X.allFinite()) return ::testing::AssertionFailure() << "X not finite";
  if ((X - X.transpose()).norm() > 1e-14 * X.norm()) {
    return ::testing::AssertionFailure() << "X not symmetric";
  }
  // G = B R⁻¹ Bᵀ itself is known to about eps·cond(R) when R is ill conditioned (CAREX 2.2).
  // Where the estimated condition exceeds 1e12 (as few as three correct digits) the residual of the
  // rounded X itself is uncertain: the library's long double residual and this one differ by up to
  // 30× there (a problem of an earlier, m ≥ 1 draw: n = 34, κ ≈ 7e28: 6.3e-9 against 1.7e-7), so
  // only 1e-6 is demanded of those.
  const bool hopeless = !(direct.condition_estimate < 1e12);
  const double bound = hopeless ? 1e-6 : (p.ill_conditioned_R ? 1e-10 : 1e-12);
  const double residual = residual_long_double(p.A, G, p.Q, X);
  if (!(residual <= bound)) {
    return ::testing::AssertionFailure()
           << "long double residual " << residual << " > " << bound << " (reported "
           << result.relative_residual << ", " << to_string(result.method) << ", rcond(R) "
           << result.rcond_R << ", extended " << result.residual_in_extended_precision << ")";
  }
  // Stabilizing, by Eigen's eigensolver. Where κ ≥ 1e12 the closed loop A − G X is formed with
  // cancellation of about κ eps and its eigenvalues may not be determined either (problem
  // n = 34, m = 1, κ ≈ 7e28: −0.15 by dgees, +0.04 by Eigen): those are counted
  // (`undetermined`), not judged one by one.
  const double abscissa = closed_loop_abscissa(p.A, G, X);
  if (hopeless) {
    if (!(abscissa < 0)) ++undetermined;
  } else if (!(abscissa < 0)) {
    return ::testing::AssertionFailure() << "not stabilizing: max Re λ = " << abscissa;
  }
  return ::testing::AssertionSuccess();
}

// 2000 problems: the slow tier.
TEST(RiccatiHardSlow, TwoThousandRandomStabilizableProblemsDirectAndWarmNewton) {
  constexpr int kProblems = 2000;
  int warnings = 0;
  for (int index = 0; index < kProblems; ++index) {
    const RandomProblem p = random_problem(index);
    const Eigen::Index n = p.A.rows();
    SCOPED_TRACE("random problem " + std::to_string(index) + ": n = " + std::to_string(n) +
                 ", m = " + std::to_string(p.B.cols()));
    const MatrixXld G = g_long_double(p.B, p.R);
    const CareResult direct = solve_care(p.A, p.B, p.R, p.Q);
    ASSERT_TRUE(verified(p, G, direct, direct)) << "direct";
    if (direct.poorly_conditioned()) ++warnings;
    // Warm Newton from the solution perturbed by 1e-4 ‖X‖ (a symmetric random direction).
    std::mt19937_64 generator(0xfeed0000u + static_cast<unsigned>(index));
    std::normal_distribution<double> normal;
    MatrixXd S(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i < n; ++i) S(i, j) = normal(generator);
    }
    S = 0.5 * (S + S.transpose());
    const MatrixXd X0 = direct.X + 1e-4 * direct.X.norm() / S.norm() * S;
    const CareResult warm = solve_care_newton(p.A, p.B, p.R, p.Q, X0);
    ASSERT_TRUE(verified(p, G, warm, direct)) << "warm Newton";
  }
  RecordProperty("poorly_conditioned", warnings);
  RecordProperty("undetermined_stability", undetermined);
  std::printf(
      "random CARE problems: %d, %d flagged poorly conditioned, %d with κ ≥ 1e12 whose "
      "closed loop Eigen's eigensolver finds unstable\n",
      kProblems, warnings, undetermined);
  EXPECT_LE(undetermined, 2)
      << "more undetermined solutions than expected (one was seen with m = 1)";
}

}  // namespace
}  // namespace rotorbeam
