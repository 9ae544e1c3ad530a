#include "rotorbeam/simulation/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "common/format.hpp"
#include "error_controlled_integrator.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

namespace {
// Which parts of a state are not finite, e.g. "non-finite: beam deflection, beam deflection rate".
std::string non_finite_quantities(const Eigen::VectorXd& state) {
  std::string names;
  const auto add_if = [&](bool non_finite, const char* name) {
    if (non_finite) names += (names.empty() ? "non-finite: " : ", ") + std::string(name);
  };
  add_if(!std::isfinite(state[state_index::kHeight]), "h");
  add_if(!std::isfinite(state[state_index::kClimbRate]), "hdot");
  add_if(!std::isfinite(state[state_index::kAngle]), "theta");
  add_if(!std::isfinite(state[state_index::kAngularVelocity]), "thetadot");
  bool deflection = false, deflection_rate = false;
  for (Eigen::Index k = state_index::kFirstBeam; k < state.size(); ++k) {
    const bool bad = !std::isfinite(state[k]);
    ((k - state_index::kFirstBeam) % 2 == 0 ? deflection : deflection_rate) |= bad;
  }
  add_if(deflection, "beam deflection");
  add_if(deflection_rate, "beam deflection rate");
  return names;
}
}  // namespace

void TimeOptions::validate() const {
  if (!std::isfinite(end) || end <= 0.0) {
    throw InputError("time.end = " + format_number(end) + ": must be a positive duration [s]");
  }
  if (!std::isfinite(step) || step < 0.0) {
    throw InputError("time.step = " + format_number(step) +
                     ": must be positive [s] (or 0 for the automatic step)");
  }
  if (!std::isfinite(output_interval) || output_interval < 0.0) {
    throw InputError("time.output_interval = " + format_number(output_interval) +
                     ": must be positive [s] (or 0 for the default of 1 ms)");
  }
  if (step > 0.0 && !(end / step <= kMaxSteps)) {
    throw InputError("time.end / time.step = " + format_seconds(end) + " / " +
                     format_seconds(step) + " = " + format_number(end / step) +
                     " steps: more than the " + format_number(kMaxSteps) +
                     " a run may take; use a longer step (0 = automatic) or a shorter time.end");
  }
  if (error_controlled()) {
    for (const auto& [key, value] : {std::pair{"time.rtol", rtol}, std::pair{"time.atol", atol}}) {
      if (!(value > 0.0 && value < 1.0)) {
        throw InputError(std::string(key) + " = " + format_number(value) +
                         ": must be a tolerance in (0, 1), e.g. 1e-6 [-]");
      }
    }
    if (step != 0.0) {
      throw InputError("time.step = " + format_seconds(step) + ": time.integrator = \"" +
                       to_string(integrator) +
                       "\" chooses its own steps from time.rtol and time.atol; remove time.step "
                       "(or use time.integrator = \"rk4\")");
    }
  }
  if (output_interval > end) {
    throw InputError("time.output_interval = " + format_seconds(output_interval) +
                     " is longer than time.end = " + format_seconds(end) +
                     "; use at most time.end (or 0 for the default of 1 ms)");
  }
}

