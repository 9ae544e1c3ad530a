// An SDRE spin-up of the paper's blade to 80 rad/s on one assumed mode, built against the
// installed rotorbeam package (find_package(rotorbeam)): model, controller, time loop.
// The paper's model is the preset "paper" (no centrifugal stiffening, the flat plate, SDRE to
// ω_d = 80 rad/s); a default-constructed RunConfig would be the physical rotor instead.
#include <cstdio>

#include "rotorbeam/config/config_template.hpp"
#include "rotorbeam/control/controller_factory.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/simulation/simulation.hpp"

int main() {
  using namespace rotorbeam;
  const RunConfig paper = paper_preset();
  const Parameters& blade = paper.parameters;                   // the paper's steel strip, α = 5°
  DiscretizationOptions discretization = paper.discretization;  // the flat plate
  discretization.method = DiscretizationMethod::assumed_modes;
  discretization.modes = 1;
  const auto plant = make_discretization(blade, discretization);

  const ControlOptions& control = paper.control;  // SDRE, ω_d = 80 rad/s
  const InitialConditions& initial = paper.initial;
  const auto controller = make_controller(control, blade, discretization, initial, *plant);

  SimulationOptions options;
  options.time.end = 2.0;  // [s]
  NullRecorder recorder;
  const SimulationSummary result =
      simulate(*plant, *controller, initial_state(*plant, initial), options, recorder);

  const double speed = result.final_state[state_index::kAngularVelocity];
  std::printf("status %s after %ld steps: theta_dot = %.4f rad/s (reference 80), h = %.3f m\n",
              to_string(result.status), result.steps_taken, speed,
              result.final_state[state_index::kHeight]);
  return result.ok() && speed > 79.0 && speed < 81.0 ? 0 : 1;
}
