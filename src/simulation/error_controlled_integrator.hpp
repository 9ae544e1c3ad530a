#pragma once
// The error-controlled integrators behind time.integrator = "adaptive" | "implicit"
// (docs/integrators.md): a small interface over SUNDIALS (ARKODE's ERKStep, CVODE), so that no
// SUNDIALS type leaves src/simulation/. They integrate an OdeSystem, which knows nothing of
// rotors: the time loop adapts a Dynamics to it, the tests a harmonic oscillator.

#include <Eigen/Core>
#include <memory>

#include "rotorbeam/model/force_jacobian.hpp"
#include "rotorbeam/simulation/simulation.hpp"

namespace rotorbeam {

/// ẋ = f(t, x), its Jacobian, and functions g(t, x) whose zeros stop the integration.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  /// ẋ = f(t, x). May throw (RunError, e.g. an air load outside its table): the integrator
  /// stops and rethrows it.
  virtual void rhs(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                   Eigen::Ref<Eigen::VectorXd> state_derivative) = 0;
  /// ∂f/∂x, size() × size() (used by the implicit integrator only).
  virtual void jacobian(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                        Eigen::Ref<Eigen::MatrixXd> jacobian) = 0;
  /// Whether force_jacobian() gives ∂f/∂x also in the pieces of the structured Newton solver
  /// (a finite-difference hub–beam system); if not, the implicit integrator factors jacobian()
  /// by a dense LU.
  virtual bool has_force_jacobian() const { return false; }
  /// jacobian(), and its pieces (include/rotorbeam/model/force_jacobian.hpp).
  virtual void force_jacobian(double /*time*/, const Eigen::Ref<const Eigen::VectorXd>& /*state*/,
                              Eigen::Ref<Eigen::MatrixXd> /*jacobian*/, ForceJacobian& /*parts*/) {}
  /// How many root functions g there are (0: none).
  virtual int num_roots() const { return 0; }
  virtual void roots(double /*time*/, const Eigen::Ref<const Eigen::VectorXd>& /*state*/,
                     Eigen::Ref<Eigen::VectorXd> /*values*/) {}
};

/// Where a step ended.
struct StepOutcome {
  double time = 0.0;        ///< [s]; the root's time if root_found
  bool root_found = false;  ///< a root function changed sign within the step
};

/// One SUNDIALS integrator on one OdeSystem, which must outlive it.
class ErrorControlledIntegrator {
 public:
  virtual ~ErrorControlledIntegrator() = default;
  /// Restarts at (t, x), forgetting the history: after a jump of the held input. Counters
  /// carry on.
  virtual void restart(double time, const Eigen::Ref<const Eigen::VectorXd>& state) = 0;
  /// One step of the integrator's own size, never past `stop_time` (reached exactly), and
  /// stopping at a root of the OdeSystem's root functions (located to the tolerance).
  /// RunError with the time reached if the integrator fails (a tolerance it cannot meet,
  /// repeated error-test or convergence failures).
  virtual StepOutcome step(double stop_time) = 0;
  /// The state at the end of the last step (or at its root).
  virtual const Eigen::VectorXd& state() const = 0;
  /// The dense output at `time` within the last step [t_n − h, t_n].
  virtual void interpolate(double time, Eigen::Ref<Eigen::VectorXd> state) = 0;
  virtual IntegratorStatistics statistics() const = 0;
};

/// ARKODE ERKStep with the Dormand–Prince 5(4) pair, error control on (rtol, atol).
std::unique_ptr<ErrorControlledIntegrator> make_adaptive_integrator(
    OdeSystem& system, double time, const Eigen::Ref<const Eigen::VectorXd>& state, double rtol,
    double atol);

/// CVODE variable-order BDF, Newton iterations with the OdeSystem's Jacobian, solved by the
/// structured solver if the system has its pieces (structured_newton_solver.hpp), else by a
/// SUNDIALS dense LU.
std::unique_ptr<ErrorControlledIntegrator> make_implicit_integrator(
    OdeSystem& system, double time, const Eigen::Ref<const Eigen::VectorXd>& state, double rtol,
    double atol);

/// The one for options.integrator (adaptive or implicit; std::invalid_argument for rk4).
std::unique_ptr<ErrorControlledIntegrator> make_error_controlled_integrator(
    const TimeOptions& options, OdeSystem& system, double time,
    const Eigen::Ref<const Eigen::VectorXd>& state);

/// The time loop of simulate() for the error-controlled integrators: the controller sampled
/// at its period and held, output rows from the dense output, the deflection limit located by
/// root finding.
SimulationSummary simulate_error_controlled(const Dynamics& dynamics, Controller& controller,
                                            const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                                            const SimulationOptions& options, Recorder& recorder);

}  // namespace rotorbeam
