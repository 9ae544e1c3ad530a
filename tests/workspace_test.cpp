// The Model/Data split of dynamics.hpp: a Dynamics object is const and keeps no scratch, so
// one object may be shared; every evaluation computes in a DynamicsWorkspace that its caller
// owns. The results do not depend on which workspace is used nor on what it was used for
// before, a workspace of another object is refused, and threads that share one model, each
// with its own integrator, compute exactly what one thread does.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/dynamics.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "rotorbeam/simulation/simulation.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

struct Case {
  DiscretizationMethod method;
  int size;  ///< N nodes or n modes
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return (info.param.method == DiscretizationMethod::finite_difference ? "FiniteDifferenceN"
                                                                       : "AssumedModesN") +
         std::to_string(info.param.size);
}

std::unique_ptr<HubBeamSystem> make_system(const Case& c) {
  DiscretizationOptions options = testing::paper_discretization();
  options.method = c.method;
  options.nodes = c.method == DiscretizationMethod::finite_difference ? c.size : 21;
  options.modes = c.method == DiscretizationMethod::assumed_modes ? c.size : 1;
  return make_discretization(testing::paper_parameters(), options);  // α = 5°, air on
}

/// Spinning at 80 rad/s, deflected and vibrating, climbing: every term of f(x, u) is active.
Eigen::VectorXd spinning_state(const Dynamics& dynamics) {
  Eigen::VectorXd state = initial_state(
      dynamics,
      InitialConditions{.height = 0.5, .climb_rate = 0.2, .angle = 1.0, .angular_velocity = 80.0});
  for (int k = 0; k < dynamics.num_beam_coordinates(); ++k) {
    state[state_index::beam_velocity(k)] = 0.05 * std::sin(k + 1.0);
  }
  return state;
}

class WorkspaceTest : public ::testing::TestWithParam<Case> {};

// A workspace that has served trims at other speeds, Jacobians and derivatives at other states
// gives bit for bit what a fresh one gives.
TEST_P(WorkspaceTest, ResultsDoNotDependOnTheWorkspaceHistory) {
  const std::unique_ptr<HubBeamSystem> system = make_system(GetParam());
  const Dynamics& dynamics = *system;
  const int nx = dynamics.num_states();
  const Eigen::VectorXd x = spinning_state(dynamics);
  Eigen::VectorXd u(input_index::kCount);
  u << 1.5, 0.3;

  const auto evaluate = [&](DynamicsWorkspace& workspace) {
    struct {
      Eigen::VectorXd derivative;
      Eigen::MatrixXd jacobian, input_matrix;
      TrimState trim;
    } result{Eigen::VectorXd(nx), Eigen::MatrixXd(nx, nx), Eigen::MatrixXd(nx, 2), {}};
    dynamics.trim(80.0, 0.2, false, result.trim, workspace);
    dynamics.state_jacobian(x, u, result.jacobian, workspace);
    dynamics.derivative(x, u, result.derivative, workspace);
    dynamics.input_matrix(x, result.input_matrix, workspace);
    return result;
  };
  const auto fresh = evaluate(*dynamics.make_workspace());

  const std::unique_ptr<DynamicsWorkspace> used = dynamics.make_workspace();
  TrimState other_trim;
  Eigen::VectorXd other_derivative(nx);
  Eigen::MatrixXd other_jacobian(nx, nx);
  const Eigen::VectorXd y = 2.0 * x;
  dynamics.trim(50.0, 0.0, true, other_trim, *used);
  dynamics.state_jacobian(y, -u, other_jacobian, *used);
  dynamics.derivative(y, -u, other_derivative, *used);
  const auto reused = evaluate(*used);
  EXPECT_EQ(reused.derivative, fresh.derivative);
  EXPECT_EQ(reused.jacobian, fresh.jacobian);
  EXPECT_EQ(reused.input_matrix, fresh.input_matrix);
  EXPECT_EQ(reused.trim.beam_coordinates, fresh.trim.beam_coordinates);
  EXPECT_EQ(reused.trim.torque, fresh.trim.torque);
  EXPECT_EQ(reused.trim.hub_acceleration, fresh.trim.hub_acceleration);
  // A second trim at the same speed reuses the workspace's factorization: the same again.
  TrimState again;
  dynamics.trim(80.0, 0.2, false, again, *used);
  EXPECT_EQ(again.beam_coordinates, fresh.trim.beam_coordinates);
}

// Even an object of the same discretization and size has its own trim factorization to keep:
// its workspace is refused, not silently used.
TEST_P(WorkspaceTest, AnotherObjectsWorkspaceIsRefused) {
  const std::unique_ptr<HubBeamSystem> system = make_system(GetParam());
  const std::unique_ptr<HubBeamSystem> twin = make_system(GetParam());
  const std::unique_ptr<DynamicsWorkspace> foreign = twin->make_workspace();
  EXPECT_EQ(&foreign->owner(), twin.get());
  const int nx = system->num_states();
  const Eigen::VectorXd x = spinning_state(*system);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(input_index::kCount);
  Eigen::VectorXd derivative(nx);
  Eigen::MatrixXd jacobian(nx, nx), input_matrix(nx, 2);
  TrimState trim;
  EXPECT_THROW(system->derivative(x, u, derivative, *foreign), std::invalid_argument);
  EXPECT_THROW(system->state_jacobian(x, u, jacobian, *foreign), std::invalid_argument);
  EXPECT_THROW(system->input_matrix(x, input_matrix, *foreign), std::invalid_argument);
  EXPECT_THROW(system->trim(80.0, 0.0, false, trim, *foreign), std::invalid_argument);
  // And an integrator of the twin does not resolve the timing of this object.
  EXPECT_THROW(resolve_timing(*system, RungeKutta4(*twin), TimeOptions{}), std::invalid_argument);
}

// One const model, four threads, each with its own integrator (hence workspace): every thread
// ends on the state that one thread alone reaches, bit for bit.
TEST_P(WorkspaceTest, ThreadsShareOneConstModel) {
  const std::unique_ptr<const HubBeamSystem> system = make_system(GetParam());
  const Dynamics& dynamics = *system;
  const Eigen::VectorXd x0 = spinning_state(dynamics);
  Eigen::VectorXd u(input_index::kCount);
  u << 0.0, 0.5;
  const double step = resolve_timing(dynamics, RungeKutta4(dynamics), TimeOptions{}).step;
  constexpr int kSteps = 2000;
  const auto integrate = [&] {
    RungeKutta4 rk4(dynamics);
    Eigen::VectorXd x = x0;
    for (int i = 0; i < kSteps; ++i) rk4.step(u, step, x);
    return x;
  };
  const Eigen::VectorXd alone = integrate();
  ASSERT_TRUE(alone.allFinite());

  constexpr int kThreads = 4;
  std::vector<Eigen::VectorXd> ends(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) threads.emplace_back([&, t] { ends[t] = integrate(); });
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(ends[t], alone) << "thread " << t;
}

INSTANTIATE_TEST_SUITE_P(BothDiscretizations, WorkspaceTest,
                         ::testing::Values(Case{DiscretizationMethod::finite_difference, 21},
                                           Case{DiscretizationMethod::assumed_modes, 3}),
                         case_name);

}  // namespace
}  // namespace rotorbeam
