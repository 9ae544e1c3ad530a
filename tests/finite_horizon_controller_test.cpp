// docs/model.md §16, (D97)–(D98): the finite-horizon controller of control.mode =
// "finite-horizon", receding and fixed-time.

#include "rotorbeam/control/finite_horizon_controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/study/run.hpp"

namespace rotorbeam {
namespace {

using Eigen::MatrixXd;

// The scalar closed form of docs/model.md §16: a = 0, b = q = r = 1 has X∞ = 1 and
// X(t) = tanh(t_f − t + atanh(Q_f)) for 0 ≤ Q_f < 1 (tanh(t_f − t) for Q_f = 0).
TEST(FiniteHorizonGain, ScalarClosedForm) {
  const MatrixXd A = MatrixXd::Zero(1, 1), one = MatrixXd::Ones(1, 1);
  for (const double qf : {0.0, 0.5}) {
    for (const double horizon : {0.05, 0.7, 3.0}) {
      const FiniteHorizonGain gain = finite_horizon_gain(A, one, one, one, qf * one, one, horizon);
      EXPECT_FALSE(gain.fallback);
      EXPECT_NEAR(gain.K(0, 0), std::tanh(horizon + std::atanh(qf)), 1e-12)
          << "Q_f = " << qf << ", τ = " << horizon;
    }
  }
  // r = 4, b = 2: the same equation for X (G = b²/r = 1), K = b X / r = X / 2.
  const FiniteHorizonGain scaled =
      finite_horizon_gain(A, 2.0 * one, 4.0 * one, one, MatrixXd::Zero(1, 1), one, 1.0);
  EXPECT_NEAR(scaled.K(0, 0), 0.5 * std::tanh(1.0), 1e-12);
}

RunConfig config_with(const std::vector<std::string>& settings) {
  std::vector<std::string> all = {
      "control.mode=finite-horizon",         "control.omega_ref=80",
      "beam.centrifugal_stiffening=false",   "aerodynamics.model=flat-plate",
      "discretization.method=assumed-modes", "discretization.modes=1"};
  all.insert(all.end(), settings.begin(), settings.end());
  return parse_run_config("", "test", all);
}

struct Loop {
  RunConfig config;
  std::unique_ptr<HubBeamSystem> plant;
  std::unique_ptr<Controller> controller;
  Eigen::VectorXd x0;
  explicit Loop(const std::vector<std::string>& settings) : config(config_with(settings)) {
    plant = make_discretization(config.parameters, config.discretization);
    controller = make_controller(config, *plant, {});
    x0 = initial_state(*plant, config.initial);
  }
  FiniteHorizonController& finite_horizon() {
    return dynamic_cast<FiniteHorizonController&>(*controller);
  }
};

// For a horizon of 20 time constants of the slowest closed-loop pole, X(0) is the CARE
// solution to e^{−40} and the controller's gain and input are the SDRE's.
TEST(FiniteHorizonController, LongRecedingHorizonGivesTheSdreGain) {
  ControlOptions sdre_options = config_with({"control.horizon=1"}).control;
  sdre_options.mode = ControlMode::sdre;
  Loop probe({"control.horizon=1"});
  SdreController sdre(sdre_options, *probe.plant, nullptr, probe.x0);
  Eigen::VectorXd u_sdre(input_index::kCount), u(input_index::kCount);
  sdre.update(0.0, probe.x0, u_sdre);
  const SdreDesign d = sdre.design(0.0, probe.x0);
  const MatrixXd& K = sdre.last_riccati().K;
  const double slowest = (d.A - d.B * K).eigenvalues().real().cwiseAbs().minCoeff();  // [1/s]
  ASSERT_GT(slowest, 0.0);

  Loop loop({"control.horizon=" + std::to_string(20.0 / slowest)});
  loop.controller->update(0.0, loop.x0, u);
  const MatrixXd& gain = loop.finite_horizon().last_gain();
  EXPECT_LE((gain - K).norm(), 1e-8 * K.norm());
  EXPECT_NEAR(u[input_index::kTorque], u_sdre[input_index::kTorque],
              1e-8 * std::abs(u_sdre[input_index::kTorque]));

  // A short horizon is another controller (else the comparison above would check nothing).
  Loop short_loop({"control.horizon=0.05"});
  short_loop.controller->update(0.0, short_loop.x0, u);
  EXPECT_GT((short_loop.finite_horizon().last_gain() - K).norm(), 1e-2 * K.norm());
}

// X(0) of −Ẋ = AᵀX + XA − XGX + Q, X(τ) = Q_f, by classical RK4 in backward time with `steps`
// steps: an integration of (D76) that shares nothing with the closed form (AM n = 1: z has 4
// entries, the Hamiltonian steps are less accurate here, 2e-4, docs/model.md §16).
MatrixXd integrate_backwards(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q,
                             const MatrixXd& Qf, double horizon, int steps) {
  const auto rate = [&](const MatrixXd& X) -> MatrixXd {
    return A.transpose() * X + X * A - X * G * X + Q;
  };
  const double h = horizon / steps;
  MatrixXd X = Qf;
  for (int k = 0; k < steps; ++k) {
    const MatrixXd k1 = rate(X), k2 = rate(X + 0.5 * h * k1), k3 = rate(X + 0.5 * h * k2),
                   k4 = rate(X + h * k3);
    X += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return X;
}

// Fixed time: at t the horizon is t_f − t and the gain is R⁻¹BᵀX(0) of that horizon, with
// Q_f = q_final_scale · Q; from t_f on, the SDRE's gain.
TEST(FiniteHorizonController, FixedTimeGainMatchesADirectIntegration) {
  Loop loop({"control.final_time=0.3", "control.q_final_scale=3"});
  FiniteHorizonController& controller = loop.finite_horizon();
  const double t = 0.1;  // the horizon is 0.2 s
  EXPECT_DOUBLE_EQ(controller.horizon_at(t), 0.2);
  Eigen::VectorXd u(input_index::kCount);
  controller.update(t, loop.x0, u);
  const SdreDesign d = controller.sdre().design(t, loop.x0);
  const MatrixXd G = d.B * d.R.llt().solve(d.B.transpose());
  // RK4's own error in K at 160 000 steps: 3e-11 (relative), against SciPy's DOP853 at
  // rtol = 1e-13 on these matrices (1e-8 at 40 000 steps, 4e-10 at 80 000).
  const MatrixXd X = integrate_backwards(d.A, G, d.Q, 3.0 * d.Q, 0.2, 160000);
  const MatrixXd K = d.R.llt().solve(d.B.transpose() * X);
  EXPECT_LE((controller.last_gain() - K).norm(), 1e-9 * K.norm());
  controller.update(0.3, loop.x0, u);  // the manoeuvre is over
  EXPECT_LE((controller.last_gain() - controller.sdre().last_riccati().K).norm(), 0.0);
  const ControllerStatistics s = controller.statistics();
  ASSERT_TRUE(s.finite_horizon && s.sdre);
  EXPECT_EQ(s.finite_horizon->rde_solves, 1);
  EXPECT_EQ(s.finite_horizon->after_final_time, 1);
  EXPECT_FALSE(s.finite_horizon->receding);
}

// A spin-up from rest that must end at t_f = 1.5 s with a heavy terminal weight: the speed is
// within 1 % of ω_d at t_f, and the loop holds it afterwards.
TEST(FiniteHorizonController, FixedTimeSpinUpReachesTheReferenceAtTheFinalTime) {
  Loop loop({"control.final_time=1.5", "control.q_final_scale=100", "time.end=2"});
  struct Trace final : Recorder {
    std::vector<double> t, speed;
    void record(double time, const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>&) override {
      t.push_back(time);
      speed.push_back(x[state_index::kAngularVelocity]);
    }
  } trace;
  SimulationOptions options;
  options.time = loop.config.time;
  const SimulationSummary summary =
      simulate(*loop.plant, *loop.controller, loop.x0, options, trace);
  ASSERT_TRUE(summary.ok()) << summary.message;
  for (std::size_t i = 0; i < trace.t.size(); ++i) {
    if (trace.t[i] >= 1.5) EXPECT_NEAR(trace.speed[i], 80.0, 0.8) << "t = " << trace.t[i];
  }
  const ControllerStatistics s = loop.controller->statistics();
  EXPECT_GT(s.finite_horizon->after_final_time, 0);
  EXPECT_EQ(s.finite_horizon->rde_solves + s.finite_horizon->after_final_time,
            summary.controller_updates);
}

void expect_input_error(const std::vector<std::string>& settings,
                        const std::vector<std::string>& words) {
  try {
    config_with(settings);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    const std::string message = error.what();
    for (const std::string& word : words)
      EXPECT_NE(message.find(word), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(FiniteHorizonController, RefusesAMissingOrNonPositiveHorizon) {
  expect_input_error({}, {"finite-horizon", "control.horizon", "control.final_time"});
  expect_input_error({"control.horizon=0"}, {"control.horizon > 0"});
  expect_input_error({"control.horizon=-1"}, {"control.horizon = -1", "positive"});
  expect_input_error({"control.final_time=-2"}, {"control.final_time = -2", "positive"});
  expect_input_error({"control.horizon=1", "control.final_time=2"}, {"not both"});
  expect_input_error({"control.horizon=1", "control.q_final_scale=-1"},
                     {"control.q_final_scale = -1"});
}

}  // namespace
}  // namespace rotorbeam