ResolvedTiming resolve_timing(const Dynamics& dynamics, const Integrator& integrator,
                              const TimeOptions& options) {
  options.validate();
  if (&integrator.dynamics() != &dynamics) {
    throw std::invalid_argument(
        "resolve_timing: the integrator integrates another Dynamics object");
  }
  ResolvedTiming timing;
  // docs/model.md (D44): Δt ω_max < 2√2 for RK4.
  timing.max_stable_step = integrator.max_stable_step();
  const double requested_interval = options.output_interval == 0.0 ? 1e-3 : options.output_interval;
  double step = options.step;
  if (step == 0.0) {
    // Automatic: below half the bound and 1 ms, and a whole fraction of the output interval
    // so that output rows fall on its multiples.
    const double target = std::min(0.5 * timing.max_stable_step, 1e-3);
    step = requested_interval / std::ceil(requested_interval / target * (1.0 - 1e-12));
  } else if (step >= timing.max_stable_step) {
    throw InputError(
        "time.step = " + format_seconds(step) + " is past the " + integrator.name() +
        " stability bound " + format_seconds(timing.max_stable_step) + " of this " +
        to_string(dynamics.method()) + " beam (Δt·ω_max < 2√2); use a step below it, e.g. " +
        format_seconds(0.5 * timing.max_stable_step) + ", or 0 for the automatic step");
  }
  // A whole number of steps to the end: keep the step if it divides `end`, else shorten it.
  // The count is checked first: past kMaxSteps (or NaN) it would also overflow std::lround.
  const double steps_to_end = options.end / step;
  if (!(steps_to_end <= TimeOptions::kMaxSteps)) {
    throw InputError(
        "time.end = " + format_seconds(options.end) + " needs " + format_number(steps_to_end) +
        " steps of the automatic step " + format_seconds(step) + " (at most half the " +
        integrator.name() + " stability bound of this " + to_string(dynamics.method()) +
        " beam): more than the " + format_number(TimeOptions::kMaxSteps) +
        " a run may take; use a shorter time.end, or check the [beam] values and their units");
  }
  timing.num_steps = std::abs(steps_to_end - std::round(steps_to_end)) < 1e-6
                         ? std::max(1L, std::lround(steps_to_end))
                         : static_cast<long>(std::ceil(steps_to_end));
  timing.step = options.end / timing.num_steps;
  const double interval = options.output_interval == 0.0 ? std::max(requested_interval, timing.step)
                                                         : options.output_interval;
  if (interval < timing.step * (1.0 - 1e-9)) {
    throw InputError("time.output_interval = " + format_seconds(interval) +
                     " is shorter than the step " + format_seconds(timing.step) +
                     "; use an interval of at least one step");
  }
  // Rows at 0 and at the end always: an interval past `end` (the 1 ms default) means no other.
  timing.steps_per_output = std::max(
      1L, std::lround(std::min(interval / timing.step, static_cast<double>(timing.num_steps))));
  timing.output_interval = timing.steps_per_output * timing.step;
  return timing;
}

ResolvedTiming resolve_timing(const Dynamics& dynamics, const TimeOptions& options) {
  if (!options.error_controlled()) {
    const std::unique_ptr<Integrator> integrator = make_integrator(options.integrator, dynamics);
    return resolve_timing(dynamics, *integrator, options);
  }
  options.validate();
  ResolvedTiming timing;
  timing.max_stable_step = RungeKutta4(dynamics).max_stable_step();  // for the summary
  const double interval = options.output_interval == 0.0 ? 1e-3 : options.output_interval;
  timing.output_interval = std::min(interval, options.end);
  return timing;
}

void check_sampled_control(const TimeOptions& options, const Controller& controller) {
  if (options.error_controlled() && controller.update_period() == 0.0 &&
      controller.name() != to_string(ControlMode::open_loop)) {
    throw InputError(std::string("control.rate_hz = 0: time.integrator = \"") +
                     to_string(options.integrator) +
                     "\" in closed loop needs a sampled controller, held between samples; "
                     "give control.rate_hz > 0 [Hz] (or use time.integrator = \"rk4\")");
  }
}

