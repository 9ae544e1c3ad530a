// docs/model.md §10: the SDRE speed controller on both discretizations.

#include "rotorbeam/control/sdre_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/study/run.hpp"

namespace rotorbeam {
namespace {

struct Trace final : Recorder {
  std::vector<double> time, speed, height, torque;
  void record(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
              const Eigen::Ref<const Eigen::VectorXd>& u) override {
    time.push_back(t);
    speed.push_back(x[state_index::kAngularVelocity]);
    height.push_back(x[state_index::kHeight]);
    torque.push_back(u[input_index::kTorque]);
  }
};

struct ClosedLoop {
  RunConfig config;
  std::unique_ptr<HubBeamSystem> plant;
  std::unique_ptr<Controller> controller;
  Eigen::VectorXd x0;
};

ClosedLoop make_loop(const std::vector<std::string>& settings) {
  // The paper's model (no centrifugal stiffening, the flat plate) unless a test asks for
  // another: these checks and their numbers were made for it, and a new configuration
  // stiffens and has blade elements by default.
  std::vector<std::string> all = {"control.mode=sdre", "beam.alpha_deg=5", "control.omega_ref=80",
                                  "beam.centrifugal_stiffening=false",
                                  "aerodynamics.model=flat-plate"};
  all.insert(all.end(), settings.begin(), settings.end());
  ClosedLoop loop{parse_run_config("", "test", all), nullptr, nullptr, {}};
  loop.plant = make_discretization(loop.config.parameters, loop.config.discretization);
  loop.controller = make_controller(loop.config, *loop.plant, {});
  loop.x0 = initial_state(*loop.plant, loop.config.initial);
  return loop;
}

SimulationSummary run(ClosedLoop& loop, double end, Trace& trace) {
  SimulationOptions options;
  options.time = loop.config.time;
  options.time.end = end;
  return simulate(*loop.plant, *loop.controller, loop.x0, options, trace);
}

double relative_speed_error(double speed, double reference) {
  return std::abs(speed - reference) / reference;
}

double error_at(const Trace& trace, double reference, double t) {
  std::size_t i = 0;
  while (i + 1 < trace.time.size() && trace.time[i] < t) ++i;
  return relative_speed_error(trace.speed[i], reference);
}

// The speed enters ±2 % of the reference within 1 s and stays there for a 10 s
// run. With torque alone the hub is free to climb, and in this model (docs/model.md (D15)) lift
// grows with the climb rate: at α = 5°, 80 rad/s the hub accelerates without bound (ḣ ≈ 70
// m/s at 10 s) and the drag and the beam load grow with it. The integral state (pole near
// −0.32 1/s) removes the error while that disturbance is slow — checked here between 1.5 s
// and 5 s — but not the accelerating one late in the run; the hub-held case below checks
// the convergence over the last half of the run.
void expect_tracks_the_reference(const std::vector<std::string>& discretization) {
  ClosedLoop loop = make_loop(discretization);
  Trace trace;
  const SimulationSummary summary = run(loop, 10.0, trace);
  ASSERT_TRUE(summary.ok()) << summary.message;
  const double reference = 80.0;
  for (std::size_t i = 0; i < trace.time.size(); ++i) {
    if (trace.time[i] >= 1.0) {
      ASSERT_LT(relative_speed_error(trace.speed[i], reference), 0.02)
          << "at t = " << trace.time[i];
    }
  }
  EXPECT_LT(error_at(trace, reference, 3.0), error_at(trace, reference, 1.5));
  EXPECT_LT(error_at(trace, reference, 5.0), error_at(trace, reference, 3.0));
  const ControllerStatistics statistics = loop.controller->statistics();
  ASSERT_TRUE(statistics.sdre.has_value());
  EXPECT_LE(statistics.sdre->worst_relative_residual, 1e-10);
  EXPECT_EQ(statistics.sdre->riccati_solves, summary.controller_updates);
}

// FD N = 21 for 5 s: the slow tier; the assumed-mode case below runs the same checks.
TEST(SdreControllerSlow, TracksTheReferenceOnFiniteDifferences) {
  expect_tracks_the_reference(
      {"discretization.method=finite-difference", "discretization.nodes=21"});
}

TEST(SdreController, TracksTheReferenceOnAssumedModes) {
  expect_tracks_the_reference({"discretization.method=assumed-modes", "discretization.modes=1"});
}

// The trim torque (D28) is the drag torque of docs/model.md (D15) at the reference speed: with U² =
// ((r+x)ω)² + ḣ² and d = ½ρ_f c U² C_D sin α,
//   T* = ½ ρ_f c C_D sin α [ω² ∫(r+x)³ dx + ḣ² ∫(r+x) dx].
TEST(SdreController, TrimTorqueIsTheDragTorqueAtTheReferenceSpeed) {
  for (const char* method : {"finite-difference", "assumed-modes"}) {
    ClosedLoop loop = make_loop({std::string("discretization.method=") + method});
    const Parameters& p = loop.config.parameters;
    const double omega = 80.0, climb = 0.7, r = p.hub_radius, l = p.length;
    const double drag_coefficient = 1.28 * std::sin(p.angle_of_attack);
    const double expected = 0.5 * p.air_density * p.chord * drag_coefficient *
                            std::sin(p.angle_of_attack) *
                            (omega * omega * (std::pow(r + l, 4) - std::pow(r, 4)) / 4.0 +
                             climb * climb * (std::pow(r + l, 2) - r * r) / 2.0);
    TrimState trim;
    loop.plant->trim(omega, climb, false, trim, *loop.plant->make_workspace());
    EXPECT_NEAR(trim.torque / expected, 1.0, 1e-12) << method;
    // …and the hub acceleration is the lift's excess over the weight, from (D9).
    const double lift =
        0.5 * p.air_density * p.chord * 2 * std::numbers::pi * p.angle_of_attack *
        (omega * omega * (std::pow(r + l, 3) - std::pow(r, 3)) / 3.0 + climb * climb * l);
    EXPECT_NEAR(trim.hub_acceleration, (lift - p.total_mass() * p.gravity) / p.total_mass(), 1e-10)
        << method;
  }
}

// The secant SDC reproduces the error dynamics: φ(z) = A(z) z, on states of a real run.
TEST(SdreController, SecantCoefficientReproducesTheErrorDynamics) {
  for (const char* stiffening : {"false", "true"})
    for (const char* method : {"finite-difference", "assumed-modes"}) {
      SCOPED_TRACE(std::string("centrifugal stiffening ") + stiffening);
      ClosedLoop loop =
          make_loop({std::string("discretization.method=") + method, "discretization.modes=3",
                     std::string("beam.centrifugal_stiffening=") + stiffening});
      auto& sdre = dynamic_cast<SdreController&>(*loop.controller);
      Eigen::VectorXd x = loop.x0;
      Eigen::VectorXd u(2);
      RungeKutta4 rk4(*loop.plant);
      const double step = 0.5 * rk4.max_stable_step();
      for (int i = 0; i < 2000; ++i) {
        if (i % 400 == 0 && i > 0) {
          const SdreDesign d = sdre.design(i * step, x);
          const Eigen::VectorXd predicted = d.A * d.z;
          EXPECT_LT((predicted - d.phi).norm(), 1e-8 * d.phi.norm()) << method << " at step " << i;
        }
        sdre.update(i * step, x, u);
        rk4.step(u, step, x);
      }
    }
}

// The closed loop with the tension (docs/model.md §11): α = 5°, 100 rad/s, FD N = 21
// and AM n = 1. The speed reaches the reference, and the peak tip deflection is far below the
// unstiffened one: the one-mode Southwell estimate of the static ratio is
// (ω₁₀² − Ω² sin²α) / (ω₁₀² + (K₁ − sin²α) Ω²) ≈ 0.03 at 100 rad/s; the peak, though, comes in
// the spin-up, where the inertial load −ρA (r+x) sin α θ̈ of the large starting torque bends the
// beam while the tension is still small, so the measured ratio is larger (0.35 FD, 0.20 AM).
TEST(SdreController, StiffeningHoldsTheBladeStraightAtOneHundredRadiansPerSecond) {
  for (const std::vector<std::string> discretization :
       {std::vector<std::string>{"discretization.method=finite-difference",
                                 "discretization.nodes=21"},
        std::vector<std::string>{"discretization.method=assumed-modes",
                                 "discretization.modes=1"}}) {
    double peak[2] = {0.0, 0.0};
    for (int stiffening = 0; stiffening < 2; ++stiffening) {
      std::vector<std::string> settings = discretization;
      settings.push_back("control.omega_ref=100");
      settings.push_back(std::string("beam.centrifugal_stiffening=") +
                         (stiffening ? "true" : "false"));
      ClosedLoop loop = make_loop(settings);
      Trace trace;
      const SimulationSummary summary = run(loop, 3.0, trace);
      ASSERT_TRUE(summary.ok()) << summary.message;
      EXPECT_LT(relative_speed_error(trace.speed.back(), 100.0), 0.02)
          << discretization[0] << ", stiffening " << stiffening;
      peak[stiffening] = summary.max_abs_tip_deflection;
    }
    std::printf("%s: peak |v(L)| %.4f m without stiffening, %.4f m with (ratio %.3f)\n",
                discretization[0].c_str(), peak[0], peak[1], peak[1] / peak[0]);
    EXPECT_LT(peak[1], 0.5 * peak[0]) << discretization[0];
  }
}

TEST(SdreController, AssumedModesControllerStabilizesAFineFiniteDifferencePlant) {
  ClosedLoop loop = make_loop({"discretization.method=finite-difference", "discretization.nodes=41",
                               "control.omega_ref=100", "control.model.method=assumed-modes",
                               "control.model.modes=2"});
  Trace trace;
  const SimulationSummary summary = run(loop, 2.0, trace);
  ASSERT_TRUE(summary.ok()) << summary.message;
  for (std::size_t i = 0; i < trace.time.size(); ++i) {
    if (trace.time[i] >= 1.0)
      ASSERT_LT(relative_speed_error(trace.speed[i], 100.0), 0.02) << trace.time[i];
  }
  // The beam settles on the plant's own trim deflection at the reference speed.
  TrimState trim;
  loop.plant->trim(100.0, summary.final_state[state_index::kClimbRate], false, trim,
                   *loop.plant->make_workspace());
  const double trim_tip = trim.beam_coordinates[trim.beam_coordinates.size() - 1];
  EXPECT_NEAR(loop.plant->deflection(summary.final_state, 1.0) / trim_tip, 1.0, 0.05);
}

// With [F, T] the hub is held at h(0): the disturbance is then constant after the spin-up,
// and the integral state drives the speed error down over the last half of a 10 s run to
// below 0.2 %.
void expect_holds_the_height_while_tracking(const std::string& method) {
  ClosedLoop loop = make_loop({"discretization.method=" + method, "control.inputs=force+torque"});
  Trace trace;
  const SimulationSummary summary = run(loop, 10.0, trace);
  ASSERT_TRUE(summary.ok()) << summary.message;
  EXPECT_LT(std::abs(trace.height.back()), 0.01) << method;
  EXPECT_LT(error_at(trace, 80.0, 7.5), error_at(trace, 80.0, 5.0)) << method;
  EXPECT_LT(error_at(trace, 80.0, 10.0), error_at(trace, 80.0, 7.5)) << method;
  EXPECT_LT(error_at(trace, 80.0, 10.0), 0.002) << method;
}

TEST(SdreController, ForceAndTorqueHoldTheHeightWhileTrackingTheSpeed) {
  expect_holds_the_height_while_tracking("assumed-modes");
  // Torque alone lets the hub climb: the same case is hundreds of metres up at 10 s.
  ClosedLoop free = make_loop({"discretization.method=assumed-modes"});
  Trace free_trace;
  ASSERT_TRUE(run(free, 10.0, free_trace).ok());
  EXPECT_GT(free_trace.height.back(), 100.0);
}

// The same on FD N = 21: 10 s at the 0.15 ms step, the slow tier.
TEST(SdreControllerSlow, ForceAndTorqueHoldTheHeightOnFiniteDifferences) {
  expect_holds_the_height_while_tracking("finite-difference");
}

TEST(SdreController, SaysWhyAZeroAngleOfAttackCannotBeControlled) {
  ClosedLoop loop = make_loop({"beam.alpha_deg=0", "discretization.method=assumed-modes"});
  Trace trace;
  const SimulationSummary summary = run(loop, 0.1, trace);
  EXPECT_EQ(summary.status, SimulationStatus::controller_failed);
  EXPECT_NE(summary.message.find("alpha_deg = 0"), std::string::npos) << summary.message;
  EXPECT_NE(summary.message.find("not controllable"), std::string::npos) << summary.message;
}

// docs/model.md (D54): a full-order FD controller held for 0.5 ms destabilizes the N = 21 loop; the
// controller refuses with the numbers instead of letting the run blow up.
TEST(SdreController, RefusesASampleRateThatDestabilizesTheLoop) {
  ClosedLoop loop = make_loop({"discretization.method=finite-difference", "control.rate_hz=2000"});
  Trace trace;
  const SimulationSummary summary = run(loop, 0.1, trace);
  EXPECT_EQ(summary.status, SimulationStatus::controller_failed);
  EXPECT_NE(summary.message.find("spectral radius"), std::string::npos) << summary.message;
  // A 2-mode controller model at the same rate is fine.
  ClosedLoop reduced = make_loop({"discretization.method=finite-difference", "control.rate_hz=2000",
                                  "control.model.method=assumed-modes", "control.model.modes=2"});
  Trace reduced_trace;
  const SimulationSummary ok = run(reduced, 1.0, reduced_trace);
  EXPECT_TRUE(ok.ok()) << ok.message;
}

}  // namespace
}  // namespace rotorbeam
