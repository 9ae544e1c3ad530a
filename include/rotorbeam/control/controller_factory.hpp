#pragma once
// The controller that [control] asks for. The SDRE controller designs on its own
// discretization of the same physical system ([control.model], default: the plant's).

#include <memory>

#include "rotorbeam/control/control_options.hpp"
#include "rotorbeam/control/controller.hpp"
#include "rotorbeam/control/sdre_controller.hpp"
#include "rotorbeam/model/discretization.hpp"

namespace rotorbeam {

/// Open loop, SDRE, PD (D75), the gain-scheduled LQR (D95) or the finite-horizon controller (D97)
/// for `plant`, a discretization of `parameters` by `plant_discretization`, starting from
/// `initial`. `export_sink` receives exported Riccati problems (SDRE and finite horizon).
std::unique_ptr<Controller> make_controller(const ControlOptions& control,
                                            const Parameters& parameters,
                                            const DiscretizationOptions& plant_discretization,
                                            const InitialConditions& initial, const Dynamics& plant,
                                            RiccatiExportSink export_sink = {});

}  // namespace rotorbeam
