#include "rotorbeam/control/controller_factory.hpp"

#include "rotorbeam/control/finite_horizon_controller.hpp"
#include "rotorbeam/control/pd_controller.hpp"
#include "rotorbeam/control/scheduled_lqr_controller.hpp"

namespace rotorbeam {

std::unique_ptr<Controller> make_controller(const ControlOptions& control,
                                            const Parameters& parameters,
                                            const DiscretizationOptions& plant_discretization,
                                            const InitialConditions& initial, const Dynamics& plant,
                                            RiccatiExportSink export_sink) {
  if (control.mode == ControlMode::open_loop) {
    return std::make_unique<ConstantInput>(control.force, control.torque);
  }
  if (control.mode == ControlMode::pd)
    return std::make_unique<PdController>(control, initial.angle);
  DiscretizationOptions model_options = plant_discretization;
  if (control.model.method) model_options.method = *control.model.method;
  if (control.model.nodes != 0) model_options.nodes = control.model.nodes;
  if (control.model.modes != 0) model_options.modes = control.model.modes;
  // The plant's FD load grid (D35a) has no meaning on an assumed-modes controller model.
  if (model_options.method == DiscretizationMethod::assumed_modes)
    model_options.tip_load_points = 0;
  const bool same_as_plant = model_options.method == plant_discretization.method &&
                             model_options.nodes == plant_discretization.nodes &&
                             model_options.modes == plant_discretization.modes;
  std::unique_ptr<Dynamics> model;
  if (!same_as_plant) model = make_discretization(parameters, model_options);
  const Eigen::VectorXd x0 = initial_state(plant, initial);
  if (control.mode == ControlMode::lqr_scheduled) {
    control.validate_reference(initial.angular_velocity);
    return std::make_unique<ScheduledLqrController>(control, plant, std::move(model), x0);
  }
  if (control.mode == ControlMode::finite_horizon) {
    return std::make_unique<FiniteHorizonController>(control, plant, std::move(model), x0,
                                                     std::move(export_sink));
  }
  return std::make_unique<SdreController>(control, plant, std::move(model), x0,
                                          std::move(export_sink));
}

}  // namespace rotorbeam
