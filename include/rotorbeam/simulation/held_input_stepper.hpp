#pragma once
// A step to a given time with time.integrator = "adaptive" | "implicit" and the input held
// (docs/integrators.md, "Python"): what rotorbeam.Simulation steps with when the integrator
// chooses its own steps. No SUNDIALS type here (src/simulation/held_input_stepper.cpp).

#include <Eigen/Core>
#include <functional>
#include <memory>

#include "rotorbeam/model/dynamics.hpp"
#include "rotorbeam/simulation/simulation.hpp"

namespace rotorbeam {

class ErrorControlledIntegrator;
class HeldInputSystem;

class HeldInputStepper {
 public:
  /// Where advance() ended.
  struct Outcome {
    double time = 0.0;              ///< [s]: `end`, or the deflection limit's crossing
    bool deflection_limit = false;  ///< |v(L)| reached the limit (located to the tolerance)
  };

  /// options.integrator adaptive or implicit (std::invalid_argument for rk4), its tolerances
  /// valid (InputError naming the key otherwise); deflection_limit [m] > 0. `dynamics` must
  /// outlive the stepper.
  HeldInputStepper(const Dynamics& dynamics, const TimeOptions& options, double deflection_limit);
  ~HeldInputStepper();
  HeldInputStepper(const HeldInputStepper&) = delete;
  HeldInputStepper& operator=(const HeldInputStepper&) = delete;

  /// Integrates from (start, state) to `end` [s] with `input` held, restarting the integrator
  /// at `start` (the input or the state may have changed since the last call). Calls
  /// on_row(t, x) from the dense output at each t = j · interval with start < t < end
  /// (interval [s] > 0). Leaves the state at `end`, or at the deflection limit's crossing.
  /// RunError (with the time) if the integrator fails.
  Outcome advance(double start, Eigen::VectorXd& state, const Eigen::VectorXd& input, double end,
                  double interval,
                  const std::function<void(double, const Eigen::VectorXd&)>& on_row);
  /// The counters, over every advance() so far.
  IntegratorStatistics statistics() const;

 private:
  TimeOptions options_;
  Eigen::VectorXd input_;  // the held input the system reads
  std::unique_ptr<HeldInputSystem> system_;
  std::unique_ptr<ErrorControlledIntegrator> integrator_;  // made at the first advance()
};

}  // namespace rotorbeam
