#include "rotorbeam/control/scheduled_lqr_controller.hpp"

#include <algorithm>
#include <chrono>

#include "common/format.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

ScheduledLqrController::ScheduledLqrController(
    const ControlOptions& options, const Dynamics& plant, std::unique_ptr<Dynamics> model,
    const Eigen::Ref<const Eigen::VectorXd>& initial_state)
    : design_(options, plant, std::move(model), initial_state), speeds_(options.schedule_speeds) {
  if (speeds_.empty()) {
    throw InputError("control.schedule_speeds: the gain-scheduled LQR needs at least one speed");
  }
  const auto start = std::chrono::steady_clock::now();
  // (D95): one CARE per grid speed, at its hover trim, with the SDRE's direct solver.
  for (const double speed : speeds_) {
    SdreDesign d;
    try {
      d = design_.design_at_trim(speed);
    } catch (const RunError& error) {  // no trim there (e.g. past the static stability limit)
      design_failure_ = "control.schedule_speeds: at " + format_number(speed) +
                        " rad/s: " + error.what() + "; leave that speed out";
      return;
    }
    const CareResult care = solve_care(d.A, d.B, d.R, d.Q, design_.care_options());
    if (!care.ok()) {
      // Reported by the first update, as the SDRE reports its own: the run then fails with
      // its files and summary (e.g. at 0 rad/s, where no air damps the beam).
      design_failure_ = "control.schedule_speeds: at " + format_number(speed) +
                        " rad/s the trim's Riccati equation has no stabilizing solution (" +
                        to_string(care.status) + ": " + care.message +
                        "); leave that speed out, or start the reference above it";
      return;
    }
    gains_.push_back(care.K);
    designs_.push_back(std::move(d));
  }
  statistics_.speeds = speeds_;
  statistics_.design_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  statistics_.lowest_speed = statistics_.highest_speed =
      initial_state[state_index::kAngularVelocity];
  gain_ = gains_.front();
}

Eigen::MatrixXd ScheduledLqrController::gain_at(double speed) const {
  if (!design_failure_.empty()) throw RunError(design_failure_);
  // (D96): linear in Ω between the grid speeds around it, the nearest end outside the grid.
  if (speed <= speeds_.front()) return gains_.front();
  if (speed >= speeds_.back()) return gains_.back();
  const auto upper = std::upper_bound(speeds_.begin(), speeds_.end(), speed);
  const std::size_t k = static_cast<std::size_t>(upper - speeds_.begin());
  const double weight = (speed - speeds_[k - 1]) / (speeds_[k] - speeds_[k - 1]);
  return (1.0 - weight) * gains_[k - 1] + weight * gains_[k];
}

void ScheduledLqrController::update(double time, const Eigen::Ref<const Eigen::VectorXd>& state,
                                    Eigen::Ref<Eigen::VectorXd> input) {
  if (!design_failure_.empty()) throw RunError(design_failure_);
  design_.error_state(time, state, z_, feedforward_);
  const double speed = state[state_index::kAngularVelocity];
  const auto start = std::chrono::steady_clock::now();
  gain_ = gain_at(speed);
  statistics_.gain_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++statistics_.updates;
  if (speed < speeds_.front() || speed > speeds_.back()) ++statistics_.clamped_updates;
  statistics_.lowest_speed = std::min(statistics_.lowest_speed, speed);
  statistics_.highest_speed = std::max(statistics_.highest_speed, speed);
  design_.apply_feedback(feedforward_, gain_, z_, input);
  if (!checked_) {
    checked_ = true;
    if (design_.update_period() > 0.0) {
      // (D54) at the grid speed nearest to the first measured speed.
      std::size_t nearest = 0;
      for (std::size_t k = 1; k < speeds_.size(); ++k) {
        if (std::abs(speeds_[k] - speed) < std::abs(speeds_[nearest] - speed)) nearest = k;
      }
      design_.check_sampled_loop(designs_[nearest].A, designs_[nearest].B, gains_[nearest]);
    }
  }
}

ControllerStatistics ScheduledLqrController::statistics() const {
  ControllerStatistics s = design_.statistics();
  s.schedule = statistics_;
  return s;
}

}  // namespace rotorbeam
