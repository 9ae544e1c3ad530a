#include "rotorbeam/simulation/held_input_stepper.hpp"

#include <cmath>
#include <stdexcept>

#include "common/format.hpp"
#include "error_controlled_integrator.hpp"
#include "held_input_system.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

HeldInputStepper::HeldInputStepper(const Dynamics& dynamics, const TimeOptions& options,
                                   double deflection_limit)
    : options_(options), input_(Eigen::VectorXd::Zero(input_index::kCount)) {
  if (!options.error_controlled()) {
    throw std::invalid_argument("HeldInputStepper: rk4 is not error-controlled");
  }
  options.validate();
  system_ = std::make_unique<HeldInputSystem>(dynamics, input_, deflection_limit);
}

HeldInputStepper::~HeldInputStepper() = default;

HeldInputStepper::Outcome HeldInputStepper::advance(
    double start, Eigen::VectorXd& state, const Eigen::VectorXd& input, double end, double interval,
    const std::function<void(double, const Eigen::VectorXd&)>& on_row) {
  if (!(interval > 0.0)) throw std::invalid_argument("HeldInputStepper: interval must be > 0");
  input_ = input;
  if (!integrator_) {
    integrator_ = make_error_controlled_integrator(options_, *system_, start, state);
  } else {
    integrator_->restart(start, state);
  }
  if (end <= start) return {start, false};
  const double slack = 1e-9 * interval;  // [s]
  long next_row = static_cast<long>(std::floor(start / interval + 1e-9)) + 1;
  Eigen::VectorXd row_state(state.size());
  double time = start;
  while (time < end - slack) {
    StepOutcome outcome;
    try {
      outcome = integrator_->step(end);
    } catch (const RunError& error) {
      throw RunError("at t = " + format_seconds(time) + " (in a step from it): " + error.what());
    }
    for (; next_row * interval <= outcome.time + slack && next_row * interval < end - slack;
         ++next_row) {
      integrator_->interpolate(next_row * interval, row_state);
      on_row(next_row * interval, row_state);
    }
    time = outcome.time;
    state = integrator_->state();
    if (outcome.root_found) return {time, true};
  }
  return {end, false};
}

IntegratorStatistics HeldInputStepper::statistics() const {
  return integrator_ ? integrator_->statistics() : IntegratorStatistics{};
}

}  // namespace rotorbeam
