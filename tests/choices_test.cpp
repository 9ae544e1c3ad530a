// The closed choices are enums; their names (to_string) are what configurations, messages,
// summary.json and study.json have always held. And the paper's initial tip deflection is
// written once (default_tip_deflection).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "rotorbeam/aero/aerodynamic_model.hpp"
#include "rotorbeam/aero/polar.hpp"
#include "rotorbeam/control/control_options.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/dynamics.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "rotorbeam/simulation/simulation.hpp"

namespace rotorbeam {
namespace {

template <typename Values>
std::vector<std::string> names(const Values& values) {
  std::vector<std::string> out;
  for (const auto value : values) out.emplace_back(to_string(value));
  return out;
}

using Names = std::vector<std::string>;

TEST(Choices, NamesAreTheStringsOfFilesAndMessages) {
  EXPECT_EQ(names(kDiscretizationMethods), (Names{"finite-difference", "assumed-modes"}));
  EXPECT_EQ(names(kAerodynamicsKinds), (Names{"flat-plate", "blade-element"}));
  EXPECT_EQ(names(kIntegratorKinds), (Names{"rk4", "adaptive", "implicit"}));
  EXPECT_EQ(names(kControlModes),
            (Names{"open-loop", "sdre", "pd", "lqr-scheduled", "finite-horizon"}));
  EXPECT_EQ(names(kControlInputs), (Names{"torque", "force+torque"}));
  EXPECT_EQ(names(kBeamWeightings), (Names{"per-coordinate", "integral"}));
  EXPECT_EQ(names(kSdcMethods), (Names{"secant", "jacobian"}));
  EXPECT_EQ(names(kRiccatiUpdates), (Names{"newton", "direct"}));
  EXPECT_EQ(names(std::vector{SimulationStatus::ok, SimulationStatus::diverged,
                              SimulationStatus::deflection_limit,
                              SimulationStatus::controller_failed, SimulationStatus::interrupted}),
            (Names{"ok", "diverged", "deflection-limit", "controller-failed", "interrupted"}));
}

TEST(Choices, DefaultsAreThoseOfTheStrings) {
  const ControlOptions control;
  EXPECT_EQ(control.mode, ControlMode::open_loop);
  EXPECT_EQ(control.inputs, ControlInputs::torque);
  EXPECT_EQ(control.beam_weighting, BeamWeighting::per_coordinate);
  EXPECT_EQ(control.sdc, SdcMethod::secant);
  EXPECT_EQ(control.riccati, RiccatiUpdate::newton);
  EXPECT_FALSE(control.model.method.has_value());  // the plant's
  // The physical rotor, as a configuration's defaults (tests/config_test.cpp compares all).
  const DiscretizationOptions discretization;
  EXPECT_EQ(discretization.method, DiscretizationMethod::finite_difference);
  EXPECT_EQ(discretization.aerodynamics, AerodynamicsKind::blade_element);
  EXPECT_EQ(discretization.blade_element.inflow, InflowKind::bem);
  ASSERT_NE(discretization.polar, nullptr);
  EXPECT_EQ(discretization.polar->name(), "linear");
  EXPECT_TRUE(Parameters{}.centrifugal_stiffening);
  EXPECT_EQ(TimeOptions{}.integrator, IntegratorKind::rk4);
  EXPECT_EQ(SimulationSummary{}.status, SimulationStatus::ok);
}

TEST(Choices, TheDiscretizationsAndIntegratorSayWhatTheyAre) {
  const Parameters p;
  for (const DiscretizationMethod method : kDiscretizationMethods) {
    EXPECT_EQ(make_discretization(p, {.method = method, .nodes = 7, .modes = 2})->method(), method);
  }
  const auto beam = make_discretization(p, {.nodes = 7});
  EXPECT_EQ(make_integrator(IntegratorKind::rk4, *beam)->name(), "rk4");
  EXPECT_EQ(make_aerodynamic_model(AerodynamicsKind::flat_plate, p)->name(), "flat-plate");
}

TEST(InitialConditions, DefaultTipDeflectionIsThePapers) {
  for (const double alpha_deg : {0.0, 1.0, 5.0, -3.0}) {
    const double alpha = alpha_deg * std::numbers::pi / 180.0;
    EXPECT_EQ(default_tip_deflection(alpha), -0.0630 * std::cos(alpha)) << alpha_deg;  // Table 2
    EXPECT_EQ(initial_tip_deflection(InitialConditions{}, alpha), default_tip_deflection(alpha));
    EXPECT_EQ(initial_tip_deflection(InitialConditions{.tip_deflection = 0.01}, alpha), 0.01);
  }
  EXPECT_STREQ(kDefaultTipDeflectionFormula, "-0.0630·cos α");
}

}  // namespace
}  // namespace rotorbeam
