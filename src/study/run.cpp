#include "rotorbeam/study/run.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "rotorbeam/control/controller_factory.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/controller_json.hpp"
#include "rotorbeam/io/output_writer.hpp"
#include "rotorbeam/io/riccati_export.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/prescribed_hub.hpp"
#include "rotorbeam/study/build_info.hpp"

namespace rotorbeam {

namespace {

nlohmann::json state_json(const Dynamics& dynamics, const Eigen::VectorXd& state,
                          const Eigen::VectorXd& input) {
  const double length = dynamics.parameters().length;
  return {{"h", state[state_index::kHeight]},
          {"hdot", state[state_index::kClimbRate]},
          {"theta", state[state_index::kAngle]},
          {"thetadot", state[state_index::kAngularVelocity]},
          {"tip_deflection", dynamics.deflection(state, length)},
          {"tip_velocity", dynamics.deflection_rate(state, length)},
          {"force", input[input_index::kForce]},
          {"torque", input[input_index::kTorque]}};
}

}  // namespace

std::unique_ptr<Controller> make_controller(const RunConfig& config, const Dynamics& plant,
                                            const std::filesystem::path& export_directory) {
  return make_controller(config.control, config.parameters, config.discretization, config.initial,
                         plant, riccati_export_files(export_directory));
}

void check_runnable(const RunConfig& config) {
  const std::unique_ptr<HubBeamSystem> plant =
      make_discretization(config.parameters, config.discretization);
  resolve_timing(*plant, config.time);
}

std::vector<std::string> run_output_names(const std::string& prefix) {
  std::vector<std::string> names;
  for (const char* name : {"summary.json", "timeseries.csv", "beam.csv", "riccati_t=*.json"})
    names.push_back(prefix + name);
  return names;
}

RunOutcome run_case(const RunConfig& config, const std::filesystem::path& directory,
                    const RunHooks& hooks) {
  const std::unique_ptr<HubBeamSystem> system =
      make_discretization(config.parameters, config.discretization);
  // A prescribed hub (docs/model.md (D90)) is the same system driven at the profile's speed.
  std::optional<PrescribedHub> driven;
  if (config.hub.profile) driven.emplace(*system, *config.hub.profile);
  const Dynamics* plant = driven ? static_cast<const Dynamics*>(&*driven) : system.get();
  try {
    const std::unique_ptr<Controller> controller = make_controller(config, *plant, directory);
    {
      // Validate the step before any file is created.
      resolve_timing(*plant, config.time);
      check_sampled_control(config.time, *controller);
    }
    std::optional<CsvRecorder> files;
    NullRecorder no_files;
    if (hooks.series_files) files.emplace(directory, *plant);
    RunOutcome outcome = run_case(config, *plant, *controller,
                                  files ? static_cast<Recorder&>(*files) : no_files, hooks);
    write_text_atomically(
        directory / "summary.json",
        outcome.summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n",
        hooks.sync_summary);
    return outcome;
  } catch (const RunError& error) {
    // A failure that the time loop does not turn into a status (a controller that cannot be
    // built, a trim, an air load that throws inside a step): the summary says so too.
    nlohmann::json summary;
    summary["status"] = "failed";
    summary["message"] = error.what();
    summary["parameters"] = config.to_json();
    summary["warnings"] = config.warnings;
    summary["build"] = to_json(build_info());
    try {
      write_json_atomically(directory / "summary.json", summary);
    } catch (const RunError&) {  // e.g. the disk is full: the first error is the one to report
    }
    throw;
  }
}

namespace {

// summary.json's "hub": the motion, and for a prescribed hub its profile and the final drive
// torque [N·m] (D92).
nlohmann::json hub_motion_json(const RunConfig& config, const Dynamics& plant,
                               const SimulationSummary& sim) {
  nlohmann::json hub = {{"motion", to_string(config.hub.motion)}};
  const auto* driven = dynamic_cast<const PrescribedHub*>(&plant);
  if (driven == nullptr) return hub;
  const SpinProfile& profile = driven->profile();
  if (profile.kind() == SpinProfile::Kind::spin_up) {
    hub["profile"] = "spin-up";
    hub["spin_up_speed"] = profile.spin_up_speed();
    hub["spin_up_time"] = profile.spin_up_time();
  } else {
    hub["profile"] = "table";
    hub["speed_file"] = profile.source();
    hub["rows"] = profile.times().size();
    hub["final_speed"] = profile.spin_up_speed();
  }
  const std::unique_ptr<DynamicsWorkspace> workspace = driven->make_workspace();
  Eigen::VectorXd derivative(driven->num_states());
  hub["final_drive_torque"] =
      driven->drive_torque(sim.end_time, sim.final_state, sim.final_input, derivative, *workspace);
  return hub;
}

}  // namespace

RunOutcome run_case(const RunConfig& config, const Dynamics& plant_dynamics,
                    Controller& controller_object, Recorder& output, const RunHooks& hooks) {
  const Dynamics* plant = &plant_dynamics;
  // A caller's free plant for a prescribed configuration (the Python bindings): driven here.
  std::optional<PrescribedHub> driven;
  if (config.hub.profile && !plant_dynamics.time_dependent()) {
    const auto* system = dynamic_cast<const HubBeamSystem*>(&plant_dynamics);
    if (system == nullptr) {
      throw std::invalid_argument("run_case: hub.motion = \"prescribed\" needs a HubBeamSystem");
    }
    driven.emplace(*system, *config.hub.profile);
    plant = &*driven;
  }
  Controller* controller = &controller_object;
  const Eigen::VectorXd initial = initial_state(*plant, config.initial);
  SimulationOptions options;
  options.time = config.time;
  options.deflection_limit = config.deflection_limit;
  options.stop_requested = hooks.stop_requested;
  options.progress = hooks.progress;
  options.observer = hooks.observer;

  struct Tee final : Recorder {
    Recorder& first;
    Recorder* second;
    Tee(Recorder& a, Recorder* b) : first(a), second(b) {}
    void record(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u) override {
      first.record(t, x, u);
      if (second != nullptr) second->record(t, x, u);
    }
  } recorder(output, hooks.also_record);
  RunOutcome outcome;
  outcome.simulation = simulate(*plant, *controller, initial, options, recorder);
  const SimulationSummary& sim = outcome.simulation;
  const Parameters& p = config.parameters;

  nlohmann::json summary;
  summary["status"] = to_string(sim.status);
  summary["message"] = sim.message;
  summary["parameters"] = config.to_json();
  summary["warnings"] = config.warnings;
  double hover = std::nan("");
  try {
    hover = hover_angular_velocity(*plant);
  } catch (const RunError&) {
  }
  summary["derived"] = {{"EI", p.bending_stiffness()},
                        {"rho_A", p.mass_per_length()},
                        {"beam_mass", p.beam_mass()},
                        {"total_mass", plant->total_mass()},  // hub and N_b blades
                        {"hover_angular_velocity", hover},
                        {"max_stable_step", sim.timing.max_stable_step},
                        {"natural_frequencies_rad_s", [&] {
                           const Eigen::VectorXd omegas = plant->natural_frequencies();
                           std::vector<double> first(
                               omegas.data(),
                               omegas.data() + std::min<Eigen::Index>(5, omegas.size()));
                           return first;
                         }()}};
  summary["timing"] = {
      {"step", sim.timing.step},
      {"output_interval", sim.timing.output_interval},
      {"num_steps", sim.timing.num_steps},
      {"steps_taken", sim.steps_taken},
      {"end_time", sim.end_time},
      {"wall_time", sim.wall_time},
      {"real_time_factor", sim.wall_time > 0 ? sim.end_time / sim.wall_time : 0.0}};
  summary["integrator"] = {{"name", to_string(config.time.integrator)},
                           {"steps", sim.integrator.steps},
                           {"rejected_steps", sim.integrator.rejected_steps},
                           {"rhs_evaluations", sim.integrator.rhs_evaluations},
                           {"jacobian_evaluations", sim.integrator.jacobian_evaluations},
                           {"rtol", config.time.rtol},
                           {"atol", config.time.atol}};
  summary["steps"] = sim.steps_taken;
  summary["wall_time"] = sim.wall_time;
  summary["initial_state"] =
      state_json(*plant, initial, Eigen::VectorXd::Zero(input_index::kCount));
  summary["final_state"] = state_json(*plant, sim.final_state, sim.final_input);
  summary["hub"] = hub_motion_json(config, *plant, sim);
  summary["max_tip_deflection"] = sim.max_abs_tip_deflection;
  summary["max_tip_deflection_over_length"] = sim.max_abs_tip_deflection / p.length;
  summary["controller"] = to_json(controller->statistics());
  summary["controller"]["name"] = controller->name();
  summary["controller"]["updates"] = sim.controller_updates;
  summary["build"] = to_json(build_info());
  outcome.summary = std::move(summary);
  return outcome;
}

}  // namespace rotorbeam
