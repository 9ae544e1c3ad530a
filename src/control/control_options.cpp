#include "rotorbeam/control/control_options.hpp"

#include <algorithm>
#include <cmath>

#include "common/checks.hpp"
#include "common/format.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/assumed_modes_beam.hpp"
#include "rotorbeam/model/finite_difference_beam.hpp"

namespace rotorbeam {

void ControlOptions::validate() const {
  for (const auto& [key, value] : {std::pair{"control.q_angle", q_angle},
                                   {"control.q_speed", q_speed},
                                   {"control.q_deflection", q_deflection},
                                   {"control.q_deflection_rate", q_deflection_rate},
                                   {"control.q_height", q_height},
                                   {"control.q_climb_rate", q_climb_rate}}) {
    require_at_least(key, value, 0.0, true, "a state weight must be zero or positive");
  }
  for (const auto& [key, value] :
       {std::pair{"control.r_torque", r_torque}, {"control.r_force", r_force}}) {
    require_at_least(key, value, 0.0, false, "an input weight must be positive");
  }
  require_finite("control.omega_ref", omega_ref, "rad/s");
  require_at_least("control.pd_kp", pd_kp, 0.0, true, "must be zero or positive [N·m/rad]");
  require_at_least("control.pd_kd", pd_kd, 0.0, true, "must be zero or positive [N·m·s/rad]");
  require_at_least("control.ramp_time", ramp_time, 0.0, true, "must be zero or positive [s]");
  require_at_least("control.rate_hz", rate_hz, 0.0, true,
                   "must be positive [Hz] (or 0 to update at every step)");
  require_at_least("control.torque_limit", torque_limit, 0.0, true,
                   "must be positive [N·m] (or 0 for no limit)");
  require_finite("control.torque", torque, "N·m");
  require_finite("control.force", force, "N");
  constexpr int kMinNodes = FiniteDifferenceBeam::kMinNodes,
                kMaxNodes = FiniteDifferenceBeam::kMaxNodes;
  if (model.nodes != 0 && (model.nodes < kMinNodes || model.nodes > kMaxNodes)) {
    throw InputError("control.model.nodes = " + std::to_string(model.nodes) + ": must be between " +
                     std::to_string(kMinNodes) + " and " + std::to_string(kMaxNodes) +
                     " (or 0 for the plant's)");
  }
  if (model.modes < 0 || model.modes > AssumedModesBeam::kMaxModes) {
    throw InputError("control.model.modes = " + std::to_string(model.modes) +
                     ": must be between 1 and " + std::to_string(AssumedModesBeam::kMaxModes) +
                     " (or 0 for the plant's)");
  }
  require_at_least("control.horizon", horizon, 0.0, true,
                   "must be positive [s] (or 0 for no receding horizon)");
  require_at_least("control.final_time", final_time, 0.0, true,
                   "must be positive [s] (or 0 for no fixed-time manoeuvre)");
  require_at_least("control.q_final_scale", q_final_scale, 0.0, true,
                   "must be zero or positive (Q_f = q_final_scale · Q)");
  if (mode == ControlMode::finite_horizon) {
    if (horizon == 0.0 && final_time == 0.0) {
      throw InputError(
          "control.mode = \"finite-horizon\" needs a horizon: control.horizon > 0 [s] "
          "(receding) or control.final_time > 0 [s] (a manoeuvre that ends at that time)");
    }
    if (horizon > 0.0 && final_time > 0.0) {
      throw InputError("control.horizon = " + format_number(horizon) +
                       " and control.final_time = " + format_number(final_time) +
                       ": give one of them (receding horizon or fixed final time), not both");
    }
  }
  require_finite("control.climb_rate_ref", climb_rate_ref, "m/s");
  require_at_least("control.climb_start", climb_start, 0.0, true, "must be zero or positive [s]");
  require_at_least("control.climb_end", climb_end, 0.0, true,
                   "must be positive [s] (or 0: the climb does not end)");
  if (climb_end > 0.0 && !(climb_end > climb_start)) {
    throw InputError("control.climb_end = " + format_number(climb_end) +
                     " s: must be after control.climb_start = " + format_number(climb_start) +
                     " s (or 0: the climb does not end)");
  }
  if (climb_rate_ref != 0.0 && inputs == ControlInputs::torque && mode != ControlMode::open_loop &&
      mode != ControlMode::pd) {
    throw InputError("control.climb_rate_ref = " + format_number(climb_rate_ref) +
                     " m/s with control.inputs = \"torque\": the torque alone cannot control "
                     "the climb rate (ḣ is measured, not controlled); use control.inputs = "
                     "\"force+torque\"");
  }
  for (std::size_t k = 0; k < schedule_speeds.size(); ++k) {
    require_finite("control.schedule_speeds", schedule_speeds[k], "rad/s");
    if (k > 0 && !(schedule_speeds[k] > schedule_speeds[k - 1])) {
      throw InputError("control.schedule_speeds: " + format_number(schedule_speeds[k]) +
                       " rad/s after " + format_number(schedule_speeds[k - 1]) +
                       " rad/s; the speeds must increase");
    }
  }
  if (mode == ControlMode::lqr_scheduled && schedule_speeds.empty()) {
    throw InputError(
        "control.mode = \"lqr-scheduled\" needs control.schedule_speeds, the spin rates "
        "[rad/s] at whose trims the gains are designed, e.g. [0, 20, 40, 60, 80]");
  }
  for (double t : export_riccati_at) {
    require_at_least("control.export_riccati_at", t, 0.0, true,
                     "times must be zero or positive [s]");
  }
}

double ControlOptions::climb_rate_reference(double time) const {
  if (climb_rate_ref == 0.0 || time < climb_start) return 0.0;
  return climb_end > 0.0 && time >= climb_end ? 0.0 : climb_rate_ref;
}

double ControlOptions::height_reference_offset(double time) const {
  if (climb_rate_ref == 0.0 || time <= climb_start) return 0.0;
  const double until = climb_end > 0.0 ? std::min(time, climb_end) : time;
  return climb_rate_ref * (until - climb_start);
}

void ControlOptions::validate_reference(double initial_speed) const {
  if (mode != ControlMode::lqr_scheduled || schedule_speeds.empty()) return;
  // The reference runs from θ̇(0) to ω_d along the ramp, or is ω_d alone for a step.
  const double low = ramp_time > 0.0 ? std::min(initial_speed, omega_ref) : omega_ref;
  const double high = ramp_time > 0.0 ? std::max(initial_speed, omega_ref) : omega_ref;
  const double first = schedule_speeds.front(), last = schedule_speeds.back();
  const double tolerance = 1e-12 * std::max(1.0, std::abs(last));
  double outside = 0.0;
  if (low < first - tolerance) {
    outside = low;
  } else if (high > last + tolerance) {
    outside = high;
  } else {
    return;
  }
  {
    const std::string from =
        outside == omega_ref ? "control.omega_ref" : "initial.angular_velocity (the ramp's start)";
    throw InputError("control.schedule_speeds = [" + format_number(first) + " … " +
                     format_number(last) + "] rad/s does not cover the reference speed " +
                     format_number(outside) + " rad/s of " + from +
                     "; add it to the grid (the gains are not extrapolated)");
  }
}

}  // namespace rotorbeam
