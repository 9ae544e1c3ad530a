// The time loop for time.integrator = "adaptive" | "implicit" (docs/integrators.md): the
// integrator chooses its steps; the controller is sampled at its period and held (zero-order
// hold), the integrator stopping exactly at each sample instant and restarting there (the
// input jumps); output rows come from the integrator's dense output; the deflection limit is
// a root of v(L) ∓ limit, located to the integrator's tolerance.

#include <chrono>
#include <cmath>
#include <limits>

#include "common/format.hpp"
#include "error_controlled_integrator.hpp"
#include "held_input_system.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

SimulationSummary simulate_error_controlled(const Dynamics& dynamics, Controller& controller,
                                            const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                                            const SimulationOptions& options, Recorder& recorder) {
  const auto wall_start = std::chrono::steady_clock::now();
  check_sampled_control(options.time, controller);
  SimulationSummary summary;
  summary.timing = resolve_timing(dynamics, options.time);
  const double end = options.time.end;                     // [s]
  const double interval = summary.timing.output_interval;  // [s]
  const double period = controller.update_period();        // [s]; 0: open loop, set once
  const double length = dynamics.parameters().length;
  const double deflection_limit =
      options.deflection_limit > 0.0 ? options.deflection_limit : length;

  Eigen::VectorXd state = initial_state;
  Eigen::VectorXd input = Eigen::VectorXd::Zero(input_index::kCount);
  Eigen::VectorXd next_input = input;  // a controller that throws leaves `input` as it was
  Eigen::VectorXd row_state(state.size());
  HeldInputSystem system(dynamics, input, deflection_limit);
  const std::unique_ptr<ErrorControlledIntegrator> integrator =
      make_error_controlled_integrator(options.time, system, 0.0, state);
  summary.max_abs_tip_deflection = std::abs(dynamics.deflection(state, length));

  // Rows at j · interval for j < num_intervals, and at `end`; samples likewise at k · period.
  const double slack = 1e-9 * std::min(interval, period > 0.0 ? period : interval);  // [s]
  const auto count = [&](double spacing) {
    return std::max(1L, static_cast<long>(std::ceil(end / spacing - 1e-9)));
  };
  const long num_intervals = count(interval);
  const long num_samples = period > 0.0 ? count(period) : 1;
  const auto row_time = [&](long j) { return j >= num_intervals ? end : j * interval; };
  const auto sample_time = [&](long k) { return k >= num_samples ? end : k * period; };
  long next_row = 0;
  double last_row_time = -std::numeric_limits<double>::infinity();
  const auto record = [&](double t, const Eigen::VectorXd& x) {
    recorder.record(t, x, input);
    last_row_time = t;
    if (options.progress) options.progress(t);
  };
  const auto record_stop = [&](double t, const Eigen::VectorXd& x) {
    if (last_row_time < t - slack) record(t, x);
  };
  // The rows up to `until` (inclusive) that fall on the current state.
  const auto record_rows_at = [&](double until, const Eigen::VectorXd& x) {
    for (; next_row <= num_intervals && row_time(next_row) <= until + slack; ++next_row)
      record(row_time(next_row), x);
  };

  const long observer_interval = std::max(1L, options.observer_interval_steps);
  long observer_countdown = options.observer ? observer_interval : -1;
  double time = 0.0;  // [s]
  bool stopped = false;
  for (long k = 0; k < num_samples && !stopped; ++k) {
    const double sample = sample_time(k), next_sample = sample_time(k + 1);
    try {
      controller.update(sample, state, next_input);
    } catch (const RunError& error) {
      summary.status = SimulationStatus::controller_failed;
      summary.message = "at t = " + format_seconds(sample) + ": " + error.what();
      record_stop(sample, state);
      break;
    }
    input = next_input;
    ++summary.controller_updates;
    if (k > 0) integrator->restart(sample, state);  // the held input jumped
    record_rows_at(sample, state);                  // after the update, as the rk4 loop does
    while (time < next_sample - slack) {
      if (options.stop_requested != nullptr && options.stop_requested->load()) {
        summary.status = SimulationStatus::interrupted;
        summary.message = "interrupted at t = " + format_seconds(time);
        record_stop(time, state);
        stopped = true;
        break;
      }
      StepOutcome outcome;
      try {
        outcome = integrator->step(next_sample);
      } catch (const RunError& error) {
        throw RunError("at t = " + format_seconds(time) + " (in a step from it): " + error.what());
      }
      // Rows inside the step from the dense output; one at the sample instant waits for the
      // controller's update there.
      for (; next_row < num_intervals && row_time(next_row) <= outcome.time + slack &&
             row_time(next_row) < next_sample - slack;
           ++next_row) {
        integrator->interpolate(row_time(next_row), row_state);
        record(row_time(next_row), row_state);
      }
      time = outcome.time;
      state = integrator->state();
      const double tip = std::abs(dynamics.deflection(state, length));
      summary.max_abs_tip_deflection = std::max(summary.max_abs_tip_deflection, tip);
      if (outcome.root_found) {
        summary.status = SimulationStatus::deflection_limit;
        summary.message = "the tip deflection |v(L)| = " + format_number(tip) +
                          " m reached the limit of " + format_number(deflection_limit) +
                          " m at t = " + format_seconds(time);
        record_stop(time, state);
        stopped = true;
        break;
      }
      if (--observer_countdown == 0) {
        observer_countdown = observer_interval;
        options.observer(
            {time, end, integrator->statistics().steps, 0, summary.controller_updates});
      }
    }
  }
  if (!stopped && summary.status == SimulationStatus::ok) record_rows_at(end, state);
  summary.integrator = integrator->statistics();
  summary.steps_taken = summary.integrator.steps;
  summary.end_time = time;
  summary.final_state = state;
  summary.final_input = input;
  summary.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace rotorbeam
