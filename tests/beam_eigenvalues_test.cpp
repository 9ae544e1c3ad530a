// The beam's eigenvalue helpers (src/model/beam_eigenvalues.hpp): LAPACK's general solver and
// the inverse iteration for the lowest eigenvalue, against closed forms and each other.

#include "model/beam_eigenvalues.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "rotorbeam/errors.hpp"

namespace rotorbeam {
namespace {

// k·tridiag(−1, 2, −1) [N/m]: the string's (and the tension term's) stencil, with eigenvalues
// (k/m)(2 − 2 cos(jπ/(n + 1))) for the mass m I.
Eigen::SparseMatrix<double> string_stiffness(int n, double k) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    entries.emplace_back(i, i, 2.0 * k);
    if (i > 0) entries.emplace_back(i, i - 1, -k);
    if (i + 1 < n) entries.emplace_back(i, i + 1, -k);
  }
  Eigen::SparseMatrix<double> stiffness(n, n);
  stiffness.setFromTriplets(entries.begin(), entries.end());
  return stiffness;
}

double string_eigenvalue(int j, int n, double k, double m) {
  return k / m * (2.0 - 2.0 * std::cos(j * std::numbers::pi / (n + 1)));
}

TEST(BeamEigenvalues, GeneralSolverGivesTheStringsClosedForm) {
  for (const int n : {1, 5, 60}) {
    const double k = 3.0e4, m = 0.25;
    const Eigen::MatrixXd dynamic = Eigen::MatrixXd(string_stiffness(n, k)) / m;
    const Eigen::VectorXcd values = general_eigenvalues(dynamic);
    ASSERT_EQ(values.size(), n);
    Eigen::VectorXd real = values.real();
    std::sort(real.begin(), real.end());
    for (int j = 1; j <= n; ++j) {
      EXPECT_NEAR(real[j - 1], string_eigenvalue(j, n, k, m), 1e-12 * 4.0 * k / m)
          << "n = " << n << ", j = " << j;
      EXPECT_EQ(values.imag()[j - 1], 0.0);
    }
  }
}

TEST(BeamEigenvalues, GeneralSolverFindsAComplexPair) {
  Eigen::Matrix2d rotation;
  rotation << 1.0, -2.0, 2.0, 1.0;  // 1 ± 2i
  const Eigen::VectorXcd values = general_eigenvalues(rotation);
  EXPECT_NEAR(values[0].real(), 1.0, 1e-15);
  EXPECT_NEAR(std::abs(values[0].imag()), 2.0, 1e-15);
  EXPECT_NEAR(values[0].imag(), -values[1].imag(), 1e-15);
}

TEST(BeamEigenvalues, GeneralSolverRefusesBadMatrices) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(3, 3);
  a(1, 2) = std::nan("");
  EXPECT_THROW(general_eigenvalues(a), RunError);
  EXPECT_THROW(general_eigenvalues(Eigen::MatrixXd::Zero(2, 3)), InputError);
  EXPECT_EQ(general_eigenvalues(Eigen::MatrixXd(0, 0)).size(), 0);
}

TEST(BeamEigenvalues, InverseIterationGivesTheStringsLowestEigenvalue) {
  for (const int n : {1, 2, 10, 200, 2000}) {
    const double k = 5.0e3, m = 0.1;
    const std::optional<double> lowest =
        lowest_eigenvalue(string_stiffness(n, k), Eigen::VectorXd::Constant(n, m));
    ASSERT_TRUE(lowest.has_value()) << "n = " << n;
    const double exact = string_eigenvalue(1, n, k, m);
    EXPECT_NEAR(*lowest, exact, 1e-9 * exact) << "n = " << n;
  }
}

// A mass that varies along the span and a stiffness that is not symmetric but similar to a
// symmetric one (D S D⁻¹, like the finite differences' weighted stencil): the real spectrum
// of M⁻¹K from LAPACK, its least element from the iteration.
TEST(BeamEigenvalues, InverseIterationAgreesWithTheGeneralSolver) {
  const int n = 80;
  Eigen::VectorXd mass(n), scale(n);
  for (int i = 0; i < n; ++i) {
    mass[i] = 0.5 + 0.4 * std::sin(0.3 * i);
    scale[i] = 1.0 + 0.5 * std::cos(0.2 * i);
  }
  const Eigen::MatrixXd symmetric = Eigen::MatrixXd(string_stiffness(n, 2.0e3));
  const Eigen::MatrixXd stiffness =
      scale.asDiagonal() * symmetric * scale.cwiseInverse().asDiagonal();
  ASSERT_GT((stiffness - stiffness.transpose()).norm(), 1.0);  // really not symmetric
  const Eigen::VectorXcd values = general_eigenvalues(mass.cwiseInverse().asDiagonal() * stiffness);
  EXPECT_LT(values.imag().cwiseAbs().maxCoeff(), 1e-9 * values.real().maxCoeff());
  const double reference = values.real().minCoeff();
  const std::optional<double> lowest = lowest_eigenvalue(stiffness.sparseView(), mass);
  ASSERT_TRUE(lowest.has_value());
  EXPECT_NEAR(*lowest, reference, 1e-9 * reference);
}

TEST(BeamEigenvalues, InverseIterationGivesUpWhereItCannotSettle) {
  // K⁻¹M with a complex dominant pair (K = [[1, −1], [1, 1]]: λ = 1 ± i) never settles.
  Eigen::MatrixXd turning(2, 2);
  turning << 1.0, -1.0, 1.0, 1.0;
  EXPECT_FALSE(lowest_eigenvalue(turning.sparseView(), Eigen::Vector2d(1.0, 1.0)).has_value());
  // A singular stiffness, a mass that is not positive, mismatched sizes.
  Eigen::MatrixXd singular(2, 2);
  singular << 1.0, 1.0, 1.0, 1.0;
  EXPECT_FALSE(lowest_eigenvalue(singular.sparseView(), Eigen::Vector2d(1.0, 1.0)).has_value());
  EXPECT_FALSE(lowest_eigenvalue(string_stiffness(2, 1.0), Eigen::Vector2d(1.0, 0.0)).has_value());
  EXPECT_FALSE(lowest_eigenvalue(string_stiffness(3, 1.0), Eigen::Vector2d(1.0, 1.0)).has_value());
}

// Where the iteration gives up, the dense spectrum answers: M⁻¹K = diag(1/2, 1) K for the
// complex pair above has λ = (3 ± i√7)/4, real part 3/4; where it settles, the two agree.
TEST(BeamEigenvalues, LowestRealEigenvalueFallsBackToTheDenseSpectrum) {
  Eigen::MatrixXd turning(2, 2);
  turning << 1.0, -1.0, 1.0, 1.0;
  EXPECT_NEAR(lowest_real_eigenvalue(turning.sparseView(), Eigen::Vector2d(2.0, 1.0)), 0.75, 1e-14);
  const Eigen::SparseMatrix<double> k = string_stiffness(50, 1.0);
  const Eigen::VectorXd m = Eigen::VectorXd::Ones(50);
  EXPECT_EQ(lowest_real_eigenvalue(k, m), *lowest_eigenvalue(k, m));
}

}  // namespace
}  // namespace rotorbeam
