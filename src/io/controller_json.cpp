#include "rotorbeam/io/controller_json.hpp"

namespace rotorbeam {

namespace {

nlohmann::json schedule_json(const ScheduleStatistics& s) {
  return {{"speeds", s.speeds},
          {"design_seconds", s.design_seconds},
          {"gain_seconds", s.gain_seconds},
          {"updates", s.updates},
          {"clamped_updates", s.clamped_updates},
          {"lowest_speed", s.lowest_speed},
          {"highest_speed", s.highest_speed}};
}

nlohmann::json finite_horizon_json(const FiniteHorizonStatistics& s) {
  return {{"kind", s.receding ? "receding" : "fixed-time"},
          {"horizon", s.horizon},
          {"final_time", s.final_time},
          {"q_final_scale", s.q_final_scale},
          {"rde_solves", s.rde_solves},
          {"rde_fallbacks", s.rde_fallbacks},
          {"after_final_time", s.after_final_time},
          {"rde_seconds", s.rde_seconds},
          {"worst_error_estimate", s.worst_error_estimate}};
}

}  // namespace

nlohmann::json to_json(const ControllerStatistics& statistics) {
  if (!statistics.sdre) return nlohmann::json::object();
  const SdreStatistics& s = *statistics.sdre;
  nlohmann::json j = {{"model", to_string(s.model)},
                      {"model_beam_coordinates", s.model_beam_coordinates},
                      {"controller_states", s.controller_states},
                      {"inputs", to_string(s.inputs)},
                      {"riccati_solves", s.riccati_solves},
                      {"direct_solves", s.direct_solves},
                      {"newton_updates", s.newton_updates},
                      {"chord_updates", s.chord_updates},
                      {"extrapolated_solutions", s.extrapolated_solutions},
                      {"reused_solutions", s.reused_solutions},
                      {"lyapunov_certificates", s.lyapunov_certificates},
                      {"lyapunov_solves", s.lyapunov_solves},
                      {"newton_fallbacks", s.newton_fallbacks},
                      {"worst_relative_residual", s.worst_relative_residual},
                      {"solver_seconds", s.solver_seconds},
                      {"mean_direct_seconds", s.mean_direct_seconds},
                      {"mean_warm_seconds", s.mean_warm_seconds},
                      {"max_abs_torque", s.max_abs_torque},
                      {"max_abs_force", s.max_abs_force},
                      {"saturated_updates", s.saturated_updates}};
  if (statistics.schedule) j["schedule"] = schedule_json(*statistics.schedule);
  if (statistics.finite_horizon)
    j["finite_horizon"] = finite_horizon_json(*statistics.finite_horizon);
  return j;
}

}  // namespace rotorbeam
