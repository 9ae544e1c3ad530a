#include "rotorbeam/control/control_options.hpp"

#include "common/checks.hpp"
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
  for (double t : export_riccati_at) {
    require_at_least("control.export_riccati_at", t, 0.0, true,
                     "times must be zero or positive [s]");
  }
}

}  // namespace rotorbeam
