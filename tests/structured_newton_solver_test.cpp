// The implicit integrator's structured Newton solver (src/simulation/structured_newton_solver.hpp,
// docs/integrators.md): its solution of (I − γJ) x = b equals the dense LU's to round-off, on
// finite differences with and without centrifugal stiffening, with the flat plate, BEMT and the
// uniform (disc-wide) inflow, and with tip load points; the pieces it is built from reproduce
// the dense Jacobian (M⁻¹ (local + u rᵀ) = the acceleration rows), and the beam blocks are
// banded (half-bandwidth 2: the stencils and the strip loads).

#include "simulation/structured_newton_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <string>
#include <tuple>

#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/hub_beam_system.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

enum class Air { flat_plate, bemt, uniform };

struct Case {
  Air air;
  bool stiffened;
  int tip_load_points;
};

std::string name(const ::testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  const char* air = c.air == Air::flat_plate ? "FlatPlate"
                    : c.air == Air::bemt     ? "Bemt"
                                             : "Uniform";
  return std::string(air) + (c.stiffened ? "Stiffened" : "Plain") +
         (c.tip_load_points > 0 ? "TipPoints" : "");
}

std::unique_ptr<HubBeamSystem> make_system(const Case& c) {
  Parameters parameters;
  parameters.centrifugal_stiffening = c.stiffened;
  DiscretizationOptions options;
  options.nodes = 21;
  options.tip_load_points = c.tip_load_points;
  if (c.air == Air::flat_plate) {
    options = testing::paper_discretization(options);
  } else {
    options.blade_element.inflow = c.air == Air::bemt ? InflowKind::bem : InflowKind::uniform;
  }
  return make_discretization(parameters, options);
}

class StructuredNewtonSolverTest : public ::testing::TestWithParam<Case> {};

TEST_P(StructuredNewtonSolverTest, MatchesTheDenseSolve) {
  const auto system = make_system(GetParam());
  const auto workspace = system->make_workspace();
  const int size = system->num_states();
  const int q = system->num_beam_coordinates() + 2;
  Eigen::VectorXd state = testing::excited_state(*system);
  state[state_index::kAngularVelocity] = 90.0;  // [rad/s]: thrust, so the inflow is not zero
  const Eigen::Vector2d input(3.0, 1.5);        // F [N], T [N·m]

  Eigen::MatrixXd jacobian(size, size);
  ForceJacobian parts;
  system->force_jacobian(state, input, jacobian, parts, *workspace);
  // The same dense Jacobian as state_jacobian (up to the inflow solvers' warm starts, which a
  // second evaluation begins from the first's answer).
  Eigen::MatrixXd reference(size, size);
  system->state_jacobian(state, input, reference, *workspace);
  EXPECT_LE((jacobian - reference).cwiseAbs().maxCoeff(), 1e-12 * reference.cwiseAbs().maxCoeff());

  // The pieces: M (local + u rᵀ) in the acceleration rows, q order.
  const Eigen::MatrixXd mass =
      system->mass_matrix(state(Eigen::seqN(state_index::kFirstBeam, q - 2, 2)));
  // mass_matrix's beam rows carry N_b blades, the pieces' one blade's.
  Eigen::MatrixXd one_blade_mass = mass;
  one_blade_mass.bottomRows(q - 2) /= system->num_blades();
  const Eigen::MatrixXd force = parts.local + parts.inflow_forces * parts.inflow_rates.transpose();
  Eigen::MatrixXd accelerations(q, size);
  for (int i = 0; i < q; ++i) accelerations.row(i) = jacobian.row(2 * i + 1);
  const double scale = (one_blade_mass * accelerations).cwiseAbs().maxCoeff();
  EXPECT_LT((one_blade_mass * accelerations - force).cwiseAbs().maxCoeff(), 1e-12 * scale);
  if (GetParam().air == Air::uniform) {
    EXPECT_GT(parts.inflow_forces.norm(), 0.0);
    EXPECT_GT(parts.inflow_rates.norm(), 0.0);
  } else {
    EXPECT_EQ(parts.inflow_forces.norm(), 0.0);
  }

  StructuredNewtonSolver solver;
  solver.set_jacobian(parts);
  EXPECT_EQ(solver.bandwidth(), 2);  // K's stencil (the loads: 0 on the nodes, 1 with tip points)
  // γ across the range CVODE uses: from well below the fastest beam period to far above it.
  for (const double gamma : {1e-6, 1e-4, 1e-2}) {
    const Eigen::MatrixXd newton = Eigen::MatrixXd::Identity(size, size) - gamma * jacobian;
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(size, -1.0, 2.0).array().sin();
    const Eigen::VectorXd dense = newton.partialPivLu().solve(b);
    ASSERT_TRUE(solver.factor(gamma));
    Eigen::VectorXd x(size);
    solver.solve(b, x);
    EXPECT_LT((x - dense).norm(), 1e-10 * dense.norm()) << "γ = " << gamma;
    EXPECT_LT((newton * x - b).norm(), 1e-10 * b.norm()) << "γ = " << gamma;
    solver.solve(b, x);  // a second solve with the same factorization, in place
    Eigen::VectorXd in_place = b;
    solver.solve(in_place, in_place);
    EXPECT_EQ((in_place - x).cwiseAbs().maxCoeff(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(FiniteDifferences, StructuredNewtonSolverTest,
                         ::testing::Values(Case{Air::flat_plate, false, 0},
                                           Case{Air::flat_plate, true, 0}, Case{Air::bemt, true, 0},
                                           Case{Air::bemt, false, 0}, Case{Air::uniform, true, 0},
                                           Case{Air::uniform, false, 0}, Case{Air::bemt, true, 8},
                                           Case{Air::uniform, true, 8}),
                         name);

}  // namespace
}  // namespace rotorbeam
