#include "rotorbeam/model/finite_difference_beam.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

using testing::analytic_cantilever_frequency;
using testing::flat_plate;
using testing::observed_order;

FiniteDifferenceBeam make_beam(int nodes, const Parameters& p = testing::paper_parameters()) {
  return FiniteDifferenceBeam(p, flat_plate(p), nodes);
}

// The first three FD frequencies against (β_i L)² √(EI/(ρA L⁴)), converging at
// order 2 ± 0.15 between N = 21, 41, 81.
TEST(FiniteDifferenceBeam, FrequenciesConvergeAtSecondOrderToTheCantileverValues) {
  const Parameters p = testing::paper_parameters();
  const int meshes[] = {21, 41, 81};
  double errors[3][3];
  for (int m = 0; m < 3; ++m) {
    const Eigen::VectorXd omegas = make_beam(meshes[m], p).natural_frequencies();
    for (int i = 0; i < 3; ++i) {
      const double exact = analytic_cantilever_frequency(p, i + 1);
      errors[m][i] = (omegas[i] - exact) / exact;
      EXPECT_LT(std::abs(errors[m][i]), 0.05) << "N = " << meshes[m] << ", mode " << i + 1;
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(observed_order(errors[0][i], errors[1][i]), 2.0, 0.15) << "mode " << i + 1;
    EXPECT_NEAR(observed_order(errors[1][i], errors[2][i]), 2.0, 0.15) << "mode " << i + 1;
  }
}

// Static tip deflection under its own weight, hub fixed: ρA g L⁴ / (8 EI).
TEST(FiniteDifferenceBeam, StaticTipDeflectionUnderGravityConvergesAtSecondOrder) {
  const Parameters p = testing::paper_parameters();
  const double exact =
      -p.mass_per_length() * p.gravity * std::pow(p.length, 4) / (8 * p.bending_stiffness());
  const auto error = [&](int nodes) {
    const FiniteDifferenceBeam beam = make_beam(nodes, p);
    const Eigen::VectorXd load =
        beam.generalized_load([&](double) { return -p.mass_per_length() * p.gravity; });
    const Eigen::VectorXd coordinates = beam.stiffness_matrix().lu().solve(load);
    return (coordinates[coordinates.size() - 1] - exact) / exact;
  };
  const double e21 = error(21), e41 = error(41), e81 = error(81);
  EXPECT_LT(std::abs(e21), 0.02);
  EXPECT_NEAR(observed_order(e21, e41), 2.0, 0.15);
  EXPECT_NEAR(observed_order(e41, e81), 2.0, 0.15);
}

// docs/model.md (D34): the ghost-node rows, written out.
TEST(FiniteDifferenceBeam, StiffnessRowsNearTheEndsAreTheGhostNodeRows) {
  const Parameters p = testing::paper_parameters();
  const int nodes = 9;
  const FiniteDifferenceBeam beam = make_beam(nodes, p);
  const double dx = beam.node_spacing();
  const Eigen::MatrixXd& k = beam.stiffness_matrix();
  const Eigen::VectorXd& w = beam.quadrature_weights();
  const auto row = [&](int node) {  // node j = 2..N, divided back by EI w_j Δx / Δx⁴
    return Eigen::RowVectorXd(k.row(node - 2) * std::pow(dx, 4) /
                              (p.bending_stiffness() * w[node - 1] * dx));
  };
  Eigen::RowVectorXd expected = Eigen::RowVectorXd::Zero(nodes - 1);
  expected.head(3) << 7, -4, 1;
  EXPECT_TRUE(row(2).isApprox(expected, 1e-12));
  expected.setZero();
  expected.tail(4) << 1, -4, 5, -2;
  EXPECT_TRUE(row(nodes - 1).isApprox(expected, 1e-12));
  expected.setZero();
  expected.tail(3) << 2, -4, 2;
  EXPECT_TRUE(row(nodes).isApprox(expected, 1e-12));
  expected.setZero();
  expected.head(4) << -4, 6, -4, 1;  // node 3: v_1 = 0 drops out
  EXPECT_TRUE(row(3).isApprox(expected, 1e-12));
}

// The O(N) arrow solve against a dense LU of the same mass matrix.
TEST(FiniteDifferenceBeam, ArrowSolveEqualsDenseSolve) {
  for (int nodes : {5, 6, 21, 40}) {
    const FiniteDifferenceBeam beam = make_beam(nodes);
    const Eigen::VectorXd coordinates = Eigen::VectorXd::Random(nodes - 1) * 0.1;
    const Eigen::VectorXd rhs = Eigen::VectorXd::Random(nodes + 1);
    Eigen::VectorXd arrow(nodes + 1);
    beam.solve_mass_matrix(coordinates, rhs, arrow);
    const Eigen::VectorXd dense = beam.mass_matrix(coordinates).lu().solve(rhs);
    EXPECT_LT((arrow - dense).norm() / dense.norm(), 1e-12) << "nodes = " << nodes;
  }
}

TEST(FiniteDifferenceBeam, MassMatrixHoldsTheTotalMassAndRotaryInertia) {
  const Parameters p = testing::paper_parameters();
  const FiniteDifferenceBeam beam = make_beam(22, p);
  const Eigen::MatrixXd m = beam.mass_matrix(Eigen::VectorXd::Zero(21));
  EXPECT_NEAR(m(0, 0), p.total_mass(), 1e-12);
  const double rotary =
      p.hub_inertia + p.mass_per_length() *
                          (std::pow(p.hub_radius + p.length, 3) - std::pow(p.hub_radius, 3)) / 3.0;
  EXPECT_NEAR(m(1, 1), rotary, 1e-12);
}

TEST(FiniteDifferenceBeam, RefusesTooFewNodes) { EXPECT_THROW(make_beam(4), InputError); }

// The analytic Jacobian against central differences of ẋ = f(x, u), on a spinning,
// deflected, vibrating, climbing state with air.
TEST(FiniteDifferenceBeam, StateJacobianMatchesDifferenceQuotients) {
  const FiniteDifferenceBeam beam = make_beam(11);
  const int n = beam.num_states();
  Eigen::VectorXd x = Eigen::VectorXd::Random(n) * 0.01;
  x[state_index::kClimbRate] = 0.7;
  x[state_index::kAngularVelocity] = 60.0;
  Eigen::VectorXd u(2);
  u << 3.0, 0.4;
  testing::expect_jacobian_matches_differences(beam, x, u);
  const std::unique_ptr<DynamicsWorkspace> workspace = beam.make_workspace();
  Eigen::MatrixXd input_matrix(n, 2);
  beam.input_matrix(x, input_matrix, *workspace);
  Eigen::VectorXd plus(n), minus(n);
  for (int j = 0; j < 2; ++j) {
    Eigen::VectorXd up = u, um = u;
    up[j] += 1e-3;
    um[j] -= 1e-3;
    beam.derivative(x, up, plus, *workspace);
    beam.derivative(x, um, minus, *workspace);
    EXPECT_LT((input_matrix.col(j) - (plus - minus) / 2e-3).norm(),
              1e-8 * input_matrix.col(j).norm());
  }
}

}  // namespace
}  // namespace rotorbeam
