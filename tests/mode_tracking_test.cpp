// Following the beam's modes across speeds by their shapes (docs/model.md (D110)): the mode
// shapes at speed solve their eigenproblem, the MAC of a mode set with itself is the identity,
// matching undoes a permutation that the ascending order imposes, and the Campbell diagram
// names and follows the modes.

#include "rotorbeam/analysis/mode_tracking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "rotorbeam/analysis/campbell.hpp"
#include "rotorbeam/analysis/rotating_frequencies.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

using testing::flat_plate;

std::unique_ptr<HubBeamSystem> make(const Parameters& p, bool finite_differences, int size) {
  if (finite_differences) return std::make_unique<FiniteDifferenceBeam>(p, flat_plate(p), size);
  return std::make_unique<AssumedModesBeam>(p, flat_plate(p), size);
}

// (K + Ω² K_G − Ω² sin²α M) φ = ω² M φ with φᵀ M φ = 1, for both discretizations (the FD
// problem is the non-symmetric one).
TEST(RotatingModes, ShapesSolveTheirEigenproblemWithUnitKineticNorm) {
  const Parameters p = testing::paper_parameters();
  for (const bool fd : {true, false}) {
    const auto system = make(p, fd, fd ? 21 : 6);
    RotatingFrequencies solver(*system);
    const double speed = 60.0;  // [rad/s]
    const RotatingModes& modes = solver.modes(speed);
    const Eigen::VectorXd& M = system->beam_mass_diagonal();
    const double s = std::sin(p.angle_of_attack);
    Eigen::MatrixXd K =
        system->stiffness_matrix() + speed * speed * system->centrifugal_stiffness_matrix();
    K.diagonal() -= speed * speed * s * s * M;
    for (Eigen::Index k = 0; k < modes.shapes.cols(); ++k) {
      const Eigen::VectorXd phi = modes.shapes.col(k);
      EXPECT_NEAR(phi.dot(M.asDiagonal() * phi), 1.0, 1e-12);
      const Eigen::VectorXd residual =
          K * phi - modes.squared_frequencies[k] * M.asDiagonal() * phi;
      EXPECT_LE(residual.norm(), 1e-9 * (K * phi).norm()) << (fd ? "FD" : "AM") << " mode " << k;
    }
    // The eigenvalues are those of squared_frequencies (the same problem without vectors).
    const Eigen::VectorXd values = solver.squared_frequencies(speed);
    EXPECT_LE((values - modes.squared_frequencies).cwiseAbs().maxCoeff(),
              1e-12 * values.cwiseAbs().maxCoeff());
  }
}

// Assumed modes are M-orthogonal exactly (symmetric problem): MAC = I.
TEST(ModeTracking, ModalAssuranceOfAnOrthogonalSetIsTheIdentity) {
  const auto system = make(testing::paper_parameters(), false, 5);
  RotatingFrequencies solver(*system);
  const Eigen::MatrixXd shapes = solver.modes(80.0).shapes;
  const Eigen::MatrixXd mac = modal_assurance(shapes, shapes, system->beam_mass_diagonal());
  EXPECT_LE((mac - Eigen::MatrixXd::Identity(5, 5)).cwiseAbs().maxCoeff(), 1e-12);
  // Scale and sign do not matter.
  const Eigen::MatrixXd scaled = -3.0 * shapes;
  EXPECT_LE(
      (modal_assurance(shapes, scaled, system->beam_mass_diagonal()) - mac).cwiseAbs().maxCoeff(),
      1e-12);
}

// Two modes that cross: at the second speed the ascending order has swapped them. Matching by
// shape returns each to its own column, which matching by order would not.
TEST(ModeTracking, MatchingUndoesThePermutationOfTheAscendingOrder) {
  const int n = 6;
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  Eigen::VectorXd mass(n);
  for (int i = 0; i < n; ++i) mass[i] = 1.0 + 0.1 * i;
  // An M-orthonormal basis (Gram–Schmidt in the M inner product) of random vectors.
  Eigen::MatrixXd basis(n, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = normal(random);
    for (int k = 0; k < j; ++k) v -= basis.col(k).dot(mass.asDiagonal() * v) * basis.col(k);
    basis.col(j) = v / std::sqrt(v.dot(mass.asDiagonal() * v));
  }
  const std::vector<int> permutation = {0, 2, 1, 3, 5, 4};  // modes 2↔3 and 5↔6 cross
  Eigen::MatrixXd current(n, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd perturbation(n);
    for (int i = 0; i < n; ++i) perturbation[i] = 0.02 * normal(random);
    current.col(j) = basis.col(permutation[static_cast<std::size_t>(j)]) + perturbation;
  }
  const std::vector<int> match = match_modes(modal_assurance(basis, current, mass));
  for (int i = 0; i < n; ++i) {
    // Row i (mode i before) is column j with permutation[j] = i.
    const auto it = std::find(permutation.begin(), permutation.end(), i);
    EXPECT_EQ(match[static_cast<std::size_t>(i)], it - permutation.begin()) << "mode " << i;
  }
  // Fewer rows than columns: a mode may be matched to a column past the kept ones.
  const std::vector<int> partial = match_modes(modal_assurance(basis.leftCols(2), current, mass));
  EXPECT_EQ(partial, (std::vector<int>{0, 2}));
  EXPECT_THROW(match_modes(Eigen::MatrixXd::Ones(3, 2)), std::invalid_argument);
}

// The paper's one-field beam: every mode is flatwise, numbered in ascending order; its modes
// do not cross (a one-dimensional fourth-order Sturm–Liouville problem has simple eigenvalues),
// so the followed modes are the ascending ones at every speed, and followed with MAC near 1.
TEST(Campbell, NamesAndFollowsTheFlatwiseModes) {
  Parameters p = testing::paper_parameters();
  p.centrifugal_stiffening = true;
  for (const bool fd : {true, false}) {
    const auto system = make(p, fd, fd ? 31 : 6);
    CampbellOptions options;
    for (int i = 0; i <= 40; ++i) options.speeds.push_back(5.0 * i);  // 0 … 200 rad/s
    options.num_modes = 3;
    const CampbellDiagram diagram = campbell_diagram(*system, options);
    ASSERT_EQ(diagram.labels.size(), 3u);
    ASSERT_EQ(diagram.fields, std::vector<std::string>{"flatwise"});
    RotatingFrequencies solver(*system);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(diagram.labels[static_cast<std::size_t>(k)].text(),
                "flatwise " + std::to_string(k + 1));
      EXPECT_GE(diagram.tracking_mac.col(k).minCoeff(), 0.99);
      EXPECT_NEAR(diagram.participation[0].col(k).minCoeff(), 1.0, 1e-12);
    }
    for (Eigen::Index i = 0; i < diagram.speeds.size(); ++i) {
      const Eigen::VectorXd ascending = solver.frequencies(diagram.speeds[i]).head(3);
      EXPECT_LE((diagram.frequencies.row(i).transpose() - ascending).cwiseAbs().maxCoeff(),
                1e-12 * ascending.maxCoeff())
          << "at " << diagram.speeds[i] << " rad/s";
    }
  }
}

}  // namespace
}  // namespace rotorbeam