SimulationSummary simulate(const Dynamics& dynamics, Controller& controller,
                           const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                           const SimulationOptions& options, Recorder& recorder) {
  if (options.time.error_controlled()) {
    return simulate_error_controlled(dynamics, controller, initial_state, options, recorder);
  }
  const auto wall_start = std::chrono::steady_clock::now();
  // The integrator owns the workspace of the dynamics' evaluations: allocated here, once.
  std::unique_ptr<Integrator> integrator = make_integrator(options.time.integrator, dynamics);
  SimulationSummary summary;
  summary.timing = resolve_timing(dynamics, *integrator, options.time);
  const double step = summary.timing.step;
  const double length = dynamics.parameters().length;
  const double deflection_limit =
      options.deflection_limit > 0.0 ? options.deflection_limit : length;
  const double update_period = controller.update_period();

  Eigen::VectorXd state = initial_state;
  Eigen::VectorXd last_finite_state = initial_state;  // what the summary keeps if a step diverges
  Eigen::VectorXd input = Eigen::VectorXd::Zero(input_index::kCount);
  Eigen::VectorXd next_input = input;  // a controller that throws leaves `input` as it was
  double next_update = 0.0;
  summary.max_abs_tip_deflection = std::abs(dynamics.deflection(state, length));

  long last_recorded = -1;  // the step of the last row written
  const auto record = [&](long at_step, const Eigen::VectorXd& x) {
    recorder.record(at_step * step, x, input);
    last_recorded = at_step;
    if (options.progress) options.progress(at_step * step);
  };
  // A run that stops early ends its output with a row at the stop, unless it is there already.
  const auto record_stop = [&](long at_step, const Eigen::VectorXd& x) {
    if (last_recorded < at_step) record(at_step, x);
  };

  // The observer every `observer_interval_steps` steps: a countdown, so a step without it
  // costs one decrement and one branch.
  const long observer_interval = std::max(1L, options.observer_interval_steps);
  long observer_countdown = options.observer ? observer_interval : -1;

  long i = 0;
  for (; i <= summary.timing.num_steps; ++i) {
    const double time = i * step;
    if (i < summary.timing.num_steps &&
        (update_period == 0.0 || time >= next_update - 1e-9 * step)) {
      try {
        controller.update(time, state, next_input);
      } catch (const RunError& error) {
        summary.status = SimulationStatus::controller_failed;
        summary.message = "at t = " + format_seconds(time) + ": " + error.what();
        record_stop(i, state);
        break;
      }
      input = next_input;
      ++summary.controller_updates;
      next_update += update_period;
    }
    if (i % summary.timing.steps_per_output == 0 || i == summary.timing.num_steps) record(i, state);
    if (i == summary.timing.num_steps) break;
    if (options.stop_requested != nullptr && options.stop_requested->load()) {
      summary.status = SimulationStatus::interrupted;
      summary.message = "interrupted at t = " + format_seconds(time);
      record_stop(i, state);
      break;
    }

    last_finite_state = state;
    try {
      integrator->step(time, input, step, state);
    } catch (const RunError& error) {
      // E.g. an effective angle of attack outside a table polar: say when, the model says where.
      throw RunError("at t = " + format_seconds(time) + " (in the step to " +
                     format_seconds((i + 1) * step) + "): " + error.what());
    }

    const double next_time = (i + 1) * step;
    if (!state.allFinite()) {
      summary.status = SimulationStatus::diverged;
      summary.message = "the state became non-finite at t = " + format_seconds(next_time) + " (" +
                        non_finite_quantities(state) +
                        "; the last finite state, at t = " + format_seconds(time) +
                        ", is the last row written); use a smaller time.step, " +
                        "a gentler control (lower gains, control.torque_limit) or check the inputs";
      state = last_finite_state;
      record_stop(i, state);
      break;
    }
    const double tip = std::abs(dynamics.deflection(state, length));
    summary.max_abs_tip_deflection = std::max(summary.max_abs_tip_deflection, tip);
    if (tip > deflection_limit) {
      summary.status = SimulationStatus::deflection_limit;
      summary.message = "the tip deflection |v(L)| = " + format_number(tip) +
                        " m passed the limit of " + format_number(deflection_limit) +
                        " m at t = " + format_seconds(next_time);
      ++i;
      record(i, state);
      break;
    }
    if (--observer_countdown == 0) {
      observer_countdown = observer_interval;
      options.observer({next_time, options.time.end, i + 1, summary.timing.num_steps,
                        summary.controller_updates});
    }
  }
  summary.steps_taken = std::min(i, summary.timing.num_steps);
  summary.end_time = summary.steps_taken * step;
  summary.integrator.steps = summary.steps_taken;
  summary.integrator.rhs_evaluations = 4 * summary.steps_taken;  // four stages a step
  summary.final_state = state;
  summary.final_input = input;
  summary.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace rotorbeam
