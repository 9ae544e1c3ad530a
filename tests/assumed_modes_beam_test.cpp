#include "rotorbeam/model/assumed_modes_beam.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

using testing::analytic_cantilever_frequency;
using testing::flat_plate;

AssumedModesBeam make_beam(int modes, const Parameters& p = testing::paper_parameters()) {
  return AssumedModesBeam(p, flat_plate(p), modes);
}

// The clamped-free modes are the exact eigenfunctions, so the frequencies are exact.
TEST(AssumedModesBeam, FrequenciesEqualTheAnalyticValues) {
  const Parameters p = testing::paper_parameters();
  for (int modes : {1, 5, 20, 40}) {
    const Eigen::VectorXd omegas = make_beam(modes, p).natural_frequencies();
    ASSERT_EQ(omegas.size(), modes);
    for (int i = 0; i < modes; ++i) {
      const double exact = analytic_cantilever_frequency(p, i + 1);
      EXPECT_NEAR(omegas[i] / exact, 1.0, 1e-9) << modes << " modes, mode " << i + 1;
    }
  }
}

TEST(AssumedModesBeam, GalerkinMatricesAreTheModalOnes) {
  const Parameters p = testing::paper_parameters();
  const AssumedModesBeam beam = make_beam(20, p);
  const double rho_a = p.mass_per_length(), length = p.length;
  const Eigen::MatrixXd expected_mass = rho_a * length * Eigen::MatrixXd::Identity(20, 20);
  EXPECT_LT((beam.modal_mass_matrix() - expected_mass).cwiseAbs().maxCoeff(),
            1e-10 * rho_a * length);
  for (int i = 0; i < 20; ++i) {
    const double expected = p.bending_stiffness() * std::pow(beam.modes()[i].beta(), 4) * length;
    EXPECT_NEAR(beam.stiffness_matrix()(i, i) / expected, 1.0, 1e-10);
  }
}

// Static tip deflection under gravity with the hub fixed converges to ρA g L⁴/(8EI) as
// modes are added.
TEST(AssumedModesBeam, StaticTipDeflectionConvergesAsModesAreAdded) {
  const Parameters p = testing::paper_parameters();
  const double exact =
      -p.mass_per_length() * p.gravity * std::pow(p.length, 4) / (8 * p.bending_stiffness());
  double previous = 1.0;
  for (int modes : {1, 2, 4, 8, 16}) {
    const AssumedModesBeam beam = make_beam(modes, p);
    const Eigen::VectorXd load =
        beam.generalized_load([&](double) { return -p.mass_per_length() * p.gravity; });
    Eigen::VectorXd state = Eigen::VectorXd::Zero(beam.num_states());
    const Eigen::VectorXd coordinates = beam.stiffness_matrix().ldlt().solve(load);
    for (int k = 0; k < modes; ++k) state[state_index::beam_coordinate(k)] = coordinates[k];
    const double error = std::abs(beam.deflection(state, p.length) / exact - 1.0);
    EXPECT_LT(error, previous) << modes << " modes";
    previous = error;
  }
  EXPECT_LT(previous, 1e-4);
}

TEST(AssumedModesBeam, ArrowSolveEqualsDenseSolve) {
  for (int modes : {1, 3, 20}) {
    const AssumedModesBeam beam = make_beam(modes);
    const Eigen::VectorXd coordinates = Eigen::VectorXd::Random(modes) * 0.05;
    const Eigen::VectorXd rhs = Eigen::VectorXd::Random(modes + 2);
    Eigen::VectorXd arrow(modes + 2);
    beam.solve_mass_matrix(coordinates, rhs, arrow);
    const Eigen::VectorXd dense = beam.mass_matrix(coordinates).lu().solve(rhs);
    EXPECT_LT((arrow - dense).norm() / dense.norm(), 1e-12) << modes << " modes";
  }
}

TEST(AssumedModesBeam, ProjectsTheInitialShapeByLeastSquares) {
  const Parameters p = testing::paper_parameters();
  const AssumedModesBeam beam = make_beam(6, p);
  const auto shape = [&](double x) {
    return default_tip_deflection(p.angle_of_attack) * uniform_load_shape(x, p.length);
  };
  const Eigen::VectorXd state = initial_state(beam, InitialConditions{});
  // Six modes represent the quartic to better than 1e-4 of the tip value everywhere.
  for (double x = 0.0; x <= p.length; x += 0.05) {
    EXPECT_NEAR(beam.deflection(state, x), shape(x), 1e-4 * 0.063);
  }
}

TEST(AssumedModesBeam, RefusesModeCountsOutsideTheSupportedRange) {
  EXPECT_THROW(make_beam(0), InputError);
  EXPECT_THROW(make_beam(AssumedModesBeam::kMaxModes + 1), InputError);
}

TEST(AssumedModesBeam, StateJacobianMatchesDifferenceQuotients) {
  const AssumedModesBeam beam = make_beam(3);
  const int n = beam.num_states();
  Eigen::VectorXd x = Eigen::VectorXd::Random(n) * 0.01;
  x[state_index::kClimbRate] = -0.4;
  x[state_index::kAngularVelocity] = 80.0;
  Eigen::VectorXd u(2);
  u << 0.0, 1.5;
  testing::expect_jacobian_matches_differences(beam, x, u);
}

}  // namespace
}  // namespace rotorbeam
