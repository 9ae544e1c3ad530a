// The PD law on the hub angle (docs/model.md (D75)): the torque against its definition on
// given states, its limit and rate, the closed form of a rigid rotor under it, a settle on the
// paper's model in air, and what the factory and the configuration make of control.mode = "pd".
#include "rotorbeam/control/pd_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "rotorbeam/config/config.hpp"
#include "rotorbeam/control/controller_factory.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/assumed_modes_beam.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

TEST(PdController, TorqueIsTheLawOnGivenStates) {
  const PdGains gains{.kp = 1234.5, .kd = 67.25, .omega_ref = 80.0};
  const double theta0 = 1.75;  // θ(0) [rad]
  PdController pd(gains, theta0);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd x = Eigen::VectorXd::Random(8);
  Eigen::VectorXd u(2);
  for (int k = 0; k < 20; ++k) {
    const double t = 0.5 * (1.0 + unit(random));
    x[state_index::kAngle] = theta0 + 80.0 * t + 0.3 * unit(random);
    x[state_index::kAngularVelocity] = 80.0 + 20.0 * unit(random);
    const double expected = 1234.5 * (theta0 + 80.0 * t - x[state_index::kAngle]) +
                            67.25 * (80.0 - x[state_index::kAngularVelocity]);
    u.setConstant(NAN);
    pd.update(t, x, u);
    EXPECT_EQ(u[input_index::kForce], 0.0);
    EXPECT_NEAR(u[input_index::kTorque], expected, 1e-12 * std::abs(expected) + 1e-12);
    EXPECT_EQ(pd.torque(t, x[state_index::kAngle], x[state_index::kAngularVelocity]),
              u[input_index::kTorque]);
  }
  // The signs: behind the reference (slower, or lagging in angle) the torque drives forward.
  EXPECT_GT(pd.torque(0.0, theta0, 70.0), 0.0);
  EXPECT_LT(pd.torque(0.0, theta0, 90.0), 0.0);
  EXPECT_GT(pd.torque(1.0, theta0 + 79.0, 80.0), 0.0);
  EXPECT_EQ(pd.torque(1.0, theta0 + 80.0, 80.0), 0.0);  // on the reference: none
  EXPECT_EQ(pd.update_period(), 0.0);
  EXPECT_EQ(pd.name(), "pd");
}

TEST(PdController, TorqueLimitAndRate) {
  const PdController pd(
      {.kp = 100.0, .kd = 10.0, .omega_ref = 50.0, .torque_limit = 30.0, .rate_hz = 400.0}, 0.0);
  EXPECT_EQ(pd.torque(0.0, 0.0, 0.0), 30.0);          // 500 N·m asked
  EXPECT_EQ(pd.torque(0.0, 0.0, 100.0), -30.0);       // −500 N·m asked
  EXPECT_DOUBLE_EQ(pd.torque(0.0, 0.0, 49.0), 10.0);  // inside the limit: the law
  EXPECT_DOUBLE_EQ(pd.update_period(), 1.0 / 400.0);
}

// A rigid rotor without air or gravity, at zero pitch (no coupling of the beam to the spin,
// D10): J θ̈ = T with J = I_H + ρA [(r+L)³ − r³]/3 (D7), so e = θ_d − θ obeys
// J ë + k_d ė + k_p e = 0, e(0) = 0, ė(0) = ω_d − θ̇(0). The torque is held over each step
// (sample and hold at the step), so the simulated speed approaches the closed form as O(h).
TEST(PdController, RigidRotorFollowsTheClosedForm) {
  Parameters p = testing::without_air(testing::paper_parameters());
  p.gravity = 0.0;
  p.angle_of_attack = 0.0;
  const AssumedModesBeam rotor(p, testing::flat_plate(p), 1);
  const double inertia =
      p.hub_inertia + p.mass_per_length() *
                          (std::pow(p.hub_radius + p.length, 3) - std::pow(p.hub_radius, 3)) /
                          3.0;  // J [kg·m²]
  const PdGains gains{.kp = 4000.0, .kd = 20.0, .omega_ref = 80.0};
  const double omega0 = 10.0;                            // θ̇(0) [rad/s]
  const double natural = std::sqrt(gains.kp / inertia);  // ω_n [rad/s]
  const double zeta = gains.kd / (2.0 * std::sqrt(gains.kp * inertia));
  ASSERT_LT(zeta, 1.0);  // underdamped: the overshoot is part of the check
  const double decay = zeta * natural, damped = natural * std::sqrt(1.0 - zeta * zeta);
  const auto speed = [&](double t) {  // θ̇ = ω_d − ė
    const double rate0 = gains.omega_ref - omega0;
    return gains.omega_ref - rate0 * std::exp(-decay * t) *
                                 (std::cos(damped * t) - decay / damped * std::sin(damped * t));
  };
  const auto worst_error = [&](double step) {
    const InitialConditions start{.angle = 0.3, .angular_velocity = omega0, .tip_deflection = 0.0};
    PdController pd(gains, start.angle);
    RungeKutta4 rk4(rotor);
    Eigen::VectorXd x = initial_state(rotor, start);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
    const int steps = static_cast<int>(std::round(0.1 / step));
    double worst = 0.0;
    for (int k = 0; k < steps; ++k) {
      pd.update(k * step, x, u);
      rk4.step(u, step, x);
      worst = std::max(worst, std::abs(x[state_index::kAngularVelocity] - speed((k + 1) * step)));
    }
    EXPECT_LT(std::abs(x[state_index::beam_coordinate(0)]), 1e-12);  // the beam stays straight
    return worst;
  };
  const double coarse = worst_error(2e-5), fine = worst_error(1e-5);
  EXPECT_LT(fine, 1e-3 * gains.omega_ref) << coarse << " " << fine;
  EXPECT_NEAR(coarse / fine, 2.0, 0.1) << coarse << " " << fine;  // first order: the hold
}

