#pragma once
// The time loop (docs/model.md §9): fixed-step integration, the controller sampled at its rate
// and held in between, output at a fixed interval, and a stop with a reason at the first
// sign of numerical trouble.

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <string>

#include "rotorbeam/control/controller.hpp"
#include "rotorbeam/model/dynamics.hpp"
#include "rotorbeam/simulation/rk4.hpp"

namespace rotorbeam {

struct TimeOptions {
  /// Most steps a run may take (end / step): past it the input is surely a typo, and the
  /// count would overflow std::lround.
  static constexpr double kMaxSteps = 1e10;

  double end = 1.0;              ///< simulated duration [s]
  double step = 0.0;             ///< integration step [s]; 0 = automatic (see resolve_timing)
  double output_interval = 0.0;  ///< time between output rows [s]; 0 = 1 ms (or the step if longer)
  IntegratorKind integrator = IntegratorKind::rk4;
  /// Relative and absolute local error tolerances of the adaptive and implicit integrators
  /// (unused by rk4). atol is one number for every state component, in its own unit
  /// (m, m/s, rad, rad/s, beam coordinates) [-].
  double rtol = 1e-6;
  double atol = 1e-9;
  /// InputError naming the key: each value in its range, end / step ≤ kMaxSteps for a given
  /// step, output_interval ≤ end, tolerances in (0, 1), no time.step with an integrator that
  /// chooses its own.
  void validate() const;
  /// Whether the integrator chooses its own steps (adaptive, implicit).
  bool error_controlled() const { return integrator != IntegratorKind::rk4; }
};

/// The step and output interval actually used. For the error-controlled integrators step and
/// num_steps are 0 (they choose their own steps) and steps_per_output is unused.
struct ResolvedTiming {
  double step = 0.0;  ///< [s], divides `end` exactly
  long num_steps = 0;
  long steps_per_output = 1;
  double output_interval = 0.0;  ///< [s], a whole number of steps
  double max_stable_step = 0.0;  ///< the RK4 bound Δt_max of docs/model.md (D46) [s]
};

/// Default step: min(½ · stability bound, 1 ms), shortened to a whole fraction of the output
/// interval (so output rows fall on its multiples), and so that it divides `end`.
/// A requested step past the stability bound, an output interval shorter than the step, or
/// more than TimeOptions::kMaxSteps steps (e.g. the automatic step of a very stiff beam) is an
/// InputError whose message gives the bound or the count. `integrator` integrates `dynamics`
/// (std::invalid_argument otherwise).
ResolvedTiming resolve_timing(const Dynamics& dynamics, const Integrator& integrator,
                              const TimeOptions& options);
/// The same for any time.integrator: for rk4 as above; for the error-controlled ones the
/// output interval (0 = 1 ms, at most `end`) and the RK4 bound for the summary.
ResolvedTiming resolve_timing(const Dynamics& dynamics, const TimeOptions& options);

/// InputError naming control.rate_hz: an error-controlled integrator in closed loop needs a
/// sampled controller (update_period() > 0), held between samples (docs/integrators.md).
void check_sampled_control(const TimeOptions& options, const Controller& controller);

/// Receives the output rows. Implementations flush what they write, so a run that stops
/// keeps every row written before.
class Recorder {
 public:
  virtual ~Recorder() = default;
  virtual void record(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                      const Eigen::Ref<const Eigen::VectorXd>& input) = 0;
};

/// What a progress display sees of a running loop (SimulationOptions::observer).
struct SimulationProgress {
  double time = 0.0;            ///< simulated time reached [s]
  double end = 0.0;             ///< time.end [s]
  long steps = 0;               ///< steps taken
  long num_steps = 0;           ///< steps to the end
  long controller_updates = 0;  ///< controller updates so far (SDRE: Riccati updates)
};

struct SimulationOptions {
  TimeOptions time;
  double deflection_limit = 0.0;  ///< |v(L)| that stops the run [m]; 0 = the beam length
  /// Set (e.g. from a SIGTERM handler) to stop the loop cleanly with status interrupted.
  const std::atomic<bool>* stop_requested = nullptr;
  /// Called with the simulated time at every output row (progress display); may be empty.
  std::function<void(double)> progress;
  /// Called every `observer_interval_steps` steps (a counter, nothing else, per step): a
  /// progress display reads its clock there and writes at most a few times a second.
  std::function<void(const SimulationProgress&)> observer;
  long observer_interval_steps = 64;
};

/// How a run ended (summary.json "status").
enum class SimulationStatus { ok, diverged, deflection_limit, controller_failed, interrupted };

/// "ok", "diverged", "deflection-limit", "controller-failed" or "interrupted".
constexpr const char* to_string(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::ok:
      return "ok";
    case SimulationStatus::diverged:
      return "diverged";
    case SimulationStatus::deflection_limit:
      return "deflection-limit";
    case SimulationStatus::controller_failed:
      return "controller-failed";
    case SimulationStatus::interrupted:
      return "interrupted";
  }
  return "?";
}

/// Counters of the time integrator (summary.json "integrator").
struct IntegratorStatistics {
  long steps = 0;                 ///< steps taken
  long rejected_steps = 0;        ///< error-test failures (0 for rk4)
  long rhs_evaluations = 0;       ///< evaluations of ẋ = f(x, u)
  long jacobian_evaluations = 0;  ///< evaluations of ∂f/∂x (implicit only)
};

struct SimulationSummary {
  SimulationStatus status = SimulationStatus::ok;
  std::string message;  ///< what went wrong, with the time; empty if ok
  ResolvedTiming timing;
  double end_time = 0.0;  ///< time reached [s]
  long steps_taken = 0;
  long controller_updates = 0;
  IntegratorStatistics integrator;
  double wall_time = 0.0;               ///< [s]
  double max_abs_tip_deflection = 0.0;  ///< max |v(L, t)| over the steps [m]
  Eigen::VectorXd final_state;
  Eigen::VectorXd final_input;
  bool ok() const { return status == SimulationStatus::ok; }
};

SimulationSummary simulate(const Dynamics& dynamics, Controller& controller,
                           const Eigen::Ref<const Eigen::VectorXd>& initial_state,
                           const SimulationOptions& options, Recorder& recorder);

/// A recorder that keeps nothing (benchmarks, tests).
class NullRecorder final : public Recorder {
 public:
  void record(double, const Eigen::Ref<const Eigen::VectorXd>&,
              const Eigen::Ref<const Eigen::VectorXd>&) override {}
};

}  // namespace rotorbeam