// On the paper's model in air (AM n = 1, hub free, F = 0) the default gains of [control]
// bring θ̇ to ω_d = 80 rad/s from rest.
TEST(PdController, SettlesAtTheReferenceSpeedInAir) {
  const RunConfig config = parse_run_config(
      "", "pd.toml",
      {"beam.centrifugal_stiffening=false", "aerodynamics.model=\"flat-plate\"",
       "discretization.method=\"assumed-modes\"", "control.mode=\"pd\"", "control.omega_ref=80"});
  const auto plant = make_discretization(config.parameters, config.discretization);
  const auto controller = make_controller(config.control, config.parameters, config.discretization,
                                          config.initial, *plant);
  ASSERT_EQ(controller->name(), "pd");
  RungeKutta4 rk4(*plant);
  Eigen::VectorXd x = initial_state(*plant, config.initial);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  // The automatic step of [time] (D46): the PD loop itself needs k_d h / J < 2.
  const double step = std::min(1e-3, 0.5 * testing::rk4_max_stable_step(*plant));
  const int steps = static_cast<int>(std::round(1.5 / step));
  for (int k = 0; k < steps; ++k) {
    controller->update(k * step, x, u);
    rk4.step(u, step, x);
  }
  EXPECT_NEAR(x[state_index::kAngularVelocity], 80.0, 0.05);
  // The drag torque holds an angle lag e = T/k_p behind θ_d (D75): the torque is positive.
  EXPECT_GT(u[input_index::kTorque], 0.0);
}

TEST(PdController, TheFactoryAndTheConfigurationMakeIt) {
  const RunConfig config =
      parse_run_config("", "pd.toml",
                       {"control.mode=pd", "control.pd_kp=100", "control.pd_kd=7",
                        "control.omega_ref=60", "control.rate_hz=500"});
  EXPECT_EQ(config.control.mode, ControlMode::pd);
  EXPECT_EQ(config.to_json()["control"]["mode"], "pd");
  const auto plant = make_discretization(config.parameters, config.discretization);
  const auto made = make_controller(config.control, config.parameters, config.discretization,
                                    config.initial, *plant);
  EXPECT_EQ(made->name(), "pd");
  EXPECT_DOUBLE_EQ(made->update_period(), 1.0 / 500.0);
  const PdController direct({.kp = 100.0, .kd = 7.0, .omega_ref = 60.0}, config.initial.angle);
  Eigen::VectorXd x = initial_state(*plant, config.initial), u(2);
  x[state_index::kAngularVelocity] = 20.0;
  made->update(0.01, x, u);
  EXPECT_EQ(u[input_index::kTorque],
            direct.torque(0.01, x[state_index::kAngle], x[state_index::kAngularVelocity]));
}

TEST(PdController, NegativeGainsAreInputErrors) {
  for (const std::string key : {"control.pd_kp", "control.pd_kd"}) {
    try {
      parse_run_config("", "pd.toml", {"control.mode=pd", key + "=-1"});
      ADD_FAILURE() << key << " = -1 was accepted";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(key + " = -1"), std::string::npos) << error.what();
    }
  }
  EXPECT_THROW(PdController({.kp = -1.0}, 0.0), InputError);
  EXPECT_THROW(PdController({.kp = 1.0, .kd = NAN}, 0.0), InputError);
  EXPECT_THROW(PdController({.kp = 1.0, .torque_limit = -2.0}, 0.0), InputError);
}

}  // namespace
}  // namespace rotorbeam
